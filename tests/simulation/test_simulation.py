"""The time-domain simulation against analytic limits, the force model and the frequency-domain SLE."""

from __future__ import annotations

import math

import numpy as np
import pytest

from forcecoef.model import cutting_forces
from simulation import ModalWall, SupportHead, simulate_pass
from sle_models import SLECase
from sle_models.frequency import frequency
from stiffness.frf import ModalFRF
from thinwall_base.errors import InvalidParameterError

from .conftest import with_cut, with_tool


def teeth_mm(scenario, teeth):
    """Pass length of ``teeth`` tooth periods at the scenario's feed. [mm]"""
    return teeth * scenario.cut.feed_mm_per_tooth


def test_zero_depth_gives_zero_force_and_surface(thesis_scenario):
    wall = ModalWall.from_modes([800.0], [0.02], [2500.0])
    r = simulate_pass(thesis_scenario, wall, axial_depth_mm=0.0, x_start_mm=0, x_stop_mm=-5)
    assert np.all(r.force_y_N == 0) and np.all(r.force_x_N == 0)
    assert np.all(r.wall_at_cut_mm == 0)
    assert not r.chatter.chatter


def test_rigid_wall_leaves_no_form_error_and_reproduces_the_force_model(thesis_scenario):
    # a wall of 1e12 N/mm: SLE = F/k ~ 1e-9 mm; the forces are forcecoef's, corner radius included. (With runout
    # they differ on purpose near the exit: a flute that runout lifts out of the cut leaves its material to the
    # next flute in the simulation's surface memory, where forcecoef keeps R_j - R_ahead fixed.)
    sc = with_tool(thesis_scenario, corner_radius_mm=1.0)
    wall = ModalWall.from_modes([300.0], [0.05], [1e12])
    r = simulate_pass(sc, wall, x_start_mm=0, x_stop_mm=-teeth_mm(sc, 12), steps_per_tooth=60)
    assert np.max(np.abs(r.events["sle_mm"][:, 4:10])) < 1e-8
    omega = 2 * math.pi * sc.cut.rpm / 60
    phi = omega * (r.time_s + 0.5 * r.dt_s)   # the kernel samples the chip at mid-step
    fx, fy, _, _ = cutting_forces(phi, tool=sc.tool, coefficients=sc.coefficients,
                                  feed_mm_per_tooth=sc.cut.feed_mm_per_tooth, axial_depth_mm=sc.cut.axial_depth_mm,
                                  radial_depth_mm=sc.cut.radial_depth_mm, milling="down", n_discs=r.n_discs)
    later = slice(r.steps_per_tooth, None)
    np.testing.assert_allclose(r.force_y_N[later], fy[later], atol=1e-6 * np.max(np.abs(fy)))
    np.testing.assert_allclose(r.force_x_N[later], fx[later], atol=1e-6 * np.max(np.abs(fx)))


def sdof_step(t, force, k, fn, zeta):
    """Analytic SDOF response to a force step at t = 0 from rest. [mm]"""
    wn = 2 * math.pi * fn
    wd = wn * math.sqrt(1 - zeta**2)
    return force / k * (1 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / math.sqrt(1 - zeta**2) * np.sin(wd * t)))


def test_sdof_forced_response_to_the_head_step_is_analytic(thesis_scenario):
    # no cut; the head is pushed to p0 at t = 0 on a wall at rest: an SDOF of k + k_s, c + c_s under the step
    # k_s p0, settling where the head pushes F_s (SupportHead: p0 = F_s (1/k_s + 1/k))
    fn, zeta, k = 600.0, 0.01, 3000.0
    ks, cs, fs = 2000.0, 0.05, 150.0
    wall = ModalWall.from_modes([fn], [zeta], [k])
    head = SupportHead(stiffness_N_per_mm=ks, damping_Ns_per_mm=cs, preload_N=fs)
    r = simulate_pass(thesis_scenario, wall, axial_depth_mm=0.0, head=head, x_start_mm=0, x_stop_mm=-3,
                      initial_state=np.zeros(2))
    m = k / (2 * math.pi * fn) ** 2
    kk, cc = k + ks, 2 * zeta * math.sqrt(k * m) + cs
    fn2, zeta2 = math.sqrt(kk / m) / (2 * math.pi), cc / (2 * math.sqrt(kk * m))
    p0 = fs * (1 / ks + 1 / k)
    expected = -sdof_step(r.time_s, ks * p0, kk, fn2, zeta2)   # the head pushes the wall toward the tool (w < 0)
    np.testing.assert_allclose(r.wall_at_head_mm, expected, atol=1e-9 * fs / kk)
    rate = np.gradient(expected, r.dt_s)
    np.testing.assert_allclose(r.support_force_N[1:], (ks * (p0 + expected) + cs * rate)[1:], atol=2e-3 * fs)
    assert r.support_force_N[-1] == pytest.approx(fs, rel=1e-3)      # settled: the head pushes F_s


def test_free_vibration_decays_at_the_modal_damping(thesis_scenario):
    fn, zeta, k = 700.0, 0.015, 2500.0
    wall = ModalWall.from_modes([fn], [zeta], [k])
    r = simulate_pass(thesis_scenario, wall, axial_depth_mm=0.0, x_start_mm=0, x_stop_mm=-4,
                      initial_state=[1.0, 0.0], steps_per_tooth=200)
    w = r.wall_at_cut_mm
    peaks = np.flatnonzero((w[1:-1] > w[:-2]) & (w[1:-1] >= w[2:])) + 1
    # logarithmic decrement between the first and the last peak
    cycles = len(peaks) - 1
    delta = math.log(w[peaks[0]] / w[peaks[-1]]) / cycles
    zeta_measured = delta / math.sqrt(4 * math.pi**2 + delta**2)
    assert cycles > 20
    assert zeta_measured == pytest.approx(zeta, rel=1e-3)
    # the mechanical energy (unit modal mass) only decreases
    q, qd = w / wall.shape_at(0, 0)[0], np.gradient(w / wall.shape_at(0, 0)[0], r.dt_s)
    energy = 0.5 * qd**2 + 0.5 * (2 * math.pi * fn) ** 2 * q**2
    per_cycle = energy[peaks]
    assert np.all(np.diff(per_cycle) < 0)


CASES = {
    "one mode": ([800.0], [0.03], [2500.0]),
    "two modes": ([800.0, 1900.0], [0.03, 0.02], [2500.0, 8000.0]),
}


@pytest.mark.parametrize("name", sorted(CASES))
@pytest.mark.parametrize("corner", [0.0, 1.5])
def test_steady_state_equals_the_frequency_domain_sle(thesis_scenario, name, corner):
    # a stable 1 mm cut with the thesis's helix: the settled tooth-periodic surface is D.2's frequency model
    f, z, k = CASES[name]
    sc = with_tool(with_cut(thesis_scenario, axial_depth_mm=1.0), corner_radius_mm=corner)
    wall = ModalWall.from_modes(f, z, k)
    r = simulate_pass(sc, wall, x_start_mm=0, x_stop_mm=-teeth_mm(sc, 250), steps_per_tooth=200)
    assert not r.chatter.chatter
    frf = ModalFRF(natural_frequency_Hz=f, damping_ratio=z, modal_compliance_mm_per_N=[1 / v for v in k])
    for d in (1, r.n_discs // 2, r.n_discs - 2):
        m = int(r.events["count"][d])
        settled = r.events["sle_mm"][d, m - 4:m]
        assert np.ptp(settled) < 1e-5                                  # tooth-periodic (0.01 um)
        case = SLECase(scenario=sc, x_mm=[-100.0], frf=frf, y_mm=float(r.surface_y_mm[d]))
        expected = frequency(case, 0.0, steps_per_tooth=2000, n_discs=r.n_discs).sle_mm[0]
        assert abs(np.min(settled) - expected) < 1e-3, (d, np.min(settled), expected)  # 1 um


def test_supported_steady_state_equals_the_coupled_sdof(thesis_scenario):
    # wall mode and head at the same point, in contact all along: the cut sees an SDOF of k + k_s, c + c_s
    # (issue 18's analytic case; a position-controlled head is a spring also at 0 Hz); the preload, set on the
    # wall at rest, deflects it by -F_s / k
    fn, zeta, k = 800.0, 0.03, 2500.0
    ks, cs, fs = 3000.0, 0.2, 400.0
    sc = with_cut(thesis_scenario, axial_depth_mm=1.0)
    wall = ModalWall.from_modes([fn], [zeta], [k])
    head = SupportHead(stiffness_N_per_mm=ks, damping_Ns_per_mm=cs, preload_N=fs)
    r = simulate_pass(sc, wall, head=head, x_start_mm=0, x_stop_mm=-teeth_mm(sc, 250), steps_per_tooth=200)
    assert not r.chatter.chatter and r.contact_lost_mm == [] and np.all(r.in_contact)
    m_ = k / (2 * math.pi * fn) ** 2
    kk = k + ks
    fn2, zeta2 = math.sqrt(kk / m_) / (2 * math.pi), (2 * zeta * math.sqrt(k * m_) + cs) / (2 * math.sqrt(kk * m_))
    frf = ModalFRF(natural_frequency_Hz=[fn2], damping_ratio=[zeta2], modal_compliance_mm_per_N=[1 / kk])
    d = r.n_discs // 2
    m = int(r.events["count"][d])
    case = SLECase(scenario=sc, x_mm=[-100.0], frf=frf, y_mm=float(r.surface_y_mm[d]))
    expected = frequency(case, 0.0, steps_per_tooth=2000, n_discs=r.n_discs).sle_mm[0] - fs / k
    assert abs(np.min(r.events["sle_mm"][d, m - 4:m]) - expected) < 1e-3  # 1 um


def contact_run(scenario, preload, unilateral):
    wall = ModalWall.from_modes([500.0], [0.01], [2000.0])
    head = SupportHead(stiffness_N_per_mm=3000.0, damping_Ns_per_mm=0.05, preload_N=preload, unilateral=unilateral)
    return simulate_pass(with_cut(scenario, axial_depth_mm=1.0), wall, head=head, x_start_mm=0,
                         x_stop_mm=-teeth_mm(scenario, 60), steps_per_tooth=100)


def test_contact_is_lost_exactly_when_the_dynamic_force_exceeds_the_preload(thesis_scenario):
    bilateral = contact_run(thesis_scenario, 100.0, unilateral=False)
    dynamic = bilateral.support_force_N - 100.0        # independent of the preload (linear, from equilibrium)
    threshold = -float(np.min(dynamic))
    assert threshold > 0                               # the wall rebounds toward the tool between pulses
    held = contact_run(thesis_scenario, 1.01 * threshold, unilateral=True)
    assert held.contact_lost_mm == [] and np.all(held.in_contact)
    np.testing.assert_allclose(held.support_force_N, 1.01 * threshold + dynamic, atol=1e-9 * threshold)
    lost = contact_run(thesis_scenario, 0.99 * threshold, unilateral=True)
    assert lost.contact_lost_mm
    first = int(np.argmax(~lost.in_contact))
    assert first == int(np.argmax(0.99 * threshold + dynamic < 0))   # the first step the bilateral force would pull
    assert np.all(lost.support_force_N >= 0)
    assert lost.contact_lost_mm[0][0] == pytest.approx(lost.x_mm[first])


def test_numba_and_numpy_kernels_agree(thesis_scenario):
    sc = with_tool(with_cut(thesis_scenario, axial_depth_mm=1.5), corner_radius_mm=0.5, runout_mm=0.005)
    wall = ModalWall.from_modes([500.0, 1200.0], [0.01, 0.02], [2000.0, 6000.0])
    head = SupportHead(stiffness_N_per_mm=3000.0, damping_Ns_per_mm=0.05, preload_N=30.0)
    runs = [simulate_pass(sc, wall, head=head, x_start_mm=0, x_stop_mm=-teeth_mm(sc, 20), steps_per_tooth=140,
                          engine=e) for e in ("numba", "numpy")]
    assert runs[0].contact_lost_mm  # the case exercises contact loss
    for name in ("force_y_N", "force_x_N", "support_force_N", "wall_at_cut_mm", "wall_at_head_mm"):
        np.testing.assert_allclose(getattr(runs[0], name), getattr(runs[1], name), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(runs[0].surface_sle_mm, runs[1].surface_sle_mm, rtol=1e-9, atol=1e-12)


def test_a_time_step_too_coarse_for_the_highest_mode_is_refused_by_name(thesis_scenario):
    wall = ModalWall.from_modes([800.0, 3000.0], [0.02, 0.02], [2500.0, 9000.0])
    with pytest.raises(InvalidParameterError, match=r"mode 2 \(3000.0 Hz\).*--steps-per-tooth >= 258"):
        simulate_pass(thesis_scenario, wall, x_start_mm=0, x_stop_mm=-5, steps_per_tooth=100)


def test_a_stiff_head_is_checked_on_the_supported_system(thesis_scenario):
    wall = ModalWall.from_modes([800.0], [0.02], [2500.0])
    head = SupportHead(stiffness_N_per_mm=1e6, preload_N=100.0)
    with pytest.raises(InvalidParameterError, match="supported wall's highest mode"):
        simulate_pass(thesis_scenario, wall, head=head, x_start_mm=0, x_stop_mm=-5)


def test_a_pass_over_the_sample_limit_says_how_long_it_would_take(thesis_scenario):
    wall = ModalWall.from_modes([800.0], [0.02], [2500.0])
    with pytest.raises(InvalidParameterError, match=r"time steps .* would take about \d+ s"):
        simulate_pass(thesis_scenario, wall, x_start_mm=0, x_stop_mm=-250, max_steps=10_000)


def test_a_numerical_blow_up_is_reported_as_divergence(thesis_scenario, monkeypatch):
    import simulation.machining as machining

    monkeypatch.setattr(machining, "DIVERGENCE_FACTOR", 1e-4)  # any motion now counts as a blow-up
    wall = ModalWall.from_modes([800.0], [0.02], [2500.0])
    r = simulate_pass(thesis_scenario, wall, x_start_mm=0, x_stop_mm=-5)
    assert r.diverged and r.summary()["diverged"]
    assert r.diverged_at["x_mm"] < 0 and "numerical blow-up" in r.warnings[0]
    assert r.time_s.size < 5 / (thesis_scenario.cut.feed_mm_per_tooth) * r.steps_per_tooth
