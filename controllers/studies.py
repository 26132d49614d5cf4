"""The thesis's controller studies, each as a tidy table with the thesis's numbers beside ours.

==============  ==========================================================  =========================
study           what                                                        thesis
==============  ==========================================================  =========================
cases           Case 0/1/2 position errors, straight pass, measured map     Table 4.3, Fig 4.15-4.18
stiffness       stiffness multiples 1/5..5: step metrics, first 5 mm SLE    Eq 4.4, Fig 4.20, 4.21
paths           rectangle/circle, separable map, normal and safe (350 N)    Table 4.4, Fig 6.4, 6.5
immersion       FMM from 100 % radial immersion down; contact loss          Table 4.5, Fig 4.23
peripheral      FCM at 0-600 N in peripheral milling (Table 4.1)            §4.2.2, Fig 4.3-4.5
tuning          PI gains for a 100 ms settling time vs Eq 4.1/4.2           §4.3.2, Fig 4.7, 4.10
==============  ==========================================================  =========================

Every study also runs the three controllers beyond the thesis (fmm-gs,
tcm-ff, planner) in the same table. Each function returns a
:class:`StudyTable`: a tidy DataFrame (one row per run, units in the column
names, ``thesis_*`` columns holding what the thesis reports for that row, NaN
where it reports nothing) plus notes. Thesis numbers come from
``calibration_data`` (tables face_sle_cases, paths_force_limits,
radial_immersion; parameter sets controller_gains, reported_values).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from calibration_data.geometry import PROBING_LINE_Y_MM
from controllers.contact import critical_radial_immersion_pct, engagement_geometry, min_force_over_period
from controllers.loop import ControllerConfig, SimulationSettings, simulate_pass
from controllers.metrics import max_stable_plant_gain, plant_gain, step_metrics
from controllers.pid import DiscretePID
from controllers.position_error import available_cases, position_error_case
from controllers.registry import default_gains
from controllers.runs import _process, improvement_pct, stiffness_for
from controllers.tuning import tune_pi
from thinwall_base.errors import UnknownModelError

__all__ = ["StudyTable", "STUDIES", "available_studies", "run_study", "case_study", "stiffness_study",
           "path_study", "immersion_study", "peripheral_study", "tuning_study", "planner_gain_over_tcm",
           "simulated_immersion_threshold_pct", "BEYOND_THESIS"]

#: Controllers beyond the thesis, compared in every study.
BEYOND_THESIS = ("fmm-gs", "tcm-ff", "planner")
#: (row label, controller, position-error estimate of the planner parts)
_FACE_ROWS = (("none", "none", "mean"), ("fmm", "fmm", "mean"), ("tcm", "tcm", "mean"),
              ("fmm-gs", "fmm-gs", "mean"), ("tcm-ff", "tcm-ff", "mean"), ("planner", "planner", "mean"),
              ("planner-exact", "planner", "exact"))

Progress = Callable[[str], None] | None


@dataclass(frozen=True, slots=True)
class StudyTable:
    """One study's results.

    Attributes
    ----------
    name, title : str
        Short name (``thinwall control sweep NAME``) and a title. [-]
    frame : pandas.DataFrame
        One row per run; units in the column names; ``thesis_*`` columns beside ours.
    notes : tuple of str
        What a reader must know (reconstructions, contradictions, gaps).
    passes : dict
        The :class:`controllers.loop.PassResult` of the runs the caller asked to keep
        (``keep_passes`` of :func:`case_study` and :func:`path_study`), by row key;
        empty by default (a pass holds every sample: megabytes). [-]
    """

    name: str
    title: str
    frame: object
    notes: tuple = ()
    passes: dict = field(default_factory=dict)

    def table(self):
        """A copy of the frame."""
        return self.frame.copy()

    def rows(self) -> list[dict]:
        """The rows as plain dicts (NaN kept as float nan)."""
        return self.frame.to_dict(orient="records")

    def to_text(self) -> str:
        """The table as fixed-width text, notes below."""
        import pandas as pd

        with pd.option_context("display.width", 250, "display.max_columns", None, "display.max_colwidth", 40):
            body = self.frame.to_string(index=False, float_format=lambda v: f"{v:.4g}")
        notes = "\n".join(f"  - {n}" for n in self.notes)
        return f"{self.title}\n{body}\n" + (f"notes:\n{notes}\n" if notes else "")


def _reported(key: str) -> float:
    import calibration_data

    params, _ = calibration_data.load_parameters("reported_values")
    return float(params[key]["value"])


def _frame(rows):
    import pandas as pd

    return pd.DataFrame(rows)


def _tick(progress: Progress, label: str) -> None:
    if progress is not None:
        progress(label)


def _config(controller: str, estimate: str, force_limit_N=None) -> ControllerConfig:
    return ControllerConfig(controller=controller, position_error_estimate=estimate, force_limit_N=force_limit_N)


# --- Table 4.3 ------------------------------------------------------------------------------

def case_study(settings: SimulationSettings = SimulationSettings(), *, cases=None, rows=_FACE_ROWS,
               progress: Progress = None, keep_passes=()) -> StudyTable:
    """Table 4.3: mean SLE of every controller for the position-error cases (straight pass).

    ``cases``: which of :func:`controllers.position_error.available_cases` (None = all).

    ``keep_passes``: (case, row label) keys whose passes the table keeps in ``passes``
    (the report draws them instead of running them again).
    """
    import calibration_data
    from stiffness.paths import path_by_name

    thesis, _ = calibration_data.load_table("face_sle_cases")
    thesis = thesis.set_index("case")
    process = _process("face", 100.0)
    stiffness = stiffness_for("measured")
    path = path_by_name("straight")
    thesis_force = {(1, "fmm"): _reported("case1_support_force_fmm"), (1, "tcm"): _reported("case1_support_force_tcm")}
    thesis_max_force = {(2, "tcm"): _reported("case2_support_force_tcm_max")}
    thesis_push = {(0, "fmm"): _reported("fmm_mean_push"), (0, "tcm"): _reported("tcm_mean_push")}
    out, kept = [], {}
    for case in (available_cases() if cases is None else cases):
        error = position_error_case(case)
        results = {}
        for label, controller, estimate in rows:
            _tick(progress, f"case {case} {label}")
            results[label] = simulate_pass(process, stiffness, path, position_error=error,
                                           controller=_config(controller, estimate), settings=settings)
            if (case, label) in keep_passes:
                kept[(case, label)] = results[label]
        base = float(np.mean(results["none"].surface_sle_mm)) if "none" in results else math.nan
        for label, controller, estimate in rows:
            s = results[label].summary()
            t_sle = {"none": "unsupported_mm", "fmm": "fmm_mm", "tcm": "tcm_mm"}.get(label)
            t_imp = {"fmm": "fmm_improvement_pct", "tcm": "tcm_improvement_pct"}.get(label)
            out.append({
                "case": case, "position_error": error.label, "controller": label,
                "mean_sle_mm": s["mean_sle_mm"], "improvement_pct": improvement_pct(s["mean_sle_mm"], base),
                "rms_sle_mm": s["rms_sle_mm"], "sle_range_mm": s["sle_range_mm"],
                "mean_support_force_N": s["mean_support_force_N"], "max_support_force_N": s["max_support_force_N"],
                "mean_push_mm": s["mean_push_mm"], "contact_lost": s["contact_lost"],
                "rise_time_s": s["rise_time_s"], "settling_time_s": s["settling_time_s"],
                "thesis_mean_sle_mm": float(thesis.loc[case, t_sle]) if t_sle else math.nan,
                "thesis_improvement_pct": (float(thesis.loc[case, t_imp]) if t_imp else
                                           (0.0 if label == "none" else math.nan)),
                "thesis_mean_support_force_N": thesis_force.get((case, label), math.nan),
                "thesis_max_support_force_N": thesis_max_force.get((case, label), math.nan),
                "thesis_mean_push_mm": thesis_push.get((case, label), math.nan),
            })
    notes = (
        "straight pass X-250 -> X0 at Y-6 mm, measured (least-squares parabola) stiffness map, Table 4.2 cut",
        "Case 2 uses a RECONSTRUCTED position-error profile (controllers.position_error): Fig 4.13 is not tabulated",
        "improvement = 1 - mean SLE / unsupported mean SLE (signed, as Table 4.3 counts it: 104 % = overcut)",
        "planner and tcm-ff know only the mean position error; planner-exact knows the whole profile",
        "thesis support forces: Case 1 about 48 N (FMM) and 472 N (TCM) mean; Case 2 TCM 'just under 900 N' max",
    )
    return StudyTable("cases", "Position-error cases (thesis Table 4.3)", _frame(out), notes, kept)


# --- Fig 4.20 / 4.21 -------------------------------------------------------------------------

def stiffness_study(settings: SimulationSettings = SimulationSettings(), *, multiples=None,
                    controllers=("fmm", "tcm") + BEYOND_THESIS, first_mm: float = 5.0,
                    progress: Progress = None) -> StudyTable:
    """Fig 4.20/4.21: step metrics and first-5 mm SLE of each controller on multiples of the map (Case 1)."""
    from stiffness.paths import straight_path

    if multiples is None:
        import calibration_data

        params, _ = calibration_data.load_parameters("reported_values")
        multiples = tuple(float(m) for m in params["stiffness_multiples"]["value"])
    process = _process("face", 100.0)
    error = position_error_case(1)
    path = straight_path(x_end_mm=-250.0 + first_mm)
    out = []
    for m in multiples:
        stiffness = stiffness_for("measured", m)
        base = simulate_pass(process, stiffness, path, position_error=error, settings=settings)
        base_sle = float(np.mean(base.surface_sle_mm))
        for controller in controllers:
            _tick(progress, f"stiffness x{m:g} {controller}")
            r = simulate_pass(process, stiffness, path, position_error=error,
                              controller=_config(controller, "mean"), settings=settings)
            s = r.summary()
            nominal = math.isclose(m, 1.0)
            out.append({
                "stiffness_multiple": m, "controller": controller,
                "start_stiffness_N_per_mm": float(r.stiffness_N_per_mm[0]),
                "rise_time_s": s["rise_time_s"], "settling_time_s": s["settling_time_s"],
                "loop_gain": r.step.loop_gain if r.step else math.nan,
                "mean_sle_mm": s["mean_sle_mm"], "rms_sle_mm": s["rms_sle_mm"],
                "sle_at_end_mm": r.mean_over(first_mm - 0.5, first_mm),
                "unsupported_sle_mm": base_sle,
                "thesis_rise_time_s": _reported_step("rise") if nominal and controller in ("fmm", "tcm") else math.nan,
                "thesis_settling_time_s": (_reported_step("settling") if nominal and controller in ("fmm", "tcm")
                                           else math.nan),
            })
    notes = (
        "step metrics of the loop linearised at the pass start (X-250: k = 2035 N/mm x multiple), step_info (python-control's definition, restated in numpy)",
        "thesis Fig 4.20 is not tabulated: it states TCM is unaffected by the stiffness and FMM is faster on "
        "stiffer walls; only the nominal 0.06 s rise / 0.1 s settling (Fig 4.7, 4.10) are numbers",
        f"mean_sle_mm / rms_sle_mm: form error over the first {first_mm:g} mm with the Case 1 position error "
        f"(-0.1161 mm), as Fig 4.21; sle_at_end_mm: mean over its last 0.5 mm",
        "fmm-gs schedules Eq 4.1 on k_ref/k(x) with k_ref = 2035 N/mm: its loop is the nominal one at every multiple",
    )
    return StudyTable("stiffness", "Stiffness multiples (thesis Eq 4.4, Fig 4.20, 4.21)", _frame(out), notes)


def _reported_step(kind: str) -> float:
    import calibration_data

    params, _ = calibration_data.load_parameters("controller_gains")
    return float(params["spec"]["rise_time_s" if kind == "rise" else "reported_settling_time_s"])


# --- Table 4.4 ------------------------------------------------------------------------------

def path_study(settings: SimulationSettings = SimulationSettings(), *, paths=("rectangle", "circle"),
               force_limit_N: float | None = None, controllers=("fmm", "tcm") + BEYOND_THESIS,
               progress: Progress = None, keep_passes=()) -> StudyTable:
    """Table 4.4: rectangle and circle on the separable map, normal and safe, Case 2 position error.

    ``keep_passes``: (path, row label) keys whose passes the table keeps in ``passes``.
    """
    import calibration_data
    from stiffness.paths import path_by_name

    if force_limit_N is None:
        params, _ = calibration_data.load_parameters("controller_gains")
        force_limit_N = float(params["safe_mode"]["force_limit_N"])
    thesis, _ = calibration_data.load_table("paths_force_limits")
    thesis = thesis.set_index("path")
    process = _process("face", 100.0)
    stiffness = stiffness_for("separable")
    error = position_error_case(2)
    out, kept = [], {}
    for name in paths:
        path = path_by_name(name)
        _tick(progress, f"{name} unsupported")
        base = simulate_pass(process, stiffness, path, position_error=error, settings=settings)
        base_sle = float(np.mean(base.surface_sle_mm))
        runs = [("unsupported", base)]
        for controller in controllers:
            for limit in (None, force_limit_N):
                label = controller if limit is None else f"{controller}_safe"
                _tick(progress, f"{name} {label}")
                runs.append((label, simulate_pass(process, stiffness, path, position_error=error,
                                                  controller=_config(controller, "mean", limit), settings=settings)))
        for label, r in runs:
            if (name, label) in keep_passes:
                kept[(name, label)] = r
            s = r.summary()
            key = {"unsupported": "unsupported", "fmm": "fmm", "tcm": "tcm", "fmm_safe": "fmm_safe",
                   "tcm_safe": "tcm_safe"}.get(label)
            row = thesis.loc[name] if name in thesis.index else None
            out.append({
                "path": name, "controller": label, "force_limit_N": r.force_limit_N if r.force_limit_N else math.nan,
                "mean_position_error_mm": s["mean_position_error_mm"],
                "mean_stiffness_N_per_mm": s["mean_stiffness_N_per_mm"],
                "mean_sle_mm": s["mean_sle_mm"], "improvement_pct": improvement_pct(s["mean_sle_mm"], base_sle),
                "rms_sle_mm": s["rms_sle_mm"],
                "mean_support_force_N": s["mean_support_force_N"], "max_support_force_N": s["max_support_force_N"],
                "contact_lost": s["contact_lost"],
                "thesis_position_error_mm": float(row["position_error_mm"]) if row is not None else math.nan,
                "thesis_stiffness_N_per_mm": float(row["stiffness_N_per_mm"]) if row is not None else math.nan,
                "thesis_mean_sle_mm": float(row[f"sle_{key}_mm"]) if (row is not None and key) else math.nan,
                "thesis_improvement_pct": (float(row[f"improvement_{key}_pct"]) if (row is not None and key and
                                           key != "unsupported") else (0.0 if key == "unsupported" else math.nan)),
            })
    notes = (
        "separable map (measured k(x) x beam ratio r(y), r = 1 at the top edge), Case 2 RECONSTRUCTED position "
        "error along the distance travelled; safe = support force capped at the ball-caster limit",
        "the rectangle is the corrected one (the printed corner list repeats (-90, 0)), see stiffness.paths",
        "our separable map is stiffer than the thesis's on both paths (mean k above Table 4.4): a safe-mode "
        "push of F/k then removes less error, so TCM_safe improves less than the thesis's 62 % / 14 %",
        "under the force limit every support-side controller saturates at the same push F/k wherever the "
        "needed force exceeds the limit: no planner or feedforward can beat that (circle: everywhere)",
    )
    return StudyTable("paths", "Force limits and complex paths (thesis Table 4.4, App. B.5/B.6)", _frame(out), notes,
                      kept)


# --- Table 4.5 ------------------------------------------------------------------------------

def simulated_immersion_threshold_pct(*, depth_mm: float | None = None, disc_height_mm: float = 0.01,
                                      tolerance_pct: float = 0.005) -> float:
    """Radial immersion below which the *force model's* Fz reaches zero between teeth. [%]

    Bisection on b/D of :func:`controllers.contact.min_force_over_period` at the
    nominal axial depth (FMM keeps the depth there): the simulation's own
    criterion, to be compared with the geometric one.
    """
    process = _process("face", 100.0)
    depth = process.cut.axial_depth_mm if depth_mm is None else depth_mm
    lo, hi = 1.0, 100.0      # hi: contact holds, lo: a gap

    def gap(pct):
        return min_force_over_period(process.with_radial_immersion(pct), depth, disc_height_mm=disc_height_mm) <= 0

    if gap(hi):
        return 100.0
    while hi - lo > tolerance_pct:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if gap(mid) else (lo, mid)
    return 0.5 * (lo + hi)


def immersion_study(settings: SimulationSettings = SimulationSettings(), *, percents=None,
                    controllers=("fmm", "tcm") + BEYOND_THESIS, progress: Progress = None) -> StudyTable:
    """Table 4.5: FMM (and the others) from 100 % radial immersion down; where contact is lost and why."""
    import calibration_data
    from stiffness.paths import path_by_name

    thesis, _ = calibration_data.load_table("radial_immersion")
    thesis = thesis.set_index("immersion_pct")
    if percents is None:
        percents = tuple(float(p) for p in thesis.index)
    stiffness = stiffness_for("measured")
    path = path_by_name("straight")
    out = []
    for pct in percents:
        process = _process("face", float(pct))
        geometry = engagement_geometry(process.tool, process.cut.radial_depth_mm, process.cut.axial_depth_mm)
        _tick(progress, f"immersion {pct:g} % unsupported")
        base = simulate_pass(process, stiffness, path, settings=settings)
        base_sle = float(np.mean(base.surface_sle_mm))
        for controller in controllers:
            _tick(progress, f"immersion {pct:g} % {controller}")
            r = simulate_pass(process, stiffness, path, controller=_config(controller, "mean"), settings=settings)
            s = r.summary()
            event = r.contact.event("cutting_force_zero")
            viable = thesis.loc[pct, "fmm_successful"] if pct in thesis.index else None
            out.append({
                "radial_immersion_pct": float(pct), "controller": controller,
                "engaged_arc_deg": geometry.engaged_arc_deg, "helix_lag_deg": geometry.helix_lag_deg,
                "pitch_deg": geometry.pitch_deg, "gap_deg": geometry.gap_deg,
                "geometric_contact": geometry.continuous,
                "cutting_force_zero": event is not None,
                "first_zero_force_time_s": event.first_time_s if event else math.nan,
                "first_zero_force_x_mm": event.first_x_mm if event else math.nan,
                "min_cutting_force_N": float(np.min(r.cutting_force_N)),
                "max_cutting_force_N": float(np.max(r.cutting_force_N)),
                "contact_lost": s["contact_lost"], "mean_sle_mm": s["mean_sle_mm"], "rms_sle_mm": s["rms_sle_mm"],
                "improvement_pct": improvement_pct(s["mean_sle_mm"], base_sle),
                "mean_support_force_N": s["mean_support_force_N"],
                "thesis_fmm_successful": (bool(viable) if viable is not None else None) if controller == "fmm" else None,
            })
    process = _process("face", 100.0)
    critical = critical_radial_immersion_pct(process.tool, process.cut.axial_depth_mm)
    simulated = simulated_immersion_threshold_pct()
    notes = (
        f"geometric threshold (engaged arc acos(1 - 2b/D) + helix lag 2 tan|beta| a/D = pitch 2 pi/N): "
        f"{critical:.2f} % radial immersion",
        f"force-model threshold (Fz reaches 0 between teeth, 0.01 mm discs, 0.02 deg steps): {simulated:.2f} %",
        "thesis Table 4.5: FMM works at 65 %, fails at 64 % (and at 60 %)",
        "contact loss here is the cutting force that presses the wall onto the support reaching 0 between "
        "teeth (Fig 4.23); it is a property of the cut, so every controller sees it; with a period-averaged "
        "force measurement our FMM still regulates the mean force and does not 'crash' as Simulink did",
    )
    return StudyTable("immersion", "Radial immersion (thesis Table 4.5, Fig 4.23)", _frame(out), notes)


# --- §4.2.2 ---------------------------------------------------------------------------------

def _sle_near(result, x_mm: float, half_width_mm: float = 1.25) -> float:
    mask = (np.abs(result.x_mm - x_mm) <= half_width_mm) & result.generating
    return float(np.mean(result.sle_mm[mask])) if np.any(mask) else math.nan


def peripheral_study(settings: SimulationSettings = SimulationSettings(), *, forces_N=(0, 60, 120, 200, 280, 450, 600),
                     controllers=("fmm", "tcm") + BEYOND_THESIS, progress: Progress = None) -> StudyTable:
    """§4.2.2: peripheral milling (Table 4.1) with FCM at constant support forces, and the others."""
    from stiffness.paths import path_by_name

    process = _process("peripheral", 100.0)
    stiffness = stiffness_for("measured")
    path = path_by_name("straight")
    runs = []
    for force in forces_N:
        _tick(progress, f"peripheral fcm {force:g} N")
        controller = "none" if force == 0 else "fcm"
        runs.append((controller if force == 0 else f"fcm {force:g} N", float(force),
                     simulate_pass(process, stiffness, path, controller=ControllerConfig(
                         controller=controller, target_force_N=None if force == 0 else float(force)),
                         settings=settings)))
    for controller in controllers:
        _tick(progress, f"peripheral {controller}")
        runs.append((controller, math.nan, simulate_pass(process, stiffness, path,
                                                        controller=_config(controller, "mean"), settings=settings)))
    base = next(r for label, _f, r in runs if label == "none")
    base_sle = float(np.mean(base.surface_sle_mm))
    base_peak = float(np.max(base.cutting_force_N))
    thesis = {0.0: {"thesis_max_cutting_force_N": _reported("peripheral_max_Fy_simulated"),
                    "thesis_sle_at_x_minus125_mm": _reported("peripheral_sle_unsupported_min"),
                    "thesis_sle_at_x0_mm": _reported("peripheral_sle_unsupported_max")},
              280.0: {"thesis_max_cutting_force_N": _reported("peripheral_max_Fy_280N_support"),
                      "thesis_min_push_mm": _reported("peripheral_push_280N_min"),
                      "thesis_max_push_mm": _reported("peripheral_push_280N_max"),
                      "thesis_sle_decrease_mm": _reported("peripheral_sle_mean_decrease_280N"),
                      "thesis_improvement_pct": _reported("peripheral_sle_mean_decrease_280N_pct")},
              450.0: {"thesis_mean_cutting_force_N": _reported("peripheral_cutting_force_at_450N_support")},
              600.0: {"thesis_mean_cutting_force_N": _reported("peripheral_cutting_force_at_600N_support")}}
    out = []
    for label, force, r in runs:
        s = r.summary()
        settled = r.time_s > 0.2     # the push range after the FCM's start-up (0.1 s settling)
        row = {
            "controller": label, "target_force_N": force, "mean_support_force_N": s["mean_support_force_N"],
            "min_push_mm": float(np.min(r.push_mm[settled])), "max_push_mm": float(np.max(r.push_mm)),
            "max_cutting_force_N": float(np.max(r.cutting_force_N)),
            "max_cutting_force_increase_pct": 100.0 * (float(np.max(r.cutting_force_N)) / base_peak - 1.0),
            "mean_peak_cutting_force_N": float(np.mean(r.cutting_force_N[r.generating])),
            "mean_sle_mm": s["mean_sle_mm"], "rms_sle_mm": s["rms_sle_mm"],
            "sle_decrease_mm": base_sle - s["mean_sle_mm"],
            "improvement_pct": improvement_pct(s["mean_sle_mm"], base_sle),
            "sle_at_x_minus125_mm": _sle_near(r, -125.0), "sle_at_x0_mm": _sle_near(r, -1.25),
            "contact_lost": s["contact_lost"],
        }
        for key in ("thesis_max_cutting_force_N", "thesis_mean_cutting_force_N", "thesis_min_push_mm",
                    "thesis_max_push_mm", "thesis_sle_at_x_minus125_mm", "thesis_sle_at_x0_mm",
                    "thesis_sle_decrease_mm", "thesis_improvement_pct"):
            row[key] = thesis.get(force, {}).get(key, math.nan) if label.startswith(("fcm", "none")) else math.nan
        out.append(row)
    notes = (
        "Table 4.1 cut, straight pass, measured stiffness map; the wall's deflection changes the radial depth b' "
        "and the deflecting force is Fy on the tool",
        "SLE is read at the peak force of every tooth period (the thesis's Fig 4.3: 0.098 mm = 447 N / k(-125)); "
        "3 deg sampling catches the peak within about 1 % (the planner uses the exact peak, so it overcuts ~3 um)",
        "the thesis's 468 N / 478 N at 450 N / 600 N are called 'average cutting forces', but the pulses' mean Fy "
        "is only ~75 N; they are the pulse peaks (compare mean_peak_cutting_force_N: ours 446 N / 457 N)",
        "sle_at_x0_mm is the mean over the last 2.5 mm of the pass; the thesis's 0.231 mm at X 0 reflects its "
        "lower edge stiffness (about 1806 N/mm vs our parabola's 2035 N/mm)",
        "FMM here regulates the mean total force (a dynamometer averages the pulses), not the peak; TCM measures "
        "the generated surface",
    )
    return StudyTable("peripheral", "Peripheral force control (thesis §4.2.2, Fig 4.4, 4.5)", _frame(out), notes)


# --- §4.3.2 tuning --------------------------------------------------------------------------

def tuning_study(*, period_s: float = 0.01, settling_time_s: float | None = None,
                 progress: Progress = None) -> StudyTable:
    """Tuned PI gains for the settling target on the linearised plant at the pass start vs Eq 4.1/4.2."""
    import calibration_data
    from controllers.loop import force_operating_point, thesis_tuning_stiffness

    params, _ = calibration_data.load_parameters("controller_gains")
    if settling_time_s is None:
        settling_time_s = float(params["spec"]["settling_time_s"])
    process = _process("face", 100.0)
    k_start = thesis_tuning_stiffness()
    k_max = float(stiffness_for("measured").stiffness_N_per_mm(-125.0, PROBING_LINE_Y_MM))
    _, slope = force_operating_point(process, process.cut.axial_depth_mm, settings=SimulationSettings(period_s=period_s))
    out = []
    for controller, signal in (("fmm", "total_force"), ("tcm", "thickness_error")):
        thesis_gains = default_gains(controller)
        plant = plant_gain(signal, k_start, slope)
        for integrator in ("forward", "backward"):
            _tick(progress, f"tuning {controller} {integrator}")
            tuned = tune_pi(plant, settling_time_s=settling_time_s, period_s=period_s, integrator=integrator,
                            input_unit=thesis_gains.input_unit)
            pid = DiscretePID(gains=thesis_gains, period_s=period_s, integrator=integrator)
            thesis_m = step_metrics(pid, plant)
            delayed = step_metrics(pid, plant, delay_periods=1)
            delayed_mid = step_metrics(pid, plant_gain(signal, k_max, slope), delay_periods=1)
            limit = max_stable_plant_gain(pid, delay_periods=1)
            out.append({
                "controller": controller, "integrator": integrator, "plant_gain": plant,
                "tuning_stiffness_N_per_mm": k_start, "settling_target_s": settling_time_s,
                "tuned_kp": tuned.gains.kp, "tuned_ki": tuned.gains.ki,
                "ki_band_low": tuned.ki_band[0], "ki_band_high": tuned.ki_band[1],
                "tuned_rise_time_s": tuned.metrics.rise_time_s, "tuned_settling_time_s": tuned.metrics.settling_time_s,
                "thesis_kp": thesis_gains.kp, "thesis_ki": thesis_gains.ki,
                "thesis_gains_rise_time_s": thesis_m.rise_time_s,
                "thesis_gains_settling_time_s": thesis_m.settling_time_s,
                "thesis_in_band": tuned.contains(thesis_gains),
                "thesis_ki_over_tuned": thesis_gains.ki / tuned.gains.ki,
                "one_period_delay_settling_time_s": delayed.settling_time_s,
                "one_period_delay_settling_mid_wall_s": delayed_mid.settling_time_s,
                "one_period_delay_max_stable_plant_gain": limit,
                "thesis_rise_time_s": _reported_step("rise"), "thesis_settling_time_s": _reported_step("settling"),
            })
    notes = (
        f"plant linearised at the pass start (k = {k_start:.1f} N/mm, dFz/da = {slope:.2f} N/mm); "
        "the tuner keeps Kp = Ki T / 2 (the structure of Eq 4.1/4.2: a Tustin integrator) and finds the "
        "smallest |Ki| settling within the target; the band holds every Ki with the same (whole-period) settling",
        "forward = Simulink's Discrete PID integrator (reproduces Fig 4.7/4.10), backward = App. C.4 Eq 6.7 as printed",
        f"one_period_delay_*: the same gains when the measurement is one period old (a real PLC), at the pass "
        f"start and at mid-wall (k = {k_max:.0f} N/mm), and the largest plant gain that loop tolerates "
        f"(FMM: N/mm, about the wall stiffness; TCM: mm/mm, the plant is about -1); the thesis's Simulink "
        f"loop has no delay",
    )
    return StudyTable("tuning", "PI tuning for the 100 ms settling target vs thesis Eq 4.1/4.2", _frame(out), notes)


# --- planner vs TCM -------------------------------------------------------------------------

def planner_gain_over_tcm(tables) -> object:
    """Rows comparing planner and tcm-ff with TCM in each study table (where both ran).

    Returns a DataFrame: study, row key, TCM mean/rms SLE, the other's, and the
    reduction of |mean SLE| and of RMS SLE relative to TCM. [mm, %]
    """
    import pandas as pd

    out = []
    for table in tables:
        frame = table.frame
        if "controller" not in frame.columns or "mean_sle_mm" not in frame.columns:
            continue
        keys = [c for c in ("case", "stiffness_multiple", "path", "radial_immersion_pct") if c in frame.columns]
        for group, rows in (frame.groupby(keys) if keys else [((), frame)]):
            by = rows.set_index("controller")
            for safe in ("", "_safe"):
                if f"tcm{safe}" not in by.index:
                    continue
                ref = by.loc[f"tcm{safe}"]
                for other in (f"planner{safe}", f"tcm-ff{safe}", "planner-exact" if not safe else None):
                    if other is None or other not in by.index:
                        continue
                    o = by.loc[other]
                    rms_ref = ref.get("rms_sle_mm", math.nan)
                    rms_o = o.get("rms_sle_mm", math.nan)
                    out.append({
                        "study": table.name,
                        "key": (group[0] if len(group) == 1 else group) if isinstance(group, tuple) and group else
                        (group if not isinstance(group, tuple) else "all"),
                        "reference": f"tcm{safe}", "controller": other,
                        "reference_mean_sle_mm": ref["mean_sle_mm"], "mean_sle_mm": o["mean_sle_mm"],
                        "abs_mean_reduction_pct": 100.0 * (1 - abs(o["mean_sle_mm"]) / abs(ref["mean_sle_mm"]))
                        if ref["mean_sle_mm"] else math.nan,
                        "reference_rms_sle_mm": rms_ref, "rms_sle_mm": rms_o,
                        "rms_reduction_pct": 100.0 * (1 - rms_o / rms_ref) if rms_ref else math.nan,
                    })
    return pd.DataFrame(out)


STUDIES = {"cases": case_study, "stiffness": stiffness_study, "paths": path_study, "immersion": immersion_study,
           "peripheral": peripheral_study, "tuning": tuning_study}


def available_studies() -> list[str]:
    return list(STUDIES)


def run_study(name: str, settings: SimulationSettings = SimulationSettings(), *,
              progress: Progress = None) -> StudyTable:
    """Run a study by name (``thinwall control sweep NAME``)."""
    try:
        study = STUDIES[name]
    except (KeyError, TypeError):
        raise UnknownModelError(f"unknown study {name!r}; known studies: {', '.join(available_studies())}") from None
    if name == "tuning":
        return study(period_s=settings.period_s, progress=progress)
    return study(settings, progress=progress)
