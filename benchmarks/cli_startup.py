"""Whole-process time of everyday ``thinwall`` commands (start-up and imports included).

Runs each command ``--repeat`` times as a fresh subprocess and prints the median
and the fastest wall-clock time. Not a test: the numbers depend on the machine
and its load (README, "Performance").

    python benchmarks/cli_startup.py [--repeat 7] [--source DIR ...]

``--source DIR`` times the code in DIR (``python -m thinwall.cli`` with DIR
first on ``PYTHONPATH``, e.g. an exported older commit) instead of the
installed command; several ``--source`` are timed in turn, run by run, so that
the load of a shared machine falls on each alike.
"""

from __future__ import annotations

import argparse
import os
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


def _once(argv: list[str], env: dict | None = None) -> float:
    start = time.perf_counter()
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    return time.perf_counter() - start


def _source(folder: str) -> tuple[list[str], dict]:
    env = dict(os.environ, PYTHONPATH=os.path.abspath(folder))
    return [sys.executable, "-m", "thinwall.cli"], env


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7, help="runs per command")
    parser.add_argument("--source", action="append", metavar="DIR",
                        help="time the code in DIR instead of the installed command (repeatable)")
    args = parser.parse_args()
    runners = [(folder, *_source(folder)) for folder in args.source] if args.source else \
        [("installed", _thinwall(), None)]
    print(f"{'command':56} {'code':>16} {'median_s':>9} {'min_s':>7}")
    for label, argv in COMMANDS:
        times = {name: [] for name, _, _ in runners}
        for _ in range(args.repeat):
            for name, base, env in runners:
                times[name].append(_once(base + argv, env))
        for name, _, _ in runners:
            print(f"{label:56} {name[-16:]:>16} {statistics.median(times[name]):9.3f} {min(times[name]):7.3f}")


if __name__ == "__main__":
    main()
