"""Session-wide design results, computed once per test run.

``preset_result(name)`` designs a preset once per session (the DCTA preset takes ~14 s);
``seed80`` / ``seed50`` / ``dcta`` are the common ones as fixtures.
"""

import functools

import pytest

from strainwave import design, load_preset


@functools.cache
def _design(name: str):
    return design(load_preset(name))


@pytest.fixture(scope="session")
def preset_result():
    """A function ``name -> DesignResult`` of the presets, cached for the session."""
    return _design


@pytest.fixture(scope="session")
def seed80():
    return _design("seed-L80")


@pytest.fixture(scope="session")
def seed50():
    return _design("seed-L50")


@pytest.fixture(scope="session")
def dcta():
    return _design("dcta-100-102")
