"""strainwave sweep: SPEC checks, rows equal to standalone designs, resume, failing designs.

Serial runs only (``--workers 1``); the Dask executors are in test_sweep_dask.py.  Sweeps are
tiny: seed-L80 with 3 sections, 24 flank samples and a 0.2 deg backlash step (~0.05 s each).
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time

import pytest

pytest.importorskip("pyarrow")

from strainwave.cli import main
from strainwave.design import design
from strainwave.io.canonical import annotated_toml, design_key
from strainwave.io.config import params_from_dict
from strainwave.io.results import result_to_dict
from strainwave.sweep.spec import parse_spec
from strainwave.sweep.store import JOURNAL_DIR, read_table
from strainwave.sweep.worker import pick

SMALL = """base = "seed-L80"
[set]
"analysis.backlash_step_deg" = 0.2
"analysis.flank_samples" = 24
"cup.section_count" = 3
"cup.reference_section" = 2
"""


def spec_file(tmp_path, body: str, base: str = SMALL, name: str = "spec.toml"):
    p = tmp_path / name
    p.write_text(base + body, encoding="utf-8")
    return p


def sweep(*argv: str) -> int:
    return main(["sweep", *map(str, argv), "--workers", "1", "--no-report"])


class DesignCounter:
    """Counts the real design() calls the sweep worker makes (a spy, not a mock)."""

    def __init__(self, monkeypatch):
        mod = sys.modules["strainwave.design"]  # the module (the package exports the function)
        self.calls = 0
        real = mod.design

        def counted(params, *a, **k):
            self.calls += 1
            return real(params, *a, **k)

        monkeypatch.setattr(mod, "design", counted)


def _close(a, b) -> bool:
    if isinstance(a, float) and isinstance(b, float):
        return math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-12)
    return a == b


def test_sweep_rows_equal_standalone_designs(tmp_path, capsys):
    spec = spec_file(
        tmp_path,
        '[vary]\n"wave_generator.deformation_coefficient" = [0.98, 1.0, 1.05]\n'
        '"cup.cup_length_mm" = [60.0, 80.0]\n',
    )
    out = tmp_path / "out"
    assert sweep(spec, "--out", out) == 0
    assert "6 designs (6 computed, 0 from the journal)" in capsys.readouterr().out
    rows = read_table(out / "results.parquet")
    parsed = parse_spec(spec.read_text(), str(spec), tmp_path)
    assert [p.values for p in parsed.points] == [
        {"wave_generator.deformation_coefficient": w, "cup.cup_length_mm": L}
        for w in (0.98, 1.0, 1.05)
        for L in (60.0, 80.0)
    ]
    assert len(rows) == 6
    compared = 0
    for row, pt in zip(rows, parsed.points, strict=True):
        assert row["status"] == "ok", row["error"]
        assert (
            row["wave_generator.deformation_coefficient"]
            == pt.values["wave_generator.deformation_coefficient"]
        )
        params = params_from_dict(pt.design)
        assert row["design_hash"] == design_key(params)
        rd = result_to_dict(design(params))
        expected = {}
        for pattern in parsed.collect.fields:
            expected.update(pick(rd, pattern))
        for k, v in expected.items():
            assert _close(row[k], v), (k, row[k], v)
            compared += 1
        assert row["meshing_zone_ratio"] == pytest.approx(
            rd["meshing_zone_deg"]["spatial"] / rd["meshing_zone_deg"]["planar"], rel=1e-12
        )
    assert compared > 6 * 30
    # the CSV holds the same values (floats by repr: bit for bit)
    import csv

    with open(out / "results.csv", encoding="utf-8") as f:
        csv_rows = list(csv.DictReader(f))
    for r, c in zip(rows, csv_rows, strict=True):
        assert float(c["sections.3.theta2_deg"]) == r["sections.3.theta2_deg"]
        assert c["design_hash"] == r["design_hash"]

    # one row against `strainwave design` of the variant written as a design file
    pt = parsed.points[3]
    (tmp_path / "v.toml").write_text(annotated_toml(pt.design), encoding="utf-8")
    assert (
        main(["design", str(tmp_path / "v.toml"), "--out", str(tmp_path / "d"), "--no-bundle"]) == 0
    )
    rd = json.loads((tmp_path / "d" / "results.json").read_text())
    for s in rd["sections"]:
        i = s["index"]
        assert rows[3][f"sections.{i}.theta2_deg"] == s["theta2_deg"]
        assert rows[3][f"sections.{i}.min_backlash_um"] == s["min_backlash_um"]
    assert rows[3]["meshing_zone_deg.spatial"] == rd["meshing_zone_deg"]["spatial"]


def test_compensation_is_a_sweep_parameter(tmp_path, capsys):
    """``"cup.compensation" = [...]`` sweeps the three compensations (an enum key): one row
    each, the string in its column, each row equal to the standalone design's results.json and
    to the design's own ``variants`` block (the three are computed in every design)."""
    spec = spec_file(
        tmp_path,
        '[vary]\n"cup.compensation" = ["circular_spline", "flexspline_shift", "none"]\n'
        '[collect]\nfields = ["meshing_zone_deg", "sections.*.theta2_deg", '
        '"sections.*.min_backlash_um"]\n',
    )
    out = tmp_path / "out"
    assert sweep(spec, "--out", out) == 0
    rows = read_table(out / "results.parquet")
    assert [r["cup.compensation"] for r in rows] == ["circular_spline", "flexspline_shift", "none"]
    assert len({r["design_hash"] for r in rows}) == 3
    parsed = parse_spec(spec.read_text(), str(spec), tmp_path)
    zones = {}
    for row, pt in zip(rows, parsed.points, strict=True):
        assert row["status"] == "ok", row["error"]
        rd = result_to_dict(design(params_from_dict(pt.design)))
        assert rd["input"]["cup"]["compensation"] == row["cup.compensation"]
        for pattern in parsed.collect.fields:
            for k, v in pick(rd, pattern).items():
                assert _close(row[k], v), (k, row[k], v)
        zones[row["cup.compensation"]] = row["meshing_zone_deg.spatial"]
        variant = rd["variants"][row["cup.compensation"]]
        assert variant["meshing_zone_deg"] == row["meshing_zone_deg.spatial"]
    # the planar CS without compensation meshes less than either compensation
    assert zones["none"] < min(zones["circular_spline"], zones["flexspline_shift"])


def test_resume_skips_finished_rows(tmp_path, monkeypatch, capsys):
    counter = DesignCounter(monkeypatch)
    body = '[vary]\n"wave_generator.deformation_coefficient" = [0.98, 1.0, 1.02]\n'
    spec = spec_file(tmp_path, body)
    out = tmp_path / "out"
    assert sweep(spec, "--out", out) == 0
    assert counter.calls == 3
    first = (out / "results.csv").read_bytes()
    assert sweep(spec, "--out", out) == 0
    assert counter.calls == 3, "a rerun computed finished rows again"
    assert (out / "results.csv").read_bytes() == first
    assert "3 designs (0 computed, 3 from the journal)" in capsys.readouterr().out
    # one more value: only that design is computed
    spec_file(tmp_path, body.replace("1.02]", "1.02, 1.04]"))
    assert sweep(spec, "--out", out) == 0
    assert counter.calls == 4
    rows = read_table(out / "results.parquet")
    assert [r["wave_generator.deformation_coefficient"] for r in rows] == [0.98, 1.0, 1.02, 1.04]
    assert all(r["status"] == "ok" for r in rows)


@pytest.mark.slow  # eight full-resolution designs in a subprocess (~6 s)
def test_interrupted_sweep_loses_no_finished_row(tmp_path, monkeypatch):
    """SIGINT in the middle: every finished row is in the journal, the rerun computes only
    the rest (full-resolution designs, ~0.6 s each, so the signal lands mid-sweep)."""
    spec = spec_file(
        tmp_path,
        '[vary]\n"wave_generator.deformation_coefficient" = '
        "[0.96, 0.97, 0.98, 0.99, 1.0, 1.01, 1.02, 1.03]\n",
        base='base = "seed-L80"\n',
    )
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "strainwave", "sweep", str(spec), "--out", str(out),
         "--workers", "1", "--no-report"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    journal = out / JOURNAL_DIR / "journal.jsonl"
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and proc.poll() is None:
            if journal.exists() and journal.read_text().count("\n") >= 1:
                break
            time.sleep(0.05)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, err
    assert err.strip().splitlines()[-1] == "strainwave: interrupted (SIGINT)"
    done = len(journal.read_text().splitlines())
    assert 1 <= done < 8
    assert not (out / "results.csv").exists()  # the tables are switched in only at the end
    counter = DesignCounter(monkeypatch)
    assert sweep(spec, "--out", out) == 0
    assert counter.calls == 8 - done
    rows = read_table(out / "results.parquet")
    assert len(rows) == 8 and all(r["status"] == "ok" for r in rows)
    assert len(journal.read_text().splitlines()) == 8


def test_failing_design_is_a_row(tmp_path, capsys):
    spec = spec_file(
        tmp_path,
        '[vary]\n"wave_generator.deformation_coefficient" = [0.2, 1.0]\n'
        '"gear.circular_spline_tip_radius_mm" = [51.7076, 52.6]\n',
    )
    out = tmp_path / "out"
    assert sweep(spec, "--out", out) == 0
    assert "1 ok, 3 failed" in capsys.readouterr().out
    rows = read_table(out / "results.parquet")
    by = {
        (r["wave_generator.deformation_coefficient"], r["gear.circular_spline_tip_radius_mm"]): r
        for r in rows
    }
    bad = by[(0.2, 51.7076)]
    assert bad["status"] == "DesignError"
    assert "no conjugate contact" in bad["error"] and "\n" not in bad["error"]
    assert bad["meshing_zone_deg.spatial"] is None and bad["feasible"] is False
    assert by[(1.0, 52.6)]["status"] == "InputError"  # CS tip above its root: cross-field
    assert "circular_spline_root_radius_mm" in by[(1.0, 52.6)]["error"]
    ok = by[(1.0, 51.7076)]
    assert ok["status"] == "ok" and ok["error"] is None and ok["meshing_zone_deg.spatial"] > 0
    assert len({r["design_hash"] for r in rows}) == 4


BAD_SPECS = [
    (
        '[vary]\n"wave_generator.deformation_coeficient" = [1.0]\n',
        r"not a design parameter; did you mean 'wave_generator.deformation_coefficient'\?",
    ),
    (
        '[vary]\n"wave_generator.installation_angle_deg" = [30.0]\n',
        r"the base design does not use this key: it applies only with wave_generator.shape = "
        r"\"four_roller\"",
    ),
    ('[vary]\n"cup.cup_length_mm" = []\n', r"empty list: give at least one value"),
    ('[vary]\n"cup.cup_length_mm" = ["long"]\n', r"must be a number, got str"),
    (
        '[vary]\n"cup.cup_length_mm" = { start = 50.0, stop = 80.0, step = 0.0 }\n',
        r"step must not be 0",
    ),
    (
        '[vary]\n"cup.cup_length_mm" = { start = 80.0, stop = 50.0, step = 10.0 }\n',
        r"step 10 moves away from stop",
    ),
    ('[vary]\n"cup.cup_length_mm" = [0.5]\n', r"got 0.5 mm; valid range is \[1, 2000\] mm"),
    ('[vary]\n"cup.section_count" = [9.0]\n', r"must be an integer, got float 9.0"),
    (
        '[sample]\nn = 0\n"cup.cup_length_mm" = [50.0, 80.0]\n',
        r"\[sample\] n: must be a positive integer, got 0",
    ),
    ('[sample]\nn = -3\n"cup.cup_length_mm" = [50.0, 80.0]\n', r"got -3"),
    (
        '[sample]\nn = 4\nmethod = "sobel"\n"cup.cup_length_mm" = [50.0, 80.0]\n',
        r"did you mean 'sobol'\?",
    ),
    ('[sample]\nn = 4\n"cup.cup_length_mm" = [80.0, 50.0]\n', r"low must be below high"),
    ('[vari]\n"cup.cup_length_mm" = [50.0]\n', r"unknown SPEC key; did you mean 'vary'\?"),
    (
        '[vary]\n"cup.cup_length_mm" = [50.0]\n[collect]\nfields = ["sections.*.theta_deg"]\n',
        r"no result field 'theta_deg'; did you mean 'theta2_deg'\?",
    ),
    ("", r"nothing to vary"),
]


@pytest.mark.parametrize(("body", "message"), BAD_SPECS, ids=[m[:30] for _, m in BAD_SPECS])
def test_bad_spec_is_one_line_exit_2_before_any_work(tmp_path, capsys, body, message):
    import re

    spec = spec_file(tmp_path, body)
    out = tmp_path / "out"
    assert sweep(spec, "--out", out) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("strainwave: error: "), err
    assert re.search(message, err), err
    assert not out.exists()


def test_bad_base_options_are_exit_2(tmp_path, capsys):
    spec = spec_file(tmp_path, '[vary]\n"cup.cup_length_mm" = [50.0]\n', base='base = "seed-L81"\n')
    assert sweep(spec, "--out", tmp_path / "o") == 2
    assert "did you mean the preset 'seed-L80'?" in capsys.readouterr().err
    spec = spec_file(tmp_path, '[vary]\n"cup.cup_length_mm" = [50.0]\n')
    cases = [
        (["--workers", "0"], "must be at least 1"),
        (["--scheduler", "localhost"], "give a scheduler address such as tcp://HOST:8786"),
    ]
    for extra, msg in cases:
        assert main(["sweep", str(spec), "--out", str(tmp_path / "o"), *extra]) == 2
        err = capsys.readouterr().err
        assert msg in err and err.count("\n") == 1
        assert not (tmp_path / "o").exists()
    # a foreign non-empty --out is refused before any work (and --force accepts it)
    (tmp_path / "o").mkdir()
    (tmp_path / "o" / "mine.txt").write_text("x")
    assert sweep(spec, "--out", tmp_path / "o") == 2
    assert "not empty" in capsys.readouterr().err
    assert not (tmp_path / "o" / JOURNAL_DIR).exists()


def test_ranges_and_samples_expand_as_documented(tmp_path):
    text = SMALL + (
        '[vary]\n"wave_generator.deformation_coefficient" = '
        "{ start = 0.9, stop = 1.1, step = 0.05 }\n"
        '"cup.cup_length_mm" = { start = 50.0, stop = 80.0, num = 3 }\n'
    )
    s = parse_spec(text, "t", tmp_path)
    wv = sorted({p.values["wave_generator.deformation_coefficient"] for p in s.points})
    assert wv == [0.9, 0.95, 1.0, 1.05, 1.1]
    assert sorted({p.values["cup.cup_length_mm"] for p in s.points}) == [50.0, 65.0, 80.0]
    assert len(s.points) == 15
    for method in ("lhs", "sobol"):
        text = SMALL + (
            f'[sample]\nmethod = "{method}"\nn = 8\nseed = 3\n'
            '"gear.circular_spline_tip_radius_mm" = [51.65, 51.80]\n'
            '"cup.coning_pivot_mm" = [-20.0, 20.0]\n'
        )
        a = parse_spec(text, "t", tmp_path)
        b = parse_spec(text, "t", tmp_path)
        assert [p.values for p in a.points] == [p.values for p in b.points]
        assert len(a.points) == 8
        tips = [p.values["gear.circular_spline_tip_radius_mm"] for p in a.points]
        assert all(51.65 <= t <= 51.80 for t in tips) and len(set(tips)) == 8
        if method == "lhs":  # one point in each of the 8 strata
            assert sorted(int((t - 51.65) / 0.15 * 8) for t in tips) == list(range(8))
        c = parse_spec(text.replace("seed = 3", "seed = 4"), "t", tmp_path)
        assert [p.values for p in c.points] != [p.values for p in a.points]


def test_report_has_heat_map_and_responses(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    spec = spec_file(
        tmp_path,
        '[vary]\n"wave_generator.deformation_coefficient" = [1.0, 1.05]\n'
        '"cup.cup_length_mm" = [60.0, 80.0]\n'
        '[collect]\nfields = ["meshing_zone_deg"]\nchecks = false\n',
    )
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out), "--workers", "1"]) == 0
    html = (out / "report.html").read_text()
    assert html.count("<img class='figure'") == 3  # two responses and the heat map
    assert (out / "plots" / "heatmap.png").stat().st_size > 10_000
    manifest = json.loads((out / "manifest.json").read_text())
    listed = {f["path"] for f in manifest["files"]}
    assert {"results.parquet", "results.csv", "report.html", "spec.toml"} <= listed
    assert not any(p.startswith(JOURNAL_DIR) for p in listed)
    rows = read_table(out / "results.parquet")
    # feasible: no interference anywhere (checks off: the checks do not count)
    assert [r["feasible"] for r in rows] == [not r["interference"] for r in rows]
    assert os.path.exists(out / "plots" / "response-cup-cup-length-mm.svg")


def test_command_module_imports_no_sweep_engine():
    code = (
        "import sys, strainwave.cli as c; c.build_parser(); "
        "bad = [m for m in sys.modules if m.split('.')[0] in ('dask', 'distributed', 'pyarrow', "
        "'pymoo', 'matplotlib')]; print(bad); sys.exit(1 if bad else 0)"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr


def test_built_in_specs_and_studies_parse():
    from strainwave.sweep.optimize import load_study
    from strainwave.sweep.spec import example_names, load_spec

    assert example_names() == ["seed-L80-compensation", "seed-L80-grid", "seed-L80-threshold"]
    assert example_names("optimize") == [
        "seed-L50",
        "seed-L50-relief",
        "seed-L80",
        "seed-L80-relief",
    ]
    comp = load_spec(None, "seed-L80-compensation")
    assert [p.values["cup.compensation"] for p in comp.points] == [
        "circular_spline",
        "flexspline_shift",
        "none",
    ]
    grid = load_spec(None, "seed-L80-grid")
    assert len(grid.points) == 15 and all(p.error is None for p in grid.points)
    thr = load_spec(None, "seed-L80-threshold")
    assert [p.values["analysis.backlash_threshold_um"] for p in thr.points] == [0.5, 1.0, 2.0, 5.0]
    for name in ("seed-L80", "seed-L50", "seed-L80-relief", "seed-L50-relief"):
        s = load_study(None, name)
        assert s.base_label == name.removesuffix("-relief")
        assert s.constraints["interference"] is False


def test_variant_fields_are_computed_only_when_collected():
    """A row skips the FS-shift variant unless a ``variants.*`` field is collected; the
    other columns are the same either way (the variant is computed beside the design)."""
    from strainwave.io.canonical import params_to_dict
    from strainwave.io.config import load_preset
    from strainwave.sweep.worker import DEFAULT_FIELDS, evaluate

    d = params_to_dict(load_preset("seed-L50"))
    plain = evaluate(d, DEFAULT_FIELDS)
    field = "variants.flexspline_shift.meshing_zone_deg"
    full = evaluate(d, (*DEFAULT_FIELDS, field))
    want = result_to_dict(design(load_preset("seed-L50")))
    assert full[field] == want["variants"]["flexspline_shift"]["meshing_zone_deg"] > 0
    assert field not in plain
    assert {k: full[k] for k in plain} == plain
