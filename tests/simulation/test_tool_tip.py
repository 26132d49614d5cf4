"""The tool tip's modes in the simulation (ModalWall.with_tool_modes, ``thinwall simulate --tool-mode``)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from simulation import ModalWall, SupportHead, simulate_pass
from thinwall.cli import main

from .conftest import with_cut


@pytest.fixture(scope="module")
def shallow(thesis_scenario):
    return with_cut(thesis_scenario, axial_depth_mm=1.0)


def run(sc, wall, head=None):
    return simulate_pass(sc, wall, x_start_mm=0.0, x_stop_mm=-3.0, steps_per_tooth=100, head=head,
                         reference_y_mm=-0.5)


def test_a_tool_mode_on_a_rigid_wall_leaves_the_surface_the_same_mode_of_the_wall_leaves(shallow):
    # the chip sees the relative displacement: 800 Hz / 2500 N/mm at the tool or at the wall is the same cut
    # (the "rigid" wall: an 800 Hz mode of 1e12 N/mm, which moves 1e-10 mm)
    as_wall = run(shallow, ModalWall.from_modes([800.0], [0.03], [2500.0]))
    as_tool = run(shallow, ModalWall.from_modes([800.0], [0.03], [1e12]).with_tool_modes([800.0], [0.03], [2500.0]))
    assert as_tool.n_discs == as_wall.n_discs
    np.testing.assert_allclose(as_tool.settled_sle(-0.5), as_wall.settled_sle(-0.5), atol=1e-6)
    assert abs(as_wall.settled_sle(-0.5)) > 2e-3


def test_the_head_does_not_see_the_tool_modes(shallow):
    # a stiff head on the wall: the wall's deflection shrinks, the tool's does not
    wall = ModalWall.from_modes([800.0], [0.03], [1e12]).with_tool_modes([800.0], [0.03], [2500.0])
    head = SupportHead(stiffness_N_per_mm=5000.0, preload_N=0.0, height_mm=-0.5, unilateral=False)
    free, held = run(shallow, wall), run(shallow, wall, head)
    np.testing.assert_allclose(held.settled_sle(-0.5), free.settled_sle(-0.5), atol=1e-6)
    # the wall does not move, so the head pushes nothing once the start's seed (spread over all modes) has decayed
    assert np.max(np.abs(held.support_force_N[-100:])) < 1e-3 < np.max(np.abs(held.force_y_N))
    assert wall.head_compliance_mm_per_N(0.0, -0.5) == pytest.approx(1e-12)
    assert wall.static_compliance_mm_per_N(0.0, -0.5) == pytest.approx(1 / 2500 + 1e-12)


def test_cli_tool_mode_adds_the_tip_to_the_frequency_model_too(capsys):
    base = ["simulate", "--mode", "800,0.03,2500", "--depth", "1", "--x", "0:-3", "--json"]
    assert main(base) == 0
    alone = json.loads(capsys.readouterr().out)
    assert main([*base, "--tool-mode", "1500,0.03,20000"]) == 0
    both = json.loads(capsys.readouterr().out)
    (s0,) = [r for r in alone["results"] if r["kind"] == "summary"]
    (s1,) = [r for r in both["results"] if r["kind"] == "summary"]
    assert "tool tip" in both["inputs"]["wall"] and both["inputs"]["tool_tip"].startswith("--tool-mode")
    assert s1["probe_max_sle_mm"] != pytest.approx(s0["probe_max_sle_mm"], abs=1e-5)
    # the simulation and the frequency model see the same relative FRF (within 1 um on this stable cut)
    assert abs(s1["frequency_max_sle_mm"] - s1["probe_max_sle_mm"]) < 1e-3
