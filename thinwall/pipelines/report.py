"""The report on a user's part (``thinwall report --part FILE``): the chain of the pipelines, written up.

Sections, each leading with its answer, then the evidence:

0. summary: the recommended controller and its predicted form error, the best SLE model
   out-of-sample with its error and interval coverage, and what the data could not decide;
1. the part and its stiffness: the calibrated map with the part's own probe points and residuals;
2. FRFs: each tap test against its modal fit;
3. SLE models against the part's measured form errors (in-sample, leave-one-out, coverage);
4. support-robot controllers on the part's paths;
5. chatter stability at the wall's weakest point, without and with the support head, and the SLE
   lobes under it (the speed windows that are stable and within the part's form tolerance).

A section without the data it needs says what is missing and how to add it. The thesis part
keeps the thesis report (``thinwall report`` without ``--part``), with the comparison with the
thesis's numbers.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from thinwall_base.errors import ThinwallError

__all__ = ["build_part_report", "PART_SECTION_KEYS"]

PART_SECTION_KEYS = ("summary", "stiffness", "frf", "sle", "controllers", "stability", "simulation", "pocket")

#: Stability section: speeds on the chart, highest spindle speed considered, and candidate points
#: along the probe line searched for the weakest one. [-], [rpm], [-]
STABILITY_SPEEDS, STABILITY_RPM_MAX, STABILITY_CANDIDATES = 150, 30_000.0, 19
#: A controller's pass this close to the stability point gives the support force there. [mm]
NEAR_PASS_MM = 5.0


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
    if state.get("model") == "solid":
        return _solid_stiffness_section(part, state, title)
    if "stiffness" not in part.measurements.tables:
        from thinwall.pipelines.solid import plate_refusal

        refusal = plate_refusal(part)
        return _missing("stiffness", title, refusal or f"{part.label} lists no probe points: add [measurements] "
                        "stiffness = \"probe.csv\" (x_mm,y_mm,stiffness_N_per_mm) to calibrate the plate, or "
                        "report on its solid with --model solid")
    smap, described = part_stiffness_map(part)
    result = calibrate_plate(**part.calibration_inputs())
    probes = part.probe_points()
    labels = list(probes["point"]) if "point" in probes else [f"P{i + 1}" for i in range(len(probes))]
    pockets = [(p.x_mm, p.y_mm, p.floor_mm) for p in part.wall_spec.pockets]
    figure = part_stiffness_map_figure(smap, title=f"{part.name}: {described.split(';')[0]}", pockets=pockets,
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
             f"{result.chi_square:.3g}/{result.degrees_of_freedom}) reproduces them within {worst:.1f} %. "
             f"Model: plate, {described.split('; ', 1)[-1]}.")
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
                         notes=tuple(notes), summary={"max_residual_pct": worst, "model": "plate"})


def _solid_stiffness_section(part, state: dict, title: str):
    """The stiffness section on the part's 3-D solid (``report --part P --model solid``)."""
    import pandas as pd

    from reports.content import ReportFigure, ReportTable, SectionResult
    from reports.figures_part import part_stiffness_map_figure
    from thinwall.pipelines.control import part_stiffness_map

    smap, described = part_stiffness_map(part, model="solid", solid_options=state.get("solid_options"))
    cal = smap.solid_calibration
    pockets = [(p.x_mm, p.y_mm, p.floor_mm) for p in part.wall_spec.pockets]
    probes = table = residual = None
    if cal is not None:
        frame = part.probe_points()
        labels = list(frame["point"]) if "point" in frame else [f"P{i + 1}" for i in range(len(frame))]
        residual = 100.0 * cal.relative_residuals
        probes = (frame.x_mm.to_numpy(), frame.y_mm.to_numpy(), labels)
        table = pd.DataFrame({"point": labels, "x_mm": probes[0], "y_mm": probes[1],
                              "measured_N_per_mm": frame.stiffness_N_per_mm.to_numpy(),
                              "calibrated_N_per_mm": cal.predicted_N_per_mm, "residual_pct": residual})
    figure = part_stiffness_map_figure(smap, title=f"{part.name}: solid", pockets=pockets, probes=probes,
                                       residual_pct=residual)
    gx, gy = smap.grid()
    k = smap.solid_stiffness(*(a.ravel() for a in np.meshgrid(gx, gy)))
    state["stiffness_range"] = (float(np.min(k)), float(np.max(k)))
    info = smap.solid.last_info.get("model", {}) if getattr(smap.solid, "last_info", None) else {}
    mesh = f"{info.get('dofs')} DOFs, solver {info.get('solver') or 'cached'}" if info else "mesh from the cache"
    if cal is not None:
        worst = float(np.max(np.abs(residual)))
        clamp = ("rigid clamps (the clamp compliance sits at its bound 0)" if "clamp_compliance" in cal.at_bound
                 else f"clamp compliance {cal.clamp_compliance_mm3_per_N:.3g} mm³/N as boundary springs"
                 if "clamp_compliance" in cal.free else "rigid clamps (too few points to fit the clamp)")
        intro = (f"The part's 3-D solid ({mesh}) calibrated to the part's {len(table)} probe points (modulus "
                 f"scale {cal.modulus_scale:.4g} ± {cal.standard_deviation['modulus_scale']:.2g}, {clamp}; χ²/dof = "
                 f"{cal.chi_square:.3g}/{cal.degrees_of_freedom}) reproduces them within {worst:.1f} %; "
                 f"over the machined face the stiffness spans {k.min():.4g}–{k.max():.4g} N/mm.")
    else:
        worst = None
        intro = (f"The part's 3-D solid ({mesh}, nominal modulus: the part has no probe points): over the "
                 f"machined face the stiffness spans {k.min():.4g}–{k.max():.4g} N/mm.")
    notes = [f"Model: {described}."] + ([f"uncertainty assumed: {cal.uncertainty}"] + list(cal.warnings)
                                         if cal is not None else [])
    tables = () if table is None else (ReportTable(name="part_probe_points", frame=table,
                                                   caption="Probe points: measured against the calibrated solid",
                                                   source=_source(part)),)
    return SectionResult(key="stiffness", title=title, intro=intro,
                         figures=(ReportFigure(name="part_stiffness_map", figure=figure,
                                               caption="Stiffness of the part's 3-D solid over its machined face "
                                                       "(1 N on a patch, sampled on a grid and interpolated): "
                                                       "outline, clamped edges and any probe points with the "
                                                       "calibrated-minus-measured residual",
                                               source=_source(part)),),
                         tables=tables, notes=tuple(notes),
                         summary={"max_residual_pct": worst, "model": "solid"})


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
    from thinwall.pipelines.sle import benchmark_part, interval_calibration_for_part, predict_for_part

    title = "3. Form-error (SLE) models against the part's measurements"
    if "sle" not in part.measurements.tables:
        return _missing("sle", title, f"{part.label} lists no measured form errors: add [measurements] sle = "
                        "\"sle.csv\" (x_mm,support_force_N,sle_mm) from at least three support forces")
    result, inputs = benchmark_part(part, model_stiffness=state.get("model"),
                                    solid_options=state.get("solid_options"))
    coverage = result.coverage()
    validation = "leave-one-out" if "leave-one-out" in result.validations else "in-sample"
    best = result.best(validation)
    row = coverage[(coverage.model == best) & (coverage.validation == validation)].iloc[0]
    state.update(best_model=best, best_validation=validation, best_rms_mm=float(row.rms_mm),
                 best_coverage=float(row.coverage), best_label=str(row.label), sle_warnings=list(result.warnings))
    measured = part.measured_sle()
    predictions = {}
    calibration = interval_calibration_for_part(inputs, best, result=result)  # once, from the benchmark
    for force in sorted(measured.support_force_N.unique()):
        x = np.sort(measured.x_mm.unique())
        pred, _ = predict_for_part(inputs, best, float(force), x_mm=x, label=calibration)
        predictions[float(force)] = (pred.x_mm, pred.sle_mm, pred.sle_low_mm, pred.sle_high_mm)
    state["sle_by_force"] = {f: float(np.max(np.abs(v[1]))) for f, v in predictions.items()}
    figure = measured_vs_predicted_figure(measured, predictions,
                                          title=f"{part.name}: measured SLE and {best} ({validation} best)")
    cov_text = ("no interval" if not row.n_with_interval else
                f"{row.n_inside} of {row.n_points} {'held-out ' if validation == 'leave-one-out' else ''}"
                f"measurements inside its interval ({row.n_points - row.n_with_interval} without one): "
                f"{row.label}")
    intro = (f"Best model {validation}: **{best}**, RMS error {1e3 * row.rms_mm:.1f} µm, largest "
             f"{1e3 * row.max_abs_mm:.1f} µm; {cov_text}.")
    if validation == "in-sample":
        intro += " Leave-one-support-force-out needs at least three support forces: not possible here."
    return SectionResult(key="sle", title=title, intro=intro,
                         figures=(ReportFigure(name="part_sle_measured_vs_model", figure=figure,
                                               caption=f"Measured SLE per support force and the {best} model with "
                                                       f"its interval ({row.label})",
                                               source=_source(part)),),
                         tables=(ReportTable(name="part_sle_coverage", frame=coverage,
                                             caption="Errors and interval coverage per model and validation "
                                                     "(over all scored points; 'label': 95 % only where the "
                                                     "leave-one-out coverage is >= 90 %)",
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
    limited = sweep_for_part(part, ("none", "fcm", "fmm", "tcm"), safe=True, model=state.get("model"),
                             solid_options=state.get("solid_options"))
    records = limited.records()
    frame = pd.DataFrame(records)
    feasible = [r for r in records if r["controller"] != "none" and not r["contact_lost"]]
    best = min(feasible, key=lambda r: abs(r["mean_sle_mm"])) if feasible else None
    state["controller"] = best
    if best is not None:  # its passes on every path, for the support force at the stability section's point
        state["controller_results"] = [run.result for run, r in zip(limited.runs, records)
                                       if r["controller"] == best["controller"] and not r["contact_lost"]]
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


def _weakest_point(wall, part) -> tuple[float, float, str]:
    """The point of the probe line whose receptance has the most negative real part, and why.

    That real part sets the lowest limiting depth of the zero-order solution (-1/(2 Ks Re[G]min)),
    so it is where the wall chatters first. Measured FRFs are searched between the tapped points.
    """
    y = float(part.process.probe_y_mm)
    if wall.source == "measured":
        xs = sorted({float(m.x_mm) for m in part.frf_measurements()})
        lo, hi = xs[0], xs[-1]
        where = "between the tapped points"
    else:
        length = float(part.wall_spec.length_mm)
        lo, hi = -0.95 * length, -0.05 * length
        where = "along the wall"
    candidates = np.linspace(lo, hi, STABILITY_CANDIDATES) if hi > lo else np.array([lo])
    worst, best_x = math.inf, float(candidates[0])
    for x in candidates:
        frf = wall.frf(float(x), y)
        fn = np.asarray(frf.natural_frequency_Hz, dtype=float)
        f = np.linspace(0.5 * fn.min(), 1.5 * fn.max(), 4000)
        low = float(np.min(np.real(frf.receptance_mm_per_N(f))))
        if low < worst:
            worst, best_x = low, float(x)
    return best_x, y, (f"the weakest point of the probe line {where} (most negative real part of the "
                       f"receptance, {worst:.3g} mm/N, which sets the lowest limiting depth)")


def _resonant_sle_note(both) -> str:
    """A caveat where the supported SLE peaks at a resonance the support head would damp ('' if none)."""
    sle = np.abs(both.sle_supported_mm)
    if not np.any(np.isfinite(sle)):
        return ""
    k = int(np.nanargmax(sle))
    typical = float(np.nanmedian(sle))
    if not sle[k] > 3.0 * typical:
        return ""
    return (f"The supported SLE peaks at {1e3 * sle[k]:.0f} µm at {both.rpm[k]:.0f} rpm ({sle[k] / typical:.1f} x its "
            "median): a harmonic of the tooth frequency meets a natural frequency. The SLE model (D.2) takes the "
            "support as its static force only and the wall's unsupported dynamics, so there it overstates the form "
            "error: the head in contact damps that resonance (compare the supported lobes). Near such peaks the "
            "supported SLE is not a prediction; prefer speeds away from them.")


def _lowest_limits_sentence(unsupported: float, supported: float, rpm) -> str:
    """How the lowest limiting depth over the speeds changes with the support, in words."""
    span = f"over {rpm[0]:.0f}-{rpm[-1]:.0f} rpm"

    def text(value):
        return f"{value:.3g} mm" if math.isfinite(value) else "no limit found (stable up to the depth grid's top)"
    if not (math.isfinite(unsupported) and math.isfinite(supported)):
        return f"The lowest limit {span}: {text(unsupported)} unsupported, {text(supported)} with the support."
    verb = "rises" if supported > unsupported else "falls" if supported < unsupported else "stays"
    return (f"The lowest limit {span} {verb} from {unsupported:.3g} mm to {supported:.3g} mm with the support "
            "(linear stability, no interval).")


def _support_force_at(state: dict, x: float, y: float) -> tuple[float, str]:
    """The recommended controller's support force where its pass comes nearest (x, y), and a sentence. [N]"""
    from stability.support import REFERENCE_FORCE_N

    results = state.get("controller_results")
    if not results:
        return REFERENCE_FORCE_N, "the thesis's lowest tapped push (no controller result to take it from)"
    # the nearest sample over every path the recommended controller ran
    distances = [np.hypot(np.asarray(r.x_mm) - x, np.asarray(r.y_mm) - y) for r in results]
    j = int(np.argmin([d.min() for d in distances]))
    result, distance = results[j], distances[j]
    k = int(np.argmin(distance))
    name = state["controller"]["controller"]
    if distance[k] > NEAR_PASS_MM:  # a pass elsewhere on the wall says nothing about the push here
        return REFERENCE_FORCE_N, (f"the thesis's lowest tapped push: the recommended controller's ({name}) pass "
                                   f"comes no nearer than {distance[k]:.0f} mm to the point")
    return (float(result.support_force_N[k]),
            f"the recommended controller's ({name}) force where its pass comes nearest the point "
            f"({distance[k]:.1f} mm away)")


def _stability_rpm(process, dynamics, rpm_process: float) -> np.ndarray:
    """Half the process speed up to the first lobe (tooth frequency = first mode) + 25 %, at most 30 000 rpm,
    and the process speed itself."""
    first_lobe = 60.0 * float(np.min(dynamics.natural_frequency_Hz)) / process.flutes
    top = min(max(1.25 * first_lobe, 1.5 * rpm_process), STABILITY_RPM_MAX)
    return np.union1d(np.linspace(0.5 * rpm_process, top, STABILITY_SPEEDS), [rpm_process])


def _stability_section(part, state: dict):
    from reports.content import ReportFigure, ReportTable, SectionResult
    from reports.sections.stability import DEPTHS, STEPS, supported_lobes
    from stability import process_from_scenario
    from reports.sections.stability import HEAD
    from stiffness.contact import support_head

    from thinwall.cli.lobes import speed_windows
    from thinwall.pipelines.stability import PartDynamics, support_contact

    title = "5. Chatter stability and form error across spindle speeds"
    if part.process.scenario is None:
        return _missing("stability", title, f"{part.label} has no [process] scenario: the lobes need the tool, "
                        "the cut and the coefficients")
    scenario = part.scenario()
    process = process_from_scenario(scenario)
    wall = PartDynamics(part, "auto", model=state.get("model"), solid_options=state.get("solid_options"))
    x, y, why = _weakest_point(wall, part)
    bare, warned = wall.at(x, y)
    force, force_from = _support_force_at(state, x, y)
    contact = support_contact(part, force_N=force)
    if contact.present:
        how = f"the part's support head ({contact.source})"
    else:
        head = support_head(HEAD)
        coupling = head.coupling(force)
        contact = dataclasses.replace(contact, stiffness_N_per_mm=coupling.stiffness_N_per_mm,
                                      damping_Ns_per_mm=coupling.damping_Ns_per_mm, source="assumed")
        how = (f"ASSUMED: the part gives no support.contact_stiffness_N_per_mm or support.head, so the thesis's "
               f"peripheral head is taken ({head.name}, {head.law} law, {coupling.stiffness_N_per_mm:.3g} N/mm, "
               f"{coupling.damping_Ns_per_mm:g} N s/mm: one pair of the family that gives the 95 % lower FRF peak "
               "of the thesis's tap tests, App. C.5 / D.2 Fig 6)")
    held, more = wall.at(x, y, contact)
    rpm_process = float(scenario.cut.rpm)
    rpm = _stability_rpm(process, bare, rpm_process)
    both = supported_lobes(process, bare, held, rpm, scenario=scenario, frf=wall.frf(x, y), x_mm=x, y_mm=y,
                           support_force_N=force, depths=DEPTHS, steps=STEPS, coupling=contact.coupling())
    depth = both.depth_mm
    k_now = int(np.argmin(np.abs(rpm - rpm_process)))  # the process speed is one of the chart's speeds
    at_process = [float(lb.depth_limit_mm[k_now]) for lb in (both.unsupported, both.supported)]
    stable_now = [bool(lb.stable_at(depth)[k_now]) for lb in (both.unsupported, both.supported)]
    tolerance = part.process.tolerance_mm
    sle_held = both.sle_supported_mm
    ok = np.isfinite(sle_held) & ((np.abs(sle_held) <= tolerance) if tolerance is not None else True)
    windows = speed_windows(rpm, ok)
    low_bare, low_held = both.lowest_limits_mm()

    def verdict(i):
        d = at_process[i]
        return (f"stable (limit {d:.3g} mm)" if stable_now[i] and math.isfinite(d) else
                "stable (no limit below the depth grid's top)" if stable_now[i] else f"chatters (limit {d:.3g} mm)")
    spans = ", ".join(f"{w['rpm_start']:.0f}" if w["rpm_start"] == w["rpm_stop"] else
                      f"{w['rpm_start']:.0f}-{w['rpm_stop']:.0f}" for w in windows) or "none"
    within = f"with |SLE| within the part's {1e3 * tolerance:g} µm tolerance" if tolerance is not None else \
        "(no process.tolerance_mm in the part file, so no form limit applied)"
    answer = (f"At the process's {rpm_process:g} rpm the {depth:g} mm cut at ({x:g}, {y:g}) mm "
              f"{verdict(0)} without the support and {verdict(1)} with it. Speeds stable with the support "
              f"{within}: {spans} rpm. {_lowest_limits_sentence(low_bare, low_held, rpm)}")
    state.update(stability_answer=answer, stability_windows=windows)
    frame = both.frame()
    source = (f"{_source(part)}; wall at ({x:g}, {y:g}) mm from {wall.describe()['frf']} FRFs; support "
              f"{contact.stiffness_N_per_mm:.3g} N/mm, {contact.damping_Ns_per_mm:g} N s/mm "
              f"({'assumed' if contact.source == 'assumed' else contact.source}); stability.lobes (sdm), "
              "SLE sle_models.frequency (D.2 Eq 6-9)")
    figure = both.figure(title=f"({x:g}, {y:g}) mm: stable below each curve",
                         support_label=f"supported, {force:.0f} N",
                         tolerance_mm=tolerance)
    notes = [f"Cutting point: {why}.", f"Support head: {how}.",
             f"Support force for the SLE: {force:.0f} N, {force_from}; the SLE takes the support as its force at "
             f"0 Hz ({contact.control} control) and as the head (contact in series with the robot) through the "
             "coupled FRF at the tooth-passing harmonics; the lobes take its stiffness and damping.",
             f"Speeds: {rpm.size} from half the process speed to 1.25 x the first lobe (tooth frequency = the "
             f"first mode, {float(np.min(bare.natural_frequency_Hz)):.0f} Hz), at most {STABILITY_RPM_MAX:g} rpm; "
             f"sdm with {DEPTHS} depths refined where the verdict changes and steps chosen from the modes, each "
             "limit checked with twice the steps (`thinwall lobes --part` computes finer charts and "
             "`thinwall lobes map --part` the whole path).",
             "Both methods take the helix as zero and the tool as rigid."]
    amplified = _resonant_sle_note(both)
    if amplified:
        notes.append(amplified)
    notes += [f"stability warning: {w}" for w in dict.fromkeys(warned + more + both.unsupported.warnings
                                                                + both.supported.warnings)]
    caption = (f"Limiting axial depth against spindle speed at ({x:g}, {y:g}) mm without and with the support "
               f"(k = {contact.stiffness_N_per_mm:.3g} N/mm, c = {contact.damping_Ns_per_mm:g} N s/mm; dots: "
               f"period-doubling limits; log depth axis). Below: the SLE at the cut's {depth:g} mm depth where it is stable, "
               "unsupported and with the support force" + (", and the part's form tolerance" if tolerance else ""))
    undecided = ()
    if contact.source == "assumed":
        undecided = ("the support head's contact stiffness and damping of this part: assumed from the thesis's "
                     "head (set support.contact_stiffness_N_per_mm and contact_damping_Ns_per_mm)",)
    return SectionResult(key="stability", title=title, answer=answer,
                         intro="Regenerative chatter of the wall where it is weakest, with and without the support "
                               "robot, and the form error at the speeds where the cut is stable.",
                         undecided=undecided,
                         figures=(ReportFigure(name="part_stability_lobes", figure=figure, caption=caption,
                                               source=source),),
                         tables=(ReportTable(name="part_stability_lobes", frame=frame,
                                             caption=f"Limiting depth and kind per speed, without and with the "
                                                     f"support, and the SLE at {depth:g} mm (empty where that depth "
                                                     "chatters; inf: stable up to the top of the depth grid)",
                                             source=source),),
                         notes=tuple(notes),
                         summary={"point_mm": [x, y], "rpm_process": rpm_process, "depth_mm": depth,
                                  "limit_at_process_rpm_mm": {"unsupported": at_process[0], "supported": at_process[1]},
                                  "stable_at_process_rpm": {"unsupported": stable_now[0], "supported": stable_now[1]},
                                  "lowest_limit_mm": {"unsupported": low_bare, "supported": low_held},
                                  "windows": windows, "support_force_N": force,
                                  "contact_stiffness_N_per_mm": contact.stiffness_N_per_mm,
                                  "contact_damping_Ns_per_mm": contact.damping_Ns_per_mm,
                                  "contact_assumed": contact.source == "assumed"})


def _simulation_section(part, state: dict):
    """Virtual machining of the middle of the pass (at most 100 mm), the head pushing the controller's force."""
    from reports.sections.simulation import N_MODES, pass_section, simulated_pass
    from sle_models.simulated import shortcut_sle
    from stiffness.modal import point_frf
    from thinwall.pipelines.simulate import support_head, wall_from_part
    from thinwall.pipelines.stability import support_contact

    title = "6. Virtual machining: a time-domain simulation of the supported pass"
    if part.process.scenario is None:
        return _missing("simulation", title, f"{part.label} has no [process] scenario: the simulation needs the "
                        "tool, the cut and the coefficients")
    scenario = part.scenario()
    length = float(part.wall_spec.length_mm)
    half = min(50.0, 0.2 * length)
    x_range = (-0.5 * length + half, -0.5 * length - half)
    depth = float(scenario.cut.axial_depth_mm)
    y = float(part.process.probe_y_mm)
    y = y if -depth <= y <= 0 else -depth / 2
    force, force_from = _support_force_at(state, -0.5 * length, y)
    contact = support_contact(part, force_N=force)
    head = support_head(stiffness_N_per_mm=contact.stiffness_N_per_mm if contact.present else 0.0,
                        damping_Ns_per_mm=contact.damping_Ns_per_mm if contact.present else None, preload_N=force,
                        height_mm=y, source=contact.source)
    wall, dyn = wall_from_part(part, N_MODES)
    result = simulated_pass(scenario, wall, x_range=x_range, probe_y_mm=y, head=head)
    xs, _ = result.sle_along(y)
    shortcuts = shortcut_sle(scenario, xs, y, force, stiffness_map=dyn.map,
                             frf_at=lambda x: point_frf(dyn.map, x, y, modes=dyn.basis, damping="modal",
                                                        damping_ratio=dyn.damping_ratio))
    what = (f"{part.name}: the part's cut ({scenario.cut.rpm:g} rpm, a = {depth:g} mm, b = "
            f"{scenario.cut.radial_depth_mm:g} mm) over the FE plate of its wall ({N_MODES} modes), the head pushing "
            f"{force:.0f} N ({force_from}; contact {head.stiffness_N_per_mm:.3g} N/mm, {head.source}).")
    return pass_section(key="simulation", title=title, result=result, probe_y_mm=y, shortcuts=shortcuts,
                        source=_source(part), what=what)


def _pocket_section(part, state: dict):
    """Pocketed parts (a [pocket] section): the pocket-milling section of the thesis report, on this part."""
    from reports.sections.pocket import build_part

    result = build_part(part)
    state["pocket_answer"] = result.answer
    return result


def _is_pocketed(part) -> bool:
    from pocket_milling.part_file import pocket_section

    return pocket_section(part) is not None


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
        cov_text = "no interval" if not math.isfinite(cov) else f"interval {state['best_label']}"
        lines.append(f"Best form-error model {state['best_validation']}: **{state['best_model']}**, RMS "
                     f"{1e3 * state['best_rms_mm']:.1f} µm ({cov_text}).")
        if state["best_validation"] == "in-sample":
            undecided.append("out-of-sample error: fewer than three support forces were measured")
        undecided += [w for w in state.get("sle_warnings", []) if "not scored" in w]
    if "stability_answer" in state:
        lines.append(f"Chatter: {state['stability_answer']}")
    for key, result in built.items():
        undecided += [u for u in getattr(result, "undecided", ()) if result.available]
        if not result.available:
            undecided.append(f"{result.title}: {result.unavailable}")
    if part.synthetic:
        undecided.append("every measurement of this part is SYNTHETIC: the numbers show the method, not a real wall")
    intro = " ".join(lines) if lines else "The part carries too few measurements for a recommendation."
    if state.get("model") == "solid":
        intro += (" Every section runs on the part's 3-D solid (--model solid: valid up to the clamps; its modes "
                  "give the FRFs where the part has no tap tests).")
    else:
        intro += " Every section runs on the plate (the fast default; --model solid for the 3-D solid)."
    notes = tuple(f"Not decided: {u}" for u in undecided)
    return SectionResult(key="summary", title=f"Summary: {part.name}", intro=intro, notes=notes,
                         summary={"recommended": None if best is None else best["controller"],
                                  "best_model": state.get("best_model")})


def build_part_report(part, *, progress=None, dpi: int | None = None, model: str | None = None, solid_options=None):
    """The report of ``part`` (a :class:`thinwall.parts.Part`) as a ``reports.build.BuiltReport``.

    ``model`` (None or ``"plate"``: the fast default; ``"solid"``: the part's 3-D solid, with
    ``solid_options``) is the stiffness model of every section, through
    ``thinwall.pipelines.control.part_stiffness_map``.

    ``progress`` (callable taking a line) is called as each section ends, with "[k/n] key ok (t s)". A section whose
    data are missing, or whose inputs the models refuse, says so instead of failing the report.
    """
    from reports.build import report_from_sections
    from reports.figures_part import PART_DPI

    import time

    start = time.perf_counter()
    state: dict = {"model": model, "solid_options": solid_options}
    timings = {}
    builders = {"stiffness": _stiffness_section, "frf": _frf_section, "sle": _sle_section,
                "controllers": _controller_section, "stability": _stability_section,
                "simulation": _simulation_section,
                **({"pocket": _pocket_section} if _is_pocketed(part) else {})}
    built = {}
    for i, (key, builder) in enumerate(builders.items(), start=1):
        begun = time.perf_counter()
        try:
            built[key] = builder(part, state)
        except ThinwallError as exc:   # an input the model refuses: say it in the report, go on
            built[key] = _missing(key, key, str(exc))
        timings[key] = time.perf_counter() - begun
        if progress is not None:  # the thesis report's "[k/n] key ok (t s)" line
            progress(f"[{i}/{len(builders)}] {key} {'ok' if built[key].available else 'not available'} "
                     f"({timings[key]:.1f} s)")
    summary = _summary_section(part, state, built)
    timings["summary"] = 0.0
    report = report_from_sections([summary, *built.values()], dpi=PART_DPI if dpi is None else dpi)
    report.meta.update(title=f"thinwall report: {part.name}", section_time_s=timings, stiffness_model=model or "plate",
                       build_time_s=time.perf_counter() - start,
                       data=f"the part file {part.file.name} and the files it names"
                            + (" (SYNTHETIC measurements)" if part.synthetic else ""))
    return report
