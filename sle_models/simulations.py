"""The thesis's peripheral simulations and the support-force choices built on the SLE models.

- :func:`support_sweep`: SLE, push and cutting force along the wall for a set
  of constant support forces (thesis §4.2, Fig 4.4-4.5);
- :func:`null_mean_support_force`: the constant force that nulls the mean
  SLE (thesis: "around 450 N");
- :func:`optimal_constant_support_force`: the constant force minimising a
  criterion (mean, RMS or maximum |SLE|) within a force limit;
- :func:`support_force_profile`: beyond the thesis, the profile Fs(x) that
  nulls the SLE at every position within a force limit (D.2's closing
  recommendation: "a profile of support forces should be calculated and
  applied at different positions");
- :func:`measured_null_support_profile`: the same question answered from the
  measurements alone (a straight line SLE(Fs) per position through Table 6.3).

Every function takes a model name and an :class:`~sle_models.prediction.SLECase`,
so the same study runs with any registered model. All models treat positions
independently, which the profile solver relies on (one vectorised model call
per iteration for all positions).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Mapping

import numpy as np
import pandas as pd
import scipy.optimize

from sle_models._registry import predict_sle
from sle_models.prediction import MeasuredSLE, SLECase, SLEPrediction
from thinwall_base.errors import FitError, InvalidParameterError

__all__ = ["SupportSweep", "support_sweep", "null_mean_support_force", "ConstantSupport",
           "optimal_constant_support_force", "SupportProfile", "support_force_profile",
           "measured_null_support_profile", "sle_curves", "CRITERIA", "THESIS_SWEEP_FORCES_N"]

#: Support forces of thesis Fig 4.4 (0-280 N) and Fig 4.5 (450, 600 N). [N]
THESIS_SWEEP_FORCES_N = (0.0, 60.0, 120.0, 200.0, 280.0, 450.0, 600.0)

CRITERIA = {"mean": "mean SLE along the wall = 0 (the thesis's criterion, §4.2.2)",
            "rms": "root-mean-square SLE along the wall minimal",
            "max_abs": "largest |SLE| along the wall minimal"}

#: Tolerance on a support force found by a root or minimum search. [N]
FORCE_TOL_N = 1e-3


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class SupportSweep:
    """Predictions for a set of constant support forces.

    Attributes
    ----------
    model : str
        Model name. [-]
    forces_N : ndarray
        The support forces, in the order given. [N]
    predictions : tuple of SLEPrediction
        One per force. [-]
    """

    model: str
    forces_N: np.ndarray
    predictions: tuple[SLEPrediction, ...]

    def frame(self) -> pd.DataFrame:
        """Tidy table: one row per (support force, position), columns of :meth:`SLEPrediction.to_frame`."""
        return pd.concat([p.to_frame() for p in self.predictions], ignore_index=True)

    def summary(self) -> pd.DataFrame:
        """One row per support force: push range, maximum cutting force, SLE statistics.

        ``mean_sle_decrease_mm`` and ``_pct`` compare the mean SLE with the
        first force of the sweep (the unsupported case in the thesis's sweeps).
        """
        rows = []
        for f, p in zip(self.forces_N, self.predictions):
            rows.append({"model": self.model, "support_force_N": float(f),
                         "push_min_mm": float(np.min(p.support_deflection_mm)),
                         "push_max_mm": float(np.max(p.support_deflection_mm)),
                         "max_cutting_force_N": float(np.max(p.peak_cutting_force_N)),
                         "mean_cutting_force_N": float(np.mean(p.peak_cutting_force_N)),
                         "min_sle_mm": float(np.min(p.sle_mm)), "max_sle_mm": float(np.max(p.sle_mm)),
                         "mean_sle_mm": float(np.mean(p.sle_mm)), "converged": bool(p.converged)})
        out = pd.DataFrame(rows)
        base = out["mean_sle_mm"].iloc[0]
        out["mean_sle_decrease_mm"] = base - out["mean_sle_mm"]
        out["mean_sle_decrease_pct"] = 100.0 * out["mean_sle_decrease_mm"] / base if base != 0 else np.nan
        return out


def _forces(forces_N) -> np.ndarray:
    f = np.array(forces_N, dtype=float).reshape(-1)
    if f.size == 0 or not np.all(np.isfinite(f)) or np.any(f < 0):
        raise InvalidParameterError(f"support forces must be finite numbers >= 0 N, got {forces_N!r}")
    return f


def support_sweep(model: str, case: SLECase, forces_N=THESIS_SWEEP_FORCES_N, *,
                  options: Mapping[str, object] | None = None) -> SupportSweep:
    """Run ``model`` at each constant support force (thesis Fig 4.4-4.5).

    Parameters
    ----------
    model : str
        Registered model name. [-]
    case : SLECase
        Inputs (positions along the wall, stiffness, ...). [-]
    forces_N : sequence of float
        Constant support forces. [N]
    options : mapping, optional
        Model options. [-]
    """
    f = _forces(forces_N)
    preds = tuple(predict_sle(model, case, float(v), options=options) for v in f)
    f.flags.writeable = False
    return SupportSweep(model=model, forces_N=f, predictions=preds)


def _upper_force_bound(model, case, options) -> float:
    """A support force at which every position is overcut (SLE < 0)."""
    probe = predict_sle(model, case, 0.0, options=options)
    # SLE < 0 once Fs exceeds the generating force; double the largest force seen, with margin
    return 2.0 * float(max(np.max(probe.cutting_force_N), np.max(probe.peak_cutting_force_N), 1.0)) + 100.0


def null_mean_support_force(model: str, case: SLECase, *, options: Mapping[str, object] | None = None) -> float:
    """Constant support force at which the mean SLE along the wall is zero. [N]

    The mean SLE falls monotonically with the support force in every model
    (more push, less undercut), so the root is bracketed by 0 N and a force
    above the largest cutting force, and found by Brent's method.

    Raises
    ------
    FitError
        The mean SLE is already <= 0 without support (no positive root).
    """
    def mean_sle(force):
        return float(np.mean(predict_sle(model, case, force, options=options).sle_mm))

    at_zero = mean_sle(0.0)
    if at_zero <= 0:
        raise FitError(f"{model}: the mean SLE is {at_zero:.4g} mm <= 0 without support; no force nulls it")
    hi = _upper_force_bound(model, case, options)
    while mean_sle(hi) > 0:  # a safeguard; the bound above is already past the generating force
        hi *= 2.0
    return float(scipy.optimize.brentq(mean_sle, 0.0, hi, xtol=FORCE_TOL_N))


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class ConstantSupport:
    """The best constant support force for a criterion.

    Attributes
    ----------
    model, criterion : str
    support_force_N : float
        The force. [N]
    limited : bool
        The unconstrained optimum lies above ``force_limit_N``. [-]
    force_limit_N : float
        The limit used (inf: none). [N]
    prediction : SLEPrediction
        The model at that force. [-]
    """

    model: str
    criterion: str
    support_force_N: float
    limited: bool
    force_limit_N: float
    prediction: SLEPrediction


def _check_limit(force_limit_N) -> float:
    limit = np.inf if force_limit_N is None else float(force_limit_N)
    if not limit > 0:
        raise InvalidParameterError(f"force_limit_N must be > 0 N, got {force_limit_N!r}")
    return limit


def optimal_constant_support_force(model: str, case: SLECase, *, criterion: str = "mean",
                                   force_limit_N: float | None = None,
                                   options: Mapping[str, object] | None = None) -> ConstantSupport:
    """Best constant support force for ``criterion`` within ``force_limit_N``.

    Parameters
    ----------
    model : str
        Registered model name. [-]
    case : SLECase
        Inputs. [-]
    criterion : {"mean", "rms", "max_abs"}
        ``"mean"`` nulls the mean SLE (thesis §4.2.2); ``"rms"`` and
        ``"max_abs"`` minimise the RMS / largest |SLE| along the wall. [-]
    force_limit_N : float, optional
        Largest admissible support force (e.g. the 350 N safe-mode limit). [N]
    options : mapping, optional
        Model options. [-]
    """
    if criterion not in CRITERIA:
        raise InvalidParameterError(f"criterion must be one of {', '.join(CRITERIA)}, got {criterion!r}")
    limit = _check_limit(force_limit_N)
    if criterion == "mean":
        best = null_mean_support_force(model, case, options=options)
    else:
        def cost(force):
            sle = predict_sle(model, case, force, options=options).sle_mm
            return float(np.sqrt(np.mean(sle**2))) if criterion == "rms" else float(np.max(np.abs(sle)))

        # unconstrained optimum, then the limit: both costs are unimodal in Fs
        # (SLE falls monotonically with Fs at every position), so clipping is the constrained optimum
        hi = _upper_force_bound(model, case, options)
        best = float(scipy.optimize.minimize_scalar(cost, bounds=(0.0, hi), method="bounded",
                                                    options={"xatol": FORCE_TOL_N}).x)
    limited = best > limit
    force = min(best, limit)
    return ConstantSupport(model=model, criterion=criterion, support_force_N=force, limited=bool(limited),
                           force_limit_N=limit, prediction=predict_sle(model, case, force, options=options))


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class SupportProfile:
    """A support-force profile Fs(x) nulling the SLE where the force limit allows.

    Attributes
    ----------
    model : str
    x_mm : ndarray
        Positions. [mm]
    support_force_N : ndarray
        Fs(x). [N]
    limited : ndarray of bool
        Positions where the zero-SLE force exceeds the limit (Fs = limit there). [-]
    force_limit_N : float
        The limit (inf: none). [N]
    prediction : SLEPrediction
        The model with this profile. [-]
    iterations : int
        Model evaluations of the root search. [-]
    """

    model: str
    x_mm: np.ndarray
    support_force_N: np.ndarray
    limited: np.ndarray
    force_limit_N: float
    prediction: SLEPrediction
    iterations: int = 0

    def frame(self) -> pd.DataFrame:
        out = self.prediction.to_frame()
        out["limited"] = self.limited
        return out


def support_force_profile(model: str, case: SLECase, *, force_limit_N: float | None = None,
                          tol_N: float = 0.01, max_iter: int = 60,
                          options: Mapping[str, object] | None = None) -> SupportProfile:
    """Per-position support force that nulls the SLE, capped at ``force_limit_N``.

    SLE(x; Fs) decreases with Fs at every position, so each position's root is
    bracketed by [0, F_hi] and found by a regula falsi with the Illinois
    modification, for all positions at once (each iteration is one model call
    with the current profile). Where SLE(x; 0) <= 0 the force is 0 (the robot
    cannot pull); where the root exceeds the limit the force is the limit.

    Parameters
    ----------
    model : str
        Registered model name. [-]
    case : SLECase
        Inputs. [-]
    force_limit_N : float, optional
        Largest admissible support force. [N]
    tol_N : float
        Bracket width at which a position is converged. [N]
    max_iter : int
        Maximum model evaluations. [-]
    options : mapping, optional
        Model options. [-]
    """
    limit = _check_limit(force_limit_N)
    if not tol_N > 0:
        raise InvalidParameterError(f"tol_N must be > 0 N, got {tol_N!r}")
    n = case.x_mm.size
    lo = np.zeros(n)
    g_lo = predict_sle(model, case, lo, options=options).sle_mm.copy()
    hi = np.full(n, min(limit, _upper_force_bound(model, case, options)))
    g_hi = predict_sle(model, case, hi, options=options).sle_mm.copy()
    evaluations = 2
    while np.any((g_hi > 0) & (hi < limit)) and evaluations < max_iter:  # widen where F_hi still undercuts
        grow = (g_hi > 0) & (hi < limit)
        hi = np.where(grow, np.minimum(2.0 * hi, limit), hi)
        g_hi = predict_sle(model, case, hi, options=options).sle_mm.copy()
        evaluations += 1
    zero = g_lo <= 0
    capped = g_hi > 0
    done = zero | capped | (np.abs(g_lo) == 0)
    force = np.where(zero, 0.0, np.where(capped, hi, 0.5 * (lo + hi)))
    side = np.zeros(n, dtype=int)
    while not np.all(done) and evaluations < max_iter:
        trial = lo - g_lo * (hi - lo) / np.where(g_hi != g_lo, g_hi - g_lo, 1.0)
        trial = np.where(done, force, np.clip(trial, lo, hi))
        g = predict_sle(model, case, trial, options=options).sle_mm
        evaluations += 1
        positive = g > 0  # still undercut: the root is above
        upd = ~done
        lo = np.where(upd & positive, trial, lo)
        hi = np.where(upd & ~positive, trial, hi)
        g_lo = np.where(upd & positive, g, np.where(upd & ~positive & (side == -1), 0.5 * g_lo, g_lo))
        g_hi = np.where(upd & ~positive, g, np.where(upd & positive & (side == 1), 0.5 * g_hi, g_hi))
        side = np.where(upd, np.where(positive, 1, -1), side)
        force = np.where(upd, trial, force)
        done = done | ((hi - lo) <= tol_N) | (np.abs(g) <= 1e-9)
    prediction = predict_sle(model, case, force, options=options)
    converged = bool(np.all(done))
    if not converged:
        prediction = replace(prediction, converged=False)
    return SupportProfile(model=model, x_mm=case.x_mm, support_force_N=prediction.support_force_N,
                          limited=np.asarray(capped), force_limit_N=limit, prediction=prediction,
                          iterations=evaluations + 1)


def sle_curves(case: SLECase, models, forces_N, *, options: Mapping[str, Mapping[str, object]] | None = None,
               measured: MeasuredSLE | None = None) -> pd.DataFrame:
    """SLE(x) of several models at several support forces, one tidy table (Fig 5.8, 5.13, 5.15).

    Parameters
    ----------
    case : SLECase
        Inputs; its positions are the curve's x (e.g. every 5 mm). [-]
    models : sequence of str
        Model names. [-]
    forces_N : sequence of float
        Constant support forces. [N]
    options : mapping of model name to option mapping, optional
        Options per model. [-]
    measured : MeasuredSLE, optional
        Measurements to append as rows with ``model = "measured"`` (only
        ``sle_mm`` and the positions are filled). [mm]

    Returns
    -------
    DataFrame
        Columns of :meth:`SLEPrediction.to_frame`, one row per (model, force, position).
    """
    f = _forces(forces_N)
    options = dict(options or {})
    frames = [predict_sle(m, case, float(v), options=options.get(m)).to_frame() for m in models for v in f]
    if measured is not None:
        for v in f:
            if v in measured.forces_N:
                x, sle = measured.column(v)
                frames.append(pd.DataFrame({"model": "measured", "x_mm": x, "y_mm": case.y_mm,
                                            "support_force_N": v, "sle_mm": sle}))
    return pd.concat(frames, ignore_index=True)


def measured_null_support_profile(measured: MeasuredSLE) -> pd.DataFrame:
    """Support force nulling the measured SLE at each position, from a line SLE(Fs) through the data.

    At each probing position the measured SLE of the support forces is fitted
    by least squares with SLE = a - Fs / k_eff (the static model's form, with
    an effective compliance 1/k_eff), and the null force is a * k_eff.
    No model and no stiffness map is used: this is what the measurements
    alone say the profile of D.2's recommendation should be.

    Returns
    -------
    DataFrame
        x_mm, sle_unsupported_fit_mm (a), effective_stiffness_N_per_mm (k_eff),
        null_support_force_N, r2 (of the line), n_forces.
    """
    rows = []
    for x in np.unique(measured.x_mm):
        mask = measured.x_mm == x
        f, s = measured.support_force_N[mask], measured.sle_mm[mask]
        if np.unique(f).size < 2:
            raise FitError(f"position {x:g} mm has measurements at fewer than two support forces")
        slope, intercept = np.polyfit(f, s, 1)
        resid = s - (intercept + slope * f)
        r2 = 1.0 - float(np.sum(resid**2) / np.sum((s - s.mean()) ** 2)) if np.ptp(s) > 0 else 1.0
        rows.append({"x_mm": float(x), "sle_unsupported_fit_mm": float(intercept),
                     "effective_stiffness_N_per_mm": float(-1.0 / slope) if slope < 0 else np.inf,
                     "null_support_force_N": float(-intercept / slope) if slope < 0 else np.inf,
                     "r2": r2, "n_forces": int(np.unique(f).size)})
    return pd.DataFrame(rows)
