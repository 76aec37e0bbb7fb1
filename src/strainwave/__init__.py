"""strainwave: spatial circular-spline tooth profiles for cup-type strain wave gears.

The numerical core depends on numpy and scipy only; CAD (``strainwave.cad``), plotting
(``strainwave.plot``) and the report are optional adapters that this module never imports.

>>> from strainwave import load_preset, design
>>> r = design(load_preset("seed-L80"))
>>> round(r.section(5).theta2 * 180 / 3.141592653589793, 4)
1.066
"""

from __future__ import annotations

__version__ = "0.1.0"

from .design import DesignResult, SectionResult, design  # noqa: E402
from .errors import (  # noqa: E402
    ConvergenceError,
    DesignError,
    GeometryError,
    InputError,
    StrainwaveError,
)
from .io.config import load_config, load_preset, loads_config  # noqa: E402
from .params import (  # noqa: E402
    AnalysisParams,
    CupParams,
    DesignParams,
    GearParams,
    WaveGeneratorParams,
)

__all__ = [
    "__version__",
    "design",
    "DesignResult",
    "SectionResult",
    "load_config",
    "load_preset",
    "loads_config",
    "DesignParams",
    "GearParams",
    "WaveGeneratorParams",
    "CupParams",
    "AnalysisParams",
    "StrainwaveError",
    "InputError",
    "DesignError",
    "ConvergenceError",
    "GeometryError",
]
