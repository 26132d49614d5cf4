"""Time a semi-discretization stability map: 500 speeds x 200 depths at one point (run on demand).

    .venv/bin/python benchmarks/stability_sdm_map.py [--speeds 500] [--depths 200] [--steps 30] [--repeat 2]

Cases: one mode (800 Hz, zeta 0.02, 3000 N/mm) and the plate FE wall at
(Xw, Yw) = (-125, -6) mm with its 4 lowest modes, the thesis peripheral cut
(scenario_peripheral: 2 flutes, b/D = 0.1, down milling), 5000-30000 rpm.
Prints the wall and CPU time of the stability map (matrices + the test of
every case: eigenvalues, or the certified bounds of ``stability.sdm.unstable``
with eigenvalues only where they cannot tell) and of the envelope (depth grid
+ 12 bisections) with either grid test, and the CPU time per (speed, depth) case.
BLAS runs single-threaded (OPENBLAS_NUM_THREADS=1 unless set): thousands of
small eigenproblems gain nothing from threads and lose to their start-up.
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")


def _best_of(repeat, func):
    """Best wall time and the CPU time of that run (the machine is shared: CPU time says more). [s]"""
    best, cpu, result = float("inf"), float("inf"), None
    for _ in range(repeat):
        start, start_cpu = time.perf_counter(), time.process_time()
        result = func()
        wall = time.perf_counter() - start
        if wall < best:
            best, cpu = wall, time.process_time() - start_cpu
    return best, cpu, result


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--speeds", type=int, default=500)
    parser.add_argument("--depths", type=int, default=200)
    parser.add_argument("--steps", type=int, default=30, help="discretization steps across the cut")
    parser.add_argument("--repeat", type=int, default=2)
    args = parser.parse_args(argv)

    import numpy as np

    from forcecoef.scenario import load_scenario
    from stability import WallDynamics, process_from_scenario
    from stability.sdm import sdm_envelope, spectral_radius, unstable
    from stability.support import wall_dynamics_from_fe
    from stiffness.maps import Wall
    from stiffness.modal import modal_analysis
    from stiffness.registry import build_map

    process = process_from_scenario(load_scenario("scenario_peripheral"))
    rpm = np.linspace(5000, 30000, args.speeds)
    smap = build_map("plate", wall=Wall())
    fe, _ = wall_dynamics_from_fe(smap, -125.0, -6.0, modes=modal_analysis(smap, 4))
    cases = {"one mode": WallDynamics.from_modes([800.0], [0.02], [3000.0]), "plate FE, 4 modes": fe}
    print(f"{args.speeds} speeds x {args.depths} depths, {args.steps} steps across the cut, "
          f"{os.cpu_count()} CPUs, load {os.getloadavg()[0]:.1f}")
    for name, dyn in cases.items():
        depth = np.linspace(0.0, 10.0, args.depths + 1)[1:]
        n = args.speeds * args.depths
        print(f"{name} (state {2 * dyn.n_modes + args.steps + 1}):")
        t_map, c_map, radius = _best_of(args.repeat, lambda: spectral_radius(process, dyn, rpm, depth,
                                                                             steps=args.steps))
        t_b, c_b, chatter = _best_of(args.repeat, lambda: unstable(process, dyn, rpm, depth, steps=args.steps))
        assert np.array_equal(chatter, radius >= 1.0), "the bounds and the eigenvalues disagree"
        print(f"  map, eigenvalues {t_map:6.2f} s wall / {c_map:6.2f} s CPU ({1e6 * c_map / n:5.1f} us per case); "
              f"bounds {t_b:6.2f} s wall / {c_b:6.2f} s CPU ({1e6 * c_b / n:5.1f} us); {np.mean(radius < 1):.0%} stable")
        for test in ("eig", "bounds"):
            t_env, c_env, env = _best_of(1, lambda: sdm_envelope(process, dyn, rpm, 10.0, n_depths=args.depths,
                                                                 steps=args.steps, grid_test=test))
            print(f"  envelope, grid by {test:6s} {t_env:6.2f} s wall / {c_env:6.2f} s CPU, lowest limit "
                  f"{np.nanmin(env['depth_limit_mm']):.4f} mm")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
