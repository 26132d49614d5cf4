"""Whole-process wall and CPU time of the part commands and the thesis report (issue 20 §4).

Each command runs as a fresh subprocess (start-up and imports included), ``--repeat`` times;
the fastest and the median wall time and the CPU time (user + system of the child) are
printed beside the issue's target, with the load average before each command. Not a test: the
numbers depend on the machine and its load (README, "Performance").

The children run with bytecode caching on (``PYTHONDONTWRITEBYTECODE`` removed from their
environment, as in an installed package) after ``compileall`` has written the ``.pyc`` files:
with it set, every project module is compiled again at each start (about 0.2 s CPU of
``thinwall control`` on this machine, more under load).

    python benchmarks/part_commands.py [--repeat 1] [--only control-pass,tcm-case-2] [--source DIR ...]

``--source DIR`` times the code in DIR (``python -m thinwall`` with DIR first on ``PYTHONPATH``,
e.g. ``git archive <commit> | tar -x -C DIR``) instead of the installed command; several
``--source`` run in turn, run by run, so that the load of a shared machine falls on each alike.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: (key, argv after ``thinwall``, target [s] whole process)
COMMANDS = (
    ("tcm-case-2", ["control", "--controller", "tcm", "--case", "2"], 0.6),
    ("control-pass", ["control", "--part", "pocketed_rib", "--controller", "tcm"], 2.0),
    ("control-sweep", ["control", "sweep", "--part", "pocketed_rib"], 10.0),
    ("report-part", ["report", "--part", "pocketed_rib", "--out", "{tmp}/part-report"], 30.0),
    ("report-thesis", ["report", "--out", "{tmp}/thesis-report"], 20.0),
)


def _thinwall() -> list[str]:
    script = Path(sys.executable).with_name("thinwall")
    return [str(script)] if script.exists() else [sys.executable, "-m", "thinwall"]


_ROOT = Path(__file__).resolve().parents[1]
#: the distribution's packages (pyproject.toml), compiled once before timing
_PACKAGES = [p.parent for p in sorted(_ROOT.glob("*/__init__.py")) if p.parent.name not in ("tests", "benchmarks")]
_ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def _once(argv: list[str], source: str | None = None, cwd=None) -> tuple[float, float]:
    env = _ENV if source is None else {**_ENV, "PYTHONPATH": source}
    argv = argv if source is None else [sys.executable, "-m", "thinwall", *argv[1:]]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    # cwd away from a checkout: ``python -m`` puts the working folder first on sys.path
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env, cwd=cwd)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--no-warmup", action="store_true", help="do not compile the packages' bytecode first")
    parser.add_argument("--source", action="append", metavar="DIR", help="time the code in DIR (repeatable)")
    parser.add_argument("--only", help="comma-separated keys: " + ", ".join(k for k, _, _ in COMMANDS))
    args = parser.parse_args()
    keys = None if args.only is None else set(args.only.split(","))
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print(f"{'command':16}{'wall min':>10}{'median':>9}{'CPU':>8}{'target':>8}{'load':>7}")
    sources = args.source or [None]
    if not args.no_warmup:   # the .pyc files an installed package has
        folders = [str(p) for p in _PACKAGES] + [str(p.parent) for src in sources if src
                                                 for p in sorted(Path(src).glob("*/__init__.py"))]
        subprocess.run([sys.executable, "-m", "compileall", "-q", *folders], check=True,
                       stdout=subprocess.DEVNULL, env=_ENV)
    with tempfile.TemporaryDirectory() as tmp:
        for key, argv, target in COMMANDS:
            if keys is not None and key not in keys:
                continue
            load = os.getloadavg()[0]
            runs = {src: [] for src in sources}
            for i in range(args.repeat):
                for j, src in enumerate(sources):
                    folder = Path(tmp, f"{i}-{j}")
                    folder.mkdir(exist_ok=True)
                    concrete = [a.replace("{tmp}", str(folder)) for a in argv]
                    runs[src].append(_once(_thinwall() + concrete, src, cwd=folder))
            for src in sources:
                walls = [w for w, _ in runs[src]]
                name = key if src is None else f"{key} [{Path(src).name}]"
                print(f"{name:16}{min(walls):9.2f}s{statistics.median(walls):8.2f}s"
                      f"{min(c for _, c in runs[src]):7.2f}s{target:7.1f}s{load:7.1f}", flush=True)


if __name__ == "__main__":
    main()
