"""Issue 16: exact kinematics by default, and the spread of the two kinematics models reported
per section (results.json) and as a coded check, against the two models' own designs."""

import json
import math

import pytest

from strainwave import design, load_preset
from strainwave.io.config import loads_config, preset_text
from strainwave.io.results import dumps_result
from strainwave.report.checks import design_checks

MIN = "[gear]\ntooth_count_flexspline = 200\ntooth_count_circular_spline = 202\nmodule_mm = 0.5\n"


def test_a_file_without_the_key_gets_exact_kinematics():
    p = loads_config(MIN)
    assert p.analysis.kinematics.value == "exact"
    assert (
        loads_config(MIN + '[analysis]\nkinematics = "first_order"\n').analysis.kinematics.value
        == "first_order"
    )


@pytest.mark.parametrize("name", ["seed-L80", "seed-L50", "seed-L80-four-roller"])
def test_seed_presets_keep_the_papers_model_and_say_so(name):
    p = load_preset(name)
    assert p.analysis.kinematics.value == "first_order"
    assert any("first_order, the paper's model" in n for n in p.notes)


def _with(name: str, kin: str):
    text = preset_text(name)
    if "kinematics =" in text:
        text = text.replace('kinematics = "first_order"', f'kinematics = "{kin}"')
    else:
        text += f'\n[analysis]\nkinematics = "{kin}"\n'
    return design(loads_config(text, name, None))


@pytest.mark.parametrize(
    "name,lo,hi,status", [("seed-L80", 0.0, 0.5, "pass"), ("robot-ratio50", 1.5, 2.5, "warning")]
)
def test_spread_against_the_two_models_own_designs(name, lo, hi, status):
    """The spread is the flank shift rb2 |theta2_first_order - theta2_exact|, checked against two
    independent designs of the same drive, one with each model."""
    fo, ex = _with(name, "first_order"), _with(name, "exact")
    rb2 = ex.geometry.rb2
    for a, b in zip(fo.sections, ex.sections, strict=True):
        for side in (1, -1):
            shift = rb2 * abs(a.profile.theta2(side) - b.profile.theta2(side))
            # each design reports the other model: the same shift from either side
            assert abs(abs(b.kinematics_spread["shift"][side]) - shift) < 1e-9
            assert abs(abs(a.kinematics_spread["shift"][side]) - shift) < 1e-9
    far = ex.sections[-1]  # the diaphragm-end section
    assert lo <= far.kinematics_spread["spread"] * 1e3 <= hi
    check = next(c for c in design_checks(ex) if c.code == "SW-KIN-001")
    assert check.status == status
    assert f"in section {len(ex.sections)}; the design uses exact" in check.message


def test_results_json_reports_the_spread_per_section(preset_result):
    r = preset_result("robot-ratio50")
    d = json.loads(dumps_result(r))
    assert d["inputs"]["kinematics"] == "exact"
    s9 = d["sections"][-1]
    assert s9["kinematics_other"]["model"] == "first_order"
    assert math.isclose(
        s9["kinematics_spread_um"], r.sections[-1].kinematics_spread["spread"] * 1e3, abs_tol=1e-4
    )
    assert 1.5 <= s9["kinematics_spread_um"] <= 2.5
