"""Discretization of the regenerative delay equation: Floquet multipliers and lobes.

The milling equation of the wall (``stability.process``, ``stability.dynamics``)::

    x' = A x + b F(t),   F(t) = -a h(t) (c.x(t) - c.x(t - tau)),   tau = 60 / (N n)

is time-periodic with period tau. Over one tooth period the time is cut into
steps; on each step the specific force is replaced by its exact mean over the
step (as in the semi-discretization of Insperger and Stepan, 2004) and the
regenerative force F is interpolated linearly between the step's nodes, both
the present and the delayed displacement (as in the full discretization of
Ding et al., 2010). The free vibration, x' = A x, is integrated exactly, so::

    x_{k+1} = Phi0 x_k + (Phi1 - Phi2) b F_k + Phi2 b F_{k+1},
    Phi0 = e^{A dt},  Phi1 = int_0^dt e^{A(dt - s)} ds,  Phi2 = int_0^dt e^{A(dt - s)} s/dt ds,

(one augmented matrix exponential, Van Loan), solved for x_{k+1} in closed
form (F_{k+1} depends on it through one scalar). The delay is exactly one
tooth period, so the delayed displacement at a node is the displacement at
the same node one period earlier: the steps need not be even. Where the
flutes cut only part of the period (low radial immersion), all steps but one
resolve the cut and one exact step spans the flight out of the cut — this is
what makes 5-10 % immersion cheap and accurate.

The state carried from one period to the next is [x_0 (2 n_modes), the
displacement at the m nodes of the previous period]; the period map is the
Floquet transition (monodromy) matrix, built for every (speed, depth) at once
with numpy. The cut is stable when every multiplier lies in the unit circle;
at the boundary the critical multiplier tells the kind: -1 (real, negative)
a flip (period doubling), a complex pair a (secondary) Hopf, +1 a fold.

The helix angle is taken as zero (two-dimensional, straight flutes), as in
the cited formulations.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg

from thinwall_base.errors import InvalidParameterError

__all__ = ["step_grid", "discrete_matrices", "monodromy", "spectral_radius", "unstable", "sdm_envelope",
           "instability_kind", "SpeedMatrices", "StraightFlutes", "envelope", "grid_unstable", "paired_multiplier",
           "paired_unstable",
           "DEFAULT_STEPS", "GRID_TESTS"]

#: Steps across the cut (or across the tooth period when the flutes always cut). [-]
DEFAULT_STEPS = 30
#: Monodromy matrices built per chunk: bounds memory to ~64 MB whatever the map size. [-]
_CHUNK_BYTES = 64e6
#: Relative imaginary part below which a critical multiplier is real. [-]
_REAL_TOL = 1e-7
#: How the depth grid is classified: certified bounds (eigenvalues only where they cannot tell) or eigenvalues. [-]
GRID_TESTS = ("bounds", "eig")
#: Squarings of the monodromy matrix tried by the bounds before falling back to eigenvalues (k up to 2^12). [-]
_SQUARINGS = 12
#: Relative margin of the bounds, far above the rounding of 12 squarings. [-]
_BOUND_MARGIN = 1e-6


def step_grid(process, steps: int = DEFAULT_STEPS) -> tuple[np.ndarray, np.ndarray]:
    """Angular steps over one tooth period and the mean specific force on each.

    Returns
    -------
    dphi_rad : ndarray (m,)
        Rotation of each step. [rad]
    h_bar : ndarray (m,)
        Exact mean of h(t) over each step. [N/mm^2]
    """
    if not (isinstance(steps, (int, np.integer)) and steps >= 2):
        raise InvalidParameterError(f"steps must be an integer >= 2, got {steps!r}")
    start, exit_ = process.engagement_rad
    tooth = process.tooth_angle_rad
    if process.cuts_all_the_time:
        nodes = start + tooth * np.arange(steps + 1) / steps
    else:
        nodes = np.concatenate([np.linspace(start, exit_, steps + 1), [start + tooth]])
    return np.diff(nodes), process.mean_specific_force(nodes[:-1], nodes[1:])


def discrete_matrices(A, b, dt_s) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Phi0, (Phi1 - Phi2) b and Phi2 b for every step length in ``dt_s`` (any shape).

    Returns arrays of shape dt.shape + (n, n), dt.shape + (n,), dt.shape + (n,).
    """
    dt = np.asarray(dt_s, dtype=float)
    n = A.shape[0]
    M = np.zeros(dt.shape + (n + 2, n + 2))
    M[..., :n, :n] = A * dt[..., None, None]
    M[..., :n, n] = b * dt[..., None]
    M[..., n, n + 1] = 1.0  # the ramp s/dt, in units of dt
    E = scipy.linalg.expm(M)
    phi0, int_b, ramp_b = E[..., :n, :n], E[..., :n, n], E[..., :n, n + 1]
    return phi0, int_b - ramp_b, ramp_b


def _period_matrices(process, dynamics, rpm, steps):
    """Per speed and step: Phi0, p, q, and per step h_bar and a node-type index."""
    dphi, h_bar = step_grid(process, steps)
    return step_matrices(dynamics, rpm, dphi, h_bar)


def step_matrices(dynamics, rpm, dphi_rad, h_bar):
    """The period's step matrices for steps of rotation ``dphi_rad`` (m,) and specific forces ``h_bar``.

    ``h_bar`` is (m,), or (D, m) for a specific force that depends on the depth (the helix,
    ``stability.sdm_helix``); :func:`_monodromy` then pairs row d with the d-th depth.
    """
    A, b, c = dynamics.state_space()
    lengths, kind = np.unique(np.round(dphi_rad, 14), return_inverse=True)
    omega = 2.0 * math.pi * np.asarray(rpm, dtype=float) / 60.0
    dt = lengths[None, :] / omega[:, None]  # (speeds, step types)
    phi0, p, q = discrete_matrices(A, b, dt)
    return phi0, p, q, h_bar, kind, c


def monodromy(process, dynamics, rpm, depth_mm, *, steps: int = DEFAULT_STEPS) -> np.ndarray:
    """Floquet transition matrices on the grid rpm (S,) x depth_mm (D,).

    Returns
    -------
    ndarray (S, D, 2 n_modes + m, 2 n_modes + m)
    """
    rpm = np.atleast_1d(np.asarray(rpm, dtype=float))
    depth = np.atleast_1d(np.asarray(depth_mm, dtype=float))
    mats = _period_matrices(process, dynamics, rpm, steps)
    return _monodromy(mats, np.broadcast_to(depth, (rpm.size, depth.size)))


def _monodromy(mats, depth) -> np.ndarray:
    """Core of :func:`monodromy`: ``mats`` per speed (S), ``depth`` (S, D) the depths at each speed.

    The step matrices depend on the speed only, so each step is one matrix product per speed over
    all its depths and state columns at once.
    """
    phi0, p, q, h_bar, kind, c = mats
    n, m = c.size, h_bar.shape[-1]
    size = n + m
    S, Dn = depth.shape
    beta = -depth[..., None] * h_bar  # (S, D, m): F_k = beta_k * Delta_k
    w0 = min(size, n + 1)
    X = np.zeros((S, n, Dn, w0))
    X[:, np.arange(n), :, np.arange(n)] = 1.0
    first = np.zeros(size)
    first[:n] = c  # c . x_0 as a row of the state
    delta = np.broadcast_to((first - np.eye(size)[n])[:w0], (S, Dn, w0))
    out = np.zeros((S, Dn, size, size))
    cp, cq = p @ c, q @ c  # (S, step types)
    for k in range(m):  # the recursion runs along the steps; each step works on every case at once
        t = kind[k]
        # the delayed displacement of node j enters at step j - 1: columns beyond it are still zero
        w = min(size, n + k + 2)
        if X.shape[-1] < w:
            X = np.concatenate([X, np.zeros(X.shape[:-1] + (w - X.shape[-1],))], axis=-1)
        if delta.shape[-1] < w:
            delta = np.concatenate([delta, np.zeros(delta.shape[:-1] + (w - delta.shape[-1],))], axis=-1)
        out[:, :, n + k, :X.shape[-1]] = np.einsum("i,sidp->sdp", c, X)
        PX = (phi0[:, t] @ X.reshape(S, n, -1)).reshape(X.shape)
        lag = (np.eye(size)[n + k + 1] if k + 1 < m else first)[:w]
        bk = beta[:, :, k, None]  # (S, D, 1)
        d_next = (np.einsum("i,sidp->sdp", c, PX) + bk * cp[:, t, None, None] * delta - lag) \
            / (1.0 - bk * cq[:, t, None, None])
        X = PX + bk[:, None] * (p[:, t, :, None, None] * delta[:, None] + q[:, t, :, None, None] * d_next[:, None])
        delta = d_next
    out[:, :, :n, :X.shape[-1]] = X.transpose(0, 2, 1, 3)
    return out


def _critical(matrices):
    mu = np.linalg.eigvals(matrices)
    idx = np.argmax(np.abs(mu), axis=-1)
    return np.take_along_axis(mu, idx[..., None], axis=-1)[..., 0]


def _certified(matrices) -> np.ndarray:
    """+1 (rho < 1 certain), -1 (rho > 1 certain) or 0 (undecided) for each matrix of a stack.

    With M^k (k = 1, 2, 4, ... by repeated squaring, rescaled so it cannot overflow), the
    spectral radius rho obeys (|tr M^k| / N)^(1/k) <= rho <= ||M^k||_F^(1/k): ||M^k||_F < 1
    proves stability, |tr M^k| > N proves instability. Both are exact statements, so the cases
    they decide are decided as the eigenvalues would; each case leaves the loop once decided,
    and the few left after ``_SQUARINGS`` (rho within ~1e-3 of 1) go to the eigenvalue solver.
    """
    size = matrices.shape[-1]
    flat = matrices.reshape(-1, size, size)
    verdict = np.zeros(flat.shape[0], dtype=np.int8)
    idx = np.arange(flat.shape[0])
    power = flat.copy()
    log_scale = np.zeros(idx.size)  # M^k = exp(log_scale) * power, ||power||_F = 1
    log_n = math.log(size)
    for j in range(_SQUARINGS + 1):
        norm = np.sqrt(np.einsum("kij,kij->k", power, power))
        norm = np.where(norm > 0, norm, 1.0)
        power /= norm[:, None, None]
        log_scale += np.log(norm)
        trace = np.abs(np.einsum("kii->k", power))
        stable = log_scale < -_BOUND_MARGIN
        with np.errstate(divide="ignore"):
            growing = ~stable & (log_scale + np.log(trace) > log_n + _BOUND_MARGIN)
        verdict[idx[stable]] = 1
        verdict[idx[growing]] = -1
        keep = ~(stable | growing)
        idx, power, log_scale = idx[keep], power[keep], log_scale[keep]
        if idx.size == 0:
            break
        if j < _SQUARINGS:
            power = power @ power
            log_scale *= 2.0
    return verdict.reshape(matrices.shape[:-2])


def _grid_unstable(matrices, test: str) -> np.ndarray:
    if test == "eig":
        return np.abs(_critical(matrices)) >= 1.0
    verdict = _certified(matrices)
    out = verdict == -1
    open_ = verdict == 0
    if np.any(open_):
        out[open_] = np.abs(_critical(matrices[open_])) >= 1.0
    return out


def _check_grid(rpm, depth):
    if np.any(~np.isfinite(rpm)) or np.any(rpm <= 0):
        raise InvalidParameterError("spindle speeds must be finite and > 0 rpm")
    if np.any(~np.isfinite(depth)) or np.any(depth < 0):
        raise InvalidParameterError("axial depths must be finite and >= 0 mm")


class SpeedMatrices:
    """Phi0, p, q of fixed steps ``dphi_rad`` for any speeds, each speed's computed once and kept.

    The matrix exponentials are a good part of a pointwise check's cost, and the bisections and the
    island and step checks ask for the same speeds again and again (in varying subsets). scipy's
    expm treats each matrix of a stack alone, so a kept row is the one a fresh call would give.
    """

    def __init__(self, dynamics, dphi_rad):
        self.dynamics, self.dphi_rad = dynamics, np.asarray(dphi_rad, dtype=float)
        self._rows: dict[float, tuple] = {}
        self._kind = self._c = None

    def __call__(self, rpm):
        """(phi0 (S, T, n, n), p (S, T, n), q (S, T, n), kind (m,), c (n,)) for speeds rpm (S,)."""
        rpm = np.atleast_1d(np.asarray(rpm, dtype=float))
        missing = [r for r in dict.fromkeys(rpm.tolist()) if r not in self._rows]
        if missing:
            phi0, p, q, _, self._kind, self._c = step_matrices(self.dynamics, missing, self.dphi_rad, None)
            self._rows.update((r, (phi0[i], p[i], q[i])) for i, r in enumerate(missing))
        rows = [self._rows[r] for r in rpm.tolist()]
        return (np.stack([r[0] for r in rows]), np.stack([r[1] for r in rows]), np.stack([r[2] for r in rows]),
                self._kind, self._c)


class StraightFlutes:
    """The period map of straight flutes with ``steps`` steps across the cut (this module's scheme).

    One of the two period maps (the other: ``stability.sdm_helix.HelixDiscs``) that the grid, the
    bisection (:func:`envelope`) and the island and step checks (``stability.convergence``) share. A
    map gives the step matrices of a grid (:meth:`grid_matrices`, the depths shared by every speed) or
    of paired points (:meth:`paired_matrices`) and itself with other steps (:meth:`with_steps`); the
    speeds' matrices are kept (:class:`SpeedMatrices`).
    """

    def __init__(self, process, dynamics, steps: int = DEFAULT_STEPS):
        self.process, self.dynamics, self.steps = process, dynamics, int(steps)
        dphi, self._h_bar = step_grid(process, steps)  # checks steps
        self._speeds = SpeedMatrices(dynamics, dphi)

    def with_steps(self, steps: int) -> "StraightFlutes":
        return StraightFlutes(self.process, self.dynamics, steps)

    def _matrices(self, rpm):
        phi0, p, q, kind, c = self._speeds(rpm)
        return phi0, p, q, self._h_bar, kind, c

    def grid_matrices(self, rpm, depth):
        """Step matrices for every speed (S,) with the depths (D,) of a grid. [-]"""
        return self._matrices(rpm)

    def paired_matrices(self, rpm, depth):
        """Step matrices for paired (rpm[i], depth[i]). [-]"""
        return self._matrices(rpm)


def _by_chunks(model, rpm, depth, func, dtype):
    """func(monodromy matrices (s, D, N, N)) -> (s, D), over speed chunks that bound the memory."""
    mats = model.grid_matrices(rpm, depth)
    n, m = mats[5].size, mats[3].shape[-1]
    per_chunk = max(1, int(_CHUNK_BYTES // (8 * (n + m) ** 2 * 3 * depth.size)))  # speeds per chunk
    out = np.empty((rpm.size, depth.size), dtype=dtype)
    for start in range(0, rpm.size, per_chunk):
        sl = slice(start, start + per_chunk)
        chunk = tuple(v[sl] for v in mats[:3]) + mats[3:]
        out[sl] = func(_monodromy(chunk, np.broadcast_to(depth, (chunk[0].shape[0], depth.size))))
    return out


def grid_unstable(model, rpm, depth_mm, test: str = "bounds") -> np.ndarray:
    """Whether the cut chatters on the grid rpm (S,) x depth_mm (D,) of a period map. [bool (S, D)]"""
    rpm = np.atleast_1d(np.asarray(rpm, dtype=float))
    depth = np.atleast_1d(np.asarray(depth_mm, dtype=float))
    _check_grid(rpm, depth)
    return _by_chunks(model, rpm, depth, lambda mats: _grid_unstable(mats, test), bool)


def paired_multiplier(model, rpm, depth_mm) -> np.ndarray:
    """Critical Floquet multiplier of a period map for paired (rpm[i], depth_mm[i]). [complex (S,)]"""
    rpm, depth = np.asarray(rpm, dtype=float), np.asarray(depth_mm, dtype=float)
    return _critical(_monodromy(model.paired_matrices(rpm, depth), depth[:, None]))[:, 0]


def paired_unstable(model, rpm, depth_mm) -> np.ndarray:
    """Verdict for paired (rpm[i], depth_mm[i]) by the certified bounds (eigenvalues only where they cannot tell)."""
    rpm, depth = np.asarray(rpm, dtype=float), np.asarray(depth_mm, dtype=float)
    return _grid_unstable(_monodromy(model.paired_matrices(rpm, depth), depth[:, None]), "eig")[:, 0]


def unstable(process, dynamics, rpm, depth_mm, *, steps: int = DEFAULT_STEPS, test: str = "bounds") -> np.ndarray:
    """Whether the cut chatters (max |Floquet multiplier| >= 1) on the grid rpm x depth_mm.

    ``test="bounds"`` decides most cases by certified bounds on the spectral radius from powers of
    the monodromy matrix (see :func:`_certified`) and the rest by eigenvalues; ``"eig"`` uses
    eigenvalues everywhere. Both give the same answer (tested); the bounds are about twice as fast.

    Returns
    -------
    ndarray of bool (S, D)
    """
    if test not in GRID_TESTS:
        raise InvalidParameterError(f"test must be one of {', '.join(GRID_TESTS)}, got {test!r}")
    return grid_unstable(StraightFlutes(process, dynamics, steps), rpm, depth_mm, test)


def spectral_radius(process, dynamics, rpm, depth_mm, *, steps: int = DEFAULT_STEPS,
                    return_multiplier: bool = False):
    """Largest Floquet multiplier modulus on the grid rpm x depth_mm.

    Parameters
    ----------
    process : CuttingProcess
    dynamics : WallDynamics
    rpm : array_like (S,)
        Spindle speeds. [rpm]
    depth_mm : array_like (D,)
        Axial depths. [mm]
    steps : int
        Steps across the cut. [-]
    return_multiplier : bool
        Also return the critical (largest) multiplier, complex. [-]

    Returns
    -------
    ndarray (S, D)
        max |mu|; the cut is stable where it is < 1. [-]
    """
    rpm = np.atleast_1d(np.asarray(rpm, dtype=float))
    depth = np.atleast_1d(np.asarray(depth_mm, dtype=float))
    _check_grid(rpm, depth)
    mu = _by_chunks(StraightFlutes(process, dynamics, steps), rpm, depth, _critical, complex)
    radius = np.abs(mu)
    return (radius, mu) if return_multiplier else radius


def instability_kind(multiplier) -> np.ndarray:
    """'flip' (real, < 0), 'fold' (real, > 0) or 'hopf' (complex) for critical multipliers. [-]"""
    mu = np.asarray(multiplier, dtype=complex)
    real = np.abs(mu.imag) <= _REAL_TOL * np.abs(mu)
    return np.where(real, np.where(mu.real < 0, "flip", "fold"), "hopf")


def sdm_envelope(process, dynamics, rpm, depth_max_mm: float, *, n_depths: int = 200,
                 steps: int = DEFAULT_STEPS, bisections: int = 12, grid_test: str = "bounds") -> dict:
    """Limiting depth at each speed: the lowest unstable depth of a depth grid, refined by bisection.

    Parameters
    ----------
    process : CuttingProcess
    dynamics : WallDynamics
    rpm : array_like (S,)
        Spindle speeds. [rpm]
    depth_max_mm : float
        Top of the depth grid; speeds stable up to it get ``inf``. [mm]
    n_depths : int
        Depths in the grid (0, depth_max]. [-]
    steps : int
        Steps across the cut. [-]
    bisections : int
        Halvings of the bracketing grid cell (all speeds at once). [-]
    grid_test : {"bounds", "eig"}
        How the depth grid is classified (:func:`unstable`; the same answer, bounds faster). [-]

    Returns
    -------
    dict
        ``depth_limit_mm`` (S,), ``kind`` (S,) of str ('flip', 'hopf', 'fold', 'none' if stable
        up to depth_max), ``multiplier`` (S,) complex, ``unstable_map`` (S, n_depths) of bool and ``depth_grid_mm``.
    """
    return envelope(StraightFlutes(process, dynamics, steps), rpm, depth_max_mm, n_depths=n_depths,
                    bisections=bisections, grid_test=grid_test)


def envelope(model, rpm, depth_max_mm: float, *, n_depths: int = 200, bisections: int = 12,
             grid_test: str = "bounds") -> dict:
    """:func:`sdm_envelope` for any period map (:class:`StraightFlutes`, ``stability.sdm_helix.HelixDiscs``)."""
    if not (math.isfinite(depth_max_mm) and depth_max_mm > 0):
        raise InvalidParameterError(f"depth_max_mm must be finite and > 0 mm, got {depth_max_mm!r}")
    if not (isinstance(n_depths, (int, np.integer)) and n_depths >= 1):
        raise InvalidParameterError(f"n_depths must be an integer >= 1, got {n_depths!r}")
    if grid_test not in GRID_TESTS:
        raise InvalidParameterError(f"test must be one of {', '.join(GRID_TESTS)}, got {grid_test!r}")
    rpm = np.atleast_1d(np.asarray(rpm, dtype=float))
    grid = depth_max_mm * np.arange(1, n_depths + 1) / n_depths
    chatter = grid_unstable(model, rpm, grid, test=grid_test)
    found = chatter.any(axis=1)
    first = np.argmax(chatter, axis=1)
    hi = np.where(found, grid[first], depth_max_mm)
    lo = np.where(found & (first > 0), grid[np.maximum(first - 1, 0)], 0.0)
    todo = np.flatnonzero(found)
    mu_hi = np.full(rpm.size, np.nan, dtype=complex)
    for _ in range(bisections):
        if todo.size == 0:
            break
        mid = 0.5 * (lo[todo] + hi[todo])
        bad = np.abs(paired_multiplier(model, rpm[todo], mid)) >= 1.0
        hi[todo] = np.where(bad, mid, hi[todo])
        lo[todo] = np.where(bad, lo[todo], mid)
    if todo.size:
        mu_hi[todo] = paired_multiplier(model, rpm[todo], hi[todo])
    limit = np.where(found, 0.5 * (lo + hi), np.inf)
    kind = np.where(found, instability_kind(np.where(found, mu_hi, 0)), "none")
    return {"depth_limit_mm": limit, "kind": kind, "multiplier": mu_hi, "unstable_map": chatter,
            "depth_grid_mm": grid}
