"""Section 6: support-robot controllers in face milling (issue 5; thesis section 4.3, Tables 4.3-4.5).

The tables come from :mod:`controllers.studies` (the same as ``thinwall
control sweep NAME``): every study runs the thesis's controllers (none, FMM,
TCM, FCM) and the three beyond the thesis (gain-scheduled FMM, TCM with
feedforward, the feedforward planner) and carries the thesis's numbers in
``thesis_*`` columns. This section puts the thesis's Tables 4.3, 4.4 and 4.5
side by side with ours in the thesis's layout, and draws the figures of
section 4.3 from a few passes re-run for their histories
(:mod:`reports.sections.controller_runs`): the position errors (Fig 4.13),
Case 1 and Case 2 (Fig 4.15-4.18), the stiffness multiples (Fig 4.20, 4.21),
the support force on the complex paths (Fig 6.4, 6.5) and the cutting force
at the radial immersion where FMM loses contact (Fig 4.23).
"""

from __future__ import annotations

import matplotlib.ticker
import numpy as np
import pandas as pd

from reports.content import ReportFigure, ReportTable, SectionResult
from reports.figures import COLORS, WALL_X_LABEL, new_figure
from reports.sections import controller_runs as runs
from reports.sections import section_title
from reports.thesis import table_source

__all__ = ["build", "STUDY_NAMES"]

KEY = "controllers"
STUDY_NAMES = ("cases", "stiffness", "paths", "immersion", "peripheral", "tuning")
_STYLE = {"none": ("black", "-"), "fmm": (COLORS[0], "-"), "tcm": (COLORS[1], "-"), "tcm-ff": (COLORS[2], "--"),
          "planner": (COLORS[4], ":"), "fmm-gs": (COLORS[3], "--")}


def _period_mean(result, values, mask=None):
    """Mean of a per-sample array over each control period (the signal a 10 ms PLC sees). [its unit]"""
    idx = result.period_index.astype(int)
    w = np.ones(idx.size) if mask is None else mask.astype(float)
    total = np.bincount(idx, weights=w * values)
    count = np.bincount(idx, weights=w)
    with np.errstate(invalid="ignore", divide="ignore"):
        return total / count


def _period_x(result):
    return _period_mean(result, result.x_mm)


def _case2_bounds() -> tuple[float, float]:
    """The range the thesis gives for the Case 2 position error (position_error_cases). [mm]"""
    import calibration_data

    cases, _ = calibration_data.load_parameters("position_error_cases")
    return float(cases["case2"]["min_mm"]), float(cases["case2"]["max_mm"])


def _force_limit_N() -> float:
    import calibration_data

    gains, _ = calibration_data.load_parameters("controller_gains")
    return float(gains["safe_mode"]["force_limit_N"])


# --- figures ----------------------------------------------------------------------------------

def _fig_4_13():
    from controllers.position_error import position_error_case
    fig, axes = new_figure(width_in=7.0, height_in=3.0)
    ax = axes[0, 0]
    s = np.linspace(0.0, 250.0, 501)
    from controllers.position_error import available_cases

    for color, case in zip(COLORS, available_cases()):
        profile = position_error_case(case)
        ax.plot(-250.0 + s, profile.at(s), color=color, label=f"Case {case}: {profile.label}")
    ax.set_xlabel(WALL_X_LABEL)
    ax.set_ylabel("machining-robot position error [mm]")
    ax.set_title("Position errors on the axial depth of cut (like Fig 4.13; < 0 = undercut)")
    ax.legend()
    return fig


def _fig_case(case_runs, case):
    fig, axes = new_figure(3, 1, width_in=7.5, height_in=7.0, sharex=True)
    ax_sle, ax_push, ax_force = axes[:, 0]
    for controller, r in case_runs.items():
        color, style = _STYLE.get(controller, ("gray", "-"))
        x = _period_x(r)
        ax_sle.plot(x, _period_mean(r, r.sle_mm, r.generating), style, color=color, label=controller)
        ax_push.plot(x, _period_mean(r, r.push_mm), style, color=color, label=controller)
        ax_force.plot(x, _period_mean(r, r.support_force_N), style, color=color, label=controller)
    ax_sle.axhline(0.0, color="black", linewidth=0.5)
    ax_sle.set_ylabel("SLE [mm]")
    ax_push.set_ylabel("robot push dz [mm]")
    ax_force.set_ylabel("support force F_s [N]")
    for ax in axes[:, 0]:
        ax.set_xlabel(WALL_X_LABEL)
    ax_sle.set_title(f"Case {case}: form error, push and support force per 10 ms period")
    # above the panels, not on them: the unsupported curve runs along the top of the SLE panel
    fig.legend(*ax_sle.get_legend_handles_labels(), ncol=len(case_runs), loc="outside upper center")
    return fig


def _fig_4_18_closeup(case_runs):
    fig, axes = new_figure(width_in=7.0, height_in=3.0)
    ax = axes[0, 0]
    for controller in ("none", "fmm", "tcm"):
        r = case_runs[controller]
        mask = (r.x_mm >= -125.25) & (r.x_mm <= -124.75)
        color, style = _STYLE[controller]
        ax.plot(r.x_mm[mask], r.cutting_force_N[mask], style, color=color, label=controller, linewidth=1.0)
    ax.set_xlabel(WALL_X_LABEL)
    ax.set_ylabel("cutting force on the tool, Z [N]")
    ax.set_title("Case 2: cutting force between X = -125.25 and -124.75 mm (like Fig 4.18, top left)")
    ax.legend()
    return fig


#: Marker and size per controller in Fig 4.20, so curves that coincide (TCM and TCM with
#: feedforward step alike) stay distinguishable: a large hollow square around a small cross.
_MARKERS = {"fmm": ("o", 4), "tcm": ("s", 8), "fmm-gs": ("^", 5), "tcm-ff": ("x", 5)}


def _fig_4_20(stiffness_table):
    frame = stiffness_table.frame
    fig, axes = new_figure(1, 2, width_in=8.5, height_in=3.3, sharey=True)
    for ax, metric, title in ((axes[0, 0], "rise_time_s", "rise time (10-90 %)"),
                              (axes[0, 1], "settling_time_s", "settling time (2 %)")):
        for controller, rows in frame.groupby("controller", sort=False):
            if not np.isfinite(rows[metric].astype(float)).any():
                continue  # no step response to time (named in the caption), so no legend entry
            color, style = _STYLE.get(controller, ("gray", "-"))
            marker, size = _MARKERS.get(controller, ("o", 4))
            rows = rows.sort_values("stiffness_multiple")
            ax.plot(rows.stiffness_multiple, rows[metric], style, marker=marker, markersize=size, color=color,
                    markerfacecolor="none" if marker in ("s", "D") else color, label=controller)
        thesis = frame.dropna(subset=[f"thesis_{metric}"])
        ax.plot(thesis.stiffness_multiple, thesis[f"thesis_{metric}"], "kx", markersize=8, label="thesis (Fig 4.7/4.10)")
        ax.set_xscale("log")
        multiples = sorted(frame.stiffness_multiple.unique())
        ax.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
        ax.set_xticks(multiples, [f"1/{1 / m:.0f}" if m < 1 else f"{m:g}" for m in multiples])
        ax.set_xlabel("stiffness multiple of the measured profile [-]")
        ax.set_ylabel(f"{title} [s]")
        ax.set_title(f"{title} vs stiffness (like Fig 4.20)")
    axes[0, 1].legend(fontsize=7, loc="best")
    return fig


def _untimed_controllers(stiffness_table) -> list[str]:
    """Controllers of the stiffness study with no finite rise or settling time (nothing to draw)."""
    frame = stiffness_table.frame
    return [str(c) for c, rows in frame.groupby("controller", sort=False)
            if not np.isfinite(rows[["rise_time_s", "settling_time_s"]].astype(float).to_numpy()).any()]


def _fig_4_21(multiple_runs):
    fig, axes = new_figure(width_in=7.0, height_in=3.4)
    ax = axes[0, 0]
    for (m, controller), r in multiple_runs.items():
        color = COLORS[runs.MULTIPLES.index(m)]
        style = "-" if controller == "tcm" else "--"
        mean = _period_mean(r, r.sle_mm, r.generating)
        ax.plot(_period_x(r), mean, style, color=color, marker=".", markersize=3,
                label=f"{controller.upper()}, {m:g} x stiffness")
    ax.axhline(0.0, color="black", linewidth=0.5)
    ax.set_xlabel(WALL_X_LABEL)
    ax.set_ylabel("SLE per 10 ms period [mm]")
    ax.set_title(f"First {runs.FIRST_MM:g} mm with the Case 1 error: TCM (solid) vs FMM (dashed) (like Fig 4.21)")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    return fig


def _fig_paths(path_runs, limit_N):
    fig, axes = new_figure(2, 1, width_in=7.5, height_in=5.6)
    for ax, name, thesis_fig in ((axes[0, 0], "rectangle", "Fig 6.4"), (axes[1, 0], "circle", "Fig 6.5")):
        # fmm_safe lies on fmm and tcm_safe on the limit line wherever the cap holds: markers keep them visible
        for label, color, style, marker in (("tcm", COLORS[1], "-", None), ("tcm_safe", COLORS[3], "-", "s"),
                                            ("fmm", COLORS[0], "-", None), ("fmm_safe", COLORS[2], ":", "o")):
            r = path_runs[(name, label)]
            ax.plot(_period_mean(r, r.s_mm), _period_mean(r, r.support_force_N), style, color=color,
                    label=label + (", squares" if marker == "s" else ", circles" if marker else ""),
                    marker=marker, markevery=0.08, markersize=4, markerfacecolor="none")
        ax.axhline(limit_N, color="gray", linestyle="--", linewidth=0.8, label=f"{limit_N:g} N limit")
        ax.set_yscale("log")
        ax.set_xlabel("distance along the path [mm]")
        ax.set_ylabel("support force F_s [N]")
        ax.set_title(f"{name}: support force, normal and safe (like {thesis_fig})")
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    return fig


def _fig_4_23(immersion_runs):
    fig, axes = new_figure(width_in=7.0, height_in=3.0)
    ax = axes[0, 0]
    for color, (pct, r) in zip(COLORS, immersion_runs.items()):
        mask = r.time_s <= r.time_s[0] + 0.01
        ax.plot(1e3 * r.time_s[mask], r.cutting_force_N[mask], color=color, label=f"{pct:g} % radial immersion")
    ax.axhline(0.0, color="black", linewidth=0.5)
    ax.set_xlabel("time [ms]")
    ax.set_ylabel("cutting force on the tool, Z [N]")
    ax.set_title("FMM: cutting force close-up at " + " and ".join(f"{p:g} %" for p in immersion_runs)
                 + " immersion (like Fig 4.23)")
    ax.legend()
    return fig


# --- tables in the thesis's layout ------------------------------------------------------------

def _table_4_3(cases):
    f = cases.frame.set_index(["case", "controller"])
    rows = []
    for case in sorted(cases.frame["case"].unique()):
        row = {"case": case, "position_error": f.loc[(case, "none"), "position_error"]}
        for label in ("none", "fmm", "tcm"):
            name = "unsupported" if label == "none" else label
            row[f"{name}_thesis_mm"] = f.loc[(case, label), "thesis_mean_sle_mm"]
            row[f"{name}_ours_mm"] = f.loc[(case, label), "mean_sle_mm"]
            if label != "none":
                row[f"{name}_improvement_thesis_pct"] = f.loc[(case, label), "thesis_improvement_pct"]
                row[f"{name}_improvement_ours_pct"] = f.loc[(case, label), "improvement_pct"]
        for label in ("tcm-ff", "planner"):
            if (case, label) in f.index:
                row[f"{label}_ours_mm"] = f.loc[(case, label), "mean_sle_mm"]
        rows.append(row)
    return pd.DataFrame(rows)


def _table_4_4(paths):
    f = paths.frame.set_index(["path", "controller"])
    rows = []
    for path in dict.fromkeys(paths.frame["path"]):
        base = f.loc[(path, "unsupported")]
        row = {"path": path, "position_error_thesis_mm": base["thesis_position_error_mm"],
               "position_error_ours_mm": base["mean_position_error_mm"],
               "stiffness_thesis_N_per_mm": base["thesis_stiffness_N_per_mm"],
               "stiffness_ours_N_per_mm": base["mean_stiffness_N_per_mm"]}
        for label in ("unsupported", "fmm", "tcm", "fmm_safe", "tcm_safe"):
            row[f"{label}_thesis_mm"] = f.loc[(path, label), "thesis_mean_sle_mm"]
            row[f"{label}_ours_mm"] = f.loc[(path, label), "mean_sle_mm"]
            if label != "unsupported":
                row[f"{label}_improvement_thesis_pct"] = f.loc[(path, label), "thesis_improvement_pct"]
                row[f"{label}_improvement_ours_pct"] = f.loc[(path, label), "improvement_pct"]
        rows.append(row)
    return pd.DataFrame(rows)


def _table_4_5(immersion):
    f = immersion.frame[immersion.frame["controller"] == "fmm"]
    out = f[["radial_immersion_pct", "thesis_fmm_successful", "contact_lost", "geometric_contact", "engaged_arc_deg",
             "helix_lag_deg", "pitch_deg", "gap_deg", "min_cutting_force_N"]].copy()
    out.insert(2, "fmm_successful_ours", ~out.pop("contact_lost").astype(bool))
    return out.rename(columns={"thesis_fmm_successful": "fmm_successful_thesis"}).reset_index(drop=True)


def _study_table(st, name):
    return ReportTable(name=f"controller_study_{name}", frame=st.frame,
                       caption=f"{st.title}: every run of the study, ours beside the thesis's (thesis_* columns, "
                               "empty where the thesis reports nothing)",
                       source=f"controllers.studies.run_study({name!r}) = thinwall control sweep {name}")


def build(context) -> SectionResult:
    """Tables 4.3-4.5 side by side, the study tables, and the section 4.3 figures."""
    limit = _force_limit_N()
    # the passes behind the figures first: the studies may still be running in a worker process
    case1, case2 = runs.case_runs(context, 1), runs.case_runs(context, 2)
    multiple_runs, path_runs = runs.multiple_runs(context), runs.path_runs(context, limit)
    immersion_runs = runs.immersion_runs(context)
    studies = {name: runs.study(context, name) for name in STUDY_NAMES}

    from controllers.contact import critical_radial_immersion_pct as critical
    from controllers.position_error import position_error_case
    from controllers.process import face_process
    from controllers.studies import planner_gain_over_tcm

    planner_gain = planner_gain_over_tcm(list(studies.values()))
    process = face_process()
    threshold = float(critical(process.tool, process.cut.axial_depth_mm))
    case2_bounds = _case2_bounds()
    case1_error = float(position_error_case(1).at(0.0))
    src_face = f"scenario_face ({table_source('scenario_face')}); controllers.loop.simulate_pass"
    figures = (
        ReportFigure(name="fig_4_13_position_errors", figure=_fig_4_13(),
                     source=f"position_error_cases ({table_source('position_error_cases')}); Case 2 RECONSTRUCTED "
                            "by controllers.position_error",
                     caption="Machining-robot position errors of Cases 0, 1 and 2 along the pass; Case 2 is a "
                             f"reconstruction within the thesis's bounds ({case2_bounds[0]:g} to {case2_bounds[1]:g} mm), "
                             "Fig 4.13 being drawn, not tabulated"),
        ReportFigure(name="fig_4_15_4_17_case1", figure=_fig_case(case1, 1),
                     source=f"{src_face}; measured stiffness parabola; Case 1 = {case1_error:g} mm",
                     caption=f"Case 1 (constant {case1_error:g} mm position error), straight pass: SLE (Fig 4.15), robot push "
                             "(Fig 4.16) and support force (Fig 4.17) of the unsupported pass, FMM, TCM and two "
                             "controllers beyond the thesis, as 10 ms period means. Where curves coincide (TCM, TCM "
                             "with feedforward and the planner near zero SLE; TCM and TCM-ff in push and force) "
                             "their line styles tell them apart: solid, dashed, dotted"),
        ReportFigure(name="fig_4_18_case2", figure=_fig_case(case2, 2),
                     source=f"{src_face}; measured stiffness parabola; Case 2 RECONSTRUCTED profile",
                     caption="Case 2 (time-varying position error), straight pass: SLE, push and support force per "
                             "10 ms period (Fig 4.18, bottom and top right)"),
        ReportFigure(name="fig_4_18_case2_force_closeup", figure=_fig_4_18_closeup(case2),
                     source=f"{src_face}; Case 2 RECONSTRUCTED profile",
                     caption="Case 2: cutting force on the tool, every sample, between X = -125.25 and -124.75 mm "
                             "(Fig 4.18, top left)"),
        ReportFigure(name="fig_4_20_step_times", figure=_fig_4_20(studies["stiffness"]),
                     source=f"{src_face}; measured map x multiples 1/5..5 (reported_values stiffness_multiples); "
                            "controllers.studies stiffness",
                     caption="Rise and settling times of each controller's loop against the stiffness multiple "
                             "(Eq 4.4): TCM's do not change, FMM's shrink as the wall gets stiffer, the gain-"
                             "scheduled FMM keeps its nominal speed. Curves that coincide are told apart by their "
                             "markers (TCM: hollow squares, TCM with feedforward: crosses, gain-scheduled FMM: "
                             "triangles)"
                             + (f". Not drawn: {', '.join(_untimed_controllers(studies['stiffness']))} (no step "
                                "response to time: feedforward, the force follows the plan)"
                                if _untimed_controllers(studies["stiffness"]) else "")),
        ReportFigure(name="fig_4_21_first_5mm", figure=_fig_4_21(multiple_runs),
                     source=f"{src_face}; measured map x 1/5, 1, 5; Case 1 error",
                     caption=f"Form error over the first {runs.FIRST_MM:g} mm at 1/5, 1 and 5 times the measured "
                             "stiffness, FMM and TCM, with the Case 1 position error (Fig 4.21)"),
        ReportFigure(name="fig_6_4_6_5_path_support_force", figure=_fig_paths(path_runs, limit),
                     source=f"{src_face}; separable map; Case 2 RECONSTRUCTED; paths of section 4.3.4.2 (rectangle "
                            "corrected)",
                     caption=f"Support force along the rectangle and the circle, FMM and TCM, normal and safe "
                             f"({limit:g} N cap), per 10 ms period, log scale (Fig 6.4, 6.5). Overlapping curves: "
                             "FMM_safe (dotted, circles) lies on FMM where FMM stays below the cap, TCM_safe "
                             "(squares) on the cap line where it holds"),
        ReportFigure(name="fig_4_23_immersion_force", figure=_fig_4_23(immersion_runs),
                     source=f"{src_face} at reduced radial immersion; measured map",
                     caption="Cutting force on the tool over the first 10 ms of FMM at "
                             + " and ".join(f"{p:g} %" for p in runs.IMMERSIONS_PCT) + " radial immersion: "
                             f"below {threshold:.2f} % (engaged arc + helix lag = tooth pitch) the force falls to "
                             "zero between teeth and the wall leaves the support (Fig 4.23, Table 4.5)"),
    )
    tables = [
        ReportTable(name="table_4_3_side_by_side", frame=_table_4_3(studies["cases"]),
                    caption="Table 4.3: mean SLE unsupported, with FMM and with TCM for the three position-error "
                            "cases, thesis beside ours, with two controllers beyond the thesis",
                    source=f"face_sle_cases ({table_source('face_sle_cases')}); controllers.studies cases"),
        ReportTable(name="table_4_4_side_by_side", frame=_table_4_4(studies["paths"]),
                    caption="Table 4.4: path means of position error and stiffness, mean SLE and improvement, normal "
                            "and safe, thesis beside ours",
                    source=f"paths_force_limits ({table_source('paths_force_limits')}); controllers.studies paths"),
        ReportTable(name="table_4_5_side_by_side", frame=_table_4_5(studies["immersion"]),
                    caption="Table 4.5: whether FMM keeps contact at each radial immersion, thesis beside ours, with "
                            "the geometry that decides it (engaged arc + helix lag against the tooth pitch)",
                    source=f"radial_immersion ({table_source('radial_immersion')}); controllers.studies immersion"),
        ReportTable(name="planner_gain_over_tcm", frame=planner_gain,
                    caption="The planner and TCM with feedforward against TCM in every study: mean and RMS SLE and "
                            "their reductions",
                    source="controllers.studies.planner_gain_over_tcm over the study tables"),
    ]
    tables += [_study_table(studies[name], name) for name in STUDY_NAMES]
    notes = _notes(studies, threshold)
    cases = studies["cases"].frame.set_index(["case", "controller"])
    summary = {
        "table_4_3_mean_sle_mm": {f"case{c}:{k}": float(cases.loc[(c, k), "mean_sle_mm"])
                                  for c, k in cases.index if k in ("none", "fmm", "tcm")},
        "case1_support_force_N": {k: float(cases.loc[(1, k), "mean_support_force_N"]) for k in ("fmm", "tcm")},
        "fmm_contact_loss_threshold_pct": threshold,
        "studies": list(STUDY_NAMES),
        "force_limit_N": float(limit),
        "best_within_limit": _best_within_limit(studies["paths"].frame, limit),
    }
    return SectionResult(
        key=KEY, title=section_title(KEY),
        intro="The support robot's controllers in closed loop on the deflecting wall (Table 4.2: 3-flute D12, helix "
              "-35 deg, full slot, a = 2 mm, 4300 rpm), with the PID gains of Eq 4.1/4.2 at a 10 ms period: the "
              "force-minimisation (FMM) and thickness-control (TCM) methods of the thesis and, beyond it, FMM "
              "gain-scheduled on k(x), TCM with feedforward and a feedforward planner.",
        answer=_answer(summary),
        undecided=("How the controllers compare under the thesis's own Case 2 position error: Fig 4.13 is drawn, not "
                   "tabulated, so Case 2 here is a reconstruction within its stated bounds.",),
        figures=figures, tables=tuple(tables), notes=tuple(notes), summary=summary)


def _best_within_limit(paths, limit_N) -> dict:
    """Per path, the controller with the lowest mean SLE among the runs capped at ``limit_N`` [N]."""
    capped = paths[np.isclose(paths["force_limit_N"].astype(float), limit_N)]
    out = {}
    for path, rows in capped.groupby("path", sort=False):
        best = rows.loc[rows["mean_sle_mm"].abs().idxmin()]
        out[str(path)] = {"controller": str(best["controller"]), "mean_sle_mm": float(best["mean_sle_mm"]),
                          "improvement_pct": float(best["improvement_pct"]),
                          "max_support_force_N": float(best["max_support_force_N"]),
                          "contact_lost": bool(best["contact_lost"])}
    return out


def _answer(summary) -> str:
    best = summary["best_within_limit"]
    limit = summary["force_limit_N"]
    parts = [f"{b['controller']} on the {path} (mean SLE {b['mean_sle_mm']:.3f} mm, {b['improvement_pct']:.0f} % "
             "below the unsupported pass)" for path, b in best.items()]
    case1 = summary["table_4_3_mean_sle_mm"]
    return (f"Within the {limit:g} N safe-mode limit the best controller is " + "; ".join(parts) + ". Without a limit, "
            f"TCM brings the Case 1 mean SLE from {case1['case1:none']:.3f} to {case1['case1:tcm']:.4f} mm (FMM "
            f"{case1['case1:fmm']:.3f} mm); simulated, no interval.")


def _notes(studies, threshold):
    notes = []
    cases = studies["cases"].frame.set_index(["case", "controller"])
    from controllers.position_error import available_cases

    for case in available_cases():
        parts = [f"{k.upper()} {cases.loc[(case, k), 'mean_sle_mm']:.3g} mm (thesis "
                 f"{cases.loc[(case, k), 'thesis_mean_sle_mm']:.3g})" for k in ("none", "fmm", "tcm")]
        notes.append(f"Table 4.3, Case {case}: " + ", ".join(parts).replace("NONE", "unsupported") + ".")
    notes.append(f"Case 1 support force: FMM {cases.loc[(1, 'fmm'), 'mean_support_force_N']:.0f} N, TCM "
                 f"{cases.loc[(1, 'tcm'), 'mean_support_force_N']:.0f} N (thesis about "
                 f"{cases.loc[(1, 'fmm'), 'thesis_mean_support_force_N']:.0f} N and "
                 f"{cases.loc[(1, 'tcm'), 'thesis_mean_support_force_N']:.0f} N).")
    paths = studies["paths"].frame.set_index(["path", "controller"])
    for path in ("rectangle", "circle"):
        notes.append(f"Table 4.4, {path}: TCM_safe improves {paths.loc[(path, 'tcm_safe'), 'improvement_pct']:.0f} % "
                     f"(thesis {paths.loc[(path, 'tcm_safe'), 'thesis_improvement_pct']:.0f} %), FMM_safe "
                     f"{paths.loc[(path, 'fmm_safe'), 'improvement_pct']:.0f} % = FMM "
                     f"{paths.loc[(path, 'fmm'), 'improvement_pct']:.0f} % (thesis "
                     f"{paths.loc[(path, 'fmm'), 'thesis_improvement_pct']:.0f} %).")
    t45 = studies["immersion"].frame
    t45 = t45[t45.controller == "fmm"]
    works = t45[t45.thesis_fmm_successful.astype(bool)].radial_immersion_pct.min()
    fails = t45[~t45.thesis_fmm_successful.astype(bool) & (t45.radial_immersion_pct < works)].radial_immersion_pct.max()
    notes.append(f"Table 4.5: the engaged arc plus the helix lag equals the tooth pitch at {threshold:.2f} % radial "
                 "immersion; below it the axial force vanishes between teeth and FMM loses contact (thesis: works at "
                 f"{works:g} %, fails at {fails:g} %).")
    for name in STUDY_NAMES:
        notes.extend(f"{name} study: {n}" for n in studies[name].notes)
    return notes
