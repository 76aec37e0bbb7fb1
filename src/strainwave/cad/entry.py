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

    outer = getattr(getattr(params, "cup", None), "circular_spline_outer_radius", None)
    if outer is not None:
        root = max(s.profile.root_radius for s in result.sections)
        if outer <= root:
            raise StrainwaveError(
                f"cup.circular_spline_outer_radius_mm: got {outer} mm; it must exceed the CS "
                f"root radius {root:.4f} mm"
            )
        kw.setdefault("outer_radius", outer)
    return list(run_cad(params, result, out_dir, **kw))
