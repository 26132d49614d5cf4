"""The time-domain regenerative simulation (tool may leave the cut) confirms the lobes."""

from __future__ import annotations

import numpy as np
import pytest

from stability import CuttingProcess, WallDynamics
from stability.sdm import sdm_envelope
from stability.timedomain import chatter_indicator, simulate_cut

ONE_MODE = WallDynamics.from_modes([800.0], [0.02], [3000.0])
TWO_MODES = WallDynamics.from_modes([800.0, 1150.0], [0.02, 0.03], [3000.0, 4000.0])


def lowest_point(p, dynamics, rpm, kind):
    s = sdm_envelope(p, dynamics, rpm, 5.0, n_depths=50)
    pick = np.flatnonzero(s["kind"] == kind)
    i = pick[np.argmin(s["depth_limit_mm"][pick])]
    return rpm[i], s["depth_limit_mm"][i]


@pytest.mark.parametrize("case", ["hopf, slot, 4 flutes, one mode", "flip, 5 %, 2 flutes, one mode",
                                  "hopf, slot, 4 flutes, two modes"])
def test_time_domain_is_stable_below_and_chatters_above_the_lobe(case):
    dynamics = TWO_MODES if "two" in case else ONE_MODE
    if "flip" in case:
        p = CuttingProcess(flutes=2, ktc_N_per_mm2=1168, krc_N_per_mm2=632, radial_immersion=0.05)
        rpm, limit = lowest_point(p, dynamics, np.linspace(12000, 20000, 41), "flip")
    else:
        p = CuttingProcess(flutes=4, ktc_N_per_mm2=1168, krc_N_per_mm2=632, radial_immersion=1.0)
        rpm, limit = lowest_point(p, dynamics, np.linspace(12000, 20000, 41), "hopf")
    result = simulate_cut(p, dynamics, rpm, [0.8 * limit, 1.2 * limit], periods=600, steps_per_period=60)
    growth = chatter_indicator(result)
    # 20 % either side of the lobe: the stable cut's transient decays by orders of magnitude over 600 tooth
    # periods (measured < 1e-2), the chatter grows until the flutes leave the cut (measured > 1)
    assert growth[0] < 0.05, growth
    assert growth[1] > 0.5, growth
    assert result["contact_lost_fraction"][1] > result["contact_lost_fraction"][0]
    if "flip" in case:
        # period doubling: the once-per-tooth samples go up and down on alternate teeth (exactly while
        # the vibration grows, mostly once the flutes leave the cut and the motion turns irregular)
        steps = np.sign(np.diff(result["once_per_tooth_mm"][1, 50:]))
        assert np.mean(steps[1:] != steps[:-1]) > 0.6
