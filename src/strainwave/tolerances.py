"""The numerical tolerances of strainwave, each with its unit and its reason."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Tolerances", "DEFAULT_TOLERANCES"]


@dataclass(frozen=True)
class Tolerances:
    """Tolerances used by the solvers.

    Attributes
    ----------
    meshing_root_xtol : float, rad
        Absolute tolerance on the motion parameter phi when solving the equation of meshing.
        1e-14 rad moves a point 50 mm from the axis by 5e-13 mm, far below any reported figure.
    bracket_step : float, rad
        Step of the phi grid on which sign changes of the meshing function are searched.
        0.25 deg is finer than the spacing of distinct branches seen in practice (>= 5 deg), so
        no pair of roots is hidden inside one step.
    exact_kinematics_samples : int, 1
        Samples per revolution for the arc-length integral of the exact kinematics.  With a cubic
        spline the interpolation error is ~h^4 |f''''| / 384 < 1e-14 rad at 4096.
    newton_polish_steps : int, 1
        Newton steps that polish the inverse arc-length map psi(phi) (quadratic convergence).
    """

    meshing_root_xtol: float = 1e-14
    bracket_step: float = 0.25 * 3.141592653589793 / 180.0
    exact_kinematics_samples: int = 4096
    newton_polish_steps: int = 3


DEFAULT_TOLERANCES = Tolerances()
