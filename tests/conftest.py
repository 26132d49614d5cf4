"""Shared test configuration.

Tests run with ``--import-mode=importlib`` so that test files in different
folders may share a basename (``test_cli.py``). Helper modules that live next
to the tests of one package (``sle_thesis_tables``, ``report_checks``) are
imported by bare name, so each test folder is put on ``sys.path``.
"""

import os
import sys
from pathlib import Path

# -n auto runs one worker per core: BLAS threads on top of that only oversubscribe the cores (worst on a
# machine others load too). Set before numpy is imported; an explicit setting in the environment wins.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import matplotlib  # noqa: E402

matplotlib.use("Agg")  # no display in tests or CI

_HERE = Path(__file__).parent
for _folder in sorted(p for p in _HERE.iterdir() if p.is_dir() and not p.name.startswith((".", "_"))
                      and p.name != "data"):
    if str(_folder) not in sys.path:
        sys.path.append(str(_folder))
