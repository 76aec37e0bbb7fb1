"""Built-in verification cases: each compares a computed figure with an answer known
independently of the solver (closed form, rigid-gear special case, brute force, the paper).

``strainwave verify`` prints them; the tests assert them.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..design import design
from ..io.config import load_preset
from ..kinematics.shapes import FourRollerShape, four_roller_series
from .references import (
    dcta_reciprocity,
    envelope_vs_brute_force,
    regenerate_flexspline,
    rigid_pair_case,
    swept_boundary,
)

__all__ = [
    "CaseResult",
    "CASES",
    "run_all",
    "rigid_pair_case",
    "swept_boundary",
    "envelope_vs_brute_force",
    "regenerate_flexspline",
    "dcta_reciprocity",
]


@dataclass(frozen=True)
class CaseResult:
    """One verification: ``value`` must be ``<= tolerance`` (both in ``unit``)."""

    name: str
    value: float
    tolerance: float
    unit: str
    detail: str = ""

    @property
    def passed(self) -> bool:
        """True when the value is within the tolerance."""
        return bool(abs(self.value) <= self.tolerance)


def _case_rigid() -> list[CaseResult]:
    dx2, dist, _ = rigid_pair_case(load_preset("seed-L80"))
    return [
        CaseResult("rigid pair: |x2 - x1|", dx2, 1e-9, "1"),
        CaseResult("rigid pair: envelope to involute x2 = x1", dist * 1e3, 1e-4, "um"),
    ]


def _case_brute() -> list[CaseResult]:
    dev, n = envelope_vs_brute_force()
    return [
        CaseResult(
            "envelope vs swept boundary (20000 positions), seed-L80 section 5",
            dev * 1e3,
            0.01,
            "um",
            f"{n} points on the active CS flank",
        )
    ]


def _case_four_roller() -> list[CaseResult]:
    phi = np.linspace(0, math.pi, 721)
    beta = math.radians(30)
    closed = FourRollerShape(beta).value(phi)
    series = four_roller_series(phi, beta)
    ref = {0: 1.0, 30: 0.5691, 45: 0.0390, 90: -1.0879}
    worst = max(abs(float(FourRollerShape(beta).value(np.radians(a))) - v) for a, v in ref.items())
    return [
        CaseResult(
            "four-roller closed form vs Fourier series",
            float(np.max(np.abs(closed - series))),
            1e-6,
            "1",
            "series truncated at n = 8000 (error ~ n^-3)",
        ),
        CaseResult(
            "four-roller beta = 30 deg vs reference table (0/30/45/90 deg)", worst, 5e-5, "1"
        ),
    ]


_PAPER = {
    ("seed-L80", 1): (1.0786, 1.9013),
    ("seed-L80", 5): (1.0659, 1.8790),
    ("seed-L80", 9): (1.0551, 1.8600),
    ("seed-L50", 1): (1.0873, 1.9167),
}


def _case_paper() -> list[CaseResult]:
    out = []
    cache = {}
    for (preset, sec), (th, e2) in _PAPER.items():
        if preset not in cache:
            cache[preset] = design(load_preset(preset))
        s = cache[preset].section(sec)
        out.append(
            CaseResult(
                f"{preset} section {sec}: theta2 vs paper {th} deg",
                math.degrees(s.theta2) - th,
                0.0007,
                "deg",
            )
        )
        out.append(
            CaseResult(
                f"{preset} section {sec}: space width vs paper {e2} mm",
                (s.space_width - e2) * 1e3,
                1.5,
                "um",
            )
        )
    return out


def _case_dcta() -> list[CaseResult]:
    dev_env, dev_fs, n = dcta_reciprocity()
    return [
        CaseResult(
            "DCTA envelope vs swept boundary (20000 positions), dcta-100-102 section 3",
            dev_env * 1e3,
            0.01,
            "um",
            f"{n} points",
        ),
        CaseResult(
            "DCTA reciprocity: FS regenerated from the CS by the inverse motion",
            dev_fs * 1e3,
            0.01,
            "um",
            f"{n} points on the active flank",
        ),
    ]


def _case_cams() -> list[CaseResult]:
    from ..kinematics.cams import EllipticalCamCurve, TwoDiscShape

    g = load_preset("seed-L80").gear.geometry
    cam = EllipticalCamCurve(g.neutral_radius, 0.5, 3.0 + (g.rf1 - g.neutral_radius))
    wmin, wmax = cam.radial_displacement_range()
    disc = TwoDiscShape(0.5, g.neutral_radius, math.radians(30))
    gam = np.array([disc.gamma])
    jumps = max(
        abs(float(disc._disc(gam, k, disc._rc)[0] - disc._free(gam, k)[0])) for k in range(3)
    )
    return [
        CaseResult(
            "elliptical cam: neutral-line length vs 2 pi r_m (relative)",
            cam.length_excess,
            1e-9,
            "1",
        ),
        CaseResult(
            "elliptical cam: major-axis displacement vs w0 = 0.5 mm", (wmax - 0.5) * 1e3, 1e-6, "um"
        ),
        CaseResult("two-disc cam: jump of w, w', w'' at the wrap limit", jumps, 1e-9, "mm, rad"),
    ]


def _case_measured() -> list[CaseResult]:
    a = design(load_preset("seed-L80"))
    b = design(load_preset("seed-L80-measured"))
    d = max(
        abs(math.degrees(x.theta2 - y.theta2)) for x, y in zip(a.sections, b.sections, strict=True)
    )
    return [
        CaseResult(
            "measured data (cos 2phi samples, 2 deg) vs cos 2phi: theta2",
            d,
            1e-5,
            "deg",
            "cubic-spline interpolation error ~1e-7 mm",
        )
    ]


CASES: dict[str, Callable[[], list[CaseResult]]] = {
    "rigid": _case_rigid,
    "brute_force": _case_brute,
    "four_roller": _case_four_roller,
    "paper": _case_paper,
    "dcta": _case_dcta,
    "cams": _case_cams,
    "measured": _case_measured,
}


def run_all() -> list[CaseResult]:
    """Run every verification case."""
    out: list[CaseResult] = []
    for fn in CASES.values():
        out.extend(fn())
    return out
