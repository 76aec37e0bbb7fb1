"""strainwave ui without a browser: the form from the spec, validation with the CLI's messages,
the URL token, the HTTP API against a real server on 127.0.0.1 (path traversal, Host header,
upload limits, nothing computed for an invalid form), the sub-command."""

from __future__ import annotations

import http.client
import json
import subprocess
import sys
import tomllib
import urllib.error
import urllib.parse
import urllib.request
from pathlib import Path

import pytest

pytest.importorskip("starlette")
pytest.importorskip("uvicorn")

from strainwave.errors import InputError
from strainwave.io.canonical import design_key, params_to_dict
from strainwave.io.config import load_preset, params_from_dict, preset_dir, preset_names
from strainwave.params import spec
from strainwave.ui import form, state
from strainwave.ui.app import MAX_CSV, create_app
from strainwave.ui.server import bind, running


def seed_values() -> dict:
    return form.flatten(params_to_dict(load_preset("seed-L80")))


# ------------------------------------------------------------------------------ the form
def test_form_has_every_field_of_the_spec_but_the_file_name_grouped_by_table():
    fs = form.form_spec()
    keys = [f["key"] for g in fs["groups"] for f in g["fields"]]
    assert keys == [f.key for f in spec.fields() if f.kind != "file"]
    for g in fs["groups"]:
        assert all(f["table"] == g["table"] for f in g["fields"])
    module = next(f for g in fs["groups"] for f in g["fields"] if f["key"] == "gear.module_mm")
    assert (module["unit"], module["range"], module["required"]) == ("mm", "[0.05, 10] mm", True)
    assert module["doc"] == spec.field("gear.module_mm").doc


def test_applicable_fields_follow_the_selectors():
    v = seed_values()
    shown = form.applicable(v)
    assert "gear.addendum_coefficient" in shown and "gear.dcta.pressure_angle_deg" not in shown
    v["gear.tooth_profile"] = "dcta"
    shown = form.applicable(v)
    assert "gear.dcta.pressure_angle_deg" in shown and "gear.addendum_coefficient" not in shown
    v["wave_generator.shape"] = "four_roller"
    assert "wave_generator.installation_angle_deg" in form.applicable(v)
    assert form.FILE_KEY not in form.applicable({"wave_generator.shape": "measured"})


@pytest.mark.parametrize("name", preset_names())
def test_every_preset_round_trips_through_the_form(name):
    params = load_preset(name)
    values = form.flatten(params_to_dict(params))
    # the page sends numbers as the text it shows (JS String(x) is Python's repr for floats)
    as_text = {
        k: (repr(v) if isinstance(v, float) else str(v))
        if isinstance(v, int | float) and not isinstance(v, bool)
        else v
        for k, v in values.items()
    }
    for vals in (values, as_text):
        v = form.validate(vals)
        assert v.error is None, v.error
        assert design_key(v.params) == design_key(params)


@pytest.mark.parametrize(
    ("key", "text", "toml_value"),
    [
        ("gear.module_mm", "0.01", "0.01"),
        ("gear.module_mm", "abc", '"abc"'),
        ("analysis.flank_samples", "81.0", "81.0"),
        ("cup.section_count", "1", "1"),
        ("gear.pressure_angle_deg", "nan", "nan"),
    ],
)
def test_form_errors_are_the_loaders_messages_for_the_same_design_file_line(key, text, toml_value):
    values = seed_values()
    values[key] = text
    v = form.validate(values)
    assert v.params is None and v.error is not None
    # the same value written in a design file, loaded as the CLI loads it
    d = params_to_dict(load_preset("seed-L80"))
    table, _, name = key.rpartition(".")
    d[table][name] = tomllib.loads(f"v = {toml_value}")["v"]
    with pytest.raises(InputError) as exc:
        params_from_dict(d)
    assert v.error["message"] == str(exc.value)
    assert v.error["field"] == key


def test_missing_required_and_pairs_errors_name_their_field():
    values = seed_values()
    values["gear.module_mm"] = ""
    v = form.validate(values)
    assert "missing required keys gear.module_mm" in v.error["message"]
    values = seed_values()
    values["wave_generator.shape"] = "table"
    v = form.validate(values)
    assert v.error["field"] == "wave_generator.table"
    assert v.error["message"].startswith("wave_generator.table: is required")
    values["wave_generator.table"] = {"phi_deg": "0, 45, x", "w_rel": "1, 0, -1"}
    v = form.validate(values)
    assert v.error["field"] == "wave_generator.table"


def test_a_file_name_in_a_request_is_refused():
    values = seed_values()
    values["wave_generator.shape"] = "measured"
    values[form.FILE_KEY] = "/etc/passwd"
    v = form.validate(values)
    assert v.params is None and v.error["parameter"] == form.FILE_KEY
    assert "upload the CSV" in v.error["message"]


def test_state_token_round_trip_and_refusals():
    d = params_to_dict(load_preset("seed-L80"))
    tok = state.encode(d)
    assert state.decode(tok) == d
    assert len(tok) < 4000
    for bad in ("", "%%%", state.encode([1, 2])[:-3] + "xyz", "A" * (state.MAX_TOKEN + 1)):
        with pytest.raises(InputError):
            state.decode(bad)
    import base64
    import zlib

    bomb = base64.urlsafe_b64encode(zlib.compress(b" " * (state.MAX_JSON + 10))).decode()
    with pytest.raises(InputError, match="inflates"):
        state.decode(bomb)


# ------------------------------------------------------------------------------ the server
@pytest.fixture(scope="module")
def server():
    app = create_app()
    with running(app) as url:
        yield url, app


def _post(url: str, path: str, data: object, ctype: str = "application/json") -> tuple[int, dict]:
    body = json.dumps(data).encode() if ctype == "application/json" else data
    req = urllib.request.Request(url + path, body, {"Content-Type": ctype})  # type: ignore[arg-type]
    try:
        with urllib.request.urlopen(req, timeout=60) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as exc:
        return exc.code, json.loads(exc.read())


def _raw_get(url: str, path: str, host: str | None = None) -> tuple[int, bytes]:
    u = urllib.parse.urlsplit(url)
    conn = http.client.HTTPConnection(u.hostname, u.port, timeout=10)
    try:
        conn.putrequest("GET", path, skip_host=host is not None)
        if host is not None:
            conn.putheader("Host", host)
        conn.endheaders()
        r = conn.getresponse()
        return r.status, r.read()
    finally:
        conn.close()


def test_server_binds_loopback_by_default():
    sock = bind()
    try:
        assert sock.getsockname()[0] == "127.0.0.1"
    finally:
        sock.close()


def test_design_api_and_nothing_computed_for_an_invalid_form(server):
    url, app = server
    status, r = _post(url, "/api/design", {"values": seed_values()})
    assert status == 200 and r["ok"]
    row1 = r["result"]["rows"][0]
    assert round(float(row1[r["result"]["columns"].index("theta2_right_deg")]), 4) == 1.0786
    before = app.state.designer.computed
    bad = seed_values()
    bad["gear.module_mm"] = "0.01"
    status, r = _post(url, "/api/design", {"values": bad})
    assert status == 200 and not r["ok"] and "result" not in r
    assert r["error"]["field"] == "gear.module_mm"
    assert r["error"]["message"].startswith("gear.module_mm: got 0.01 mm; valid range is")
    assert app.state.designer.computed == before


def test_design_file_download_loads_to_the_same_design(server):
    url, _ = server
    v = seed_values()
    v["wave_generator.deformation_coefficient"] = "1.05"
    _, r = _post(url, "/api/design", {"values": v})
    with urllib.request.urlopen(f"{url}/api/design-file?s={r['token']}", timeout=30) as resp:
        text = resp.read().decode()
        assert "attachment" in resp.headers["Content-Disposition"]
    params = params_from_dict(tomllib.loads(text))
    assert params.wave_generator.deformation_coefficient == 1.05
    assert design_key(params) == design_key(form.validate(v).params)


@pytest.mark.parametrize(
    "path",
    [
        "/static/../app.py",
        "/static/../../../../../../etc/passwd",
        "/static/%2e%2e/app.py",
        "/static/%2e%2e%2f%2e%2e%2fapp.py",
        "/static/..%2fform.py",
        "/static//etc/passwd",
        "/static/vendor/../../form.py",
        "/../../etc/passwd",
        "/vendor/../app.py",
    ],
)
def test_a_path_outside_the_assets_is_refused(server, path):
    url, _ = server
    status, body = _raw_get(url, path)
    assert status in (400, 404), (path, status)
    assert b"root:" not in body and b"import" not in body


def test_assets_are_served_and_a_foreign_host_header_is_refused(server):
    url, _ = server
    assert _raw_get(url, "/static/app.js")[0] == 200
    assert _raw_get(url, "/static/vendor/three.bundle.min.js")[0] == 200
    assert _raw_get(url, "/vendor/plotly.min.js")[0] == 200
    status, _ = _raw_get(url, "/", host="attacker.example")
    assert status == 400


def test_measured_csv_upload_same_validation_and_size_limit(server):
    url, _ = server
    csv_path = preset_dir() / "seed-L80-measured.csv"
    status, r = _post(url, "/api/measured?waves=2&name=my.csv", csv_path.read_bytes(), "text/csv")
    assert status == 200 and r["ok"]
    values = form.flatten(params_to_dict(load_preset("seed-L80-measured")))
    assert r["value"] == values["wave_generator.measured_data"]
    status, r = _post(url, "/api/measured?name=bad.csv", b"position_mm,phi_deg,w_mm\n0,x,1\n", "x")
    assert status == 400
    assert r["error"]["message"] == ("wave_generator.measured_file: bad.csv line 2: not a number")
    status, r = _post(url, "/api/measured?name=big.csv", b"0" * (MAX_CSV + 1), "text/csv")
    assert status == 413
    status, r = _post(url, "/api/measured?name=../../etc/passwd", b"a,b\n", "text/csv")
    assert status == 400 and "passwd" in r["error"]["message"]  # the base name, in a temp dir


def test_jobs_are_reached_by_unguessable_ids_only(server):
    url, _ = server
    for path in ("/api/jobs/abc", "/api/jobs/" + "A" * 24, "/api/jobs/../../etc/passwd"):
        assert _raw_get(url, path)[0] == 404
    status, r = _post(url, "/api/jobs", {"kind": "cad", "values": seed_values(), "teeth": 0})
    assert status == 400 and r["error"]["parameter"] == "teeth"
    status, r = _post(url, "/api/jobs", {"kind": "rm", "values": seed_values()})
    assert status == 400 and r["error"]["parameter"] == "kind"


# ------------------------------------------------------------------------------ the command
def test_command_module_imports_only_the_standard_library():
    code = (
        "import sys; import strainwave; before = set(sys.modules); "
        "import strainwave.ui.command; "
        "new = sorted(set(sys.modules) - before); "
        "print([m for m in new if m.split('.')[0] not in sys.stdlib_module_names "
        "and m not in ('strainwave.ui', 'strainwave.ui.command')])"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_strainwave_ui_starts_on_loopback_prints_its_url_and_stops(tmp_path):
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "strainwave",
            "ui",
            "--example",
            "seed-L50",
            "--port",
            "0",
            "--no-cad-prewarm",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        line = proc.stdout.readline()  # type: ignore[union-attr]
        assert "preset seed-L50 at http://127.0.0.1:" in line
        url = line.split(" at ")[1].split()[0].rstrip("/")
        with urllib.request.urlopen(url + "/api/init", timeout=30) as r:
            assert json.loads(r.read())["values"]["name"] == "seed-L50"
    finally:
        proc.send_signal(2)
        try:
            proc.wait(20)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(10)
    assert proc.returncode in (0, 130)


def test_strainwave_ui_refuses_a_bad_config_before_serving(tmp_path):
    p = tmp_path / "bad.toml"
    text = Path(preset_dir() / "seed-L80.toml").read_text()
    assert "module_mm = 0.5\n" in text
    p.write_text(text.replace("module_mm = 0.5\n", "module_mm = 0.01\n"))
    out = subprocess.run(
        [sys.executable, "-m", "strainwave", "ui", str(p), "--port", "0"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert out.returncode == 2
    assert "strainwave: error: gear.module_mm: got 0.01 mm" in out.stderr


@pytest.mark.slow
def test_bundle_job_gives_the_zip_and_a_second_one_can_be_cancelled(server):
    import io
    import time
    import zipfile

    pytest.importorskip("matplotlib")
    url, _ = server

    def poll(job: dict, timeout: float) -> dict:
        t = time.monotonic()
        while job["state"] not in ("done", "error", "cancelled"):
            assert time.monotonic() - t < timeout, job
            time.sleep(0.25)
            with urllib.request.urlopen(f"{url}/api/jobs/{job['id']}", timeout=10) as r:
                job = json.loads(r.read())["job"]
        return job

    _, r = _post(url, "/api/jobs", {"kind": "bundle", "values": seed_values()})
    job = poll(r["job"], 300)
    assert job["state"] == "done" and job["file"] == "seed-L80-bundle.zip"
    with urllib.request.urlopen(f"{url}/api/jobs/{job['id']}/file", timeout=30) as resp:
        names = zipfile.ZipFile(io.BytesIO(resp.read())).namelist()
    for n in ("input.toml", "results.json", "manifest.json", "report.html", "tables/sections.csv"):
        assert f"seed-L80/{n}" in names
    _, r = _post(url, "/api/jobs", {"kind": "bundle", "values": seed_values()})
    time.sleep(0.5)
    _post(url, f"/api/jobs/{r['job']['id']}/cancel", {})
    assert poll(r["job"], 60)["state"] == "cancelled"
