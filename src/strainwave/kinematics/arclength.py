"""Arc-length maps: material angle <-> curve parameter for curves given by their speed."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from scipy.interpolate import CubicSpline

from ..conventions import FloatArray
from ..errors import ConvergenceError

__all__ = ["ArcLengthMap"]


class ArcLengthMap:
    """``phi(q) = scale * int_0^q speed(q') dq'`` for a 2 pi-periodic parameter q, and its inverse.

    The integral is the antiderivative of a periodic cubic spline of the speed on ``samples``
    points (error ~h^4); the inverse is a spline polished by Newton steps to 1e-11 rad.
    """

    def __init__(
        self,
        speed: Callable[[FloatArray], FloatArray],
        scale: float,
        samples: int = 4096,
        polish_steps: int = 3,
    ) -> None:
        self.speed = speed
        self.scale = scale
        self._polish = polish_steps
        q = np.linspace(0.0, 2 * math.pi, samples + 1)
        spl = CubicSpline(q, speed(q), bc_type="periodic")
        self._arc = spl.antiderivative()
        self.total_length = float(self._arc(2 * math.pi))
        self.turn = self.total_length * scale  # material angle of one turn of the parameter
        self._inverse = CubicSpline(scale * np.asarray(self._arc(q)), q)

    def phi_of(self, q: FloatArray) -> FloatArray:
        """Material angle at curve parameter ``q`` (rad)."""
        k = np.floor(np.asarray(q) / (2 * math.pi))
        r = q - 2 * math.pi * k
        return self.turn * k + self.scale * np.asarray(self._arc(r))

    def param_of(self, phi: FloatArray) -> FloatArray:
        """Curve parameter of the material angle phi."""
        phi = np.asarray(phi, dtype=float)
        k = np.floor(phi / self.turn)
        r = phi - self.turn * k
        q = np.asarray(self._inverse(r)) + 2 * math.pi * k
        for _ in range(self._polish):
            q = q - (self.phi_of(q) - phi) / (self.scale * self.speed(q))
        res = np.max(np.abs(self.phi_of(q) - phi), initial=0.0)
        if res > 1e-11:
            raise ConvergenceError(f"arc-length inversion residual {res:.2e} rad > 1e-11 rad")
        return q
