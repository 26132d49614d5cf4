"""Lobes that learn from the cuts already made: a posterior over the wall's uncertain dynamics.

As in the Bayesian stability work of Karandikar, Schmitz and Cornelius, the
uncertain inputs (each learned mode's natural frequency, damping ratio and
modal stiffness; the support contact's stiffness and damping when there is a
support) get log-normal priors centred on the part's model, and each cut made
is a datum with the likelihood::

    P(stable | cut i, theta) = 1 / (1 + exp(-(a_lim(n_i; theta) - a_i) / (w a_lim(n_i; theta))))

(``w``, the boundary width, turns the sharp lobe into a probability: a cut 10 %
below the limit is stable with 73 %, 30 % below with 95 % at w = 0.1); a
chattering cut contributes 1 - P, and its chatter frequency, where measured, a
normal term about the zero-order chatter frequency at the limit (3 % scatter). The posterior is sampled with emcee's
affine-invariant ensemble sampler, all walkers at once: the limit at the cut
speeds comes from the zero-order solution evaluated for every walker in one
numpy pass (:func:`zoa_limits`, checked against ``stability.zoa.zoa_envelope``
in the tests). The zero-order solution sees no flip lobes and, at low radial
immersion, misses the limit by a speed-dependent factor; ``thinwall lobes learn``
therefore multiplies the fast limits by sdm / zoa at the prior's centre
(:func:`sdm_correction`) and checks the posterior's median by sdm at the cut speeds.

The parameters are sampled as logarithms, so they stay positive. Modes not
learned keep the model's values. A mode given by (f, zeta, k) at the cutting
point has the shape phi = 2 pi f / sqrt(k) there; its shape at the support
point keeps the model's ratio to it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from stability.dynamics import WallDynamics, coupled_receptance
from thinwall_base.errors import InvalidParameterError

__all__ = ["Prior", "prior_from_dynamics", "zoa_limits", "log_likelihood", "sample_posterior", "Posterior",
           "stability_probability", "sdm_correction", "DEFAULT_SIGMAS", "BOUNDARY_WIDTH", "FREQUENCY_SCATTER"]

#: Log-normal prior widths (sigma of the logarithm): natural frequency, damping ratio, modal stiffness,
#: contact stiffness, contact damping. A damping ratio is known within a factor ~2, a frequency within ~5 %. [-]
DEFAULT_SIGMAS = {"fn": 0.05, "zeta": 0.7, "k": 0.25, "ks": 0.7, "cs": 0.7}
#: Width of the stability boundary as a fraction of the limiting depth. [-]
BOUNDARY_WIDTH = 0.1
_BAND = np.sinh(np.linspace(-4.0, 4.0, 241)) / math.sinh(4.0) * 15.0  # per-mode chatter-frequency band, in zeta
_WIDE = np.geomspace(0.3, 3.0, 300)  # times the lowest / highest natural frequency


@dataclass(frozen=True)
class Prior:
    """Log-normal priors over the learned parameters; the rest of the model is held fixed.

    ``names`` e.g. ("fn_1_Hz", "zeta_1", "k_1_N_per_mm", ...), ``median`` and ``sigma`` (of the log) per name;
    ``base`` the full model (frequencies, damping ratios, stiffnesses per mode, the support ratio of the
    shapes, the contact stiffness and damping); ``learned`` the indices of the learned modes.
    """

    names: tuple
    median: np.ndarray
    sigma: np.ndarray
    fn_Hz: np.ndarray
    zeta: np.ndarray
    k_N_per_mm: np.ndarray
    support_ratio: np.ndarray
    ks_N_per_mm: float
    cs_Ns_per_mm: float
    learned: tuple
    learn_contact: bool = False

    @property
    def ndim(self) -> int:
        return len(self.names)

    def log_prior(self, log_theta) -> np.ndarray:
        z = (np.asarray(log_theta) - np.log(self.median)) / self.sigma
        return -0.5 * np.sum(z * z, axis=-1)

    def draw(self, n: int, rng) -> np.ndarray:
        """n draws of log(theta). [-]"""
        return np.log(self.median) + self.sigma * rng.standard_normal((n, self.ndim))

    def unpack(self, log_theta):
        """Per walker: fn, zeta, k (W, M), ks, cs (W,) from log(theta) (W, ndim)."""
        theta = np.exp(np.atleast_2d(log_theta))
        W = theta.shape[0]
        fn = np.tile(self.fn_Hz, (W, 1))
        zeta = np.tile(self.zeta, (W, 1))
        k = np.tile(self.k_N_per_mm, (W, 1))
        for j, mode in enumerate(self.learned):
            fn[:, mode], zeta[:, mode], k[:, mode] = theta[:, 3 * j], theta[:, 3 * j + 1], theta[:, 3 * j + 2]
        ks = np.full(W, self.ks_N_per_mm)
        cs = np.full(W, self.cs_Ns_per_mm)
        if self.learn_contact:
            ks, cs = theta[:, -2], theta[:, -1]
        return fn, zeta, k, ks, cs

    def dynamics(self, log_theta) -> WallDynamics:
        """The ``WallDynamics`` of one parameter vector."""
        fn, zeta, k, ks, cs = (v[0] for v in self.unpack(log_theta))
        dyn = WallDynamics.from_modes(fn, zeta, k)
        if ks > 0 or cs > 0:
            dyn = dyn.with_support(float(ks), float(cs), self.support_ratio * dyn.shape_at_cut)
        return dyn


def prior_from_dynamics(dynamics: WallDynamics, *, learn_modes=None, sigmas=None, max_modes: int = 3) -> Prior:
    """Priors centred on ``dynamics`` (the part's model at the point, its support included).

    ``learn_modes``: indices of the modes to learn (default: the ones holding >= 5 % of the static
    compliance at the cutting point, at most ``max_modes``, the most compliant first).
    """
    sig = DEFAULT_SIGMAS | (sigmas or {})
    f = dynamics.natural_frequency_Hz
    phi = dynamics.shape_at_cut
    with np.errstate(divide="ignore"):
        k = (2 * math.pi * f) ** 2 / phi**2
    compliance = np.where(np.isfinite(k), 1.0 / k, 0.0)
    if learn_modes is None:
        order = np.argsort(-compliance)
        learn_modes = [int(i) for i in order[:max_modes] if compliance[i] >= 0.05 * compliance.sum()]
    learn_modes = tuple(sorted(int(i) for i in learn_modes))
    if not learn_modes or any(not 0 <= i < f.size for i in learn_modes):
        raise InvalidParameterError(f"modes to learn must be indices 0..{f.size - 1}, got {learn_modes!r}")
    zeta = np.maximum(dynamics.damping_ratio, 1e-4)  # a log-normal prior needs a positive centre
    names, median, sigma = [], [], []
    for j, i in enumerate(learn_modes, start=1):
        names += [f"fn_{j}_Hz", f"zeta_{j}", f"k_{j}_N_per_mm"]
        median += [f[i], zeta[i], k[i]]
        sigma += [sig["fn"], sig["zeta"], sig["k"]]
    support = dynamics.shape_at_cut if dynamics.shape_at_support is None else dynamics.shape_at_support
    ratio = np.where(phi != 0, support / np.where(phi != 0, phi, 1.0), 0.0)
    learn_contact = dynamics.has_support
    if learn_contact:
        names += ["ks_N_per_mm", "cs_Ns_per_mm"]
        median += [max(dynamics.support_stiffness_N_per_mm, 1e-6), max(dynamics.support_damping_Ns_per_mm, 1e-6)]
        sigma += [sig["ks"], sig["cs"]]
    return Prior(tuple(names), np.asarray(median, float), np.asarray(sigma, float), f.copy(), zeta.copy(),
                 np.where(np.isfinite(k), k, 1e30), ratio, dynamics.support_stiffness_N_per_mm,
                 dynamics.support_damping_Ns_per_mm, learn_modes, learn_contact)


def _receptance(fn, zeta, k, ks, cs, ratio, freq):
    """Direct receptance at the cut for W parameter sets on W frequency grids (W, F). [mm/N]"""
    w = 2 * math.pi * freq[:, :, None]
    om = 2 * math.pi * fn[:, None, :]
    den = om**2 - w**2 + 2j * zeta[:, None, :] * om * w
    phi2 = om**2 / k[:, None, :]  # phi_c^2
    h_cc = np.sum(phi2 / den, axis=-1)
    if not (np.any(ks > 0) or np.any(cs > 0)):
        return h_cc
    h_cs = np.sum(ratio * phi2 / den, axis=-1)
    h_ss = np.sum(ratio**2 * phi2 / den, axis=-1)
    return coupled_receptance(h_cc, h_cs, h_ss, ks[:, None], cs[:, None], freq)


def _grid(fn, zeta):
    """Chatter frequencies per parameter set: bands around each mode and a wide log grid (W, F), sorted. [Hz]"""
    bands = (fn[:, :, None] * (1.0 + np.clip(zeta, 1e-4, 0.5)[:, :, None] * _BAND)).reshape(fn.shape[0], -1)
    wide = np.concatenate([fn.min(axis=1, keepdims=True) * _WIDE[None, :150],
                           fn.max(axis=1, keepdims=True) * _WIDE[None, 150:]], axis=1)
    grid = np.sort(np.concatenate([bands, wide], axis=1), axis=1)
    return np.where(grid > 0, grid, 1e-3)


def zoa_limits(process, prior: Prior, log_theta, rpm, *, chunk_cells: float = 4e6, return_frequency: bool = False):
    """Zero-order limiting depth at each speed for every parameter set: (W, S) [mm] (inf: no lobe).

    At speed n the lobe condition 2 pi f tau = 2 pi k + theta(f) (``stability.zoa``) is solved for every
    lobe k >= 0 by locating, on a dense chatter-frequency grid, where (f tau - theta / 2 pi) crosses an
    integer; the depth is interpolated there and the smallest over the crossings is the limit.
    ``return_frequency``: also the chatter frequency of that crossing, (W, S) [Hz] (nan: no lobe).
    """
    fn, zeta, k, ks, cs = prior.unpack(log_theta)
    if ks.size and prior.ks_N_per_mm == 0 and not prior.learn_contact:
        ks = cs = np.zeros(ks.shape)
    freq = _grid(fn, zeta)
    G = _receptance(fn, zeta, k, ks, cs, prior.support_ratio, freq)
    h0 = process.ktc_N_per_mm2 * process.directional_factor
    R, I = G.real, G.imag
    with np.errstate(divide="ignore", invalid="ignore"):
        depth = np.where(R * h0 < 0, -1.0 / (2.0 * h0 * R), np.nan)
        theta = 2.0 * np.mod(np.arctan(-R / I), math.pi)
    theta = np.where(theta <= 0, 2.0 * math.pi, theta)
    rpm = np.atleast_1d(np.asarray(rpm, dtype=float))
    out = np.full((freq.shape[0], rpm.size), np.inf)
    out_f = np.full((freq.shape[0], rpm.size), np.nan)
    ok = np.isfinite(depth[:, :-1]) & np.isfinite(depth[:, 1:])
    per = max(1, int(chunk_cells // freq.size))
    for s0 in range(0, rpm.size, per):
        tau = 60.0 / (process.flutes * rpm[s0:s0 + per])  # (C,)
        q = freq[:, None, :] * tau[None, :, None] - theta[:, None, :] / (2 * math.pi)  # (W, C, F)
        whole = np.floor(q)
        # a crossing of an integer m >= 0 between neighbouring frequencies, both with a positive depth
        w, c, j = np.nonzero((whole[..., :-1] != whole[..., 1:]) & ok[:, None, :] & (whole[..., 1:] >= 0))
        q0, q1 = q[w, c, j], q[w, c, j + 1]
        m = np.maximum(whole[w, c, j], whole[w, c, j + 1])
        t = np.clip((m - q0) / (q1 - q0), 0.0, 1.0)
        d = depth[w, j] + t * (depth[w, j + 1] - depth[w, j])
        block = np.full((freq.shape[0], tau.size), np.inf)
        np.minimum.at(block, (w, c), d)
        out[:, s0:s0 + per] = block
        if return_frequency and w.size:
            order = np.lexsort((d, c, w))  # per (walker, speed) the shallowest crossing first
            key = w[order] * tau.size + c[order]
            first = order[np.r_[True, key[1:] != key[:-1]]]
            f = freq[w[first], j[first]] + t[first] * (freq[w[first], j[first] + 1] - freq[w[first], j[first]])
            out_f[w[first], s0 + c[first]] = f
    if return_frequency:
        return out, out_f
    return out


#: Relative scatter of a chatter frequency about the zero-order one at the limit (model and spectrum). [-]
FREQUENCY_SCATTER = 0.03


def log_likelihood(limits, cuts_depth, cuts_stable, width: float = BOUNDARY_WIDTH, *, frequency_Hz=None,
                   measured_frequency_Hz=None) -> np.ndarray:
    """Sum over cuts of log P(observed verdict) for limits (W, C), plus the chatter frequencies. [-]

    Where a chattering cut's frequency is known (``measured_frequency_Hz`` finite), the predicted
    chatter frequency at the limit (``frequency_Hz`` (W, C)) adds a normal term of relative
    scatter :data:`FREQUENCY_SCATTER`; no lobe there makes the datum impossible.
    """
    lim = np.where(np.isfinite(limits), limits, 1e12)
    x = (lim - cuts_depth[None, :]) / (width * lim)
    sign = np.where(cuts_stable, 1.0, -1.0)[None, :]
    total = np.sum(-np.logaddexp(0.0, -sign * x), axis=1)  # log sigmoid(sign x)
    if measured_frequency_Hz is not None and frequency_Hz is not None:
        known = np.isfinite(measured_frequency_Hz)
        if np.any(known):
            fm = measured_frequency_Hz[known][None, :]
            z = (np.asarray(frequency_Hz)[:, known] - fm) / (FREQUENCY_SCATTER * fm)
            total = total + np.sum(np.where(np.isfinite(z), -0.5 * z * z, -1e6), axis=1)
    return total


@dataclass
class Posterior:
    """Samples of log(theta) (n, ndim) from the posterior, with the prior they came from."""

    prior: Prior
    samples: np.ndarray
    acceptance: float
    autocorr_steps: float
    walkers: int
    steps: int
    warnings: list = field(default_factory=list)

    def summary(self, probs=(0.05, 0.5, 0.95)) -> list[dict]:
        """Per parameter: the prior median and interval, the posterior's. [units of each name]"""
        z = {0.05: -1.6449, 0.5: 0.0, 0.95: 1.6449}
        out = []
        for j, name in enumerate(self.prior.names):
            post = np.exp(np.quantile(self.samples[:, j], probs))
            pri = [float(self.prior.median[j] * math.exp(z.get(p, 0.0) * self.prior.sigma[j])) for p in probs]
            out.append({"name": name, "prior_median": pri[1], "prior_90": [pri[0], pri[2]],
                        "posterior_median": float(post[1]), "posterior_90": [float(post[0]), float(post[2])]})
        return out


def sample_posterior(process, prior: Prior, cuts_rpm, cuts_depth, cuts_stable, *, walkers: int | None = None,
                     steps: int = 1500, burn: int | None = None, width: float = BOUNDARY_WIDTH,
                     seed: int = 0, chatter_frequency_Hz=None, correction=None) -> Posterior:
    """emcee over log(theta): prior x likelihood of the cuts, all walkers vectorised.

    ``chatter_frequency_Hz`` (C,): the measured chatter frequency of each cut (nan: unknown).
    ``correction`` (C,): factors on the zero-order limits at the cut speeds, e.g. sdm / zoa at the
    prior's centre (:func:`sdm_correction`): the fast surrogate corrected to the reference there.
    """
    import emcee

    freq_meas = None
    if chatter_frequency_Hz is not None:
        freq_meas = np.asarray(chatter_frequency_Hz, dtype=float)
        if not np.any(np.isfinite(freq_meas)):
            freq_meas = None
    cuts_rpm = np.asarray(cuts_rpm, dtype=float)
    cuts_depth = np.asarray(cuts_depth, dtype=float)
    cuts_stable = np.asarray(cuts_stable, dtype=bool)
    if not (0 < width < 1):
        raise InvalidParameterError(f"boundary width must lie in (0, 1), got {width!r}")
    ndim = prior.ndim
    walkers = walkers or max(32, 4 * ndim)
    burn = steps // 3 if burn is None else burn
    if not (steps > burn >= 0):
        raise InvalidParameterError(f"need steps > burn-in >= 0, got {steps}, {burn}")

    factor = np.ones(cuts_rpm.shape) if correction is None else np.asarray(correction, dtype=float)

    def log_prob(log_theta):
        if cuts_rpm.size == 0:
            return prior.log_prior(log_theta)
        limits, freq = zoa_limits(process, prior, log_theta, cuts_rpm, return_frequency=True)
        return prior.log_prior(log_theta) + log_likelihood(limits * factor, cuts_depth, cuts_stable, width,
                                                           frequency_Hz=freq, measured_frequency_Hz=freq_meas)

    rng = np.random.default_rng(seed)
    sampler = emcee.EnsembleSampler(walkers, ndim, log_prob, vectorize=True)
    sampler.random_state = np.random.RandomState(seed).get_state()  # emcee's own generator: seeded runs repeat
    sampler.run_mcmc(prior.draw(walkers, rng), steps, progress=False)
    chain = sampler.get_chain(discard=burn, flat=True)
    warnings = []
    try:
        tau = float(np.max(sampler.get_autocorr_time(discard=burn, tol=0)))  # tol=0: judged below, not logged
    except Exception:  # noqa: BLE001 - emcee raises its own AutocorrError on short chains
        tau = math.nan
    if math.isfinite(tau) and (steps - burn) < 20 * tau:
        warnings.append(f"the chain after burn-in ({steps - burn} steps) is shorter than 20 autocorrelation times "
                        f"({tau:.0f} steps): raise --mcmc-steps")
    return Posterior(prior, chain, float(np.mean(sampler.acceptance_fraction)), tau, walkers, steps, warnings)


def stability_probability(limits, depth_mm, width: float = BOUNDARY_WIDTH) -> np.ndarray:
    """Posterior predictive P(stable) over (speed, depth) from limits (n, S) of n samples: (S, D). [-]"""
    lim = np.where(np.isfinite(limits), limits, 1e12)[:, :, None]
    x = (lim - np.asarray(depth_mm, dtype=float)[None, None, :]) / (width * lim)
    return np.mean(0.5 * (1.0 + np.tanh(0.5 * x)), axis=0)


def sdm_correction(process, prior: Prior, rpm, *, steps: int = 30, n_depths: int = 60, centre=None) -> np.ndarray:
    """sdm limit over the zero-order one at the prior's centre, per speed (1 where either has no limit). [-]

    ``centre``: log(theta) to take the ratio at instead (e.g. a first posterior's median).

    The zero-order solution drops the time variation of the cutting force: at low radial immersion it
    is off by a factor that changes along the speed (0.7-2.7 on the thesis wall at 10 % immersion).
    Multiplying the fast limits by this factor makes them agree with sdm at the prior's centre; away
    from it the factor is carried over unchanged (an approximation, checked by sdm on the posterior).
    A speed stable up to the top of the sdm grid gets the top over the zero-order limit (a lower bound).
    """
    from stability.lobes import stability_lobes

    rpm = np.atleast_1d(np.asarray(rpm, dtype=float))
    centre = np.log(prior.median) if centre is None else np.asarray(centre, dtype=float)
    fast = zoa_limits(process, prior, centre[None], rpm)[0]
    ref = stability_lobes(process, prior.dynamics(centre), rpm, method="sdm", n_depths=n_depths, steps=steps)
    sdm_limit = np.where(np.isinf(ref.depth_limit_mm), ref.depth_max_mm, ref.depth_limit_mm)
    ratio = sdm_limit / fast
    return np.where(np.isfinite(ratio) & (ratio > 0), ratio, 1.0)
