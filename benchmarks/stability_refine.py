"""CPU time of converged sdm lobes (auto steps, island search, step doubling) on three cases.

    .venv/bin/python benchmarks/stability_refine.py

Prints the CPU seconds of ``stability_lobes`` (refined) and its lowest limit, so a speed change
can be checked for the same numbers. Cases: the peripheral scenario (50 % immersion) with two and one
modes over 3000-30000 rpm, and a 5 % immersion case with 6 depths up to 30 mm and 40 steps (the
island search at work).
"""

from __future__ import annotations

import time

import numpy as np

from forcecoef.scenario import load_scenario
from stability import WallDynamics, process_from_scenario
from stability.lobes import stability_lobes


def main() -> int:
    full = process_from_scenario(load_scenario("scenario_peripheral"))
    low = process_from_scenario(load_scenario("scenario_peripheral"), radial_immersion=0.05)
    one = WallDynamics.from_modes([875.0], [0.02], [2500.0])
    two = WallDynamics.from_modes([875.0, 3000.0], [0.02, 0.02], [2500.0, 8000.0])
    cases = [("two modes, 91 speeds, auto steps", full, two, np.arange(3000, 30001, 300.0), {}),
             ("one mode, 61 speeds, auto steps", full, one, np.arange(3000, 30001, 450.0), {}),
             ("5 % immersion, 61 speeds, 6 depths, 40 steps", low, one, np.arange(15000, 30001, 250.0),
              dict(n_depths=6, steps=40, depth_max_mm=30.0))]
    print(f"{'case':48s} {'cpu s':>6s} {'lowest mm':>10s} {'islands':>7s} {'max steps':>9s}")
    for name, process, dyn, rpm, kw in cases:
        start = time.process_time()
        lobes = stability_lobes(process, dyn, rpm, **kw)
        print(f"{name:48s} {time.process_time() - start:6.2f} {np.nanmin(lobes.depth_limit_mm):10.6f} "
              f"{lobes.islands_found:7d} {int(lobes.steps_used.max()):9d}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
