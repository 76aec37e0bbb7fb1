"""Wave-generator shapes, neutral curves, coning and tooth placement."""

from .motion import gear_ratio, meshing_function, tooth_to_cs, tooth_to_cs_pairwise, wg_angle
from .neutral_curve import CurveFrame, ExactCurve, FirstOrderCurve, NeutralCurve, RigidCircle
from .shapes import (
    Cos2Shape,
    FourRollerShape,
    ShapeFunction,
    TableShape,
    four_roller_series,
    make_shape,
)

__all__ = [
    "gear_ratio",
    "meshing_function",
    "tooth_to_cs",
    "tooth_to_cs_pairwise",
    "wg_angle",
    "CurveFrame",
    "ExactCurve",
    "FirstOrderCurve",
    "NeutralCurve",
    "RigidCircle",
    "Cos2Shape",
    "FourRollerShape",
    "ShapeFunction",
    "TableShape",
    "four_roller_series",
    "make_shape",
]
