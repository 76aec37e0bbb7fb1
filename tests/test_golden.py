"""Regression pins: every preset, `strainwave verify` and the seed table agree with the figures
recorded before the issue-9 refactor (tests/data/golden/README.md says how they were made).

These guard the change of shape (field spec, thin pipeline): 1e-12 relative on every float.
They are not independent references; those are the closed-form and brute-force tests.
"""

import json
import math
from pathlib import Path

import pytest

DATA = Path(__file__).parent / "data" / "golden"
GOLD = json.loads((DATA / "presets_raw.json").read_text())


def _raw():
    # record.py runs its recording at import when executed as a script; import only `raw`
    src = (DATA / "record.py").read_text().split("names = sys.argv")[0]
    ns: dict = {}
    exec(compile(src, str(DATA / "record.py"), "exec"), ns)
    return ns["raw"]


# Backlash figures are differences of CS-frame coordinates of about 50 mm, whose own rounding
# is 7e-15 mm: since the backlash kernel evaluates in the tooth's axis frame (issue 11) they
# agree with the recording to 1e-12 mm (1e-9 um) absolute, not 1e-12 of their own size
# (a minimum backlash of 1e-8 mm at a conjugate contact).  Every other float: 1e-12 relative.
BACKLASH_ABS_MM = {"min_backlash": 1e-12, "backlash_finite_sum": 1e-12 * 3600}


def _compare(a, b, path="", abs_tol=1e-15):
    if isinstance(a, dict):
        assert set(a) == set(b), f"{path}: keys {sorted(set(a) ^ set(b))}"
        for k in a:
            _compare(a[k], b[k], f"{path}.{k}", BACKLASH_ABS_MM.get(k, abs_tol))
    elif isinstance(a, list):
        assert len(a) == len(b), f"{path}: length {len(a)} != {len(b)}"
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _compare(x, y, f"{path}[{i}]", abs_tol)
    elif isinstance(a, float) and isinstance(b, float):
        assert math.isclose(a, b, rel_tol=1e-12, abs_tol=abs_tol), f"{path}: {a!r} != {b!r}"
    else:
        assert a == b, f"{path}: {a!r} != {b!r}"


FAST = [n for n in GOLD if not n.startswith("dcta")]


@pytest.mark.parametrize("name", FAST)
def test_preset_figures_unchanged(name, preset_result):
    got = json.loads(json.dumps(_raw()(preset_result(name))))
    _compare(got, GOLD[name], name)


@pytest.mark.slow
@pytest.mark.parametrize("name", [n for n in GOLD if n.startswith("dcta")])
def test_dcta_figures_unchanged(name, preset_result):
    got = json.loads(json.dumps(_raw()(preset_result(name))))
    _compare(got, GOLD[name], name)


def test_seed_table_unchanged(tmp_path, capsys):
    from strainwave.cli import main

    assert (
        main(["design", "--example", "seed-L80", "--out", str(tmp_path / "o"), "--no-bundle"]) == 0
    )
    out = capsys.readouterr().out.splitlines()
    want = (DATA / "seed_table.txt").read_text().splitlines()
    # the last line names the output directory
    assert out[:-1] == want[:-1]


@pytest.mark.slow
def test_verify_output_unchanged(capsys):
    from strainwave.cli import main

    # `strainwave verify` passes every case (exit 0, no FAIL) and prints the recorded figures
    assert main(["verify"]) == 0
    out = capsys.readouterr().out
    assert "FAIL" not in out and "passed, 0 failed" in out
    assert out.splitlines() == (DATA / "verify.txt").read_text().splitlines()
