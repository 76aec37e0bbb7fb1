"""Physics invariants of every result (issue 8): the checker itself, the DCTA space read where
its flank exists, rounding-level stability of the conjugate CS, the resource guard, and
random designs near every preset (hypothesis) that must design and satisfy the invariants."""

import dataclasses
import json
import math
import time
import tracemalloc

import jsonschema
import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from strainwave import DesignError, InputError, design, load_preset
from strainwave.analysis.backlash import CircularSplineProfile
from strainwave.analysis.budget import BASE_BYTES, check_budget, estimate
from strainwave.analysis.invariants import check_invariants
from strainwave.cli import main
from strainwave.conjugate.cs_profile import merge_nodes
from strainwave.conjugate.swept import ConjugateProfile
from strainwave.io.config import loads_config, preset_names, preset_text
from strainwave.io.results import dumps_result, results_schema


def _independent(r) -> None:
    """Re-check a few invariants without the checker: finite, 0 < theta2 < pi/z2 where read in
    the flank, an open space at every radius of the flank, space width > 0."""
    z2 = r.geometry.z2
    for s in [*r.sections, r.planar]:
        prof = s.profile
        ra, rf = prof.tip_radius, prof.root_radius
        assert math.isfinite(s.space_width) and s.space_width > 0 and math.isfinite(s.x2)
        assert math.isfinite(ra) and math.isfinite(rf) and ra < rf
        radii = np.linspace(ra, rf, 101)
        for side in (1, -1):
            th = prof.theta2(side)
            assert math.isfinite(th)
            r_ref = getattr(prof, "reference_radius", r.geometry.r2)
            if ra <= r_ref <= rf:
                assert 0 < th < math.pi / z2
            eta = prof.half_angle(radii, side)
            assert np.all(np.isfinite(eta)) and np.all(eta > 0) and np.all(eta < math.pi / z2)
    half = math.pi / r.geometry.wave_count
    for s in r.sections:
        for fa in [*s.flanks.values(), *s.planar_flanks.values()]:
            assert not np.isnan(fa.backlash).any()
            if np.isfinite(fa.backlash).any():
                assert math.isfinite(fa.min_backlash)
            for lo, hi in fa.mesh_intervals + fa.interference_intervals:
                assert -half - 1e-12 <= lo <= hi <= half + 1e-12


# --- the checker ------------------------------------------------------------------------------


def test_seed_and_dcta_results_satisfy_the_invariants(seed80, dcta):
    for r in (seed80, dcta):
        check_invariants(r)
        _independent(r)


def _with_section(r, k, **changes):
    secs = list(r.sections)
    secs[k - 1] = dataclasses.replace(secs[k - 1], **changes)
    return dataclasses.replace(r, sections=secs)


def test_a_violated_invariant_is_a_design_error_naming_section_and_quantity(seed80, dcta):
    c = dcta.section(3).profile  # theta2 is read inside the flank: checked as such
    shift = math.radians(-741713.0) - c.theta2(-1)
    wild = dataclasses.replace(c, eta_left=c.eta_left + shift)
    with pytest.raises(DesignError, match=r"^section 3: theta2 of the left flank = -741713 deg "
                       r"is outside \(0, 1\.76471\) deg"):  # fmt: skip
        check_invariants(_with_section(dcta, 3, profile=wild))
    p = seed80.section(3).profile  # an involute CS read on the pitch circle below its flank
    bad = CircularSplineProfile(
        p.theta2_right, math.radians(-741713.0), p.tip_radius, p.root_radius, p.base_radius,
        p.pressure_angle,
    )  # fmt: skip
    with pytest.raises(DesignError, match=r"^section 3: the half angle of the left flank at "
                       r"radius 51\.7076 mm = -74171\d deg is outside \(0, 0\.89"):  # fmt: skip
        check_invariants(_with_section(seed80, 3, profile=bad))
    with pytest.raises(DesignError, match=r"^section 2: space width = nan mm is not a finite"):
        check_invariants(_with_section(seed80, 2, space_width=math.nan))
    with pytest.raises(DesignError, match=r"^section 4: x2 = inf is not a finite"):
        check_invariants(_with_section(seed80, 4, x2=math.inf))
    fa = seed80.section(1).flanks[1]
    j = fa.backlash.copy()
    j[10] = math.nan
    with pytest.raises(DesignError, match=r"^section 1: the backlash of the right flank has NaN"):
        flanks = {1: dataclasses.replace(fa, backlash=j), -1: seed80.section(1).flanks[-1]}
        check_invariants(_with_section(seed80, 1, flanks=flanks))
    out = dataclasses.replace(fa, mesh_intervals=[(0.1, 1.7)])  # beyond pi/2
    with pytest.raises(DesignError, match=r"^section 5: mesh interval of the right flank"):
        flanks = {1: out, -1: seed80.section(5).flanks[-1]}
        check_invariants(_with_section(seed80, 5, flanks=flanks))
    # a CS root circle beyond the radius where the two involutes cross: the space is closed
    closed = dataclasses.replace(p, root_radius=p.root_radius + 3.0)
    with pytest.raises(DesignError, match=r"^section 6: the half angle of the right flank at"):
        check_invariants(_with_section(seed80, 6, profile=closed))
    with pytest.raises(DesignError, match=r"^planar design \(section 5 profile\): the half an"):
        check_invariants(dataclasses.replace(seed80, planar=dataclasses.replace(
            seed80.planar, profile=bad)))  # fmt: skip


def test_conjugate_reference_circle_is_the_pitch_circle_when_inside_the_flank():
    r = np.linspace(10.0, 11.0, 11)
    eta = 0.01 - 0.001 * (r - 10.0)

    def prof(pitch):
        return ConjugateProfile(r, eta, eta, 10.0, 11.0, pitch, math.radians(20))

    assert prof(10.5).reference_radius == 10.5
    assert prof(10.3).reference_radius == 10.3
    assert prof(9.0).reference_radius == 10.25  # below the flank: the middle half's lower end
    assert prof(12.0).reference_radius == 10.75
    assert prof(9.0).theta2(1) == pytest.approx(0.01 - 0.001 * 0.25, abs=1e-15)


# --- DCTA with a large FS profile shift -------------------------------------------------------

CHEAP_DCTA = "flank_samples = 120\nbacklash_step_deg = 0.5\n"


def _dcta_variant(extra_gear: str, sections: int = 2) -> str:
    text = preset_text("dcta-100-102")
    text = text.replace("rim_thickness_mm = 0.5\n", "rim_thickness_mm = 0.5\n" + extra_gear)
    text = text.replace("section_count = 5", f"section_count = {sections}")
    return text.replace('kinematics = "first_order"\n', 'kinematics = "first_order"\n' + CHEAP_DCTA)


def test_dcta_with_profile_shift_3_reads_theta2_inside_the_flank(tmp_path, capsys):
    """Once printed theta2 = -741713 deg with exit 0 (the pitch circle, 25.5 mm, lies below the
    CS tip circle, 26.7 mm: the flank was extrapolated).  Now it designs with theta2 read on a
    circle inside the flank and inside (0, pi/z2), or is a named DesignError (exit 3)."""
    cfg = tmp_path / "dcta_x3.toml"
    cfg.write_text(_dcta_variant("profile_shift_flexspline = 3\n"))
    code = main(["design", str(cfg), "--out", str(tmp_path / "out"), "--no-bundle"])
    err = capsys.readouterr().err
    assert code in (0, 3), err
    if code == 3:
        assert "section" in err and "Traceback" not in err
        return
    data = json.loads((tmp_path / "out" / "results.json").read_text())
    jsonschema.validate(data, results_schema())
    for s in data["sections"]:
        for key in ("theta2_deg", "theta2_left_deg"):
            assert 0 < s[key] < 180 / 102
        assert s["space_width_mm"] > 0
    r = design(loads_config(cfg.read_text()))
    for s in r.sections:
        ra, rf = s.profile.tip_radius, s.profile.root_radius
        assert r.geometry.r2 < ra  # the pitch circle is outside the flank ...
        assert ra < s.profile.reference_radius < rf  # ... theta2 is read inside it
    _independent(r)


# --- rounding-level stability of the conjugate CS ---------------------------------------------


def test_merge_nodes_is_order_independent_and_merges_rounding_duplicates():
    r = np.array([1.0, 2.0, 2.0 + 3.6e-15, 3.0, 2.0 - 1e-15])
    e = np.array([0.1, 0.2, 0.2 + 1e-16, 0.3, 0.2])
    a = merge_nodes(r, e)
    b = merge_nodes(r[::-1], e[::-1])
    assert a[0].size == 3
    np.testing.assert_allclose(a[0], b[0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(a[1], b[1], rtol=0, atol=1e-15)
    assert merge_nodes(np.array([1.0, 1.0 + 2e-9]))[0].size == 2  # real nodes stay


def _worst(ra, rb):
    w = {"theta2": 0.0, "min backlash": 0.0, "mesh intervals": 0.0}
    for sa, sb in zip(ra.sections, rb.sections, strict=True):
        for side in (1, -1):
            d = abs(sa.profile.theta2(side) - sb.profile.theta2(side)) * sa.profile.root_radius
            w["theta2"] = max(w["theta2"], d)
            for kind in ("flanks", "planar_flanks"):
                fa, fb = getattr(sa, kind)[side], getattr(sb, kind)[side]
                w["min backlash"] = max(w["min backlash"], abs(fa.min_backlash - fb.min_backlash))
                if len(fa.mesh_intervals) != len(fb.mesh_intervals):
                    w["mesh intervals"] = math.inf
                    continue
                for x, y in zip(fa.mesh_intervals, fb.mesh_intervals, strict=True):
                    d = max(abs(x[0] - y[0]), abs(x[1] - y[1])) * sa.profile.root_radius
                    w["mesh intervals"] = max(w["mesh intervals"], d)
    return w


def _perturbed(p, eps):
    return dataclasses.replace(
        p, gear=dataclasses.replace(p.gear, module=p.gear.module * (1 + eps))
    )


def test_cheap_dcta_results_do_not_move_under_a_1e_15_perturbation():
    """Two sections, cheap sampling: before the node merge theta2 moved 1.4e-3 um here."""
    p = loads_config(_dcta_variant(""))
    w = _worst(design(p), design(_perturbed(p, 1e-15)))
    print(
        "cheap DCTA, module x (1 + 1e-15): "
        + ", ".join(f"{k} {v * 1e3:.2g} um" for k, v in w.items())
    )
    assert all(v * 1e3 <= 1e-6 for v in w.values()), w


@pytest.mark.slow
def test_dcta_results_do_not_move_under_a_1e_15_perturbation(dcta):
    """module x (1 + 1e-15) moves no theta2, min backlash or mesh interval of the DCTA preset by
    more than 1e-6 um (before the node merge: 9e-4 um, 0.17 um, and a mesh run came and went)."""
    p = dcta.params
    for eps in (1e-15, -1e-15):
        w = _worst(dcta, design(_perturbed(p, eps)))
        print(
            f"module x (1 {eps:+.0e}): " + ", ".join(f"{k} {v * 1e3:.2g} um" for k, v in w.items())
        )
        assert all(v * 1e3 <= 1e-6 for v in w.values()), w


# --- resource guard ---------------------------------------------------------------------------


def _settings(name, step_deg, samples, sections=None):
    p = load_preset(name)
    p = dataclasses.replace(
        p,
        analysis=dataclasses.replace(
            p.analysis, backlash_step=math.radians(step_deg), flank_samples=samples
        ),
    )
    if sections:
        p = dataclasses.replace(
            p, cup=dataclasses.replace(p.cup, section_count=sections, reference_section=None)
        )
    return p


def test_a_design_too_large_for_memory_is_refused_before_computing(monkeypatch, tmp_path, capsys):
    monkeypatch.delenv("STRAINWAVE_MEMORY_LIMIT_GB", raising=False)
    # the finest grid and the densest flanks the inputs allow: a conjugate (DCTA) CS needs its
    # swept boundary over every position (an involute design's backlash maps go in blocks and
    # stay near 0.3 GB even here)
    p = _settings("dcta-100-102", 0.001, 2000)
    t = time.perf_counter()
    with pytest.raises(InputError) as exc:
        design(p)
    assert time.perf_counter() - t < 1.0
    msg = str(exc.value)
    assert msg.startswith(
        "analysis.backlash_step_deg: 0.001 deg with analysis.flank_samples = 2000"
    )
    assert "GB of memory" in msg and "limit 2 GB" in msg and "STRAINWAVE_MEMORY_LIMIT_GB" in msg
    points, need = estimate(p)
    assert need > 10 * 2**30 and points > 1e9
    # the CLI: exit 2 with the one-line message, before any computation
    cfg = tmp_path / "big.toml"
    finest = "[analysis]\nbacklash_step_deg = 0.001\nflank_samples = 2000\n"
    cfg.write_text(preset_text("dcta-100-102").replace("[analysis]\n", finest))
    t = time.perf_counter()
    assert main(["design", str(cfg), "--out", str(tmp_path / "o"), "--no-bundle"]) == 2
    assert time.perf_counter() - t < 1.0
    assert "need" in capsys.readouterr().err
    # the limit is a setting: the environment variable and the keyword of design()
    monkeypatch.setenv("STRAINWAVE_MEMORY_LIMIT_GB", "64")
    assert check_budget(p)[1] == need  # accepted (not computed here)
    monkeypatch.setenv("STRAINWAVE_MEMORY_LIMIT_GB", "lots")
    with pytest.raises(InputError, match="STRAINWAVE_MEMORY_LIMIT_GB: must be a number"):
        check_budget(p)
    monkeypatch.delenv("STRAINWAVE_MEMORY_LIMIT_GB")
    with pytest.raises(InputError, match=r"limit 0\.01 GB"):
        design(load_preset("seed-L80"), memory_limit_gb=0.01)
    assert estimate(_settings("seed-L80", 0.001, 2000))[1] < 0.5 * 2**30


@pytest.mark.parametrize("name", preset_names())
def test_every_preset_is_within_the_default_budget(name, monkeypatch):
    monkeypatch.delenv("STRAINWAVE_MEMORY_LIMIT_GB", raising=False)
    points, need = check_budget(load_preset(name))
    assert 0 < need < 2**30 and points > 0


def test_memory_estimate_matches_the_measured_peak():
    """The estimated array peak against tracemalloc's (numpy reports its buffers to it); the
    calibration figures are in strainwave.analysis.budget."""
    p = _settings("seed-L80", 0.02, 200, sections=2)
    tracemalloc.start()
    try:
        design(p)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    est = estimate(p)[1] - BASE_BYTES
    print(f"estimated array peak {est / 2**20:.1f} MB, measured {peak / 2**20:.1f} MB")
    assert 0.7 <= peak / est <= 1.5


# --- random designs near every preset ---------------------------------------------------------

OUTCOMES = {"designed": 0, "design_error": 0}
WG_KEYS = {
    "cos2": "",
    "four_roller": "installation_angle_deg = {angle}\n",
    "elliptical_cam": "bearing_thickness_mm = {bearing}\n",
    "two_disc": "wrap_angle_deg = {angle}\n",
}


@st.composite
def designs(draw):
    """TOML of a design inside the valid region around the presets.

    Involute: z1 in [80, 300]; the profile shift is kept below where the default CS root circle
    closes the space (x1 <= 2.5 for z1 >= 130, <= 1.6 below); w0* in [1.05, 1.25] and face
    width <= 20 % of the cup, so that straight coning keeps w0* >= 0.93 in every section.
    DCTA (the preset's tooth, cheap sampling): z1 in [80, 140], x1 in [0, 0.5], w0* in
    [0.95, 1.15], 2 sections.
    """
    dcta = draw(st.integers(0, 7)) == 0
    shape = draw(st.sampled_from(["cos2", "four_roller", "elliptical_cam", "two_disc"]))
    kin = draw(st.sampled_from(["first_order", "exact"]))
    coning = draw(st.sampled_from(["straight", "none", "table"]))
    module = draw(st.floats(0.3, 0.8) if dcta else st.floats(0.2, 1.0))
    if dcta:
        z1 = 2 * draw(st.integers(40, 70))
        x1 = draw(st.floats(0.0, 0.5))
        w0s = draw(st.floats(0.95, 1.15))
        n = 2
    else:
        # two-disc cams below z1 ~ 82 w0* crash (TWO_DISC_SMALL_Z1 below): kept out until fixed
        z1 = 2 * draw(st.integers(55 if shape == "two_disc" else 40, 150))
        x1 = draw(st.floats(0.0, 2.5 if z1 >= 130 else 1.6))
        w0s = draw(st.floats(1.05, 1.25))
        n = draw(st.integers(2, 5))
    tip = draw(st.floats(0.0, 0.4))
    length = draw(st.floats(20.0, 120.0))
    width = length * draw(st.floats(0.05, 0.2))
    wg = WG_KEYS[shape].format(angle=draw(st.floats(20.0, 40.0)), bearing=draw(st.floats(2.0, 4.0)))
    if dcta:
        gear = preset_text("dcta-100-102").split("[gear]\n")[1].split("[wave_generator]")[0]
        gear = (
            gear.replace("tooth_count_flexspline = 100", f"tooth_count_flexspline = {z1}")
            .replace("tooth_count_circular_spline = 102", f"tooth_count_circular_spline = {z1 + 2}")
            .replace("module_mm = 0.5", f"module_mm = {module}")
            .replace("rim_thickness_mm = 0.5", f"rim_thickness_mm = {module}\n"
                     f"profile_shift_flexspline = {x1}")
        )  # fmt: skip
        sampling = "backlash_step_deg = 0.5\nflank_samples = 120\n"
    else:
        gear = (
            f"tooth_count_flexspline = {z1}\ntooth_count_circular_spline = {z1 + 2}\n"
            f"module_mm = {module}\nprofile_shift_flexspline = {x1}\n"
            f"tip_reduction_coefficient = {tip}\nrim_thickness_mm = {module}\n"
        )
        sampling = "backlash_step_deg = 0.2\nflank_samples = 24\n"
    text = (
        f'[gear]\n{gear}\n[wave_generator]\nshape = "{shape}"\n'
        f"deformation_coefficient = {w0s}\n{wg}"
        f"[cup]\ncup_length_mm = {length}\nface_width_mm = {width}\nsection_count = {n}\n"
        f'coning = "{coning}"\n'
        f'[analysis]\nkinematics = "{kin}"\n{sampling}'
    )
    if coning == "table":
        w = w0s * module
        lo, mid = length - width, length - width / 2
        text += (
            f"[cup.coning_table]\nposition_mm = [{lo}, {length}]\n"
            f"w0_mm = [{w * lo / mid}, {w * length / mid}]\n"
        )
    return ("dcta" if dcta else "involute", shape, kin, coning), text


@settings(
    max_examples=25,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(designs())
def test_random_valid_designs_satisfy_the_invariants(case):
    (form, shape, kin, coning), text = case
    p = loads_config(text)
    event(f"{form}")
    try:
        r = design(p)
    except DesignError as exc:
        OUTCOMES["design_error"] += 1
        event("DesignError")
        assert str(exc).startswith("section") or "planar" in str(exc), str(exc)
        return
    OUTCOMES["designed"] += 1
    check_invariants(r)
    _independent(r)
    data = json.loads(dumps_result(r))  # allow_nan=False: raises on NaN / inf
    jsonschema.validate(data, results_schema())
    for s in data["sections"]:
        assert math.isfinite(s["theta2_deg"]) and s["space_width_mm"] > 0


TWO_DISC_SMALL_Z1 = """[gear]
tooth_count_flexspline = 80
tooth_count_circular_spline = 82
module_mm = 1.0
rim_thickness_mm = 1.0
[wave_generator]
shape = "two_disc"
deformation_coefficient = 1.25
wrap_angle_deg = 25.0
[cup]
cup_length_mm = 20.0
face_width_mm = 2.5
section_count = 2
[analysis]
backlash_step_deg = 0.2
flank_samples = 24
"""


def test_two_disc_cam_of_a_small_gear_designs_or_is_a_named_error():
    """Found by the hypothesis test: the disc-radius bracket used to start where the disc
    eccentricity exceeds the disc radius (sqrt of a negative number, a generic ValueError)."""
    try:
        r = design(loads_config(TWO_DISC_SMALL_Z1))
    except (DesignError, InputError) as exc:
        assert "wave_generator." in str(exc) or "section" in str(exc)
    else:
        check_invariants(r)


def test_random_valid_designs_mostly_design():
    """Runs after the hypothesis test (file order): >= 90 % of its examples designed."""
    total = OUTCOMES["designed"] + OUTCOMES["design_error"]
    if total == 0:
        pytest.skip("the hypothesis test did not run in this session")
    rate = OUTCOMES["design_error"] / total
    print(
        f"random designs: {OUTCOMES['designed']} of {total} designed, DesignError rate {rate:.0%}"
    )
    assert rate <= 0.10, OUTCOMES
