"""The pad's stiffness and damping per unit area from tap tests with and without support.

Two steps, each reusing what exists:

1. :func:`stiffness.contact_fit.fit_contact` fits the supported tap test(s) at a floor point,
   H_s = H / (1 + (k_s + i 2 pi f c_s) H), with H the unsupported receptance at that point (the
   part's modes, :func:`pocket_milling.dynamics.point_dynamics`, or a measured one): k_s, c_s are
   the pad's *point-equivalent* stiffness and damping there. [N/mm], [N s/mm]
2. The spring bed that gives the same point-equivalent static stiffness on the solid,
   1 / G_s(k_a) - 1 / G_0 = k_s (G the patch compliance at the tapped point; it grows
   monotonically with k_a, so a bracketed root), is the pad's k_a [N/mm^3]. The bed's damping
   matrix has the bed stiffness matrix's shape (both are the same ∫ N_i N_j dA), so
   c_a = k_a c_s / k_s.

What this does not identify: the pad's size (taken from the part), a pressure-dependent rubber
(one push per fit; the ``hertz`` law of contact_fit needs several pushes) and anything the
truncated modes leave out of H (the fit's misfit says how much). Tap at a point over the pad
(D.1 Fig 9: pocket 1, point 5): elsewhere the pad acts at a distance and k_s is smaller.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import brentq

from pocket_milling.model import Pad, PocketSolver
from stiffness.contact_fit import ContactFit, SupportedTap, fit_contact
from thinwall_base.errors import InvalidParameterError

__all__ = ["PadFit", "fit_pad", "bed_for_point_stiffness"]


@dataclass(frozen=True, slots=True)
class PadFit:
    """Identified pad: the per-area values, the point-equivalent contact fit behind them."""

    pad: Pad                      #: the part's pad with k_a and c_a replaced. [-]
    contact: ContactFit           #: the point-equivalent k_s, c_s at the tapped point and their intervals. [-]
    point_stiffness_N_per_mm: float    #: k_s. [N/mm]
    stiffness_interval_N_per_mm3: tuple   #: k_a at the ends of k_s's 95 % interval. [N/mm^3]


def bed_for_point_stiffness(solver: PocketSolver, patch, pocket: int, pad: Pad, k_point_N_per_mm: float) -> float:
    """k_a [N/mm^3] whose bed adds ``k_point`` to the static stiffness at ``patch`` (step 2 of the module doc).

    The bed is k_a B1 (B1 the bed of 1 N/mm^3), so the Woodbury terms K^-1 E of one bed serve every
    k_a: each trial of the root find is an m x m dense solve, not m sparse ones.
    """
    from structure.hex_grid import patch_vector

    fac = solver._unsupported()
    f = patch_vector(solver.solid, patch)
    u0 = solver.solve(f[:, None])[:, 0]
    g0 = float(f[fac.free] @ u0)
    dofs, X, _, B1 = solver.bed_update([solver.bed_matrix(solver.pad_patch(pocket, pad),
                                                          replace(pad, stiffness_N_per_mm3=1.0))])
    fX, Xd, u0d = f[fac.free] @ X, X[dofs], u0[dofs]

    def added(log_ka):
        ka = math.exp(log_ka)
        gs = g0 - fX @ np.linalg.solve(np.eye(dofs.size) + ka * B1 @ Xd, ka * B1 @ u0d)
        return math.log((1 / gs - 1 / g0) / k_point_N_per_mm)

    lo, hi = math.log(1e-6), math.log(1e4)
    if added(hi) < 0:
        raise InvalidParameterError(f"a point stiffness of {k_point_N_per_mm:g} N/mm is more than any pad of "
                                    f"{pad.size_mm:g} mm adds at this point (tap over the pad)")
    if added(lo) > 0:
        return 0.0
    return float(math.exp(brentq(added, lo, hi, xtol=1e-6)))


def fit_pad(solver: PocketSolver, patch, pocket: int, pad: Pad, unsupported_receptance, taps) -> PadFit:
    """Identify the pad from supported tap test(s) ``taps`` (SupportedTap) at ``patch`` of ``pocket``."""
    taps = list(taps)
    contact = fit_contact(unsupported_receptance, taps, law="linear",
                          initial_stiffness_N_per_mm=1e3, initial_damping_Ns_per_mm=0.03)
    k_s, c_s = contact.stiffness_N_per_mm, contact.damping_Ns_per_mm
    k_a = bed_for_point_stiffness(solver, patch, pocket, pad, k_s)
    lo, hi = contact.intervals.get("stiffness_N_per_mm", (k_s, k_s))
    interval = tuple(bed_for_point_stiffness(solver, patch, pocket, pad, v) for v in (lo, hi))
    fitted = replace(pad, stiffness_N_per_mm3=k_a, damping_N_s_per_mm3=k_a * c_s / k_s if k_s > 0 else 0.0)
    return PadFit(pad=fitted, contact=contact, point_stiffness_N_per_mm=k_s, stiffness_interval_N_per_mm3=interval)


def synthetic_supported_tap(solver: PocketSolver, patch, pocket: int, pad: Pad, freq_Hz, *, density_t_per_mm3: float,
                            damping_ratio: float, n_modes: int = 12, noise: float = 0.0, seed: int = 0):
    """(unsupported receptance callable, SupportedTap) of the model itself: for round trips and the README."""
    from pocket_milling.dynamics import part_modes, point_dynamics

    f0, v0 = part_modes(solver, density_t_per_mm3, n_modes)
    f1, v1 = part_modes(solver, density_t_per_mm3, n_modes, pad_pocket=pocket, pad=pad)
    bare = point_dynamics(solver, patch, f0, v0, damping_ratio=damping_ratio)
    held = point_dynamics(solver, patch, f1, v1, damping_ratio=damping_ratio, pad_pocket=pocket, pad=pad)
    freq = np.asarray(freq_Hz, dtype=float)
    h = np.asarray(held.receptance_mm_per_N(freq)).reshape(-1)
    if noise > 0:
        rng = np.random.default_rng(seed)
        h = h * (1 + noise * (rng.standard_normal(h.size) + 1j * rng.standard_normal(h.size)))
    tap = SupportedTap(force_N=pad.force_N, freq_Hz=freq, receptance_mm_per_N=h, source="SYNTHETIC (model)")
    return (lambda f: np.asarray(bare.receptance_mm_per_N(f)).reshape(-1)), tap
