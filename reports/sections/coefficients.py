"""Section 1: cutting-force coefficients fitted from the shipped recordings (like thesis Fig 3.3).

The shipped dynamometer recordings (``calibration_data.recordings_path()``,
listed in its ``trials.csv``) are SYNTHETIC: simulated by
``scripts/make_example_recordings.py`` from the Table 3.3 coefficients with
noise, runout, drift, entry/exit transients and misaligned dynamometer axes.
This section runs the same pipeline as ``thinwall fit --example`` through
forcecoef's public API (trial table -> recordings -> whole-revolution
averages -> linear regression on feed, thesis section 3.2.2.2), plots the
averages with the fitted lines and compares the coefficients with the
Table 3.3 values that generated the data.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from reports.coefficient_figure import coefficient_fit_figure
from reports.content import ReportFigure, ReportTable, SectionResult
from reports.sections import section_title
from reports.citations import cite
from reports.thesis import table_source

__all__ = ["build", "fit_shipped_recordings"]

KEY = "coefficients"
_TRUTH_COLUMNS = {"Ktc": "Ktc_N_per_mm2", "Krc": "Krc_N_per_mm2", "Kac": "Kac_N_per_mm2",
                  "Kte": "Kte_N_per_mm", "Kre": "Kre_N_per_mm", "Kae": "Kae_N_per_mm"}


def fit_shipped_recordings(context):
    """The fit of the shipped trial table (a ``forcecoef.TrialTableFit``), as ``thinwall fit --example``."""
    import calibration_data
    from forcecoef import fit_trial_table

    return context.memo("coefficients:fit", lambda: fit_trial_table(
        calibration_data.recordings_path() / "trials.csv"))


def _coefficient_table(result, truth):
    frame = result.to_frame().rename(columns={"value": "fitted"}).drop(columns="group")
    true = []
    for rpm, name in zip(frame["rpm"], frame["coefficient"]):
        match = truth[truth["rpm"] == rpm] if rpm is not None else truth.iloc[0:0]
        true.append(float(match[_TRUTH_COLUMNS[name]].iloc[0]) if len(match) else float("nan"))
    true = np.array(true)
    frame["table_3_3"] = true
    frame["error"] = frame["fitted"] - true
    with np.errstate(divide="ignore", invalid="ignore"):
        frame["error_pct"] = np.where(true != 0, 100.0 * frame["error"] / np.abs(true), np.nan)
    frame["truth_in_ci95"] = [bool(lo <= t <= hi) if np.isfinite(t) else None
                              for lo, hi, t in zip(frame["ci95_low"], frame["ci95_high"], true)]
    return frame


def _trial_table(result):
    frame = result.trials_frame()
    frame["file"] = [f.rsplit("/", 1)[-1] for f in frame["file"]]
    axes = ("Fx", "Fy", "Fz")
    frame = frame.rename(columns={f"{kind}_{a}_N": f"{a}_{kind}_N" for a in axes
                                  for kind in ("mean", "residual")})
    return frame[["rpm", "file", "feed_mm_per_tooth"] + [f"{a}_mean_N" for a in axes]
                 + [f"{a}_residual_N" for a in axes]
                 + ["window_start_s", "window_end_s", "revolutions"]]


def build(context) -> SectionResult:
    """Fit the shipped recordings, plot Fig 3.3, compare with Table 3.3."""
    import calibration_data

    result = fit_shipped_recordings(context)
    fits = result.fits
    meta = calibration_data.table_metadata("example_recordings")
    truth, _ = calibration_data.load_table("coefficients_face")
    coefficients = _coefficient_table(result, truth)
    warnings = list(result.warnings)
    label = "SYNTHETIC recordings" if meta["synthetic"] else "recordings"
    source = (f"{label} calibration_data/recordings/trials.csv ({cite(meta['source'])}); "
              f"truth {table_source('coefficients_face')}")
    r2 = pd.DataFrame([{"rpm": r.rpm, "group": r.group, "trials": len(r.diagnostics.files),
                        "R2_Fx": r.diagnostics.r2[0], "R2_Fy": r.diagnostics.r2[1], "R2_Fz": r.diagnostics.r2[2],
                        "warnings": "; ".join(r.warnings) or "none"} for r in fits])
    tables = (
        ReportTable(name="fitted_coefficients", frame=coefficients,
                    caption="Fitted cutting-force coefficients with 95 % intervals next to the Table 3.3 "
                            "values that generated the synthetic recordings", source=source),
        ReportTable(name="fit_quality", frame=r2, digits=7,
                    caption="Linearity of the mean forces in feed per spindle speed (R^2 per axis) and "
                            "the fit's warnings", source=source),
        ReportTable(name="trial_averages", frame=_trial_table(result),
                    caption="Whole-revolution mean force on the tool of every trial, its residual from "
                            "the fitted line and the averaging window", source=source),
    )
    worst = coefficients.loc[coefficients["error_pct"].abs().idxmax()]
    notes = [
        f"{label.upper()}: the recordings are not measurements. They were simulated with thinwall's "
        "own force model from the Table 3.3 coefficients, so this section checks the identification "
        "pipeline (file reading, axis mapping, steady-window detection, whole-revolution averaging, "
        "regression), not the thesis's experiments.",
        f"Largest relative error: {worst['coefficient']} at {worst['rpm']:g} rpm, "
        f"{worst['error_pct']:+.2f} % ({worst['fitted']:.4g} vs {worst['table_3_3']:.4g} {worst['unit']}); "
        f"{int(coefficients['truth_in_ci95'].sum())} of {len(coefficients)} Table 3.3 values lie inside "
        "the fitted 95 % intervals.",
        "Fit warnings: " + ("; ".join(warnings) if warnings else "none (every axis linear in feed, "
                            "R^2 >= 0.95, no significant curvature)."),
    ]
    summary = {
        "synthetic": bool(meta["synthetic"]),
        "groups": [r.group for r in fits],
        "max_abs_error_pct": float(coefficients["error_pct"].abs().max()),
        "truth_in_ci95": int(coefficients["truth_in_ci95"].sum()),
        "coefficients": {f"{r.rpm:g}": {k: float(v) for k, v in r.coefficients.as_dict().items()} for r in fits},
        "warnings": warnings,
    }
    figure = ReportFigure(
        name="fig_3_3_coefficient_fits", figure=coefficient_fit_figure(result), source=source,
        caption="Whole-revolution mean forces on the tool against feed per tooth, one panel per spindle "
                "speed, with the least-squares lines whose slopes and intercepts give Kc and Ke (like "
                "thesis Fig 3.3, which shows 1300 rpm)")
    return SectionResult(
        key=KEY, title=section_title(KEY),
        intro="Cutting-force coefficients identified from the shipped dynamometer recordings of full-slot "
              "trials (3-flute D12 tool, helix 35 deg, a = 2 mm, four feeds at four spindle speeds), by "
              "Altintas' average-force method as in thesis section 3.2.2.2.",
        answer=(f"The average-force fit recovers every Table 3.3 coefficient within "
                f"{summary['max_abs_error_pct']:.1f} % ({summary['truth_in_ci95']} of {len(coefficients)} true "
                f"values inside the 95 % intervals) from {label}"
                + (", which checks the pipeline, not the thesis's experiments." if meta["synthetic"] else ".")),
        undecided=(("Whether the thesis's Table 3.3 coefficients are right: the shipped dynamometer recordings are "
                    "synthetic (made from those coefficients), so the fit can only check itself.",)
                   if meta["synthetic"] else ()),
        figures=(figure,), tables=tables, notes=tuple(notes), summary=summary)
