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

from . import _startup  # noqa: F401  (first: numpy's unused submodules deferred before scipy)
from .design import DesignResult, SectionResult, design
from .errors import (
    ConvergenceError,
    DesignError,
    GeometryError,
    InputError,
    StrainwaveError,
)
from .params import (
    AnalysisParams,
    CupParams,
    DesignParams,
    GearParams,
    WaveGeneratorParams,
)


def __getattr__(name: str) -> object:
    # the TOML loader is an adapter: loaded on first use, so that ``import strainwave`` stays
    # the numerical core (numpy, scipy) only
    if name in ("load_config", "load_preset", "loads_config"):
        from .io import config

        return getattr(config, name)
    raise AttributeError(f"module 'strainwave' has no attribute {name!r}")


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
