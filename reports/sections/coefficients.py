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

from reports.content import ReportFigure, ReportTable, SectionResult
from reports.context import require
from reports.figures import COLORS, new_figure
from reports.sections import section_title
from reports.thesis import table_source

__all__ = ["build", "fit_shipped_recordings"]

KEY = "coefficients"
_NAMES = ("Ktc", "Krc", "Kac", "Kte", "Kre", "Kae")
_TRUTH_COLUMNS = {"Ktc": "Ktc_N_per_mm2", "Krc": "Krc_N_per_mm2", "Kac": "Kac_N_per_mm2",
                  "Kte": "Kte_N_per_mm", "Kre": "Kre_N_per_mm", "Kae": "Kae_N_per_mm"}
_UNITS = {"Ktc": "N/mm^2", "Krc": "N/mm^2", "Kac": "N/mm^2", "Kte": "N/mm", "Kre": "N/mm", "Kae": "N/mm"}


def fit_shipped_recordings(context):
    """Fits of the shipped trial table: (fits, averages), the pipeline of ``thinwall fit --example``."""
    import calibration_data

    read_trial_table, read_recording, average_trial, fit = require(
        "forcecoef", "read_trial_table", "read_recording", "average_trial", "fit")

    def run():
        table = calibration_data.recordings_path() / "trials.csv"
        trials = read_trial_table(table)
        averages = [average_trial(trial, read_recording(trial.file)[0]) for trial in trials]
        return fit(averages), averages

    return context.memo("coefficients:fit", run)


def _figure(fits):
    n = len(fits)
    ncols = 2 if n > 1 else 1
    nrows = (n + ncols - 1) // ncols
    fig, axes = new_figure(nrows, ncols, width_in=8.0, height_in=2.9 * nrows, sharex=True)
    for ax, result in zip(axes.flat, fits):
        d = result.diagnostics
        feeds = np.asarray(d.feeds_mm_per_tooth)
        line_c = np.linspace(0.0, feeds.max() * 1.05, 50)
        for i, (axis, color) in enumerate(zip(("Fx", "Fy", "Fz"), COLORS)):
            ax.plot(feeds, d.mean_forces_N[:, i], "o", color=color, markersize=4)
            ax.plot(line_c, d.intercept_N[i] + d.slope_N_per_mm[i] * line_c, "-", color=color,
                    linewidth=1.0)
        ax.axhline(0.0, color="black", linewidth=0.5)
        ax.set_title(f"{result.rpm:g} rpm (group {result.group})")
        ax.set_xlabel("feed per tooth c [mm]")
        ax.set_ylabel("mean force on the tool [N]")
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=c, marker="o", markersize=4, label=f"{axis}: recording means (o), fitted line")
               for axis, c in zip(("Fx", "Fy", "Fz"), COLORS)]
    fig.legend(handles=handles, loc="outside upper center", ncol=3)
    return fig


def _coefficient_table(fits, truth):
    rows = []
    for result in fits:
        coeffs = result.coefficients.as_dict()
        ci = result.diagnostics.ci95
        match = truth[truth["rpm"] == result.rpm] if result.rpm is not None else truth.iloc[0:0]
        for name in _NAMES:
            true = float(match[_TRUTH_COLUMNS[name]].iloc[0]) if len(match) else float("nan")
            value = float(coeffs[name])
            low, high = ci.get(name, (float("nan"), float("nan")))
            rows.append({"rpm": result.rpm, "coefficient": name, "unit": _UNITS[name], "fitted": value,
                         "ci95_low": low, "ci95_high": high, "table_3_3": true,
                         "error": value - true,
                         "error_pct": 100.0 * (value - true) / abs(true) if true else float("nan"),
                         "truth_in_ci95": bool(low <= true <= high) if np.isfinite(true) else None})
    return pd.DataFrame(rows)


def _trial_table(fits):
    rows = []
    for result in fits:
        d = result.diagnostics
        for k, file in enumerate(d.files):
            window = d.windows_s[k]
            rows.append({"rpm": result.rpm, "file": file.rsplit("/", 1)[-1],
                         "feed_mm_per_tooth": d.feeds_mm_per_tooth[k],
                         "Fx_mean_N": d.mean_forces_N[k, 0], "Fy_mean_N": d.mean_forces_N[k, 1],
                         "Fz_mean_N": d.mean_forces_N[k, 2], "Fx_residual_N": d.residuals_N[k, 0],
                         "Fy_residual_N": d.residuals_N[k, 1], "Fz_residual_N": d.residuals_N[k, 2],
                         "window_start_s": window[0], "window_end_s": window[1],
                         "revolutions": d.revolutions[k]})
    return pd.DataFrame(rows)


def build(context) -> SectionResult:
    """Fit the shipped recordings, plot Fig 3.3, compare with Table 3.3."""
    import calibration_data

    fits, _averages = fit_shipped_recordings(context)
    meta = calibration_data.table_metadata("example_recordings")
    truth, _ = calibration_data.load_table("coefficients_face")
    coefficients = _coefficient_table(fits, truth)
    warnings = [w for result in fits for w in result.warnings]
    label = "SYNTHETIC recordings" if meta["synthetic"] else "recordings"
    source = (f"{label} calibration_data/recordings/trials.csv ({meta['source']}); "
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
        ReportTable(name="trial_averages", frame=_trial_table(fits),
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
        name="fig_3_3_coefficient_fits", figure=_figure(fits), source=source,
        caption="Whole-revolution mean forces on the tool against feed per tooth, one panel per spindle "
                "speed, with the least-squares lines whose slopes and intercepts give Kc and Ke (like "
                "thesis Fig 3.3, which shows 1300 rpm)")
    return SectionResult(
        key=KEY, title=section_title(KEY),
        intro="Cutting-force coefficients identified from the shipped dynamometer recordings of full-slot "
              "trials (3-flute D12 tool, helix 35 deg, a = 2 mm, four feeds at four spindle speeds), by "
              "Altintas' average-force method as in thesis section 3.2.2.2.",
        figures=(figure,), tables=tables, notes=tuple(notes), summary=summary)
