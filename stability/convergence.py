"""Converged sdm lobes: a step count chosen from the dynamics, islands found, limits checked.

Three things make a discretised limit wrong without any warning (issue 18 §3):

* too few steps for the retained modes (:func:`auto_steps` chooses them from the highest
  significant mode and the time the flutes spend in the cut);
* a flip island thinner than one depth cell, which the grid steps over: where a neighbouring
  speed has a lower limit, the depth just above that limit is tested at this speed too, and a
  chatter found there is bisected (:func:`refine_envelope`, repeated until nothing changes, so
  an island propagates along the speed axis);
* a limit that moves with the step count, e.g. at the edge of a flip lobe, where 30 steps put a
  flip at 5.42 mm that 60 steps do not see: each limit is checked with twice the steps at
  (1 -/+ tol) of it; where the check fails, that speed is solved again with twice the steps, up
  to ``max_doublings`` times, and a speed that still moves earns a warning.

The check is pointwise (two Floquet matrices per speed), so it costs a few grid depths, not a
second map.
"""

from __future__ import annotations

import math

import numpy as np

from stability import sdm
from thinwall_base.errors import InvalidParameterError

__all__ = ["auto_steps", "refine_envelope", "MIN_STEPS", "MAX_STEPS", "STEPS_PER_MODE_PERIOD",
           "SIGNIFICANT_MODE_FRACTION", "CONVERGENCE_TOL"]

#: Fewest steps across the cut (below this even a single slow mode is poorly interpolated). [-]
MIN_STEPS = 20
#: Most steps :func:`auto_steps` chooses (matrix size grows with it; the check doubles from there). [-]
MAX_STEPS = 60
#: Steps per period of the highest significant mode while the flutes cut: the linear interpolation
#: of the delayed term errs by about (omega dt)^2 / 12, i.e. < 1 % for 8 or more. [-]
STEPS_PER_MODE_PERIOD = 8
#: Modes holding less than this fraction of the static compliance at the cut do not set the steps. [-]
SIGNIFICANT_MODE_FRACTION = 0.01
#: Relative half-width of the convergence check on each limit. [-]
CONVERGENCE_TOL = 0.01


def _mode_compliance(dynamics) -> np.ndarray:
    omega = 2.0 * math.pi * dynamics.natural_frequency_Hz
    return dynamics.shape_at_cut**2 / omega**2


def auto_steps(process, dynamics, rpm, *, steps_per_mode_period: float = STEPS_PER_MODE_PERIOD,
               min_steps: int = MIN_STEPS, max_steps: int = MAX_STEPS) -> int:
    """Steps across the cut that resolve the highest significant mode at the slowest speed. [-]

    The time step is the cut's duration over the steps (the flight out of the cut is one exact
    step), so ``steps = steps_per_mode_period * f_max * t_cut`` with t_cut the time the flutes spend
    in the cut per tooth period at the lowest speed (the whole tooth period when they always cut).
    A mode is significant when its modal compliance at the cut is at least
    :data:`SIGNIFICANT_MODE_FRACTION` of the total (a support can shift modes; the modes of the
    supported system are not recomputed here, the unsupported frequencies bound them from below
    only loosely, which is why every limit is also checked, :func:`refine_envelope`).
    """
    rpm = np.atleast_1d(np.asarray(rpm, dtype=float))
    if rpm.size == 0 or np.any(~np.isfinite(rpm)) or np.any(rpm <= 0):
        raise InvalidParameterError("spindle speeds must be finite and > 0 rpm")
    a = _mode_compliance(dynamics)
    keep = a >= SIGNIFICANT_MODE_FRACTION * a.sum()
    f_max = float(np.max(dynamics.natural_frequency_Hz[keep]))
    start, exit_ = process.engagement_rad
    arc = process.tooth_angle_rad if process.cuts_all_the_time else exit_ - start
    t_cut = arc / (2.0 * math.pi * float(rpm.min()) / 60.0)
    return int(min(max_steps, max(min_steps, math.ceil(steps_per_mode_period * f_max * t_cut))))


def _radius(process, dynamics, rpm, depth, steps):
    return sdm._pointwise(process, dynamics, np.asarray(rpm, float), np.asarray(depth, float), steps)


def _bisect(process, dynamics, rpm, lo, hi, steps, bisections):
    """Bisection of stable lo / unstable hi, all speeds at once; returns (limit, critical multiplier)."""
    lo, hi = lo.copy(), hi.copy()
    for _ in range(bisections):
        mid = 0.5 * (lo + hi)
        r, _ = _radius(process, dynamics, rpm, mid, steps)
        bad = r >= 1.0
        hi = np.where(bad, mid, hi)
        lo = np.where(bad, lo, mid)
    _, mu = _radius(process, dynamics, rpm, hi, steps)
    return 0.5 * (lo + hi), mu


def _islands(process, dynamics, rpm, limit, kind, mu, steps, depth_max, n_depths, bisections, tol, max_passes=20):
    """Test each speed just above a lower neighbour's limit; bisect where it chatters. Returns the count."""
    found = 0
    cell = depth_max / n_depths
    for _ in range(max_passes):
        capped = np.where(np.isfinite(limit), limit, depth_max)
        left = np.concatenate([[np.inf], capped[:-1]])
        right = np.concatenate([capped[1:], [np.inf]])
        neighbour = np.minimum(left, right)
        trial = neighbour * (1.0 + 0.5 * tol)
        todo = np.flatnonzero(trial < capped * (1.0 - tol))
        if todo.size == 0:
            break
        r, _ = _radius(process, dynamics, rpm[todo], trial[todo], steps)
        hit = todo[r >= 1.0]
        if hit.size == 0:
            break
        # every grid depth below the old limit was stable; the highest one below the trial brackets it
        lo = np.floor(trial[hit] / cell) * cell
        lo = np.where(lo >= trial[hit], trial[hit] - cell, lo).clip(0.0)
        new, m = _bisect(process, dynamics, rpm[hit], lo, trial[hit], steps, bisections)
        limit[hit], mu[hit] = new, m
        kind[hit] = sdm.instability_kind(m)
        found += hit.size
    return found


def refine_envelope(process, dynamics, rpm, env: dict, *, steps: int, depth_max_mm: float, n_depths: int,
                    bisections: int = 12, tol: float = CONVERGENCE_TOL, max_doublings: int = 2) -> dict:
    """Islands and step convergence of an :func:`stability.sdm.sdm_envelope` result (module docstring).

    Returns
    -------
    dict
        ``depth_limit_mm``, ``kind``, ``multiplier`` (refined copies), ``steps_used`` (per speed),
        ``islands_found`` (speeds lowered by the neighbour test), ``unconverged`` (indices of speeds
        whose limit still moved by more than ``tol`` at the last doubling), ``warnings``.
    """
    rpm = np.atleast_1d(np.asarray(rpm, dtype=float))
    limit = np.array(env["depth_limit_mm"], dtype=float)
    kind = np.array(env["kind"], dtype=object)
    mu = np.array(env.get("multiplier", np.full(rpm.size, np.nan)), dtype=complex)
    steps_used = np.full(rpm.size, int(steps))
    islands = _islands(process, dynamics, rpm, limit, kind, mu, steps, depth_max_mm, n_depths, bisections, tol)
    todo = np.arange(rpm.size)
    m = int(steps)
    for doubling in range(max_doublings + 1):
        if todo.size == 0:
            break
        fine = 2 * m
        d = limit[todo]
        finite = np.isfinite(d)
        ok = np.zeros(todo.size, dtype=bool)
        if np.any(finite):
            idx = todo[finite]
            r_lo, _ = _radius(process, dynamics, rpm[idx], limit[idx] * (1 - tol), fine)
            r_hi, _ = _radius(process, dynamics, rpm[idx], limit[idx] * (1 + tol), fine)
            ok[finite] = (r_lo < 1.0) & (r_hi >= 1.0)
        if np.any(~finite):
            idx = todo[~finite]
            r_top, _ = _radius(process, dynamics, rpm[idx], np.full(idx.size, depth_max_mm), fine)
            ok[~finite] = r_top < 1.0
        todo = todo[~ok]
        if todo.size == 0 or doubling == max_doublings:
            break
        # solve those speeds again with the finer steps, grid and islands included
        again = sdm.sdm_envelope(process, dynamics, rpm[todo], depth_max_mm, n_depths=n_depths, steps=fine,
                                 bisections=bisections)
        limit[todo], kind[todo] = again["depth_limit_mm"], again["kind"]
        mu[todo] = again["multiplier"]
        steps_used[todo] = fine
        m = fine
    warnings = []
    if todo.size:
        listed = ", ".join(f"{r:g}" for r in rpm[todo][:8]) + (" ..." if todo.size > 8 else "")
        warnings.append(f"{todo.size} limit(s) not converged to {100 * tol:g} % with {2 * m} steps (at {listed} rpm; "
                        "often the edge of a lobe, where the limit jumps): raise steps")
    return {"depth_limit_mm": limit, "kind": kind.astype(str), "multiplier": mu, "steps_used": steps_used,
            "islands_found": int(islands), "unconverged": todo, "warnings": warnings}
