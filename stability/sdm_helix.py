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

__all__ = ["helix_step_grid", "helix_unstable", "helix_envelope", "HelixDiscs", "period_map", "DEFAULT_DISCS"]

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


class HelixDiscs:
    """The period map with the helix resolved by ``discs`` axial discs (``stability.sdm.StraightFlutes``'s twin).

    The steps are laid out for the cut of ``depth_span_mm`` (the deepest depth tested), so every
    depth the grid, the bisection and the checks of ``stability.convergence`` ask for sees the same
    discretization; each depth gets its own per-step specific forces.
    """

    def __init__(self, process, dynamics, steps: int, discs: int, depth_span_mm: float):
        _check(steps, discs)
        self.process, self.dynamics, self.steps, self.discs = process, dynamics, int(steps), int(discs)
        self.depth_span_mm = float(depth_span_mm)
        dphi, _ = self._grid([0.0])
        self._speeds = sdm.SpeedMatrices(dynamics, dphi)  # the steps do not depend on the depth

    def with_steps(self, steps: int) -> "HelixDiscs":
        return HelixDiscs(self.process, self.dynamics, steps, self.discs, self.depth_span_mm)

    def _grid(self, depth):
        return helix_step_grid(self.process, depth, self.depth_span_mm, steps=self.steps, discs=self.discs)

    def grid_matrices(self, rpm, depth):
        """Step matrices for every speed (S,) with the depths (D,) of a grid: h_bar (D, m). [-]"""
        phi0, p, q, kind, c = self._speeds(rpm)
        return phi0, p, q, self._grid(depth)[1], kind, c

    def paired_matrices(self, rpm, depth):
        """Step matrices for paired (rpm[i], depth[i]): h_bar (S, 1, m). [-]"""
        phi0, p, q, kind, c = self._speeds(rpm)
        return phi0, p, q, self._grid(depth)[1][:, None, :], kind, c


def period_map(process, dynamics, steps: int, *, axial_discs: int | None = None, depth_span_mm: float | None = None):
    """The straight-flute map, or the helix one where ``axial_discs`` is given and the helix is not zero."""
    if axial_discs is None or process.helix_deg == 0:
        return sdm.StraightFlutes(process, dynamics, steps)
    return HelixDiscs(process, dynamics, steps, axial_discs, depth_span_mm)


def helix_unstable(process, dynamics, rpm, depth_mm, *, steps: int = sdm.DEFAULT_STEPS,
                   discs: int = DEFAULT_DISCS, depth_span_mm: float | None = None) -> np.ndarray:
    """Whether the cut chatters on the grid rpm (S,) x depth_mm (D,), helix resolved. [bool (S, D)]"""
    depth = np.atleast_1d(np.asarray(depth_mm, dtype=float))
    span = float(depth.max()) if depth_span_mm is None else float(depth_span_mm)
    return sdm.grid_unstable(HelixDiscs(process, dynamics, steps, discs, span), rpm, depth)


def helix_envelope(process, dynamics, rpm, depth_max_mm: float, *, n_depths: int = 200,
                   steps: int = sdm.DEFAULT_STEPS, discs: int = DEFAULT_DISCS, bisections: int = 12) -> dict:
    """Limiting depth at each speed with the helix resolved, as :func:`stability.sdm.sdm_envelope`.

    The steps cover the cut of ``depth_max_mm`` at every depth tested, so the grid and the
    bisection see the same discretization (:class:`HelixDiscs`, :func:`stability.sdm.envelope`).

    Returns
    -------
    dict
        ``depth_limit_mm`` (S,) [mm] (inf: stable up to depth_max), ``kind`` (S,), ``multiplier`` (S,),
        ``unstable_map`` and ``depth_grid_mm``.
    """
    if not (math.isfinite(depth_max_mm) and depth_max_mm > 0):
        raise InvalidParameterError(f"depth_max_mm must be finite and > 0 mm, got {depth_max_mm!r}")
    return sdm.envelope(HelixDiscs(process, dynamics, steps, discs, depth_max_mm), rpm, depth_max_mm,
                        n_depths=n_depths, bisections=bisections)
