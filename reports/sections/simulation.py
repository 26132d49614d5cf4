"""Section: virtual machining, a time-domain simulation of the supported pass (issue 19).

The thesis wall's lowest FE plate modes (Rayleigh damping, as the stability section and the SLE
benchmark's FRFs), Table 3.4's cut along the middle of the wall with the support head (the
peripheral trials' rubber roller at 120 N, force control) moving with the tool:
:func:`simulation.simulate_pass` leaves the machined surface over the pass and the cut's height,
the cutting and support forces, and the chatter verdict from the once-per-tooth sampled motion.
One figure holds the issue's four panels (surface image, the probing line next to the static,
frequency and EPM models, the force histories, the spectrum with the chatter frequency marked).
Then the simulation as an SLE model (``sle_models.simulated``) on Table 6.3, from the benchmark
section's own run (no second computation).

:func:`pass_section` is shared with ``thinwall report --part`` (``thinwall.pipelines.report``).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from reports.content import ReportFigure, ReportTable, SectionResult
from reports.sections import section_title
from reports.thesis import table_source

__all__ = ["build", "pass_section", "simulated_pass", "PASS_X_MM", "N_MODES", "SUPPORT_FORCE_N", "HEAD",
           "SHORTCUT_MODELS"]

KEY = "simulation"
#: The simulated stretch of the pass: the middle 100 mm of the wall (the full 250 mm costs 2.5 times as
#: much; the wall's ends are in the benchmark's Table 6.3 positions). [mm]
PASS_X_MM = (-75.0, -175.0)
#: FE modes simulated: the lowest three hold 95 % of the probing line's static compliance; the fourth
#: (3.2 kHz) would need 340 steps per tooth with the head on. [-]
N_MODES = 3
#: Push of the head and the head of the peripheral trials (calibration_data support_heads). [N], [-]
SUPPORT_FORCE_N, HEAD = 120.0, "rubber_roller"
#: Models beside the simulation in the benchmark table. [-]
SHORTCUT_MODELS = ("simulation", "frequency", "static", "epm")


def simulated_pass(scenario, wall, *, x_range, probe_y_mm: float, head=None):
    """Simulate the pass at the fewest accepted steps per tooth (``simulation.minimum_steps_per_tooth``)."""
    from simulation import minimum_steps_per_tooth, simulate_pass

    tooth_period = 60.0 / (scenario.tool.flutes * scenario.cut.rpm)
    steps = minimum_steps_per_tooth(wall, tooth_period, head=head, x_mm=np.linspace(*x_range, 5), y_mm=probe_y_mm,
                                    least=100)
    return simulate_pass(scenario, wall, x_start_mm=x_range[0], x_stop_mm=x_range[1], head=head,
                         steps_per_tooth=steps, reference_y_mm=probe_y_mm)


def pass_section(*, key: str, title: str, result, probe_y_mm: float, shortcuts: dict, source: str,
                 what: str, tables=(), notes=(), extra_answer: str = "") -> SectionResult:
    """The section of one simulated pass: the answer first, the four-panel figure, the tables given."""
    from reports.figures_simulation import simulation_figure

    xs, line = result.sle_along(probe_y_mm)
    probe = float(result.surface_y_mm[int(np.argmin(np.abs(result.surface_y_mm - probe_y_mm)))])
    peak = float(np.nanmax(np.abs(line))) if np.any(np.isfinite(line)) else float("nan")
    from simulation.chatter import SATURATED_RATIO

    c = result.chatter
    verdict = "is **stable**"
    if c.chatter:
        verdict = "**chatters**" + (f" at {c.frequency_Hz:.0f} Hz" if c.frequency_Hz else "")
        if c.non_synchronous_ratio < SATURATED_RATIO:   # not grown to a limit cycle: say how far it got
            vibration = float(np.ptp(result.wall_at_cut_mm[-(result.wall_at_cut_mm.size // 10):]))
            verdict += (f" (marginally: growing {100 * c.growth_per_tooth:.2g} % per tooth, but by the end of the "
                        f"pass the non-synchronous motion is only {100 * c.non_synchronous_ratio:.2g} % of the "
                        f"vibration, about {1e3 * c.non_synchronous_ratio * vibration:.2g} µm)")
    others = ", ".join(f"{name} {1e3 * float(np.max(np.abs(v))):.0f} µm" for name, v in shortcuts.items())
    contact = ("" if not result.supported else
               " The head never loses contact." if not result.contact_lost_mm else
               f" The head loses contact over {len(result.contact_lost_mm)} stretch(es), first at "
               f"x = {result.contact_lost_mm[0][0]:.0f} mm.")
    answer = (f"The simulated pass {verdict}; the largest |SLE| on the probing line Yw = {probe:.2f} mm is "
              f"{1e3 * peak:.0f} µm" + (f" (the shortcut models: {others})" if others else "") + "." + contact
              + (" " + extra_answer if extra_answer else ""))
    span = abs(result.x_mm[-1] - result.x_mm[0])
    intro = (f"{what} Simulated: {span:.0f} mm of pass, {result.time_s.size:,} steps ({result.steps_per_tooth} per "
             f"tooth), {result.n_discs} axial discs x {result.inputs.get('flutes', '?')} flutes, the regenerative "
             f"chip of every disc and flute and the exact modal update (`thinwall simulate`). Chatter is judged "
             f"from the once-per-tooth samples of the wall's motion (non-synchronous ratio "
             f"{result.chatter.non_synchronous_ratio:.1e}, growth {result.chatter.growth_per_tooth:+.1e} per tooth).")
    caption = ("Virtual machining: the machined surface (SLE over x and height, one colour scale), the probing "
               "line next to the shortcut models, the cutting and support forces (min-max per tooth), and the "
               "spectrum of the wall's motion at the cut (tooth harmonics dotted, chatter frequency marked)")
    summary = {"chatter": bool(result.chatter.chatter),
               "chatter_frequency_Hz": result.chatter.frequency_Hz if result.chatter.chatter else None,
               "probe_max_sle_mm": peak, "max_sle_mm": result.max_sle_mm,
               "contact_lost_mm": result.contact_lost_mm, "steps_per_tooth": result.steps_per_tooth,
               **{f"{k}_max_sle_mm": float(np.max(np.abs(v))) for k, v in shortcuts.items()}}
    return SectionResult(key=key, title=title, answer=answer, intro=intro,
                         figures=(ReportFigure(name=f"{key}_virtual_machining",
                                               figure=simulation_figure(result, probe_y_mm=probe,
                                                                        shortcuts=shortcuts),
                                               caption=caption, source=source),),
                         tables=tuple(tables), notes=tuple(notes) + tuple(result.warnings), summary=summary)


def _thesis_wall(context, probe_y_mm: float):
    """(FE map, modes, ModalWall, FRF at x): the wall's own damping (Rayleigh), as the benchmark's FRFs."""
    from simulation import ModalWall
    from stiffness.modal import modal_analysis, point_frf

    smap = context.stiffness_map("plate")
    basis = modal_analysis(smap, N_MODES)

    def frf_at(x):
        return point_frf(smap, x, probe_y_mm, modes=basis)

    zeta = frf_at(-125.0).damping_ratio      # modal damping ratios: the same at every point
    wall = ModalWall.from_fe(smap, basis, zeta, source=f"FE plate, lowest {N_MODES} modes, Rayleigh damping")
    return smap, basis, wall, frf_at


def _benchmark_table(context):
    """Per model and support force, the in-sample RMS error on Table 6.3 (the benchmark section's run)."""
    from reports.sections.benchmark import benchmark_study

    study = benchmark_study(context)
    result, case = study["result"], study["case"]
    scores = result.scores[(result.scores.validation == "in-sample") & result.scores.model.isin(SHORTCUT_MODELS)]
    table = scores.pivot(index="model", columns="support_force_N", values="rms_mm").reindex(
        [m for m in SHORTCUT_MODELS if m in set(scores.model)])
    table.columns = [f"rms_{f:g}N_mm" for f in table.columns]
    overall = result.overall().set_index(["model", "validation"])
    table["rms_all_mm"] = [float(overall.loc[(m, "in-sample"), "rms_mm"]) for m in table.index]
    info = {}
    if "simulation" in table.index:
        from sle_models import predict_sle

        info = predict_sle("simulation", case, 0.0).info      # cached: the benchmark ran it
    return table.reset_index(), info


def build(context) -> SectionResult:
    from forcecoef.scenario import load_scenario
    from sle_models.simulated import shortcut_sle
    from stiffness.contact import support_head
    from simulation import SupportHead

    scenario = load_scenario("scenario_peripheral")
    probe_y = -6.0
    smap, basis, wall, frf_at = _thesis_wall(context, probe_y)
    coupling = support_head(HEAD).coupling(SUPPORT_FORCE_N, control="force")
    head = SupportHead(stiffness_N_per_mm=coupling.stiffness_N_per_mm, damping_Ns_per_mm=coupling.damping_Ns_per_mm,
                       preload_N=SUPPORT_FORCE_N, height_mm=probe_y, source=HEAD)
    result = context.memo("simulation:pass", lambda: simulated_pass(scenario, wall, x_range=PASS_X_MM,
                                                                    probe_y_mm=probe_y, head=head))
    xs, _ = result.sle_along(probe_y)
    shortcuts = shortcut_sle(scenario, xs, probe_y, SUPPORT_FORCE_N, stiffness_map=smap, frf_at=frf_at)
    table, info = _benchmark_table(context)
    rms = dict(zip(table.model, table.rms_all_mm))
    chat = info.get("chatter", [])
    extra = ""
    if "simulation" in rms:
        extra = (f"As an SLE model on Table 6.3 (FRF modes to 4 kHz, the support as a constant force) the "
                 f"simulation's RMS error is {1e3 * rms['simulation']:.0f} µm, against frequency "
                 f"{1e3 * rms.get('frequency', math.nan):.0f}, static {1e3 * rms.get('static', math.nan):.0f} and "
                 f"EPM {1e3 * rms.get('epm', math.nan):.0f} µm; it chatters at {sum(chat)} of the {len(chat)} "
                 "positions, where the thesis cut this wall and reported no chatter.")
    notes = (
        "The thesis reports no chatter at this cut; the simulation (as the lobes of the stability section) finds "
        "the 10 mm cut beyond the plate model's limit. What Table 6.3 contradicts is the modelled dynamics (the FE "
        "plate's Rayleigh damping and clamping), not the time integration: on a stable cut the simulation equals "
        "the frequency-domain SLE within 1 µm (tests/simulation).",
        f"Kept modes: the lowest {N_MODES} (to {basis.natural_frequency_Hz[-1]:.0f} Hz). The pass covers "
        f"x = {PASS_X_MM[0]:g} .. {PASS_X_MM[1]:g} mm; `thinwall simulate --part thesis` runs any stretch.",
        "A verdict with a non-synchronous ratio below about 1e-3 on an FE wall with a stiff head is not reliable: "
        "the head's mode shapes are held constant over each 1 mm segment of the pass, and the jump at each "
        "segment boundary excites a small transient (about 0.01 µm here) that the once-per-tooth detector "
        "counts as non-synchronous motion; the Table 6.3 runs (uniform modes, no segments) are free of it.",
    )
    tables = (ReportTable(name="simulation_table_6_3_rms", frame=table,
                          caption="RMS error against Table 6.3 per support force, the simulation next to the "
                                  "frequency, static and EPM models (in-sample; none of these four is identified "
                                  "from the table)",
                          source=table_source("sle_measured")),)
    what = (f"Table 3.4's cut (a = {scenario.cut.axial_depth_mm:g} mm, b = {scenario.cut.radial_depth_mm:g} mm, "
            f"{scenario.cut.rpm:g} rpm, down milling) along the thesis wall (FE plate, {N_MODES} modes), the "
            f"{HEAD.replace('_', ' ')} pushing {SUPPORT_FORCE_N:g} N behind the tool "
            f"(contact {coupling.stiffness_N_per_mm:.0f} N/mm).")
    return pass_section(key=KEY, title=section_title(KEY), result=result, probe_y_mm=probe_y, shortcuts=shortcuts,
                        source="FE plate of the thesis wall; Table 3.4; calibration_data support_heads",
                        what=what, tables=tables, notes=notes, extra_answer=extra)

