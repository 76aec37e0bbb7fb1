"""Pure-numpy curve primitives."""

from .involute import InvoluteFlank, cs_space_half_angle, inv, roll_angle, seed_involute

__all__ = ["InvoluteFlank", "cs_space_half_angle", "inv", "roll_angle", "seed_involute"]
