"""Self-consistent depth of cut of a deflecting wall (thesis Eq 3.9-3.12).

The wall deflects under the net force it carries, which changes the depth the
tool engages, which changes the cutting force::

    d' = d0 + (Fs - Fc(d')) / k + offset

with d0 the nominal depth (radial b0 in peripheral milling, axial a0 in face
milling), Fs the support force pushing the wall toward the tool, Fc the
cutting force pushing it away (the force on the tool along the wall normal,
positive for a tool that pushes the wall onto the support, §3.2.3), k the
static stiffness and ``offset`` a position error of the machining robot
(face milling, §4.3.3). The peripheral EPM (sle_models) and the face-milling
closed loop (controllers) both solve this one equation, so they share this
function.

Because Fc grows with the depth and k > 0, g(d) = d - d0 - offset - (Fs -
Fc(d))/k is increasing, so the root is unique and bracketed by
[0, d0 + offset + Fs/k]. It is found for all samples at once by a bracketed
secant (Illinois) iteration: each iteration is one vectorised call of the
force model, not a loop over samples.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from thinwall_base.errors import InvalidParameterError

__all__ = ["DeflectedDepth", "solve_deflected_depth", "ChangedOnly"]


@dataclass(frozen=True, slots=True)
class DeflectedDepth:
    """Solution of the self-consistent depth.

    Attributes
    ----------
    depth_mm : ndarray
        Effective depth d' (0 where the wall is pushed out of the tool's reach). [mm]
    cutting_force_N : ndarray
        Fc(d'), the cutting force at that depth. [N]
    deflection_mm : ndarray
        (Fs - Fc)/k: wall displacement toward the tool. [mm]
    iterations : int
        Force-model evaluations used. [-]
    converged : bool
        Every sample either met |g(d')| <= tol or had its bracket shrink below
        tol. The second happens where the discretised force jumps across the
        root (a disc entering the cut at full chip load in down milling); the
        jump shows in ``max_residual_mm``, bounded by one disc's force / k.
    max_residual_mm : float
        Largest |g(d')|. [mm]
    """

    depth_mm: np.ndarray
    cutting_force_N: np.ndarray
    deflection_mm: np.ndarray
    iterations: int
    converged: bool
    max_residual_mm: float


def solve_deflected_depth(force_of_depth: Callable[[np.ndarray], np.ndarray], nominal_depth_mm,
                          support_force_N, stiffness_N_per_mm, offset_mm=0.0, *,
                          tol_mm: float = 1e-7, max_iter: int = 80) -> DeflectedDepth:
    """Solve d' = d0 + (Fs - Fc(d'))/k + offset for every sample at once.

    Parameters
    ----------
    force_of_depth : callable
        Vectorised Fc(d): maps an array of depths [mm] to the cutting force
        normal to the wall at each sample [N] (same shape, >= 0 for a cut
        that pushes the wall away, 0 at zero depth).
    nominal_depth_mm, support_force_N, stiffness_N_per_mm, offset_mm : array_like
        d0 [mm], Fs [N], k [N/mm] and the position offset [mm]; broadcast together.
    tol_mm : float
        Convergence tolerance on |g(d)|. [mm]
    max_iter : int
        Maximum number of force evaluations. [-]
    """
    d0, fs, k, off = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in
                                           (nominal_depth_mm, support_force_N, stiffness_N_per_mm,
                                            offset_mm)))
    if np.any(~np.isfinite(k)) or np.any(k <= 0):
        raise InvalidParameterError("stiffness must be finite and > 0 N/mm")
    if not tol_mm > 0 or max_iter < 2:
        raise InvalidParameterError("tol_mm must be > 0 and max_iter >= 2")
    free = d0 + off + fs / k  # depth if the cutting force were zero
    hi = np.clip(free, 0.0, None)
    f_hi = np.asarray(force_of_depth(hi), dtype=float)
    # the force model may add sample axes (e.g. one depth, many angles): follow its shape
    shape = np.broadcast_shapes(free.shape, f_hi.shape)
    free, hi, fs, k = (np.broadcast_to(v, shape).copy() for v in (free, hi, fs, k))
    f_hi = np.broadcast_to(f_hi, shape).copy()
    lo = np.zeros(shape)

    def g(d, force):
        return d - free + force / k

    g_hi = g(hi, f_hi)
    g_lo = g(lo, 0.0)               # Fc(0) = 0 by definition of a depth
    evaluations = 1
    out_of_reach = free <= 0
    depth = np.where(out_of_reach, 0.0, hi)
    force = np.where(out_of_reach, 0.0, f_hi)
    done = out_of_reach | (np.abs(g_hi) <= tol_mm)
    side = np.zeros(free.shape, dtype=int)
    while not np.all(done) and evaluations < max_iter:
        # regula falsi with the Illinois halving of a stale end
        denom = g_hi - g_lo
        trial = np.where(denom > 0, lo - g_lo * (hi - lo) / np.where(denom > 0, denom, 1.0),
                         0.5 * (lo + hi))
        trial = np.where(done, depth, trial)
        f_trial = np.asarray(force_of_depth(trial), dtype=float)
        evaluations += 1
        g_trial = g(trial, f_trial)
        upper = g_trial > 0
        hi = np.where(upper & ~done, trial, hi)
        lo = np.where(~upper & ~done, trial, lo)
        g_lo = np.where(upper & ~done & (side == 1), 0.5 * g_lo, np.where(~upper & ~done, g_trial, g_lo))
        g_hi = np.where(~upper & ~done & (side == -1), 0.5 * g_hi, np.where(upper & ~done, g_trial, g_hi))
        side = np.where(done, side, np.where(upper, 1, -1))
        depth = np.where(done, depth, trial)
        force = np.where(done, force, f_trial)
        done = done | (np.abs(g_trial) <= tol_mm) | ((hi - lo) <= tol_mm)
    residual = np.where(free <= 0, 0.0, np.abs(g(depth, force)))
    max_res = float(np.max(residual)) if residual.size else 0.0
    return DeflectedDepth(depth_mm=depth, cutting_force_N=force, deflection_mm=(fs - force) / k,
                          iterations=evaluations, converged=bool(np.all(done)),
                          max_residual_mm=max_res)


class ChangedOnly:
    """Force of depth that re-evaluates only the samples whose depth changed since the last call.

    The bracketed solve passes the whole (positions x samples) array at every
    iteration, but converged samples keep their depth; skipping them limits
    the force-model work to the samples still iterating (the EPM's disc model; the
    controllers' force table, where it saves a quarter of a pass). Element by element
    the values are those of ``evaluate`` on the whole array.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(phi_rad, depth_mm) -> force_N`` on flat arrays of equal size.
    phi_rad : ndarray
        Rotation angles, broadcastable to the depth arrays. [rad]
    """

    def __init__(self, evaluate, phi_rad):
        self._evaluate = evaluate
        self._phi = phi_rad
        self._depth = None
        self._force = None

    def __call__(self, depth):
        depth = np.asarray(depth, dtype=float)
        shape = np.broadcast_shapes(depth.shape, self._phi.shape)
        depth_full = np.broadcast_to(depth, shape)
        phi_full = np.broadcast_to(self._phi, shape)
        if self._depth is None or self._depth.shape != shape:
            force = self._evaluate(phi_full.reshape(-1), depth_full.reshape(-1)).reshape(shape)
        else:
            force = self._force.copy()
            changed = depth_full != self._depth
            if np.any(changed):
                force[changed] = self._evaluate(phi_full[changed], depth_full[changed])
        self._depth, self._force = depth_full.copy(), force
        return force.copy()
