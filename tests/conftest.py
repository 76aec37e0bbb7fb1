import functools

import pytest

from strainwave import design, load_preset


@functools.cache
def _design(name: str):
    return design(load_preset(name))


@pytest.fixture(scope="session")
def seed80():
    return _design("seed-L80")


@pytest.fixture(scope="session")
def seed50():
    return _design("seed-L50")
