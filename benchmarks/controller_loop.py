"""Benchmark: time of one 250 mm face-milling pass of each support controller (issue 5).

Run on demand (not part of the tests)::

    .venv/bin/python benchmarks/controller_loop.py

A pass is the straight X-250 -> X0 cut of thesis Table 4.2 at the feed speed
(43 mm/s: 5.8 s of machining, 581 control periods of 10 ms, ~50 000 samples
at 3 deg of spindle rotation) on the measured stiffness map with the Case 1
position error. Prints, per controller, the best and median wall time of a
pass (force table already built; its one-off build time is printed
separately), the waveform-relaxation sweeps and the samples.
"""

from __future__ import annotations

import statistics
import time

from controllers.forcetable import build_force_table
from controllers.loop import ControllerConfig, SimulationSettings, simulate_pass
from controllers.position_error import position_error_case
from controllers.process import face_process
from stiffness import build_map, path_by_name

REPEATS = 5


def main() -> None:
    process = face_process()
    stiffness = build_map("measured")
    path = path_by_name("straight")
    error = position_error_case(1)
    settings = SimulationSettings()
    t0 = time.perf_counter()
    build_force_table(process.scenario, depth_kind="axial", component="Fz",
                      depth_range_mm=(1.45, 2.5), angle_step_deg=settings.table_angle_step_deg,
                      disc_height_mm=settings.disc_height_mm)
    print(f"force table build (one-off per cut): {time.perf_counter() - t0:.3f} s")
    simulate_pass(process, stiffness, path, position_error=error, controller=ControllerConfig(controller="tcm"))
    print(f"{'controller':<10} {'best s':>8} {'median s':>9} {'sweeps':>7} {'samples':>8} {'periods':>8}")
    for name in ("none", "fcm", "fmm", "tcm", "fmm-gs", "tcm-ff", "planner"):
        times = []
        for _ in range(REPEATS):
            t = time.perf_counter()
            result = simulate_pass(process, stiffness, path, position_error=error,
                                   controller=ControllerConfig(controller=name), settings=settings)
            times.append(time.perf_counter() - t)
        print(f"{name:<10} {min(times):8.3f} {statistics.median(times):9.3f} {result.iterations:7d} "
              f"{result.time_s.size:8d} {result.period_time_s.size:8d}")


if __name__ == "__main__":
    main()
