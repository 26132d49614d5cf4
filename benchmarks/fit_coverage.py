"""Coverage of the fit's 95 % intervals on realistic synthetic recordings (issue 11, item 5).

Run on demand (not part of the tests; a few minutes)::

    .venv/bin/python benchmarks/fit_coverage.py [--seeds 40] [--rpm 1300] [--noise 0.3]

For each seed, four recordings of the shipped example's cut (3 flutes, D12,
helix 35 deg, a = 2 mm full slot, feeds 0.05-0.2 mm/tooth, Table 3.3
coefficients of ``--rpm``) are simulated as ``scripts/make_example_recordings.py``
makes them -- 3 um runout, white noise, a random zero offset (+-3 N) and drift
(+-0.5 N/s) per channel, air cutting, entry and exit, a random start angle --
then averaged (automatic window) and fitted. Prints, per coefficient and in
all, the fraction of seeds whose 95 % interval holds the true value. The
target of the issue is at least 90 % of all; this measures, it does not assert.

Measured (2026-12-15), fraction of all 6 x 100 coefficients (seeds 0-99):

=========  =======  ============  =============
rpm        noise    before (h1)   after (h12)
=========  =======  ============  =============
1300       0.3 N    77.7 %        96.2 %
1300       3 N      89.0 %        99.8 %
2300       0.3 N    78.8 %        94.5 %
2300       3 N      90.3 %        100.0 %
3300       0.3 N    87.0 %        99.3 %
3300       3 N      91.2 %        100.0 %
4300       0.3 N    85.8 %        98.8 %
4300       3 N      90.3 %        99.5 %
=========  =======  ============  =============

"After" = the per-revolution steady window (``forcecoef.averaging``) and
intervals whose trial variances include the variation between revolutions and
the removed baseline's uncertainty, with t at n - 2 degrees of freedom
(``forcecoef.fit``). The lowest per coefficient: Kae 78 % at 2300 rpm and Kre
88 % at 1300 rpm, 0.3 N -- the runout bias, which is no noise: with 3 um of
runout a flute set back by it loses contact where ``c sin(phi)`` is smaller
than its set-back, so its edge force there is lost and the averages gain a
``1/c`` term that the straight line cannot follow
(tests/forcecoef/test_coverage.py::test_runout_bias_is_the_lost_contact_of_the_edge_force).
Without runout (``--runout-mm 0``) the averaging is exact and the misses are
noise. At 3 N the intervals are conservative (99-100 %): t with n - 2 = 2
degrees of freedom, kept because a moment estimate of the between-trial
scatter from four trials is often zero by chance (with Welch-Satterthwaite
degrees of freedom instead, 85 % at 1300 rpm, 3 N, 40 seeds, measured before the
baseline variance was added).
"""

from __future__ import annotations

import argparse
import importlib.util
import sys
from pathlib import Path

import numpy as np

from forcecoef.averaging import average_trial
from forcecoef.axes import parse_dyno_axes
from forcecoef.fit import COEFFICIENT_NAMES, fit_group
from forcecoef.model import Cut, Tool
from forcecoef.synthetic import simulate_recording
from forcecoef.trials import Trial

ROOT = Path(__file__).resolve().parents[1]


def _example():
    spec = importlib.util.spec_from_file_location("make_example_recordings",
                                                  ROOT / "scripts" / "make_example_recordings.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def one_seed(ex, coefficients, rpm, seed, noise_N):
    rng = np.random.default_rng(seed)
    axes = parse_dyno_axes(ex.DYNO_AXES)
    tool = Tool(flutes=ex.FLUTES, diameter_mm=ex.DIAMETER_MM, helix_deg=ex.HELIX_DEG,
                runout_mm=ex.RUNOUT_MM, runout_angle_deg=ex.RUNOUT_ANGLE_DEG)
    rate = ex.SAMPLE_RATE_HZ[rpm]
    averages = []
    for feed in ex.FEEDS_MM_PER_TOOTH:
        cut = Cut(feed_mm_per_tooth=feed, axial_depth_mm=ex.AXIAL_DEPTH_MM,
                  radial_depth_mm=ex.DIAMETER_MM, rpm=float(rpm))
        recording = simulate_recording(
            tool, cut, coefficients, sample_rate_Hz=rate, steady_revolutions=ex.STEADY_REVOLUTIONS,
            air_s=ex.AIR_S, dyno_axes=axes, noise_N=noise_N,
            offset_N=rng.uniform(-ex.OFFSET_RANGE_N, ex.OFFSET_RANGE_N, 3),
            drift_N_per_s=rng.uniform(-ex.DRIFT_RANGE_N_PER_S, ex.DRIFT_RANGE_N_PER_S, 3),
            start_angle_deg=float(rng.uniform(0, 360)), decimals=ex.FORCE_DECIMALS, rng=rng)
        trial = Trial(file=Path(f"seed{seed}_{feed}"), line=0, tool=tool, cut=cut, group=str(rpm),
                      dyno_axes=axes)
        averages.append(average_trial(trial, recording))
    _, diagnostics = fit_group(averages)
    truth = coefficients.as_dict()
    return np.array([diagnostics.ci95[n][0] <= truth[n] <= diagnostics.ci95[n][1]
                     for n in COEFFICIENT_NAMES])


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=40)
    parser.add_argument("--rpm", type=int, default=1300, choices=(1300, 2300, 3300, 4300))
    parser.add_argument("--noise", type=float, default=None, help="sensor noise [N] (default: "
                        "the example's)")
    parser.add_argument("--runout-mm", type=float, default=None, help="radial runout [mm] "
                        "(default: the example's 0.003)")
    args = parser.parse_args(argv)
    ex = _example()
    if args.runout_mm is not None:
        ex.RUNOUT_MM = args.runout_mm
    coefficients = ex._coefficients()[0][args.rpm]
    noise = ex.NOISE_N if args.noise is None else args.noise
    inside = np.array([one_seed(ex, coefficients, args.rpm, seed, noise)
                       for seed in range(args.seeds)])
    print(f"95 % interval coverage, {args.seeds} seeds, {args.rpm} rpm, noise {noise:g} N:")
    for name, fraction in zip(COEFFICIENT_NAMES, inside.mean(axis=0)):
        print(f"  {name}: {100 * fraction:5.1f} %")
    print(f"  all: {100 * inside.mean():5.1f} % (target >= 90 %)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
