"""Lobes that learn (stability.bayes): the fast zero-order limits, and a synthetic wall's posterior."""

from __future__ import annotations

import numpy as np
import pytest

from stability import CuttingProcess, WallDynamics
from stability import bayes
from stability.zoa import zoa_envelope

SLOT = CuttingProcess(flutes=4, ktc_N_per_mm2=1168.0, krc_N_per_mm2=632.0, radial_immersion=1.0)
LOW = CuttingProcess(flutes=2, ktc_N_per_mm2=1168.0, krc_N_per_mm2=632.0, radial_immersion=0.1)
TWO = WallDynamics.from_modes([875.0, 1400.0], [0.02, 0.03], [2500.0, 6000.0])


@pytest.mark.parametrize("process", [SLOT, LOW], ids=["slot", "10 %"])
@pytest.mark.parametrize("support", [None, (3000.0, 0.3)], ids=["bare", "supported"])
def test_fast_limits_agree_with_the_zero_order_envelope(process, support):
    dyn = TWO if support is None else TWO.with_support(*support)
    prior = bayes.prior_from_dynamics(dyn)
    rpm = np.linspace(3000, 20000, 120)
    fast = bayes.zoa_limits(process, prior, np.log(prior.median)[None], rpm)[0]
    ref = zoa_envelope(process, dyn, rpm)["depth_limit_mm"]
    # both interpolate the lobes between chatter-frequency samples; measured within 1 %
    np.testing.assert_allclose(fast, ref, rtol=0.015)


def test_prior_dynamics_round_trip_and_likelihood_signs():
    prior = bayes.prior_from_dynamics(TWO.with_support(3000.0, 0.3))
    assert prior.names[-2:] == ("ks_N_per_mm", "cs_Ns_per_mm")
    dyn = prior.dynamics(np.log(prior.median))
    np.testing.assert_allclose(dyn.receptance_mm_per_N([500.0, 900.0]),
                               TWO.with_support(3000.0, 0.3).receptance_mm_per_N([500.0, 900.0]), rtol=1e-9)
    lim = np.array([[2.0, 2.0]])
    # a stable cut below the limit and a chatter above it are likely; the reverse is not
    good = bayes.log_likelihood(lim, np.array([1.0, 3.0]), np.array([True, False]))
    bad = bayes.log_likelihood(lim, np.array([1.0, 3.0]), np.array([False, True]))
    assert good[0] > -0.1 > -5 > bad[0]


def _synthetic(n_modes, n_cuts, seed):
    """A wall whose true modes are known, the cuts labelled by its true limits, a prior off-centre by < 1 sigma."""
    rng = np.random.default_rng(seed)
    true = WallDynamics.from_modes([900.0, 1500.0][:n_modes], [0.03, 0.025][:n_modes], [4000.0, 9000.0][:n_modes])
    model = WallDynamics.from_modes([930.0, 1460.0][:n_modes], [0.02, 0.035][:n_modes], [3300.0, 10500.0][:n_modes])
    prior = bayes.prior_from_dynamics(model, learn_modes=range(n_modes))
    truth = np.log(np.array([[900.0, 0.03, 4000.0], [1500.0, 0.025, 9000.0]][:n_modes]).ravel())
    assert np.all(np.abs(truth - np.log(prior.median)) < prior.sigma)
    rpm = rng.uniform(4000, 16000, n_cuts)
    limit = bayes.zoa_limits(SLOT, prior, truth[None], rpm)[0]
    depth = rng.uniform(0.3, 2.5, n_cuts) * np.min(limit)
    return prior, truth, rpm, depth, depth < limit


def _check_recovery(prior, truth, post, speeds=np.linspace(4000, 16000, 100), coverage=0.9):
    lo, hi = np.quantile(post.samples, [0.025, 0.975], axis=0)
    assert np.all((lo <= truth) & (truth <= hi)), (np.exp(lo), np.exp(truth), np.exp(hi))
    true_lobes = bayes.zoa_limits(SLOT, prior, truth[None], speeds)[0]
    rng = np.random.default_rng(1)
    pick = post.samples[rng.choice(post.samples.shape[0], 150, replace=False)]
    band = np.quantile(bayes.zoa_limits(SLOT, prior, pick, speeds), [0.05, 0.95], axis=0)
    covered = np.mean((band[0] <= true_lobes) & (true_lobes <= band[1]))
    assert covered >= coverage, covered
    prior_band = np.quantile(bayes.zoa_limits(SLOT, prior, prior.draw(150, rng), speeds), [0.05, 0.95], axis=0)
    # the cuts taught it something: the band is narrower than the prior's (else coverage would be free)
    assert np.median((band[1] - band[0]) / (prior_band[1] - prior_band[0])) < 0.7
    return covered


def test_a_synthetic_walls_posterior_contains_the_truth_and_its_band_covers_the_true_lobes():
    # benchmarks/bayes_recovery.py (the same wall): over seeds 0-9 the truth lay in the 95 % interval every time,
    # coverage 0.94-1.00, band width 0.37-0.64 of the prior's
    prior, truth, rpm, depth, stable = _synthetic(1, 24, seed=3)
    post = bayes.sample_posterior(SLOT, prior, rpm, depth, stable, walkers=16, steps=300, seed=0)
    _check_recovery(prior, truth, post)


@pytest.mark.heavy   # 140 s: on demand (-m heavy); the one-mode recovery runs by default
def test_a_synthetic_two_mode_walls_posterior_recovers_it():
    prior, truth, rpm, depth, stable = _synthetic(2, 80, seed=5)
    post = bayes.sample_posterior(SLOT, prior, rpm, depth, stable, steps=3000, seed=0)
    _check_recovery(prior, truth, post)


def test_seeded_runs_repeat():
    prior, _, rpm, depth, stable = _synthetic(1, 8, seed=2)
    a = bayes.sample_posterior(SLOT, prior, rpm, depth, stable, walkers=12, steps=30, seed=4)
    b = bayes.sample_posterior(SLOT, prior, rpm, depth, stable, walkers=12, steps=30, seed=4)
    np.testing.assert_array_equal(a.samples, b.samples)


def test_chatter_frequencies_come_with_the_limits_and_pull_the_natural_frequency():
    dyn = WallDynamics.from_modes([900.0], [0.03], [4000.0])
    prior = bayes.prior_from_dynamics(dyn)
    rpm = np.linspace(4000, 16000, 40)
    lim, freq = bayes.zoa_limits(SLOT, prior, np.log(prior.median)[None], rpm, return_frequency=True)
    ref = zoa_envelope(SLOT, dyn, rpm)
    np.testing.assert_allclose(freq[0], ref["chatter_frequency_Hz"], rtol=5e-3)
    # one chattering cut whose spectrum showed 860 Hz: the posterior frequency moves from 900 towards it
    post = bayes.sample_posterior(SLOT, prior, [9000.0], [3 * float(lim[0].min())], [False], walkers=12,
                                  steps=150, seed=1, chatter_frequency_Hz=[860.0])
    fn = np.exp(np.median(post.samples[:, 0]))
    assert fn < 885.0, fn
