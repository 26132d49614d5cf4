"""sdm with the helix resolved by axial discs (stability.sdm_helix), checked three ways."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stability import CuttingProcess, WallDynamics
from stability.lobes import stability_lobes
from stability.sdm import sdm_envelope
from stability.sdm_helix import helix_envelope, helix_step_grid
from stability.timedomain import chatter_indicator, simulate_cut

KTC, KRC = 1168.0, 632.0
#: a stiff single mode, so the limits are deep enough (20 mm) for the helix lag kappa a to matter
STIFF = WallDynamics.from_modes([875.0], [0.02], [20000.0])
#: 10 % immersion, 2 flutes, D20, 30 deg: at 12000 rpm straight flutes give a flip lobe at 17.2 mm, the
#: helix (kappa a = 0.8 rad against a 0.64 rad arc) turns it into a Hopf limit at 22.0 mm
HELICAL = CuttingProcess(flutes=2, ktc_N_per_mm2=KTC, krc_N_per_mm2=KRC, radial_immersion=0.1, helix_deg=30.0,
                         diameter_mm=20.0)
RPM = 12000.0


def test_zero_helix_reproduces_the_straight_flute_sdm_exactly():
    straight = CuttingProcess(flutes=2, ktc_N_per_mm2=KTC, krc_N_per_mm2=KRC, radial_immersion=0.1, diameter_mm=20.0)
    rpm = np.linspace(6000, 16000, 3)
    a = sdm_envelope(straight, STIFF, rpm, 60.0, n_depths=15, steps=12)
    b = helix_envelope(straight, STIFF, rpm, 60.0, n_depths=15, steps=12, discs=7)
    np.testing.assert_array_equal(a["depth_limit_mm"], b["depth_limit_mm"])
    np.testing.assert_array_equal(a["kind"], b["kind"])


@settings(max_examples=30, deadline=None)
@given(helix=st.floats(-50, 50), depth=st.floats(0.1, 80.0), immersion=st.floats(0.02, 1.0),
       flutes=st.integers(1, 6))
def test_the_helix_keeps_the_mean_specific_force(helix, depth, immersion, flutes):
    """Averaged over a tooth period, h_a is the straight-flute mean (why the zero-order solution cannot see it)."""
    p = CuttingProcess(flutes=flutes, ktc_N_per_mm2=KTC, krc_N_per_mm2=KRC, radial_immersion=immersion,
                       helix_deg=helix, diameter_mm=16.0)
    dphi, h = helix_step_grid(p, [depth], depth, steps=15, discs=40)
    assert dphi.sum() == pytest.approx(p.tooth_angle_rad, rel=1e-12)
    mean = float(np.sum(h[0] * dphi) / dphi.sum())
    assert mean == pytest.approx(KTC * p.directional_factor, rel=1e-9, abs=1e-9 * KTC)


def test_the_limit_converges_in_the_discs():
    limits = [helix_envelope(HELICAL, STIFF, [RPM], 60.0, n_depths=30, steps=30, discs=d)["depth_limit_mm"][0]
              for d in (10, 40, 160)]
    assert abs(limits[1] / limits[2] - 1) < 2e-3, limits  # measured 4e-4
    assert abs(limits[0] / limits[2] - 1) < 1e-2, limits


def test_lobes_use_the_discs_when_asked_and_name_the_helix_when_not():
    plain = stability_lobes(HELICAL, STIFF, [RPM], depth_max_mm=60.0, n_depths=30, steps=30)
    resolved = stability_lobes(HELICAL, STIFF, [RPM], depth_max_mm=60.0, n_depths=30, steps=30, axial_discs=20)
    assert any("helix 30 deg taken as 0" in w for w in plain.warnings)
    assert not any("helix" in w for w in resolved.warnings)
    assert plain.kind[0] == "flip" and resolved.kind[0] == "hopf"
    assert resolved.depth_limit_mm[0] > 1.2 * plain.depth_limit_mm[0]


def _time_domain_verdicts(periods, steps_per_period, discs, sdm_steps=40):
    limit = helix_envelope(HELICAL, STIFF, [RPM], 60.0, n_depths=30, steps=sdm_steps, discs=40)["depth_limit_mm"][0]
    straight = sdm_envelope(HELICAL, STIFF, [RPM], 60.0, n_depths=30, steps=sdm_steps)["depth_limit_mm"][0]
    # the check discriminates: straight flutes put the limit below the stable depth tested
    assert straight < 0.85 * limit, (straight, limit)
    result = simulate_cut(HELICAL, STIFF, RPM, [0.85 * limit, 1.2 * limit], periods=periods,
                          steps_per_period=steps_per_period, axial_discs=discs)
    return chatter_indicator(result)


def test_time_domain_with_the_helix_agrees_with_helix_sdm():
    growth = _time_domain_verdicts(periods=240, steps_per_period=32, discs=6, sdm_steps=24)
    # 15 % below the helix-sdm limit the transient dies out (measured ~1e-12); 20 % above it grows
    assert growth[0] < 0.05, growth
    assert growth[1] > 0.2, growth


@pytest.mark.slow
def test_time_domain_with_the_helix_agrees_with_helix_sdm_finely():
    growth = _time_domain_verdicts(periods=800, steps_per_period=80, discs=24)
    assert growth[0] < 0.02, growth
    assert growth[1] > 0.5, growth


def test_helix_lobes_get_the_step_check_and_converge_like_straight_ones():
    """One refinement path (review D4): the helix limit is checked with twice the steps and extrapolated.

    20 steps across a cut whose helix span covers the tooth period are too few (measured limits: 20 steps
    23.01 mm, 40: 21.99, 80: 21.73, 160: 21.67; refined from 20: 21.69 mm). The refined limit must agree
    with the helix envelope at 80 steps to the check's 1 % tolerance.
    """
    coarse = stability_lobes(HELICAL, STIFF, [RPM], depth_max_mm=60.0, n_depths=30, steps=20, axial_discs=20)
    assert coarse.steps_used is not None and coarse.steps_used[0] >= 40
    assert not any("axial discs" in w for w in coarse.warnings)
    fine = helix_envelope(HELICAL, STIFF, [RPM], 60.0, n_depths=30, steps=80, discs=20)["depth_limit_mm"][0]
    assert coarse.depth_limit_mm[0] == pytest.approx(fine, rel=0.01)
    raw = helix_envelope(HELICAL, STIFF, [RPM], 60.0, n_depths=30, steps=20, discs=20)["depth_limit_mm"][0]
    assert abs(coarse.depth_limit_mm[0] / fine - 1) < abs(raw / fine - 1)  # the check moved it towards 80 steps


@settings(max_examples=25, deadline=None)
@given(helix=st.floats(-45, 45), depth=st.floats(1.0, 80.0), rpm=st.floats(3000.0, 30000.0))
def test_auto_steps_grow_with_the_helix_span(helix, depth, rpm):
    from stability.convergence import auto_steps

    p = CuttingProcess(flutes=2, ktc_N_per_mm2=KTC, krc_N_per_mm2=KRC, radial_immersion=0.1, helix_deg=helix,
                       diameter_mm=20.0)
    straight = auto_steps(p, STIFF, [rpm])
    assert auto_steps(p, STIFF, [rpm], helix_depth_mm=depth) >= straight
    assert auto_steps(p, STIFF, [rpm], helix_depth_mm=2 * depth) >= auto_steps(p, STIFF, [rpm], helix_depth_mm=depth)
