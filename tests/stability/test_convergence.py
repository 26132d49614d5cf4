"""Converged sdm lobes (issue 18 §3): steps from the modes, islands, step-doubling check, warnings."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from forcecoef.scenario import load_scenario
from stability import WallDynamics, process_from_scenario
from stability.convergence import auto_steps
from stability.lobes import stability_lobes

PROCESS = process_from_scenario(load_scenario("scenario_peripheral"))
MODE = WallDynamics.from_modes([875.0], [0.02], [2500.0])
#: the depth grid `thinwall lobes --mode 875,0.02,2500 --rpm 3000:30000:150` takes (10 x the lowest zoa limit)
TOP_MM = 5.669496297757169


def test_the_spurious_flip_at_21600_rpm_is_gone():
    # issue 18: with 30 steps the largest multiplier at 5.42 mm is 1.0000373 (a flip); 40+ steps and an
    # independent reference give a Hopf limit of 6.40 mm, above this grid's top
    rpm = [21450.0, 21600.0, 21750.0]
    old = stability_lobes(PROCESS, MODE, rpm, depth_max_mm=TOP_MM, steps=30, refine=False)
    assert old.kind[1] == "flip" and old.depth_limit_mm[1] == pytest.approx(5.42, abs=0.01)
    new = stability_lobes(PROCESS, MODE, rpm, depth_max_mm=TOP_MM)
    assert np.isinf(new.depth_limit_mm[1]) and new.kind[1] == "none"
    fine = stability_lobes(PROCESS, MODE, [21600.0], depth_max_mm=10.0, steps=60, refine=False)
    assert fine.kind[0] == "hopf" and fine.depth_limit_mm[0] == pytest.approx(6.40, abs=0.01)


@pytest.mark.slow
def test_an_island_between_grid_depths_is_found_from_its_neighbour():
    # 5 % immersion, 6 depths up to 30 mm: the plain grid steps over a flip island at one speed
    # (limit 3.5 x too high); the neighbour test finds it (reference: 600 depths)
    process = process_from_scenario(load_scenario("scenario_peripheral"), radial_immersion=0.05)
    rpm = np.arange(15000, 30001, 250.0)
    ref = stability_lobes(process, MODE, rpm, n_depths=600, steps=40, refine=False, depth_max_mm=30.0)
    coarse = stability_lobes(process, MODE, rpm, n_depths=6, steps=40, refine=False, depth_max_mm=30.0)
    refined = stability_lobes(process, MODE, rpm, n_depths=6, steps=40, depth_max_mm=30.0)

    def worst(lb):
        a, b = (np.where(np.isfinite(v), v, 30.0) for v in (lb.depth_limit_mm, ref.depth_limit_mm))
        return float(np.max(np.abs(a / b - 1)))
    assert worst(coarse) > 1.0
    assert worst(refined) < 0.02 and refined.islands_found >= 1


def test_a_limit_that_moves_with_the_steps_is_warned():
    got = stability_lobes(PROCESS, WallDynamics.from_modes([875.0, 4000.0], [0.02, 0.02], [2500.0, 3000.0]),
                          [6000.0, 9000.0], steps=2, depth_max_mm=TOP_MM, n_depths=20)
    # two steps across the cut are far too few: each limit is re-solved with 4 and 8 steps; whether those
    # settle or not, the limits are reported with the steps used and any speed still moving is warned
    assert np.all(got.steps_used >= 4)
    unconverged = [w for w in got.warnings if "not converged" in w]
    assert bool(unconverged) == bool(got.unconverged_rpm.size)


@settings(max_examples=30, deadline=None)
@given(f1=st.floats(200.0, 5000.0), ratio=st.floats(1.0, 3.0), rpm=st.floats(2000.0, 30000.0))
def test_steps_grow_with_the_mode_and_fall_with_the_speed(f1, ratio, rpm):
    low = auto_steps(PROCESS, WallDynamics.from_modes([f1], [0.02], [3000.0]), [rpm])
    high = auto_steps(PROCESS, WallDynamics.from_modes([f1 * ratio], [0.02], [3000.0]), [rpm])
    faster = auto_steps(PROCESS, WallDynamics.from_modes([f1], [0.02], [3000.0]), [rpm * 1.5])
    assert high >= low >= faster
