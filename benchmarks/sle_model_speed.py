"""Time every SLE model over a full 250 mm pass, and the Table 6.3 benchmark (run on demand).

    .venv/bin/python benchmarks/sle_model_speed.py [--step 1.0] [--repeat 3]

Prints, per model, the wall time of one prediction over X = -250 .. 0 mm at
``--step`` spacing (Table 3.4 cut, D.2 Table 1 parabola, plate FE FRFs scaled
to it), the time to build those FRFs, and the time of ``run_benchmark`` over
Table 6.3 (six models, in-sample and leave-one-out).
"""

from __future__ import annotations

import argparse
import time


def _best_of(repeat, func):
    best = float("inf")
    result = None
    for _ in range(repeat):
        start = time.perf_counter()
        result = func()
        best = min(best, time.perf_counter() - start)
    return best, result


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--step", type=float, default=1.0, help="position spacing along the pass [mm]")
    parser.add_argument("--repeat", type=int, default=3, help="repetitions (best time reported)")
    parser.add_argument("--support-force", type=float, default=120.0, help="support force [N]")
    args = parser.parse_args(argv)

    from sle_models import available_sle_models, predict_sle
    from sle_models.benchmark import run_benchmark
    from sle_models.thesis import thesis_case, wall_positions_mm

    x = wall_positions_mm(args.step)
    t_frf, case = _best_of(1, lambda: thesis_case(x))
    print(f"250 mm pass: {x.size} positions every {args.step:g} mm, support force {args.support_force:g} N")
    print(f"  building plate FE FRFs at every position: {t_frf:.2f} s")
    for model in available_sle_models():
        t, pred = _best_of(args.repeat, lambda: predict_sle(model, case, args.support_force))
        print(f"  {model:10} {t:8.3f} s   ({1e3 * t / x.size:.3f} ms/position, iterations {pred.iterations}, "
              f"converged {pred.converged})")
    t_case, bench_case = _best_of(1, lambda: thesis_case())
    t, result = _best_of(args.repeat, lambda: run_benchmark(bench_case))
    print(f"Table 6.3 benchmark (6 models x 5 forces x 2 validations): {t:.2f} s (+{t_case:.2f} s inputs); "
          f"best out-of-sample: {result.best('leave-one-out')}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
