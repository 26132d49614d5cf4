"""Benchmark: a sweep of simulated passes, serially and on a local Dask cluster (``simulation.sweep``).

Run on demand (not a test)::

    .venv/bin/python benchmarks/simulation_sweep.py [--workers 2] [--length 20]

Table 3.4's cut on one 800 Hz / 3 % / 2500 N/mm mode, 4 speeds x 3 depths of ``--length`` mm passes
(100 steps per tooth): the time serially, the time on the cluster (start-up included and apart), and
whether both give the same summaries.
"""

from __future__ import annotations

import argparse
import time


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--length", type=float, default=20.0, help="pass length [mm]")
    args = parser.parse_args(argv)

    from distributed import Client

    from forcecoef.scenario import load_scenario
    from simulation import ModalWall
    from simulation.sweep import sweep_cases, sweep_passes
    from stability.sweep import local_cluster

    scenario = load_scenario("scenario_peripheral")
    wall = ModalWall.from_modes([800.0], [0.03], [2500.0])
    cases = sweep_cases([5000, 6000, 7000, 8000], [1.0, 2.0, 3.0], [0.0], args.length)
    sweep_passes(scenario, wall, cases[:1], probe_y_mm=-0.5, steps_per_tooth=100)   # numba load, here
    t0 = time.perf_counter()
    serial = sweep_passes(scenario, wall, cases, probe_y_mm=-0.5, steps_per_tooth=100)
    t_serial = time.perf_counter() - t0
    t0 = time.perf_counter()
    with local_cluster(args.workers) as cluster, Client(cluster) as client:
        t_up = time.perf_counter() - t0
        t1 = time.perf_counter()
        on_dask = sweep_passes(scenario, wall, cases, probe_y_mm=-0.5, steps_per_tooth=100, client=client)
        t_dask = time.perf_counter() - t1
    same = [r["probe_max_sle_mm"] for r in serial] == [r["probe_max_sle_mm"] for r in on_dask]
    chatter = sum(r["chatter"] for r in serial)
    print(f"{len(cases)} passes of {args.length:g} mm ({chatter} chatter): serial {t_serial:.1f} s; "
          f"{args.workers} Dask workers {t_dask:.1f} s (+ {t_up:.1f} s cluster start-up); identical: {same}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
