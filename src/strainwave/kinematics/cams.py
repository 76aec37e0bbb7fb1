"""Real wave generators: the elliptical cam with a flexible bearing and the two-disc cam.

* :class:`EllipticalCamCurve` -- the neutral line is the offset (equidistant) of the elliptical
  cam by ``delta = bearing thickness + half the FS wall``; the cam semi-axes are chosen so that
  the neutral line keeps the length ``2 pi r_m`` of the undeformed one (inextensible) and its
  major-axis displacement is ``w0``.  The material angle is the arc length over r_m, exactly.
* :class:`TwoDiscShape` -- over ``|phi| <= gamma`` (wrap angle) the neutral line follows the
  disc (a circle of radius Rc whose centre is moved by ``e`` along the major axis); between the
  discs the ring is free: ``w'' + w = A + B cos u`` (u from the minor axis; the bending moment
  of an unloaded curved beam), whose even solution ``w = A + c1 cos u + (B/2) u sin u`` is
  matched to the disc in w, w' and w'' (position, tangent and bending moment) at the wrap limit;
  Rc follows from inextensibility (zero mean of w).  First-order in w / r_m, like ``cos2``.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq
from scipy.special import ellipe

from ..conventions import FloatArray
from ..errors import parameter_error
from .arclength import ArcLengthMap
from .neutral_curve import CurveFrame, NeutralCurve
from .shapes import ShapeFunction

__all__ = ["EllipticalCamCurve", "TwoDiscShape", "ellipse_perimeter"]


def ellipse_perimeter(a: float, b: float) -> float:
    """Exact perimeter of the ellipse with semi-axes a >= b: ``4 a E(1 - b^2/a^2)``."""
    return 4.0 * a * float(ellipe(1.0 - (b / a) ** 2))


class EllipticalCamCurve(NeutralCurve):
    """Neutral line = elliptical cam (semi-axes a on the major axis, b) offset by ``delta``.

    Parameters
    ----------
    neutral_radius : r_m, mm.  w0 : major-axis displacement, mm.  delta : offset, mm.
    """

    def __init__(self, neutral_radius: float, w0: float, delta: float, samples: int = 4096) -> None:
        self.neutral_radius = neutral_radius
        self.w0 = w0
        self.delta = delta
        a = neutral_radius + w0 - delta
        target = 2 * math.pi * (neutral_radius - delta)
        if a <= 0 or neutral_radius - delta <= 0:
            raise parameter_error(
                "wave_generator",
                "bearing_thickness",
                f"offset {delta:.3f} mm (bearing + half wall) leaves no cam inside r_m = "
                f"{neutral_radius:.3f} mm",
            )
        self.a = a
        if not 4 * a < target < 2 * math.pi * a:
            raise parameter_error(
                "wave_generator",
                "bearing_thickness",
                f"no elliptical cam with major semi-axis {a:.3f} mm keeps the neutral line's "
                f"length 2 pi r_m with an offset of {delta:.3f} mm (bearing + half wall); the "
                "bearing is too thick for this deformation",
            )
        self.b = float(
            brentq(lambda b: ellipse_perimeter(a, b) - target, 1e-6 * a, a, xtol=1e-14, rtol=1e-15)
        )
        self._map = ArcLengthMap(self._speed, 1.0 / neutral_radius, samples)
        self.length_excess = self._map.total_length / (2 * math.pi * neutral_radius) - 1.0

    def _n(self, th: FloatArray) -> FloatArray:
        return np.sqrt((self.a * np.sin(th)) ** 2 + (self.b * np.cos(th)) ** 2)

    def _speed(self, th: FloatArray) -> FloatArray:
        n = self._n(th)
        return n + self.delta * self.a * self.b / (n * n)

    def frame(self, phi: FloatArray) -> CurveFrame:
        """Point, derivative, normal angle and its derivative at material angles ``phi``."""
        th = self._map.param_of(np.asarray(phi, dtype=float))
        a, b, d = self.a, self.b, self.delta
        s, c = np.sin(th), np.cos(th)
        n = self._n(th)
        nu = np.arctan2(a * s, b * c)
        point = np.stack([b * s + d * a * s / n, a * c + d * b * c / n], axis=-1)
        speed = n + d * a * b / (n * n)
        dth = self.neutral_radius / speed  # d theta / d phi
        tangent = np.stack([np.cos(nu), -np.sin(nu)], axis=-1)
        d_point = tangent * (speed * dth)[:, None] if tangent.ndim == 2 else tangent * speed * dth
        dnu = a * b / (n * n) * dth
        return CurveFrame(point, d_point, nu, dnu)


class TwoDiscShape(ShapeFunction):
    """Two-disc cam shape ``f = w / w0`` (see the module docstring).

    Parameters
    ----------
    w0 : mm, major-axis displacement.  neutral_radius : r_m, mm.  wrap_angle : gamma, rad.
    """

    def __init__(self, w0: float, neutral_radius: float, wrap_angle: float) -> None:
        self.waves = 2
        self.w0 = w0
        self.neutral_radius = neutral_radius
        self.gamma = wrap_angle
        rm = neutral_radius

        def mean(rc: float) -> float:
            self._solve_free(rc)
            x = np.linspace(0.0, math.pi / 2, 4001)
            w = self._w(x, 0)
            return float(np.sum((w[1:] + w[:-1]) / 2 * np.diff(x)))

        # the disc part needs rc >= e sin(phi) over the wrap (e = w0 + rm - rc, the disc
        # eccentricity): rc >= (w0 + rm) s / (1 + s), s = sin(gamma); below it there is no disc
        s = math.sin(min(wrap_angle, math.pi / 2))
        lo = max(rm - 20 * w0, (w0 + rm) * s / (1 + s) * (1 + 1e-9))
        hi = rm + w0 - 1e-9
        m_lo, m_hi = (mean(lo), mean(hi)) if lo < hi else (math.nan, math.nan)
        if not (math.isfinite(m_lo) and math.isfinite(m_hi)) or m_lo * m_hi > 0:
            raise parameter_error(
                "wave_generator",
                "wrap_angle",
                f"no inextensible two-disc shape wraps +-{math.degrees(wrap_angle):.1f} deg with "
                f"w0 = {w0:.4f} mm; choose another wrap angle",
            )
        self.disc_radius = float(brentq(mean, lo, hi, xtol=1e-13))
        self.eccentricity = w0 + rm - self.disc_radius
        self._solve_free(self.disc_radius)
        # integral of f over [0, pi/2] by a spline antiderivative on a dense grid
        x = np.linspace(0.0, math.pi / 2, 8001)
        spl = CubicSpline(x, self._w(x, 0) / w0, bc_type=((1, 0.0), (1, 0.0)))
        self._anti = spl.antiderivative()

    # disc part, in phi
    def _disc(self, x: FloatArray, deriv: int, rc: float) -> FloatArray:
        e = self.w0 + self.neutral_radius - rc
        s2 = np.sin(2 * x)
        root = np.sqrt(rc * rc - (e * np.sin(x)) ** 2)
        if deriv == 0:
            return e * np.cos(x) + root - self.neutral_radius
        d_root = -(e * e / 2) * s2 / root
        if deriv == 1:
            return -e * np.sin(x) + d_root
        dd_root = -e * e * np.cos(2 * x) / root + (e * e / 2) * s2 * d_root / (root * root)
        return -e * np.cos(x) + dd_root

    def _free(self, x: FloatArray, deriv: int) -> FloatArray:
        u = x - math.pi / 2
        a0, c1, b = self._coef
        if deriv == 0:
            return a0 + c1 * np.cos(u) + b / 2 * u * np.sin(u)
        if deriv == 1:
            return -c1 * np.sin(u) + b / 2 * (np.sin(u) + u * np.cos(u))
        return -c1 * np.cos(u) + b / 2 * (2 * np.cos(u) - u * np.sin(u))

    def _solve_free(self, rc: float) -> None:
        self._rc = rc
        u = self.gamma - math.pi / 2
        su, cu = math.sin(u), math.cos(u)
        m = np.array(
            [
                [1.0, cu, u * su / 2],
                [0.0, -su, (su + u * cu) / 2],
                [0.0, -cu, (2 * cu - u * su) / 2],
            ]
        )
        g = np.array([float(self._disc(np.array(self.gamma), k, rc)) for k in range(3)])
        self._coef = tuple(np.linalg.solve(m, g))

    def _w(self, q: FloatArray, deriv: int) -> FloatArray:
        q = np.asarray(q, dtype=float)
        out = np.empty_like(q)
        disc = q <= self.gamma
        out[disc] = self._disc(q[disc], deriv, self._rc)
        out[~disc] = self._free(q[~disc], deriv)
        return out

    def _reduce(self, phi: FloatArray) -> tuple[FloatArray, FloatArray]:
        p = np.mod(np.asarray(phi, dtype=float), math.pi)
        p = np.where(p > math.pi / 2, p - math.pi, p)
        return np.abs(p), np.where(p < 0, -1.0, 1.0)

    def value(self, phi: FloatArray, deriv: int = 0) -> FloatArray:
        """``f = w / w0`` or its ``deriv``-th derivative at material angles ``phi``."""
        q, sgn = self._reduce(phi)
        out = self._w(q, deriv) / self.w0
        return sgn * out if deriv == 1 else out

    def integral(self, phi: FloatArray) -> FloatArray:
        """Integral of ``f`` from 0 to ``phi``."""
        q, sgn = self._reduce(phi)
        return sgn * np.asarray(self._anti(q))
