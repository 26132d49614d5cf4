"""``ours-shape``: OURS, not the thesis's -- the map's shape along the wall, two parameters identified.

Physics gives the shape, the measurements two numbers. In the static model
(D.2 Eq 5) SLE(x) = (Fc - Fs)/k(x): both forces act through the local
compliance 1/k(x). Under the robot the wall stiffens and the cutting force is
not the nominal one (the thesis's NPM identifies a stiffness per support
force), so here the two forces get one effective value each, identified by
least squares from every measured row (all support forces at once)::

    SLE(x; Fs) = (alpha - beta * Fs) / k(x)

- ``alpha`` [N]: the effective generating force (the static model's Fc);
- ``beta`` [-]: how strongly the support force acts through k(x) (1 in the
  static model; on Table 6.3 we identify alpha = 364 N, beta = 1.15: the
  push acts about 15 % more strongly than through the measured stiffness,
  and the effective cutting force lies between the static model's 77 N and
  the peak force of about 450 N).

Unlike NPM, a support force that was not measured needs no rule (no
interpolation of a stiffness profile between forces): the model is linear in
Fs by construction. It falls monotonically with Fs when beta > 0.

Honest scope. The form is the one the issue names ("physics for the shape
along the wall ... SLE = a(Fs) shape(x) with a linear in Fs"), chosen before
scoring; its leave-one-support-force-out scores use alpha, beta identified
from the other forces only (the benchmark passes a table without the held-out
column). Two further forms computed alongside it on Table 6.3 (an added
offset c + d Fs; a parabola in x per coefficient of a linear law in Fs) scored
slightly better out-of-sample and are *not* registered: choosing the best of
several forms on the same 60 points would tune on the benchmark.

Interval: ordinary least-squares prediction interval of a new measurement,
half-width t_{n-2} s sqrt(1 + v^T (X^T X)^-1 v), exact for the linear model
(no linearisation); s includes the lack of fit of the form.
"""

from __future__ import annotations

import numpy as np

from sle_models._common import prepare_inputs
from sle_models._registry import register_sle_model
from sle_models.intervals import register_identified_interval, t_quantile
from sle_models.prediction import SLECase, SLEPrediction
from thinwall_base.errors import FitError

__all__ = ["ours_shape", "identify_ours_shape", "OURS_MODELS"]

#: Registered models that are ours (not the thesis's or D.2's), for labels in tables.
OURS_MODELS = ("ours-shape",)


def identify_ours_shape(case: SLECase):
    """Least-squares alpha [N], beta [-] from ``case.measured_sle`` and the map's k(x).

    Returns
    -------
    theta : ndarray, shape (2,)
        (alpha [N], beta [-]).
    inverse_normal : ndarray, shape (2, 2)
        (X^T X)^-1 of the design X = [1/k, -Fs/k]. [N^2 mm^2 ...]
    s2_mm2 : float
        Residual variance SSR/(n - 2). [mm^2]
    dof : int

    Raises
    ------
    FitError
        Fewer than two distinct support forces (beta not identifiable) or
        fewer than three measurements.
    """
    measured = case.measured_sle
    if measured.forces_N.size < 2 or measured.x_mm.size < 3:
        raise FitError(f"ours-shape: needs measurements at >= 2 support forces (have "
                       f"{', '.join(f'{f:g}' for f in measured.forces_N)} N) and >= 3 rows to identify alpha, beta")
    compliance = 1.0 / case.stiffness.stiffness_N_per_mm(measured.x_mm, case.y_mm)
    X = np.column_stack([compliance, -measured.support_force_N * compliance])
    theta, *_ = np.linalg.lstsq(X, measured.sle_mm, rcond=None)
    dof = measured.x_mm.size - 2
    s2 = float(np.sum((measured.sle_mm - X @ theta) ** 2)) / dof if dof > 0 else float("nan")
    return theta, np.linalg.pinv(X.T @ X), s2, dof


@register_sle_model("ours-shape", requires=("stiffness", "measured_sle"))
def ours_shape(case: SLECase, support_force_N=0.0) -> SLEPrediction:
    """OURS: SLE = (alpha - beta Fs)/k(x), the map's shape with alpha, beta identified from the measured SLE.

    Parameters
    ----------
    case : SLECase
        Positions, line, stiffness map and the measured SLE to identify from. [-]
    support_force_N : float or array_like
        Support force, constant or one value per position (>= 0). [N]

    Returns
    -------
    SLEPrediction
        ``cutting_force_N`` = alpha (effective generating force),
        ``support_deflection_mm`` = beta Fs / k; ``info`` holds alpha, beta and
        the fit residual. [N, mm]
    """
    fs = prepare_inputs("ours-shape", case, support_force_N)
    theta, _, s2, dof = identify_ours_shape(case)
    alpha, beta = (float(v) for v in theta)
    k = case.stiffness.stiffness_N_per_mm(case.x_mm, case.y_mm)
    return SLEPrediction.from_deflections(
        case, "ours-shape", fs, cutting_deflection_mm=alpha / k, support_deflection_mm=beta * fs / k,
        cutting_force_N=np.full(k.size, alpha), peak_cutting_force_N=np.full(k.size, alpha), stiffness_N_per_mm=k,
        generating_force="identified effective generating force alpha (ours-shape, least squares over the table)",
        info={"origin": "ours (not the thesis)", "alpha_N": alpha, "beta": beta,
              "fit_residual_sd_mm": float(np.sqrt(s2)) if dof > 0 else float("nan"), "dof": int(dof),
              "identified_forces_N": case.measured_sle.forces_N.tolist(), "stiffness_map": case.stiffness.describe()})


@register_identified_interval("ours-shape")
def _ours_shape_interval(case, base, options, uncertainty):
    theta, inv, s2, dof = identify_ours_shape(case)
    k = base.stiffness_N_per_mm
    v = np.column_stack([1.0 / k, -base.support_force_N / k])
    t = t_quantile(uncertainty.level, dof)
    hw = t * np.sqrt(s2 * (1.0 + np.einsum("ni,ij,nj->n", v, inv, v)))
    return hw, (f"{100 * uncertainty.level:g} % least-squares prediction interval for a new measurement "
                f"(s = {np.sqrt(s2) * 1e3:.2f} um, {dof} dof, t = {t:.3f}); exact for the linear model")
