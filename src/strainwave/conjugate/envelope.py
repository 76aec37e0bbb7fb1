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
from ..kinematics.neutral_curve import CurveFrame, NeutralCurve
from ..tolerances import DEFAULT_TOLERANCES, Tolerances

__all__ = [
    "Flank",
    "EnvelopeResult",
    "solve_envelope",
    "solve_envelopes",
    "solve_section_envelopes",
]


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
    return solve_section_envelopes(
        [curve],
        [flanks],
        [t],
        z1,
        z2,
        binding_base_radius=binding_base_radius,
        waves=waves,
        tolerances=tolerances,
    )[0]


def solve_section_envelopes(
    curves: Sequence[NeutralCurve],
    flanks: Sequence[Sequence[Flank]],
    t: Sequence[FloatArray],
    z1: int,
    z2: int,
    *,
    binding_base_radius: float,
    waves: int = 2,
    tolerances: Tolerances = DEFAULT_TOLERANCES,
    labels: Sequence[str] | None = None,
) -> list[list[EnvelopeResult]]:
    """:func:`solve_envelopes` on several neutral curves (the sections of a design) in one
    root-finder call: ``out[i][n]`` is flank ``flanks[i][n]`` sampled at ``t[i]`` on
    ``curves[i]`` (the flanks can differ per curve, e.g. FS teeth of different profile shifts).

    Each root is refined on its own (the bracketing method's iterations and termination are
    per element), so the result is bit for bit that of one call per curve; the iteration count
    reported is, as there, the largest over the curve's roots.  ``labels[i]`` prefixes the
    error of a curve without conjugate contact.
    """
    ts = [np.asarray(x, dtype=float) for x in t]
    k = z1 / z2
    half = math.pi / waves
    n_grid = max(int(math.ceil(2 * half / tolerances.bracket_step)), 8)
    grid = np.linspace(-half, half, n_grid + 1)
    parts = []
    for i, curve in enumerate(curves):
        frame = curve.frame(grid)
        for n, flank in enumerate(flanks[i]):
            p, p_t = flank.points(ts[i]), flank.tangents(ts[i])
            sign = np.sign(meshing_function(frame, k, p, p_t))  # (m, n)
            i_t, j = np.nonzero(sign[:, :-1] * sign[:, 1:] < 0)
            if i_t.size == 0:
                label = f"{labels[i]}: " if labels else ""
                raise DesignError(
                    f"{label}no conjugate contact: the equation of meshing has no root over "
                    "the half-wave; increase the deformation (wave_generator."
                    "deformation_coefficient) or check the tooth data"
                )
            parts.append((np.full(i_t.size, i), np.full(i_t.size, n), i_t, j, p[i_t], p_t[i_t]))
    which_c, which_f, i_t, j, pt, ptt = (np.concatenate([q[c] for q in parts]) for c in range(6))

    def func(
        x: FloatArray,
        px: FloatArray,
        py: FloatArray,
        ax: FloatArray,
        ay: FloatArray,
        ci: FloatArray,
    ) -> FloatArray:
        shape = x.shape
        xs = x.ravel()
        fr = _frames(curves, xs, np.broadcast_to(ci, shape).ravel())
        pp = np.stack([np.broadcast_to(px, shape).ravel(), np.broadcast_to(py, shape).ravel()], -1)
        aa = np.stack([np.broadcast_to(ax, shape).ravel(), np.broadcast_to(ay, shape).ravel()], -1)
        return meshing_function(fr, k, pp, aa, outer=False).reshape(shape)

    res = elementwise.find_root(
        func,
        (grid[j], grid[j + 1]),
        args=(pt[:, 0], pt[:, 1], ptt[:, 0], ptt[:, 1], which_c.astype(float)),
        tolerances={"xatol": tolerances.meshing_root_xtol, "xrtol": 4 * np.finfo(float).eps},
    )
    roots_all = np.asarray(res.x, dtype=float)
    ok_all = np.asarray(res.success, dtype=bool)
    f_all = np.abs(np.asarray(res.f_x, dtype=float))
    nit_all = np.asarray(res.nit)
    frame_all = _frames(curves, roots_all, which_c)
    x_all = tooth_to_cs_pairwise(frame_all, -k * roots_all, pt)
    out: list[list[EnvelopeResult]] = []
    for i in range(len(curves)):
        on_curve = which_c == i
        nit = int(np.max(nit_all[on_curve]))
        out.append([])
        t_i = ts[i]
        for n, flank in enumerate(flanks[i]):
            sel = on_curve & (which_f == n)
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
            out[i].append(
                EnvelopeResult(
                    t=t_i[it[pick]],
                    phi=roots[pick],
                    points=x[pick],
                    residual=float(f_all[sel][pick].max(initial=0.0)),
                    iterations=nit,
                    all_roots=np.stack([t_i[it], roots], axis=-1),
                    success=good,
                    message="converged" if good else "root finder did not converge everywhere",
                )
            )
    return out


def _frames(curves: Sequence[NeutralCurve], x: FloatArray, ci: FloatArray) -> CurveFrame:
    """The frames of ``curves[ci[e]]`` at ``x[e]``, element by element (1-D arrays)."""
    if len(curves) == 1:
        return curves[0].frame(x)
    point = np.empty((x.size, 2))
    d_point = np.empty((x.size, 2))
    nu = np.empty(x.size)
    dnu = np.empty(x.size)
    for i, curve in enumerate(curves):
        sel = np.nonzero(ci == i)[0]
        if sel.size:
            fr = curve.frame(x[sel])
            point[sel], d_point[sel] = fr.point, fr.d_point
            nu[sel], dnu[sel] = fr.normal_angle, fr.d_normal_angle
    return CurveFrame(point, d_point, nu, dnu)
