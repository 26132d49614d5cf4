"""Shared fixtures for the stiffness tests."""

import pytest

from stiffness.plate import PlateModel, PlateStiffnessMap


@pytest.fixture(scope="session")
def plate5():
    """The nominal clamped plate on the default 5 mm mesh (built once)."""
    return PlateStiffnessMap(PlateModel(mesh_size_mm=5.0))


@pytest.fixture(scope="session")
def plate10():
    """A coarse 10 mm mesh of the nominal plate (converged to ~0.03 % at the measured points)."""
    return PlateStiffnessMap(PlateModel(mesh_size_mm=10.0))


def pytest_collection_modifyitems(config, items):
    """Skip tests marked slow unless the run selects them (``-m slow``)."""
    if "slow" in (config.getoption("-m") or ""):
        return
    skip = pytest.mark.skip(reason="slow (solid-model comparisons): run with -m slow")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)
