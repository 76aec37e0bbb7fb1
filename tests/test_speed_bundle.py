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


def _saved_bytes(fig, tmp_path, name, pin: bool) -> dict[str, bytes]:
    from strainwave.plot import _style

    real = _style._pin_empty_labels, _style._pin_titles
    if not pin:  # the saving as it was: every axis label and title placed automatically
        _style._pin_empty_labels = lambda fig: []  # type: ignore[assignment]
        _style._pin_titles = lambda fig: []  # type: ignore[assignment]
    try:
        paths = _style.save_figure(fig, tmp_path / name)
    finally:
        _style._pin_empty_labels, _style._pin_titles = real  # type: ignore[assignment]
    return {p.suffix: p.read_bytes() for p in paths}


def _stems() -> list[str]:
    try:
        from strainwave.plot import FIGURES
    except ImportError:  # pragma: no cover - the plot extra missing
        return []
    return [s.stem for s in FIGURES]


@pytest.mark.parametrize("stem", _stems())
def test_pinned_labels_and_titles_leave_the_files_byte_identical(seed80, tmp_path, stem):
    """Empty axis labels get a fixed place and titles that nothing can move stay at y = 1
    while saving (no tick boxes of sibling axes to measure); the SVG and PNG are the bytes of
    matplotlib's automatic placement, for every bundle figure (the section parameters have a
    secondary top axis, under which a title must still move)."""
    pytest.importorskip("matplotlib")
    from strainwave.plot import FIGURES

    spec = next(s for s in FIGURES if s.stem == stem)
    fast = _saved_bytes(spec.build(seed80), tmp_path, "fast", pin=True)
    slow = _saved_bytes(spec.build(seed80), tmp_path, "slow", pin=False)
    assert fast.keys() == {".svg", ".png"}
    assert fast == slow


@pytest.mark.parametrize("case", ["offset text", "top ticks", "plain"])
def test_a_title_that_may_move_is_left_to_matplotlib(tmp_path, case):
    pytest.importorskip("matplotlib")
    import numpy as np
    from matplotlib.figure import Figure

    from strainwave.plot import _style

    def build():
        fig = Figure(figsize=(4, 3), layout="constrained")
        ax = fig.add_subplot()
        scale = 1e-7 if case == "offset text" else 1.0  # "1e-7" above the y axis
        ax.plot(np.arange(5.0), scale * np.arange(5.0) ** 2)
        if case == "top ticks":
            ax.xaxis.tick_top()
        ax.set_title("a title")
        return fig

    import matplotlib as mpl

    fig = build()
    with mpl.rc_context(_style.RC):
        _style._lay_out(fig, fig.get_layout_engine())
        assert bool(_style._pin_titles(fig)) is (case == "plain")
    assert _saved_bytes(build(), tmp_path, "a", True) == _saved_bytes(build(), tmp_path, "b", False)


def test_saving_gives_the_automatic_label_placement_back(seed80, tmp_path):
    pytest.importorskip("matplotlib")
    from strainwave.plot import FIGURES, save_figure

    spec = next(s for s in FIGURES if s.stem == "backlash_curves")
    fig = spec.build(seed80)
    empty = [a for ax in fig.get_axes() for a in (ax.xaxis, ax.yaxis) if not a.label.get_text()]
    assert empty  # the grid's inner labels are empty: the case this is about
    save_figure(fig, tmp_path / "a", ("png",))
    assert all(a._autolabelpos for a in empty)
    # a label set after saving is placed as on a figure that was never saved before
    ax = fig.get_axes()[0]
    ax.set_xlabel("later")
    save_figure(fig, tmp_path / "b", ("png",))
    fresh = spec.build(seed80)
    fresh.get_axes()[0].set_xlabel("later")
    save_figure(fresh, tmp_path / "c", ("png",))
    # (a second constrained layout of the same figure moves things by ~1e-14 px)
    want = fresh.get_axes()[0].xaxis.label.get_position()
    assert ax.xaxis.label.get_position() == pytest.approx(want, abs=1e-9)
