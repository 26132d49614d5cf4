"""Benchmark: plate stiffness at many points (issue 3 target: 1000 points, >= 30 000 DOFs, < 10 s on 2 cores).

Times, separately, assembly (vectorized BFS element matrices + sparse sum),
the banded Cholesky factorization and the batched point solves (one forward
substitution per point, in blocks), for several mesh sizes and numbers of
points, and prints two small tables. Run from the repository root:

    .venv/bin/python benchmarks/stiffness_plate.py [--points 1000] [--blas-threads 1]

Expected growth (banded Cholesky with bandwidth b ~ 4 (ny + 2) ~ sqrt(DOF) for a
fixed aspect ratio): factorization ~ n b^2 ~ DOF^2, each point solve ~ n b ~ DOF^1.5,
assembly ~ DOF. The cost is linear in the number of points.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import stiffness.plate as plate_module
from stiffness.plate import PlateModel, PlateStiffnessMap, _BandedCholesky, assemble_plate


def time_one(mesh_size_mm: float, n_points: int, rng) -> dict:
    t0 = time.perf_counter()
    model = PlateModel(mesh_size_mm=mesh_size_mm)
    system = assemble_plate(model)
    t1 = time.perf_counter()
    chol = _BandedCholesky(system.stiffness)
    t2 = time.perf_counter()
    smap = PlateStiffnessMap(model, system=system)   # (re-factorizes; timed separately above)
    x = rng.uniform(-250.0, 0.0, n_points)
    y = rng.uniform(-101.0, 0.0, n_points)
    t3 = time.perf_counter()
    k = smap.stiffness_N_per_mm(x, y)
    t4 = time.perf_counter()
    assert np.all(np.isfinite(k)) and np.all(k > 0)
    return {"mesh_mm": mesh_size_mm, "dofs": system.free.size, "bandwidth": chol.bandwidth,
            "assemble_s": t1 - t0, "factor_s": t2 - t1, "solve_s": t4 - t3, "points": n_points,
            "total_s": (t1 - t0) + (t2 - t1) + (t4 - t3)}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=1000, help="query points for the main case")
    parser.add_argument("--blas-threads", type=int, default=1,
                        help="BLAS threads in the dense kernels (0 = library default)")
    args = parser.parse_args(argv)
    plate_module.BLAS_THREADS = None if args.blas_threads == 0 else args.blas_threads
    rng = np.random.default_rng(1)
    print(f"BLAS threads: {'library default' if args.blas_threads == 0 else args.blas_threads}")
    print("\nCost versus DOFs (each row: assembly + factorization + solves at the points)")
    print(f"{'mesh_mm':>8} {'DOFs':>8} {'band':>5} {'assemble_s':>11} {'factor_s':>9} {'solve_s':>8} "
          f"{'points':>7} {'total_s':>8}")
    rows = []
    for h in (5.0, 3.5, 2.5, 1.8, 1.4):
        r = time_one(h, args.points, rng)
        rows.append(r)
        print(f"{r['mesh_mm']:8.2f} {r['dofs']:8d} {r['bandwidth']:5d} {r['assemble_s']:11.3f} {r['factor_s']:9.3f} "
              f"{r['solve_s']:8.3f} {r['points']:7d} {r['total_s']:8.3f}")
    d = np.array([r["dofs"] for r in rows], dtype=float)
    for key in ("assemble_s", "factor_s", "solve_s"):
        t = np.array([r[key] for r in rows])
        slope = np.polyfit(np.log(d[1:]), np.log(t[1:]), 1)[0]
        print(f"  {key}: grows as DOF^{slope:.2f}")
    print("\nCost versus points at mesh 1.8 mm (>= 30 000 DOFs)")
    print(f"{'points':>7} {'solve_s':>8} {'ms/point':>9}")
    for n in (10, 100, 1000, 3000):
        r = time_one(1.8, n, rng)
        print(f"{n:7d} {r['solve_s']:8.3f} {1e3 * r['solve_s'] / n:9.3f}")
    main_case = next(r for r in rows if r["mesh_mm"] == 1.8)
    verdict = "meets" if main_case["total_s"] < 10.0 else "MISSES"
    print(f"\n{main_case['points']} points, {main_case['dofs']} DOFs: {main_case['total_s']:.2f} s "
          f"(assembly + factorization + solves) -> {verdict} the 10 s target")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
