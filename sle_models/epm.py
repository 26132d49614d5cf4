"""Early proposed model (EPM) of the thesis: static deflection with a self-consistent depth of cut.

Thesis §3.3, Eq 3.9, 3.10, 3.13 and Fig 3.13/3.14: the wall, a spring of
static stiffness k(x), deflects under the net force, which changes the
radial depth of cut, which changes the force. At every sample of the
rotation

    b'(phi) = b0 + (Fs - Fc(phi, b'(phi))) / k(x)          (Eq 3.9, 3.10)
    SLE(phi) = (Fc(phi, b'(phi)) - Fs) / k(x) = b0 - b'    (Eq 3.13)

with Fc the normal force on the tool (tool Y). The coupling is static (no
memory), so each rotation sample is an independent scalar root, solved for
all positions and samples at once by :func:`sle_models.coupling.solve_deflected_depth`
(a vectorised bracketed secant); the prediction reports its convergence.

Generating force (``generating_force``):

- ``"peak"`` (default, the thesis): the thesis's Simulink model (App. B.3,
  Fig 3.14) computes SLE(t) = (Fc(t) - Fs)/k at every time sample; along the
  wall that is a band from (0 - Fs)/k (no flute in the cut) up to the peak.
  The numbers the thesis reads off it - 447 N maximum force (Fig 4.2), SLE
  0.098 mm at X = -125 and 0.231 mm at X = 0 (Fig 4.3), 460 N at 280 N
  support - are the top of that band, i.e. the peak of Fc over a tooth period
  at the self-consistent depth. We use that peak so the model is the one
  the thesis benchmarks (its 0.028-0.055 mm overestimate, Fig 5.8).
- ``"generation"``: the coupled force at the instant the flute generates
  the point (D.2 Eq 5); with an infinitely stiff wall it is the static model.

Because sign(Fc(b') - Fs) = sign(Fc(b0) - Fs) sample by sample (the root is
on the side of b0 given by the force balance), the peak SLE vanishes exactly
when Fs equals the nominal-depth peak force, whatever k(x): in this model a
constant support force equal to that peak nulls the SLE everywhere.

Fig 4.4's "robotic push distance" is Fs/k(x) (the wall displacement from
the support force alone), reported as ``support_deflection_mm``.
"""

from __future__ import annotations

import numpy as np

from sle_models._common import (GENERATING_FORCES, check_generating_force, check_steps, prepare_inputs,
                                resolve_discs, sample_angles, wall_normal_force_N)
from sle_models._registry import register_sle_model
from sle_models.coupling import ChangedOnly, solve_deflected_depth
from sle_models.prediction import SLECase, SLEPrediction

__all__ = ["epm", "coupled_sle"]


def coupled_sle(case: SLECase, stiffness_N_per_mm: np.ndarray, support_force_N: np.ndarray, *,
                generating_force: str, n_discs: int, steps_per_tooth: int, tol_mm: float = 1e-7,
                model: str = "epm", extra_info: dict | None = None) -> SLEPrediction:
    """SLE with the self-consistent radial depth, for a given stiffness at each position.

    Parameters
    ----------
    case : SLECase
        Tool, cut, coefficients, positions, height. [-]
    stiffness_N_per_mm : ndarray
        Static stiffness at each position (> 0). [N/mm]
    support_force_N : ndarray
        Support force at each position. [N]
    generating_force : {"peak", "generation"}
        Which sample of the period generates the surface. [-]
    n_discs, steps_per_tooth : int
        Force-model discretisation. [-]
    tol_mm : float
        Tolerance of the depth solve. [mm]
    model : str
        Name recorded in the prediction (NPM reuses this core). [-]
    extra_info : dict, optional
        Added to the prediction's ``info``. [-]
    """
    check_generating_force(generating_force)
    k = np.asarray(stiffness_N_per_mm, dtype=float).reshape(-1, 1)
    fs = np.asarray(support_force_N, dtype=float).reshape(-1, 1)
    height, angles, period = sample_angles(case, steps_per_tooth)
    # the exact generation instants first, then one force period
    phi = np.concatenate([angles, period])[None, :]
    b0 = case.cut.radial_depth_mm

    def evaluate(angles, depth):
        return wall_normal_force_N(case, angles, depth, n_discs=n_discs)

    sol = solve_deflected_depth(ChangedOnly(evaluate, phi), np.full(k.shape, b0), fs, k, tol_mm=tol_mm)
    force, depth = sol.cutting_force_N, sol.depth_mm
    rows = np.arange(k.shape[0])
    n_gen = angles.size
    # deepest of the flutes' generation samples (equal flutes: all the same)
    gen_col = np.argmin(force[:, :n_gen], axis=1)
    peak_col = np.argmax(force, axis=1)
    col = peak_col if generating_force == "peak" else gen_col
    kk, ff = k[:, 0], fs[:, 0]
    chosen = force[rows, col]
    info = {"n_discs": n_discs, "steps_per_tooth": steps_per_tooth, "generation_height_mm": height,
            "tol_mm": tol_mm,
            "sle_peak_mm": ((force[rows, peak_col] - ff) / kk).tolist(),
            "sle_generation_mm": ((force[rows, gen_col] - ff) / kk).tolist(),
            "force_at_generation_N": force[rows, gen_col].tolist(),
            "effective_depth_min_mm": depth.min(axis=1).tolist(),
            "effective_depth_max_mm": depth.max(axis=1).tolist()}
    info.update(extra_info or {})
    return SLEPrediction.from_deflections(
        case, model, ff, cutting_deflection_mm=chosen / kk, support_deflection_mm=ff / kk, cutting_force_N=chosen,
        peak_cutting_force_N=force.max(axis=1), stiffness_N_per_mm=kk, effective_depth_mm=depth[rows, col],
        generating_force=f"{generating_force}: {GENERATING_FORCES[generating_force]}, at the "
                         f"self-consistent depth (Eq 3.9-3.10)",
        converged=sol.converged, iterations=sol.iterations, max_residual_mm=sol.max_residual_mm, info=info)


@register_sle_model("epm", requires=("stiffness",))
def epm(case: SLECase, support_force_N=0.0, *, generating_force: str = "peak", n_discs: int | None = None,
        steps_per_tooth: int = 360, tol_mm: float = 1e-7) -> SLEPrediction:
    """Early proposed model: SLE = (Fc(b') - Fs)/k with b' = b0 + (Fs - Fc(b'))/k (thesis Eq 3.9-3.13).

    Parameters
    ----------
    case : SLECase
        Tool, cut (peripheral down milling), coefficients, positions, line and the inputs the model requires.
    support_force_N : float or array_like
        Support force, constant or one value per position (>= 0). [N]
    generating_force : {"peak", "generation"}
        Force that generates the surface (module docstring); default the thesis's peak. [-]
    n_discs : int, optional
        Axial discs (default 0.1 mm thick; the thesis's listing uses 30 for 10 mm). [-]
    steps_per_tooth : int
        Angular samples per tooth period. [-]
    tol_mm : float
        Tolerance of the self-consistent depth. [mm]

    Returns
    -------
    SLEPrediction
        ``effective_depth_mm`` is b' at the generating sample, ``converged``,
        ``iterations`` and ``max_residual_mm`` report the depth solve.
    """
    fs = prepare_inputs("epm", case, support_force_N)
    k = case.stiffness.stiffness_N_per_mm(case.x_mm, case.y_mm)
    return coupled_sle(case, k, fs, generating_force=generating_force, n_discs=resolve_discs(case, n_discs),
                       steps_per_tooth=check_steps(steps_per_tooth), tol_mm=tol_mm,
                       extra_info={"stiffness_map": case.stiffness.describe()})
