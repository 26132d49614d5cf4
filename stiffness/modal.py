"""Modal analysis of the beam and plate models and point receptance FRFs.

The undamped eigenproblem K phi = omega^2 M phi is solved with a sparse
shift-invert Lanczos iteration (``scipy.sparse.linalg.eigsh``, sigma = 0,
using the model's own factorization of K), modes mass-normalised. The point
receptance for a unit force and the deflection at the same point (load
vector b) is

    H(f) = sum_r (phi_r . b)^2 / (omega_r^2 - omega^2 + 2 i zeta_r omega_r omega) + R

written as a :class:`stiffness.frf.ModalFRF` with modal compliance
A_r = (phi_r . b)^2 / omega_r^2 and the static correction R = b^T K^-1 b -
sum A_r (the modes left out, taken as stiffness only), so that H(0) equals
the model's static compliance exactly.

Damping: Rayleigh C = alpha M + beta K (thesis: alpha = 1 1/s, beta = 2e-5 s)
gives zeta_r = alpha / (2 omega_r) + beta omega_r / 2 for every mode
(classical damping, so the modal sum is exact), or a constant modal ratio.
By default the wall's material decides (``Wall.fe_damping``,
``Wall.damping_ratio``): the thesis wall keeps Rayleigh (its outputs are
unchanged), a part file for a new wall sets "modal" with its material's
ratio (2 % by default). Rayleigh's beta = 2e-5 s was fitted to the beam; on
the plate's modes (1-8 kHz) it gives 5-20 %, not physical for aluminium.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.sparse.linalg

from stiffness.frf import ModalFRF
from thinwall_base.errors import InvalidParameterError

__all__ = ["ModalBasis", "modal_analysis", "point_frf", "rayleigh_damping_ratio", "DAMPING_MODELS"]

DAMPING_MODELS = ("rayleigh", "modal")
#: Below this many free DOFs the dense generalized eigensolver is used. [-]
_DENSE_LIMIT = 400


@dataclass(frozen=True, slots=True, kw_only=True)
class ModalBasis:
    """Natural frequencies [Hz] and mass-normalised mode shapes (free DOFs x modes)."""

    natural_frequency_Hz: np.ndarray
    shapes: np.ndarray


def rayleigh_damping_ratio(natural_frequency_Hz, rayleigh_mass_per_s: float, rayleigh_stiffness_s: float):
    """zeta_r = alpha/(2 omega_r) + beta omega_r/2 for C = alpha M + beta K. [-]"""
    omega = 2.0 * math.pi * np.asarray(natural_frequency_Hz, dtype=float)
    return rayleigh_mass_per_s / (2.0 * omega) + rayleigh_stiffness_s * omega / 2.0


def modal_analysis(stiffness_map, n_modes: int = 10) -> ModalBasis:
    """Lowest ``n_modes`` modes of a beam or plate map (anything with ``fe_matrices`` and ``solve``).

    Parameters
    ----------
    stiffness_map : BeamStiffnessMap or PlateStiffnessMap
        The FE model. [-]
    n_modes : int
        Number of modes (capped at the number of free DOFs). [-]

    Returns
    -------
    ModalBasis
    """
    if not hasattr(stiffness_map, "fe_matrices"):
        raise InvalidParameterError(
            f"modal analysis needs an FE model (beam, plate, calibrated), got {getattr(stiffness_map, 'name', stiffness_map)!r}")
    if not (isinstance(n_modes, (int, np.integer)) and n_modes >= 1):
        raise InvalidParameterError(f"n_modes must be an integer >= 1, got {n_modes!r}")
    if hasattr(stiffness_map, "modal_basis"):   # the solid: modes from its disk cache
        return stiffness_map.modal_basis(int(n_modes))
    K, M = stiffness_map.fe_matrices()
    n = K.shape[0]
    k = int(min(n_modes, n))
    if n <= _DENSE_LIMIT or k >= n - 1:
        w2, phi = scipy.linalg.eigh(K.toarray(), M.toarray(), subset_by_index=(0, k - 1))
    else:
        op = scipy.sparse.linalg.LinearOperator(K.shape, matvec=stiffness_map.solve, dtype=float)
        # a fixed start vector: ARPACK's default is random, which makes the modes (and every FRF
        # and SLE built on them) differ between runs in the last digits
        v0 = np.random.default_rng(0).uniform(0.5, 1.5, n)
        w2, phi = scipy.sparse.linalg.eigsh(K, k=k, M=M, sigma=0.0, which="LM", OPinv=op, v0=v0)
        order = np.argsort(w2)
        w2, phi = w2[order], phi[:, order]
    if np.any(w2 <= 0):
        raise InvalidParameterError("the FE model has a rigid-body or unstable mode; check its supports")
    phi = phi / np.sqrt(np.einsum("ir,ir->r", phi, M @ phi))
    f = np.sqrt(w2) / (2.0 * math.pi)
    f.flags.writeable = False
    phi.flags.writeable = False
    return ModalBasis(natural_frequency_Hz=f, shapes=phi)


def point_frf(stiffness_map, x_mm: float, y_mm: float, *, n_modes: int = 20, damping: str | None = None,
              damping_ratio: float | None = None, rayleigh_mass_per_s: float | None = None,
              rayleigh_stiffness_s: float | None = None, modes: ModalBasis | None = None) -> ModalFRF:
    """Direct receptance FRF at a point of the wall, normal to it.

    Parameters
    ----------
    stiffness_map : BeamStiffnessMap or PlateStiffnessMap
        The FE model. [-]
    x_mm, y_mm : float
        The point, workpiece frame. [mm]
    n_modes : int
        Modes kept; the rest enter the static correction. [-]
    damping : {"rayleigh", "modal"} or None
        Rayleigh damping (zeta from alpha, beta) or one modal damping ratio for all modes;
        None = the wall's ``fe_damping`` ("rayleigh" for the thesis wall). [-]
    damping_ratio : float or None
        Modal damping ratio for ``damping="modal"``; None = the wall's ``damping_ratio``
        (default 0.02). [-]
    rayleigh_mass_per_s, rayleigh_stiffness_s : float or None
        Rayleigh alpha [1/s] and beta [s]; None = the beam model's values, or the thesis's
        1 and 2e-5 for other models. [1/s], [s]
    modes : ModalBasis or None
        Precomputed modes of this model (reuse across points). [-]

    Returns
    -------
    ModalFRF
        With ``static_compliance_mm_per_N`` equal to the model's static compliance. [mm/N]
    """
    wall = getattr(stiffness_map, "wall", None)
    if damping is None:
        damping = getattr(wall, "fe_damping", "rayleigh")
    if damping_ratio is None:
        damping_ratio = getattr(wall, "damping_ratio", 0.02)
    if damping not in DAMPING_MODELS:
        raise InvalidParameterError(f"damping must be one of {', '.join(DAMPING_MODELS)}, got {damping!r}")
    if damping == "modal" and not (math.isfinite(damping_ratio) and damping_ratio >= 0):
        raise InvalidParameterError(f"damping_ratio must be >= 0, got {damping_ratio!r}")
    basis = modes if modes is not None else modal_analysis(stiffness_map, n_modes)
    b = stiffness_map.load_vector(x_mm, y_mm)
    # the solid reads the displacement at the patch centre (r), not as the load's work-conjugate (b)
    r = stiffness_map.readout_vector(x_mm, y_mm) if hasattr(stiffness_map, "readout_vector") else b
    static = float(r @ stiffness_map.solve(b))
    omega2 = (2.0 * math.pi * basis.natural_frequency_Hz) ** 2
    modal_compliance = (basis.shapes.T @ b) * (basis.shapes.T @ r) / omega2
    residual = static - float(modal_compliance.sum())
    if residual < -1e-9 * static:
        raise InvalidParameterError("modal compliances exceed the static compliance; the modes are inconsistent")
    residual = max(residual, 0.0)
    if damping == "rayleigh":
        model = getattr(stiffness_map, "model", None)
        alpha = rayleigh_mass_per_s if rayleigh_mass_per_s is not None else getattr(model, "rayleigh_mass_per_s", 1.0)
        beta = rayleigh_stiffness_s if rayleigh_stiffness_s is not None else getattr(model, "rayleigh_stiffness_s", 2e-5)
        zeta = rayleigh_damping_ratio(basis.natural_frequency_Hz, alpha, beta)
    else:
        zeta = np.full(basis.natural_frequency_Hz.shape, float(damping_ratio))
    return ModalFRF(natural_frequency_Hz=basis.natural_frequency_Hz, damping_ratio=zeta,
                    modal_compliance_mm_per_N=modal_compliance, residual_mm_per_N=residual,
                    x_mm=float(x_mm), y_mm=float(y_mm))
