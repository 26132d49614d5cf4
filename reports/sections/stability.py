"""Section: chatter stability of the thesis wall, with and without the support robot.

The wall's modes at the middle of the probing line (X_w = -125 mm, Y_w = -6 mm,
plate FE model) are coupled with the support head, the rubber roller of the
peripheral trials (calibration_data ``support_heads``), anchored on the thesis's
tap tests (App. C.5, paper D.2 Fig 6: one (k, c) pair of the family that gives the
95 % lower FRF peak, :func:`stability.support.anchor_family`), and the
discretization method of :mod:`stability` gives the limiting axial depth against
spindle speed for the Table 3.4 peripheral cut. Under the lobes, the
frequency-domain SLE (paper D.2 Eq 6-9) at the cut's own depth, at the speeds
where that depth is stable; the supported SLE goes through the coupled FRF
(the head at the harmonics, force control at 0 Hz). Then the Table 5.1
question: can the supported wall be roughed with the aggressive parameters
(a = 29.5 mm at 4000 rpm)?

The depth grid is modest (:data:`DEPTHS`) but the limits are converged: the
steps come from the modes (:func:`stability.convergence.auto_steps`), islands the
grid steps over are searched and every limit is checked with twice the steps
(:func:`stability.convergence.refine_envelope`).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd

from reports.content import ReportFigure, ReportTable, SectionResult
from reports.figures_stability import lobes_figure
from reports.sections import section_title
from reports.thesis import table_source

__all__ = ["build", "supported_lobes", "SupportedLobes", "POINT_MM", "SUPPORT_FORCE_N", "RPM", "DEPTHS", "STEPS",
           "HEAD"]

KEY = "stability"
#: Cutting point: the middle of the probing line (D.2 Table 1 point P3). [mm]
POINT_MM = (-125.0, -6.0)
#: FE model and modes kept (the lowest six hold the point's compliance; the stability module warns if not). [-]
FE_MODEL, N_MODES = "plate", 6
#: Support force at which the contact stiffness is taken: the thesis's lowest tapped push. [N]
SUPPORT_FORCE_N = 120.0
#: Spindle speeds of the lobes chart. [rpm]
RPM = np.arange(5000.0, 20000.0 + 1.0, 200.0)
#: sdm resolution: depths in the grid, steps across the cut (None: chosen from the modes, then every limit
#: checked with twice the steps; islands between grid depths are searched). [-]
DEPTHS, STEPS = 40, None
#: The thesis's peripheral support head (calibration_data support_heads). [-]
HEAD = "rubber_roller"
#: Table 5.1 check: depth grid top and size (the supported limit is far above 29.5 mm). [mm], [-]
TABLE_5_1_DEPTH_MAX_MM, TABLE_5_1_DEPTHS = 200.0, 200


def _dynamics(context):
    """(FE map, modes, unsupported and supported WallDynamics, warnings, FRF at the point), memoised."""
    def run():
        from stability.support import wall_dynamics_from_fe
        from stiffness.contact import support_head
        from stiffness.modal import modal_analysis, point_frf

        smap = context.stiffness_map(FE_MODEL)
        basis = modal_analysis(smap, N_MODES)
        x, y = POINT_MM
        bare, warn = wall_dynamics_from_fe(smap, x, y, modes=basis)
        head = support_head(HEAD)
        coupling = head.coupling(SUPPORT_FORCE_N, control="force")
        held, more = wall_dynamics_from_fe(smap, x, y, modes=basis, support_stiffness_N_per_mm=coupling.stiffness_N_per_mm,
                                           support_damping_Ns_per_mm=coupling.damping_Ns_per_mm)
        frf = point_frf(smap, x, y, modes=basis)
        return {"bare": bare, "held": held, "k_N_per_mm": coupling.stiffness_N_per_mm, "head": head,
                "coupling": coupling, "warnings": list(dict.fromkeys(warn + more)), "frf": frf}

    return context.memo("stability:dynamics", run)


def _scenario():
    from forcecoef.scenario import load_scenario

    return load_scenario("scenario_peripheral")


def _lobes(process, dyn, rpm, **kw):
    from stability.lobes import stability_lobes

    return stability_lobes(process, dyn, rpm, method="sdm", **kw)


@dataclasses.dataclass(frozen=True)
class SupportedLobes:
    """Lobes of one point without and with the support, and the SLE lobes at the cut's own depth.

    Shared by the thesis report and the report on a user's part (``thinwall.pipelines.report``).
    ``sle_unsupported_mm`` / ``sle_supported_mm`` are NaN where that depth chatters. [mm]
    """

    rpm: np.ndarray
    unsupported: object
    supported: object
    depth_mm: float
    support_force_N: float
    sle_unsupported_mm: np.ndarray
    sle_supported_mm: np.ndarray
    #: the supported SLE as before issue 18: the support as its static force only (NaN where that depth chatters)
    sle_supported_static_mm: np.ndarray | None = None

    def frame(self) -> pd.DataFrame:
        return pd.DataFrame({
            "rpm": self.rpm, "depth_limit_unsupported_mm": self.unsupported.depth_limit_mm,
            "kind_unsupported": self.unsupported.kind, "depth_limit_supported_mm": self.supported.depth_limit_mm,
            "kind_supported": self.supported.kind, "sle_unsupported_mm": self.sle_unsupported_mm,
            "sle_supported_mm": self.sle_supported_mm, "sle_supported_static_only_mm": self.sle_supported_static_mm})

    def lowest_limits_mm(self) -> tuple[float, float]:
        """Lowest limiting depth over the speeds, unsupported and supported (NaN: none found). [mm]"""
        def low(d):
            d = d[np.isfinite(d)]
            return float(d.min()) if d.size else math.nan
        return low(self.unsupported.depth_limit_mm), low(self.supported.depth_limit_mm)

    def figure(self, *, title: str, support_label: str, tolerance_mm: float | None = None):
        series = [{"label": "unsupported", "rpm": self.rpm, "depth_limit_mm": self.unsupported.depth_limit_mm,
                   "kind": self.unsupported.kind},
                  {"label": support_label, "rpm": self.rpm, "depth_limit_mm": self.supported.depth_limit_mm,
                   "kind": self.supported.kind}]
        none_stable = "" if np.any(np.isfinite(self.sle_unsupported_mm)) else " (chatters at every speed)"
        sle = [{"label": f"SLE unsupported{none_stable}", "rpm": self.rpm, "sle_mm": self.sle_unsupported_mm},
               {"label": f"SLE with {self.support_force_N:.0f} N support (coupled FRF)", "rpm": self.rpm,
                "sle_mm": self.sle_supported_mm}]
        return lobes_figure(series, title=title, log_depth=True,
                            sle={"depth_mm": self.depth_mm, "series": sle, "tolerance_mm": tolerance_mm})


def supported_lobes(process, unsupported, supported, rpm, *, scenario, frf, x_mm: float, y_mm: float,
                    support_force_N: float, depths: int = DEPTHS, steps: int | None = STEPS,
                    coupling=None) -> SupportedLobes:
    """The sdm lobes of ``unsupported`` and ``supported`` (stability.WallDynamics) and the SLE under them.

    The SLE (frequency-domain model, D.2 Eq 6-9, the unsupported wall's FRF ``frf`` at the point) is at
    the scenario's axial depth, unsupported and with ``support_force_N`` and the head ``coupling``
    (``stiffness.contact.SupportCoupling``; default the supported dynamics' contact under force
    control) through the coupled FRF, at the speeds where that depth is stable. The static-only
    supported SLE (the support as its force alone, as before) is kept for comparison.
    """
    from sle_models.frequency import sle_at_speeds
    from stiffness.contact import SupportCoupling

    if coupling is None:
        coupling = SupportCoupling(supported.support_stiffness_N_per_mm, supported.support_damping_Ns_per_mm)
    rpm = np.asarray(rpm, dtype=float)
    bare = _lobes(process, unsupported, rpm, n_depths=depths, steps=steps)
    held = _lobes(process, supported, rpm, n_depths=depths, steps=steps)
    depth = float(scenario.cut.axial_depth_mm)
    kw = dict(depth_mm=depth, x_mm=x_mm, y_mm=y_mm, radial_depth_mm=process.radial_immersion * scenario.tool.diameter_mm,
              milling=process.milling)
    sle_bare = np.where(bare.stable_at(depth), sle_at_speeds(scenario, frf, rpm, **kw), np.nan)
    stable = held.stable_at(depth)
    sle_held = np.where(stable, sle_at_speeds(scenario, frf, rpm, support_force_N=support_force_N, support=coupling,
                                              **kw), np.nan)
    sle_static = np.where(stable, sle_at_speeds(scenario, frf, rpm, support_force_N=support_force_N, **kw), np.nan)
    return SupportedLobes(rpm=rpm, unsupported=bare, supported=held, depth_mm=depth,
                          support_force_N=float(support_force_N), sle_unsupported_mm=sle_bare,
                          sle_supported_mm=sle_held, sle_supported_static_mm=sle_static)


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
    rows, warned = [], []
    for label, d in (("unsupported", dyn["bare"]), ("supported", dyn["held"])):
        res = _lobes(process, d, [float(rough["rpm"])], depth_max_mm=TABLE_5_1_DEPTH_MAX_MM,
                     n_depths=TABLE_5_1_DEPTHS, steps=STEPS)
        limit = float(res.depth_limit_mm[0])
        warned += [f"Table 5.1 {label}: {w}" for w in res.warnings if not w.startswith("helix")]
        rows.append({"case": label, "rpm": float(rough["rpm"]), "axial_depth_mm": float(rough["roughing_axial_depth_mm"]),
                     "radial_depth_mm": float(rough["roughing_radial_depth_mm"]), "depth_limit_mm": limit,
                     "kind": str(res.kind[0]), "stable": bool(limit > float(rough["roughing_axial_depth_mm"])),
                     "steps": int(res.steps_used[0]) if res.steps_used is not None else int(res.steps)})
    return pd.DataFrame(rows), warned


def _steps_text(*lobes) -> str:
    used = sorted({int(v) for lb in lobes for v in (lb.steps_used if lb.steps_used is not None else [lb.steps])})
    return f"{used[0]}" if len(used) == 1 else f"{used[0]}-{used[-1]}"


def _sle_change(both: SupportedLobes) -> dict:
    """Largest and median |coupled - static-only| supported SLE over the stable speeds, and where. [mm], [rpm]"""
    if both.sle_supported_static_mm is None:
        return {}
    diff = np.abs(both.sle_supported_mm - both.sle_supported_static_mm)
    ok = np.isfinite(diff)
    if not np.any(ok):
        return {}
    i = int(np.nanargmax(np.where(ok, diff, np.nan)))
    return {"max_mm": float(diff[i]), "at_rpm": float(both.rpm[i]), "median_mm": float(np.median(diff[ok]))}


def _sle_change_note(both: SupportedLobes) -> str:
    change = _sle_change(both)
    if not change:
        return ""
    return (f"Against the support as its force alone (before issue 18), the supported SLE changes by up to "
            f"{1e3 * change['max_mm']:.0f} µm (at {change['at_rpm']:g} rpm; median {1e3 * change['median_mm']:.0f} µm).")


def build(context) -> SectionResult:
    """Lobes with and without the support, the SLE under them, and the Table 5.1 check."""
    dyn = _dynamics(context)
    scenario = _scenario()
    from stability import process_from_scenario

    process = process_from_scenario(scenario)
    x, y = POINT_MM
    both = supported_lobes(process, dyn["bare"], dyn["held"], RPM, scenario=scenario, frf=dyn["frf"], x_mm=x, y_mm=y,
                           support_force_N=SUPPORT_FORCE_N, coupling=dyn["coupling"])
    bare, held, depth = both.unsupported, both.supported, both.depth_mm
    t51, t51_warnings = _table_5_1(context, dyn)
    head = dyn["head"]
    source = (f"scenario_peripheral ({table_source('scenario_peripheral')}); plate FE wall, {N_MODES} modes at "
              f"({x:g}, {y:g}) mm, Rayleigh damping of App. B.4; support: {head.name} ({head.law} contact law), k = "
              f"{dyn['k_N_per_mm']:.4g} N/mm at {SUPPORT_FORCE_N:g} N, c = {dyn['coupling'].damping_Ns_per_mm:g} N s/mm "
              "(one pair of the 95 % family of App. C.5 / D.2 Fig 6), force control; stability.lobes (sdm, converged)")
    figures = (ReportFigure(
        name="stability_lobes_support", source=source + "; SLE sle_models.frequency (D.2 Eq 6-9)",
        figure=both.figure(title=f"Table 3.4 cut at ({x:g}, {y:g}) mm: stable below each curve",
                           support_label=f"supported ({SUPPORT_FORCE_N:g} N push, k = {dyn['k_N_per_mm']:.3g} N/mm)"),
        caption=f"Limiting axial depth against spindle speed, {RPM[0]:g}-{RPM[-1]:g} rpm, without and with the "
                f"support (discretization method, {DEPTHS} depths refined where the verdict changes, "
                f"{_steps_text(bare, held)} steps across the cut, each limit checked with twice the steps; dots: "
                f"period-doubling limits; log depth axis, as the two differ tenfold; a curve stops where the "
                f"cut is stable up to the top of its depth grid). Below: the SLE at the cut's {depth:g} mm depth where it is stable, "
                "unsupported and with the support (its force and the head through the coupled FRF); gaps are "
                "speeds where that depth chatters"),)
    lobes_frame = both.frame()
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
    low_bare, low_held = both.lowest_limits_mm()
    t = t51.set_index("case")
    verdict = ("yes" if t.loc["supported", "stable"] and not t.loc["unsupported", "stable"] else
               "yes, and so can the unsupported wall" if t.loc["supported", "stable"] else "no")
    answer = (f"Table 5.1's question, can the supported wall be cut with the aggressive parameters: {verdict}. At "
              f"4000 rpm the limiting depth is {t.loc['unsupported', 'depth_limit_mm']:.1f} mm unsupported and "
              f"{t.loc['supported', 'depth_limit_mm']:.1f} mm with the support, against the 29.5 mm roughing depth "
              f"(linear stability, no interval). For the Table 3.4 cut the lowest limit over "
              f"{RPM[0]:g}-{RPM[-1]:g} rpm rises from {low_bare:.2f} mm to {low_held:.1f} mm with the support.")
    stable_frac = float(np.mean(bare.stable_at(depth)))
    from stiffness.maps import Wall

    height = float(Wall().height_mm)
    deep = np.isfinite(held.depth_limit_mm) & (held.depth_limit_mm > height)
    notes = [
        f"Unsupported, the cut's {depth:g} mm depth is stable at {100 * stable_frac:.0f} % of the speeds "
        f"{RPM[0]:g}-{RPM[-1]:g} rpm (lowest limit {low_bare:.3f} mm); with the support at "
        f"{100 * float(np.mean(held.stable_at(depth))):.0f} % (lowest limit {low_held:.1f} mm).",
        "The support enters the lobes through its contact stiffness and damping, and the SLE through its force at "
        "0 Hz (force control: the head adds no static stiffness) and through the coupled FRF at the tooth-passing "
        "harmonics. " + _sle_change_note(both) + " The contact values come from one amplitude ratio of the "
        "thesis's tap tests, where k and c cannot be separated (README, thinwall lobes).",
        "Both methods take the helix as zero and the tool as rigid."
        + (f" With the support, {int(np.sum(deep))} speed(s) have limits above the wall height ({height:g} mm): "
           "there the wall's dynamics at this point limit no depth that can be cut, the tool's would first."
           if np.any(deep) else ""),
    ] + [f"stability warning: {w}" for w in dict.fromkeys(dyn["warnings"] + bare.warnings + held.warnings
                                                             + t51_warnings)]
    summary = {
        "point_mm": list(POINT_MM), "support_force_N": SUPPORT_FORCE_N, "contact_stiffness_N_per_mm": dyn["k_N_per_mm"],
        "lowest_limit_unsupported_mm": low_bare, "lowest_limit_supported_mm": low_held,
        "table_5_1": t51.to_dict(orient="records"), "verdict_table_5_1": verdict,
        "support_head": head.name, "contact_damping_Ns_per_mm": dyn["coupling"].damping_Ns_per_mm,
        "sle_supported_change_mm": _sle_change(both),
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
