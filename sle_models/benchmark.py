"""Benchmark of the SLE models against the measured Table 6.3 (thesis §5.2.1.2, D.2 §3.3).

Every registered model predicts the SLE at the probing positions of every
measured support force, and the discrepancy

    error = predicted - measured        [mm]   (> 0: the model overestimates, as Fig 5.9)

is summarised per model and support force: ``max_abs_mm`` (largest
|error|), ``max_signed_mm`` (that error with its sign, D.2 Table 2's
"maximum simulation error"), ``mean_mm`` (mean signed error) and ``rms_mm``.

Two validations:

- ``"in-sample"``: every model sees the whole table (what the thesis does;
  for NPM and NPM-m this scores them on the data they were identified from);
- ``"leave-one-out"``: for each support force, the models that require
  measured SLE (``requires=("measured_sle",)`` in the registry) are
  identified on the other four columns only (:meth:`MeasuredSLE.without`)
  and predict the held-out one. Models that use no measurement give the
  same numbers under both validations; they are listed under both so that
  the out-of-sample ranking covers every model.

The thesis's bar charts (Fig 5.9, 5.14, 5.16) cover 0, 120 and 280 N; the
benchmark scores all five forces.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from sle_models._registry import available_sle_models, predict_sle, sle_model_spec
from sle_models.prediction import SLECase
from thinwall_base.errors import FitError, InvalidParameterError

__all__ = ["VALIDATIONS", "MIN_FORCES_LEAVE_ONE_OUT", "leave_one_out_impossible", "BenchmarkResult", "run_benchmark", "training_case", "score_errors", "compare_with_d2",
           "thesis_claims", "THESIS_BAR_FORCES_N"]

#: A measured point this close to an interval's edge counts inside it. A split-conformal band's
#: half-width is one of the calibration residuals, so in-sample that point lies on the edge and
#: whether it is counted would otherwise follow the last bit of two summation orders (57 or 58 of
#: 60 for the frequency model on Table 6.3 between two runs on one machine). 1 pm: far below any
#: measurement. [mm]
EDGE_MM = 1e-9

VALIDATIONS = ("in-sample", "leave-one-out")
#: Support forces of the thesis's and D.2's bar charts (Fig 5.9, 5.14, 5.16; D.2 Table 2). [N]
THESIS_BAR_FORCES_N = (0.0, 120.0, 280.0)
#: Fewest measured support forces for leave-one-support-force-out. [-]
MIN_FORCES_LEAVE_ONE_OUT = 3
SCORE_COLUMNS = ["model", "validation", "support_force_N", "max_abs_mm", "max_signed_mm", "mean_mm", "rms_mm"]


def score_errors(error_mm) -> dict[str, float]:
    """Discrepancy statistics of predicted - measured. [mm]"""
    e = np.asarray(error_mm, dtype=float).reshape(-1)
    if e.size == 0 or not np.all(np.isfinite(e)):
        raise InvalidParameterError("score_errors: errors must be a non-empty set of finite numbers [mm]")
    i = int(np.argmax(np.abs(e)))
    return {"max_abs_mm": float(abs(e[i])), "max_signed_mm": float(e[i]), "mean_mm": float(np.mean(e)),
            "rms_mm": float(np.sqrt(np.mean(e**2)))}


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class BenchmarkResult:
    """Scores and point-by-point errors of every model.

    Attributes
    ----------
    forces_N : tuple of float
        Measured support forces scored. [N]
    validations : tuple of str
        ``VALIDATIONS`` used. [-]
    scores : DataFrame
        One row per (model, validation, support force): ``SCORE_COLUMNS``. [mm]
    points : DataFrame
        One row per (model, validation, support force, position): x_mm,
        measured_mm, predicted_mm, error_mm, and the prediction's
        stiffness_N_per_mm and cutting_force_N. [mm, N/mm, N]
    identified_models : tuple of str
        Models identified from the measurements. [-]
    settings : Mapping
        Inputs used (scenario, stiffness map, FRF modal parameters, options). [-]
    warnings : tuple of str
        What could not be scored and why (e.g. leave-one-out with < 3 forces). [-]
    interval_points : DataFrame or None
        With ``intervals=True``: per measured point the interval (sle_low_mm,
        sle_high_mm), whether the measurement is ``inside`` and how the
        interval was obtained. [mm]
    """

    forces_N: tuple[float, ...]
    validations: tuple[str, ...]
    scores: pd.DataFrame
    points: pd.DataFrame
    identified_models: tuple[str, ...]
    settings: Mapping
    warnings: tuple[str, ...] = ()
    interval_points: pd.DataFrame | None = None

    def coverage(self) -> pd.DataFrame:
        """Per (model, validation): fraction of ALL scored measurements inside their interval, beside the errors.

        Columns model, validation, n_points, n_with_interval, n_inside,
        coverage (n_inside / n_points: a point without an interval counts
        as not covered), label (what the interval may be called:
        :func:`sle_models.intervals.interval_label` of the leave-one-out
        coverage, "95 %" only when >= 90 %), mean_halfwidth_mm (over the
        points with an interval), rms_mm, max_abs_mm.

        Raises
        ------
        InvalidParameterError
            The benchmark ran without ``intervals=True``.
        """
        from sle_models.intervals import interval_label

        if self.interval_points is None:
            raise InvalidParameterError("coverage: run the benchmark with intervals=True")
        overall = self.overall().set_index(["model", "validation"])
        rows = []
        for (model, validation), pts in self.interval_points.groupby(["model", "validation"], sort=False):
            known = np.isfinite(pts.sle_low_mm.to_numpy()) & np.isfinite(pts.sle_high_mm.to_numpy())
            inside = int(np.sum(pts.inside.to_numpy() & known))
            coverage = inside / len(pts) if known.any() else float("nan")
            rows.append({"model": model, "validation": validation, "n_points": int(len(pts)),
                         "n_with_interval": int(known.sum()), "n_inside": inside, "coverage": coverage,
                         "mean_halfwidth_mm": float(np.mean((pts.sle_high_mm - pts.sle_low_mm)[known]) / 2)
                         if known.any() else float("nan"),
                         "rms_mm": float(overall.loc[(model, validation), "rms_mm"]),
                         "max_abs_mm": float(overall.loc[(model, validation), "max_abs_mm"])})
        table = pd.DataFrame(rows)
        # the name comes from the out-of-sample coverage (in-sample coverage says nothing about a new force)
        loo = {r.model: (r.coverage, r.n_points) for r in table.itertuples() if r.validation == "leave-one-out"}
        table["label"] = [interval_label(*loo.get(r.model, (float("nan"), 0))) if r.n_with_interval else
                          "no interval" for r in table.itertuples()]
        return table

    def interval_label(self, model: str) -> str:
        """The label of ``model``'s interval from its leave-one-out coverage (see :meth:`coverage`)."""
        table = self.coverage()
        row = table[table.model == model]
        if row.empty:
            raise InvalidParameterError(f"interval_label: model {model!r} was not scored")
        return str(row.iloc[-1].label)

    def overall(self) -> pd.DataFrame:
        """Per (model, validation) over all forces: largest |error|, mean of the per-force maxima, RMS."""
        rows = []
        for (model, validation), pts in self.points.groupby(["model", "validation"], sort=False):
            per_force = self.scores[(self.scores.model == model) & (self.scores.validation == validation)]
            rows.append({"model": model, "validation": validation,
                         "max_abs_mm": float(np.max(np.abs(pts.error_mm))),
                         "mean_max_abs_mm": float(per_force.max_abs_mm.mean()),
                         "mean_mm": float(pts.error_mm.mean()),
                         "rms_mm": float(np.sqrt(np.mean(pts.error_mm**2)))})
        return pd.DataFrame(rows)

    def best(self, validation: str = "leave-one-out", metric: str = "rms_mm") -> str:
        """Model with the smallest ``metric`` of :meth:`overall` under ``validation``."""
        table = self.overall()
        table = table[table.validation == validation]
        if table.empty:
            raise InvalidParameterError(f"no results for validation {validation!r}")
        return str(table.assign(_key=table[metric].round(12)).sort_values("_key", kind="stable").iloc[0].model)

    def to_json_payload(self, *, coverage: bool = False) -> dict:
        """The ``thinwall sle benchmark --json`` document (issue 4).

        ``coverage=True`` (needs ``intervals=True``) adds the top-level keys
        ``coverage`` (records of :meth:`coverage`) and ``warnings``; without
        it the document is today's (the Table 6.3 baseline).
        """
        payload = {"validation": list(self.validations), "forces_N": [float(f) for f in self.forces_N],
                   "results": self.scores[SCORE_COLUMNS].to_dict(orient="records")}
        if coverage:
            payload["coverage"] = self.coverage().to_dict(orient="records")
        if coverage or self.warnings:
            payload["warnings"] = list(self.warnings)
        return payload


def training_case(case: SLECase, force_N: float, validation: str, identified: bool) -> SLECase:
    """The inputs a model sees when it predicts the column at ``force_N``.

    In-sample, and for models that use no measurement, the case itself; for an
    identified model under leave-one-out, the case whose measurements lack
    every row at ``force_N``.
    """
    if validation not in VALIDATIONS:
        raise InvalidParameterError(f"validation must be one of {', '.join(VALIDATIONS)}, got {validation!r}")
    if validation == "in-sample" or not identified:
        return case
    return replace(case, measured_sle=case.measured_sle.without(force_N))


def run_benchmark(case: SLECase, *, models: Sequence[str] | None = None,
                  validations: Sequence[str] = VALIDATIONS,
                  options: Mapping[str, Mapping[str, object]] | None = None,
                  forces_N: Sequence[float] | None = None, intervals: bool = False,
                  uncertainty=None) -> BenchmarkResult:
    """Score models against ``case.measured_sle`` (Table 6.3, or any part's measured table).

    Parameters
    ----------
    case : SLECase
        Inputs with ``measured_sle`` set; ``x_mm`` must hold every measured
        position (repeat measurements at a position are scored one by one). [-]
    models : sequence of str, optional
        Model names; default every registered model. [-]
    validations : sequence of str
        Subset of ``VALIDATIONS``. Leave-one-out needs at least three measured
        support forces (an identified model must keep two); with fewer it is
        dropped and ``warnings`` says so. [-]
    options : mapping of model name to option mapping, optional
        Options passed to each model. [-]
    forces_N : sequence of float, optional
        Score only these measured support forces (default all); the
        leave-one-out training sets still hold every other measured column. [N]
    intervals : bool
        Also compute every prediction's 95 % interval
        (:func:`sle_models.intervals.predict_with_interval`) and its coverage
        (``interval_points``, :meth:`BenchmarkResult.coverage`). [-]
    uncertainty : sle_models.intervals.InputUncertainty, optional
        Input uncertainty of the physics models (with ``intervals``). [-]

    Raises
    ------
    InvalidParameterError
        No measurements, measured positions missing from the case, unknown validation.
    """
    measured = case.measured_sle
    if measured is None:
        raise InvalidParameterError("run_benchmark: the case has no measured_sle to score against")
    models = list(models) if models is not None else available_sle_models()
    specs = [sle_model_spec(m) for m in models]  # raises UnknownModelError listing names
    bad = [v for v in validations if v not in VALIDATIONS]
    if bad or not validations:
        raise InvalidParameterError(f"validations must be a non-empty subset of {', '.join(VALIDATIONS)}, got {bad}")
    warnings = []
    validations = list(validations)
    if "leave-one-out" in validations and measured.forces_N.size < MIN_FORCES_LEAVE_ONE_OUT:
        validations.remove("leave-one-out")
        warnings.append(leave_one_out_impossible(measured))
        if not validations:
            raise InvalidParameterError(warnings[-1])
    options = dict(options or {})
    forces = measured.forces_N if forces_N is None else np.array(forces_N, dtype=float).reshape(-1)
    missing = [f for f in forces if f not in measured.forces_N]
    if missing:
        raise InvalidParameterError(f"run_benchmark: no measurements at {', '.join(f'{f:g}' for f in missing)} N")
    order = np.argsort(case.x_mm)
    x = case.x_mm[order]
    rows_at = {float(force): _prediction_rows(x, measured.column(force)[0], force) for force in forces}
    score_rows, point_frames, interval_frames = [], [], []
    refused: dict[tuple[str, str], list[str]] = {}
    if intervals:
        from sle_models.intervals import physics_residuals_mm, predict_with_interval
    for spec in specs:
        identified = "measured_sle" in spec.requires
        residuals = None
        if intervals and not identified:  # the discrepancy band's calibration points, every force once
            try:
                residuals, _ = physics_residuals_mm(spec.name, case, options=options.get(spec.name), by_force=True)
            except (FitError, InvalidParameterError):
                residuals = None
        for validation in validations:
            for force in forces:
                training = training_case(case, force, validation, identified)
                try:
                    if intervals:
                        calibration = None if residuals is None else np.concatenate(
                            [r for f, r in residuals.items() if validation == "in-sample" or f != float(force)])
                        pred = predict_with_interval(spec.name, training, float(force),
                                                     options=options.get(spec.name), uncertainty=uncertainty,
                                                     residuals_mm=calibration)
                    else:
                        pred = predict_sle(spec.name, training, float(force), options=options.get(spec.name))
                except (FitError, InvalidParameterError) as exc:
                    # a model whose assumptions the table breaks (e.g. NPM where SLE <= 0) is not
                    # scored there; the reason is reported, never a number
                    refused.setdefault((spec.name, str(exc)), []).append(f"{validation} {force:g} N")
                    continue
                xm, sle = measured.column(force)
                take = order[rows_at[float(force)]]
                predicted = pred.sle_mm[take]
                error = predicted - sle
                score_rows.append({"model": spec.name, "validation": validation,
                                   "support_force_N": float(force), **score_errors(error)})
                point_frames.append(pd.DataFrame({
                    "model": spec.name, "validation": validation, "support_force_N": float(force), "x_mm": xm,
                    "measured_mm": sle, "predicted_mm": predicted, "error_mm": error,
                    "stiffness_N_per_mm": pred.stiffness_N_per_mm[take],
                    "cutting_force_N": pred.cutting_force_N[take]}))
                if intervals:
                    low, high = pred.sle_low_mm[take], pred.sle_high_mm[take]
                    interval_frames.append(pd.DataFrame({
                        "model": spec.name, "validation": validation, "support_force_N": float(force),
                        "x_mm": xm, "measured_mm": sle, "predicted_mm": predicted, "sle_low_mm": low,
                        "sle_high_mm": high, "inside": (sle >= low - EDGE_MM) & (sle <= high + EDGE_MM),
                        "interval": pred.interval}))
    warnings += [f"{model} not scored ({', '.join(where)}): {why}" for (model, why), where in refused.items()]
    if not point_frames:
        raise InvalidParameterError("run_benchmark: no model could be scored: " + "; ".join(warnings))
    settings = {"scenario": {"tool": repr(case.tool), "cut": repr(case.cut),
                             "coefficients": case.coefficients.as_dict()},
                "stiffness": None if case.stiffness is None else case.stiffness.describe(),
                "measured": measured.source, "y_mm": case.y_mm, "options": {k: dict(v) for k, v in options.items()}}
    return BenchmarkResult(forces_N=tuple(float(f) for f in forces), validations=tuple(validations),
                           scores=pd.DataFrame(score_rows, columns=SCORE_COLUMNS),
                           points=pd.concat(point_frames, ignore_index=True),
                           identified_models=tuple(s.name for s in specs if "measured_sle" in s.requires),
                           settings=settings, warnings=tuple(warnings),
                           interval_points=pd.concat(interval_frames, ignore_index=True) if intervals else None)


def leave_one_out_impossible(measured) -> str:
    """The sentence saying why leave-one-support-force-out cannot be scored."""
    n = measured.forces_N.size
    return (f"leave-one-out is impossible: the measured table ({measured.source or 'measured SLE'}) has "
            f"{n} support force(s) ({', '.join(f'{f:g}' for f in measured.forces_N)} N); holding one out must "
            f"leave an identified model at least two, so it needs >= {MIN_FORCES_LEAVE_ONE_OUT} "
            f"(only in-sample scores are given)")


def _prediction_rows(x_sorted: np.ndarray, x_measured: np.ndarray, force: float) -> np.ndarray:
    """Index into the sorted case positions of every measured row (repeats map to the same position)."""
    idx = np.clip(np.searchsorted(x_sorted, x_measured), 0, x_sorted.size - 1)
    left = np.clip(idx - 1, 0, x_sorted.size - 1)
    idx = np.where(np.abs(x_sorted[left] - x_measured) < np.abs(x_sorted[idx] - x_measured), left, idx)
    off = np.abs(x_sorted[idx] - x_measured) > 1e-6 * max(1.0, float(np.max(np.abs(x_sorted))))
    if np.any(off):
        raise InvalidParameterError(
            f"run_benchmark: the case positions must include every measured position; at {force:g} N the "
            f"table has x = {x_measured[off][0]:g} mm, which the case lacks")
    return idx


def compare_with_d2(result: BenchmarkResult, d2_table: pd.DataFrame | None = None) -> pd.DataFrame:
    """Our in-sample ``max_signed_mm`` beside D.2 Table 2 (static, frequency, hybrid at 0/120/280 N).

    Parameters
    ----------
    result : BenchmarkResult
    d2_table : DataFrame, optional
        Columns model, support_force_N, max_error_mm; default
        ``calibration_data`` table ``max_error_d2``. [mm]

    Returns
    -------
    DataFrame
        model, support_force_N, d2_max_error_mm, max_signed_mm, difference_mm.
    """
    if d2_table is None:
        import calibration_data

        d2_table, _ = calibration_data.load_table("max_error_d2")
    ours = result.scores[result.scores.validation == "in-sample"][["model", "support_force_N", "max_signed_mm"]]
    merged = d2_table.rename(columns={"max_error_mm": "d2_max_error_mm"}).merge(
        ours, on=["model", "support_force_N"], how="left")
    merged["difference_mm"] = merged["max_signed_mm"] - merged["d2_max_error_mm"]
    return merged[["model", "support_force_N", "d2_max_error_mm", "max_signed_mm", "difference_mm"]]


def _improvement_pct(result: BenchmarkResult, model: str, reference: str, validation: str) -> float:
    """Mean over the bar-chart forces of 1 - max|e|(model)/max|e|(reference), in %."""
    s = result.scores[result.scores.validation == validation].set_index(["model", "support_force_N"]).max_abs_mm
    ratios = [1.0 - s[(model, f)] / s[(reference, f)] for f in THESIS_BAR_FORCES_N
              if (model, f) in s.index and (reference, f) in s.index]
    return 100.0 * float(np.mean(ratios)) if ratios else float("nan")


def thesis_claims(result: BenchmarkResult) -> pd.DataFrame:
    """The thesis's statements about the benchmark beside our numbers (in-sample and leave-one-out).

    Rows: EPM maximum discrepancy range over 0-280 N (thesis 0.028-0.055 mm,
    overestimate); NPM and NPM-m improvement over EPM on the 0/120/280 N
    maxima (thesis 62 % and 56 %); the best model (thesis: NPM, NPM-m second).
    """
    rows = []
    for validation in result.validations:
        sc = result.scores[result.scores.validation == validation]
        epm = sc[sc.model == "epm"]
        if not epm.empty:
            rows.append({"claim": "EPM max discrepancy range over 0-280 N [mm]", "thesis": "0.028 to 0.055 (overestimates)",
                         "validation": validation,
                         "ours": f"{epm.max_abs_mm.min():.3f} to {epm.max_abs_mm.max():.3f} "
                                 f"(signed {epm.max_signed_mm.min():+.3f} to {epm.max_signed_mm.max():+.3f})"})
        for model, thesis in (("npm", "62"), ("npm-m", "56")):
            if model in set(sc.model) and "epm" in set(sc.model):
                rows.append({"claim": f"{model} improvement over EPM, mean of 0/120/280 N maxima [%]",
                             "thesis": thesis, "validation": validation,
                             "ours": f"{_improvement_pct(result, model, 'epm', validation):.0f}"})
        bar = sc[sc.support_force_N.isin(THESIS_BAR_FORCES_N)].groupby("model", sort=False).max_abs_mm.mean()
        # ties (frequency and hybrid agree to rounding on this table) keep the registry's order, on every
        # machine: a stable sort of the values rounded well below the printed digits
        ranking = ", ".join(f"{m} {bar[m]:.3f}" for m in bar.round(9).sort_values(kind="stable").index)
        rows.append({"claim": "ranking by mean of 0/120/280 N max |error| [mm]", "thesis": "NPM best, NPM-m second",
                     "validation": validation, "ours": ranking})
    return pd.DataFrame(rows, columns=["claim", "thesis", "validation", "ours"])
