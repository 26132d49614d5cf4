"""Converged sdm lobes: a step count chosen from the dynamics, islands found, limits checked.

Three things make a discretised limit wrong without any warning (issue 18 §3):

* too few steps for the retained modes (:func:`auto_steps` chooses them from the highest
  significant mode and the time the flutes spend in the cut);
* a flip island thinner than one depth cell, which the grid steps over: where a neighbouring
  speed has a lower limit, the depth just above that limit is tested at this speed too, and a
  chatter found there is bisected (:func:`refine_envelope`, repeated until nothing changes, so
  an island propagates along the speed axis);
* a limit that moves with the step count, e.g. at the edge of a flip lobe, where 30 steps put a
  flip at 5.42 mm that 60 steps do not see, or deep supported limits (the cutting stiffness
  a h then rivals the wall's and the regenerative term needs finer steps): each limit is checked
  with twice the steps at (1 -/+ tol) of it; where the check fails, that speed is solved again
  near its limit with twice the steps and Richardson-extrapolated (the scheme errs as 1/m^2);
  where the extrapolation's own error estimate is within tol the speed is settled, else it is
  checked again, up to ``max_doublings`` times; a speed that still moves earns a warning.

The check is pointwise (two Floquet matrices per speed), so it costs a few grid depths, not a
second map.
"""

from __future__ import annotations

import math

import numpy as np

from stability import sdm
from thinwall_base.errors import InvalidParameterError

__all__ = ["auto_steps", "auto_steps_per_speed", "period_maps", "refine_envelope", "MIN_STEPS", "MAX_STEPS",
           "STEPS_PER_MODE_PERIOD",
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
#: Bisections of a local bracket (2 tol wide at first: 5 halvings leave < 0.1 %). [-]
LOCAL_BISECTIONS = 5


def _modes_as_coupled(dynamics) -> tuple[np.ndarray, np.ndarray]:
    """Natural frequencies [Hz] and modal compliances at the cut [mm/N] of the system as coupled.

    The support adds k_s phi_s phi_s^T to the modal stiffness; its undamped modes are the
    eigenvectors of that matrix (unit modal masses), so a stiff head moves the modes up and the
    step count must follow them, not the unsupported frequencies.
    """
    K, _ = dynamics.modal_matrices()
    lam, vec = np.linalg.eigh(K)
    lam = np.clip(lam, 1e-12, None)
    shape = vec.T @ dynamics.shape_at_cut
    return np.sqrt(lam) / (2.0 * math.pi), shape**2 / lam


def _mode_compliance(dynamics) -> np.ndarray:
    return _modes_as_coupled(dynamics)[1]


def auto_steps(process, dynamics, rpm, *, steps_per_mode_period: float = STEPS_PER_MODE_PERIOD,
               min_steps: int = MIN_STEPS, max_steps: int = MAX_STEPS, helix_depth_mm: float | None = None) -> int:
    """Steps across the cut that resolve the highest significant mode at the slowest speed. [-]

    The time step is the cut's duration over the steps (the flight out of the cut is one exact
    step), so ``steps = steps_per_mode_period * f_max * t_cut`` with t_cut the time the flutes spend
    in the cut per tooth period at the lowest speed (the whole tooth period when they always cut).
    The modes are those of the system as coupled (a stiff head moves them up). A mode is
    significant when its modal compliance at the cut is at least :data:`SIGNIFICANT_MODE_FRACTION`
    of the total. Every limit is also checked with twice the steps (:func:`refine_envelope`).

    ``helix_depth_mm``: the helix is resolved by axial discs over this depth
    (``stability.sdm_helix.HelixDiscs``), whose steps span the cut's whole angular extent, the arc
    plus kappa a (up to the tooth period): the steps must resolve the mode over that longer time.
    """
    rpm = np.atleast_1d(np.asarray(rpm, dtype=float))
    if rpm.size == 0 or np.any(~np.isfinite(rpm)) or np.any(rpm <= 0):
        raise InvalidParameterError("spindle speeds must be finite and > 0 rpm")
    f, a = _modes_as_coupled(dynamics)
    keep = a >= SIGNIFICANT_MODE_FRACTION * a.sum()
    f_max = float(np.max(f[keep]))
    start, exit_ = process.engagement_rad
    arc = process.tooth_angle_rad if process.cuts_all_the_time else exit_ - start
    if helix_depth_mm is not None:
        arc = min(process.tooth_angle_rad, arc + abs(process.helix_lag_rad_per_mm) * float(helix_depth_mm))
    t_cut = arc / (2.0 * math.pi * float(rpm.min()) / 60.0)
    return int(min(max_steps, max(min_steps, math.ceil(steps_per_mode_period * f_max * t_cut))))


def auto_steps_per_speed(process, dynamics, rpm, **kw) -> np.ndarray:
    """:func:`auto_steps` at each speed, rounded up to a multiple of 5 so speeds share matrices. [-]"""
    rpm = np.atleast_1d(np.asarray(rpm, dtype=float))
    raw = np.array([auto_steps(process, dynamics, [r], **kw) for r in rpm])
    return np.minimum(5 * np.ceil(raw / 5.0).astype(int), kw.get("max_steps", MAX_STEPS))


def period_maps(process, dynamics, *, axial_discs: int | None = None, depth_max_mm: float | None = None):
    """steps -> the period map at that step count, each made once (its speeds' matrices kept).

    Straight flutes, or the helix by ``axial_discs`` over the grid's depth (``stability.sdm_helix``).
    The envelope, the island search and the step checks share one such factory, so no speed's step
    matrices are computed twice for one step count.
    """
    from stability.sdm_helix import period_map

    made = {}

    def maps(steps):
        steps = int(steps)
        if steps not in made:
            made[steps] = period_map(process, dynamics, steps, axial_discs=axial_discs, depth_span_mm=depth_max_mm)
        return made[steps]
    return maps


def envelope_per_speed_steps(process, dynamics, rpm, depth_max_mm, steps_per_speed, *,
                             axial_discs: int | None = None, maps=None, **kw) -> dict:
    """:func:`stability.sdm.envelope` with each group of speeds at its own step count.

    ``axial_discs``: the helix resolved; ``maps``: a :func:`period_maps` factory to share.
    """
    rpm = np.atleast_1d(np.asarray(rpm, dtype=float))
    maps = maps or period_maps(process, dynamics, axial_discs=axial_discs, depth_max_mm=depth_max_mm)
    limit = np.full(rpm.size, np.inf)
    kind = np.empty(rpm.size, dtype=object)
    mu = np.full(rpm.size, np.nan, dtype=complex)
    for m in np.unique(steps_per_speed):
        idx = np.flatnonzero(steps_per_speed == m)
        env = sdm.envelope(maps(m), rpm[idx], depth_max_mm, **kw)
        limit[idx], kind[idx], mu[idx] = env["depth_limit_mm"], env["kind"], env["multiplier"]
    return {"depth_limit_mm": limit, "kind": kind.astype(str), "multiplier": mu}


_chatters = sdm.paired_unstable


def _bisect(model, rpm, lo, hi, bisections):
    """Bisection of stable lo / unstable hi, all speeds at once; returns (limit, critical multiplier)."""
    lo, hi = lo.copy(), hi.copy()
    for _ in range(bisections):
        mid = 0.5 * (lo + hi)
        bad = _chatters(model, rpm, mid)
        hi = np.where(bad, mid, hi)
        lo = np.where(bad, lo, mid)
    mu = sdm.paired_multiplier(model, rpm, hi)
    return 0.5 * (lo + hi), mu


def _islands(model, rpm, limit, kind, mu, depth_max, n_depths, bisections, tol, max_passes=20):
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
        hit = todo[_chatters(model, rpm[todo], trial[todo])]
        if hit.size == 0:
            break
        # every grid depth below the old limit was stable; the highest one below the trial brackets it
        lo = np.floor(trial[hit] / cell) * cell
        lo = np.where(lo >= trial[hit], trial[hit] - cell, lo).clip(0.0)
        new, m = _bisect(model, rpm[hit], lo, trial[hit], bisections)
        limit[hit], mu[hit] = new, m
        kind[hit] = sdm.instability_kind(m)
        found += hit.size
    return found


def _local_resolve(model, rpm, limit, depth_max, tol, bisections):
    """The limit near ``limit`` with the map ``model``: bracket by geometric steps from it, then bisect. [mm]

    A speed without a finite limit starts from the grid top. Returns (limit, multiplier).
    """
    start = np.where(np.isfinite(limit), limit, depth_max)
    unstable0 = _chatters(model, rpm, start)
    lo = np.where(unstable0, np.nan, start)
    hi = np.where(unstable0, start, np.nan)
    factor = 1.0 + 2.0 * tol
    for _ in range(40):  # expand until every speed has a bracket (or hits 0 / the grid top)
        need_lo, need_hi = np.isnan(lo), np.isnan(hi) & (lo < depth_max)
        if not (np.any(need_lo) or np.any(need_hi)):
            break
        trial = np.where(need_lo, hi / factor, np.where(need_hi, np.minimum(lo * factor, depth_max), np.nan))
        act = np.flatnonzero(need_lo | need_hi)
        bad = _chatters(model, rpm[act], trial[act])
        for j, i in enumerate(act):
            if need_lo[i]:
                (hi.__setitem__(i, trial[i]) if bad[j] else lo.__setitem__(i, trial[i]))
            else:
                (hi.__setitem__(i, trial[i]) if bad[j] else lo.__setitem__(i, trial[i]))
        factor *= 2.0
    out = np.full(rpm.size, np.inf)
    mu = np.full(rpm.size, np.nan, dtype=complex)
    ok = np.isfinite(hi) & np.isfinite(lo)
    if np.any(ok):
        out[ok], mu[ok] = _bisect(model, rpm[ok], lo[ok], hi[ok], bisections)
    return out, mu


def refine_envelope(process, dynamics, rpm, env: dict, *, steps, depth_max_mm: float, n_depths: int,
                    bisections: int = 12, tol: float = CONVERGENCE_TOL, max_doublings: int = 2,
                    axial_discs: int | None = None, maps=None) -> dict:
    """Islands and step convergence of an :func:`stability.sdm.sdm_envelope` result (module docstring).

    ``axial_discs``: the envelope was solved with the helix resolved by this many axial discs
    (``stability.sdm_helix.HelixDiscs`` over the grid's depth); the checks then use that map too.
    ``maps``: a :func:`period_maps` factory to share with the envelope's solution.

    Returns
    -------
    dict
        ``depth_limit_mm``, ``kind``, ``multiplier`` (refined copies), ``steps_used`` (per speed),
        ``islands_found`` (speeds lowered by the neighbour test), ``unconverged`` (indices of speeds
        whose limit still moved by more than ``tol`` at the last doubling), ``warnings``.
    """
    rpm = np.atleast_1d(np.asarray(rpm, dtype=float))
    maps = maps or period_maps(process, dynamics, axial_discs=axial_discs, depth_max_mm=depth_max_mm)
    limit = np.array(env["depth_limit_mm"], dtype=float)
    kind = np.array(env["kind"], dtype=object)
    mu = np.array(env.get("multiplier", np.full(rpm.size, np.nan)), dtype=complex)
    steps_used = np.broadcast_to(np.asarray(steps, dtype=int), rpm.shape).copy()
    for m in np.unique(steps_used):  # islands: each group of speeds at its own steps
        idx = np.flatnonzero(steps_used == m)
        sub = [limit[idx], kind[idx], mu[idx]]
        found = _islands(maps(m), rpm[idx], *sub, depth_max_mm, n_depths, bisections, tol) \
            if idx.size > 1 else 0
        limit[idx], kind[idx], mu[idx] = sub
        islands = found if m == steps_used.min() else islands + found
    todo = np.arange(rpm.size)
    for doubling in range(max_doublings + 1):
        if todo.size == 0:
            break
        ok = np.zeros(todo.size, dtype=bool)
        for m in np.unique(steps_used[todo]):
            sel = steps_used[todo] == m
            idx = todo[sel]
            fine = maps(2 * int(m))
            finite = np.isfinite(limit[idx])
            good = np.zeros(idx.size, dtype=bool)
            if np.any(finite):
                f_idx = idx[finite]
                pair = _chatters(fine, np.concatenate([rpm[f_idx], rpm[f_idx]]),
                                 np.concatenate([limit[f_idx] * (1 - tol), limit[f_idx] * (1 + tol)]))
                good[finite] = ~pair[:f_idx.size] & pair[f_idx.size:]
            if np.any(~finite):
                top = _chatters(fine, rpm[idx[~finite]], np.full(int(np.sum(~finite)), depth_max_mm))
                good[~finite] = ~top
            ok[sel] = good
        todo = todo[~ok]
        if todo.size == 0 or doubling == max_doublings:
            break
        # solve those speeds again near their limit with twice the steps; the scheme's error falls as
        # 1/m^2, so where both limits are finite and of one kind the Richardson value (4 d_2m - d_m) / 3
        # is taken; its error estimate |d_2m - d_m| / 3 (the asymptotic error of d_2m) within tol settles
        # the speed, otherwise the next pass checks it with twice the steps again
        settled = np.zeros(rpm.size, dtype=bool)
        for m in np.unique(steps_used[todo]):
            idx = todo[steps_used[todo] == m]
            old_kind = kind[idx].copy()
            new, m_mu = _local_resolve(maps(2 * int(m)), rpm[idx], limit[idx], depth_max_mm, tol, LOCAL_BISECTIONS)
            new_kind = np.where(np.isfinite(new), sdm.instability_kind(np.where(np.isfinite(new), m_mu, 0)), "none")
            both = np.isfinite(new) & np.isfinite(limit[idx]) & (new_kind == old_kind)
            extrapolated = np.where(both, (4.0 * new - limit[idx]) / 3.0, new)
            use = both & (extrapolated > 0)
            settled[idx] = use & (np.abs(new - limit[idx]) / 3.0 <= tol * np.abs(extrapolated))
            limit[idx] = np.where(use, extrapolated, new)
            mu[idx], kind[idx] = m_mu, new_kind
            steps_used[idx] = 2 * int(m)
        todo = todo[~settled[todo]]
    warnings = []
    if todo.size:
        listed = ", ".join(f"{r:g}" for r in rpm[todo][:8]) + (" ..." if todo.size > 8 else "")
        warnings.append(f"{todo.size} limit(s) not converged to {100 * tol:g} % with up to {2 * int(steps_used.max())} "
                        f"steps (at {listed} rpm; "
                        "often the edge of a lobe, where the limit jumps): raise steps")
    return {"depth_limit_mm": limit, "kind": kind.astype(str), "multiplier": mu, "steps_used": steps_used,
            "islands_found": int(islands), "unconverged": todo, "warnings": warnings}
