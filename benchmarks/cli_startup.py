"""Whole-process time of everyday ``thinwall`` commands (start-up and imports included).

Runs each command ``--repeat`` times as a fresh subprocess and prints the median
and the fastest wall-clock time. Not a test: the numbers depend on the machine
and its load (README, "Performance").

    python benchmarks/cli_startup.py [--repeat 7]
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

COMMANDS = (
    ("thinwall --help", ["--help"]),
    ("thinwall control --controller tcm --case 2 --json", ["control", "--controller", "tcm", "--case", "2", "--json"]),
    ("thinwall stiffness --model measured --points -10,-6 --json",
     ["stiffness", "--model", "measured", "--points", "-10,-6", "--json"]),
    ("thinwall data list", ["data", "list"]),
)


def _thinwall() -> list[str]:
    """The console script next to this interpreter, else ``python -m thinwall``."""
    script = Path(sys.executable).with_name("thinwall")
    if script.exists():
        return [str(script)]
    found = shutil.which("thinwall")
    return [found] if found else [sys.executable, "-m", "thinwall"]


def time_command(argv: list[str], repeat: int) -> list[float]:
    """Wall-clock seconds of ``repeat`` fresh runs of ``argv``."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        times.append(time.perf_counter() - start)
    return times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7, help="runs per command")
    args = parser.parse_args()
    base = _thinwall()
    print(f"{'command':62} {'median_s':>9} {'min_s':>7}")
    for label, argv in COMMANDS:
        times = time_command(base + argv, args.repeat)
        print(f"{label:62} {statistics.median(times):9.3f} {min(times):7.3f}")


if __name__ == "__main__":
    main()
