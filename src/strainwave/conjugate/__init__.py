"""The envelope (equation of meshing) solver."""

from .envelope import EnvelopeResult, Flank, solve_envelope

__all__ = ["EnvelopeResult", "Flank", "solve_envelope"]
