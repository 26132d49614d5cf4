"""Benchmark: how well :func:`stiffness.modal_fit.fit_modal` recovers known modes (issue 9 §3).

Run on demand (not part of the tests)::

    .venv/bin/python benchmarks/modal_fit_recovery.py [--sdypy]

Synthetic direct receptances (the 3- and 2-mode FRFs of
tests/stiffness/test_modal_fit.py, 0-2500 Hz at 1 Hz) with multiplicative
complex Gaussian noise H (1 + sigma (n1 + i n2)/sqrt(2)), sigma 1 % and 3 %,
seeds 0-9. Prints per mode the largest and mean |relative error| of natural
frequency, damping ratio and modal compliance over the seeds, the fit error,
the mode count chosen, and the median fit time. Two harder cases show the
limits: additive noise (a floor of sigma x max|H|, as at the antiresonances
of a real tap test) and two modes 3 % apart. ``--sdypy`` runs sdypy-EMA's
LSCF + LSFD (if installed) on the same data for comparison.
"""

from __future__ import annotations

import statistics
import sys
import time
import warnings

import numpy as np

from stiffness.frf import ModalFRF
from stiffness.frf_measured import MeasuredFRF, synthetic_frf
from stiffness.modal_fit import fit_modal

CASES = {
    "3 modes": ModalFRF(natural_frequency_Hz=[420.0, 980.0, 1650.0], damping_ratio=[0.02, 0.015, 0.03],
                        modal_compliance_mm_per_N=[2e-4, 6e-5, 3e-5], residual_mm_per_N=1e-5),
    "2 modes": ModalFRF(natural_frequency_Hz=[610.0, 1420.0], damping_ratio=[0.01, 0.025],
                        modal_compliance_mm_per_N=[1e-4, 4e-5], residual_mm_per_N=5e-6),
    "close pair (3 % apart)": ModalFRF(natural_frequency_Hz=[800.0, 824.0], damping_ratio=[0.01, 0.01],
                                       modal_compliance_mm_per_N=[1e-4, 5e-5]),
}
FREQ_HZ = np.arange(0.0, 2500.0, 1.0)
SEEDS = range(10)


def noisy(true, sigma, seed, additive=False):
    if not additive:
        return synthetic_frf(true, FREQ_HZ, noise_rms=sigma, seed=seed).receptance_mm_per_N
    rng = np.random.default_rng(seed)
    h = true.receptance_mm_per_N(FREQ_HZ)
    return h + sigma * np.abs(h).max() * (rng.standard_normal(h.size) + 1j * rng.standard_normal(h.size)) / np.sqrt(2)


def own_fit(h, n_modes=None):
    t = time.perf_counter()
    fit = fit_modal(MeasuredFRF(freq_Hz=FREQ_HZ, receptance_mm_per_N=h), n_modes=n_modes)
    m = fit.modes
    return m.natural_frequency_Hz, m.damping_ratio, m.modal_compliance_mm_per_N, fit.error, time.perf_counter() - t


def sdypy_fit(h, true):
    import sdypy.EMA as EMA

    t = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        model = EMA.Model(frf=h[None, 50:], freq=FREQ_HZ[50:], lower=50, upper=2499, pol_order_high=60,
                          frf_form="receptance")
        model.get_poles(show_progress=False)
        model.select_closest_poles(list(true.natural_frequency_Hz * 1.02))  # starts off by 2 %
    return model.nat_freq, model.nat_xi, None, float("nan"), time.perf_counter() - t


def summarise(name, true, results):
    ok = [r for r in results if r[0].size == true.natural_frequency_Hz.size]
    print(f"  chosen mode count right in {len(ok)}/{len(results)} seeds; median fit time "
          f"{statistics.median(r[4] for r in results):.2f} s; fit error "
          f"{100 * min(r[3] for r in results):.2f}..{100 * max(r[3] for r in results):.2f} %")
    if not ok:
        return
    for label, i, ref in (("freq", 0, true.natural_frequency_Hz), ("damping", 1, true.damping_ratio),
                          ("compliance", 2, true.modal_compliance_mm_per_N)):
        if ok[0][i] is None:
            continue
        e = np.abs(np.array([(r[i] - ref) / ref for r in ok]))
        cells = "  ".join(f"mode {k + 1}: max {100 * e[:, k].max():.3f} % mean {100 * e[:, k].mean():.3f} %"
                          for k in range(ref.size))
        print(f"  {label:<10} {cells}")


def main() -> None:
    with_sdypy = "--sdypy" in sys.argv
    for name in ("3 modes", "2 modes"):
        true = CASES[name]
        for sigma in (0.01, 0.03):
            print(f"{name}, multiplicative noise {100 * sigma:g} %, seeds {SEEDS.start}-{SEEDS.stop - 1}")
            summarise(name, true, [own_fit(noisy(true, sigma, s)) for s in SEEDS])
            if with_sdypy:
                print("  sdypy-EMA LSCF (pole order 60, closest stable poles):")
                summarise(name, true, [sdypy_fit(noisy(true, sigma, s), true) for s in SEEDS])
    true = CASES["3 modes"]
    print("3 modes, additive noise floor 1 % of max|H| (spikes at the antiresonances)")
    summarise("3 modes", true, [own_fit(noisy(true, 0.01, s, additive=True)) for s in SEEDS])
    true = CASES["close pair (3 % apart)"]
    print("close pair 800/824 Hz, zeta 1 %, 1 % multiplicative noise: automatic count")
    summarise("close", true, [own_fit(noisy(true, 0.01, s)) for s in SEEDS])
    print("close pair, n_modes=2 given")
    summarise("close", true, [own_fit(noisy(true, 0.01, s), n_modes=2) for s in SEEDS])


if __name__ == "__main__":
    main()
