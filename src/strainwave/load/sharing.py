"""Load sharing among the tooth pairs of every section and both waves, from the no-load gaps.

The model (docs/load.md)
------------------------
The FS teeth turn against the fixed CS by the mesh wind-up angle ``theta`` (rad, positive as
angles turn, :mod:`strainwave.conventions`); the WG is blocked.  A pair i (a tooth, a section,
a flank side s = +1 right / -1 left) closes by ``s * L_i * theta`` along its contact normal,
where the lever ``L_i`` is the normal factor of the backlash definition (``r_b2`` for an
involute CS, ``j = r_b2 (eta - zeta)``), so that its no-load gap ``g_i = j(phi_i)`` is used as
it is.  Its force is::

    F_i = max(0, s_i L_i theta - g_i) / c_i,      c_i = (c_FS + c_CS + c_H(F_i)) / w_k

with the FE compliances of the FS and CS teeth at the contact radius, the Hertz approach
``c_H`` (depends on the load, logarithmically) and the face width ``w_k`` of the section.  The
output torque is ``T = waves * sum_i s_i L_i F_i``.  For fixed compliances T(theta) is
continuous, piecewise linear and non-decreasing, so its root is found exactly: bracketed by
the two consecutive breakpoints (a pair starting or stopping to touch) between which T crosses
the target, and solved in that linear piece (equilibrium to rounding).  The Hertz law is met
by fixed-point iteration on the compliances (a logarithm of the load: converges in a few steps).

Series terms common to every pair (a single spring each, since they depend on the total load
only): the cup torsion (:func:`cup_torsion_compliance`) and the wave generator's radial
compliance (the radial components F_i sin(alpha_i) of a wave move its FS teeth inwards by
u = F_r / K_r, which opens every gap by u sin(alpha_i); the wind-up that restores the same
loads is ``u * sum(sin(a) L/c) / sum(L^2/c)`` over the loaded pairs).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from ..conventions import FloatArray
from ..errors import ConvergenceError, DesignError

__all__ = [
    "Pairs",
    "SharingSolution",
    "solve_sharing",
    "solve_linear",
    "torque_at",
    "cup_torsion_compliance",
    "wg_radial_windup",
    "solve_with_radial",
]


@dataclass(frozen=True)
class Pairs:
    """The tooth pairs of one mesh position (one wave; every wave repeats it), as arrays.

    gap : (n,) mm, no-load normal gap (may be < 0: interference, a preload); +inf disengaged.
    side : (n,) +1 right flank (carries T > 0), -1 left flank.
    lever : (n,) mm.  width : (n,) mm, face width of the pair's section.
    c_teeth : (n,) mm^2/N per unit width, FS + CS tooth compliance at the contact.
    section : (n,) int, 1-based.  tooth : (n,) int, the FS tooth index in the wave.
    phi : (n,) rad, material angle.  sin_alpha : (n,) sine of the pressure angle at the contact.
    hertz_radius : (n,) mm, relative radius of curvature of the flanks (line contact).
    hertz_depth_fs, hertz_depth_cs : (n,) mm, reference depths of Weber's approach.
    max_half_width : (n,) mm, the flank's half length (caps the contact width).
    root_factor : (n,) 1/mm, FS root stress per unit line load (MPa per N/mm).
    """

    gap: FloatArray
    side: np.ndarray
    lever: FloatArray
    width: FloatArray
    c_teeth: FloatArray
    section: np.ndarray
    tooth: np.ndarray
    phi: FloatArray
    sin_alpha: FloatArray
    hertz_radius: FloatArray
    hertz_depth_fs: FloatArray
    hertz_depth_cs: FloatArray
    max_half_width: FloatArray
    root_factor: FloatArray


@dataclass(frozen=True)
class SharingSolution:
    """Result of :func:`solve_sharing` (N, mm, rad, MPa)."""

    torque: float
    theta: float
    force: FloatArray
    compliance: FloatArray
    pressure: FloatArray
    root_stress: FloatArray
    radial_force: float
    iterations: int
    residual: float
    success: bool = True
    message: str = ""
    equilibrium_error: float = 0.0
    extra: dict = field(default_factory=dict)


def torque_at(theta: float, gap, side, lever, compliance, waves: int = 1) -> float:
    """T(theta) = waves * sum s L max(0, s L theta - g) / c (N*mm) for fixed compliances."""
    g, s, L, c = (np.asarray(x, dtype=float) for x in (gap, side, lever, compliance))
    live = np.isfinite(g)
    d = np.maximum(s[live] * L[live] * theta - g[live], 0.0)
    return float(waves * np.sum(s[live] * L[live] * d / c[live]))


def solve_linear(
    torque: float,
    gap: FloatArray,
    side: FloatArray,
    lever: FloatArray,
    compliance: FloatArray,
    waves: int = 1,
) -> tuple[float, FloatArray]:
    """Mesh wind-up and pair forces for fixed compliances (mm/N); exact.

    T(theta) is continuous, piecewise linear and non-decreasing with a breakpoint where a
    pair starts (right flank, ``theta = g/L``) or stops (left flank, ``theta = -g/L``)
    touching.  T is evaluated at every breakpoint (sorted, prefix sums: O(n log n)); the root
    is bracketed by the two consecutive breakpoints where T crosses the target and solved
    exactly in that linear piece.

    Returns
    -------
    (theta, forces) with ``waves * sum(side * lever * forces) == torque`` to rounding.

    Raises
    ------
    DesignError
        No pair on the loaded side can ever close (every gap infinite).
    """
    g = np.asarray(gap, dtype=float)
    s = np.asarray(side, dtype=float)
    L = np.asarray(lever, dtype=float)
    c = np.asarray(compliance, dtype=float)
    live = np.isfinite(g)
    want = 1.0 if torque >= 0 else -1.0
    if not np.any(live & (s == want)):
        raise DesignError(
            "no tooth pair can carry the torque: every gap on the drive flank is open"
        )
    a = L**2 / c  # d(torque)/d(theta) of an active pair, per wave
    beta = L * g / c
    right = live & (s > 0)
    left = live & (s < 0)
    bR = g[right] / L[right]
    oR = np.argsort(bR)
    bR, aR, betaR = bR[oR], a[right][oR], beta[right][oR]
    bL = -g[left] / L[left]
    oL = np.argsort(bL)
    bL, aL, betaL = bL[oL], a[left][oL], beta[left][oL]
    cAR = np.concatenate([[0.0], np.cumsum(aR)])
    cBR = np.concatenate([[0.0], np.cumsum(betaR)])
    cAL = np.concatenate([[0.0], np.cumsum(aL)])
    cBL = np.concatenate([[0.0], np.cumsum(betaL)])

    def sums(x: np.ndarray, strict_right: bool) -> tuple[np.ndarray, np.ndarray]:
        # right pairs active for b < x (or <= x), left pairs for b > x (or >= x)
        nr = np.searchsorted(bR, x, side="right" if strict_right else "left")
        nl = np.searchsorted(bL, x, side="left" if strict_right else "right")
        A = cAR[nr] + (cAL[-1] - cAL[nl])
        B = -cBR[nr] + (cBL[-1] - cBL[nl])
        return A, B

    X = np.sort(np.concatenate([bR, bL]))
    A, B = sums(X, False)
    TX = waves * (A * X + B)
    target = float(torque)
    k = int(np.searchsorted(TX, target, side="left"))
    if k == 0:
        probe = np.array([X[0] - 1.0])
    elif k == X.size:
        probe = np.array([X[-1] + 1.0])
    else:
        probe = np.array([0.5 * (X[k - 1] + X[k])])
    A1, B1 = sums(probe, True)
    if A1[0] <= 0:
        raise DesignError("no tooth pair can carry the torque: the mesh has no stiffness there")
    th = float((target / waves - B1[0]) / A1[0])
    force = np.zeros(live.size)
    force[live] = np.maximum(s[live] * L[live] * th - g[live], 0.0) / c[live]
    return th, force


def solve_sharing(
    torque: float,
    pairs: Pairs,
    waves: int,
    e1: float,
    nu1: float,
    e2: float,
    nu2: float,
    *,
    hertz: bool = True,
    tol: float = 1e-10,
    max_iter: int = 60,
) -> SharingSolution:
    """Pair forces at output torque ``torque`` (N*mm) with the Hertz term iterated.

    The equilibrium ``waves * sum(s L F) = T`` holds to rounding for the final compliances; the
    Hertz law itself to ``tol`` relative change of the wind-up.
    """
    from .closed_form import effective_modulus, hertz_compliance, hertz_half_width

    e_star = effective_modulus(e1, nu1, e2, nu2)
    fline = np.full(pairs.gap.shape, 100.0)  # N/mm, the starting line load of every pair
    theta_old = math.nan
    residual = math.inf
    force = np.zeros_like(fline)
    c = pairs.c_teeth / pairs.width
    it = 0
    for step in range(1, max_iter + 1):
        it = step
        if hertz:
            a = np.minimum(
                hertz_half_width(fline, pairs.hertz_radius, e_star), pairs.max_half_width
            )
            ch = hertz_compliance(a, pairs.hertz_depth_fs, pairs.hertz_depth_cs, e1, nu1, e2, nu2)
        else:
            ch = np.zeros_like(fline)
        c = (pairs.c_teeth + ch) / pairs.width
        theta, force = solve_linear(torque, pairs.gap, pairs.side, pairs.lever, c, waves)
        loaded = force > 0
        fline = np.where(loaded, np.maximum(force / pairs.width, 1e-3), fline)
        if not hertz:
            residual = 0.0
            break
        residual = abs(theta - theta_old) / max(abs(theta), 1e-300)
        theta_old = theta
        if residual < tol:
            break
    success = residual < tol
    if not success:
        raise ConvergenceError(
            f"Hertz fixed point: wind-up changed by {residual:.1e} (relative) after {it} steps"
        )
    fl = force / pairs.width
    if hertz:
        a = np.minimum(
            hertz_half_width(np.maximum(fl, 1e-12), pairs.hertz_radius, e_star),
            pairs.max_half_width,
        )
        pressure = np.where(force > 0, 2.0 * fl / (math.pi * a), 0.0)
    else:
        pressure = np.zeros_like(fl)
    t_back = waves * float(np.sum(pairs.side * pairs.lever * force))
    eq = abs(t_back - torque) / abs(torque)
    drive = force * (pairs.side > 0)
    radial = float(np.sum(force * pairs.sin_alpha))
    return SharingSolution(
        torque=torque,
        theta=theta,
        force=force,
        compliance=c,
        pressure=pressure,
        root_stress=fl * pairs.root_factor,
        radial_force=radial,
        iterations=it,
        residual=residual,
        success=True,
        message="converged",
        equilibrium_error=eq,
        extra={"drive_force": drive},
    )


def cup_torsion_compliance(
    length: float,
    wall_mid_radius: float,
    wall_thickness: float,
    diaphragm_thickness: float,
    hub_radius: float,
    shear_modulus: float,
) -> float:
    """Torsional compliance (rad per N*mm) of the FS cup: thin tube + flat diaphragm.

    Tube of length ``length`` (diaphragm to the teeth' load centre): ``l / (G 2 pi r^3 t)``;
    annular diaphragm from the hub radius r_h to r: ``(1/r_h^2 - 1/r^2) / (4 pi t_d G)``.
    """
    tube = length / (shear_modulus * 2 * math.pi * wall_mid_radius**3 * wall_thickness)
    disc = (1 / hub_radius**2 - 1 / wall_mid_radius**2) / (
        4 * math.pi * diaphragm_thickness * shear_modulus
    )
    return tube + disc


def solve_with_radial(
    torque: float,
    pairs: Pairs,
    waves: int,
    e1: float,
    nu1: float,
    e2: float,
    nu2: float,
    radial_stiffness: float,
    *,
    hertz: bool = True,
    passes: int = 3,
) -> tuple[SharingSolution, float]:
    """Pair forces with the wave's common radial relief u (mm) solved with them.

    The radial components of a wave's loads, ``F_r = sum F_i sin(alpha_i)``, move its FS teeth
    inwards (wave generator) and its CS outwards (ring) by ``u = F_r / K_r``; every gap opens
    by ``u sin(alpha_i)``.  ``h(u) = u - F_r(u) / K_r`` is increasing (opening the gaps at a
    fixed torque cannot raise F_r beyond the drive flank's share), so u is its bracketed root
    in ``[0, F_r(0) / K_r]`` (Brent, compliances frozen), refined by a few passes of the Hertz
    update.  Returns the solution and u.
    """
    base = pairs
    sol = solve_sharing(torque, base, waves, e1, nu1, e2, nu2, hertz=hertz)
    u = 0.0
    for _ in range(passes):

        def h(uu: float, c: FloatArray = sol.compliance) -> float:
            g = base.gap + uu * base.sin_alpha
            _, f = solve_linear(torque, g, base.side, base.lever, c, waves)
            return uu - float(np.sum(f * base.sin_alpha)) / radial_stiffness

        hi = max(sol.radial_force / radial_stiffness, 1e-12)
        while h(hi) < 0:  # pragma: no cover - the bound holds for the drive flank
            hi *= 2
        u_new = brentq(h, 0.0, hi, xtol=1e-12, rtol=1e-12) if h(0.0) < 0 else 0.0
        shifted = Pairs(**{**base.__dict__, "gap": base.gap + u_new * base.sin_alpha})
        sol = solve_sharing(torque, shifted, waves, e1, nu1, e2, nu2, hertz=hertz)
        done = abs(u_new - u) <= 1e-9 * max(u_new, 1e-12)
        u = u_new
        if done:
            break
    extra = dict(sol.extra)
    extra["radial_relief_mm"] = u
    extra["radial_residual"] = abs(u - sol.radial_force / radial_stiffness) / max(u, 1e-300)
    return SharingSolution(**{**sol.__dict__, "extra": extra}), u


def wg_radial_windup(sol: SharingSolution, pairs: Pairs, radial_stiffness: float) -> float:
    """Extra wind-up (rad) from the WG radial compliance: see the module text."""
    loaded = sol.force > 0
    if not np.any(loaded):
        return 0.0
    u = sol.radial_force / radial_stiffness
    c = sol.compliance[loaded]
    L = pairs.lever[loaded]
    s = pairs.side[loaded]
    return float(u * np.sum(s * pairs.sin_alpha[loaded] * L / c) / np.sum(L**2 / c))
