"""Section 4: peripheral milling with a support force (thesis Fig 4.2-4.5, section 4.2).

The thesis's peripheral simulations are its early proposed model (EPM): the
wall, a spring of stiffness k(x) (the measured parabola), deflects under the
net force and the radial depth of cut is solved self-consistently with the
force model (Eq 3.9-3.13). This section runs that model through
:mod:`sle_models` along the whole pass X_w = -250..0 mm at Y_w = -6 mm
(Table 3.4 conditions):

- unsupported: force and SLE along the wall (Fig 4.2, 4.3);
- constant support forces 0-280 N (Fig 4.4) and 0-600 N (Fig 4.5): push
  distance, cutting force, SLE;
- the constant force that nulls the mean SLE (thesis: about 450 N) and,
  beyond the thesis, the support-force profile Fs(x) that nulls the SLE at
  every position (paper D.2's closing recommendation), without and with the
  350 N safe-mode limit; next to it the profile the measurements alone
  imply (a line SLE(Fs) per probing position through Table 6.3).
"""

from __future__ import annotations

import numpy as np

from reports.content import ReportFigure, ReportTable, SectionResult
from reports.figures import COLORS, WALL_X_LABEL, new_figure
from reports.sections import section_title
from reports.thesis import reported_value, table_source

__all__ = ["build", "MODEL", "STEP_MM", "CONFIGURATIONS", "peripheral_study"]

KEY = "peripheral"
#: The thesis's simulation model of chapter 4 (section 3.3).
MODEL = "epm"
#: Spacing of the positions along the pass: 51 positions, with points on X = -125
#: and 0 (where Fig 4.3 quotes its numbers); the sweep, the null-force search and
#: the two profiles take ~30 model evaluations, each linear in the positions. [mm]
STEP_MM = 5.0
#: Configurations of :mod:`sle_models.reproduction`: the toolkit's defaults, the thesis
#: listing's 30 axial discs, and the hypothesis that Fig 4.1's parabola went through
#: D.2 Table 1's points P1-P4 only (the SLE helper's finding, labelled a hypothesis).
CONFIGURATIONS = ("default", "listing-discs", "p1-p4")
FIG_4_4_FORCES_N = (0.0, 60.0, 120.0, 200.0, 280.0)
FIG_4_5_FORCES_N = (0.0, 120.0, 280.0, 450.0, 600.0)


def peripheral_study(context):
    """The thesis's section 4.2 runs via :func:`sle_models.reproduction.reproduce_peripheral_simulations`.

    Memoised (the notes section reuses it). Returns the configuration table (thesis
    numbers beside each configuration), the default configuration's sweep,
    null-mean force and SLE-nulling profile, the same profile within the
    safe-mode limit, and the profile the measurements alone imply.
    """
    from sle_models import reproduction
    import sle_models.simulations as sims
    from sle_models.thesis import wall_positions_mm, measured_sle_table
    limit_N = _safe_limit_N()

    def run():
        numbers, details = reproduction.reproduce_peripheral_simulations(CONFIGURATIONS, step_mm=STEP_MM)
        case, options = reproduction.configuration_case("default", wall_positions_mm(STEP_MM))
        default = details["default"]
        limited = sims.support_force_profile(MODEL, case, force_limit_N=limit_N, options=options)
        return {"case": case, "numbers": numbers, "details": details, "sweep": default["sweep"],
                "null_force_N": default["null_mean_support_force_N"], "profile": default["profile"],
                "limited_profile": limited, "measured_profile": sims.measured_null_support_profile(measured_sle_table())}

    return context.memo("peripheral:study", run)


def _safe_limit_N() -> float:
    import calibration_data

    gains, _ = calibration_data.load_parameters("controller_gains")
    return float(gains["safe_mode"]["force_limit_N"])


def _max_measured_force_N() -> float:
    """Largest support force of the measured SLE (Table 6.3). [N]"""
    import calibration_data

    table, _ = calibration_data.load_table("sle_measured")
    return float(table["support_force_N"].max())


def _by_force(sweep):
    return {float(f): p for f, p in zip(sweep.forces_N, sweep.predictions)}


def _fig_unsupported(pred, rigid_max_N):
    fig, axes = new_figure(1, 2, width_in=8.5, height_in=3.2)
    ax_f, ax_s = axes[0]
    ax_f.plot(pred.x_mm, pred.peak_cutting_force_N, color=COLORS[0], label=f"{MODEL}: deflecting wall")
    ax_f.axhline(rigid_max_N, color=COLORS[1], linestyle="--", label="rigid wall, nominal depth (section 2)")
    ax_f.axhline(reported_value("peripheral_max_Fy_simulated"), color="black", linestyle=":",
                 label="thesis maximum (Fig 4.2)")
    ax_f.set_xlabel(WALL_X_LABEL)
    ax_f.set_ylabel("cutting force on the tool, Y [N]")
    ax_f.set_title("Cutting force along the wall (like Fig 4.2)")
    ax_f.legend()
    ax_s.plot(pred.x_mm, pred.sle_mm, color=COLORS[2])
    for x in (-125.0, 0.0):
        ax_s.plot([x], [np.interp(x, pred.x_mm, pred.sle_mm)], "o", color=COLORS[2])
    ax_s.plot([-125.0, 0.0], [reported_value("peripheral_sle_unsupported_min"),
                              reported_value("peripheral_sle_unsupported_max")], "kx", markersize=8,
              label="thesis (Fig 4.3)")
    ax_s.set_xlabel(WALL_X_LABEL)
    ax_s.set_ylabel("SLE [mm] (> 0 undercut)")
    ax_s.set_title("Form error of the unsupported wall (like Fig 4.3)")
    ax_s.legend()
    return fig


def _fig_sweep(by_force, forces, thesis_fig):
    fig, axes = new_figure(3, 1, width_in=7.0, height_in=7.2, sharex=True)
    ax_push, ax_force, ax_sle = axes[:, 0]
    for color, f in zip(COLORS, forces):
        p = by_force[f]
        label = "0 N (unsupported)" if f == 0 else f"{f:g} N"
        ax_push.plot(p.x_mm, p.support_deflection_mm, color=color, label=label)
        ax_force.plot(p.x_mm, p.peak_cutting_force_N, color=color, label=label)
        ax_sle.plot(p.x_mm, p.sle_mm, color=color, label=label)
    ax_sle.axhline(0.0, color="black", linewidth=0.6)
    ax_push.set_ylabel("robot push F_s/k [mm]")
    ax_force.set_ylabel("peak cutting force, Y [N]")
    ax_sle.set_ylabel("SLE [mm]")
    ax_sle.set_xlabel(WALL_X_LABEL)
    for ax in (ax_push, ax_force):
        ax.set_xlabel(WALL_X_LABEL)
    ax_push.set_title(f"Constant support forces {forces[0]:g}-{forces[-1]:g} N (like {thesis_fig})")
    fig.legend(*ax_push.get_legend_handles_labels(), ncol=len(forces), loc="outside upper center")
    return fig


def _fig_configurations(study):
    fig, axes = new_figure(width_in=7.0, height_in=4.0)
    ax = axes[0, 0]
    for color, (name, detail) in zip(COLORS, study["details"].items()):
        p0 = _by_force(detail["sweep"])[0.0]
        ax.plot(p0.x_mm, p0.sle_mm, color=color, label=f"{name}: {detail['description']}")
    ax.plot([-125.0, 0.0], [reported_value("peripheral_sle_unsupported_min"),
                            reported_value("peripheral_sle_unsupported_max")], "kx", markersize=8,
            label="thesis (Fig 4.3)")
    ax.set_xlabel(WALL_X_LABEL)
    ax.set_ylabel("SLE, unsupported [mm]")
    ax.set_title("Which stiffness parabola did the thesis use? (Fig 4.3)")
    fig.legend(*ax.get_legend_handles_labels(), fontsize=6.5, loc="outside lower center")
    return fig


def _fig_profile(study, limit_N):
    profile, limited, measured = study["profile"], study["limited_profile"], study["measured_profile"]
    null_force = study["null_force_N"]
    by_force = _by_force(study["sweep"])
    fig, axes = new_figure(2, 1, width_in=7.0, height_in=6.2, sharex=True)
    ax_f, ax_s = axes[:, 0]
    # The constant force is drawn first and wide, the profile on top as markers: when the profile
    # is flat the two coincide and both stay visible.
    ax_f.axhline(null_force, color=COLORS[1], linewidth=3.5, alpha=0.45,
                 label=f"constant force nulling the mean SLE ({null_force:.0f} N), wide band")
    ax_f.plot(profile.x_mm, profile.support_force_N, color=COLORS[0], marker="o", markersize=3.5,
              markevery=2, linewidth=0.9, label=f"Fs(x) nulling the SLE ({MODEL}), circles")
    ax_f.plot(limited.x_mm, limited.support_force_N, color=COLORS[3], linestyle="--",
              label=f"Fs(x) within the {limit_N:g} N safe-mode limit")
    ax_f.plot(measured["x_mm"], measured["null_support_force_N"], "s", color="black", markersize=4,
              label="from the measurements alone (Table 6.3), squares")
    ax_f.set_ylabel("support force [N]")
    ax_f.set_xlabel(WALL_X_LABEL)
    ax_f.set_title("Optimal support force along the wall (beyond the thesis: D.2's recommended profile)")
    fig.legend(*ax_f.get_legend_handles_labels(), loc="outside upper center", ncol=2)
    ax_s.plot(profile.x_mm, profile.prediction.sle_mm, color=COLORS[0], marker="o", markersize=3.5, markevery=2,
              linewidth=0.9, label="with Fs(x), circles")
    ax_s.plot(limited.x_mm, limited.prediction.sle_mm, color=COLORS[3], linestyle="--",
              label=f"with Fs(x) <= {limit_N:g} N")
    for f, color in ((280.0, COLORS[2]), (450.0, COLORS[4])):
        ax_s.plot(by_force[f].x_mm, by_force[f].sle_mm, color=color, linewidth=0.9, label=f"constant {f:g} N")
    ax_s.axhline(0.0, color="black", linewidth=0.6)
    ax_s.set_ylabel("SLE [mm]")
    ax_s.set_xlabel(WALL_X_LABEL)
    ax_s.legend(fontsize=7, ncol=2, loc="best")
    return fig


def build(context) -> SectionResult:
    """Unsupported pass, the two sweeps, the optimal constant force and Fs(x) profiles."""
    study = peripheral_study(context)
    limit_N = study["limited_profile"].force_limit_N
    by_force = _by_force(study["sweep"])
    p0 = by_force[0.0]
    from reports.sections.forces import force_history
    rigid_max_N = float(np.max(force_history(context, "scenario_peripheral").Fy_N))
    source = (f"scenario_peripheral ({table_source('scenario_peripheral')}); stiffness: parabola through "
              f"{table_source('stiffness_measured')}; model sle_models '{MODEL}' (thesis Eq 3.9-3.13)")
    summary_frame = study["sweep"].summary()
    figures = (
        ReportFigure(name="fig_4_2_4_3_unsupported", figure=_fig_unsupported(p0, rigid_max_N), source=source,
                     caption="Unsupported wall, Table 3.4 conditions: peak normal cutting force on the tool over a "
                             "tooth period along the pass (the top of the band the thesis plots; the EPM's "
                             "generating force), next to the rigid-wall peak and the thesis's 447 N, and the "
                             "resulting SLE with the thesis's two quoted values (crosses). The steps in the force "
                             "come from the model's axial discs entering the cut"),
        ReportFigure(name="fig_4_3_configurations", figure=_fig_configurations(study), source=source +
                     "; configurations of sle_models.reproduction",
                     caption="Unsupported SLE along the wall for the three configurations (defaults; the listing's "
                             "30 axial discs; the parabola through D.2 Table 1's P1-P4 only, a hypothesis about how "
                             "Fig 4.1 was made) against the thesis's two quoted values"),
        ReportFigure(name="fig_4_4_support_sweep_0_280", figure=_fig_sweep(by_force, FIG_4_4_FORCES_N, "Fig 4.4"),
                     source=source,
                     caption="Constant support forces 0, 60, 120, 200, 280 N: robot push distance (support force "
                             "over the local stiffness), peak cutting force and SLE along the wall"),
        ReportFigure(name="fig_4_5_support_sweep_0_600", figure=_fig_sweep(by_force, FIG_4_5_FORCES_N, "Fig 4.5"),
                     source=source,
                     caption="The sweep extended to 450 and 600 N: near 450 N the SLE vanishes, at 600 N the wall "
                             "is overcut"),
        ReportFigure(name="optimal_support_profile", figure=_fig_profile(study, limit_N),
                     source=f"{source}; measured profile from sle_measured ({table_source('sle_measured')})",
                     caption="The support-force profile Fs(x) that nulls the SLE at every position (circles), the "
                             f"same within the {limit_N:g} N safe-mode limit (dashed), the constant force that "
                             "nulls the mean SLE (wide pale band), and the null force the measurements imply at each "
                             "probing point (squares); below, the SLE each choice leaves"
                             + (f". With the EPM the profile is flat at {study['null_force_N']:.0f} N, so its circles "
                                "lie on the constant-force band"
                                if float(np.ptp(study["profile"].support_force_N)) < 1.0 else "")),
    )
    profile_frame = study["profile"].frame()[["x_mm", "support_force_N", "sle_mm", "peak_cutting_force_N",
                                               "support_deflection_mm"]]
    profile_frame.insert(2, "support_force_limited_N", study["limited_profile"].support_force_N)
    profile_frame.insert(4, "sle_limited_mm", study["limited_profile"].prediction.sle_mm)
    compare = study["numbers"].copy()
    compare["default_difference_pct"] = 100.0 * (compare["default"] - compare["thesis"]) / compare["thesis"].abs()
    tables = (
        ReportTable(name="peripheral_comparison", frame=compare,
                    caption="The numbers the thesis reports in section 4.2 beside the EPM's, for the toolkit's "
                            "defaults, the thesis listing's 30 axial discs, and the P1-P4 parabola hypothesis "
                            "(columns default, listing-discs, p1-p4; see the notes)",
                    source=f"{source}; sle_models.reproduction; thesis numbers from calibration_data reported_values"),
        ReportTable(name="peripheral_support_sweep", frame=summary_frame,
                    caption="Per constant support force: push range, cutting force, SLE statistics and the mean "
                            "SLE decrease from the unsupported pass", source=source),
        ReportTable(name="peripheral_support_profile", frame=profile_frame,
                    caption="The SLE-nulling support-force profile Fs(x), unlimited and within the safe-mode "
                            "limit, with the SLE it leaves", source=source),
        ReportTable(name="measured_null_support_profile", frame=study["measured_profile"],
                    caption="Null support force implied by the measurements at each probing point (least-squares "
                            "line SLE = a - Fs/k_eff through the five support forces)",
                    source=f"sle_measured ({table_source('sle_measured')}); sle_models.simulations"),
    )
    p280 = by_force[280.0]
    measured = study["measured_profile"]
    k = p280.stiffness_N_per_mm
    push_max_thesis = reported_value("peripheral_push_280N_max")
    notes = (
        f"Unsupported: SLE {np.interp(-125.0, p0.x_mm, p0.sle_mm):.3f} mm at X = -125 mm and "
        f"{np.interp(0.0, p0.x_mm, p0.sle_mm):.3f} mm at X = 0 (thesis 0.098 / 0.231 mm); maximum cutting force "
        f"{p0.peak_cutting_force_N.max():.0f} N (thesis 447 N; the rigid wall of section 2 gives more, the "
        "deflecting wall loses radial engagement).",
        f"At 280 N the push ranges {p280.support_deflection_mm.min():.3f}-{p280.support_deflection_mm.max():.3f} mm "
        f"(thesis 0.062-0.155 mm) and the mean SLE falls by "
        f"{summary_frame.set_index('support_force_N').loc[280.0, 'mean_sle_decrease_pct']:.0f} % (thesis: 'nearly "
        f"60 %'). The push is F_s/k(x) with the measured parabola ({k.min():.0f}-{k.max():.0f} N/mm along the "
        f"pass), so its range is fixed by that parabola; the thesis's {push_max_thesis:g} mm at the ends implies "
        f"{280.0 / push_max_thesis:.0f} N/mm there, softer than the parabola it says it used.",
        _profile_note(study, limit_N),
        "The measurements alone (Table 6.3, a straight line SLE = a - Fs/k_eff per probing point) null the SLE at "
        f"{measured['null_support_force_N'].min():.0f}-{measured['null_support_force_N'].max():.0f} N, below "
        f"the model's {study['null_force_N']:.0f} N: the measured unsupported SLE is lower than the EPM's (the "
        "overestimate of Fig 5.8, section 5), while its fall with Fs corresponds to an effective stiffness "
        f"k_eff = {measured['effective_stiffness_N_per_mm'].min():.0f}-"
        f"{measured['effective_stiffness_N_per_mm'].max():.0f} N/mm, close to the measured parabola.",
        _configuration_note(study["numbers"]),
    )
    summary = {
        "model": MODEL,
        "sle_unsupported_at_x_minus125_mm": float(np.interp(-125.0, p0.x_mm, p0.sle_mm)),
        "sle_unsupported_at_x0_mm": float(np.interp(0.0, p0.x_mm, p0.sle_mm)),
        "max_cutting_force_unsupported_N": float(p0.peak_cutting_force_N.max()),
        "null_mean_support_force_N": study["null_force_N"],
        "push_280N_mm": [float(p280.support_deflection_mm.min()), float(p280.support_deflection_mm.max())],
        "profile_support_force_N": [float(study["profile"].support_force_N.min()),
                                    float(study["profile"].support_force_N.max())],
        "profile_limited_positions": int(study["limited_profile"].limited.sum()),
        "safe_limit_N": float(limit_N),
        "profile_max_abs_sle_mm": float(np.max(np.abs(study["profile"].prediction.sle_mm))),
        "limited_profile_mean_sle_mm": float(np.mean(study["limited_profile"].prediction.sle_mm)),
        "limited_profile_max_sle_mm": float(np.max(study["limited_profile"].prediction.sle_mm)),
        "measured_null_support_force_N": [float(measured["null_support_force_N"].min()),
                                          float(measured["null_support_force_N"].max())],
    }
    return SectionResult(
        key=KEY, title=section_title(KEY),
        intro="Peripheral milling of the wall (Table 3.4: 2-flute D20, a = 10 mm, b = 2 mm, c = 0.107 mm/tooth, "
              "7000 rpm, down milling) along the full pass at Y_w = -6 mm, with the thesis's early proposed model "
              f"(EPM) and the measured stiffness parabola, positions every {STEP_MM:g} mm.",
        answer=_answer(summary),
        undecided=(f"Whether the support force that nulls the form error is {summary['null_mean_support_force_N']:.0f} N "
                   f"(EPM) or {summary['measured_null_support_force_N'][0]:.0f}-"
                   f"{summary['measured_null_support_force_N'][1]:.0f} N (measurements): Table 6.3 was measured up to "
                   f"{_max_measured_force_N():g} N, so the EPM's force lies beyond the data and the measured null "
                   f"forces above {_max_measured_force_N():g} N are straight-line extrapolations.",),
        figures=figures, tables=tables, notes=notes, summary=summary)


def _small_mm(value: float) -> str:
    """A form error for a sentence: two digits, or "below 1e-6 mm" where it is numerically zero."""
    return "below 1e-6 mm" if abs(value) < 1e-6 else f"{value:.2g} mm"


def _answer(summary) -> str:
    """The support force to use, what it leaves, and where the measurements disagree."""
    null_N, limit_N = summary["null_mean_support_force_N"], summary["safe_limit_N"]
    lo, hi = summary["measured_null_support_force_N"]
    text = (f"A support force of {null_N:.0f} N nulls the form error along the whole pass in the EPM "
            f"(largest |SLE| {_small_mm(summary['profile_max_abs_sle_mm'])}, no interval: the EPM is deterministic)")
    if null_N > limit_N:
        text += (f", above the {limit_N:g} N safe-mode limit: capped at {limit_N:g} N the EPM leaves a mean SLE of "
                 f"{summary['limited_profile_mean_sle_mm']:.3f} mm (up to {summary['limited_profile_max_sle_mm']:.3f} mm)")
    return (text + f". The measurements alone put the null force lower, at {lo:.0f}-{hi:.0f} N depending on the "
            "position.")


def _configuration_note(numbers) -> str:
    """Which configuration comes closest to the thesis's numbers (mean |relative difference|)."""
    cols = [c for c in CONFIGURATIONS if c in numbers.columns]
    rel = {c: float(np.mean(np.abs(numbers[c] - numbers["thesis"]) / numbers["thesis"].abs())) for c in cols}
    best = min(rel, key=rel.get)
    parts = ", ".join(f"{c} {100 * v:.1f} %" for c, v in rel.items())
    return (f"Mean relative difference from the thesis's {len(numbers)} section 4.2 numbers: {parts}. The "
            f"closest, {best}, is a hypothesis of the SLE package (a parabola through D.2 Table 1's points "
            "P1-P4 only, found by trying every subset of the five points), not something the thesis states; "
            "the report's figures use the defaults (all five points).")


def _profile_note(study, limit_N) -> str:
    profile, limited = study["profile"], study["limited_profile"]
    lo, hi = float(profile.support_force_N.min()), float(profile.support_force_N.max())
    head = (f"The constant support force that nulls the mean SLE is {study['null_force_N']:.0f} N (thesis: about "
            "450 N). In the EPM the SLE at a position vanishes when Fs equals the peak cutting force at the "
            "nominal depth, which does not depend on the stiffness")
    if hi - lo < 1.0:
        shape = (f", so the SLE-nulling profile Fs(x) is flat ({lo:.0f} N everywhere): with this model one "
                 "constant force nulls the SLE along the whole wall, and D.2's recommended profile only pays off "
                 "where the null force varies along the wall, as the measurements say it does (next note)")
    else:
        shape = f"; the SLE-nulling profile Fs(x) ranges {lo:.0f}-{hi:.0f} N"
    return (f"{head}{shape}. Within the {limit_N:g} N safe-mode limit the profile is capped at "
            f"{int(limited.limited.sum())} of {limited.limited.size} positions.")
