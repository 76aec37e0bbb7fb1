"""Backlash maps, meshing intervals, engaged teeth."""

from .backlash import CircularSplineProfile, backlash_curves, engaged_pairs, intervals_where

__all__ = ["CircularSplineProfile", "backlash_curves", "engaged_pairs", "intervals_where"]
