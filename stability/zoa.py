"""Zero-order (Altintas–Budak) stability lobes for a wall flexible normal to itself.

With the specific force replaced by its mean over a tooth period,
h0 = Ktc alpha_yy (``CuttingProcess.directional_factor``), the regenerative
equation ``y = G F``, ``F = -a h0 (1 - e^{-i omega tau}) y`` has a nontrivial
solution at the chatter frequency omega_c when::

    1 + a h0 G(omega_c) (1 - e^{-i omega_c tau}) = 0.

Its imaginary part fixes the phase: with G = R + iI, cot(omega_c tau / 2) = -I/R,
so omega_c tau = 2 pi k + theta, theta = 2 mod(arctan(-R/I), pi) in (0, 2 pi),
k = 0, 1, ... the lobe number; its real part gives the depth::

    a_lim = -1 / (2 h0 R(omega_c)),   n = 60 omega_c / (N (2 pi k + theta))   [mm, rpm]

(the same as Altintas' epsilon = 3 pi - 2 psi form). Only chatter frequencies
with sign(R) = -sign(h0) give a positive depth. For a single mode the lowest
depth is -1 / (2 h0 min R) with min R = -1 / (4 k zeta (1 + zeta)).

The helix angle is taken as zero and the time variation of h(t) is dropped:
that is the zero-order approximation, good where h(t) varies little (high
radial immersion, many flutes) and blind to the flip (period-doubling) lobes
of low immersion. Every boundary it finds is a Hopf boundary.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["chatter_frequency_grid", "zoa_lobe_curves", "zoa_envelope"]

#: Chatter-frequency samples per mode band (plus a log grid over the whole range). [-]
_BAND_POINTS = 801
_LOG_POINTS = 3000


def chatter_frequency_grid(dynamics) -> np.ndarray:
    """Chatter frequencies to scan: dense around every damped resonance, log-spaced elsewhere. [Hz]"""
    A, _, _ = dynamics.state_space()
    lam = np.linalg.eigvals(A)
    lam = lam[lam.imag > 0]
    f_d = np.abs(lam) / (2.0 * math.pi)
    zeta = np.clip(-lam.real / np.abs(lam), 1e-4, 0.5)
    u = np.sinh(np.linspace(-4.0, 4.0, _BAND_POINTS)) / math.sinh(4.0) * 15.0  # denser at the peak
    bands = (f_d[:, None] * (1.0 + zeta[:, None] * u[None, :])).ravel()
    wide = np.geomspace(0.2 * f_d.min(), 3.0 * f_d.max(), _LOG_POINTS)
    grid = np.unique(np.concatenate([bands, wide]))
    return grid[grid > 0]


def zoa_lobe_curves(process, dynamics, lobes, freq_Hz=None):
    """Each lobe as a curve: spindle speed and depth limit for every chatter frequency.

    Parameters
    ----------
    process : CuttingProcess
    dynamics : WallDynamics
    lobes : array_like of int
        Lobe numbers k >= 0. [-]
    freq_Hz : array_like or None
        Chatter frequencies (default :func:`chatter_frequency_grid`). [Hz]

    Returns
    -------
    rpm : ndarray (lobes, freqs)
        Spindle speed of each (lobe, chatter frequency); nan where no positive depth exists. [rpm]
    depth_mm : ndarray (freqs,)
        Limiting axial depth at each chatter frequency (the same for every lobe). [mm]
    freq_Hz : ndarray (freqs,)
        The chatter frequencies. [Hz]
    """
    f = chatter_frequency_grid(dynamics) if freq_Hz is None else np.asarray(freq_Hz, dtype=float)
    h0 = process.ktc_N_per_mm2 * process.directional_factor
    G = dynamics.receptance_mm_per_N(f)
    R, I = G.real, G.imag
    with np.errstate(divide="ignore", invalid="ignore"):
        depth = np.where(R * h0 < 0, -1.0 / (2.0 * h0 * R), np.nan)
        theta = 2.0 * np.mod(np.arctan(-R / I), math.pi)
    theta = np.where(theta <= 0, 2.0 * math.pi, theta)  # I -> 0 limit
    k = np.asarray(lobes, dtype=float)[:, None]
    rpm = 60.0 * 2.0 * math.pi * f / (process.flutes * (2.0 * math.pi * k + theta))
    return np.where(np.isfinite(depth), rpm, np.nan), depth, f


def zoa_envelope(process, dynamics, rpm) -> dict:
    """Zero-order limiting depth over all lobes at the spindle speeds ``rpm``.

    Parameters
    ----------
    process : CuttingProcess
    dynamics : WallDynamics
    rpm : array_like
        Spindle speeds, > 0. [rpm]

    Returns
    -------
    dict
        ``depth_limit_mm`` (nan where no lobe exists: h0 = 0), ``chatter_frequency_Hz``, ``lobe``
        (k of the limiting lobe) and the lobe ``curves`` (list of (rpm, depth) arrays) for plotting.
    """
    rpm = np.asarray(rpm, dtype=float)
    f = chatter_frequency_grid(dynamics)
    _, depth, _ = zoa_lobe_curves(process, dynamics, [0], f)
    finite = np.isfinite(depth)
    if not np.any(finite):
        nan = np.full(rpm.shape, np.nan)
        return {"depth_limit_mm": nan, "chatter_frequency_Hz": nan, "lobe": np.full(rpm.shape, -1), "curves": []}
    # lobe k reaches speeds up to 60 f / (N 2 pi k): lobes beyond the one whose top is below min(rpm) are not needed
    k_max = int(np.ceil(60.0 * f[finite].max() / (process.flutes * rpm.min()))) + 1
    lobes = np.arange(k_max + 1)
    speeds, _, _ = zoa_lobe_curves(process, dynamics, lobes, f)  # (lobes, freqs)
    # segments between consecutive chatter frequencies of one lobe, both ends valid; each segment
    # covers a range of speeds, and the sorted targets inside it are one contiguous run
    r0, r1 = speeds[:, :-1].ravel(), speeds[:, 1:].ravel()
    d0 = np.broadcast_to(depth[None, :-1], speeds[:, :-1].shape).ravel()
    d1 = np.broadcast_to(depth[None, 1:], speeds[:, 1:].shape).ravel()
    f0 = np.broadcast_to(f[None, :-1], speeds[:, :-1].shape).ravel()
    f1 = np.broadcast_to(f[None, 1:], speeds[:, 1:].shape).ravel()
    lobe_of = np.broadcast_to(lobes[:, None], speeds[:, :-1].shape).ravel()
    valid = np.isfinite(r0) & np.isfinite(r1) & (r0 != r1)
    r0, r1, d0, d1, f0, f1, lobe_of = (v[valid] for v in (r0, r1, d0, d1, f0, f1, lobe_of))
    order = np.argsort(rpm, kind="stable")
    sorted_rpm = rpm[order]
    first = np.searchsorted(sorted_rpm, np.minimum(r0, r1), side="left")
    last = np.searchsorted(sorted_rpm, np.maximum(r0, r1), side="right")
    counts = last - first
    seg = np.repeat(np.arange(r0.size), counts)
    target = order[np.repeat(first - np.cumsum(counts) + counts, counts) + np.arange(counts.sum())]
    t = (rpm[target] - r0[seg]) / (r1[seg] - r0[seg])
    d = d0[seg] + t * (d1[seg] - d0[seg])
    best = np.full(rpm.shape, np.inf)
    np.minimum.at(best, target, d)
    # the winning segment of each target (first one reaching the minimum)
    winner = np.full(rpm.shape, -1)
    hit = d <= best[target]
    winner[target[hit][::-1]] = np.flatnonzero(hit)[::-1]
    best_f = np.full(rpm.shape, np.nan)
    best_k = np.full(rpm.shape, -1)
    ok = winner >= 0
    best_f[ok] = f0[seg[winner[ok]]] + t[winner[ok]] * (f1[seg[winner[ok]]] - f0[seg[winner[ok]]])
    best_k[ok] = lobe_of[seg[winner[ok]]]
    missing = ~np.isfinite(best)
    best[missing] = np.nan
    curves = [(speeds[k][finite], depth[finite]) for k in lobes]
    return {"depth_limit_mm": best, "chatter_frequency_Hz": best_f, "lobe": best_k, "curves": curves}
