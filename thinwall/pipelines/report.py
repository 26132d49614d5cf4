"""The report on a user's part (``thinwall report --part FILE``): the chain of the pipelines, written up.

Sections, each leading with its answer, then the evidence:

0. summary: the recommended controller and its predicted form error, the best SLE model
   out-of-sample with its error and interval coverage, and what the data could not decide;
1. the part and its stiffness: the calibrated map with the part's own probe points and residuals;
2. FRFs: each tap test against its modal fit;
3. SLE models against the part's measured form errors (in-sample, leave-one-out, coverage);
4. support-robot controllers on the part's paths.

A section without the data it needs says what is missing and how to add it. The thesis part
keeps the thesis report (``thinwall report`` without ``--part``), with the comparison with the
thesis's numbers.
"""

from __future__ import annotations

import math

import numpy as np

from thinwall_base.errors import ThinwallError

__all__ = ["build_part_report", "PART_SECTION_KEYS"]

PART_SECTION_KEYS = ("summary", "stiffness", "frf", "sle", "controllers")


def _source(part) -> str:
    kind = "SYNTHETIC measurements" if part.synthetic else "measurements"
    return f"part file {part.file.name} ({part.name}), its {kind}"


def _missing(section_key: str, title: str, why: str):
    from reports.content import SectionResult

    return SectionResult(key=section_key, title=title, unavailable=why)


def _stiffness_section(part, state: dict):
    import pandas as pd

    from reports.content import ReportFigure, ReportTable, SectionResult
    from reports.figures_part import part_stiffness_map_figure
    from stiffness import calibrate_plate
    from thinwall.pipelines.control import part_stiffness_map

    title = "1. The part and its stiffness"
    if "stiffness" not in part.measurements.tables:
        return _missing("stiffness", title, f"{part.label} lists no probe points: add [measurements] stiffness = "
                        "\"probe.csv\" (x_mm,y_mm,stiffness_N_per_mm) to calibrate the plate")
    smap, described = part_stiffness_map(part)
    result = calibrate_plate(**part.calibration_inputs())
    probes = part.probe_points()
    labels = list(probes["point"]) if "point" in probes else [f"P{i + 1}" for i in range(len(probes))]
    pockets = [(p.x_mm, p.y_mm, p.floor_mm) for p in part.wall_spec.pockets]
    figure = part_stiffness_map_figure(smap, title=f"{part.name}: {described}", pockets=pockets,
                                       probes=(probes.x_mm.to_numpy(), probes.y_mm.to_numpy(), labels),
                                       residual_pct=100.0 * result.relative_residuals)
    table = pd.DataFrame({"point": labels, "x_mm": result.x_mm, "y_mm": result.y_mm,
                          "measured_N_per_mm": result.measured_N_per_mm,
                          "calibrated_N_per_mm": result.predicted_N_per_mm,
                          "residual_pct": 100.0 * result.relative_residuals})
    params = ", ".join(f"{name} {result.parameters[name]:.4g} ± {result.standard_deviation.get(name, float('nan')):.2g}"
                       for name in result.free)
    worst = float(np.max(np.abs(table.residual_pct)))
    state["stiffness_range"] = (float(np.min(result.predicted_N_per_mm)), float(np.max(result.predicted_N_per_mm)))
    intro = (f"The plate calibrated to the part's {len(table)} probe points ({params}; χ²/dof = "
             f"{result.chi_square:.3g}/{result.degrees_of_freedom}) reproduces them within {worst:.1f} %.")
    notes = [f"uncertainty assumed: {result.uncertainty}"] + list(result.warnings)
    notes += smap.warnings_for(result.x_mm, result.y_mm)
    return SectionResult(key="stiffness", title=title, intro=intro,
                         figures=(ReportFigure(name="part_stiffness_map", figure=figure,
                                               caption="Calibrated stiffness map of the part's wall: outline, "
                                                       "pockets, clamped edges and its own probe points with the "
                                                       "calibrated-minus-measured residual",
                                               source=_source(part)),),
                         tables=(ReportTable(name="part_probe_points", frame=table,
                                             caption="Probe points: measured against calibrated stiffness",
                                             source=_source(part)),),
                         notes=tuple(notes), summary={"max_residual_pct": worst})


def _frf_section(part, state: dict):
    import pandas as pd

    from reports.content import ReportFigure, ReportTable, SectionResult
    from reports.figures_part import frf_fit_figure
    from stiffness import fit_modal

    title = "2. Tap tests: measured FRFs and their modal fits"
    if "frf" not in part.measurements.tables:
        return _missing("frf", title, f"{part.label} lists no tap tests: add [measurements] frf = \"taptests.csv\" "
                        "(x_mm,y_mm,file; UFF 58 or CSV FRFs) to fit modes and keep each FRF's own H(0)")
    rows, figure_data, errors = [], [], []
    for item in part.frf_measurements():
        fit = fit_modal(item.frf)
        errors.append(float(fit.error))
        f = np.asarray(item.frf.freq_Hz)
        f_fit = np.linspace(max(f[0], 1e-3 * f[-1]), f[-1], 2000)
        figure_data.append((f"({item.x_mm:g}, {item.y_mm:g})", f, np.asarray(item.frf.receptance_mm_per_N),
                            f_fit, fit.receptance_mm_per_N(f_fit)))
        modes = fit.modes
        for r, (fn, zeta, a) in enumerate(zip(modes.natural_frequency_Hz, modes.damping_ratio,
                                               modes.modal_compliance_mm_per_N), start=1):
            rows.append({"x_mm": item.x_mm, "y_mm": item.y_mm, "mode": r, "fn_Hz": fn, "damping_ratio": zeta,
                         "modal_stiffness_N_per_mm": 1.0 / a if a > 0 else math.inf,
                         "static_compliance_mm_per_N": modes.static_compliance_mm_per_N, "fit_error": fit.error})
    table = pd.DataFrame(rows)
    first = table[table["mode"] == 1]
    state["first_mode_Hz"] = (float(first.fn_Hz.min()), float(first.fn_Hz.max()))
    intro = (f"{len(figure_data)} tap test(s) fitted with {int(table['mode'].max())} mode(s) each (fit error "
             f"{min(errors):.1%}–{max(errors):.1%} of the measured receptance); the first mode lies at "
             f"{first.fn_Hz.min():.0f}–{first.fn_Hz.max():.0f} Hz along the wall.")
    figure = frf_fit_figure(figure_data, title=f"{part.name}: measured vs fitted receptance")
    return SectionResult(key="frf", title=title, intro=intro,
                         figures=(ReportFigure(name="part_frf_fits", figure=figure,
                                               caption="Measured receptance (points) against the fitted modal "
                                                       "model (lines), magnitude and phase",
                                               source=_source(part)),),
                         tables=(ReportTable(name="part_modes", frame=table,
                                             caption="Fitted modes at each tapped point",
                                             source=_source(part)),),
                         summary={"fit_error_max": max(errors)})


def _sle_section(part, state: dict):
    from reports.content import ReportFigure, ReportTable, SectionResult
    from reports.figures_part_report import measured_vs_predicted_figure
    from thinwall.pipelines.sle import benchmark_part, predict_for_part

    title = "3. Form-error (SLE) models against the part's measurements"
    if "sle" not in part.measurements.tables:
        return _missing("sle", title, f"{part.label} lists no measured form errors: add [measurements] sle = "
                        "\"sle.csv\" (x_mm,support_force_N,sle_mm) from at least three support forces")
    result, inputs = benchmark_part(part)
    coverage = result.coverage()
    validation = "leave-one-out" if "leave-one-out" in result.validations else "in-sample"
    best = result.best(validation)
    row = coverage[(coverage.model == best) & (coverage.validation == validation)].iloc[0]
    state.update(best_model=best, best_validation=validation, best_rms_mm=float(row.rms_mm),
                 best_coverage=float(row.coverage), sle_warnings=list(result.warnings))
    measured = part.measured_sle()
    predictions = {}
    for force in sorted(measured.support_force_N.unique()):
        x = np.sort(measured.x_mm.unique())
        pred, _ = predict_for_part(inputs, best, float(force), x_mm=x)
        predictions[float(force)] = (pred.x_mm, pred.sle_mm, pred.sle_low_mm, pred.sle_high_mm)
    state["sle_by_force"] = {f: float(np.max(np.abs(v[1]))) for f, v in predictions.items()}
    figure = measured_vs_predicted_figure(measured, predictions,
                                          title=f"{part.name}: measured SLE and {best} ({validation} best)")
    cov_text = ("no interval" if not math.isfinite(row.coverage) else f"{row.coverage:.0%} of the held-out "
                "measurements inside its 95 % interval")
    intro = (f"Best model {validation}: **{best}**, RMS error {1e3 * row.rms_mm:.1f} µm, largest "
             f"{1e3 * row.max_abs_mm:.1f} µm; {cov_text}.")
    if validation == "in-sample":
        intro += " Leave-one-support-force-out needs at least three support forces: not possible here."
    return SectionResult(key="sle", title=title, intro=intro,
                         figures=(ReportFigure(name="part_sle_measured_vs_model", figure=figure,
                                               caption=f"Measured SLE per support force and the {best} model with "
                                                       "its 95 % interval",
                                               source=_source(part)),),
                         tables=(ReportTable(name="part_sle_coverage", frame=coverage,
                                             caption="Errors and 95 % interval coverage per model and validation",
                                             source=_source(part)),
                                 ReportTable(name="part_sle_scores", frame=result.scores,
                                             caption="Errors per model, validation and support force",
                                             source=_source(part))),
                         notes=tuple(list(inputs.notes) + list(inputs.warnings) + list(result.warnings)),
                         summary={"best_model": best, "validation": validation, "rms_mm": float(row.rms_mm)})


def _controller_section(part, state: dict):
    import pandas as pd

    from reports.content import ReportFigure, ReportTable, SectionResult
    from reports.figures_part_report import controller_bars_figure
    from thinwall.pipelines.control import sweep_for_part

    title = "4. Support-robot controllers on the part"
    if part.process.scenario is None:
        return _missing("controllers", title, f"{part.label} has no [process] scenario: the loop needs the tool "
                        "and the cut")
    limited = sweep_for_part(part, ("none", "fcm", "fmm", "tcm"), safe=True)
    records = limited.records()
    frame = pd.DataFrame(records)
    feasible = [r for r in records if r["controller"] != "none" and not r["contact_lost"]]
    best = min(feasible, key=lambda r: abs(r["mean_sle_mm"])) if feasible else None
    state["controller"] = best
    state["force_limit_N"] = part.support.force_limit_N
    if best is None:
        intro = "No controller keeps contact on this part's paths within the force limit."
    else:
        intro = (f"Within the {part.support.force_limit_N:g} N limit, **{best['controller']}** on path "
                 f"{best['path']} leaves a mean SLE of {1e3 * best['mean_sle_mm']:.1f} µm (unsupported "
                 f"{1e3 * best['unsupported_mean_sle_mm']:.1f} µm) with a mean support force of "
                 f"{best['mean_support_force_N']:.0f} N.")
    figure = controller_bars_figure(records, title=f"{part.name}: controllers within {part.support.force_limit_N:g} N")
    return SectionResult(key="controllers", title=title, intro=intro,
                         figures=(ReportFigure(name="part_controllers", figure=figure,
                                               caption="Mean SLE of each controller on each of the part's paths, "
                                                       "support force capped at the part's limit",
                                               source=_source(part)),),
                         tables=(ReportTable(name="part_controllers", frame=frame,
                                             caption="Controllers on the part's paths (safe mode)",
                                             source=_source(part)),),
                         notes=tuple(limited.payload()["warnings"]))


def _summary_section(part, state: dict, built: dict):
    from reports.content import SectionResult

    lines, undecided = [], []
    best = state.get("controller")
    if best is not None:
        lines.append(f"Recommended: **{best['controller']}** (path {best['path']}), predicted mean SLE "
                     f"{1e3 * best['mean_sle_mm']:.1f} µm against {1e3 * best['unsupported_mean_sle_mm']:.1f} µm "
                     f"unsupported, mean support force {best['mean_support_force_N']:.0f} N within the "
                     f"{state['force_limit_N']:g} N limit (the loop's prediction: no interval).")
    if "best_model" in state:
        cov = state["best_coverage"]
        cov_text = "no interval" if not math.isfinite(cov) else f"{cov:.0%} interval coverage"
        lines.append(f"Best form-error model {state['best_validation']}: **{state['best_model']}**, RMS "
                     f"{1e3 * state['best_rms_mm']:.1f} µm ({cov_text}).")
        if state["best_validation"] == "in-sample":
            undecided.append("out-of-sample error: fewer than three support forces were measured")
        undecided += [w for w in state.get("sle_warnings", []) if "not scored" in w]
    for key, result in built.items():
        if not result.available:
            undecided.append(f"{result.title}: {result.unavailable}")
    if part.synthetic:
        undecided.append("every measurement of this part is SYNTHETIC: the numbers show the method, not a real wall")
    intro = " ".join(lines) if lines else "The part carries too few measurements for a recommendation."
    notes = tuple(f"Not decided: {u}" for u in undecided)
    return SectionResult(key="summary", title=f"Summary: {part.name}", intro=intro, notes=notes,
                         summary={"recommended": None if best is None else best["controller"],
                                  "best_model": state.get("best_model")})


def build_part_report(part, *, progress=None, dpi: int | None = None):
    """The report of ``part`` (a :class:`thinwall.parts.Part`) as a ``reports.build.BuiltReport``.

    ``progress`` (callable taking a label) is called as each section starts. A section whose
    data are missing, or whose inputs the models refuse, says so instead of failing the report.
    """
    from reports.build import report_from_sections
    from reports.figures_part import PART_DPI

    import time

    start = time.perf_counter()
    state: dict = {}
    timings = {}
    builders = {"stiffness": _stiffness_section, "frf": _frf_section, "sle": _sle_section,
                "controllers": _controller_section}
    built = {}
    for key, builder in builders.items():
        if progress is not None:
            progress(key)
        begun = time.perf_counter()
        try:
            built[key] = builder(part, state)
        except ThinwallError as exc:   # an input the model refuses: say it in the report, go on
            built[key] = _missing(key, key, str(exc))
        timings[key] = time.perf_counter() - begun
    summary = _summary_section(part, state, built)
    timings["summary"] = 0.0
    report = report_from_sections([summary, *built.values()], dpi=PART_DPI if dpi is None else dpi)
    report.meta.update(title=f"thinwall report: {part.name}", section_time_s=timings,
                       build_time_s=time.perf_counter() - start,
                       data=f"the part file {part.file.name} and the files it names"
                            + (" (SYNTHETIC measurements)" if part.synthetic else ""))
    return report
