"""Hybrid model of paper D.2 §2.3 (thesis Eq 5.7-5.8).

The support force is static and acts through the measured static stiffness;
the cutting force is periodic and acts through the wall's FRF::

    SLE(x) = delta_C(x, t_m) - Fs / k(x)        (D.2 Eq 10-11, thesis Eq 5.7-5.8)

with delta_C the steady response to the nominal-depth cutting force read at
the generation instant (D.2 Eq 7-9 with F_w replaced by F_y,
:func:`sle_models.frequency.dynamic_cutting_deflection`).

D.2 writes Eq 11 as delta_S + delta_C and the thesis Eq 5.7 as delta_S -
delta_C; both mean "support deflection toward the tool against cutting
deflection away from it". With SLE > 0 an undercut, the support term is
subtracted, as here.

If the FRF's static limit equals 1/k(x) this model equals the frequency-domain
model exactly (the support force enters only the zero-frequency term).
"""

from __future__ import annotations

import numpy as np

from sle_models._common import prepare_inputs
from sle_models._registry import register_sle_model
from sle_models.frequency import dynamic_cutting_deflection
from sle_models.frfs import frf_modes
from sle_models.prediction import SLECase, SLEPrediction

__all__ = ["hybrid"]


@register_sle_model("hybrid", requires=("stiffness", "frf"))
def hybrid(case: SLECase, support_force_N=0.0, *, n_discs: int | None = None,
           steps_per_tooth: int = 360, support=None) -> SLEPrediction:
    """Hybrid model: dynamic cutting deflection at t_m minus the static push Fs/k (D.2 Eq 10-11).

    The FRF (``case.frf``) carries the cutting force, the measured static
    stiffness (``case.stiffness``) the support force.

    Parameters
    ----------
    case : SLECase
        Tool, cut (peripheral down milling), coefficients, positions, line and the inputs the model requires.
    support_force_N : float or array_like
        Support force, constant or one value per position (>= 0). [N]
    n_discs : int, optional
        Axial discs (default 0.1 mm thick). [-]
    steps_per_tooth : int
        Samples per tooth period of the force history. [-]
    support : stiffness.contact.SupportCoupling or None
        The support head: the cutting force's harmonics through the coupled FRF (as in
        :func:`sle_models.frequency.frequency`); the support force stays Fs / k(x). [-]

    Returns
    -------
    SLEPrediction
    """
    fs = prepare_inputs("hybrid", case, support_force_N)
    frfs, cutting, force, peak, H, freqs = dynamic_cutting_deflection(case, n_discs=n_discs,
                                                                      steps_per_tooth=steps_per_tooth, support=support)
    k = case.stiffness.stiffness_N_per_mm(case.x_mm, case.y_mm)
    return SLEPrediction.from_deflections(
        case, "hybrid", fs, cutting_deflection_mm=cutting, support_deflection_mm=fs / k, cutting_force_N=force,
        peak_cutting_force_N=np.full(case.x_mm.size, peak), stiffness_N_per_mm=k,
        generating_force=("cutting force: periodic history through the FRF read at the generation instant "
                          "(D.2 Eq 7-9); support force: static, through k(x) (D.2 Eq 10)"),
        info={"frf_modes": frf_modes(frfs), "frf_static_stiffness_N_per_mm": (1.0 / np.real(H[:, 0])).tolist(),
              "harmonics_Hz_max": float(freqs[-1]),
              "support_coupling": None if support is None else support.as_dict(), "stiffness_map": case.stiffness.describe()})
