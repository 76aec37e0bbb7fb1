"""Issue 11: ``import strainwave`` defers the numpy submodules scipy's namespace copy touches.

Each check runs in a fresh interpreter (the test process itself has numpy.testing loaded).
"""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

from strainwave._startup import DEFERRED


def _run(code: str) -> str:
    out = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        check=True,
        capture_output=True,
        text=True,
        timeout=120,
    )
    return out.stdout.strip()


def test_a_design_process_never_runs_numpy_f2py_or_testing():
    got = _run(
        f"""
        import sys, types
        import strainwave
        from strainwave import design, load_preset
        import scipy.interpolate, scipy.optimize
        design(load_preset("seed-L50"), extras=False)
        # a loaded module is a plain module again; a deferred one is still the lazy kind
        print(" ".join(
            "lazy" if type(sys.modules[n]) is not types.ModuleType else "loaded"
            for n in {DEFERRED!r}
        ))
        """
    )
    assert got == "lazy lazy"


def test_deferred_modules_work_on_first_use():
    got = _run(
        """
        import strainwave, numpy, sys, types
        import numpy.testing as nt
        nt.assert_allclose(1.0, 1.0 + 1e-12)  # the first attribute read runs the module
        from numpy.testing import assert_array_equal
        assert_array_equal([1], [1])
        print(type(sys.modules["numpy.testing"]) is types.ModuleType,
              numpy.testing is sys.modules["numpy.testing"], callable(numpy.f2py.run_main))
        """
    )
    assert got == "True True True"


@pytest.mark.parametrize("first", DEFERRED)
def test_a_module_already_imported_is_left_alone(first):
    got = _run(
        f"""
        import sys, types
        import {first}
        before = sys.modules["{first}"]
        import strainwave
        print(sys.modules["{first}"] is before, type(before) is types.ModuleType)
        """
    )
    assert got == "True True"
