"""Coning of the cup: the major-axis displacement w0 of each transverse section."""

from __future__ import annotations

import numpy as np

from ..params import ConingLaw, CupParams

__all__ = ["section_displacements"]


def section_displacements(cup: CupParams, w0_reference: float) -> list[float]:
    """w0 (mm) of every section, open end first.

    * ``straight``: straight generatrix, w0 proportional to the distance l from the diaphragm,
      ``w0_k = w0_ref l_k / l_ref`` (docs/method.md); with a pivot at l_p (the generatrix turns
      about l_p instead of the diaphragm) ``w0_k = w0_ref (l_k - l_p) / (l_ref - l_p)``.
    * ``table``: the user table of w0 against l, interpolated linearly and scaled so that the
      reference section has ``w0_ref``.
    * ``none``: every section has ``w0_ref`` (a cylindrical, non-coning deformation).
    """
    pos = np.asarray(cup.axial_positions())
    l_ref = cup.reference_position()
    if cup.coning is ConingLaw.STRAIGHT:
        piv = cup.coning_pivot
        return [float(w0_reference * (p - piv) / (l_ref - piv)) for p in pos]
    if cup.coning is ConingLaw.NONE:
        return [float(w0_reference)] * len(pos)
    tab_l = np.asarray(cup.table_positions)
    tab_w = np.asarray(cup.table_w0)
    scale = w0_reference / float(np.interp(l_ref, tab_l, tab_w))
    return [float(scale * np.interp(p, tab_l, tab_w)) for p in pos]
