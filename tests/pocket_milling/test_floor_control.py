"""The floor pass under FCM (pocket_milling.floor_control): the controllers' loop on the pocket floor's stiffness."""

import numpy as np
import pytest

from pocket_milling.floor_control import FloorStiffnessMap, floor_pass
from pocket_milling.layout import PocketProfile
from pocket_milling.model import PocketPartModel, PocketSolver
from pocket_milling.process import pocket_tool, published_coefficients


@pytest.fixture(scope="module")
def solver():
    profile = PocketProfile(length_mm=42, width_mm=44, height_mm=20, pocket_length_mm=40, pocket_width_mm=30,
                            pocket_depth_mm=10, floor_mm=2, wall_mm=2, columns=1, rows=1)
    return PocketSolver(PocketPartModel(profile=profile, element_mm=10.0))


def test_floor_map_reproduces_the_solid_at_its_grid_points_and_interpolates_compliance(solver):
    smap = FloorStiffnessMap(solver, 1, n_u=3, n_v=3)
    x0, y0 = smap.origin
    u, v = smap.u[1], smap.v[2]
    direct = solver.stiffness([solver.floor_patch(1, u, v)])[0]
    assert smap.stiffness_N_per_mm(x0 + u, y0 + v) == pytest.approx(direct, rel=1e-9)
    # half-way between grid points: the mean of the neighbours' compliances (bilinear in compliance)
    g = smap.compliance_mm_per_N
    mid = 1 / smap.stiffness_N_per_mm(x0 + 0.5 * (smap.u[0] + smap.u[1]), y0 + smap.v[0])
    assert mid == pytest.approx(0.5 * (g[0, 0] + g[1, 0]), rel=1e-12)


@pytest.mark.slow   # two closed-loop passes of ~4000 samples: ~5 s idle
def test_fcm_holds_60_N_and_lowers_the_floor_error_by_about_Fs_over_k(solver):
    co, _ = published_coefficients()
    fp = floor_pass(solver, 1, pocket_tool(), co, spacing_mm=2.0)
    settled = fp.fcm.support_force_N[fp.fcm.support_force_N.size // 2:]
    assert np.mean(settled) == pytest.approx(60.0, rel=0.03)
    # the plant is d' = d0 + (Fs - Fc(d'))/k: the push lowers the SLE by Fs/k less the force's
    # response to the deeper cut (dFz/da / k ~ 0.1 here): 15 % band
    drop = np.mean(fp.unsupported.sle_mm - fp.fcm.sle_mm)
    assert drop == pytest.approx(np.mean(fp.fcm.support_force_N / fp.fcm.stiffness_N_per_mm), rel=0.15)
    assert np.all(fp.unsupported.support_force_N == 0)
