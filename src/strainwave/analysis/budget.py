"""Resource guard: the work and peak memory a design will need, estimated from its settings.

:func:`strainwave.design.design` calls :func:`check_budget` before computing anything; a
design whose estimated peak memory exceeds the limit stops with an
:class:`~strainwave.errors.InputError` that states the estimate, the limit and the settings to
change.  The limit is 2 GB unless the keyword ``memory_limit_gb`` of ``design()`` or the
environment variable ``STRAINWAVE_MEMORY_LIMIT_GB`` says otherwise.

The model (docs/performance.md, "Memory").  The largest arrays are built one stage at a
time, so the peak is the largest *stage*, plus what the results keep:

* backlash: blocks of ``BLOCK_ROWS`` material angles of the half-wave grid times the flank
  samples (``flank_samples``; 4x for a non-involute tooth, as in ``design()``), about
  ``BACKLASH_ARRAYS`` float64 arrays of that size live at once;
* envelope: the flank parameters (``flank_samples``; 10x for a non-involute tooth) times the
  bracketing grid of the equation of meshing (``2 pi / waves / Tolerances.bracket_step``);
* swept boundary (non-involute only): the positions times the swept-flank samples
  (``SWEPT_SAMPLES``), and the positions times the node radii;
* kept: ``RESULT_FLOATS`` float64 per position and section (the backlash maps of both flanks
  against the spatial and planar CS and the variant, their masks) and ``SECTION_BYTES`` per
  section (its curves, envelopes and profile).

The work (``points``) is the sum of the stage sizes over sections and both flanks.  The
involute constants were fitted (least squares) to ``tracemalloc``'s peak over nine seed-L80 /
seed-L50 settings (0.05-0.005 deg, 81-600 samples, 2-9 sections): measured / estimated array
peak 0.93-1.31 (seed-L80, 0.02 deg, 200 samples, 2 sections: 7.7 / 7.8 MB); before the blocked
backlash evaluation the same design peaked at 86 MB.  The swept-boundary constants were
calibrated against the peak ``ru_maxrss`` of a fresh process (dcta-100-102, 0.05 deg, 200:
280 / 367 MB; 0.1 deg, 40: 264 / 244 MB).  The estimate counts every position of the grid as
engaged, an upper bound of the backlash stage.
"""

from __future__ import annotations

import math
import os
from typing import TYPE_CHECKING

from ..errors import InputError
from ..tolerances import DEFAULT_TOLERANCES, Tolerances
from .backlash import BLOCK_ROWS

if TYPE_CHECKING:
    from ..params import DesignParams

__all__ = [
    "DEFAULT_MEMORY_LIMIT_GB",
    "MEMORY_LIMIT_ENV",
    "estimate",
    "memory_limit_gb",
    "check_budget",
]

DEFAULT_MEMORY_LIMIT_GB = 2.0
MEMORY_LIMIT_ENV = "STRAINWAVE_MEMORY_LIMIT_GB"

BASE_BYTES = 120 * 2**20
"""Interpreter, numpy and scipy, the neutral curves and the results (measured ~90-120 MB)."""
BACKLASH_ARRAYS = 6.7
"""float64 arrays of (block positions x flank samples) alive at the peak of the backlash stage."""
ENVELOPE_ARRAYS = 4.8
"""float64 arrays of (flank parameters x bracket grid) alive while an envelope is bracketed."""
RESULT_FLOATS = 10.2
"""float64 kept per backlash position and section (maps, masks)."""
SECTION_BYTES = 400_000
"""Kept per section: its neutral curves, envelopes, fit and profile."""
SWEPT_SAMPLES = 600
"""Samples of the FS flank in the swept-boundary sweep (conjugate.swept.swept_flank)."""
SWEPT_ARRAYS = 6.0
SWEPT_RADII = 1500
"""Node radii of a conjugate CS flank (a few hundred to ~2000 on the DCTA preset)."""
NON_INVOLUTE_BACKLASH_FACTOR = 4
NON_INVOLUTE_ENVELOPE_FACTOR = 10


def estimate(params: DesignParams, tolerances: Tolerances = DEFAULT_TOLERANCES) -> tuple[int, int]:
    """``(points, bytes)``: the sample points a design evaluates and its estimated peak memory.

    ``points`` counts (position x flank sample) pairs over every section and both flanks
    (backlash, envelope bracketing and, for a non-involute tooth, the swept boundary);
    ``bytes`` is the estimated peak resident memory of the process (see the module docstring).
    """
    geom = params.gear.geometry
    an = params.analysis
    half = math.pi / int(geom.wave_count)
    n_phi = int(round(2 * half / an.backlash_step))
    n_grid = max(int(math.ceil(2 * half / tolerances.bracket_step)), 8) + 1
    involute = geom.is_involute
    n_bl = an.flank_samples * (1 if involute else NON_INVOLUTE_BACKLASH_FACTOR)
    n_env = an.flank_samples * (1 if involute else NON_INVOLUTE_ENVELOPE_FACTOR)
    sections = int(params.cup.section_count)
    backlash = n_phi * n_bl
    envelope = n_env * n_grid
    swept = 0 if involute else n_phi * max(SWEPT_SAMPLES, SWEPT_RADII)
    points = sections * 2 * (backlash + envelope + swept)
    block = min(n_phi, BLOCK_ROWS) * n_bl
    stage = max(BACKLASH_ARRAYS * block, ENVELOPE_ARRAYS * envelope, SWEPT_ARRAYS * swept)
    kept = sections * (SECTION_BYTES + 8 * RESULT_FLOATS * n_phi)
    return int(points), int(BASE_BYTES + kept + 8 * stage)


def memory_limit_gb(limit: float | None = None) -> float:
    """The memory limit in GB (2**30 bytes): ``limit`` if given, else the environment
    variable ``STRAINWAVE_MEMORY_LIMIT_GB``, else 2."""
    if limit is not None:
        value, key = limit, "memory_limit_gb"
    else:
        env = os.environ.get(MEMORY_LIMIT_ENV)
        if env is None or not env.strip():
            return DEFAULT_MEMORY_LIMIT_GB
        key = MEMORY_LIMIT_ENV
        try:
            value = float(env)
        except ValueError:
            raise InputError(key, f"must be a number of GB, got {env!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise InputError(key, f"must be a positive number of GB, got {value!r}")
    return float(value)


def _fmt(x: float) -> str:
    return f"{x:.6g}"


def check_budget(
    params: DesignParams,
    limit_gb: float | None = None,
    tolerances: Tolerances = DEFAULT_TOLERANCES,
) -> tuple[int, int]:
    """Raise :class:`~strainwave.errors.InputError` if the estimated peak memory of designing
    ``params`` exceeds the limit (:func:`memory_limit_gb`); return the estimate otherwise."""
    limit = memory_limit_gb(limit_gb)
    points, need = estimate(params, tolerances)
    if need > limit * 2**30:
        an = params.analysis
        step = _fmt(math.degrees(an.backlash_step))
        raise InputError(
            "analysis.backlash_step_deg",
            f"{step} deg with analysis.flank_samples = {an.flank_samples} over "
            f"{params.cup.section_count} sections needs about {need / 2**30:.1f} GB of memory "
            f"({points:.3g} sample points; limit {_fmt(limit)} GB); raise backlash_step_deg or "
            f"lower flank_samples, or set {MEMORY_LIMIT_ENV}",
        )
    return points, need
