"""CAD adapter (optional extra ``strainwave[cad]``): solids, STEP/STL export and solid checks.

Only this subpackage imports build123d / OCP / trimesh / manifold3d; ``import strainwave``
never does.  Importing :mod:`strainwave.cad` without the extra raises
:class:`CadExtraMissingError` telling which extra to install.

Frames follow :mod:`strainwave.conventions`; the axial coordinate of every solid is
``z = l`` (distance from the diaphragm, mm), so section k lies in the plane ``z = l_k``
and section 1 (open end) is the highest plane ``z = L``.
"""

from __future__ import annotations

from ..errors import StrainwaveError

__all__ = ["CadExtraMissingError", "CadError"]


class CadExtraMissingError(StrainwaveError, ImportError):
    """The optional CAD dependencies are not installed."""


class CadError(StrainwaveError, RuntimeError):
    """A CAD construction, check or export failed."""


def _require() -> None:
    missing = []
    for mod in ("OCP", "build123d", "trimesh", "manifold3d"):
        try:
            __import__(mod)
        except ImportError:
            missing.append(mod)
    if missing:
        raise CadExtraMissingError(
            f"strainwave cad needs {', '.join(missing)}: install the extra with "
            f'pip install "strainwave[cad]"'
        )


_require()
