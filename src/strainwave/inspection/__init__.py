"""Inspection and manufacturing data of a design: balls, lead, topography, CMM points, EDM
contours (docs/inspection.md).  :func:`write_inspection` writes the ``inspection/`` folder."""

from .sheet import write_inspection

__all__ = ["write_inspection"]
