"""Benchmark: time to build the whole ``thinwall report`` (target: under a minute on 2 cores).

Run on demand (not a test)::

    .venv/bin/python benchmarks/report_build.py [--out DIR] [--serial]

Prints the time of every section (compute + PNG rendering, in one fresh
process, so only what the report itself shares between sections is
cached), the time to write the folder and the total including the imports,
and whether the total meets the one-minute target.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

TARGET_S = 60.0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", help="report folder to write (default: a temporary folder, removed)")
    parser.add_argument("--serial", action="store_true",
                        help="no worker process (per-section times are then each section's own cost)")
    args = parser.parse_args(argv)

    t0 = time.perf_counter()
    from reports import build_report, write_report  # imports (matplotlib, scipy, ...) count too

    t_import = time.perf_counter() - t0
    report = build_report(progress=True, parallel=not args.serial)
    t_build = time.perf_counter() - t0 - t_import
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(args.out) if args.out else Path(tmp) / "report"
        t1 = time.perf_counter()
        write_report(report, out, force=bool(args.out))
        t_write = time.perf_counter() - t1
        size = sum(p.stat().st_size for p in out.rglob("*") if p.is_file())
    total = time.perf_counter() - t0
    cpu = time.process_time()
    print(f"imports                {t_import:6.1f} s")
    for key, seconds in report.meta["section_time_s"].items():
        state = "" if next(s for s in report.sections if s.key == key).available else "  (not available)"
        print(f"section {key:14} {seconds:6.1f} s{state}")
    print(f"write folder           {t_write:6.1f} s  ({len(report.images)} figures, {size / 1e6:.1f} MB)")
    print(f"total                  {total:6.1f} s  (target < {TARGET_S:g} s: {'met' if total < TARGET_S else 'NOT met'})")
    print(f"CPU of this process    {cpu:6.1f} s  (the worker's not included; load average "
          f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
