"""Invariants of the simulation (hypothesis): force-stiffness scaling, the preload's linear shift."""

from __future__ import annotations

import dataclasses

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from forcecoef.scenario import load_scenario
from simulation import ModalWall, SupportHead, simulate_pass

SCENARIO = dataclasses.replace(load_scenario("scenario_peripheral"),
                               cut=dataclasses.replace(load_scenario("scenario_peripheral").cut, axial_depth_mm=1.0))
PASS = dict(x_start_mm=0.0, x_stop_mm=-40 * 0.107, steps_per_tooth=100)


def settled(result, disc):
    m = int(result.events["count"][disc])
    return result.events["sle_mm"][disc, m - 2:m]


@settings(max_examples=3, deadline=None)
@given(scale=st.floats(0.2, 5.0), fn=st.floats(500.0, 1000.0))
def test_scaling_every_force_and_every_stiffness_together_leaves_the_surface(scale, fn):
    # forces x s on a wall s times stiffer: the same displacements, chips and surface
    coefficients = SCENARIO.coefficients
    scaled = dataclasses.replace(SCENARIO, coefficients=dataclasses.replace(
        coefficients, ktc=coefficients.ktc * scale, krc=coefficients.krc * scale, kte=coefficients.kte * scale,
        kre=coefficients.kre * scale))
    base = simulate_pass(SCENARIO, ModalWall.from_modes([fn], [0.05], [2500.0]), **PASS)
    other = simulate_pass(scaled, ModalWall.from_modes([fn], [0.05], [2500.0 * scale]), **PASS)
    np.testing.assert_allclose(other.surface_sle_mm, base.surface_sle_mm, rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(other.force_y_N, scale * base.force_y_N, rtol=1e-8, atol=1e-9)


@settings(max_examples=3, deadline=None)
@given(preload=st.floats(50.0, 400.0))
def test_the_preload_shifts_the_surface_by_its_static_deflection(preload):
    # a bilateral head at the cutting point: linear, so the preload only adds -F_s / k (set on the wall at rest)
    wall = ModalWall.from_modes([700.0], [0.04], [2500.0])
    runs = [simulate_pass(SCENARIO, wall, head=SupportHead(stiffness_N_per_mm=1500.0, damping_Ns_per_mm=0.05,
                                                           preload_N=f, unilateral=False), **PASS)
            for f in (0.0, preload)]
    d = runs[0].n_discs // 2
    shift = settled(runs[1], d) - settled(runs[0], d)
    np.testing.assert_allclose(shift, -preload / 2500.0, rtol=1e-6)
