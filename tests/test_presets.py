"""Every preset designs and writes a schema-valid results.json; the fit methods, the coning laws
``table`` / ``none`` and a three-wave drive (issue 8, "Tests that can fail")."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from strainwave.io.config import loads_config, preset_names, preset_text
from strainwave.io.results import dumps_result, results_schema

jsonschema = pytest.importorskip("jsonschema")

SEED = preset_text("seed-L80")


def _variant(text: str, *replacements: tuple[str, str], append: str = "") -> str:
    """The seed TOML with exact line replacements (each must occur once) and appended tables."""
    for old, new in replacements:
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    return text + append


def _design_text(text: str):
    from strainwave import design

    return design(loads_config(text))


# --- every preset ---------------------------------------------------------------------------


def test_the_presets_cover_every_tooth_form_and_wave_generator():
    names = preset_names()
    assert {"seed-L80", "seed-L50", "csf20-like", "dcta-100-102"} <= set(names)
    assert {"seed-L80-elliptical-cam", "seed-L80-two-disc", "seed-L80-four-roller"} <= set(names)
    assert "seed-L80-measured" in names


# DCTA takes ~14 s to design; the quick run designs it once already (its own tests)
PRESETS = [
    pytest.param(n, marks=pytest.mark.slow) if n.startswith("dcta") else n for n in preset_names()
]


@pytest.mark.parametrize("name", PRESETS)
def test_every_preset_designs_and_its_results_json_is_schema_valid(name, preset_result):
    r = preset_result(name)
    text = dumps_result(r)  # allow_nan=False: a NaN or inf would raise here
    data = json.loads(text)
    jsonschema.Draft202012Validator.check_schema(results_schema())
    jsonschema.validate(data, results_schema(), cls=jsonschema.Draft202012Validator)
    assert len(data["sections"]) == len(r.sections) == r.params.cup.section_count
    for s in r.sections:
        assert s.theta2 > 0 and math.isfinite(s.theta2)  # on the pitch circle (may exceed pi/z2)
        assert s.space_width > 0
        for side in (1, -1):
            assert math.isfinite(s.flanks[side].min_backlash)
            assert s.flanks[side].mesh_interval is not None


def test_a_result_missing_a_required_key_fails_the_schema(seed80):
    """The schema is not vacuous: dropping a section's required key is caught."""
    data = json.loads(dumps_result(seed80))
    schema = results_schema()
    required = schema["properties"]["sections"]["items"].get("required") or []
    if not required:  # sections resolved through $defs
        ref = schema["properties"]["sections"]["items"]["$ref"].split("/")[-1]
        required = schema["$defs"][ref]["required"]
    del data["sections"][0][required[0]]
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(data, schema, cls=jsonschema.Draft202012Validator)


# --- fit method -----------------------------------------------------------------------------


def test_least_squares_fit_against_unilateral(seed80):
    """Least squares puts theta2 at the (radius-weighted) mean of the half angles the conjugate
    points need; the unilateral fit at their maximum (no interference, one touching point).
    So per flank: the least-squares RMS residual is not larger, its theta2 is smaller, its
    deviations take both signs with comparable extremes, and the unilateral deviations are all
    >= 0 with a zero."""
    ls = _design_text(_variant(SEED, ('fit_method = "unilateral"', 'fit_method = "least_squares"')))
    for su, sl in zip(seed80.sections, ls.sections, strict=True):
        for side in (1, -1):
            fu, fl = su.fit[side], sl.fit[side]
            assert fl.rms_deviation <= fu.rms_deviation
            assert fl.theta2 < fu.theta2
            assert fu.deviation.min() == pytest.approx(0.0, abs=1e-15)
            assert fu.deviation.min() >= -1e-15
            pos, neg = fl.deviation.max(), -fl.deviation.min()
            assert pos > 0 and neg > 0
            assert 1 / 3 < pos / neg < 3  # symmetric-ish: neither side dominates 3:1
            assert fl.max_deviation <= fu.max_deviation


# --- coning laws ----------------------------------------------------------------------------


def test_coning_table_equal_to_the_straight_law_gives_the_straight_theta2(seed80):
    """A table on the straight law's line w0 = c l (any c: the table is rescaled to the
    reference section's w0) reproduces the straight-law design to rounding; a table off that
    line (w0 = 0.04 + 0.0005 l: less coning) does not, and gives a smaller theta2 spread."""

    def with_table(positions: str, w0: str):
        return _design_text(
            _variant(
                SEED,
                ('coning = "straight"', 'coning = "table"'),
                append=f"\n[cup.coning_table]\nposition_mm = {positions}\nw0_mm = {w0}\n",
            )
        )

    straight = with_table("[40.0, 80.0]", "[0.04, 0.08]")
    for a, b in zip(seed80.sections, straight.sections, strict=True):
        assert b.w0 == pytest.approx(a.w0, rel=1e-12)
        assert b.theta2 == pytest.approx(a.theta2, abs=1e-9)
        assert b.profile.theta2_left == pytest.approx(a.profile.theta2_left, abs=1e-9)
    flatter = with_table("[0.0, 80.0]", "[0.04, 0.08]")
    spread = seed80.sections[0].theta2 - seed80.sections[-1].theta2
    spread_t = flatter.sections[0].theta2 - flatter.sections[-1].theta2
    assert 0 < spread_t < 0.75 * spread
    assert flatter.section(5).theta2 == pytest.approx(seed80.section(5).theta2, abs=1e-12)


def test_coning_none_gives_every_section_the_reference_theta2(seed80):
    r = _design_text(_variant(SEED, ('coning = "straight"', 'coning = "none"')))
    ref = r.sections[r.params.cup.reference_section - 1]
    assert ref.theta2 == pytest.approx(seed80.section(5).theta2, abs=1e-12)
    for s in r.sections:
        assert s.w0 == ref.w0
        assert s.theta2 == pytest.approx(ref.theta2, abs=1e-12)
        assert s.profile.theta2_left == pytest.approx(ref.profile.theta2_left, abs=1e-12)


# --- three waves ----------------------------------------------------------------------------

THREE_WAVE = _variant(
    preset_text("csf20-like"),
    ("tooth_count_circular_spline = 202", "tooth_count_circular_spline = 203\nwave_count = 3"),
    ("deformation_coefficient = 1.0", "deformation_coefficient = 1.3"),
)


def _three_wave_table() -> str:
    phi = np.arange(0.0, 120.0, 7.5)  # one wave period, 16 stations
    w = np.cos(3 * np.radians(phi))
    return _variant(
        THREE_WAVE,
        ('shape = "cos2"', 'shape = "table"'),
        append=(
            "\n[wave_generator.table]\n"
            f"phi_deg = [{', '.join(f'{x:.1f}' for x in phi)}]\n"
            f"w_rel = [{', '.join(f'{x:.15f}' for x in w)}]\n"
        ),
    )


@pytest.mark.parametrize("shape", ["cos", "table"])
def test_three_wave_cam_designs_with_finite_results(shape):
    """wave_count = 3, z2 - z1 = 3: the cos 3phi cam and the same cam as a shape table."""
    r = _design_text(THREE_WAVE if shape == "cos" else _three_wave_table())
    assert r.geometry.wave_count == 3
    assert r.phi.min() >= -math.pi / 3 - 1e-12 and r.phi.max() < math.pi / 3
    data = json.loads(dumps_result(r))
    jsonschema.validate(data, results_schema(), cls=jsonschema.Draft202012Validator)
    for s in r.sections:
        assert s.theta2 > 0 and math.isfinite(s.theta2)  # on the pitch circle (may exceed pi/z2)
        assert np.isfinite(s.space_width) and np.isfinite(s.x2)
        for side in (1, -1):
            fa = s.flanks[side]
            assert math.isfinite(fa.min_backlash) and fa.mesh_interval is not None
            lo, hi = fa.mesh_interval
            assert -math.pi / 3 <= lo <= hi <= math.pi / 3
        assert s.engaged_pairs["min"] > 0
    # three waves: every engaged-pair count is a multiple of the wave count
    assert r.engaged_pairs_spatial["min"] % 3 == 0 and r.engaged_pairs_spatial["max"] % 3 == 0
    theta = [s.theta2 for s in r.sections]
    assert all(b < a for a, b in zip(theta, theta[1:], strict=False))  # coning, as with 2 waves


def test_three_wave_table_cam_matches_the_cos_cam():
    """A 16-station table of cos 3phi is interpolated to nearly the analytic shape: theta2
    agrees within 1e-4 deg (measured 3.7e-5 deg; the spatial theta2 varies by 0.03 deg along
    the axis, so the bound is 300x tighter than the effect of the coning)."""
    a = _design_text(THREE_WAVE)
    b = _design_text(_three_wave_table())
    for sa, sb in zip(a.sections, b.sections, strict=True):
        assert math.degrees(abs(sa.theta2 - sb.theta2)) < 1e-4
