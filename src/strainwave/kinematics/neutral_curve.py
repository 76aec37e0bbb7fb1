"""Deformed neutral curves parametrised by the material angle phi (WG frame).

A neutral curve gives, for material angles ``phi``, the deformed point ``P(phi)``, the angle
``nu(phi)`` of its outward normal (the FS tooth axis), and their phi-derivatives.  The envelope
solver accepts any object with this ``frame`` method, so a new wave generator only needs a new
curve class.  Frames and signs: :mod:`strainwave.conventions`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..conventions import FloatArray
from .arclength import ArcLengthMap
from .shapes import ShapeFunction

__all__ = ["CurveFrame", "NeutralCurve", "FirstOrderCurve", "ExactCurve", "RigidCircle"]


@dataclass(frozen=True)
class CurveFrame:
    """Neutral-curve data at material angles phi, all ``(n,)`` or ``(n, 2)`` arrays (mm, rad).

    point : P(phi) in the WG frame; d_point : dP/dphi; normal_angle : nu (outward normal
    ``(sin nu, cos nu)``); d_normal_angle : dnu/dphi; radius : |P|; polar_angle : angle of P.
    """

    point: FloatArray
    d_point: FloatArray
    normal_angle: FloatArray
    d_normal_angle: FloatArray

    @property
    def radius(self) -> FloatArray:
        """Distances of the points from the origin, (n,) mm."""
        return np.hypot(self.point[..., 0], self.point[..., 1])

    @property
    def polar_angle(self) -> FloatArray:
        """Polar angle of the neutral-curve point from +y towards +x, (n,) rad."""
        return np.arctan2(self.point[..., 0], self.point[..., 1])


class NeutralCurve:
    """Interface of a deformed neutral curve (see the module docstring)."""

    neutral_radius: float

    def frame(self, phi: FloatArray) -> CurveFrame:  # pragma: no cover
        """Point, derivative, normal angle and its derivative at material angles ``phi``."""
        raise NotImplementedError

    def radial_displacement_range(self, samples: int = 3601) -> tuple[float, float]:
        """(min, max) of |P| - r_m over a full turn, mm."""
        phi = np.linspace(-math.pi, math.pi, samples)
        r = self.frame(phi).radius - self.neutral_radius
        return float(r.min()), float(r.max())

    def length_error(self, samples: int = 20001) -> float:
        """Relative error of the curve length against 2 pi r_m (inextensibility error)."""
        phi = np.linspace(-math.pi, math.pi, samples)
        dp = self._d_point(phi)
        speed = np.hypot(dp[:, 0], dp[:, 1])
        length = float(np.sum((speed[1:] + speed[:-1]) / 2.0 * np.diff(phi)))
        return length / (2 * math.pi * self.neutral_radius) - 1.0

    def _d_point(self, phi: FloatArray) -> FloatArray:
        """``frame(phi).d_point`` (a curve may compute it alone, with the same numbers)."""
        return self.frame(phi).d_point


def _polar_frame(
    rho: FloatArray,
    drho: FloatArray,
    psi: FloatArray,
    dpsi: FloatArray,
    nu: FloatArray,
    dnu: FloatArray,
) -> CurveFrame:
    s, c = np.sin(psi), np.cos(psi)
    point = np.stack([rho * s, rho * c], axis=-1)
    d_point = np.stack([drho * s + rho * dpsi * c, drho * c - rho * dpsi * s], axis=-1)
    return CurveFrame(point, d_point, nu, dnu)


@dataclass(frozen=True)
class FirstOrderCurve(NeutralCurve):
    """First-order (seed) kinematics: ``rho = r_m + w(phi)``, ``psi = phi + v / r_m`` with
    ``v = -int_0^phi w``, and the tooth axis turned by ``mu = -arctan(w' / (r_m + w))`` from the
    radius vector (docs/method.md): ``nu = psi + mu``."""

    shape: ShapeFunction
    w0: float
    neutral_radius: float

    def frame(self, phi: FloatArray) -> CurveFrame:
        """Point, derivative, normal angle and its derivative at material angles ``phi``."""
        phi = np.asarray(phi, dtype=float)
        rm, w0 = self.neutral_radius, self.w0
        w = w0 * self.shape.value(phi)
        dw = w0 * self.shape.value(phi, 1)
        ddw = w0 * self.shape.value(phi, 2)
        v = -w0 * self.shape.integral(phi)
        rho = rm + w
        psi = phi + v / rm
        dpsi = 1.0 - w / rm
        mu = -np.arctan2(dw, rho)
        dmu = -(ddw * rho - dw * dw) / (rho * rho + dw * dw)
        return _polar_frame(rho, dw, psi, dpsi, psi + mu, dpsi + dmu)

    def _d_point(self, phi: FloatArray) -> FloatArray:
        """dP/dphi alone, by the operations :meth:`frame` uses for it (the same numbers; the
        length integral needs no normal angle)."""
        phi = np.asarray(phi, dtype=float)
        rm, w0 = self.neutral_radius, self.w0
        w = w0 * self.shape.value(phi)
        dw = w0 * self.shape.value(phi, 1)
        v = -w0 * self.shape.integral(phi)
        rho = rm + w
        psi = phi + v / rm
        dpsi = 1.0 - w / rm
        s, c = np.sin(psi), np.cos(psi)
        return np.stack([dw * s + rho * dpsi * c, dw * c - rho * dpsi * s], axis=-1)


class ExactCurve(NeutralCurve):
    """Exact inextensible kinematics: the curve is ``rho(psi) = r_m + w0 f(psi)`` in polar form
    and the material angle follows the arc length, ``r_m phi = int_0^psi sqrt(rho^2 + rho'^2)``.

    The material angle is the arc length over r_m exactly (docs/method.md).  The shape itself is not
    exactly inextensible: its length exceeds 2 pi r_m by the relative ``stretch`` (about
    (w0/r_m)^2 = 1e-4 for the seed), which is reported as its inextensibility error; over the
    meshing zone (|phi| < 15 deg) it shifts a tooth by < 0.1 um.  The normal is that of the curve.
    """

    def __init__(
        self,
        shape: ShapeFunction,
        w0: float,
        neutral_radius: float,
        samples: int = 4096,
        polish_steps: int = 3,
    ) -> None:
        self.shape = shape
        self.w0 = w0
        self.neutral_radius = neutral_radius
        self._map = ArcLengthMap(self._speed, 1.0 / neutral_radius, samples, polish_steps)
        self.stretch = self._map.total_length / (2 * math.pi * neutral_radius) - 1.0

    def _speed(self, psi: FloatArray) -> FloatArray:
        rho = self.neutral_radius + self.w0 * self.shape.value(psi)
        drho = self.w0 * self.shape.value(psi, 1)
        return np.sqrt(rho * rho + drho * drho)

    def psi_of_phi(self, phi: FloatArray) -> FloatArray:
        """Polar angle of the material point phi (inverse of the arc-length map)."""
        return self._map.param_of(phi)

    def frame(self, phi: FloatArray) -> CurveFrame:
        """Point, derivative, normal angle and its derivative at material angles ``phi``."""
        psi = self.psi_of_phi(phi)
        w0 = self.w0
        rho = self.neutral_radius + w0 * self.shape.value(psi)
        r1 = w0 * self.shape.value(psi, 1)
        r2 = w0 * self.shape.value(psi, 2)
        dpsi = 1.0 / (self._map.scale * np.sqrt(rho * rho + r1 * r1))
        nu = psi - np.arctan2(r1, rho)
        dnu_dpsi = 1.0 - (r2 * rho - r1 * r1) / (rho * rho + r1 * r1)
        return _polar_frame(rho, r1 * dpsi, psi, dpsi, nu, dnu_dpsi * dpsi)


@dataclass(frozen=True)
class RigidCircle(NeutralCurve):
    """A circle of radius r_m whose centre is moved by ``offset`` along the major axis.

    With ``offset = m (z2 - z1) / 2`` the mechanism is an ordinary internal gear pair (the
    flexspline becomes a rigid pinion): the verification case of the envelope solver.
    """

    neutral_radius: float
    offset: float

    def frame(self, phi: FloatArray) -> CurveFrame:
        """Point, derivative, normal angle and its derivative at material angles ``phi``."""
        phi = np.asarray(phi, dtype=float)
        rm = self.neutral_radius
        s, c = np.sin(phi), np.cos(phi)
        point = np.stack([rm * s, self.offset + rm * c], axis=-1)
        d_point = np.stack([rm * c, -rm * s], axis=-1)
        return CurveFrame(point, d_point, phi.copy(), np.ones_like(phi))
