"""Time-domain regenerative milling of the wall: the check on the lobes.

The nonlinear process the lobe methods linearise: the chip of flute j is::

    h_j = max(0, c sin(phi_j) + (y(t) - y_j,prev) cos(phi_j))     inside [phi_st, phi_ex], else 0

where y_j,prev is the relative displacement one tooth period earlier (the
surface the flute ahead left), so a flute that leaves the cut (h = 0) cuts
nothing and leaves the surface it met: the surface is stored as the
displacement the last cutting flute left at that angle. The Y force on the
tool, ``a (Ktc sin phi_j - Krc cos phi_j) h_j`` summed over flutes, drives the
wall's modes (``WallDynamics.state_space``), integrated exactly over each
step with the force held (zero-order hold). Steps are a whole fraction of
the tooth period, so the delay falls on the grid.

Straight flutes (helix 0), as in the lobe methods, unless ``axial_discs`` is
given: the depth is then cut into that many discs, each with the flute angle
lagging by ``kappa z`` (``CuttingProcess.helix_lag_rad_per_mm``) and its own
surface memory, the check on ``stability.sdm_helix``. The loop runs along time
(the delay recursion cannot be vectorised); each step works on a batch of
cases (depths) at once.
"""

from __future__ import annotations

import math

import numpy as np

from stability.sdm import discrete_matrices
from thinwall_base.errors import InvalidParameterError

__all__ = ["simulate_cut", "chatter_indicator"]


def simulate_cut(process, dynamics, rpm: float, depth_mm, *, feed_mm_per_tooth: float = 0.1,
                 periods: int = 400, steps_per_period: int = 120, axial_discs: int | None = None) -> dict:
    """Simulate the cut at one speed for a batch of depths.

    Parameters
    ----------
    process : CuttingProcess
    dynamics : WallDynamics
    rpm : float
        Spindle speed. [rpm]
    depth_mm : array_like (B,)
        Axial depths. [mm]
    feed_mm_per_tooth : float
        Feed per tooth c. [mm]
    periods : int
        Tooth periods simulated. [-]
    steps_per_period : int
        Time steps per tooth period. [-]
    axial_discs : int or None
        None: straight flutes. An integer: that many axial discs, the helix resolved. [-]

    Returns
    -------
    dict
        ``time_s`` (T,), ``y_mm`` (B, T) relative tool displacement along tool +Y (the wall moves
        by -y), ``once_per_tooth_mm`` (B, periods) y sampled at the start of each tooth period,
        ``contact_lost_fraction`` (B,) share of the engaged flute-steps (after the first
        period) where the flute had left the cut (chip clipped to 0).
    """
    depth = np.atleast_1d(np.asarray(depth_mm, dtype=float))
    if not (rpm > 0 and periods >= 2 and steps_per_period >= 8):
        raise InvalidParameterError("simulate_cut needs rpm > 0, periods >= 2 and steps_per_period >= 8")
    if axial_discs is not None and not (isinstance(axial_discs, (int, np.integer)) and axial_discs >= 1):
        raise InvalidParameterError(f"axial_discs must be None or an integer >= 1, got {axial_discs!r}")
    discs = 1 if axial_discs is None else int(axial_discs)
    kappa = 0.0 if axial_discs is None else process.helix_lag_rad_per_mm
    A, b, c = dynamics.state_space()
    tau = 60.0 / (process.flutes * rpm)
    dt = tau / steps_per_period
    phi0, p, q = discrete_matrices(A, b, dt)
    gamma = p + q  # force held over the step: int_0^dt e^{A(dt - s)} b ds
    start, exit_ = process.engagement_rad
    omega = 2.0 * math.pi * rpm / 60.0
    flutes = np.arange(process.flutes) * process.tooth_angle_rad
    # each disc's lag behind the flute's angle at the tool's end, per case: (B, discs, 1)
    lag = (kappa * depth[:, None] * (np.arange(discs) + 0.5) / discs)[..., None]
    n_steps = periods * steps_per_period
    cases = depth.size
    x = np.zeros((cases, c.size))
    # surface left at each angle of a revolution, per disc (flute j sits steps_per_period * j bins
    # ahead of flute 0; a disc's lag is the same at every pass, so it needs no bins of its own)
    per_rev = steps_per_period * process.flutes
    surface = np.zeros((cases, discs, per_rev))
    bin_offsets = np.arange(process.flutes) * steps_per_period
    y_hist = np.empty((cases, n_steps))
    lost = np.zeros(cases)
    engaged_steps = np.zeros(cases)
    ktc, krc = process.ktc_N_per_mm2, process.krc_N_per_mm2
    disc_depth = depth / discs
    for i in range(n_steps):
        y = x @ c
        phi = np.mod(omega * i * dt + flutes[None, None, :] - lag, 2.0 * math.pi)  # (B, discs, flutes)
        inside = (phi >= start) & (phi <= exit_)
        bins = (i + bin_offsets) % per_rev
        # each flute meets the surface the last cutting flute left at its angle
        met = surface[:, :, bins]
        h_raw = feed_mm_per_tooth * np.sin(phi) + (y[:, None, None] - met) * np.cos(phi)
        h = np.where(inside, np.maximum(h_raw, 0.0), 0.0)
        if i >= steps_per_period:
            lost += np.sum(inside & (h_raw < 0), axis=(1, 2))
            engaged_steps += np.sum(inside, axis=(1, 2))
        force = disc_depth * np.sum(h * (ktc * np.sin(phi) - krc * np.cos(phi)), axis=(1, 2))
        # the new surface: where a flute cut, what it left; where none cut, the old surface stays
        surface[:, :, bins] = np.where(h > 0, y[:, None, None], met)
        y_hist[:, i] = y
        x = x @ phi0.T + force[:, None] * gamma[None, :]
    return {"time_s": np.arange(n_steps) * dt, "y_mm": y_hist,
            "once_per_tooth_mm": y_hist[:, ::steps_per_period],
            "contact_lost_fraction": lost / np.maximum(engaged_steps, 1)}


def chatter_indicator(result, *, fraction: float = 0.25) -> np.ndarray:
    """Growth of the once-per-tooth samples: their spread at the end over their spread at the start. [-]

    A stable cut settles on the forced, tooth-periodic response, so its once-per-tooth samples
    converge to one value and their spread decays (indicator -> 0). In chatter the vibration is not
    tooth-periodic: the spread grows until the flutes leave the cut and then stays (indicator of
    order 1 or more). ``fraction`` is the share of the run in each window.
    """
    samples = result["once_per_tooth_mm"]
    width = max(2, int(samples.shape[1] * fraction))
    head, tail = samples[:, :width], samples[:, -width:]
    return np.ptp(tail, axis=1) / np.maximum(np.ptp(head, axis=1), np.finfo(float).tiny)
