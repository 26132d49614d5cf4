"""Static deflection model of paper D.2 §2.1 (thesis Eq 5.3).

The wall is a spring of static stiffness k(x) loaded by the cutting force at
the instant the flute generates the point and by the support force::

    SLE(x) = (Fc - Fs(x)) / k(x)                 (D.2 Eq 5, thesis Eq 5.3)

Generating force (explicit, ``generating_force``):

- ``"generation"`` (default, D.2): Fc = F_y[phi(t_m)], the normal force on
  the tool when flute j is at the exit angle at the height of the point
  (D.2 Eq 3-5). For Table 3.4 at Yw = -6 mm this is about 77 N with c =
  0.107 mm and 72 N with D.2's c = 0.1 mm (D.2: "70 N").
- ``"peak"``: the largest normal force over a tooth period at the nominal
  depth (what the thesis's Simulink model plots, see ``epm``).

D.2 writes "the positive result of delta_m means over cut" beside Eq 5; the
thesis (and this toolkit) call SLE > 0 an undercut, and (Fc - Fs)/k > 0 is the
wall pushed away from the tool, i.e. an undercut. We follow the thesis.

References
----------
C. Sun, P. L. F. Kengne, A. Barrios, S. Mata, E. Ozturk, "Form error
prediction in robotic assisted milling", Procedia CIRP 82 (2019) 491-496
(thesis App. D.2), §2.1, Eq 1-5.
"""

from __future__ import annotations

import numpy as np

from sle_models._common import (GENERATING_FORCES, check_generating_force, check_steps, generation_height_mm,
                                nominal_force_samples, prepare_inputs, resolve_discs)
from sle_models._registry import register_sle_model
from sle_models.prediction import SLECase, SLEPrediction

__all__ = ["static", "nominal_forces"]


def nominal_forces(case: SLECase, *, n_discs: int, steps_per_tooth: int):
    """Normal cutting force at the nominal depth: at the generation instants and its peak.

    Returns
    -------
    generation_N : ndarray, shape (flutes,)
        Normal force on the tool when each flute generates the point. [N]
    peak_N : float
        Largest normal force over one force period (generation instants included). [N]
    """
    forces = nominal_force_samples(case, n_discs=n_discs, steps_per_tooth=steps_per_tooth)
    return forces.at_generation_N, float(max(forces.at_generation_N.max(), forces.over_period_N.max()))


@register_sle_model("static", requires=("stiffness",))
def static(case: SLECase, support_force_N=0.0, *, generating_force: str = "generation",
           n_discs: int | None = None, steps_per_tooth: int = 360) -> SLEPrediction:
    """Static deflection model: SLE = (Fc - Fs)/k (D.2 Eq 5).

    Parameters
    ----------
    case : SLECase
        Tool, cut (peripheral down milling), coefficients, positions, line and the inputs the model requires.
    support_force_N : float or array_like
        Support force, constant or one value per position (>= 0). [N]
    generating_force : {"generation", "peak"}
        Force that generates the surface (module docstring). [-]
    n_discs : int, optional
        Axial discs of the force model (default 0.1 mm thick). [-]
    steps_per_tooth : int
        Angular samples per tooth period for the peak. [-]

    Returns
    -------
    SLEPrediction
        With ``cutting_force_N`` the generating force and
        ``support_deflection_mm`` = Fs/k (the robot's push).

    Raises
    ------
    InvalidParameterError
        Up milling, a negative support force, an unknown ``generating_force``.
    """
    fs = prepare_inputs("static", case, support_force_N)
    check_generating_force(generating_force)
    n_discs = resolve_discs(case, n_discs)
    stiffness = case.stiffness
    k = stiffness.stiffness_N_per_mm(case.x_mm, case.y_mm)
    at_generation, peak = nominal_forces(case, n_discs=n_discs, steps_per_tooth=check_steps(steps_per_tooth))
    # Several flutes generate the same point in turn; the deepest cut (least
    # force, so least deflection) is the surface left. Equal flutes: all alike.
    force = float(np.min(at_generation)) if generating_force == "generation" else peak
    return SLEPrediction.from_deflections(
        case, "static", fs, cutting_deflection_mm=force / k, support_deflection_mm=fs / k,
        cutting_force_N=np.full(case.x_mm.size, force), peak_cutting_force_N=np.full(case.x_mm.size, peak),
        stiffness_N_per_mm=k, generating_force=f"{generating_force}: {GENERATING_FORCES[generating_force]}",
        info={"n_discs": n_discs, "steps_per_tooth": int(steps_per_tooth),
              "generation_height_mm": generation_height_mm(case.cut, case.y_mm),
              "force_at_generation_N": at_generation.tolist(), "stiffness_map": stiffness.describe()})
