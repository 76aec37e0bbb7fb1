"""Envelope (equation of meshing) of an FS tooth flank in the CS frame.

For each flank parameter t, the equation of meshing ``f(t, phi) = 0`` (see
:func:`strainwave.kinematics.meshing_function`) is bracketed on a phi grid over the half-wave
around the major axis and every root is refined with Chandrupatla's method
(:func:`scipy.optimize.elementwise.find_root`, vectorised).  There can be several roots per t
(branches); the **valid branch** is, per t, the root whose conjugate point lies furthest
towards the CS material, measured in the involute-normalised angle of the CS base circle
(``zeta + inv a_R``).  That point binds any CS flank laid over the envelope; the other roots lie
inside the region swept by the FS tooth (checked against a brute-force sweep in the tests).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
from scipy.optimize import elementwise

from ..conventions import FloatArray
from ..errors import DesignError
from ..kinematics.motion import meshing_function, tooth_to_cs_pairwise
from ..kinematics.neutral_curve import NeutralCurve
from ..tolerances import DEFAULT_TOLERANCES, Tolerances

__all__ = ["Flank", "EnvelopeResult", "solve_envelope", "solve_envelopes"]


class Flank(Protocol):
    """A tooth flank in the tooth frame S1: ``points(t)``, ``tangents(t)`` as (n, 2)."""

    @property
    def side(self) -> int:
        """+1 for the right flank (x > 0), -1 for the left."""
        ...

    def points(self, t: FloatArray) -> FloatArray:
        """Flank points at parameters ``t``, (n, 2) mm in the tooth frame."""
        ...

    def tangents(self, t: FloatArray) -> FloatArray:
        """Unit tangents at parameters ``t``, (n, 2)."""
        ...


@dataclass(frozen=True)
class EnvelopeResult:
    """Result of :func:`solve_envelope`.

    Attributes
    ----------
    t : (n,) flank parameters that have a root on the valid branch.
    phi : (n,) rad, the motion parameter (material angle) of each contact.
    points : (n, 2) mm, conjugate points in the CS frame (space 0).
    radius, angle : (n,) polar coordinates of ``points`` (angle from +y towards +x).
    residual : float, max |f| over the returned roots (mm^2, the meshing function's unit).
    iterations : int, largest iteration count of the root finder.
    all_roots : (k, 2) every root found, rows of (t, phi), all branches.
    success : bool; message : str.
    """

    t: FloatArray
    phi: FloatArray
    points: FloatArray
    residual: float
    iterations: int
    all_roots: FloatArray = field(repr=False)
    success: bool = True
    message: str = ""

    @property
    def radius(self) -> FloatArray:
        """Distances of the points from the origin, (n,) mm."""
        return np.hypot(self.points[:, 0], self.points[:, 1])

    @property
    def angle(self) -> FloatArray:
        """Angles of the points from +y towards +x, (n,) rad."""
        return np.arctan2(self.points[:, 0], self.points[:, 1])


def solve_envelope(
    curve: NeutralCurve,
    flank: Flank,
    t: FloatArray,
    z1: int,
    z2: int,
    *,
    binding_base_radius: float,
    waves: int = 2,
    tolerances: Tolerances = DEFAULT_TOLERANCES,
) -> EnvelopeResult:
    """Solve the equation of meshing for flank parameters ``t``.

    Parameters
    ----------
    curve : the deformed neutral curve of the section.
    flank : FS flank in S1 (``side`` +1 right, -1 left).
    t : (m,) flank parameters.
    z1, z2 : tooth counts (k = z1 / z2 in the motion).
    binding_base_radius : mm, base radius used to pick the valid branch (the CS base circle).
    waves : the search interval is the half-wave ``[-pi/waves, pi/waves]``.

    Raises
    ------
    DesignError
        If no flank parameter has a root: the FS tooth never touches an envelope (e.g. too small
        a deformation for conjugate contact).
    """
    return solve_envelopes(
        curve,
        [flank],
        t,
        z1,
        z2,
        binding_base_radius=binding_base_radius,
        waves=waves,
        tolerances=tolerances,
    )[0]


def solve_envelopes(
    curve: NeutralCurve,
    flanks: Sequence[Flank],
    t: FloatArray,
    z1: int,
    z2: int,
    *,
    binding_base_radius: float,
    waves: int = 2,
    tolerances: Tolerances = DEFAULT_TOLERANCES,
) -> list[EnvelopeResult]:
    """:func:`solve_envelope` for several flanks at once (one vectorised root-finder call)."""
    t = np.asarray(t, dtype=float)
    k = z1 / z2
    half = math.pi / waves
    n_grid = max(int(math.ceil(2 * half / tolerances.bracket_step)), 8)
    grid = np.linspace(-half, half, n_grid + 1)
    frame = curve.frame(grid)
    parts = []
    for n, flank in enumerate(flanks):
        p, p_t = flank.points(t), flank.tangents(t)
        sign = np.sign(meshing_function(frame, k, p, p_t))  # (m, n)
        i_t, j = np.nonzero(sign[:, :-1] * sign[:, 1:] < 0)
        if i_t.size == 0:
            raise DesignError(
                "no conjugate contact: the equation of meshing has no root over the "
                "half-wave; increase the deformation (wave_generator."
                "deformation_coefficient) or check the tooth data"
            )
        parts.append((np.full(i_t.size, n), i_t, j, p[i_t], p_t[i_t]))
    which = np.concatenate([q[0] for q in parts])
    i_t = np.concatenate([q[1] for q in parts])
    j = np.concatenate([q[2] for q in parts])
    pt = np.concatenate([q[3] for q in parts])
    ptt = np.concatenate([q[4] for q in parts])

    def func(
        x: FloatArray, px: FloatArray, py: FloatArray, ax: FloatArray, ay: FloatArray
    ) -> FloatArray:
        shape = x.shape
        fr = curve.frame(x.ravel())
        pp = np.stack([np.broadcast_to(px, shape).ravel(), np.broadcast_to(py, shape).ravel()], -1)
        aa = np.stack([np.broadcast_to(ax, shape).ravel(), np.broadcast_to(ay, shape).ravel()], -1)
        return meshing_function(fr, k, pp, aa, outer=False).reshape(shape)

    res = elementwise.find_root(
        func,
        (grid[j], grid[j + 1]),
        args=(pt[:, 0], pt[:, 1], ptt[:, 0], ptt[:, 1]),
        tolerances={"xatol": tolerances.meshing_root_xtol, "xrtol": 4 * np.finfo(float).eps},
    )
    roots_all = np.asarray(res.x, dtype=float)
    ok_all = np.asarray(res.success, dtype=bool)
    f_all = np.abs(np.asarray(res.f_x, dtype=float))
    nit = int(np.max(res.nit))
    x_all = tooth_to_cs_pairwise(curve.frame(roots_all), -k * roots_all, pt)
    out = []
    for n, flank in enumerate(flanks):
        sel = which == n
        roots, ok, x, it = roots_all[sel], ok_all[sel], x_all[sel], i_t[sel]
        r = np.hypot(x[:, 0], x[:, 1])
        zeta = np.arctan2(x[:, 0], x[:, 1]) * flank.side
        rb = binding_base_radius
        tt = np.sqrt(np.maximum((r / rb) ** 2 - 1.0, 0.0))
        score = np.where(ok & (r > rb), zeta + (tt - np.arctan(tt)), -np.inf)
        # pick, per flank parameter, the root with the highest score (the binding one)
        order = np.lexsort((-score, it))
        first = np.ones(order.size, dtype=bool)
        first[1:] = it[order][1:] != it[order][:-1]
        pick = order[first]
        pick = pick[np.isfinite(score[pick])]
        good = bool(np.all(ok[pick]))
        out.append(
            EnvelopeResult(
                t=t[it[pick]],
                phi=roots[pick],
                points=x[pick],
                residual=float(f_all[sel][pick].max(initial=0.0)),
                iterations=nit,
                all_roots=np.stack([t[it], roots], axis=-1),
                success=good,
                message="converged" if good else "root finder did not converge everywhere",
            )
        )
    return out
