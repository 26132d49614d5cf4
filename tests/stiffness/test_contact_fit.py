"""The head's contact identified from supported tap tests (issue 18 §2)."""

from __future__ import annotations

import numpy as np
import pytest

from stiffness.contact import SupportCoupling, hertz_ball_stiffness, support_head
from stiffness.contact_fit import SupportedTap, fit_contact
from stiffness.frf import ModalFRF

WALL = ModalFRF(natural_frequency_Hz=[800.0, 1850.0], damping_ratio=[0.05, 0.11],
                modal_compliance_mm_per_N=[3e-4, 8e-5])
F = np.linspace(50.0, 4000.0, 400)


def _tap(force, k, c, kr=np.inf, law="linear", noise=0.0, seed=0):
    ks = k if law == "linear" else k * (force / 120.0) ** (1 / 3)
    h = SupportCoupling(ks, c, kr, "position").couple(WALL.receptance_mm_per_N(F), F)
    rng = np.random.default_rng(seed)
    h = h * (1 + noise * (rng.standard_normal(F.size) + 1j * rng.standard_normal(F.size)))
    return SupportedTap(force, F, h, f"synthetic {force:g} N")


def test_noise_free_taps_give_k_and_c_back():
    fit = fit_contact(WALL.receptance_mm_per_N, [_tap(120.0, 8000.0, 0.4)])
    assert fit.stiffness_N_per_mm == pytest.approx(8000.0, rel=1e-6)
    assert fit.damping_Ns_per_mm == pytest.approx(0.4, rel=1e-6)
    assert fit.rms_relative_misfit < 1e-8


def test_the_95_percent_intervals_cover_the_truth():
    # 2 % complex noise at 120/200/280 N, Hertzian head, 20 noise draws: a 95 % interval must cover
    # the truth in at least 16 of 20 (binomial: P(<= 15 | p = 0.95) = 1.6 %)
    cover = {"stiffness_N_per_mm": 0, "damping_Ns_per_mm": 0}
    for seed in range(20):
        taps = [_tap(f, 6000.0, 0.3, law="hertz", noise=0.02, seed=100 * seed + i)
                for i, f in enumerate((120.0, 200.0, 280.0))]
        fit = fit_contact(WALL.receptance_mm_per_N, taps, law="hertz")
        for name, truth in (("stiffness_N_per_mm", 6000.0), ("damping_Ns_per_mm", 0.3)):
            lo, hi = fit.intervals[name]
            cover[name] += lo < truth < hi
    assert min(cover.values()) >= 16, cover


def test_a_robot_spring_in_series_is_found_when_fitted():
    taps = [_tap(f, 2e4, 0.3, kr=6000.0, law="hertz") for f in (120.0, 280.0)]
    fit = fit_contact(WALL.receptance_mm_per_N, taps, law="hertz", fit_robot=True, initial_stiffness_N_per_mm=1e4)
    assert fit.robot_stiffness_N_per_mm == pytest.approx(6000.0, rel=1e-3)
    assert fit.stiffness_N_per_mm == pytest.approx(2e4, rel=1e-3)


def test_hertz_ball_matches_the_issue_numbers():
    # issue 18: an acetal ball gives 3.6-4.5e3 N/mm at 120 N; 1e4 N/mm needs a steel ball of ~0.4 mm radius
    acetal = dict(ball_E_MPa=2700.0, ball_poisson=0.35, flat_E_MPa=70000.0, flat_poisson=0.33)
    assert 3.6e3 < hertz_ball_stiffness(120.0, ball_radius_mm=7.5, **acetal) < 4.5e3
    assert 3.6e3 < hertz_ball_stiffness(120.0, ball_radius_mm=12.7, **acetal) < 4.5e3
    steel = dict(ball_E_MPa=210000.0, ball_poisson=0.3, flat_E_MPa=70000.0, flat_poisson=0.33)
    assert hertz_ball_stiffness(120.0, ball_radius_mm=0.4, **steel) == pytest.approx(1e4, rel=0.02)
    # Hertz: k grows as F^(1/3)
    assert hertz_ball_stiffness(960.0, ball_radius_mm=5.0, **steel) / hertz_ball_stiffness(
        120.0, ball_radius_mm=5.0, **steel) == pytest.approx(2.0)


def test_shipped_heads_carry_a_source_for_every_number():
    for name in ("rubber_roller", "rubber_pad", "ball_caster_acetal", "ball_caster_steel"):
        head = support_head(name)
        assert "law" in head.sources and "reference_force_N" in head.sources
        if head.stiffness_at_reference_N_per_mm is not None:
            assert "stiffness_at_reference_N_per_mm" in head.sources
    assert support_head("rubber_pad").stiffness_at_reference_N_per_mm is None  # no number in the seed
