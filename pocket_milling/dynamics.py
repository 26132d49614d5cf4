"""Modes of the pocket part with and without the pad, and the chatter stability of the Table 5.1 roughing cut.

Modes: shift-invert Lanczos (scipy ``eigsh``) on the solid's K and consistent
M, K factorised once (the pad's bed by the Woodbury identity, as for the
static answers). At a point the mass-normalised shape is the patch-averaged
normal displacement f_p^T phi_r. The pad adds its damping per unit area c_a
as modal damping, zeta_r += phi_r^T C_bed phi_r / (2 omega_r) (C_bed is the
bed matrix of c_a), on top of the structure's own ``damping_ratio``.

Stability: :func:`stability.lobes.stability_lobes` (zero-order approximation)
for the wall-normal direction of the side wall being roughed: 3 flutes,
radial immersion 2/16, down milling, Ktc/Krc of the coefficient set. The
roughing cut's axial depth 29.5 mm is compared with the limit at 4000 rpm.
Feed does not enter linear stability: "aggressive" (0.30 against 0.15 mm/tooth)
doubles the chip-thickness force and its static error, not the limiting depth.
The floor's chatter (along the tool axis, through the corner radius) is
outside the lateral model of the stability package and is not computed.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.sparse.linalg

from structure.hex_grid import mass_matrix, patch_vector, spring_bed_matrix
from pocket_milling.model import Pad, PocketSolver

__all__ = ["part_modes", "point_dynamics", "roughing_wall_stability"]


def part_modes(solver: PocketSolver, density_t_per_mm3: float, n_modes: int = 12, *, pad_pocket=None,
               pad: Pad | None = None):
    """Natural frequencies [Hz] and mass-normalised modes (free DOFs) of the part, with the pad's bed if given."""
    fac = solver._unsupported()
    free = fac.free
    M = mass_matrix(solver.solid, density_t_per_mm3)[free][:, free].tocsc()
    beds = []
    if pad_pocket is not None and pad is not None and pad.stiffness_N_per_mm3 > 0:
        beds.append(solver.bed_matrix(solver.pad_patch(pad_pocket, pad), pad))
    n = solver.solid.n_dofs
    update = solver.bed_update(beds)        # the bed's m solves once, not per Lanczos step

    def inverse(x):
        full = np.zeros((n,) + np.shape(x)[1:])
        full[free] = x
        return solver.solve(full, update=update)

    op = scipy.sparse.linalg.LinearOperator((free.size, free.size), matvec=inverse, matmat=inverse, dtype=float)
    K = solver.solid.K[free][:, free]
    if beds:
        K = K + beds[0][free][:, free]
    values, vectors = scipy.sparse.linalg.eigsh(K, k=n_modes, M=M, sigma=0.0, OPinv=op, which="LM")
    order = np.argsort(values)
    values, vectors = values[order], vectors[:, order]
    # eigsh normalises to M; keep it explicit
    vectors = vectors / np.sqrt(np.einsum("ij,ij->j", vectors, M @ vectors))
    return np.sqrt(np.clip(values, 0, None)) / (2 * math.pi), vectors


def point_dynamics(solver: PocketSolver, patch, frequencies_Hz, vectors, *, damping_ratio: float,
                   pad_pocket=None, pad: Pad | None = None):
    """``stability.dynamics.WallDynamics`` of one patch from the part's modes (pad damping added if given)."""
    from stability.dynamics import WallDynamics

    free = solver._unsupported().free
    f = patch_vector(solver.solid, patch)[free]
    shape = f @ vectors
    zeta = np.full(frequencies_Hz.shape, float(damping_ratio))
    if pad_pocket is not None and pad is not None and pad.damping_N_s_per_mm3 > 0:
        C = spring_bed_matrix(solver.solid, solver.pad_patch(pad_pocket, pad), pad.damping_N_s_per_mm3)[free][:, free]
        zeta = zeta + np.einsum("ij,ij->j", vectors, C @ vectors) / (2 * 2 * math.pi * frequencies_Hz)
    return WallDynamics(natural_frequency_Hz=frequencies_Hz, damping_ratio=zeta, shape_at_cut=shape)


def roughing_wall_stability(dynamics, coefficients, *, rpm=4000.0, radial_mm=2.0, diameter_mm=16.0, flutes=3):
    """Limiting axial depth of the roughing cut on a wall at ``rpm`` (zero-order approximation). [mm]"""
    from stability.lobes import stability_lobes
    from stability.process import CuttingProcess

    process = CuttingProcess(flutes=flutes, ktc_N_per_mm2=coefficients.ktc, krc_N_per_mm2=coefficients.krc,
                             radial_immersion=radial_mm / diameter_mm, milling="down", helix_deg=30.0)
    lobes = stability_lobes(process, dynamics, np.atleast_1d(float(rpm)), method="zoa")
    return float(lobes.depth_limit_mm[0]), lobes.warnings
