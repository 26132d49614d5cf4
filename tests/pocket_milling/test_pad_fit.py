"""The pad identified from supported tap tests (pocket_milling.pad_fit) on a small one-pocket solid."""

import numpy as np
import pytest

from pocket_milling.layout import PocketProfile
from pocket_milling.model import Pad, PocketPartModel, PocketSolver
from pocket_milling.pad_fit import bed_for_point_stiffness, fit_pad, synthetic_supported_tap


@pytest.fixture(scope="module")
def solver():
    profile = PocketProfile(length_mm=42, width_mm=44, height_mm=20, pocket_length_mm=40, pocket_width_mm=30,
                            pocket_depth_mm=10, floor_mm=2, wall_mm=2, columns=1, rows=1)
    return PocketSolver(PocketPartModel(profile=profile, element_mm=10.0))


@pytest.mark.slow   # ~15 bed solves in a root find: ~2 s idle, more on a loaded machine
def test_the_static_bed_inversion_returns_the_bed_that_made_the_point_stiffness(solver):
    patch, pad = solver.floor_patch(1, 20, 15), Pad(size_mm=16.0)
    g0 = solver.compliance([patch])[0, 0]
    gs = solver.compliance([patch], pad_pocket=1, pad=Pad(size_mm=16.0, stiffness_N_per_mm3=2.5))[0, 0]
    assert bed_for_point_stiffness(solver, patch, 1, pad, 1 / gs - 1 / g0) == pytest.approx(2.5, rel=1e-4)


@pytest.mark.slow   # two eigen-solves and a nonlinear fit: ~10 s
def test_round_trip_of_a_model_made_supported_tap_recovers_k_a_within_25_percent(solver):
    # the data come from the distributed bed on 12 modes; the fit is a point contact on the unsupported
    # modes, mapped back through the static bed: a model-form bias (+10 to +18 % seen on 0.5-8 N/mm^3
    # on a 5 mm grid), not noise; 25 % bounds it
    patch = solver.floor_patch(1, 20, 15)
    truth = Pad(size_mm=16.0, stiffness_N_per_mm3=2.0, damping_N_s_per_mm3=4e-5)
    H, tap = synthetic_supported_tap(solver, patch, 1, truth, np.linspace(200, 20000, 120),
                                     density_t_per_mm3=2.81e-9, damping_ratio=0.02)
    fit = fit_pad(solver, patch, 1, Pad(size_mm=16.0), H, [tap])
    assert fit.pad.stiffness_N_per_mm3 == pytest.approx(2.0, rel=0.25)
    assert fit.pad.damping_N_s_per_mm3 > 0
