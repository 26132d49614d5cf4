"""Benchmark: one 250 mm virtual-machining pass (issue 19's speed target: < 10 s on one core).

Run on demand (not part of the tests)::

    .venv/bin/python benchmarks/simulation_pass.py

Table 3.4's cut (2 flutes, D = 20 mm, helix 25 deg, a = 10 mm, b = 2 mm, c = 0.107 mm) at
7000 rpm along the 250 mm wall: 0.1 mm discs (100), 100 steps per tooth period (233 645
steps, dt = 42.9 us), six modes at the cutting point, all below the 1167 Hz that 100 steps
per tooth allow (20 steps per period of the highest mode), and a soft support head (2000 N/mm).
Times the numba kernel (compiled once before timing; the compile time is reported apart),
and the NumPy step loop on a 10 mm stretch of the same pass, scaled to 250 mm (it runs the
same steps at a constant cost per step). Single-threaded: the kernel is a plain loop.
"""

from __future__ import annotations

import os
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

from forcecoef.scenario import load_scenario  # noqa: E402
from simulation import ModalWall, SupportHead, simulate_pass  # noqa: E402

CPU: list[float] = []
MODES = ([310.0, 480.0, 620.0, 790.0, 950.0, 1120.0], [0.02] * 6, [4000.0, 9000.0, 15000.0, 20000.0, 30000.0,
                                                                  40000.0])


def run(engine, x_stop, head):
    scenario = load_scenario("scenario_peripheral")
    wall = ModalWall.from_modes(*MODES)
    t, cpu = time.perf_counter(), time.process_time()
    result = simulate_pass(scenario, wall, x_start_mm=0.0, x_stop_mm=x_stop, head=head, steps_per_tooth=100,
                           disc_height_mm=0.1, engine=engine, max_steps=10_000_000)
    CPU.append(time.process_time() - cpu)
    return time.perf_counter() - t, result


def main():
    # a soft head (a rubber roller): the ball caster of stability.support (1e4 N/mm) would add a 1.55 kHz
    # mode that 100 steps per tooth cannot resolve (the simulation refuses it, naming that mode)
    head = SupportHead(stiffness_N_per_mm=2000.0, damping_Ns_per_mm=0.3, preload_N=120.0)
    t0 = time.perf_counter()
    run("numba", -1.0, head)  # compile (or load numba's on-disk cache)
    compile_s = time.perf_counter() - t0
    seconds, result = run("numba", -250.0, head)
    steps = result.time_s.size
    print(f"numba: 250 mm pass, {steps:,} steps x {result.n_discs} discs x 2 flutes, 6 modes, head in contact: "
          f"{seconds:.2f} s wall, {CPU[-1]:.2f} s CPU ({1e6 * seconds / steps:.2f} us per step); first call (compile or cache load) "
          f"{compile_s:.1f} s")
    print(f"       verdict {'chatter' if result.chatter.chatter else 'stable'}, max |SLE| {result.max_sle_mm:.4f} mm, "
          f"contact lost over {len(result.contact_lost_mm)} stretch(es)")
    seconds_np, short = run("numpy", -10.0, head)
    per_step = seconds_np / short.time_s.size
    print(f"numpy: 10 mm of the same pass, {short.time_s.size:,} steps in {seconds_np:.2f} s "
          f"({1e6 * per_step:.0f} us per step): 250 mm would take about {per_step * steps:.0f} s, "
          f"{per_step * steps / seconds:.0f} x the compiled kernel")
    seconds_nh, _ = run("numba", -250.0, None)
    print(f"numba, unsupported: {seconds_nh:.2f} s")


if __name__ == "__main__":
    main()
