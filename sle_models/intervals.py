"""Intervals of the SLE predictions (issue 10 §2, issue 20 §2).

**Default (issue 20 §2): intervals that cover a support force not measured.**

- *Identified models* (every model that ``requires`` ``measured_sle``: NPM,
  NPM-m, ours-shape): the **group jackknife+** of Barber, Candes, Ramdas &
  Tibshirani, "Predictive inference with the jackknife+", Ann. Statist. 49(1),
  2021, Eq. (3), with the support-force columns as the exchangeable units
  (a prediction at a new force is what must be covered, so a column is left
  out, not a point). For every training force g the model is identified
  without g and predicts (a) the new positions, mu_-g(x), and (b) g's own
  measurements, residuals R_gi = |y_gi - mu_-g(x_gi)|. Over all N residuals::

      low  = the floor(alpha (N + 1))-th smallest of  mu_-g(x) - R_gi
      high = the ceil((1 - alpha)(N + 1))-th smallest of  mu_-g(x) + R_gi

  so the interval contains the error of the model's rule between support
  forces (interpolating k_s, or extrapolating to the end forces) as it
  happened inside the training forces. Barber et al. guarantee 1 - 2 alpha
  for exchangeable units; with 4 training columns that guarantee is loose,
  which is why the benchmark's leave-one-out coverage is shown beside it.
- *Physics models* (static, frequency, hybrid, EPM) with a measured table:
  a **discrepancy band calibrated on the measured table**: the prediction
  plus the median of measured - predicted (the bias) +- the split-conformal
  order statistic of the centred |residuals| (Vovk et al. 2005; Lei et al.,
  JASA 113, 2018, §2.2; :func:`discrepancy_band`). The band is the model's observed bias and
  scatter on this part, not an input uncertainty; it is labelled as such.
  Without a measured table a physics model gets the input band below,
  labelled "coverage not measured".

Nothing is called a "95 %" interval in tables unless its leave-one-out
coverage on the data at hand is at least 90 % (:func:`interval_label`).

**Parametric variants** (``method="parametric"`` / ``"inputs"``, kept for
comparison; their leave-one-force-out coverage on Table 6.3 is 48 % (NPM)
and 0-77 % (physics), see the README). Two kinds, both by first-order
linearisation (finite differences of the model itself, one model call per
uncertain input; no sampling):

**Identified models** (``npm``, ``npm-m`` with ``cutting_force="identification"``):
a *prediction interval for a new measurement* from the identification's own
uncertainty. Each support-force column is fitted by least squares with a
polynomial (the thesis's parabola); the residual variance is pooled over the
columns,

    s^2 = sum of squared residuals / sum_f (n_f - p),   dof = sum_f (n_f - p),

the coefficients of column f have covariance ``s^2 (V_f^T V_f)^-1`` (V_f the
Vandermonde matrix of its positions), and the SLE is linearised in all
coefficients (central differences through the model's own stiffness rules,
so interpolation between forces, the NPM-m mean and the 1/k nonlinearity are
propagated)::

    var = J C J^T + s^2,      half-width = t_{dof, 0.975} sqrt(var)

(t from :mod:`thinwall_base.student_t`). What this does not contain: the error of
the model's rule for a force it was not identified at (interpolating k_s in
Fs). The leave-one-out coverage of the benchmark measures exactly that.

**Physics models** (static, frequency, hybrid, EPM): the band the uncertainty
of the inputs gives, *not* a measurement-prediction interval (no measurement
scatter enters):

- cutting-force coefficients: the 95 % half-width of each coefficient
  (``thinwall fit --out`` JSON ``ci95``), one at a time;
- static stiffness: the map's 95 % relative half-width at each position
  (:func:`map_relative_halfwidth`: the measured parabola's own fit covariance,
  or the calibrated plate's modulus-scale sigma inflated by sqrt(chi^2/dof)
  when that exceeds 1); the map and the FRFs' modal compliances are scaled
  together;
- natural frequencies (frequency, hybrid): a +-10 % band on every natural
  frequency (all modes together), taken as the larger |change| of +10 % and
  -10 %, itself a 95 % half-width.

The contributions are combined as independent (root sum of squares of the
half-widths). An input whose uncertainty is unknown is left out and named in
``SLEPrediction.interval``; with no known input the interval is NaN.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from sle_models._registry import predict_sle, sle_model_spec
from sle_models.npm import identify_npm, npm_sle_from_identification, select_npm_stiffness
from sle_models.prediction import MeasuredSLE, SLECase, SLEPrediction
from thinwall_base.errors import FitError, InvalidParameterError

__all__ = ["InputUncertainty", "interval_label", "jackknife_plus_interval", "discrepancy_band",
           "INTERVAL_METHODS", "NOMINAL_MIN_COVERAGE", "t_quantile", "predict_with_interval", "identified_halfwidth_mm",
           "physics_halfwidth_mm", "map_relative_halfwidth", "column_fit_covariance", "IDENTIFIED_MODELS"]

#: Models whose interval is the identification's prediction interval.
IDENTIFIED_MODELS = ("npm", "npm-m")
#: Default relative band on every natural frequency (issue 10 §2). [-]
FREQUENCY_BAND = 0.10
#: Interval methods of :func:`predict_with_interval`. [-]
INTERVAL_METHODS = ("default", "parametric", "inputs")
#: Smallest leave-one-out coverage for an interval to carry its nominal level's name. [-]
NOMINAL_MIN_COVERAGE = 0.90
#: Relative step of the finite differences (the models are smooth in their inputs). [-]
_STEP = 1e-4


@dataclass(frozen=True, slots=True, kw_only=True)
class InputUncertainty:
    """Uncertainty of a physics model's inputs.

    Attributes
    ----------
    coefficient_halfwidth : Mapping
        95 % half-width per cutting coefficient, keys as in
        ``forcecoef.model.CuttingCoefficients`` (ktc, krc, kac, kte, kre, kae). [N/mm^2, N/mm]
    stiffness_relative_halfwidth : float or ndarray or None
        95 % relative half-width of the static stiffness (scalar or one per
        position); None = from the map (:func:`map_relative_halfwidth`). [-]
    frequency_band : float
        Relative band on every natural frequency (frequency, hybrid). [-]
    level : float
        Coverage probability of every interval. [-]
    source : str
        Where the numbers come from (for the ``interval`` text). [-]
    """

    coefficient_halfwidth: Mapping[str, float] = field(default_factory=dict)
    stiffness_relative_halfwidth: float | np.ndarray | None = None
    frequency_band: float = FREQUENCY_BAND
    level: float = 0.95
    source: str = ""

    def __post_init__(self):
        if not 0 < self.level < 1:
            raise InvalidParameterError(f"InputUncertainty.level must lie in (0, 1), got {self.level!r}")
        if not (math.isfinite(self.frequency_band) and 0 <= self.frequency_band < 1):
            raise InvalidParameterError(f"InputUncertainty.frequency_band must lie in [0, 1), "
                                        f"got {self.frequency_band!r}")
        for name, value in self.coefficient_halfwidth.items():
            if not (math.isfinite(float(value)) and float(value) >= 0):
                raise InvalidParameterError(f"InputUncertainty.coefficient_halfwidth[{name!r}] must be a finite "
                                            f"number >= 0, got {value!r}")


def t_quantile(level: float, dof: float) -> float:
    """Two-sided Student-t quantile t_{dof, (1 + level)/2} (thinwall_base.student_t); NaN if dof < 1. [-]"""
    if not dof >= 1:
        return float("nan")
    from thinwall_base.student_t import student_t_quantile

    return float(student_t_quantile(0.5 + 0.5 * float(level), dof))


# ----------------------------------------------------------------------------- identified models

def column_fit_covariance(measured: MeasuredSLE, degree: int):
    """Pooled residual variance and per-column (V^T V)^-1 of the per-force polynomial fits.

    Returns
    -------
    s2_mm2 : float
        Pooled residual variance (NaN with no degrees of freedom). [mm^2]
    dof : int
        sum_f (n_f - (degree + 1)). [-]
    inverse_normal : ndarray, shape (forces, degree + 1, degree + 1)
        (V_f^T V_f)^-1 per force, ascending force order. [mm^-2i]
    """
    p = degree + 1
    ssr, dof, blocks = 0.0, 0, []
    for force in measured.forces_N:
        x, sle = measured.column(force)
        V = np.vander(x, p)
        coef, *_ = np.linalg.lstsq(V, sle, rcond=None)
        ssr += float(np.sum((sle - V @ coef) ** 2))
        dof += x.size - p
        blocks.append(np.linalg.pinv(V.T @ V))
    s2 = ssr / dof if dof > 0 else float("nan")
    return s2, int(dof), np.array(blocks)


def identified_halfwidth_mm(case: SLECase, support_force_N, *, mean_supported: bool, level: float = 0.95,
                            identification_force_N: float | None = None, degree: int = 2):
    """Half-width of the NPM/NPM-m prediction interval for a new measurement (module doc). [mm]

    Returns
    -------
    halfwidth_mm : ndarray
        One per position of ``case`` (NaN with no residual degrees of freedom). [mm]
    text : str
        How it was computed.
    """
    measured = case.measured_sle
    ident = identify_npm(measured, identification_force_N=identification_force_N, degree=degree)
    s2, dof, inv = column_fit_covariance(measured, degree)
    n = case.x_mm.size
    if not dof > 0:
        return np.full(n, np.nan), (f"no interval: the per-force fits have no residual degrees of freedom "
                                    f"({measured.x_mm.size} measurements)")
    fs = np.broadcast_to(np.asarray(support_force_N, dtype=float), (n,)) if np.ndim(support_force_N) == 0 \
        else np.asarray(support_force_N, dtype=float)
    k0 = None if case.stiffness is None else case.stiffness.stiffness_N_per_mm(case.x_mm, case.y_mm)
    coef = ident.sle_fit_coefficients
    sigma = np.sqrt(s2 * np.diagonal(inv, axis1=1, axis2=2))  # (forces, p)

    def sle(c):
        return npm_sle_from_identification(dataclasses.replace(ident, sle_fit_coefficients=c), case.x_mm, fs,
                                           mean_supported=mean_supported, unsupported_stiffness_N_per_mm=k0)

    var = np.full(n, s2)  # the new measurement's own scatter
    for f in range(coef.shape[0]):
        J = np.empty((coef.shape[1], n))
        for j in range(coef.shape[1]):  # (degree + 1) x forces model calls, each vectorised over positions
            h = _STEP * sigma[f, j] if sigma[f, j] > 0 else _STEP * max(abs(coef[f, j]), 1e-12)
            up, down = coef.copy(), coef.copy()
            up[f, j] += h
            down[f, j] -= h
            J[j] = (sle(up) - sle(down)) / (2 * h)
        var += np.einsum("in,ij,jn->n", J, s2 * inv[f], J)
    t = t_quantile(level, dof)
    text = (f"{100 * level:g} % prediction interval for a new measurement: pooled residual s = "
            f"{math.sqrt(s2) * 1e3:.2f} um ({dof} dof, t = {t:.3f}) plus the degree-{degree} fits' coefficient "
            f"covariance, linearised (central differences); excludes the error of the rule for forces not "
            f"identified (interpolation in Fs)")
    hw = t * np.sqrt(var)
    # Fs = 0 without an identified 0 N column uses the unsupported map, not the identification:
    # its uncertainty is not the fit's, so no interval there (rather than a misleadingly narrow one)
    _, source = select_npm_stiffness(ident, case.x_mm, fs, mean_supported=mean_supported,
                                     unsupported_stiffness_N_per_mm=k0)
    from_map = np.array([s.startswith("unsupported") for s in source])
    if np.any(from_map):
        hw = np.where(from_map, np.nan, hw)
        text += f"; NaN at {int(from_map.sum())} position(s) predicted from the unsupported map (no 0 N column)"
    return hw, text


# ----------------------------------------------------------------------------- physics models

def map_relative_halfwidth(stiffness_map, x_mm, y_mm: float, level: float = 0.95):
    """95 % relative half-width of a stiffness map at positions, from its own fit; None if unknown.

    - measured polynomial map (``stiffness.measured_map``): the least-squares
      polynomial's covariance s^2 (V^T V)^-1 at each position, t with n - p dof;
    - calibrated plate (``stiffness.calibrated_map``): the modulus-scale sigma
      relative to the scale (k is proportional to E), inflated by
      sqrt(chi^2/dof) when above 1, t with the calibration's dof; the clamp
      compliance's sigma is not propagated (it needs an FE solve per step).

    Returns
    -------
    halfwidth : ndarray or None
        Relative half-width per position. [-]
    text : str
    """
    x = np.asarray(x_mm, dtype=float).reshape(-1)
    base = getattr(stiffness_map, "base", stiffness_map)
    if hasattr(base, "k_points_N_per_mm") and hasattr(base, "coefficients"):
        xp, kp, p = base.x_points_mm, base.k_points_N_per_mm, base.degree + 1
        dof = xp.size - p
        if dof < 1:
            return None, f"measured map: {xp.size} points for a degree-{base.degree} fit leave no dof"
        V = np.vander(xp, p)
        s2 = float(np.sum(base.residuals_N_per_mm() ** 2)) / dof
        Vq = np.vander(x, p)
        sd = np.sqrt(s2 * np.einsum("ni,ij,nj->n", Vq, np.linalg.pinv(V.T @ V), Vq))
        t = t_quantile(level, dof)
        k = stiffness_map.stiffness_N_per_mm(x, y_mm)
        return t * sd / k, (f"measured map: parabola covariance from {xp.size} points ({dof} dof, t = {t:.2f})")
    calibration = getattr(base, "calibration", None)
    if calibration is not None and "modulus_scale" in calibration.free:
        scale = calibration.parameters["modulus_scale"]
        rel = calibration.standard_deviation["modulus_scale"] / scale
        dof = calibration.degrees_of_freedom
        birge = math.sqrt(calibration.chi_square / dof) if dof > 0 else float("nan")
        t = t_quantile(level, dof)
        if not math.isfinite(t):
            return None, "calibrated map: no degrees of freedom left by the calibration"
        rel *= max(1.0, birge)
        return np.full(x.size, t * rel), (f"calibrated map: modulus-scale sigma {100 * rel:.2f} % "
                                          f"(x max(1, sqrt(chi2/dof) = {birge:.2f})), {dof} dof, t = {t:.2f}")
    return None, f"stiffness map {getattr(stiffness_map, 'name', type(stiffness_map).__name__)!r}: no uncertainty known"


def _scale_frfs(frf, *, frequency: float = 1.0, compliance: float = 1.0):
    def one(f):
        return dataclasses.replace(f, natural_frequency_Hz=f.natural_frequency_Hz * frequency,
                                   modal_compliance_mm_per_N=f.modal_compliance_mm_per_N * compliance,
                                   residual_mm_per_N=f.residual_mm_per_N * compliance)
    if frf is None:
        return None
    return one(frf) if not isinstance(frf, tuple) else tuple(one(f) for f in frf)


def physics_halfwidth_mm(model: str, case: SLECase, support_force_N, base: SLEPrediction, *,
                         options: Mapping | None, uncertainty: InputUncertainty):
    """Half-width of a physics model's band from its inputs' uncertainty (module doc). [mm]

    Returns
    -------
    halfwidth_mm : ndarray
        One per position; NaN if no input uncertainty is known. [mm]
    text : str
        The contributions used and those left out.
    """
    spec = sle_model_spec(model)
    parts, used, omitted = [], [], []

    def delta(perturbed_case):
        return predict_sle(model, perturbed_case, support_force_N, options=options).sle_mm - base.sle_mm

    coefficients = case.coefficients
    for name, hw in uncertainty.coefficient_halfwidth.items():
        hw = float(hw)
        if hw == 0:
            continue
        if not hasattr(coefficients, name):
            raise InvalidParameterError(f"InputUncertainty.coefficient_halfwidth: unknown coefficient {name!r}")
        scenario = dataclasses.replace(case.scenario, coefficients=dataclasses.replace(
            coefficients, **{name: getattr(coefficients, name) + hw}))
        parts.append(np.abs(delta(dataclasses.replace(case, scenario=scenario))))  # the force is linear in K
        used.append(name)
    if not used:
        omitted.append("cutting coefficients (no intervals given)")
    uses_stiffness = "stiffness" in spec.requires or "frf" in spec.requires
    if uses_stiffness:
        rel = uncertainty.stiffness_relative_halfwidth
        text = "given"
        if rel is None and case.stiffness is not None:
            rel, text = map_relative_halfwidth(case.stiffness, case.x_mm, case.y_mm, uncertainty.level)
        if rel is None:
            omitted.append(f"static stiffness ({text})")
        else:
            eps = _STEP * 10
            perturbed = dataclasses.replace(
                case, stiffness=None if case.stiffness is None else case.stiffness.scaled(1 + eps),
                frf=_scale_frfs(case.frf, compliance=1 / (1 + eps)))
            parts.append(np.abs(delta(perturbed) / math.log1p(eps)) * np.asarray(rel, dtype=float))
            used.append(f"stiffness ({text})")
    if "frf" in spec.requires and uncertainty.frequency_band > 0:
        b = uncertainty.frequency_band
        changes = [np.abs(delta(dataclasses.replace(case, frf=_scale_frfs(case.frf, frequency=s))))
                   for s in (1 + b, 1 - b)]
        parts.append(np.maximum(*changes))
        used.append(f"natural frequencies +-{100 * b:g} %")
    n = case.x_mm.size
    if not parts:
        return np.full(n, np.nan), "no interval: no input uncertainty known (" + "; ".join(omitted) + ")"
    text = (f"{100 * uncertainty.level:g} % band from the inputs (one-at-a-time linearisation, root sum of "
            f"squares): {', '.join(used)}" + (f"; left out: {'; '.join(omitted)}" if omitted else "")
            + "; no measurement scatter")
    return np.sqrt(np.sum(np.square(parts), axis=0)), text


# ----------------------------------------------------------------------------- coverage-calibrated

def interval_label(coverage: float, n_points: int, level: float = 0.95) -> str:
    """What an interval may be called, given its leave-one-out coverage on the data at hand.

    "95 %" only when the coverage is at least :data:`NOMINAL_MIN_COVERAGE`;
    otherwise its measured coverage, e.g. "covers 77 % of 60 (nominal 95 %)".
    """
    if not (n_points > 0 and math.isfinite(coverage)):
        return f"nominal {100 * level:g} %, coverage not measured"
    if coverage >= NOMINAL_MIN_COVERAGE:
        return f"{100 * level:g} % (covers {100 * coverage:.0f} % of {n_points} held out)"
    return f"covers {100 * coverage:.0f} % of {n_points} held out (nominal {100 * level:g} %)"


def _order_statistics(low_candidates, high_candidates, level: float):
    """Jackknife+ bounds: the floor(a(N+1))-th smallest low and ceil((1-a)(N+1))-th smallest high."""
    n = low_candidates.shape[0]
    alpha = 1.0 - level
    i_low, i_high = math.floor(alpha * (n + 1)), math.ceil((1 - alpha) * (n + 1))
    if i_low < 1 or i_high > n:
        return None
    low = np.partition(low_candidates, i_low - 1, axis=0)[i_low - 1]
    high = np.partition(high_candidates, i_high - 1, axis=0)[i_high - 1]
    return low, high


def _with_points(case: SLECase, x_mm, measured):
    """``case`` at other positions (per-position FRFs dropped: identified models do not use them)."""
    frf = None if isinstance(case.frf, tuple) else case.frf
    return dataclasses.replace(case, x_mm=x_mm, frf=frf, measured_sle=measured)


def jackknife_plus_interval(model: str, case: SLECase, support_force_N, *, options: Mapping | None = None,
                            level: float = 0.95):
    """Group jackknife+ interval of an identified model (module doc; Barber et al. 2021). [mm]

    Returns
    -------
    low_mm, high_mm : ndarray
        Bounds at ``case.x_mm`` (NaN where the method cannot give one). [mm]
    text : str
    """
    measured = case.measured_sle
    n = case.x_mm.size
    fs = np.broadcast_to(np.asarray(support_force_N, dtype=float), (n,))
    forces = measured.forces_N
    nan = np.full(n, np.nan)
    if forces.size < 2:
        return nan, nan, f"no interval: jackknife+ needs >= 2 measured support forces, have {forces.size}"
    lows, highs = [], []
    for g in forces:
        xg, yg = measured.column(g)
        inner = _with_points(case, np.r_[case.x_mm, xg], measured.without(g))
        try:
            mu = predict_sle(model, inner, np.r_[fs, np.full(xg.size, g)], options=options).sle_mm
        except (FitError, InvalidParameterError) as exc:
            return nan, nan, f"no interval: {model} cannot be identified without {g:g} N ({exc})"
        residual = np.abs(yg - mu[n:])
        lows.append(mu[None, :n] - residual[:, None])
        highs.append(mu[None, :n] + residual[:, None])
    bounds = _order_statistics(np.concatenate(lows), np.concatenate(highs), level)
    n_res = sum(a.shape[0] for a in lows)
    if bounds is None:
        return nan, nan, (f"no interval: {n_res} jackknife residuals are too few for a {100 * level:g} % "
                          f"jackknife+ interval")
    return bounds[0], bounds[1], (
        f"group jackknife+ (Barber et al. 2021) over {forces.size} support-force columns, {n_res} "
        f"leave-one-force-out residuals: contains the error of the model's rule between forces")


def discrepancy_band(predicted_mm, residuals_mm, *, level: float = 0.95, source: str = ""):
    """Prediction + the model's bias + a split-conformal half-width, from measured - predicted. [mm]

    c = median(r) (the model's bias on the table), q = the ceil(level (N + 1))-th
    smallest |r - c|; band = predicted + c +- q. (The median is taken on the
    calibration points themselves, which the exact split-conformal guarantee
    does not cover; its effect is of order 1/N.)

    Returns
    -------
    low_mm, high_mm : ndarray
    text : str
    """
    r = np.asarray(residuals_mm, dtype=float).reshape(-1)
    pred = np.asarray(predicted_mm, dtype=float)
    c = float(np.median(r)) if r.size else float("nan")
    rank = math.ceil(level * (r.size + 1))
    if rank > r.size:
        nan = np.full(pred.shape, np.nan)
        return nan, nan, (f"no interval: {r.size} measured points are too few for a {100 * level:g} % "
                          f"discrepancy band (needs {math.ceil(level / (1 - level))})")
    q = float(np.partition(np.abs(r - c), rank - 1)[rank - 1])
    return pred + c - q, pred + c + q, (f"discrepancy band calibrated on the measured table ({r.size} points"
                                        f"{', ' + source if source else ''}): bias {c * 1e3:+.1f} um +- "
                                        f"{q * 1e3:.1f} um; the model's observed bias and scatter, not an "
                                        f"input uncertainty")


def physics_residuals_mm(model: str, case: SLECase, *, options: Mapping | None = None, by_force: bool = False):
    """measured - predicted of a physics model at every measured point, or None (with the reason).

    The case's positions must hold the measured ones (per-position FRFs are the case's).
    ``by_force=True`` returns a dict support force -> residuals instead of one array.
    """
    measured = case.measured_sle
    order = np.argsort(case.x_mm)
    xs = case.x_mm[order]
    out = []
    for force in measured.forces_N:
        xm, ym = measured.column(force)
        idx = np.clip(np.searchsorted(xs, xm), 0, xs.size - 1)
        left = np.clip(idx - 1, 0, xs.size - 1)
        idx = np.where(np.abs(xs[left] - xm) < np.abs(xs[idx] - xm), left, idx)
        if np.any(np.abs(xs[idx] - xm) > 1e-6 * max(1.0, float(np.max(np.abs(xs))))):
            return None, "the case's positions lack measured ones"
        pred = predict_sle(model, dataclasses.replace(case, measured_sle=None), float(force), options=options)
        out.append(ym - pred.sle_mm[order[idx]])
    if by_force:
        return dict(zip((float(f) for f in measured.forces_N), out)), ""
    return np.concatenate(out), f"forces {', '.join(f'{f:g}' for f in measured.forces_N)} N"


# ----------------------------------------------------------------------------- dispatcher

def predict_with_interval(model: str, case: SLECase, support_force_N=0.0, *, options: Mapping | None = None,
                          uncertainty: InputUncertainty | None = None, method: str = "default",
                          residuals_mm=None) -> SLEPrediction:
    """:func:`sle_models.predict_sle` plus an interval (``sle_low_mm``, ``sle_high_mm``, ``interval``).

    Parameters
    ----------
    model, case, support_force_N, options
        As :func:`sle_models.predict_sle`.
    uncertainty : InputUncertainty, optional
        Level, and the input uncertainty of the physics models' input band;
        default: no coefficient intervals, the map's own uncertainty, +-10 %
        frequencies, 95 %.
    method : str
        ``"default"`` (module doc: jackknife+ for identified models, the
        discrepancy band for physics models with a measured table, else the
        input band), ``"parametric"`` (identified models' linearised interval)
        or ``"inputs"`` (physics models' input band). [-]
    residuals_mm : array_like, optional
        Physics models, default method: measured - predicted on the
        calibration points, if already known (the benchmark passes those of
        the training forces). [mm]

    Returns
    -------
    SLEPrediction
        NaN bounds where no interval is known; ``interval`` says why.
    """
    if method not in INTERVAL_METHODS:
        raise InvalidParameterError(f"interval method must be one of {', '.join(INTERVAL_METHODS)}, got {method!r}")
    uncertainty = uncertainty if uncertainty is not None else InputUncertainty()
    options = dict(options or {})
    base = predict_sle(model, case, support_force_N, options=options)
    spec = sle_model_spec(model)
    name = spec.name
    identified = "measured_sle" in spec.requires
    low = high = None
    if identified and method == "default":
        low, high, text = jackknife_plus_interval(name, case, base.support_force_N, options=options,
                                                  level=uncertainty.level)
    elif identified:
        if name in IDENTIFIED_MODELS and options.get("cutting_force", "identification") == "identification":
            hw, text = identified_halfwidth_mm(case, base.support_force_N, mean_supported=(name == "npm-m"),
                                               level=uncertainty.level,
                                               identification_force_N=options.get("identification_force_N"),
                                               degree=options.get("degree", 2))
        else:
            hw, text = interval_of_identified_model(name, case, base, options, uncertainty)
    elif method == "default" and (residuals_mm is not None or case.measured_sle is not None):
        source = "calibration points given"
        if residuals_mm is None:
            residuals_mm, source = physics_residuals_mm(name, case, options=options)
        if residuals_mm is None:
            n = case.x_mm.size
            low, high, text = np.full(n, np.nan), np.full(n, np.nan), f"no interval: {source}"
        else:
            low, high, text = discrepancy_band(base.sle_mm, residuals_mm, level=uncertainty.level, source=source)
    else:
        hw, text = physics_halfwidth_mm(name, case, base.support_force_N, base, options=options,
                                        uncertainty=uncertainty)
        if method == "default":
            text = "input band, coverage not measured (no measured table): " + text
    if low is None:
        low, high = base.sle_mm - hw, base.sle_mm + hw
    return dataclasses.replace(base, sle_low_mm=low, sle_high_mm=high, interval=text)


#: Interval functions of further identified models (name -> f(case, base, options, uncertainty) -> (hw, text)).
_IDENTIFIED_INTERVALS: dict = {}


def register_identified_interval(name: str):
    """Decorator: the interval function of an identified model other than NPM/NPM-m."""
    def decorate(func):
        _IDENTIFIED_INTERVALS[name] = func
        return func
    return decorate


def interval_of_identified_model(name, case, base, options, uncertainty):
    func = _IDENTIFIED_INTERVALS.get(name)
    if func is None:
        return np.full(case.x_mm.size, np.nan), (f"no interval: model {name!r} with options {dict(options)} "
                                                 f"has no interval method")
    return func(case, base, options, uncertainty)
