"""Discretization lobes with the helix resolved by axial discs.

With a helix angle beta the edge of a flute lags by ``kappa z`` at height z up
the tool (``kappa = 2 tan(beta) / D``, thesis Eq 3.3; ``CuttingProcess.helix_lag_rad_per_mm``).
The wall moves as one body along the cut's depth (its mode shape at the
cutting point), so every disc sees the same regenerative displacement and the
helix enters only through the specific force, now the mean over the depth a::

    h_a(phi) = (1/a) int_0^a h(phi - kappa z) dz,     F_y = -a h_a(phi) (y(t) - y(t - tau))

with h the straight-flute specific force of ``stability.process``. h_a depends
on the depth itself, so the depth no longer enters the period map only as a
factor: each depth gets its own per-step means. They are computed over
``discs`` axial discs (midpoint rule in z, exact in the rotation angle); the
period map is then the one of ``stability.sdm`` (``step_matrices``,
``_monodromy``), with the steps spread over the cut's whole angular extent,
[phi_st, phi_ex + kappa a_max], the tooth period if that covers it.

The helix smooths the engagement: at low radial immersion the flip lobes
shrink (or vanish once kappa a reaches the tooth pitch, where h_a is nearly
constant) and the limits move; the zero-order solution cannot see any of
this, since the mean of h_a over a tooth period is the straight-flute mean.
Checked against the time-domain simulation with the same discs
(``stability.timedomain.simulate_cut``, tests/stability/test_sdm_helix.py).
"""

from __future__ import annotations

import math

import numpy as np

from stability import sdm
from thinwall_base.errors import InvalidParameterError

__all__ = ["helix_step_grid", "helix_unstable", "helix_envelope", "DEFAULT_DISCS"]

#: Axial discs for the per-step means: the h_a error is O(1/discs) where an engagement edge crosses a step. [-]
DEFAULT_DISCS = 100


def _check(steps, discs):
    if not (isinstance(steps, (int, np.integer)) and steps >= 2):
        raise InvalidParameterError(f"steps must be an integer >= 2, got {steps!r}")
    if not (isinstance(discs, (int, np.integer)) and discs >= 1):
        raise InvalidParameterError(f"axial discs must be an integer >= 1, got {discs!r}")


def helix_step_grid(process, depth_mm, depth_span_mm: float, *, steps: int = sdm.DEFAULT_STEPS,
                    discs: int = DEFAULT_DISCS) -> tuple[np.ndarray, np.ndarray]:
    """Steps over one tooth period and the depth-averaged mean specific force on each.

    Parameters
    ----------
    process : CuttingProcess
        With ``helix_deg`` and ``diameter_mm``. [-]
    depth_mm : array_like (D,)
        Axial depths whose specific forces are wanted. [mm]
    depth_span_mm : float
        The depth the steps are laid out for: they cover the cut of this depth (use the deepest). [mm]
    steps, discs : int
        Steps across the cut and axial discs. [-]

    Returns
    -------
    dphi_rad : ndarray (m,)
        Rotation of each step. [rad]
    h_bar : ndarray (D, m)
        Mean of h_a over each step, for each depth. [N/mm^2]
    """
    _check(steps, discs)
    depth = np.atleast_1d(np.asarray(depth_mm, dtype=float))
    kappa = process.helix_lag_rad_per_mm
    start, exit_ = process.engagement_rad
    tooth = process.tooth_angle_rad
    span = exit_ - start + abs(kappa) * float(depth_span_mm)
    if span >= tooth * (1.0 - 1e-12):
        nodes = start + tooth * np.arange(steps + 1) / steps
    else:
        nodes = np.concatenate([start + span * np.arange(steps + 1) / steps, [start + tooth]])
    if kappa < 0:  # a left-hand helix lags the other way: the cut's extent starts kappa a earlier
        nodes = nodes - abs(kappa) * float(depth_span_mm)
    # disc midpoints z_i = a (i + 1/2) / discs; the angle of tooth 1 at disc z is phi - kappa z
    lag = kappa * depth[:, None] * (np.arange(discs) + 0.5) / discs  # (D, discs)
    shift = 2.0 * math.pi * math.ceil(max(0.0, float(lag.max(initial=0.0)) - float(nodes[0])) / (2.0 * math.pi) + 1)
    a = nodes[None, None, :-1] - lag[..., None] + shift  # h is 2 pi periodic: keep the angles >= 0
    b = nodes[None, None, 1:] - lag[..., None] + shift
    h_bar = process.mean_specific_force(a, b).mean(axis=1)
    return np.diff(nodes), h_bar


def _matrices(process, dynamics, rpm, depth_mm, depth_span_mm, steps, discs):
    dphi, h_bar = helix_step_grid(process, depth_mm, depth_span_mm, steps=steps, discs=discs)
    return sdm.step_matrices(dynamics, rpm, dphi, h_bar)


def helix_unstable(process, dynamics, rpm, depth_mm, *, steps: int = sdm.DEFAULT_STEPS,
                   discs: int = DEFAULT_DISCS, depth_span_mm: float | None = None) -> np.ndarray:
    """Whether the cut chatters on the grid rpm (S,) x depth_mm (D,), helix resolved. [bool (S, D)]"""
    rpm = np.atleast_1d(np.asarray(rpm, dtype=float))
    depth = np.atleast_1d(np.asarray(depth_mm, dtype=float))
    sdm._check_grid(rpm, depth)
    span = float(depth.max()) if depth_span_mm is None else float(depth_span_mm)
    mats = _matrices(process, dynamics, rpm, depth, span, steps, discs)
    n, m = mats[5].size, mats[3].shape[-1]
    per_chunk = max(1, int(sdm._CHUNK_BYTES // (8 * (n + m) ** 2 * 3 * depth.size)))
    out = np.empty((rpm.size, depth.size), dtype=bool)
    for first in range(0, rpm.size, per_chunk):
        sl = slice(first, first + per_chunk)
        chunk = tuple(v[sl] for v in mats[:3]) + mats[3:]
        grid = np.broadcast_to(depth, (chunk[0].shape[0], depth.size))
        out[sl] = sdm._grid_unstable(sdm._monodromy(chunk, grid), "bounds")
    return out


def _pointwise(process, dynamics, rpm, depth, span, steps, discs):
    """Critical multiplier for paired (rpm[i], depth[i]), each depth with its own specific force."""
    dphi, h_bar = helix_step_grid(process, depth, span, steps=steps, discs=discs)
    mats = sdm.step_matrices(dynamics, rpm, dphi, h_bar[:, None, :])
    return sdm._critical(sdm._monodromy(mats, depth[:, None]))[:, 0]


def helix_envelope(process, dynamics, rpm, depth_max_mm: float, *, n_depths: int = 200,
                   steps: int = sdm.DEFAULT_STEPS, discs: int = DEFAULT_DISCS, bisections: int = 12) -> dict:
    """Limiting depth at each speed with the helix resolved, as :func:`stability.sdm.sdm_envelope`.

    The steps cover the cut of ``depth_max_mm`` at every depth tested, so the grid and the
    bisection see the same discretization.

    Returns
    -------
    dict
        ``depth_limit_mm`` (S,) [mm] (inf: stable up to depth_max), ``kind`` (S,), ``multiplier`` (S,),
        ``depth_grid_mm``.
    """
    if not (math.isfinite(depth_max_mm) and depth_max_mm > 0):
        raise InvalidParameterError(f"depth_max_mm must be finite and > 0 mm, got {depth_max_mm!r}")
    if not (isinstance(n_depths, (int, np.integer)) and n_depths >= 1):
        raise InvalidParameterError(f"n_depths must be an integer >= 1, got {n_depths!r}")
    rpm = np.atleast_1d(np.asarray(rpm, dtype=float))
    grid = depth_max_mm * np.arange(1, n_depths + 1) / n_depths
    chatter = helix_unstable(process, dynamics, rpm, grid, steps=steps, discs=discs, depth_span_mm=depth_max_mm)
    found = chatter.any(axis=1)
    first = np.argmax(chatter, axis=1)
    hi = np.where(found, grid[first], depth_max_mm)
    lo = np.where(found & (first > 0), grid[np.maximum(first - 1, 0)], 0.0)
    todo = np.flatnonzero(found)
    mu_hi = np.full(rpm.size, np.nan, dtype=complex)
    for _ in range(bisections if todo.size else 0):
        mid = 0.5 * (lo[todo] + hi[todo])
        bad = np.abs(_pointwise(process, dynamics, rpm[todo], mid, depth_max_mm, steps, discs)) >= 1.0
        hi[todo] = np.where(bad, mid, hi[todo])
        lo[todo] = np.where(bad, lo[todo], mid)
    if todo.size:
        mu_hi[todo] = _pointwise(process, dynamics, rpm[todo], hi[todo], depth_max_mm, steps, discs)
    limit = np.where(found, 0.5 * (lo + hi), np.inf)
    kind = np.where(found, sdm.instability_kind(np.where(found, mu_hi, 0)), "none")
    return {"depth_limit_mm": limit, "kind": kind, "multiplier": mu_hi, "depth_grid_mm": grid}
