"""Fits of manufacturable profiles to conjugate points."""

from .involute_fit import FlankFit, fit_involute_flank, needed_half_angle

__all__ = ["FlankFit", "fit_involute_flank", "needed_half_angle"]
