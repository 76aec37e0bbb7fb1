"""Issue 11: the bundle's speed-ups keep its files.

The CSV writers format whole columns at once (:func:`strainwave.io.tables.fmt_column`); every
string must be the one :func:`strainwave.io.tables.fmt` (the per-value formatter, kept as the
reference) gives, including the spelled-out non-finite values and negative values that round
to zero.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from strainwave.io.tables import fmt, fmt_column


def _corpus() -> np.ndarray:
    rng = np.random.default_rng(11)
    special = [0.0, -0.0, math.nan, -math.nan, math.inf, -math.inf, 1e300, -1e300, 5e-324]
    edges = []
    for d in range(0, 13):
        u = 10.0**-d
        edges += [u, -u, 0.5 * u, -0.5 * u, 0.49999 * u, -0.49999 * u, 0.50001 * u, -0.50001 * u]
        edges += [np.nextafter(-0.5 * u, 0.0), np.nextafter(-0.5 * u, -1.0), -1.999 * u, -2 * u]
    wide = rng.standard_normal(4000) * 10.0 ** rng.integers(-14, 4, 4000)
    return np.concatenate([special, edges, wide, -np.abs(wide) * 1e-6])


@pytest.mark.parametrize("decimals", [0, 3, 4, 6, 9, 12])
def test_fmt_column_is_fmt_of_every_value(decimals):
    values = _corpus()
    got = fmt_column(values, decimals)
    want = [fmt(v, decimals) for v in values]
    assert got == want
    # the cases fmt mends really occur in the corpus (the test could otherwise not fail)
    assert "nan" in got and "inf" in got and "-inf" in got
    assert any(set(w) <= set("0.") for w in want) and not any(
        w.startswith("-") and set(w[1:]) <= set("0.") for w in want
    )


def test_fmt_column_takes_lists_and_empty_columns():
    assert fmt_column([], 4) == []
    assert fmt_column([1.0, -0.00001], 4) == ["1.0000", "0.0000"]
    assert fmt_column(np.array([[1.5], [2.25]]), 1) == ["1.5", "2.2"]  # half to even, as fmt
