"""Benchmark: the registry's ``simulation`` model on Table 6.3, next to the frequency, static and EPM models.

Run on demand (not part of the tests)::

    .venv/bin/python benchmarks/simulation_table63.py [--cold]

The SLE benchmark's thesis case (``sle_models.thesis.thesis_case``): Table 3.4's cut, the probing line
Yw = -6 mm, at each of Table 6.3's 12 positions the FE plate's FRF scaled to the measured stiffness
(D.2 Table 1), Rayleigh damping. The model (``sle_models.simulated``) simulates the modes up to 4 kHz
(the four lowest, to 3.2 kHz; the rest quasi-statically) for 80 tooth periods at 273 steps per tooth,
one simulation per position for every support force (a constant force only shifts the surface).
``--cold`` turns the model's disk cache off, so the time is that of the 12 simulations.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

MODELS = ("simulation", "frequency", "static", "epm")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cold", action="store_true", help="no disk cache (time the simulations themselves)")
    args = parser.parse_args(argv)
    if args.cold:
        os.environ["THINWALL_CACHE_DIR"] = "off"
    from sle_models import predict_sle
    from sle_models.benchmark import run_benchmark
    from sle_models.thesis import thesis_case

    case = thesis_case()
    t0 = time.perf_counter()
    sim = predict_sle("simulation", case, 0.0)
    t_sim = time.perf_counter() - t0
    result = run_benchmark(case, models=list(MODELS), validations=("in-sample",))
    overall = result.overall().set_index("model")
    print(f"simulation model, 12 positions: {t_sim:.1f} s ({'cold' if args.cold else 'disk cache allowed'}); "
          f"chatter at {sum(sim.info['chatter'])} of 12 positions (frequencies "
          f"{', '.join(f'{f:.0f}' for f in sim.info['chatter_frequency_Hz'] if f)} Hz)")
    print("RMS error against Table 6.3, all 60 points [mm]:")
    for model in MODELS:
        per_force = result.scores[result.scores.model == model]
        print(f"  {model:<10} {overall.loc[model, 'rms_mm']:.4f}  ("
              + ", ".join(f"{r.support_force_N:g} N {r.rms_mm:.4f}" for r in per_force.itertuples()) + ")")
    pts = result.points
    stable = ~np.array(sim.info["chatter"])
    xs = case.x_mm[stable]
    both = pts[pts.x_mm.isin(xs)]
    sim_pts = both[both.model == "simulation"].error_mm.to_numpy()
    freq_pts = both[both.model == "frequency"].predicted_mm.to_numpy()
    gap = np.abs(both[both.model == "simulation"].predicted_mm.to_numpy() - freq_pts)
    print(f"stable positions only ({stable.sum()}): simulation RMS error {np.sqrt(np.mean(sim_pts**2)):.4f} mm; "
          f"simulation vs frequency model (same FRF) max |difference| {gap.max() * 1e3:.1f} um")


if __name__ == "__main__":
    main()
