"""Section 2: cutting-force histories like thesis Fig 3.7, 3.9 and 3.11.

Forces on the tool (tool frame: X feed, Y normal to the wall, Z tool axis)
from :func:`forcecoef.model.simulate_forces` for the three shipped scenarios:
peripheral milling (Table 3.4), face milling with the +35 deg helix (Table
3.5, which pulls the wall off the support) and with the -35 deg helix (Table
4.2, which pushes it onto the support). The peripheral scenario is also run
at c = 0.1 mm/tooth, the feed of paper D.2's tests, whose 430 N is the rigid
-wall maximum; the thesis's 447 N at c = 0.107 mm/tooth comes from its SLE
simulation of the deflecting wall (section 4 of this report).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd

from reports.content import ReportFigure, ReportTable, SectionResult
from reports.figures import COLORS, new_figure
from reports.sections import section_title
from reports.thesis import comparison_frame, reported_value, table_source

__all__ = ["build", "force_history", "STEPS_PER_REV", "REVOLUTIONS"]

KEY = "forces"
#: Angular resolution of the histories: 0.5 deg resolves the entry/exit of a
#: 2 mm radial immersion on a D20 tool (engaged arc 36.9 deg). [samples/rev]
STEPS_PER_REV = 720
#: Two spindle turns, as the thesis's plots show several tooth periods. [rev]
REVOLUTIONS = 2.0

_FIGURES = (
    # scenario, figure name, thesis figure, components, operation
    ("scenario_peripheral", "fig_3_7_peripheral_forces", "Fig 3.7", ("Fx_N", "Fy_N"), "Peripheral milling"),
    ("scenario_face_positive_helix", "fig_3_9_face_forces_helix_plus35", "Fig 3.9", ("Fx_N", "Fy_N", "Fz_N"),
     "Face milling (slot)"),
    ("scenario_face", "fig_3_11_face_forces_helix_minus35", "Fig 3.11", ("Fx_N", "Fy_N", "Fz_N"),
     "Face milling (slot)"),
)


def _conditions(scenario) -> str:
    """The scenario's tool and cut in a line, read from the scenario itself."""
    tool, cut = scenario.tool, scenario.cut
    return (f"{tool.flutes}-flute D{tool.diameter_mm:g}, helix {tool.helix_deg:+g} deg, a = {cut.axial_depth_mm:g} mm, "
            f"b = {cut.radial_depth_mm:g} mm, {cut.rpm:g} rpm, c = {cut.feed_mm_per_tooth:g} mm")


def force_history(context, scenario_name, feed=None):
    """Force history of a shipped scenario (optionally at another feed [mm]), memoised."""
    from forcecoef.model import simulate_forces
    scenario = context.scenario(scenario_name)
    cut = scenario.cut if feed is None else dataclasses.replace(scenario.cut, feed_mm_per_tooth=feed)
    return context.memo(f"history:{scenario_name}:{feed}", lambda: simulate_forces(
        scenario.tool, cut, scenario.coefficients, steps_per_rev=STEPS_PER_REV, revolutions=REVOLUTIONS))


def _figure(history, components, title, thesis_fig):
    fig, axes = new_figure(width_in=7.0, height_in=3.2)
    ax = axes[0, 0]
    for color, name in zip(COLORS, components):
        ax.plot(history.angle_deg, getattr(history, name), color=color, linewidth=1.2,
                label=f"{name[:2]} on the tool")
    ax.axhline(0.0, color="black", linewidth=0.6)
    ax.set_xlabel("spindle rotation angle [deg]")
    ax.set_ylabel("force on the tool [N]")
    ax.set_title(f"{title}\n(like thesis {thesis_fig})")
    ax.legend(fontsize=8, loc="best")
    return fig


def _stats_rows(name, history):
    rows = []
    for comp in ("Fx_N", "Fy_N", "Fz_N"):
        v = np.asarray(getattr(history, comp))
        rows.append({"scenario": name, "component": comp[:2], "mean_N": float(v.mean()),
                     "min_N": float(v.min()), "max_N": float(v.max())})
    return rows


def build(context) -> SectionResult:
    """Force histories of the three scenarios, statistics and the thesis's numbers."""
    figures, stats = [], []
    histories = {}
    for scenario_name, fig_name, thesis_fig, components, operation in _FIGURES:
        history = force_history(context, scenario_name)
        title = f"{operation}, {_conditions(context.scenario(scenario_name))}"
        histories[scenario_name] = history
        source = (f"scenario {scenario_name}: {table_source(scenario_name)}; "
                  "model forcecoef.simulate_forces (thesis Eq 3.1-3.8)")
        figures.append(ReportFigure(
            name=fig_name, figure=_figure(history, components, title, thesis_fig), source=source,
            caption=f"Simulated forces on the tool over {REVOLUTIONS:g} spindle revolutions, tool frame "
                    f"(X feed, Y normal to the wall, Z tool axis), like thesis {thesis_fig}"))
        stats.extend(_stats_rows(scenario_name, history))
    d2 = force_history(context, "scenario_peripheral", feed=0.1)
    stats.extend(_stats_rows("scenario_peripheral at c = 0.1 mm/tooth (D.2)", d2))

    peripheral = histories["scenario_peripheral"]
    face_pos, face_neg = histories["scenario_face_positive_helix"], histories["scenario_face"]
    compare = comparison_frame([
        {"quantity": "peripheral max Fy, rigid wall, c = 0.1 mm/tooth", "unit": "N",
         "ours": float(np.max(d2.Fy_N)), "reported": "peripheral_max_Fy_simulated_d2"},
        {"quantity": "peripheral max Fy, rigid wall, c = 0.107 mm/tooth", "unit": "N",
         "ours": float(np.max(peripheral.Fy_N)), "reported": "peripheral_max_Fy_simulated",
         "note": "the thesis's 447 N comes from its SLE simulation, in which the unsupported wall "
                 "deflects away and reduces the radial engagement; a rigid wall gives more "
                 "(section 4 of this report gives the deflecting-wall value)"},
        {"quantity": "peripheral max Fy, measured (D.2, c = 0.1 mm/tooth)", "unit": "N",
         "ours": float(np.max(d2.Fy_N)), "reported": "peripheral_max_Fy_measured"},
        {"quantity": "face mean Fz, helix +35 deg (Fig 3.9)", "unit": "N",
         "ours": float(np.mean(face_pos.Fz_N)), "thesis": "negative (sign only)",
         "source": "thesis section 3.2.3.2, Fig 3.9",
         "note": "pulls the wall away from the support robot"},
        {"quantity": "face mean Fz, helix -35 deg (Fig 3.11)", "unit": "N",
         "ours": float(np.mean(face_neg.Fz_N)), "thesis": "positive (sign only)",
         "source": "thesis section 3.2.3.2, Fig 3.11",
         "note": "pushes the wall onto the support robot: the tool of all chapter-4 face runs"},
    ])
    tables = [
        ReportTable(name="force_statistics", frame=pd.DataFrame(stats),
                    caption=f"Mean, minimum and maximum force on the tool over {REVOLUTIONS:g} revolutions "
                            f"({STEPS_PER_REV} samples per revolution)",
                    source="scenarios of calibration_data (Tables 3.4, 3.5, 4.2); forcecoef.simulate_forces"),
        ReportTable(name="force_comparison", frame=compare,
                    caption="Our simulated forces next to the numbers the thesis and paper D.2 report",
                    source="calibration_data reported_values; forcecoef.simulate_forces"),
    ]
    sign_ok = float(np.mean(face_neg.Fz_N)) > 0 > float(np.mean(face_pos.Fz_N))
    notes = (
        f"Peripheral, rigid wall: max Fy = {np.max(peripheral.Fy_N):.1f} N at c = 0.107 mm/tooth and "
        f"{np.max(d2.Fy_N):.1f} N at c = 0.1 mm/tooth (D.2 simulated "
        f"{reported_value('peripheral_max_Fy_simulated_d2'):g} N, measured {reported_value('peripheral_max_Fy_measured'):g} N). "
        f"The thesis's {reported_value('peripheral_max_Fy_simulated'):g} N is not a rigid-wall number: it is the "
        "maximum of its SLE simulation, where the wall deflects away from the tool and the radial engagement drops.",
        f"Face milling: mean Fz = {np.mean(face_pos.Fz_N):+.1f} N with the +35 deg helix and "
        f"{np.mean(face_neg.Fz_N):+.1f} N with the -35 deg helix; the sign flips as in Fig 3.9 / 3.11 "
        f"({'as the thesis states' if sign_ok else 'NOT as the thesis states'}), because the helix sign "
        "multiplies Kac (thesis section 3.2.3.2).",
        "Eq 3.7 as printed drops sin(phi_j) on the radial term of dFx; the force model follows the "
        "thesis's own code (App. B.1) and Altintas, dFx = -dFt cos(phi_j) - dFr sin(phi_j).",
    )
    summary = {
        "peripheral_max_Fy_rigid_N": float(np.max(peripheral.Fy_N)),
        "peripheral_max_Fy_rigid_c0p1_N": float(np.max(d2.Fy_N)),
        "face_mean_Fz_helix_plus35_N": float(np.mean(face_pos.Fz_N)),
        "face_mean_Fz_helix_minus35_N": float(np.mean(face_neg.Fz_N)),
    }
    return SectionResult(
        key=KEY, title=section_title(KEY),
        intro="Forces on the tool from the mechanistic model (thesis Eq 3.1-3.8, Altintas' linear "
              "edge-force model) for the thesis's three simulation scenarios, with the shipped "
              "coefficients of Tables 3.2 and 3.3; the wall is rigid here.",
        answer=(f"On a rigid wall the peripheral cut of Table 3.4 peaks at {summary['peripheral_max_Fy_rigid_N']:.0f} N "
                f"normal to the wall; in face milling the mean axial force is {summary['face_mean_Fz_helix_minus35_N']:+.0f} N "
                f"with the -35 deg helix (onto the support) and {summary['face_mean_Fz_helix_plus35_N']:+.0f} N with "
                "+35 deg (away from it)."),
        figures=tuple(figures), tables=tuple(tables), notes=notes, summary=summary)
