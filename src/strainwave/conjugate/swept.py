"""The CS flank as the conjugate itself (for non-involute FS teeth such as DCTA).

The zero-backlash CS flank at radius R is the boundary of the region swept by the FS flank:
``eta(R) = max over tooth positions of zeta_FS(R, phi)``.  Where the envelope exists this *is*
the envelope; beyond it the boundary is the path of the FS tip corner, which completes the
flank towards the CS root exactly as a generating cutter would.  Above the highest radius the
FS reaches, the flank continues radially to the root circle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import PchipInterpolator

from ..conventions import FloatArray
from ..errors import GeometryError
from ..kinematics.motion import tooth_to_cs, wg_angle
from ..kinematics.neutral_curve import NeutralCurve

__all__ = ["ConjugateProfile", "swept_flank"]


def swept_flank(
    curve: NeutralCurve,
    flank: object,
    z1: int,
    z2: int,
    radii: FloatArray,
    phi: FloatArray,
    flank_samples: int = 600,
) -> tuple[FloatArray, FloatArray]:
    """Boundary of the region swept by one FS flank at ``radii`` (CS frame, space 0).

    Returns ``(eta, reached)``: the largest angle towards the flank side reached at each radius
    (rad; refined by a parabola through the best sample and its neighbours in phi) and a mask
    of the radii the flank reaches at all.
    """
    radii = np.asarray(radii, dtype=float)
    z = _zeta_rows(curve, flank, z1, z2, phi, radii, flank_samples)
    best = np.argmax(z, axis=0)
    cols = np.arange(radii.size)
    eta = z[best, cols]
    reached = np.isfinite(eta)
    # refine each radius on finer local phi grids around its best sample (the maximum can sit
    # between samples, e.g. where only a narrow range of positions reaches that radius)
    phi_best = phi[best]
    width = float(np.max(np.diff(phi))) if phi.size > 1 else 1e-3
    for _ in range(3):
        offs = np.linspace(-width, width, 21)
        cand = phi_best[reached][:, None] + offs[None, :]  # (k, 21)
        zz = np.full(cand.shape, -np.inf)
        rr = radii[reached]
        for j in range(cand.shape[1]):
            zz[:, j] = _zeta_at(curve, flank, z1, z2, cand[:, j], rr, flank_samples)
        k = np.argmax(zz, axis=1)
        better = zz[np.arange(k.size), k]
        upd = better > eta[reached]
        idx = np.nonzero(reached)[0]
        eta[idx[upd]] = better[upd]
        phi_best[idx[upd]] = cand[np.arange(k.size), k][upd]
        width /= 10.0
    return eta, reached


def _transform(
    curve: NeutralCurve, flank: object, z1: int, z2: int, phi: FloatArray, flank_samples: int
) -> tuple[FloatArray, FloatArray]:
    side = flank.side  # type: ignore[attr-defined]
    t = flank.samples(flank_samples)  # type: ignore[attr-defined]
    frame = curve.frame(phi)
    phi_h = wg_angle(phi, z1, z2)
    x = tooth_to_cs(frame, phi_h, flank.points(t))  # type: ignore[attr-defined]
    r = np.hypot(x[..., 0], x[..., 1])
    centre = phi_h + frame.polar_angle
    space = np.round(centre * z2 / (2 * math.pi))
    zeta = (np.arctan2(x[..., 0], x[..., 1]) - (2 * math.pi / z2) * space[:, None]) * side
    if np.any(np.diff(r, axis=1) <= 0):
        raise GeometryError("the FS flank is not radially monotone in the CS frame")
    return r, zeta


def _zeta_rows(
    curve: NeutralCurve,
    flank: object,
    z1: int,
    z2: int,
    phi: FloatArray,
    radii: FloatArray,
    flank_samples: int,
) -> FloatArray:
    """(n_phi, n_radii) angle of the flank at each radius for each position (-inf: not reached)."""
    r, zeta = _transform(curve, flank, z1, z2, phi, flank_samples)
    return np.stack([_at_radii(r[i], zeta[i], radii) for i in range(phi.size)])


def _zeta_at(
    curve: NeutralCurve,
    flank: object,
    z1: int,
    z2: int,
    phi: FloatArray,
    radii: FloatArray,
    flank_samples: int,
) -> FloatArray:
    """Angle of the flank at ``radii[i]`` for position ``phi[i]`` (pairwise; -inf: not reached)."""
    r, zeta = _transform(curve, flank, z1, z2, phi, flank_samples)
    return np.array([_at_radii(r[i], zeta[i], radii[i : i + 1])[0] for i in range(phi.size)])


def _at_radii(r: FloatArray, zeta: FloatArray, radii: FloatArray) -> FloatArray:
    """The angle of one placed flank (radially increasing samples) at ``radii``; -inf where the
    flank does not reach."""
    out = np.full(radii.size, -np.inf)
    ok = (radii >= r[0]) & (radii <= r[-1])
    if ok.any():
        out[ok] = np.interp(radii[ok], r, zeta)
    return out


@dataclass(frozen=True)
class ConjugateProfile:
    """A CS tooth space whose flanks are smooth curves ``eta_side(R)`` (PCHIP through samples).

    Same interface as :class:`~strainwave.analysis.backlash.CircularSplineProfile`.
    """

    radii: FloatArray = field(repr=False)
    eta_right: FloatArray = field(repr=False)
    eta_left: FloatArray = field(repr=False)
    tip_radius: float
    root_radius: float
    pitch_radius: float
    pressure_angle: float
    base_radius: float = math.nan

    def _spline(self, side: int) -> PchipInterpolator:
        return PchipInterpolator(
            self.radii, self.eta_right if side > 0 else self.eta_left, extrapolate=True
        )

    def half_angle(self, radius: FloatArray, side: int) -> FloatArray:
        """eta(R) of the flank on ``side`` (rad)."""
        return np.asarray(self._spline(side)(np.asarray(radius, dtype=float)))

    @property
    def reference_radius(self) -> float:
        """Radius (mm) of the circle on which theta2 and the space width are read.

        The pitch circle r2 when it lies in the middle half of the flank's radial extent
        ``[tip + h/4, root - h/4]`` (``h = root - tip``), otherwise the nearest end of that
        middle half: always a circle where the CS flank exists, away from the tip corner and
        the radial continuation at the root, and continuous in the inputs (docs/conventions.md,
        "Space width of a non-involute CS").  Reading the PCHIP flank on the pitch circle when
        that lies outside ``[tip, root]`` is an extrapolation (theta2 = -741713 deg for the
        DCTA preset with x1 = 3).
        """
        h = self.root_radius - self.tip_radius
        lo, hi = self.tip_radius + 0.25 * h, self.root_radius - 0.25 * h
        return float(min(max(self.pitch_radius, lo), hi))

    def theta2(self, side: int) -> float:
        """Half angle of the space on the reference circle (:attr:`reference_radius`)."""
        return float(self.half_angle(np.array(self.reference_radius), side))

    @property
    def theta2_right(self) -> float:
        """Half angle of the space on the right flank, rad."""
        return self.theta2(1)

    @property
    def theta2_left(self) -> float:
        """Half angle of the space on the left flank, rad."""
        return self.theta2(-1)

    def normal_factor(self, radius: FloatArray, side: int) -> FloatArray:
        """Normal distance per unit angle at R: ``R / sqrt(1 + (R eta'(R))^2)`` (mm/rad)."""
        r = np.asarray(radius, dtype=float)
        d = np.asarray(self._spline(side).derivative()(r))
        return r / np.sqrt(1.0 + (r * d) ** 2)
