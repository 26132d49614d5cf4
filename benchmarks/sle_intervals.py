"""Benchmark: time of the SLE intervals and of a part's benchmark (issue 10 §2).

Run on demand (not part of the tests)::

    .venv/bin/python benchmarks/sle_intervals.py

Prints the best of a few wall times of: one prediction with and without its
interval for every model on the thesis case, and ``benchmark_part`` (all
models, in-sample and leave-one-out, with intervals) on the thesis part and
on pocketed_rib (input building included).
"""

from __future__ import annotations

import time

from sle_models import available_sle_models, predict_sle
from sle_models.intervals import predict_with_interval
from sle_models.thesis import thesis_case
from thinwall.pipelines.sle import benchmark_part

REPEATS = 3


def best_of(func) -> float:
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    case = thesis_case()
    print(f"{'model':12}{'plain [ms]':>12}{'interval [ms]':>15}")
    for model in available_sle_models():
        plain = best_of(lambda: predict_sle(model, case, 120.0))
        with_interval = best_of(lambda: predict_with_interval(model, case, 120.0))
        print(f"{model:12}{1e3 * plain:12.1f}{1e3 * with_interval:15.1f}")
    for part in ("thesis", "pocketed_rib"):
        print(f"benchmark_part({part!r}) with intervals: {best_of(lambda: benchmark_part(part)):.2f} s")


if __name__ == "__main__":
    main()
