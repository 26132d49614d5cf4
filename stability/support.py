"""The wall's dynamics from its FE model, with the support robot's head as a spring and damper.

The FE modal model (``stiffness.modal.modal_analysis``) gives mass-normalised
mode shapes everywhere, so the cross receptance between the cutting point and
the support point is known, and the support couples in exactly
(``stability.dynamics``). The contact of the ball-caster head is Hertzian:
its stiffness grows as the cube root of the push, k_s(F) = k_ref (F / F_ref)^(1/3)
(:func:`hertz_contact_stiffness`), (:mod:`stiffness.contact`); the
thesis's tap tests (App. C.5) were made with a rubber roller, a line contact whose stiffness
hardly depends on the push, which is why the thesis saw little difference between 120, 200 and
280 N once the head touched. :func:`anchor_family` gives the (k, c) pairs that reproduce
its one number, the 95 % lower FRF peak.
"""

from __future__ import annotations

import math

import numpy as np

from stability.dynamics import RESIDUAL_WARNING_FRACTION, WallDynamics
from stiffness.contact import REFERENCE_FORCE_N, hertz_contact_stiffness  # one contact law for every package
from thinwall_base.errors import InvalidParameterError

__all__ = ["wall_dynamics_from_fe", "hertz_contact_stiffness", "peak_receptance", "REFERENCE_FORCE_N",
           "ANCHORED_CONTACT_STIFFNESS_N_PER_MM", "ANCHORED_CONTACT_DAMPING_NS_PER_MM", "anchor_family",
           "ANCHOR_POINT_MM", "ANCHOR_DAMPINGS_NS_PER_MM"]

#: The thesis's peripheral head (the rubber roller of App. C.5, calibration_data ``support_heads``):
#: contact stiffness and damping, one pair of the family that gives the 95 % lower FRF peak of App. C.5
#: (:func:`anchor_family`). One amplitude ratio cannot separate k and c, so these are one consistent
#: pair, not measured values. [N/mm], [N s/mm]
ANCHORED_CONTACT_STIFFNESS_N_PER_MM = 1.02e4
ANCHORED_CONTACT_DAMPING_NS_PER_MM = 0.3
#: App. C.5's point 1 (D.2 Table 1: Xw = -10 mm, Yw = -6 mm), where the FRFs were compared. [mm]
ANCHOR_POINT_MM = (-10.0, -6.0)
#: Damping values spanning the family (at c >= ~1 N s/mm the static limit sets k alone). [N s/mm]
ANCHOR_DAMPINGS_NS_PER_MM = (0.0, 0.1, 0.3, 0.5, 1.0, 2.0)


def wall_dynamics_from_fe(stiffness_map, x_mm: float, y_mm: float, *, support_xy_mm=None,
                          support_stiffness_N_per_mm: float = 0.0, support_damping_Ns_per_mm: float = 0.0,
                          n_modes: int = 20, modes=None, rayleigh_mass_per_s: float = 1.0,
                          rayleigh_stiffness_s: float = 2e-5,
                          damping_ratio: float | None = None) -> tuple[WallDynamics, list[str]]:
    """Modes of the FE wall at a cutting point, optionally with the support at ``support_xy_mm``.

    Parameters
    ----------
    stiffness_map : PlateStiffnessMap or BeamStiffnessMap
        FE model with ``fe_matrices``, ``load_vector`` and ``solve``. [-]
    x_mm, y_mm : float
        Cutting point, workpiece frame. [mm]
    support_xy_mm : (float, float) or None
        Support contact point (default: opposite the cutting point, the same point of the mid-plane). [mm]
    support_stiffness_N_per_mm, support_damping_Ns_per_mm : float
        Contact stiffness and damping of the support head (0, 0: unsupported). [N/mm], [N s/mm]
    n_modes : int
        Modes kept. [-]
    modes : stiffness.modal.ModalBasis or None
        Precomputed modes of this model. [-]
    rayleigh_mass_per_s, rayleigh_stiffness_s : float
        Rayleigh damping alpha and beta of the wall (thesis: 1 1/s, 2e-5 s). [1/s], [s]
    damping_ratio : float or None
        One modal damping ratio for every mode instead of Rayleigh damping (a part's material
        ``damping_ratio``). [-]

    Returns
    -------
    (WallDynamics, list of str)
        The dynamics, and warnings (a large static correction left out).
    """
    from stiffness.modal import modal_analysis, rayleigh_damping_ratio

    basis = modes if modes is not None else modal_analysis(stiffness_map, n_modes)
    b_cut = stiffness_map.load_vector(x_mm, y_mm)
    phi_cut = basis.shapes.T @ b_cut
    f = basis.natural_frequency_Hz
    warnings = []
    static = float(b_cut @ stiffness_map.solve(b_cut))
    modal = float(np.sum(phi_cut**2 / (2 * math.pi * f) ** 2))
    if static > 0 and (static - modal) / static > RESIDUAL_WARNING_FRACTION:
        warnings.append(f"the {basis.natural_frequency_Hz.size} modes hold {100 * modal / static:.0f} % of the "
                        f"static compliance at ({x_mm:g}, {y_mm:g}) mm; the rest is left out (keep more modes)")
    if damping_ratio is None:
        zeta = rayleigh_damping_ratio(f, rayleigh_mass_per_s, rayleigh_stiffness_s)
    else:
        if not (math.isfinite(damping_ratio) and 0 <= damping_ratio < 1):
            raise InvalidParameterError(f"damping_ratio must lie in [0, 1), got {damping_ratio!r}")
        zeta = np.full(f.shape, float(damping_ratio))
    dyn = WallDynamics(natural_frequency_Hz=f, damping_ratio=zeta, shape_at_cut=phi_cut)
    if support_stiffness_N_per_mm > 0 or support_damping_Ns_per_mm > 0:
        sx, sy = (x_mm, y_mm) if support_xy_mm is None else support_xy_mm
        dyn = dyn.with_support(support_stiffness_N_per_mm, support_damping_Ns_per_mm,
                               basis.shapes.T @ stiffness_map.load_vector(sx, sy))
    return dyn, warnings


def peak_receptance(dynamics, fmax_Hz: float, n: int = 20001) -> tuple[float, float]:
    """Largest |H| of the direct receptance on [0, fmax] and its frequency. [mm/N], [Hz]"""
    f = np.linspace(0.0, fmax_Hz, n)
    h = np.abs(dynamics.receptance_mm_per_N(f))
    i = int(np.argmax(h))
    return float(h[i]), float(f[i])


def anchor_family(dynamics, *, reduction: float = 0.95, dampings_Ns_per_mm=ANCHOR_DAMPINGS_NS_PER_MM,
                  fmax_Hz: float = 6000.0, n: int = 6001) -> list[dict]:
    """Contact (k, c) pairs whose coupling lowers the peak |H| of ``dynamics`` by ``reduction``.

    For each damping c, the stiffness k solving 1 - peak|H_sup| / peak|H| = reduction (brentq on
    [1, 1e7] N/mm; the reduction grows with k). Under heavy damping the supported peak sits at 0 Hz
    and k is set by the static compliance alone, so k stops falling with c.

    Returns
    -------
    list of dict
        ``damping_Ns_per_mm``, ``stiffness_N_per_mm`` (nan where no k reaches the reduction),
        ``peak_Hz`` (frequency of the supported peak). [N s/mm], [N/mm], [Hz]
    """
    from scipy.optimize import brentq

    if not 0.0 < reduction < 1.0:
        raise InvalidParameterError(f"reduction must lie in (0, 1), got {reduction!r}")
    bare, _ = peak_receptance(dynamics, fmax_Hz, n)

    def gap(k, c):
        return 1.0 - peak_receptance(dynamics.with_support(k, c), fmax_Hz, n)[0] / bare - reduction

    out = []
    for c in dampings_Ns_per_mm:
        try:
            k = brentq(gap, 1.0, 1e7, args=(float(c),), xtol=1.0, rtol=1e-4)
        except ValueError:
            k = math.nan
        peak_f = peak_receptance(dynamics.with_support(k, c), fmax_Hz, n)[1] if math.isfinite(k) else math.nan
        out.append({"damping_Ns_per_mm": float(c), "stiffness_N_per_mm": float(k), "peak_Hz": float(peak_f)})
    return out
