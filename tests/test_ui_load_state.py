"""The web app keeps the load form's inputs: in the page URL (``load.KEY=TEXT``), in the
downloaded design file (its ``[load]`` table, which ``strainwave load`` reads) and from a design
file given to ``strainwave ui FILE`` (the page starts with its ``[load]`` table).  Against a
real server on 127.0.0.1."""

from __future__ import annotations

import json
import tomllib
import urllib.error
import urllib.parse
import urllib.request

import pytest

pytest.importorskip("starlette")
pytest.importorskip("uvicorn")

from strainwave.errors import InputError
from strainwave.io.canonical import design_key, params_to_dict
from strainwave.io.config import load_preset, params_from_dict, preset_text
from strainwave.load.params import load_params_from_dict
from strainwave.ui import form, loadview
from strainwave.ui.app import create_app
from strainwave.ui.command import _read_design
from strainwave.ui.server import running

GIVEN = {
    "load.torque_Nm": "20, 50",
    "load.phases": "8",
    "load.flexspline.youngs_modulus_GPa": "200.5",
    "load.fe.plane": "stress",
}


@pytest.fixture(scope="module")
def server():
    app = create_app(initial_load={"load.torque_Nm": "35"})
    with running(app) as url:
        yield url


def _get(url: str) -> tuple[int, bytes]:
    try:
        with urllib.request.urlopen(url, timeout=60) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as exc:
        return exc.code, exc.read()


def _token(url: str) -> str:
    values = form.flatten(params_to_dict(load_preset("seed-L80")))
    req = urllib.request.Request(
        url + "/api/design",
        json.dumps({"values": values}).encode(),
        {"Content-Type": "application/json"},
    )
    with urllib.request.urlopen(req, timeout=60) as r:
        return json.loads(r.read())["token"]


def test_the_url_gives_the_load_form_back(server):
    q = urllib.parse.urlencode({"example": "seed-L80", **GIVEN})
    status, body = _get(f"{server}/api/init?{q}")
    assert status == 200
    assert json.loads(body)["load"] == GIVEN
    # without load parameters the page starts with the server's (the design file's) load inputs
    _, body = _get(f"{server}/api/init")
    assert json.loads(body)["load"] == {"load.torque_Nm": "35"}
    _, body = _get(f"{server}/api/init?example=seed-L80")
    assert json.loads(body)["load"] == {}


@pytest.mark.parametrize(
    "query, key",
    [("load.torqe_Nm=5", "load.torqe_Nm"), ("load.phases=" + "9" * 1001, "load.phases")],
)
def test_a_bad_load_parameter_is_a_named_error(server, query, key):
    status, body = _get(f"{server}/api/init?example=seed-L80&{query}")
    assert status == 400
    err = json.loads(body)["error"]
    assert err["parameter"] == key


def test_the_design_file_carries_the_load_table(server):
    tok = _token(server)
    status, body = _get(f"{server}/api/design-file?s={tok}&" + urllib.parse.urlencode(GIVEN))
    assert status == 200
    doc = tomllib.loads(body.decode())
    lp = load_params_from_dict(doc.pop("load"))
    assert lp.torques == (20000.0, 50000.0)  # N*mm inside
    assert (lp.phases, lp.plane) == (8, "stress")
    assert lp.flexspline.youngs_modulus == pytest.approx(200500.0)  # MPa inside
    assert design_key(params_from_dict(doc)) == design_key(load_preset("seed-L80"))
    # the file as downloaded is a design file every command reads (the [load] table checked)
    full = tomllib.loads(body.decode())
    assert design_key(params_from_dict(full)) == design_key(load_preset("seed-L80"))


def test_an_invalid_load_input_is_left_out_of_the_file_with_the_reason(server):
    tok = _token(server)
    q = urllib.parse.urlencode({"load.torque_Nm": "-5", "load.phases": "8"})
    status, body = _get(f"{server}/api/design-file?s={tok}&{q}")
    assert status == 200
    text = body.decode()
    assert "# the page's load inputs are not written ([load]): load.torque_Nm: got -5" in text
    doc = tomllib.loads(text)
    assert "load" not in doc
    assert design_key(params_from_dict(doc)) == design_key(load_preset("seed-L80"))
    # no load input: no table, no comment
    _, body = _get(f"{server}/api/design-file?s={tok}")
    assert b"[load" not in body and b"load inputs" not in body


def test_form_values_of_a_table_load_to_the_same_table():
    table = {
        "torque_Nm": [20, 50.5],
        "rated_torque_Nm": 60,
        "phases": 8,
        "flexspline": {"youngs_modulus_GPa": 200.5},
        "fe": {"plane": "stress"},
        "stiffness_limits_Nm": [10, 30],
    }
    values = loadview.form_from_table(table)
    assert values["load.torque_Nm"] == "20, 50.5" and values["load.fe.plane"] == "stress"
    assert loadview.load_table(values) == table


def test_ui_file_with_a_load_table_starts_the_page_with_it(tmp_path):
    p = tmp_path / "d.toml"
    p.write_text(
        preset_text("seed-L80") + '\n[load]\ntorque_Nm = [20, 50]\n[load.fe]\nplane = "stress"\n',
        encoding="utf-8",
    )
    params, load = _read_design(str(p))
    assert load == {"load.torque_Nm": "20, 50", "load.fe.plane": "stress"}
    assert design_key(params) == design_key(load_preset("seed-L80"))
    q = tmp_path / "plain.toml"
    q.write_text(preset_text("seed-L80"), encoding="utf-8")
    assert _read_design(str(q))[1] == {}


def test_query_helper_refuses_keys_outside_the_load_table():
    for key in ("load.", "load.x", "load.flexspline"):
        with pytest.raises(InputError, match="unknown key of the \\[load\\] table"):
            loadview.form_from_query({key: "1"})
    assert loadview.form_from_query({"s": "x", "example": "y"}) == {}
