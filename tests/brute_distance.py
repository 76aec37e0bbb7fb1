"""A brute-force distance between an FS flank and a CS flank ``eta(R)``, independent of the
backlash kernel, the CAD splines and :func:`strainwave.cad.checks.design_distance` (shared by
the tests that check those against it)."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from strainwave.conventions import FloatArray

#: ``t -> (r, a)``: the FS flank points at the flank parameters ``t`` in polar form about the
#: CS space's axis (mm, rad; ``a`` not yet multiplied by the flank side)
PolarFlank = Callable[[FloatArray], tuple[FloatArray, FloatArray]]


def flank_distance(
    fs_points: PolarFlank,
    t_min: float,
    t_max: float,
    prof: object,
    side: int,
    within_cs_radii: bool = False,
) -> float:
    """mm: the smallest distance of the FS flank to the CS flank of ``prof`` on ``side``: 4001
    FS points (uniform in the flank parameter, both ends included) against CS points at 0.5 um
    radius steps within 20 um of each FS point's radius, then 401 FS points around the best one
    against CS points at 1 nm steps around the best pair (the CS flank turns like
    ``sqrt(R_top - R)`` at the top of a swept boundary, where 0.5 um steps leave gaps of
    0.3 um along it).  ``within_cs_radii``: only FS points between the CS tip and root circles
    (the flank clearance the backlash kernel measures)."""
    tip, root = prof.tip_radius, prof.root_radius  # type: ignore[attr-defined]

    def best(t: FloatArray, radii: Callable[[float], FloatArray]) -> tuple[float, float, float]:
        r, a = fs_points(t)
        out = (math.inf, 0.0, 0.0)
        for k in range(t.size):
            if within_cs_radii and not tip <= r[k] <= root:
                continue
            rr = radii(float(r[k]))
            rr = rr[(rr >= tip) & (rr <= root)]
            if rr.size == 0:
                continue
            ac = side * prof.half_angle(rr, side)  # type: ignore[attr-defined]
            # law of cosines: distance of two points given in polar coordinates
            d2 = r[k] ** 2 + rr**2 - 2 * r[k] * rr * np.cos(a[k] - ac)
            j = int(np.argmin(d2))
            d = math.sqrt(max(float(d2[j]), 0.0))
            if d < out[0]:
                out = (d, float(t[k]), float(rr[j]))
        return out

    t = np.linspace(t_min, t_max, 4001)
    dr = 5e-4
    d, tk, rk = best(t, lambda r: np.arange(r - 0.02, r + 0.02 + dr / 2, dr))
    h = t[1] - t[0]
    fine = np.linspace(max(t_min, tk - 2 * h), min(t_max, tk + 2 * h), 401)
    local = np.linspace(rk - 3 * dr, rk + 3 * dr, 3001)
    d_fine, _, _ = best(fine, lambda r: local)
    return min(d, d_fine)
