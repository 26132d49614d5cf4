"""Section 7: where the thesis contradicts itself, and how the report was made.

The contradictions are stated with the numbers that show them, computed
here from the shipped tables (or taken from the other sections' memoised
results), never typed in: Eq 3.7's missing sin term, Table 6.5 against
Eq 5.10, the 69 % against Table 6.3's 90 %, the rectangle's repeated corner,
447 N against 430 N; then every note the data package marks as a
CONTRADICTION. "Method and data" lists every shipped table with its source
and whether it is synthetic, the resolutions each section used, and the
software versions.
"""

from __future__ import annotations

import platform

import numpy as np
import pandas as pd

from reports.content import ReportFigure, ReportTable, SectionResult
from reports.figures import COLORS, WALL_X_LABEL, WALL_Y_LABEL, new_figure
from reports.sections import section_title
from reports.thesis import reported, reported_value, table_source

__all__ = ["build"]

KEY = "notes"


def _table_6_3_means():
    import calibration_data

    frame, _ = calibration_data.load_table("sle_measured")
    return frame.groupby("support_force_N")["sle_mm"].mean()


def _eq_5_10_example(context):
    """Table 6.5 vs Eq 5.10 at the point the SLE package's docstring quotes (280 N, X = -110 mm)."""
    import calibration_data

    from sle_models import npm_stiffness_table, thesis
    table = context.memo("notes:npm_table", lambda: npm_stiffness_table(thesis.measured_sle_table()))
    printed, _ = calibration_data.load_table("stiffness_analytical")
    fc = reported_value("table_6_5_cutting_force")
    x, fs = -110.0, 280.0
    sle_fit = float(table[(table.x_mm == x) & (table.support_force_N == fs)]["sle_fit_mm"].iloc[0])
    k0 = float(printed[(printed.x_mm == x) & (printed.support_force_N == 0.0)]["stiffness_N_per_mm"].iloc[0])
    k_printed = float(printed[(printed.x_mm == x) & (printed.support_force_N == fs)]["stiffness_N_per_mm"].iloc[0])
    return {"x_mm": x, "support_force_N": fs, "sle_fit_mm": sle_fit, "k0_N_per_mm": k0, "printed": k_printed,
            "eq_5_10": fc / (fs / k0 + sle_fit), "tables": (fc - fs) / sle_fit, "fc_N": fc}


def _contradictions(context):
    import calibration_data

    means = _table_6_3_means()
    reduction = 100.0 * (1.0 - means.loc[280.0] / means.loc[0.0])
    eq = _eq_5_10_example(context)
    paths, _ = calibration_data.load_parameters("paths")
    printed = paths["rectangle"]["corners_as_printed_mm"]
    used = paths["rectangle"]["corners_mm"]
    from reports.sections.forces import force_history
    rigid_0107 = float(np.max(force_history(context, "scenario_peripheral").Fy_N))
    rigid_01 = float(np.max(force_history(context, "scenario_peripheral", feed=0.1).Fy_N))
    from reports.sections.peripheral import peripheral_study
    epm0 = next(p for f, p in zip(peripheral_study(context)["sweep"].forces_N,
                                  peripheral_study(context)["sweep"].predictions) if f == 0.0)
    sim_err = reported("peripheral_force_simulation_error")
    rows = [
        {"topic": "Eq 3.7: radial term of dFx",
         "thesis_prints": "dFx = -dFt cos(phi_j) - dFr (sin(phi_j) missing on the radial term)",
         "evidence": "the thesis's own code (App. B.1) and Altintas use dFx = -dFt cos(phi_j) - dFr sin(phi_j); "
                     "without the sine the feed force is not a projection of the disc force",
         "thinwall": "forcecoef follows App. B.1 / Altintas (DESIGN.md)",
         "source": "thesis Eq 3.7, App. B.1; DESIGN.md"},
        {"topic": "Table 6.5 vs Eq 5.10",
         "thesis_prints": "k_s = Fc / (Fs/k0 + SLE) (Eq 5.10, support force through the unsupported k0)",
         "evidence": f"at {eq['support_force_N']:g} N, X = {eq['x_mm']:g} mm: Table 6.5 prints {eq['printed']:.2f} N/mm "
                     f"= ({eq['fc_N']:g} - {eq['support_force_N']:g})/SLE_fit = {eq['tables']:.2f} N/mm with SLE_fit = "
                     f"{eq['sle_fit_mm']:.5f} mm; Eq 5.10 with k0 = {eq['k0_N_per_mm']:.2f} N/mm (Table 6.5 at 0 N) "
                     f"gives {eq['eq_5_10']:.0f} N/mm",
         "thinwall": "NPM implements what the tables show, (467 N - Fs)/SLE_fit(x), and names Eq 5.10's difference",
         "source": f"{table_source('stiffness_analytical')}; sle_models.npm"},
        {"topic": "SLE reduction 0 -> 280 N: 69 % vs 90 %",
         "thesis_prints": f"{reported_value('experiment_sle_reduction_0_to_280N_text'):g} % "
                          "(sections 5.2.1.1, 5.3.1; also the chapter-4 summary for the simulation)",
         "evidence": f"Table 6.3 column means: {means.loc[0.0]:.5f} mm at 0 N, {means.loc[280.0]:.5f} mm at 280 N, "
                     f"a {reduction:.1f} % reduction; the simulation (section 4.2.2) says 'nearly 60 %'",
         "thinwall": "the report quotes both and uses the table",
         "source": f"{table_source('sle_measured')}; reported_values"},
        {"topic": "The rectangle path repeats a corner",
         "thesis_prints": "corners " + ", ".join(f"({x:g}, {y:g})" for x, y in printed),
         "evidence": "(-90, 0) appears twice and (-90, -5) is missing: the four points do not make a rectangle",
         "thinwall": "stiffness.paths uses " + ", ".join(f"({x:g}, {y:g})" for x, y in used) + ", 70 x 5 mm",
         "source": "thesis section 4.3.4.2; calibration_data paths"},
        {"topic": "Maximum peripheral force: 447 N vs 430 N",
         "thesis_prints": f"447 N simulated at c = 0.107 mm/tooth (Fig 4.2), compared with 467 N measured and a "
                          f"'{sim_err['value']:g} % error'; D.2: 430 N simulated at c = 0.1 mm/tooth",
         "evidence": f"rigid wall: {rigid_0107:.1f} N at c = 0.107 and {rigid_01:.1f} N at c = 0.1 mm/tooth (D.2's 430 N "
                     f"is the rigid-wall value); the deflecting wall (EPM, section 4): {epm0.peak_cutting_force_N.max():.1f} N. "
                     "447 N is a deflecting-wall number at another feed than the 467 N it is compared with "
                     f"({sim_err.get('note', '')})",
         "thinwall": "forces section: rigid wall; peripheral section: EPM; both quoted beside the thesis",
         "source": "thesis section 4.2.1, 5.2.1.2; D.2 section 3.2; reported_values"},
    ]
    return pd.DataFrame(rows), {"table_6_3_reduction_pct": reduction, "eq_5_10": eq, "means": means,
                                "printed_rectangle": printed, "used_rectangle": used}


def _catalog_contradictions():
    """Every CONTRADICTION note in the data package: table specs and reported_values entries."""
    import calibration_data

    rows = []
    for name in calibration_data.list_tables():
        meta = calibration_data.table_metadata(name)
        if "CONTRADICTION" in meta["notes"]:
            rows.append({"where": f"table {name}", "source": calibration_data.table_spec(name).short_source(),
                         "note": meta["notes"]})
    values, _ = calibration_data.load_parameters("reported_values")
    for name, entry in values.items():
        if isinstance(entry, dict) and "CONTRADICTION" in str(entry.get("note", "")):
            rows.append({"where": f"reported_values {name}", "source": entry["source"], "note": entry["note"]})
    return pd.DataFrame(rows, columns=["where", "source", "note"])


def _data_table():
    import calibration_data

    rows = []
    for name in calibration_data.list_tables():
        meta = calibration_data.table_metadata(name)
        rows.append({"name": name, "kind": meta["kind"], "synthetic": meta["synthetic"],
                     "description": meta["description"],
                     "source": calibration_data.table_spec(name).short_source()})
    return pd.DataFrame(rows)


def _settings_table():
    import matplotlib
    import numpy
    import scipy

    from reports.figures import DPI
    from reports.sections import forces, peripheral, stiffness

    rows = [
        {"setting": "force histories", "value": f"{forces.STEPS_PER_REV} samples/rev, {forces.REVOLUTIONS:g} rev",
         "where": "section 2"},
        {"setting": "stiffness contour grid", "value": f"{stiffness.GRID_X} x {stiffness.GRID_Y} points",
         "where": "section 3"},
        {"setting": "stiffness path sampling", "value": f"{stiffness.PATH_SPACING_MM:g} mm", "where": "section 3"},
        {"setting": "peripheral positions", "value": f"every {peripheral.STEP_MM:g} mm, model {peripheral.MODEL}",
         "where": "section 4"},
        {"setting": "benchmark positions", "value": "the 12 probing points of Table 6.3", "where": "section 5"},
        {"setting": "figure resolution", "value": f"{DPI} dpi PNG", "where": "all"},
        {"setting": "software", "value": f"Python {platform.python_version()}, numpy {numpy.__version__}, "
                                         f"scipy {scipy.__version__}, matplotlib {matplotlib.__version__}",
         "where": "all"},
    ]
    return pd.DataFrame(rows)


def _figure(facts):
    fig, axes = new_figure(1, 2, width_in=8.5, height_in=3.2)
    ax_m, ax_r = axes[0]
    means = facts["means"]
    ax_m.bar([f"{f:g}" for f in means.index], means.values, color=COLORS[0])
    base = means.iloc[0]
    ax_m.axhline(base * (1 - reported_value("experiment_sle_reduction_0_to_280N_text") / 100.0), color=COLORS[3],
                 linestyle="--", label="a 69 % reduction from 0 N (text)")
    ax_m.axhline(means.loc[280.0], color=COLORS[2], linestyle=":",
                 label=f"Table 6.3 at 280 N ({facts['table_6_3_reduction_pct']:.1f} % reduction)")
    ax_m.set_xlabel("support force [N]")
    ax_m.set_ylabel("mean measured SLE [mm]")
    ax_m.set_title("69 % in the text vs 90 % in Table 6.3")
    ax_m.legend(fontsize=7)
    printed = np.array(facts["printed_rectangle"] + [facts["printed_rectangle"][0]])
    used = np.array(facts["used_rectangle"] + [facts["used_rectangle"][0]])
    ax_r.plot(used[:, 0], used[:, 1], "-", color=COLORS[0], linewidth=2, label="used (70 x 5 mm rectangle)")
    ax_r.plot(printed[:, 0], printed[:, 1], "o--", color=COLORS[3], label="as printed (corner (-90, 0) twice)")
    ax_r.set_xlabel(WALL_X_LABEL)
    ax_r.set_ylabel(WALL_Y_LABEL)
    ax_r.set_ylim(-8, 2)
    ax_r.set_title("The rectangle of section 4.3.4.2")
    ax_r.legend(fontsize=7)
    return fig


def build(context) -> SectionResult:
    """Contradictions with their numbers, the data package's flagged notes, method and data."""
    contradictions, facts = _contradictions(context)
    tables = (
        ReportTable(name="thesis_contradictions", frame=contradictions,
                    caption="Where the thesis contradicts itself, the numbers that show it and what thinwall does",
                    source="thesis (sections cited per row); calibration_data; reports sections 2 and 4"),
        ReportTable(name="data_package_contradictions", frame=_catalog_contradictions(),
                    caption="Every note the data package flags as a CONTRADICTION",
                    source="calibration_data table metadata and reported_values"),
        ReportTable(name="shipped_data", frame=_data_table(),
                    caption="Every table and parameter set shipped in calibration_data, its source and whether "
                            "it is synthetic", source="calibration_data.list_tables() / table_metadata()"),
        ReportTable(name="report_settings", frame=_settings_table(),
                    caption="Resolutions and software behind this report", source="reports package constants"),
    )
    figure = ReportFigure(
        name="thesis_contradictions", figure=_figure(facts),
        source=f"{table_source('sle_measured')}; paths (thesis section 4.3.4.2); reported_values",
        caption="Two contradictions drawn: the mean measured SLE per support force against the 69 % reduction the "
                "text reports, and the rectangle as printed against the one used")
    notes = (
        "Everything in this report is computed from the data shipped in calibration_data with the toolkit's "
        "public functions; nothing is read from the thesis's figures. Thesis numbers shown beside ours come from "
        "calibration_data (reported_values and the tables), each with its source.",
        "Synthetic or reconstructed inputs: the dynamometer recordings of section 1 are simulated (labelled "
        "SYNTHETIC); the FRFs of the frequency-domain and hybrid models come from the plate FE model scaled to "
        "the measured static stiffness, not from the thesis's tap tests (which are not tabulated); the Case 2 "
        "position-error profile of section 6 is reconstructed within the thesis's stated bounds (Fig 4.13 is "
        "drawn, not tabulated).",
        f"Measured data used for scoring: Table 6.3 (SLE at 12 points x 5 support forces), D.2 Table 1 (five "
        "stiffness points), D.2 Table 2 (maximum errors); the thesis's Tables 4.3-4.5 are simulation results, "
        "compared with our simulations in section 6.",
    )
    summary = {"contradictions": contradictions["topic"].tolist(),
               "table_6_3_reduction_0_to_280N_pct": facts["table_6_3_reduction_pct"],
               "eq_5_10_vs_table_6_5_N_per_mm": {k: facts["eq_5_10"][k] for k in ("printed", "tables", "eq_5_10")}}
    return SectionResult(
        key=KEY, title=section_title(KEY),
        intro="The places where the thesis's text, equations and tables disagree, with the numbers that show it and "
              "the choice thinwall makes; then the data and settings behind this report.",
        answer=(f"{len(summary['contradictions'])} places where the thesis disagrees with itself "
                f"({'; '.join(summary['contradictions'])}); each is resolved below with the numbers that decide it."),
        figures=(figure,), tables=tables, notes=notes, summary=summary)
