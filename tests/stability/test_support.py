"""The support as a spring-damper: receptance coupling, and the tap-test anchor of App. C.5."""

from __future__ import annotations

import numpy as np
import pytest

from stability import CuttingProcess, WallDynamics, coupled_receptance
from stability.sdm import sdm_envelope
from stability.support import hertz_contact_stiffness, peak_receptance, wall_dynamics_from_fe

F = np.array([700.0, 1500.0])
ZETA = np.array([0.02, 0.03])
PHI_CUT = np.array([0.8, -0.5]) * 2 * np.pi * F / np.sqrt(3000.0)
PHI_SUP = np.array([0.6, 0.9]) * 2 * np.pi * F / np.sqrt(3000.0)


def modal_sum(freq, a, b):
    omega, w = 2 * np.pi * F, 2 * np.pi * freq[:, None]
    return np.sum(a * b / (omega**2 - w**2 + 2j * ZETA * omega * w), axis=1)


@pytest.mark.parametrize("k_s,c_s", [(500.0, 0.0), (5e3, 0.5), (0.0, 1.0)])
def test_modal_support_is_receptance_coupling(k_s, c_s):
    wall = WallDynamics(natural_frequency_Hz=F, damping_ratio=ZETA, shape_at_cut=PHI_CUT)
    supported = wall.with_support(k_s, c_s, PHI_SUP)
    f = np.linspace(10, 3000, 997)
    expected = coupled_receptance(modal_sum(f, PHI_CUT, PHI_CUT), modal_sum(f, PHI_CUT, PHI_SUP),
                                  modal_sum(f, PHI_SUP, PHI_SUP), k_s, c_s, f)
    np.testing.assert_allclose(supported.receptance_mm_per_N(f), expected, rtol=1e-9)


def test_a_support_at_the_cutting_point_raises_the_lobes():
    p = CuttingProcess(flutes=2, ktc_N_per_mm2=1168, krc_N_per_mm2=632, radial_immersion=0.1)
    wall = WallDynamics.from_modes([800.0], [0.02], [3000.0])
    rpm = np.linspace(8000, 16000, 9)
    bare = sdm_envelope(p, wall, rpm, 10.0, n_depths=40)["depth_limit_mm"]
    held = sdm_envelope(p, wall.with_support(3000.0, 0.2), rpm, 60.0, n_depths=60)["depth_limit_mm"]
    assert np.all(held > 2 * bare)


@pytest.fixture(scope="module")
def plate_point_1():
    from stiffness.maps import Wall
    from stiffness.modal import modal_analysis
    from stiffness.registry import build_map

    smap = build_map("plate", wall=Wall())
    return smap, modal_analysis(smap, 20)


def test_tap_test_anchor_95_percent_lower_and_little_change_with_force(plate_point_1):
    # thesis App. C.5 / D.2 Fig 6: at point 1 (Xw = -10, Yw = -6 mm) the tap-test FRF amplitude is about
    # 95 % lower with 120 N of support, and 120/200/280 N differ little. The contact values that
    # reproduce it with the plate model (Rayleigh alpha = 1, beta = 2e-5): k = 1e4 N/mm at 120 N
    # (Hertzian, k ~ F^(1/3)) and c = 0.3 N s/mm. "About 95 %" read from a figure: +-1 point.
    smap, basis = plate_point_1
    wall, warnings = wall_dynamics_from_fe(smap, -10.0, -6.0, modes=basis)
    assert warnings == []
    bare, _ = peak_receptance(wall, 6000.0)
    reduction = {}
    for force in (120.0, 200.0, 280.0):
        k = float(hertz_contact_stiffness(force, 1e4))
        held, _ = peak_receptance(wall.with_support(k, 0.3), 6000.0)
        reduction[force] = 1 - held / bare
    assert 0.94 <= reduction[120.0] <= 0.96
    # little difference: within 1.5 points of the 120 N case, and monotonic in the force
    assert abs(reduction[280.0] - reduction[120.0]) < 0.015
    assert reduction[120.0] < reduction[200.0] < reduction[280.0]


def test_support_point_off_the_cut_uses_the_cross_frf(plate_point_1):
    smap, basis = plate_point_1
    cut = (-10.0, -6.0)
    near, _ = wall_dynamics_from_fe(smap, *cut, modes=basis, support_xy_mm=(-20.0, -6.0),
                                    support_stiffness_N_per_mm=1e4)
    far, _ = wall_dynamics_from_fe(smap, *cut, modes=basis, support_xy_mm=(-240.0, -6.0),
                                   support_stiffness_N_per_mm=1e4)
    bare, _ = wall_dynamics_from_fe(smap, *cut, modes=basis)
    p = [peak_receptance(d, 6000.0)[0] for d in (bare, near, far)]
    # a support 10 mm away holds the cutting point; one at the far end of the wall barely does
    assert p[1] < 0.3 * p[0] and p[2] > 0.5 * p[0]


def test_a_modal_frf_plugs_in_and_a_large_static_correction_is_named():
    from stiffness.frf import ModalFRF

    frf = ModalFRF(natural_frequency_Hz=[800.0, 1150.0], damping_ratio=[0.02, 0.03],
                   modal_compliance_mm_per_N=[1 / 3000.0, 1 / 4000.0], residual_mm_per_N=0.0)
    wall, warnings = WallDynamics.from_modal_frf(frf)
    f = np.linspace(100, 3000, 301)
    np.testing.assert_allclose(wall.receptance_mm_per_N(f), frf.receptance_mm_per_N(f), rtol=1e-12)
    assert warnings == []
    lossy = ModalFRF(natural_frequency_Hz=[800.0], damping_ratio=[0.02], modal_compliance_mm_per_N=[1 / 3000.0],
                     residual_mm_per_N=1 / 6000.0)
    _, warnings = WallDynamics.from_modal_frf(lossy)
    assert len(warnings) == 1 and "33 %" in warnings[0]
