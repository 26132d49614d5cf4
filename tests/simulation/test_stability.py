"""Stable and unstable verdicts of the simulation against the SDM lobes, away from the limit.

Straight flutes (the SDM's two-dimensional model, ``stability.process``), down milling,
one mode (800 Hz, 2 %, 2500 N/mm). At each speed the SDM limit (60 steps) is found by
bisection; the simulation runs 400 tooth periods at factors of it.

* 50 % immersion (b = 10 mm): 20 speeds x (0.9, 1.1) = 40 points, 10 % from the limit
  (the issue asks for more than 5 %): every verdict agrees.
* The thesis's 10 % immersion (b = 2 mm): at 0.9 / 1.1, 39 of 40 agree. The one miss
  (11 895 rpm, 1.1 x a flip limit, |mu| = 1.11) is a supercritical period doubling that
  the nonlinear model saturates at about 1e-5 mm: near the exit of a down-milling cut the
  chip c sin(phi) is thinnest, so alternate flutes leave the cut there as soon as the
  period-2 motion starts, which takes back part of the regenerative feedback. 400 teeth
  do not show it grow (1500 do, at a 0.01 um amplitude); at 1.2-1.3 x the limit it
  settles at 1-2 um. The test therefore checks 0.9 / 1.25 there; the README reports it.

The simulation resolves the engagement arc with more steps than the SDM (500 per tooth:
50 in the 37 deg arc of 10 % immersion), because the flip lobes of a low-immersion cut
depend on how finely the exit is resolved.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from simulation import ModalWall, simulate_pass
from stability import WallDynamics, process_from_scenario
from stability.sdm import unstable

from .conftest import with_cut, with_tool

FN, ZETA, K = 800.0, 0.02, 2500.0
SDM_STEPS = 60
STEPS_PER_TOOTH = 500


def sdm_limit_mm(process, dynamics, rpm):
    lo, hi = 0.01, 60.0
    for _ in range(30):
        mid = math.sqrt(lo * hi)
        if unstable(process, dynamics, [rpm], [mid], steps=SDM_STEPS)[0, 0]:
            hi = mid
        else:
            lo = mid
    return lo


def verdicts(scenario, speeds, radial_depth_mm=None, factors=(0.9, 1.1)):
    sc = with_tool(scenario, helix_deg=0.0)
    if radial_depth_mm is not None:
        sc = with_cut(sc, radial_depth_mm=radial_depth_mm)
    process = process_from_scenario(sc)
    dynamics = WallDynamics.from_modes([FN], [ZETA], [K])
    wall = ModalWall.from_modes([FN], [ZETA], [K])
    rows = []
    for rpm in speeds:
        limit = sdm_limit_mm(process, dynamics, rpm)
        steps = max(STEPS_PER_TOOTH, math.ceil(25 * FN * 60 / (sc.tool.flutes * rpm)))
        for factor in factors:
            r = simulate_pass(with_cut(sc, rpm=float(rpm)), wall, axial_depth_mm=factor * limit, x_start_mm=0,
                              x_stop_mm=-400 * sc.cut.feed_mm_per_tooth, steps_per_tooth=steps)
            rows.append((rpm, factor, limit, r.chatter.chatter, r.chatter.frequency_Hz, r.diverged))
    return rows


def check(rows):
    wrong = [row for row in rows if row[3] != (row[1] > 1)]
    assert not wrong, wrong
    assert not any(row[5] for row in rows)
    for rpm, factor, limit, chatter, freq, _ in rows:
        if chatter:  # the chatter frequency lies near the mode (above it, as regenerative chatter does)
            assert FN * 0.95 < freq < FN * 1.4, (rpm, freq)


def test_verdicts_agree_with_the_sdm_lobes_at_the_thesis_speed(thesis_scenario):
    check(verdicts(thesis_scenario, [7000]))


@pytest.mark.slow
@pytest.mark.parametrize("radial_depth_mm, factors", [(10.0, (0.9, 1.1)), (2.0, (0.9, 1.25))])
def test_verdicts_agree_with_the_sdm_lobes_on_a_40_point_grid(thesis_scenario, radial_depth_mm, factors):
    speeds = np.linspace(3000, 16000, 20)
    rows = verdicts(thesis_scenario, speeds, radial_depth_mm, factors)
    assert len(rows) >= 40
    check(rows)
