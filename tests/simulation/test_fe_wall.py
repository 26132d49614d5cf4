"""The simulation on the FE plate of a part: shapes that vary over the cut's height and along the pass."""

from __future__ import annotations

import numpy as np
import pytest

from simulation import simulate_pass
from simulation.machining import _disc_shapes


@pytest.fixture(scope="module")
def thesis_wall():
    from thinwall.parts import resolve_part
    from thinwall.pipelines.simulate import wall_from_part

    part = resolve_part("thesis")
    wall, _ = wall_from_part(part, 3)
    return part, wall


def test_interpolated_disc_shapes_equal_the_fe_shapes(thesis_wall):
    _, wall = thesis_wall
    y = -10.0 + (np.arange(100) + 0.5) * 0.1
    direct = np.asarray(wall.shape_at(np.full(y.size, -125.0), y))
    np.testing.assert_allclose(_disc_shapes(wall, -125.0, y), direct, rtol=0, atol=1e-3 * np.abs(direct).max())


@pytest.mark.slow
def test_a_stable_shallow_pass_on_the_plate_leaves_a_surface_that_varies_with_height_and_position(thesis_wall):
    part, wall = thesis_wall
    scenario = part.scenario()
    r = simulate_pass(scenario, wall, axial_depth_mm=1.0, x_start_mm=-20.0, x_stop_mm=-60.0, steps_per_tooth=160,
                      x_step_mm=5.0)
    assert not r.chatter.chatter and not r.diverged
    sle = r.surface_sle_mm
    assert np.all(np.isfinite(sle[1:]))
    # the wall is stiffer toward its clamped bottom edge and its free ends: the surface is not uniform
    assert np.ptp(sle[1:, r.n_discs // 2]) > 1e-4
    assert np.ptp(sle[-1]) > 0
