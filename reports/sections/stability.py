"""Section: chatter stability of the thesis wall, with and without the support robot.

The wall's modes at the middle of the probing line (X_w = -125 mm, Y_w = -6 mm,
plate FE model) are coupled with the support head, a Hertzian contact anchored
on the thesis's tap tests (App. C.5, paper D.2 Fig 6; see
``benchmarks/stability_support_anchor.py``), and the discretization method of
:mod:`stability` gives the limiting axial depth against spindle speed for the
Table 3.4 peripheral cut. Under the lobes, the frequency-domain SLE (paper D.2
Eq 6-9) at the cut's own depth, at the speeds where that depth is stable.
Then the Table 5.1 question: can the supported wall be roughed with the
aggressive parameters (a = 29.5 mm at 4000 rpm)?

The grid is kept modest (:data:`RPM`, :data:`DEPTHS`, :data:`STEPS`) so the
whole report stays well under a minute; ``thinwall lobes`` computes finer maps.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd

from reports.content import ReportFigure, ReportTable, SectionResult
from reports.figures_stability import lobes_figure
from reports.sections import section_title
from reports.thesis import table_source

__all__ = ["build", "POINT_MM", "SUPPORT_FORCE_N", "RPM"]

KEY = "stability"
#: Cutting point: the middle of the probing line (D.2 Table 1 point P3). [mm]
POINT_MM = (-125.0, -6.0)
#: FE model and modes kept (the lowest six hold the point's compliance; the stability module warns if not). [-]
FE_MODEL, N_MODES = "plate", 6
#: Support force at which the contact stiffness is taken: the thesis's lowest tapped push. [N]
SUPPORT_FORCE_N = 120.0
#: Contact stiffness at 120 N and damping of the support head, anchored on D.2 Fig 6 (about 95 %
#: lower FRF amplitude with 120 N; benchmarks/stability_support_anchor.py). [N/mm], [N s/mm]
CONTACT_K120_N_PER_MM, CONTACT_DAMPING_NS_PER_MM = 1e4, 0.3
#: Spindle speeds of the lobes chart. [rpm]
RPM = np.arange(5000.0, 20000.0 + 1.0, 200.0)
#: sdm resolution: depths in the grid, steps across the cut (coarser than the CLI's defaults, for speed). [-]
DEPTHS, STEPS = 40, 20
#: Table 5.1 check: depth grid top and size (the supported limit is far above 29.5 mm). [mm], [-]
TABLE_5_1_DEPTH_MAX_MM, TABLE_5_1_DEPTHS = 200.0, 200


def _dynamics(context):
    """(FE map, modes, unsupported and supported WallDynamics, warnings, FRF at the point), memoised."""
    def run():
        from stability.support import hertz_contact_stiffness, wall_dynamics_from_fe
        from stiffness.modal import modal_analysis, point_frf

        smap = context.stiffness_map(FE_MODEL)
        basis = modal_analysis(smap, N_MODES)
        x, y = POINT_MM
        bare, warn = wall_dynamics_from_fe(smap, x, y, modes=basis)
        k = float(hertz_contact_stiffness(SUPPORT_FORCE_N, CONTACT_K120_N_PER_MM))
        held, more = wall_dynamics_from_fe(smap, x, y, modes=basis, support_stiffness_N_per_mm=k,
                                           support_damping_Ns_per_mm=CONTACT_DAMPING_NS_PER_MM)
        frf = point_frf(smap, x, y, modes=basis)
        return {"bare": bare, "held": held, "k_N_per_mm": k, "warnings": list(dict.fromkeys(warn + more)),
                "frf": frf}

    return context.memo("stability:dynamics", run)


def _scenario():
    from forcecoef.scenario import load_scenario

    return load_scenario("scenario_peripheral")


def _lobes(process, dyn, rpm, **kw):
    from stability.lobes import stability_lobes

    return stability_lobes(process, dyn, rpm, method="sdm", **kw)


def _sle_per_speed(scenario, frf, rpm, depth_mm: float, support_force_N: float) -> np.ndarray:
    """Frequency-domain SLE at each speed for one axial depth, at the cutting point. [mm]"""
    from forcecoef.model import Cut
    from sle_models.frequency import frequency
    from sle_models.prediction import SLECase

    x, y = POINT_MM
    cut0 = scenario.cut
    out = np.empty(rpm.size)
    for i, r in enumerate(rpm):  # one prediction per speed (about 1 ms each); the model takes one speed
        cut = Cut(feed_mm_per_tooth=cut0.feed_mm_per_tooth, axial_depth_mm=depth_mm,
                  radial_depth_mm=cut0.radial_depth_mm, rpm=float(r), milling=cut0.milling)
        case = SLECase(scenario=dataclasses.replace(scenario, cut=cut), x_mm=[x], frf=frf, y_mm=y)
        out[i] = frequency(case, support_force_N).sle_mm[0]
    return out


def _stable(lobes, depth_mm: float) -> np.ndarray:
    d = lobes.depth_limit_mm
    return np.isinf(d) | (np.isfinite(d) & (d > depth_mm))


def _table_5_1(context, dyn):
    """Table 5.1 roughing at 4000 rpm on the thesis wall at the point, without and with the support."""
    import calibration_data
    from stability import CuttingProcess

    pocket, _ = calibration_data.load_parameters("pocket_conditions")
    sc = _scenario()
    tool, rough = pocket["tool"], pocket["aggressive"]
    process = CuttingProcess(flutes=int(tool["flutes"]), ktc_N_per_mm2=float(sc.coefficients.ktc),
                             krc_N_per_mm2=float(sc.coefficients.krc),
                             radial_immersion=float(rough["roughing_radial_depth_mm"]) / float(tool["diameter_mm"]),
                             milling=sc.cut.milling, helix_deg=float(tool["helix_deg"]))
    rows = []
    for label, d in (("unsupported", dyn["bare"]), ("supported", dyn["held"])):
        res = _lobes(process, d, [float(rough["rpm"])], depth_max_mm=TABLE_5_1_DEPTH_MAX_MM,
                     n_depths=TABLE_5_1_DEPTHS, steps=STEPS)
        limit = float(res.depth_limit_mm[0])
        rows.append({"case": label, "rpm": float(rough["rpm"]), "axial_depth_mm": float(rough["roughing_axial_depth_mm"]),
                     "radial_depth_mm": float(rough["roughing_radial_depth_mm"]), "depth_limit_mm": limit,
                     "kind": str(res.kind[0]), "stable": bool(limit > float(rough["roughing_axial_depth_mm"]))})
    return pd.DataFrame(rows)


def build(context) -> SectionResult:
    """Lobes with and without the support, the SLE under them, and the Table 5.1 check."""
    dyn = _dynamics(context)
    scenario = _scenario()
    from stability import process_from_scenario

    process = process_from_scenario(scenario)
    bare = _lobes(process, dyn["bare"], RPM, n_depths=DEPTHS, steps=STEPS)
    held = _lobes(process, dyn["held"], RPM, n_depths=DEPTHS, steps=STEPS)
    depth = float(scenario.cut.axial_depth_mm)
    sle_bare = np.where(_stable(bare, depth), _sle_per_speed(scenario, dyn["frf"], RPM, depth, 0.0), np.nan)
    sle_held = np.where(_stable(held, depth),
                        _sle_per_speed(scenario, dyn["frf"], RPM, depth, SUPPORT_FORCE_N), np.nan)
    t51 = _table_5_1(context, dyn)
    series = [{"label": "unsupported", "rpm": RPM, "depth_limit_mm": bare.depth_limit_mm, "kind": bare.kind},
              {"label": f"supported ({SUPPORT_FORCE_N:g} N push, k = {dyn['k_N_per_mm']:.3g} N/mm)", "rpm": RPM,
               "depth_limit_mm": held.depth_limit_mm, "kind": held.kind}]
    sle = [{"label": "SLE unsupported", "rpm": RPM, "sle_mm": sle_bare},
           {"label": f"SLE with {SUPPORT_FORCE_N:g} N support", "rpm": RPM, "sle_mm": sle_held}]
    x, y = POINT_MM
    source = (f"scenario_peripheral ({table_source('scenario_peripheral')}); plate FE wall, {N_MODES} modes at "
              f"({x:g}, {y:g}) mm, Rayleigh damping of App. B.4; support: Hertzian contact, k = "
              f"{CONTACT_K120_N_PER_MM:g} N/mm at {SUPPORT_FORCE_N:g} N, c = {CONTACT_DAMPING_NS_PER_MM:g} N s/mm "
              "(anchored on D.2 Fig 6); stability.lobes (sdm)")
    figures = (ReportFigure(
        name="stability_lobes_support", source=source + "; SLE sle_models.frequency (D.2 Eq 6-9)",
        figure=lobes_figure(series, title=f"Table 3.4 cut at ({x:g}, {y:g}) mm: stable below each curve",
                            sle={"depth_mm": depth, "series": sle}, log_depth=True),
        caption=f"Limiting axial depth against spindle speed, {RPM[0]:g}-{RPM[-1]:g} rpm, without and with the "
                f"support (discretization method, {DEPTHS} depths, {STEPS} steps per tooth period; dots: "
                f"period-doubling limits; log depth axis, as the two differ tenfold; a curve stops where the "
                f"cut is stable up to the top of its depth grid). Below: the SLE at the cut's {depth:g} mm depth where it is stable, "
                "unsupported and with the support force (its static term); gaps are speeds where that depth "
                "chatters"),)
    lobes_frame = pd.DataFrame({
        "rpm": RPM, "depth_limit_unsupported_mm": bare.depth_limit_mm, "kind_unsupported": bare.kind,
        "depth_limit_supported_mm": held.depth_limit_mm, "kind_supported": held.kind,
        "sle_unsupported_mm": sle_bare, "sle_supported_mm": sle_held})
    tables = (
        ReportTable(name="stability_lobes", frame=lobes_frame,
                    caption=f"Limiting depth and kind per speed, without and with the support, and the SLE at "
                            f"{depth:g} mm (empty where that depth chatters; inf: stable up to the top of the "
                            "depth grid)", source=source),
        ReportTable(name="table_5_1_stability", frame=t51,
                    caption="Table 5.1 aggressive roughing (3 flutes, D16, b = 2 mm, a = 29.5 mm, 4000 rpm) on the "
                            "thesis wall at the point, without and with the support; the feed per tooth, the only "
                            "difference between aggressive and conservative, does not enter linear stability",
                    source=f"pocket_conditions ({table_source('pocket_conditions')}); coefficients of "
                           "scenario_peripheral (Al 6082) as a stand-in for the Al 7075 pocket; " + source),
    )
    low_bare, low_held = float(np.nanmin(bare.depth_limit_mm)), float(np.nanmin(held.depth_limit_mm))
    t = t51.set_index("case")
    verdict = ("yes" if t.loc["supported", "stable"] and not t.loc["unsupported", "stable"] else
               "yes, and so can the unsupported wall" if t.loc["supported", "stable"] else "no")
    answer = (f"Table 5.1's question, can the supported wall be cut with the aggressive parameters: {verdict}. At "
              f"4000 rpm the limiting depth is {t.loc['unsupported', 'depth_limit_mm']:.1f} mm unsupported and "
              f"{t.loc['supported', 'depth_limit_mm']:.1f} mm with the support, against the 29.5 mm roughing depth "
              f"(linear stability, no interval). For the Table 3.4 cut the lowest limit over "
              f"{RPM[0]:g}-{RPM[-1]:g} rpm rises from {low_bare:.2f} mm to {low_held:.1f} mm with the support.")
    stable_frac = float(np.mean(_stable(bare, depth)))
    from stiffness.maps import Wall

    height = float(Wall().height_mm)
    deep = np.isfinite(held.depth_limit_mm) & (held.depth_limit_mm > height)
    notes = [
        f"Unsupported, the cut's {depth:g} mm depth is stable at {100 * stable_frac:.0f} % of the speeds "
        f"{RPM[0]:g}-{RPM[-1]:g} rpm (lowest limit {low_bare:.3f} mm); with the support at "
        f"{100 * float(np.mean(_stable(held, depth))):.0f} % (lowest limit {low_held:.1f} mm).",
        "The support enters the lobes through its contact stiffness and damping, and the SLE model only through "
        "its force (the static term); the contact values come from one amplitude ratio of the thesis's tap tests, "
        "where k and c cannot be separated (README, thinwall lobes).",
        "Both methods take the helix as zero and the tool as rigid."
        + (f" With the support, {int(np.sum(deep))} speed(s) have limits above the wall height ({height:g} mm): "
           "there the wall's dynamics at this point limit no depth that can be cut, the tool's would first."
           if np.any(deep) else ""),
    ] + [f"stability warning: {w}" for w in dyn["warnings"] + bare.warnings + held.warnings]
    summary = {
        "point_mm": list(POINT_MM), "support_force_N": SUPPORT_FORCE_N, "contact_stiffness_N_per_mm": dyn["k_N_per_mm"],
        "lowest_limit_unsupported_mm": low_bare, "lowest_limit_supported_mm": low_held,
        "table_5_1": t51.to_dict(orient="records"), "verdict_table_5_1": verdict,
    }
    return SectionResult(
        key=KEY, title=section_title(KEY),
        intro=f"Regenerative chatter of the wall at ({x:g}, {y:g}) mm in the Table 3.4 peripheral cut, with and "
              "without the support robot, and the form error at the speeds where the cut is stable; beyond the "
              "thesis, which tests stability only by experiment (Table 5.1).",
        answer=answer,
        undecided=("Whether the support's contact stiffness is right: it is anchored on one FRF-amplitude ratio "
                   "(D.2 Fig 6), and the pocketed Al 7075 part of Table 5.1 is replaced by the thesis wall, so the "
                   "supported limits are indicative only.",),
        figures=figures, tables=tables, notes=tuple(notes), summary=summary)
