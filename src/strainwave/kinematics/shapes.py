"""Wave-generator shape functions ``f(phi) = w(phi) / w0`` with derivatives and integral.

Each shape is even in phi, periodic with one wave period ``2 pi / n`` (n waves) and has
``f(0) = 1``: w0 is the radial displacement on the WG major axis.  ``integral(phi)`` is
``int_0^phi f`` so that the first-order tangential displacement is ``v = -w0 integral(phi)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from ..conventions import FloatArray
from ..errors import parameter_error
from ..params import WaveGeneratorParams, WaveGeneratorShape

__all__ = [
    "ShapeFunction",
    "Cos2Shape",
    "FourRollerShape",
    "TableShape",
    "make_shape",
    "four_roller_series",
]


class ShapeFunction:
    """Base class: ``f``, ``f'``, ``f''`` and ``int_0^phi f``."""

    waves: int = 2

    def value(self, phi: FloatArray, deriv: int = 0) -> FloatArray:  # pragma: no cover
        """``f = w / w0`` or its ``deriv``-th derivative at material angles ``phi``."""
        raise NotImplementedError

    def integral(self, phi: FloatArray) -> FloatArray:  # pragma: no cover
        """Integral of ``f`` from 0 to ``phi``."""
        raise NotImplementedError


@dataclass(frozen=True)
class Cos2Shape(ShapeFunction):
    """``f = cos(n phi)`` (n = 2: the ideal double-wave shape, docs/method.md)."""

    waves: int = 2

    def value(self, phi: FloatArray, deriv: int = 0) -> FloatArray:
        """``f = w / w0`` or its ``deriv``-th derivative at material angles ``phi``."""
        n = self.waves
        phi = np.asarray(phi, dtype=float)
        if deriv == 0:
            return np.cos(n * phi)
        if deriv == 1:
            return -n * np.sin(n * phi)
        if deriv == 2:
            return -n * n * np.cos(n * phi)
        raise ValueError(f"deriv must be 0, 1 or 2, got {deriv}")

    def integral(self, phi: FloatArray) -> FloatArray:
        """Integral of ``f`` from 0 to ``phi``."""
        n = self.waves
        return np.sin(n * np.asarray(phi, dtype=float)) / n


@dataclass(frozen=True)
class FourRollerShape(ShapeFunction):
    """Four equal rollers at +-beta and pi +- beta on an inextensible ring (docs/method.md).

    Closed form of the ring theory, normalised so that f(0) = 1 on the major axis (midway between
    the two rollers of a pair).  For 0 <= phi <= beta::

        G = pi/4 {[sin b + (pi/2 - b) cos b] cos phi + phi sin b sin phi} - 1

    and for beta <= phi <= pi/2::

        G = pi/4 {[sin phi + (pi/2 - phi) cos phi] cos b + b sin b sin phi} - 1

    extended even and pi-periodic; ``f = G / G(0)``.
    """

    beta: float = math.radians(30.0)
    waves: int = 2

    @property
    def _g0(self) -> float:
        b = self.beta
        return math.pi / 4 * (math.sin(b) + (math.pi / 2 - b) * math.cos(b)) - 1.0

    def _reduce(self, phi: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Map phi to q in [0, pi/2] with f(phi) = f(q); also the sign of d q / d phi."""
        p = np.mod(np.asarray(phi, dtype=float), math.pi)  # [0, pi)
        p = np.where(p > math.pi / 2, p - math.pi, p)  # (-pi/2, pi/2]
        return np.abs(p), np.where(p < 0, -1.0, 1.0)

    def value(self, phi: FloatArray, deriv: int = 0) -> FloatArray:
        """``f = w / w0`` or its ``deriv``-th derivative at material angles ``phi``."""
        b = self.beta
        q, sgn = self._reduce(phi)
        a = math.sin(b) + (math.pi / 2 - b) * math.cos(b)
        c, s = np.cos(q), np.sin(q)
        one = q <= b
        k = math.pi / 4
        if deriv == 0:
            g1 = k * (a * c + q * math.sin(b) * s) - 1.0
            g2 = k * ((s + (math.pi / 2 - q) * c) * math.cos(b) + b * math.sin(b) * s) - 1.0
            out = np.where(one, g1, g2)
        elif deriv == 1:
            g1 = k * (-a * s + math.sin(b) * (s + q * c))
            g2 = k * (-math.cos(b) * (math.pi / 2 - q) * s + b * math.sin(b) * c)
            out = sgn * np.where(one, g1, g2)
        elif deriv == 2:
            g1 = k * (-a * c + math.sin(b) * (2 * c - q * s))
            g2 = k * (math.cos(b) * (s - (math.pi / 2 - q) * c) - b * math.sin(b) * s)
            out = np.where(one, g1, g2)
        else:
            raise ValueError(f"deriv must be 0, 1 or 2, got {deriv}")
        return out / self._g0

    def _prim(self, q: FloatArray) -> FloatArray:
        """int_0^q G for q in [0, pi/2]."""
        b = self.beta
        a = math.sin(b) + (math.pi / 2 - b) * math.cos(b)
        k = math.pi / 4

        def f1(x: FloatArray) -> FloatArray:
            return k * (a * np.sin(x) + math.sin(b) * (np.sin(x) - x * np.cos(x))) - x

        def f2(x: FloatArray) -> FloatArray:
            return (
                k
                * (
                    math.cos(b) * ((math.pi / 2 - x) * np.sin(x) - 2 * np.cos(x))
                    - b * math.sin(b) * np.cos(x)
                )
                - x
            )

        i_b = f1(np.asarray(b))
        return np.where(q <= b, f1(q), i_b + f2(q) - f2(np.asarray(b)))

    def integral(self, phi: FloatArray) -> FloatArray:
        """Integral of ``f`` from 0 to ``phi``."""
        p = np.asarray(phi, dtype=float)
        # G has zero mean over a period, so int_0^phi G is pi-periodic and odd.
        r = np.mod(p, math.pi)
        r = np.where(r > math.pi / 2, r - math.pi, r)
        return np.sign(r) * self._prim(np.abs(r)) / self._g0


def four_roller_series(phi: FloatArray, beta: float, terms: int = 4000) -> FloatArray:
    """Fourier series of the four-roller shape, ``sum cos(n b) cos(n phi) / (n^2 - 1)^2``
    over n = 2, 4, 6, ..., normalised to 1 at phi = 0 (independent check of the closed form)."""
    n = np.arange(2, 2 * terms + 1, 2, dtype=float)
    coef = np.cos(n * beta) / (n**2 - 1.0) ** 2
    phi = np.atleast_1d(np.asarray(phi, dtype=float))
    s = np.cos(np.outer(phi, n)) @ coef
    return s / coef.sum()


class TableShape(ShapeFunction):
    """A user table of ``w / w0`` over one wave period, as a periodic cubic spline.

    The table is normalised by its value at phi = 0 and must have (nearly) zero mean: an
    inextensible neutral line has ``int w = 0`` over a period.
    """

    def __init__(self, angles: FloatArray, values: FloatArray, waves: int = 2) -> None:
        angles = np.asarray(angles, dtype=float)
        values = np.asarray(values, dtype=float)
        period = 2 * math.pi / waves
        if angles[0] < 0 or angles[-1] >= period:
            raise parameter_error(
                "wave_generator",
                "table",
                f"phi_deg: angles must lie in [0, {math.degrees(period):g}) deg (one wave "
                f"period), got [{math.degrees(angles[0]):g}, {math.degrees(angles[-1]):g}]",
            )
        x = np.append(angles, angles[0] + period)
        y = np.append(values, values[0])
        spline = CubicSpline(x, y, bc_type="periodic")
        f0 = float(spline(0.0))
        if f0 <= 0:
            raise parameter_error(
                "wave_generator",
                "table",
                f"w_rel: value at phi = 0 must be positive (the major axis), got {f0:g}",
            )
        mean = float(spline.integrate(x[0], x[0] + period)) / period / f0
        if abs(mean) > 0.02:
            raise parameter_error(
                "wave_generator",
                "table",
                f"w_rel: mean of w/w0 over a period is {mean:.4f}; an inextensible neutral "
                "line needs a mean of 0 (|mean| <= 0.02); check the data",
            )
        y = (y / f0) - mean
        y[-1] = y[0]
        self._spline = CubicSpline(x, y, bc_type="periodic")
        self._norm = float(self._spline(0.0))
        self._period = period
        self.waves = waves
        self._anti = self._spline.antiderivative()

    def value(self, phi: FloatArray, deriv: int = 0) -> FloatArray:
        """``f = w / w0`` or its ``deriv``-th derivative at material angles ``phi``."""
        p = np.mod(np.asarray(phi, dtype=float), self._period)
        return np.asarray(self._spline(p, deriv)) / self._norm

    def integral(self, phi: FloatArray) -> FloatArray:
        """Integral of ``f`` from 0 to ``phi``."""
        p = np.asarray(phi, dtype=float)
        k = np.floor(p / self._period)
        r = p - k * self._period
        full = float(self._anti(self._period) - self._anti(0.0))
        return (k * full + np.asarray(self._anti(r)) - float(self._anti(0.0))) / self._norm


def make_shape(wg: WaveGeneratorParams, waves: int) -> ShapeFunction:
    """Shape function for the wave-generator parameters."""
    if wg.shape is WaveGeneratorShape.COS2:
        return Cos2Shape(waves=waves)
    if wg.shape is WaveGeneratorShape.FOUR_ROLLER:
        if waves != 2:
            raise parameter_error(
                "wave_generator", "shape", "four_roller needs gear.wave_count = 2"
            )
        return FourRollerShape(beta=wg.installation_angle)
    return TableShape(np.asarray(wg.table_angles), np.asarray(wg.table_values), waves)
