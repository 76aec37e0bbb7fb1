"""Thin bridge from the CLI to the optional CAD adapter (``strainwave[cad]``)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .errors import StrainwaveError

__all__ = ["run_cad_checked"]


def run_cad_checked(params: Any, result: Any, out_dir: Path, **kw: Any) -> list[Path]:
    """Call :func:`strainwave.cad.command.run_cad`, or say which extra to install."""
    try:
        import build123d  # noqa: F401
    except ImportError:
        raise StrainwaveError(
            'the CAD extra is not installed: pip install "strainwave[cad]"'
        ) from None
    from .cad.command import run_cad  # type: ignore[import-not-found, unused-ignore]

    return list(run_cad(params, result, out_dir, **kw))
