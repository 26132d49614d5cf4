"""Synthetic walls learned from cuts: does the posterior contain the truth, does its band cover the true lobes?

    .venv/bin/python benchmarks/bayes_recovery.py [--seeds 10] [--modes 1] [--cuts 24] [--walkers 16] [--steps 300]

The walls and priors of tests/stability/test_bayes.py (truth within one prior sigma of the model, cuts
labelled by the true zero-order limits, slotting with 4 flutes). For each seed: whether every true
parameter lies in its 95 % posterior interval, the share of 100 speeds (4000-16000 rpm) where the
posterior's 5-95 % band covers the true lobe, the band's median width over the prior's, the acceptance
and the CPU time of the sampling.

Measured (shared 2-core machine, load 8-12):

- one mode, 24 cuts, 16 walkers x 300 steps (the default-run test's setting), seeds 0-9: truth inside
  every time; coverage 1.00 for 9 seeds, 0.94 for one; band width 0.37-0.64 of the prior's; 1.3-2.3 s CPU.
  With 16 cuts and 200 steps one seed in ten covered only 0.58 of the speeds.
- two modes, 80 cuts, 32 walkers x 1500 steps, seeds 0-4: truth inside every time; coverage 1.00 for four
  seeds and 0.87 for seed 4 (below the 90 % target); band width 0.17-0.20 of the prior's; 38-42 s CPU.
  The slow test runs seed 5 with 3000 steps.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import pathlib
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


def main(argv=None) -> int:
    import numpy as np

    from stability import bayes

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--modes", type=int, default=1)
    parser.add_argument("--cuts", type=int, default=24)
    parser.add_argument("--walkers", type=int, default=16)
    parser.add_argument("--steps", type=int, default=300)
    args = parser.parse_args(argv)
    spec = importlib.util.spec_from_file_location(
        "tb", pathlib.Path(__file__).parents[1] / "tests" / "stability" / "test_bayes.py")
    tb = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tb)
    speeds = np.linspace(4000, 16000, 100)
    print("seed  truth_in_95%  coverage  width/prior  acceptance  cpu_s")
    for seed in range(args.seeds):
        prior, truth, rpm, depth, stable = tb._synthetic(args.modes, args.cuts, seed=seed)
        start = time.process_time()
        post = bayes.sample_posterior(tb.SLOT, prior, rpm, depth, stable, walkers=args.walkers, steps=args.steps,
                                      seed=0)
        cpu = time.process_time() - start
        lo, hi = np.quantile(post.samples, [0.025, 0.975], axis=0)
        inside = bool(np.all((lo <= truth) & (truth <= hi)))
        true_lobes = bayes.zoa_limits(tb.SLOT, prior, truth[None], speeds)[0]
        rng = np.random.default_rng(1)
        pick = post.samples[rng.choice(post.samples.shape[0], 150, replace=False)]
        band = np.quantile(bayes.zoa_limits(tb.SLOT, prior, pick, speeds), [0.05, 0.95], axis=0)
        prior_band = np.quantile(bayes.zoa_limits(tb.SLOT, prior, prior.draw(150, rng), speeds), [0.05, 0.95],
                                 axis=0)
        covered = float(np.mean((band[0] <= true_lobes) & (true_lobes <= band[1])))
        width = float(np.median((band[1] - band[0]) / (prior_band[1] - prior_band[0])))
        print(f"{seed:4d}  {str(inside):12s}  {covered:8.2f}  {width:11.2f}  {post.acceptance:10.2f}  {cpu:5.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
