"""The envelope (equation of meshing) solver."""

from .envelope import EnvelopeResult, Flank, solve_envelope, solve_envelopes

__all__ = ["EnvelopeResult", "Flank", "solve_envelope", "solve_envelopes"]
