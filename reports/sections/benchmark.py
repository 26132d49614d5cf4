"""Section 5: the SLE models against the measured form errors (thesis section 5.2.1.2, paper D.2).

Every registered SLE model (:func:`sle_models.available_sle_models`:
static, frequency, hybrid from paper D.2; EPM, NPM, NPM-m from the thesis)
predicts the SLE at the 12 probing positions of Table 6.3 for each of the
five support forces, through :func:`sle_models.benchmark.run_benchmark`.
Models identified from the measurements (NPM, NPM-m) are scored in-sample,
as the thesis does, and leave-one-out (identified on four support forces,
predicting the fifth). The section shows each model against the measurement
along the wall (Fig 5.8 EPM, 5.13 NPM, 5.15 NPM-m, and the D.2 models), the
maximum discrepancies per support force (Fig 5.9, 5.14, 5.16), Table 6.5
regenerated from Table 6.3 (Fig 5.11/5.12), and compares with D.2 Table 2
and the thesis's claims.
"""

from __future__ import annotations

import numpy as np

from calibration_data.geometry import PROBING_LINE_Y_MM
from reports.content import ReportFigure, ReportTable, SectionResult, slug
from reports.figures import COLORS, WALL_X_LABEL, new_figure
from reports.sections import section_title
from reports.thesis import reported_value, table_source

__all__ = ["build", "benchmark_study"]

KEY = "benchmark"
#: Figure of the thesis that shows each model against the measurements.
_THESIS_FIGURE = {"epm": "Fig 5.8", "npm": "Fig 5.13", "npm-m": "Fig 5.15"}


def benchmark_study(context):
    """The benchmark case, result and NPM identification (memoised)."""
    import sle_models.benchmark as bench
    from sle_models import frf_modes_frame, npm_stiffness_table
    from sle_models.thesis import thesis_case

    def run():
        case = thesis_case()
        result = bench.run_benchmark(case, intervals=True)
        return {"case": case, "result": result, "d2": bench.compare_with_d2(result),
                "claims": bench.thesis_claims(result),
                "npm_table": npm_stiffness_table(case.measured_sle),
                "modes": frf_modes_frame(case.x_mm, case.frf) if case.frf is not None else None}

    return context.memo("benchmark:study", run)


def _figure_name(model: str) -> str:
    thesis = _THESIS_FIGURE.get(model)
    return f"{slug(thesis)}_{slug(model)}_vs_measured" if thesis else f"sle_{slug(model)}_vs_measured"


def _fig_model(points, model, identified):
    fig, axes = new_figure(width_in=7.0, height_in=3.8)
    ax = axes[0, 0]
    sel = points[points.model == model]
    forces = sorted(sel.support_force_N.unique())
    for color, force in zip(COLORS, forces):
        ins = sel[(sel.validation == "in-sample") & (sel.support_force_N == force)].sort_values("x_mm")
        ax.plot(ins.x_mm, ins.measured_mm, ":o", color=color, markersize=3.5, linewidth=1.0)
        ax.plot(ins.x_mm, ins.predicted_mm, "-", color=color, linewidth=1.4,
                label=f"{force:g} N" + (" (unsupported)" if force == 0 else ""))
        if identified:
            loo = sel[(sel.validation == "leave-one-out") & (sel.support_force_N == force)].sort_values("x_mm")
            ax.plot(loo.x_mm, loo.predicted_mm, "--", color=color, linewidth=1.0)
    ax.axhline(0.0, color="black", linewidth=0.5)
    ax.set_xlabel(WALL_X_LABEL)
    ax.set_ylabel("SLE [mm] (> 0 undercut)")
    style = "solid: in-sample, dashed: leave-one-out" if identified else "solid"
    ax.set_title(f"{model}: prediction ({style}) vs measurement (dotted, markers)")
    ax.legend(ncol=len(forces), loc="upper center")
    return fig


def _fig_bars(scores, d2, validations):
    models = list(dict.fromkeys(scores.model))
    forces = sorted(scores.support_force_N.unique())
    fig, axes = new_figure(len(validations), 1, width_in=8.0, height_in=3.0 * len(validations), sharey=True)
    width = 0.8 / len(models)
    for ax, validation in zip(axes[:, 0], validations):
        sc = scores[scores.validation == validation].set_index(["model", "support_force_N"])
        for i, (model, color) in enumerate(zip(models, COLORS)):
            heights = [sc.loc[(model, f), "max_signed_mm"] for f in forces]
            ax.bar(np.arange(len(forces)) + (i - (len(models) - 1) / 2) * width, heights, width,
                   color=color, label=model)
        if validation == "in-sample":
            for i, model in enumerate(models):
                rows = d2[d2.model == model]
                if rows.empty:
                    continue
                xpos = [forces.index(f) + (i - (len(models) - 1) / 2) * width for f in rows.support_force_N]
                ax.plot(xpos, rows.d2_max_error_mm, "k_", markersize=12, markeredgewidth=2,
                        label="D.2 Table 2" if i == 0 else None)
        ax.axhline(0.0, color="black", linewidth=0.6)
        ax.set_xticks(np.arange(len(forces)), [f"{f:g}" for f in forces])
        ax.set_xlabel("support force [N]")
        ax.set_ylabel("max discrepancy, model - measured [mm]")
        ax.set_title(f"{validation}: signed maximum discrepancy per support force (> 0: overestimate)")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside upper center", ncol=len(labels))
    return fig


def _fig_npm_stiffness(context, npm_table):
    import calibration_data

    printed, _ = calibration_data.load_table("stiffness_analytical")
    measured_map = context.stiffness_map("measured")
    fig, axes = new_figure(width_in=7.0, height_in=3.8)
    ax = axes[0, 0]
    for color, (force, group) in zip(COLORS, npm_table.groupby("support_force_N")):
        ax.plot(group.x_mm, group.stiffness_N_per_mm, "-", color=color, label=f"{force:g} N (ours)")
        pts = printed[printed.support_force_N == force]
        ax.plot(pts.x_mm, pts.stiffness_N_per_mm, "x", color=color, markersize=6)
    xs = np.linspace(-230.0, -10.0, 100)
    ax.plot(xs, measured_map.stiffness_N_per_mm(xs, np.full_like(xs, PROBING_LINE_Y_MM)), "k--", linewidth=1.2,
            label="measured k0 (parabola, Fig 5.11)")
    ax.set_yscale("log")
    ax.set_xlabel(WALL_X_LABEL)
    ax.set_ylabel("identified stiffness k_s [N/mm]")
    ax.set_title("NPM stiffness per support force, regenerated (lines) vs Table 6.5 (x)")
    ax.legend(ncol=2, fontsize=7)
    return fig


def _npm_table(npm_table):
    import calibration_data

    printed, _ = calibration_data.load_table("stiffness_analytical")
    merged = npm_table.merge(printed.rename(columns={"stiffness_N_per_mm": "table_6_5_N_per_mm"}),
                             on=["x_mm", "support_force_N"], how="left")
    merged["difference_N_per_mm"] = merged["stiffness_N_per_mm"] - merged["table_6_5_N_per_mm"]
    return merged


def build(context) -> SectionResult:
    """Model-vs-measurement figures, discrepancy bars, score tables, D.2 and thesis comparisons."""
    study = benchmark_study(context)
    result = study["result"]
    points, scores = result.points, result.scores
    identified = set(result.identified_models)
    measured_src = f"sle_measured: {table_source('sle_measured')}"
    models = list(dict.fromkeys(scores.model))
    figures = []
    for model in models:
        thesis = _THESIS_FIGURE.get(model)
        figures.append(ReportFigure(
            name=_figure_name(model), figure=_fig_model(points, model, model in identified),
            source=f"{measured_src}, measured; model sle_models '{model}' on the Table 3.4 cut with the "
                   "measured stiffness parabola" + ("; FRFs from the plate FE scaled to it" if model in
                                                     ("frequency", "hybrid") else ""),
            caption=f"SLE along the wall predicted by {model} against the measured SLE at the five support "
                    "forces" + (f", like thesis {thesis}" if thesis else "") +
                    ("; dashed: identified without the support force it predicts (leave-one-out)"
                     if model in identified else "")))
    figures.append(ReportFigure(
        name="fig_5_9_5_14_5_16_max_discrepancy", figure=_fig_bars(scores, study["d2"], result.validations),
        source=f"{measured_src}, measured; models: {', '.join(models)}; D.2 Table 2 "
               f"({table_source('max_error_d2')})",
        caption="Signed maximum discrepancy (prediction - measurement, largest |value| over the 12 points) per "
                "support force and model, in-sample (as the thesis's Fig 5.9, 5.14, 5.16, which show 0, 120, "
                "280 N) and leave-one-out; black bars: D.2 Table 2"))
    npm_table = _npm_table(study["npm_table"])
    figures.append(ReportFigure(
        name="fig_5_12_npm_stiffness", figure=_fig_npm_stiffness(context, study["npm_table"]),
        source=f"{measured_src}; printed {table_source('stiffness_analytical')}; sle_models.npm_stiffness_table",
        caption="Static stiffness identified from the measured SLE per support force, k_s = "
                f"({reported_value('table_6_5_cutting_force'):g} N - Fs) / SLE_fit(x) (what Table 6.5 shows), against the printed Table 6.5 and the measured unsupported "
                "stiffness (Fig 5.11, 5.12)"))
    overall = result.overall()
    best_rms = result.best("leave-one-out", "rms_mm")
    best_max = result.best("leave-one-out", "max_abs_mm")
    tables = [
        ReportTable(name="benchmark_interval_coverage", frame=result.coverage(),
                    caption="Intervals and their coverage over all scored points (n_inside / n_points; a point "
                            "without an interval counts as outside): identified models group jackknife+ "
                            "(Barber et al. 2021), physics models a discrepancy band calibrated on the training "
                            "forces' measured points; 'label' is 95 % only where the leave-one-out coverage "
                            "is >= 90 %", source="sle_models.benchmark.BenchmarkResult.coverage"),
        ReportTable(name="benchmark_overall", frame=overall,
                    caption="Every model over all five support forces: largest |error|, mean of the per-force "
                            "maxima, mean signed error and RMS, in-sample and leave-one-out",
                    source=f"{measured_src}; sle_models.benchmark"),
        ReportTable(name="benchmark_scores", frame=scores,
                    caption="Full score table: per model, validation and support force, the maximum |error|, the "
                            "signed maximum, the mean and the RMS of prediction - measurement",
                    source=f"{measured_src}; sle_models.benchmark"),
        ReportTable(name="benchmark_vs_d2_table_2", frame=study["d2"],
                    caption="Our in-sample signed maximum discrepancy next to paper D.2 Table 2",
                    source=f"{table_source('max_error_d2')}; sle_models.benchmark.compare_with_d2"),
        ReportTable(name="benchmark_thesis_claims", frame=study["claims"],
                    caption="The thesis's statements about the benchmark (section 5.2.1.2) beside our numbers",
                    source="thesis section 5.2.1.2 (Fig 5.8, 5.14, 5.16); sle_models.benchmark.thesis_claims"),
        ReportTable(name="npm_table_6_5_regenerated", frame=npm_table,
                    caption="Table 6.5 regenerated from Table 6.3: identified stiffness, the parabola it comes "
                            "from, the printed value and the difference",
                    source=f"{measured_src}; {table_source('stiffness_analytical')}"),
        ReportTable(name="benchmark_points", frame=points,
                    caption="Every prediction and measurement point of the benchmark",
                    source=f"{measured_src}; sle_models.benchmark"),
    ]
    if study["modes"] is not None:
        tables.append(ReportTable(
            name="frf_modal_parameters", frame=study["modes"],
            caption="Modal parameters of the FRFs the frequency-domain and hybrid models use at each probing "
                    "point (plate FE, Rayleigh damping of App. B.4, static limit scaled to the measured "
                    "stiffness; the thesis's tap-test FRFs are not tabulated)",
            source="stiffness plate FE via sle_models.thesis.thesis_frfs / frf_modes_frame"))
    notes = _notes(result, overall, study, best_rms, best_max, npm_table)
    summary = {
        "best_out_of_sample_rms": best_rms, "best_out_of_sample_max_abs": best_max,
        "best_in_sample_rms": result.best("in-sample", "rms_mm"),
        "overall": overall.to_dict(orient="records"),
        "results": scores.to_dict(orient="records"),
        "table_6_5_max_abs_difference_N_per_mm": float(np.nanmax(np.abs(npm_table["difference_N_per_mm"]))),
        **_ranking(overall, result.identified_models),
        "measurements": int(len(points.drop_duplicates(["support_force_N", "x_mm"]))),
        "coverage": result.coverage().to_dict(orient="records"),
    }
    return SectionResult(
        key=KEY, title=section_title(KEY),
        intro="Each SLE model against the measured Table 6.3 (12 points between X_w = -230 and -10 mm, support "
              "forces 0, 60, 120, 200, 280 N; Table 3.4 cut). Discrepancy = prediction - measurement (> 0: the "
              "model overestimates the undercut). Models identified from the measurements are also scored out "
              "of sample: leave one support force out, identify on the other four, predict the held-out one.",
        answer=_answer(summary),
        undecided=_undecided(scores, summary),
        figures=tuple(figures), tables=tuple(tables), notes=tuple(notes), summary=summary)


def _ranking(overall, identified) -> dict:
    """The leave-one-out RMS ranking: best, runner-up, and the best model's in-sample RMS. [mm]"""
    loo = overall[overall["validation"] == "leave-one-out"].sort_values("rms_mm", kind="stable")
    ins = overall[overall["validation"] == "in-sample"].set_index("model")["rms_mm"]
    best, second = loo.iloc[0], loo.iloc[1] if len(loo) > 1 else None
    return {
        "best_out_of_sample_rms_mm": float(best["rms_mm"]),
        "best_in_sample_rms_of_best_mm": float(ins[best["model"]]),
        "runner_up_out_of_sample": None if second is None else str(second["model"]),
        "runner_up_out_of_sample_rms_mm": None if second is None else float(second["rms_mm"]),
        "identified_models": list(identified),
    }


def _answer(summary) -> str:
    best, rms = summary["best_out_of_sample_rms"], summary["best_out_of_sample_rms_mm"]
    text = (f"{best} predicts the measured form error best out of sample: RMS {rms:.4f} mm with each support force "
            f"held out (in sample {summary['best_in_sample_rms_of_best_mm']:.4f} mm)")
    if summary["runner_up_out_of_sample"]:
        text += (f"; next {summary['runner_up_out_of_sample']} at "
                 f"{summary['runner_up_out_of_sample_rms_mm']:.4f} mm")
    cov = {r["model"]: r for r in summary["coverage"] if r["validation"] == "leave-one-out"}
    row = cov.get(best)
    if row is None or not row["n_with_interval"]:
        return text + f"; {best} gives no interval ({summary['measurements']} measured values)."
    kind = ("jackknife+ over the support forces" if best in summary["identified_models"]
            else "discrepancy band calibrated on the measured table")
    return (text + f". Its interval ({kind}) is {row['label']}: "
            f"{row['n_inside']} of {row['n_points']} held-out points inside, mean half-width "
            f"{1e3 * row['mean_halfwidth_mm']:.0f} um.")


def _undecided(scores, summary) -> tuple:
    """Whether the best model beats the runner-up on every held-out support force (a fold-by-fold count)."""
    second = summary["runner_up_out_of_sample"]
    if second is None:
        return ()
    loo = scores[scores["validation"] == "leave-one-out"].pivot(index="support_force_N", columns="model",
                                                                   values="rms_mm")
    best = summary["best_out_of_sample_rms"]
    wins = int((loo[best] < loo[second]).sum())
    if wins == len(loo):
        return ()
    return (f"Whether {best} or {second} predicts better out of sample: {best} wins on {wins} of the {len(loo)} "
            "held-out support forces only.",)


def _notes(result, overall, study, best_rms, best_max, npm_table):
    o = overall.set_index(["model", "validation"])
    notes = [
        f"Best model out of sample: {best_rms} by RMS error "
        f"({o.loc[(best_rms, 'leave-one-out'), 'rms_mm']:.4f} mm) and {best_max} by the largest |error| "
        f"({o.loc[(best_max, 'leave-one-out'), 'max_abs_mm']:.4f} mm). In sample the best is "
        f"{result.best('in-sample', 'rms_mm')} (RMS {o.loc[(result.best('in-sample', 'rms_mm'), 'in-sample'), 'rms_mm']:.4f} mm).",
    ]
    for model in result.identified_models:
        ins, loo = o.loc[(model, "in-sample")], o.loc[(model, "leave-one-out")]
        notes.append(f"{model}: RMS {ins['rms_mm']:.4f} mm in sample but {loo['rms_mm']:.4f} mm leave-one-out "
                     f"(largest |error| {ins['max_abs_mm']:.4f} -> {loo['max_abs_mm']:.4f} mm): scored on the data "
                     "it was identified from, as the thesis does, it looks better than it predicts.")
    claims = study["claims"]
    for row in claims.itertuples():
        notes.append(f"Thesis: {row.claim} = {row.thesis}; ours ({row.validation}): {row.ours}.")
    d2 = study["d2"].dropna(subset=["max_signed_mm"])
    if not d2.empty:
        worst = d2.loc[d2["difference_mm"].abs().idxmax()]
        notes.append(
            f"D.2 Table 2: our in-sample signed maxima differ from D.2's by up to {abs(worst['difference_mm']):.3f} mm "
            f"({worst['model']} at {worst['support_force_N']:g} N). D.2 used tap-test FRFs measured on the wall "
            "(App. C.5), and 0.1 mm/tooth; our frequency-domain and hybrid models use FE "
            "plate FRFs scaled to the measured static stiffness (modal parameters in the table below) at the "
            "thesis's 0.107 mm/tooth, so their dynamic part is a model, not a measurement.")
    notes.append(f"Table 6.5 is regenerated from Table 6.3 as ({reported_value('table_6_5_cutting_force'):g} N - Fs)"
                 "/SLE_fit(x) to within "
                 f"{np.nanmax(np.abs(npm_table['difference_N_per_mm'])):.3g} N/mm; Eq 5.10 as printed, "
                 "k_s = Fc/(Fs/k0 + SLE), does not produce it "
                 f"(section {section_title('notes').split('.')[0]}).")
    return notes
