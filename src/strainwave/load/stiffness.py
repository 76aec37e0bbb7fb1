"""The catalogue's three-slope torsional stiffness: T1, T2, K1, K2, K3 fitted to a wind-up curve.

The catalogue model (Harmonic Drive's definition) is the continuous piecewise-linear curve
through the origin::

    theta(T) = T/K1                          0 <= T <= T1
             = T1/K1 + (T - T1)/K2           T1 < T <= T2
             = T1/K1 + (T2 - T1)/K2 + (T - T2)/K3   T > T2

Given T1, T2 the slopes follow by linear least squares in the compliances 1/K; without them
T1 < T2 are chosen among the curve's torques to minimise the squared wind-up error.
"""

from __future__ import annotations

import numpy as np

from ..conventions import FloatArray

__all__ = ["fit_three_slope", "three_slope"]


def _basis(t: FloatArray, t1: float, t2: float) -> np.ndarray:
    t = np.asarray(t, dtype=float)
    return np.stack([np.minimum(t, t1), np.clip(t, t1, t2) - t1, np.maximum(t, t2) - t2], axis=1)


def three_slope(t: FloatArray, t1: float, t2: float, k1: float, k2: float, k3: float) -> FloatArray:
    """theta(T) of the catalogue model (rad; T in the unit of T1, K in T per rad)."""
    return _basis(t, t1, t2) @ np.array([1 / k1, 1 / k2, 1 / k3])


def fit_three_slope(
    torque: FloatArray, theta: FloatArray, limits: tuple[float, float] | None = None
) -> dict[str, float]:
    """Fit the three-slope model to (torque, theta) samples (torque > 0 increasing).

    Returns
    -------
    dict: ``T1``, ``T2`` (torque unit), ``K1``, ``K2``, ``K3`` (torque per rad), ``rms`` (rad).

    >>> t = np.linspace(0.1, 10, 40)
    >>> f = fit_three_slope(t, three_slope(t, 2.0, 6.0, 1.0, 2.0, 4.0), (2.0, 6.0))
    >>> [round(f[k], 9) for k in ("K1", "K2", "K3")]
    [1.0, 2.0, 4.0]
    """
    t = np.asarray(torque, dtype=float)
    th = np.asarray(theta, dtype=float)

    def solve(t1: float, t2: float) -> tuple[np.ndarray, float]:
        A = _basis(t, t1, t2)
        x, *_ = np.linalg.lstsq(A, th, rcond=None)
        return x, float(np.sqrt(np.mean((A @ x - th) ** 2)))

    if limits is not None:
        t1, t2 = limits
        x, rms = solve(t1, t2)
    else:
        best = None
        for i in range(1, t.size - 2):
            for j in range(i + 1, t.size - 1):
                x, rms = solve(t[i], t[j])
                if np.all(x > 0) and (best is None or rms < best[0]):
                    best = (rms, t[i], t[j], x)
        if best is None:
            raise ValueError("no three-slope fit with positive stiffnesses")
        rms, t1, t2, x = best
    return {
        "T1": float(t1),
        "T2": float(t2),
        "K1": float(1 / x[0]),
        "K2": float(1 / x[1]),
        "K3": float(1 / x[2]),
        "rms": float(rms),
    }
