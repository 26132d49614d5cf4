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
from sle_models.prediction import MEASUREMENT_HEIGHT_MM, SLECase, SLEPrediction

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
def static(*, tool, cut, coefficients, x_mm, stiffness, support_force_N=0.0,
           y_mm=MEASUREMENT_HEIGHT_MM, wall=None, generating_force: str = "generation",
           n_discs: int | None = None, steps_per_tooth: int = 360) -> SLEPrediction:
    """Static deflection model: SLE = (Fc - Fs)/k (D.2 Eq 5).

    Parameters
    ----------
    tool, cut, coefficients : Tool, Cut, CuttingCoefficients
        Cutter, peripheral down-milling conditions, edge-force coefficients.
    x_mm : array_like
        Positions along the wall, workpiece frame. [mm]
    stiffness : StiffnessMap
        Static stiffness k(x, y) of the wall. [N/mm]
    support_force_N : float or array_like
        Support force, constant or one value per position (>= 0). [N]
    y_mm : float
        Height of the evaluated line, inside the cut Yw in [-a, 0]. [mm]
    wall : Wall, optional
        The wall (default: the stiffness map's). [-]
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
    OutOfDomainError
        Positions outside the wall or ``y_mm`` outside the cut.
    InvalidParameterError
        Up milling, a negative support force, an unknown ``generating_force``.
    """
    case, fs = prepare_inputs("static", tool=tool, cut=cut, coefficients=coefficients, x_mm=x_mm, y_mm=y_mm,
                              wall=wall, support_force_N=support_force_N, stiffness=stiffness)
    check_generating_force(generating_force)
    n_discs = resolve_discs(cut, n_discs)
    k = stiffness.stiffness_N_per_mm(case.x_mm, case.y_mm)
    at_generation, peak = nominal_forces(case, n_discs=n_discs, steps_per_tooth=check_steps(steps_per_tooth))
    # Several flutes generate the same point in turn; the deepest cut (least
    # force, so least deflection) is the surface left. Equal flutes: all alike.
    force = float(np.min(at_generation)) if generating_force == "generation" else peak
    cutting = force / k
    support = fs / k
    return SLEPrediction(
        model="static", x_mm=case.x_mm, y_mm=case.y_mm, support_force_N=fs, sle_mm=cutting - support,
        cutting_force_N=np.full(case.x_mm.size, force), peak_cutting_force_N=np.full(case.x_mm.size, peak),
        stiffness_N_per_mm=k, cutting_deflection_mm=cutting, support_deflection_mm=support,
        effective_depth_mm=np.full(case.x_mm.size, cut.radial_depth_mm),
        generating_force=f"{generating_force}: {GENERATING_FORCES[generating_force]}",
        info={"n_discs": n_discs, "steps_per_tooth": int(steps_per_tooth),
              "generation_height_mm": generation_height_mm(cut, case.y_mm),
              "force_at_generation_N": at_generation.tolist(), "stiffness_map": stiffness.describe()})
