"""Benchmark of the 3-D solid (structure): time and memory of an N-point map + 20 modes, cached re-run,
accuracy against the independent hex27 reference (stiffness/solid.py), frequencies against a refined mesh.

Run:  .venv/bin/python benchmarks/structure_solid.py [--points 1000] [--max-size 3.15] [--no-accuracy]
      .venv/bin/python benchmarks/structure_solid.py --scaling 4.75,3.15,2.6 --no-accuracy
Each stage runs in a fresh subprocess (whole-process wall time, CPU time and peak RSS from
resource.getrusage), with its own cache folder so "cold" is cold and "cached" reuses it.
--max-size 3.15 mm gives the thesis wall about 200 000 free DOFs (issue 16 section 5).
--scaling runs the cold stage at several element sizes and fits peak RSS ~ a * DOFs^b to
estimate the largest mesh that fits in 24 GB. The machine is shared: the load average is
printed with every stage, and CPU seconds are less sensitive to it than wall seconds.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

STAGE = r'''
import json, sys, time, resource, numpy as np
t0 = time.perf_counter()
from structure import stiffness_at, modes_of, solid_model
from stiffness.solid_map import wall_solid
from stiffness.maps import Wall
n_points, max_size = int(sys.argv[1]), float(sys.argv[2])
part = wall_solid(Wall(), max_size_mm=max_size)
rng = np.random.default_rng(1)
pts = np.column_stack([rng.uniform(-240, -10, n_points), rng.uniform(-90, -5, n_points), np.full(n_points, 9.5)])
k, info = stiffness_at(part, pts)
modes = modes_of(part, 20)
out = {"total_s": time.perf_counter() - t0, "dofs": info["model"]["dofs"], "solver": info["model"]["solver"],
       "times_s": info["model"]["times_s"], "f1_6_Hz": modes.natural_frequency_Hz[:6].tolist(),
       "k_median": float(np.median(k)), "peak_rss_MB": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
       "cpu_s": resource.getrusage(resource.RUSAGE_SELF).ru_utime + resource.getrusage(resource.RUSAGE_SELF).ru_stime}
print(json.dumps(out))
'''

ACCURACY = r'''
import json, numpy as np
from structure import Box, Clamp, Geometry, MeshOptions, SolidPart, stiffness_at
from stiffness.solid import SolidModel as Hex, solid_stiffness_N_per_mm
from stiffness.maps import Wall
from stiffness.thickness import Pocket
out = {}
# thesis wall and a pocketed wall (the hex27 reference handles flat walls with back-face pockets)
cases = {"thesis wall": (Wall(), ()),
         "pocket cell wall": (Wall(length_mm=126, height_mm=92, thickness_mm=6.0),
                              (Pocket(x_mm=(-110.0, -16.0), y_mm=(-80.0, -12.0), floor_mm=2.0),))}
for name, (wall, pockets) in cases.items():
    pts = np.array([[-wall.length_mm / 2, -6.0], [-12.0, -6.0], [-wall.length_mm / 2, -wall.height_mm / 2],
                    [-wall.length_mm / 2, -wall.height_mm + 1.5 * wall.thickness_mm]])
    ref = solid_stiffness_N_per_mm(Hex(wall=wall, pockets=pockets, mesh_size_mm=2.5 if not pockets else 3.0,
                                       layers=2, patch_mm=4.0),
                                   pts[:, 0], pts[:, 1])
    t = wall.thickness_mm
    cuts = tuple(Box((p.x_mm[0], p.y_mm[0], -1.0), (p.x_mm[1], p.y_mm[1], t - p.floor_mm)) for p in pockets)
    p3 = np.column_stack([pts, np.full(len(pts), t)])
    part = SolidPart(geometry=Geometry.box_wall(wall.length_mm, wall.height_mm, t, cuts=cuts),
                     clamps=(Clamp(plane="y", at_mm=-wall.height_mm),),
                     mesh=MeshOptions(refine_points_mm=tuple(map(tuple, p3)), refine_size_mm=1.0))
    k, info = stiffness_at(part, p3, read="patch")
    out[name] = {"points": pts.tolist(), "hex27_N_per_mm": ref.tolist(), "tet10_N_per_mm": k.tolist(),
                 "diff_pct": (100 * (k / ref - 1)).tolist(), "dofs": info["model"]["dofs"]}
print(json.dumps(out))
'''


def run(code, *args, env=None):
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-c", code, *map(str, args)], capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t0
    if r.returncode:
        raise SystemExit(r.stderr[-3000:])
    out = json.loads(r.stdout.strip().splitlines()[-1])
    out["process_s"] = wall
    return out


def scaling(a):
    import numpy as np

    rows = []
    for size in map(float, a.scaling.split(",")):
        with tempfile.TemporaryDirectory() as cache:
            r = run(STAGE, a.points, size, env={**os.environ, "THINWALL_CACHE_DIR": cache})
        rows.append({"max_size_mm": size, "dofs": r["dofs"], "peak_rss_MB": r["peak_rss_MB"],
                     "process_s": r["process_s"], "cpu_s": r["cpu_s"], "times_s": r["times_s"],
                     "load_average": os.getloadavg()})
        print(json.dumps(rows[-1]), flush=True)
    n = np.array([r["dofs"] for r in rows], float)
    m = np.array([r["peak_rss_MB"] for r in rows], float)
    b, loga = np.polyfit(np.log(n), np.log(m), 1)
    largest = float(np.exp((np.log(24 * 1024) - loga) / b))
    print(json.dumps({"peak_rss_MB_fit": f"{np.exp(loga):.4g} * dofs^{b:.3f}", "largest_dofs_in_24GB": largest,
                      "rows": rows}, indent=1))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=1000)
    ap.add_argument("--max-size", type=float, default=3.15, help="largest element [mm] (sets the DOF count)")
    ap.add_argument("--scaling", help="comma-separated element sizes [mm]: cold runs only, peak memory vs DOFs")
    ap.add_argument("--refined-size", type=float, default=None, help="mesh for the frequency check [mm]")
    ap.add_argument("--no-accuracy", action="store_true")
    a = ap.parse_args()
    if a.scaling:
        scaling(a)
        return
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "THINWALL_CACHE_DIR": cache}
        cold = run(STAGE, a.points, a.max_size, env=env)
        print(json.dumps({"cold": cold, "load_average": os.getloadavg()}), flush=True)
        warm = run(STAGE, a.points, a.max_size, env=env)
        print(json.dumps({"cached_process_s": warm["process_s"], "load_average": os.getloadavg()}), flush=True)
        report = {"load_average": os.getloadavg(), "cold": cold, "cached": {"process_s": warm["process_s"]}}
        if a.refined_size:
            fine = run(STAGE, 10, a.refined_size, env=env)
            report["frequencies_vs_refined_pct"] = [100 * (c / f - 1) for c, f in zip(cold["f1_6_Hz"], fine["f1_6_Hz"])]
            report["refined"] = fine
    if not a.no_accuracy:
        with tempfile.TemporaryDirectory() as cache:
            report["accuracy_vs_hex27"] = run(ACCURACY, env={**os.environ, "THINWALL_CACHE_DIR": cache})
            print(json.dumps({"accuracy_vs_hex27": report["accuracy_vs_hex27"]}), flush=True)
    print(json.dumps(report, indent=1))


if __name__ == "__main__":
    main()
