"""Spindle limits on the chart, chatter frequency from the multiplier, the recommended cut (stability.spindle)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from stability import CuttingProcess
from stability.spindle import chatter_frequency_Hz, recommend_cut, spindle_depth_limit_mm, \
    torque_per_depth_Nm_per_mm


def _process(immersion=0.1, milling="down"):
    return CuttingProcess(flutes=2, ktc_N_per_mm2=1168.0, krc_N_per_mm2=632.0, radial_immersion=immersion,
                          milling=milling, diameter_mm=20.0, helix_deg=25.0)


@pytest.mark.parametrize("immersion, milling", [(0.1, "down"), (0.5, "up"), (1.0, "down")])
def test_torque_per_depth_is_the_mean_tangential_force_times_the_radius(immersion, milling):
    p = _process(immersion, milling)
    c, kte = 0.107, 0.75
    start, exit_ = p.engagement_rad
    phi = np.linspace(0, 2 * math.pi, 200_001)[:-1]  # one revolution, every flute, numerically
    total = np.zeros_like(phi)
    for j in range(p.flutes):
        a = np.mod(phi + j * p.tooth_angle_rad, 2 * math.pi)
        inside = (a >= start) & (a <= exit_)
        total += np.where(inside, 1168.0 * c * np.sin(a) + kte, 0.0)
    expected = total.mean() * 0.010  # mean tangential force [N/mm of depth] x radius 0.010 m
    assert torque_per_depth_Nm_per_mm(p, c, kte) == pytest.approx(expected, rel=1e-4)


def test_spindle_limit_is_a_torque_plateau_then_a_power_hyperbola():
    per_mm = 0.08  # N m / mm
    rpm = np.array([1000.0, 3000.0, 6000.0, 12000.0])
    limit = spindle_depth_limit_mm(rpm, per_mm, power_kW=15.0, torque_Nm=30.0)
    corner = 60 * 15e3 / (2 * math.pi * 30.0)  # 4775 rpm
    np.testing.assert_allclose(limit[rpm < corner], 30.0 / per_mm)
    np.testing.assert_allclose(limit[rpm > corner], 15e3 / (per_mm * 2 * math.pi * rpm[rpm > corner] / 60))
    assert np.all(np.isinf(spindle_depth_limit_mm(rpm, per_mm)))


def test_chatter_frequency_from_a_flip_is_an_odd_half_of_the_tooth_frequency():
    p = _process()
    f = chatter_frequency_Hz(p, [12000.0], [-1.0 + 0j], [900.0])  # tooth 400 Hz: 600, 1000 Hz...
    assert f[0] == pytest.approx(1000.0)
    mu = np.exp(1j * 2 * math.pi * 0.3)
    f = chatter_frequency_Hz(p, [12000.0], [mu], [850.0])  # 400 (k +- 0.3): 680, 920 -> 920
    assert f[0] == pytest.approx(920.0)


def test_recommendation_respects_every_bound():
    rpm = np.array([4000.0, 5000.0, 6000.0, 7000.0])
    limit = np.array([2.0, 8.0, np.inf, 3.0])
    best = recommend_cut(rpm, limit, margin=0.1, depth_top_mm=5.0)
    # 6000 rpm is stable up to the grid's top only: 5 mm, not more; 5000 rpm gives 7.2 mm
    assert best == {"rpm": 5000.0, "depth_mm": pytest.approx(7.2), "limited_by": "stability"}
    best = recommend_cut(rpm, limit, spindle_limit_mm=np.full(4, 4.0), margin=0.1, depth_top_mm=5.0)
    assert best["depth_mm"] == pytest.approx(4.0) and best["limited_by"] == "spindle" and best["rpm"] == 6000.0
    best = recommend_cut(rpm, limit, margin=0.1, depth_top_mm=5.0, sle_ok=lambda d: d <= 3.0)
    assert best["depth_mm"] <= 3.0 and best["limited_by"] == "tolerance"
    assert recommend_cut(rpm, np.zeros(4)) is None
