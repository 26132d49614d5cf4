"""The supported SLE through the coupled FRF (issue 18 §1): the single-mode analytic case and k_s -> 0."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from forcecoef.model import Cut
from forcecoef.scenario import load_scenario
from sle_models._common import nominal_force_samples, resolve_discs
from sle_models.frequency import frequency, sle_at_speeds
from sle_models.prediction import SLECase
from stiffness.contact import SupportCoupling
from stiffness.frf import ModalFRF

SCENARIO = load_scenario("scenario_peripheral")


def _case(frf, rpm=7000.0, depth=10.0):
    base = SCENARIO.cut
    cut = Cut(feed_mm_per_tooth=base.feed_mm_per_tooth, axial_depth_mm=depth, radial_depth_mm=base.radial_depth_mm,
              rpm=rpm, milling=base.milling)
    return SLECase(scenario=dataclasses.replace(SCENARIO, cut=cut), x_mm=[-125.0], frf=frf, y_mm=-6.0)


def _sdof(fn, zeta, k, k_s=0.0, c_s=0.0):
    """The single mode with the head at its point: k + k_s, c + c_s, the same mass. [mm/N]"""
    m = k / (2 * math.pi * fn) ** 2
    c = 2 * zeta * math.sqrt(k * m)
    kk, cc = k + k_s, c + c_s
    return ModalFRF.single_mode(math.sqrt(kk / m) / (2 * math.pi), cc / (2 * math.sqrt(kk * m)), kk)


@pytest.mark.parametrize("rpm", [7000.0, 13150.0, 21000.0])
@pytest.mark.parametrize("control", ["force", "position"])
def test_single_mode_supported_sle_is_the_sdof_with_k_plus_ks(rpm, control):
    # wall mode and head at the same point: every harmonic k >= 1 sees the SDOF with k + k_s, c + c_s.
    # At 0 Hz force control holds the mean contact force (the mean cutting force acts through 1/k),
    # position control keeps the spring (1/(k + k_s)); Fs acts through 1/k in both. Both sides use
    # the same force samples, so they agree to rounding; 1e-6 mm is the tolerance.
    fn, zeta, k, k_s, c_s, fs = 800.0, 0.03, 3000.0, 9000.0, 0.4, 120.0
    wall = ModalFRF.single_mode(fn, zeta, k)
    got = frequency(_case(wall, rpm), fs, support=SupportCoupling(k_s, c_s, control=control)).sle_mm[0]
    held = _case(_sdof(fn, zeta, k, k_s, c_s), rpm)
    expected = frequency(held, 0.0).sle_mm[0] - fs / k
    if control == "force":
        mean = float(np.mean(nominal_force_samples(held, n_discs=resolve_discs(held, None),
                                                   steps_per_tooth=360).over_period_N))
        expected += mean * (1.0 / k - 1.0 / (k + k_s))
    assert abs(got - expected) < 1e-6


def test_coupled_receptance_of_one_mode_is_the_sdof():
    f = np.linspace(0.0, 4000.0, 801)[1:]
    wall = ModalFRF.single_mode(800.0, 0.03, 3000.0)
    coupled = SupportCoupling(9000.0, 0.4).couple(wall.receptance_mm_per_N(f), f)
    np.testing.assert_allclose(coupled, _sdof(800.0, 0.03, 3000.0, 9000.0, 0.4).receptance_mm_per_N(f), rtol=1e-12)


def test_a_robot_spring_in_series_softens_the_head():
    # k_s and k_r in series: a robot as stiff as the contact halves it; a rigid robot changes nothing
    f = np.array([0.0, 500.0])
    same = SupportCoupling(4000.0, 0.0, robot_stiffness_N_per_mm=4000.0, control="position")
    np.testing.assert_allclose(same.impedance_N_per_mm(f), [2000.0, 2000.0])
    assert SupportCoupling(4000.0, 0.0, control="force").impedance_N_per_mm(0.0) == 0.0


@settings(max_examples=25, deadline=None)
@given(fn=st.floats(300.0, 3000.0), zeta=st.floats(0.005, 0.1), k=st.floats(500.0, 2e4),
       rpm=st.floats(3000.0, 25000.0), fs=st.floats(0.0, 400.0), control=st.sampled_from(["force", "position"]))
def test_a_vanishing_head_gives_the_unsupported_answer(fn, zeta, k, rpm, fs, control):
    wall = ModalFRF.single_mode(fn, zeta, k)
    case = _case(wall, rpm, depth=10.0)
    bare = frequency(case, fs).sle_mm[0]
    tiny = frequency(case, fs, support=SupportCoupling(1e-7, 1e-10, control=control)).sle_mm[0]
    assert abs(tiny - bare) < 1e-6
    assert frequency(case, fs, support=SupportCoupling(0.0, 0.0, control=control)).sle_mm[0] == bare


def test_a_stiff_head_flattens_the_resonant_sle_peak():
    # near a tooth-passing resonance the unsupported SLE swings; with the head it is nearly static
    wall = ModalFRF.single_mode(800.0, 0.02, 3000.0)
    rpm = np.linspace(22000.0, 26000.0, 9)  # 2 flutes: tooth frequency 733-867 Hz crosses 800 Hz
    kw = dict(depth_mm=10.0, x_mm=-125.0, y_mm=-6.0)
    bare = sle_at_speeds(SCENARIO, wall, rpm, **kw)
    held = sle_at_speeds(SCENARIO, wall, rpm, support=SupportCoupling(2e4, 1.0), **kw)
    assert np.ptp(held) < 0.2 * np.ptp(bare)
