"""Time one ``thinwall lobes map``: serial, and on 1 and 2 local Dask workers (run on demand).

    .venv/bin/python benchmarks/stability_lobes_map.py [--positions 30] [--speeds 200] [--depths 50]
        [--steps 20] [--modes 4] [--workers 1,2]

The map runs on the example part ``pocketed_rib`` (FE plate of its wall, support 1e4 N/mm and
0.3 N s/mm following the cut) at Yw = -6 mm, from Xw = -165 mm to -10 mm, 5000-25000 rpm. One
Dask task is one position (all its speeds vectorised), so the serial time over the positions is
the per-task cost; a cluster of N free workers takes about ceil(positions / N) x that plus its
start-up. Every run's records are checked to equal the serial ones.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")


def _run(argv):
    from thinwall.cli import main

    out = io.StringIO()
    start, start_cpu = time.perf_counter(), time.process_time()
    with contextlib.redirect_stdout(out):
        code = main(argv)
    wall, cpu = time.perf_counter() - start, time.process_time() - start_cpu
    if code != 0:
        raise SystemExit(f"thinwall {' '.join(argv)} failed")
    return wall, cpu, json.loads(out.getvalue())["results"]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--positions", type=int, default=30)
    parser.add_argument("--speeds", type=int, default=200)
    parser.add_argument("--depths", type=int, default=50)
    parser.add_argument("--steps", type=int, default=20)
    parser.add_argument("--modes", type=int, default=4)
    parser.add_argument("--workers", default="1,2", help="local cluster sizes to time, comma-separated")
    args = parser.parse_args(argv)

    x_step = 155.0 / max(args.positions - 1, 1)
    rpm_step = 20000.0 / max(args.speeds - 1, 1)
    cli = ["lobes", "map", "--part", "pocketed_rib", "--frf", "fe", f"--x=-165:-10:{x_step:.10g}",
           "--rpm", f"5000:25000:{rpm_step:.10g}", "--depths", str(args.depths), "--steps", str(args.steps),
           "--modes", str(args.modes), "--support-stiffness", "1e4", "--support-damping", "0.3", "--json"]
    print(f"lobes map: {args.positions} positions x {args.speeds} speeds, {args.depths} depths + 12 bisections, "
          f"{args.steps} steps, {args.modes} FE modes; {os.cpu_count()} CPUs, load {os.getloadavg()[0]:.1f}")
    wall, cpu, serial = _run(cli)
    positions = len({r["x_mm"] for r in serial})
    print(f"serial: {wall:6.1f} s wall, {cpu:6.1f} s CPU; per task (one position): {wall / positions:.2f} s wall, "
          f"{cpu / positions:.2f} s CPU")
    for n in (int(v) for v in args.workers.split(",") if v):
        wall, _, records = _run(cli + ["--workers", str(n)])
        same = records == serial
        print(f"{n} local worker(s): {wall:6.1f} s wall (cluster start-up included); records equal serial: {same}")
        if not same:
            raise SystemExit("the distributed map differs from the serial one")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
