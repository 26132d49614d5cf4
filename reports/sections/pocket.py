"""Section: pocket milling of the eight-pocket Al 7075-T6 L-profile (thesis §5.2.2, Table 5.1, paper D.1).

The study of :mod:`pocket_milling` on the shipped part ``pocket_profile``:
per-pocket maps of the static floor error at the 9 probe points for the
unsupported parts (AU = CU) and the supported one (AS, 60 N pad), the
maxima next to D.1's (about 40 um, 63 %; walls 1 % and 6 %), how much the
floor pad stiffens the side walls, and cycle time / MRR next to D.1 Table 2.

For speed the report meshes the part at :data:`ELEMENT_MM` (the README gives
the 12 mm numbers of ``thinwall pocket form-error``, within a few per cent);
the study is cached on disk (:mod:`pocket_milling.cache`).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pandas as pd

from reports.content import ReportFigure, ReportTable, SectionResult
from reports.sections import section_title

__all__ = ["build", "build_part", "ELEMENT_MM"]

KEY = "pocket"
#: In-plane element edge of the report's solid (coarser than the CLI's 12 mm, for a fast report). [mm]
ELEMENT_MM = 20.0
_UM = 1e3   # mm -> um for display


def _study(context):
    def run():
        from pocket_milling.cache import cached_pocket_study
        from pocket_milling.model import Pad, PocketPartModel
        from pocket_milling.process import published_coefficients

        model = replace(PocketPartModel(), element_mm=ELEMENT_MM)
        coefficients, source = published_coefficients()
        return model, Pad(), source, cached_pocket_study(model, Pad(), coefficients)
    return context.memo("pocket:study", run)


def _maps_figure(model, study):
    import matplotlib.pyplot as plt

    floors = study["floors"]
    values = {"AU = CU (unsupported)": [f.unsupported_mm for f in floors],
              "AS (60 N pad, force-controlled)": [f.pad_force_controlled_mm for f in floors]}
    vmax = max(float(np.max(np.abs(np.concatenate(v)))) for v in values.values()) * _UM
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.4), constrained_layout=True)
    profile = model.profile
    for ax, (label, errs) in zip(axes, values.items()):
        for f, e in zip(floors, errs):
            q = profile.pocket(f.pocket)
            # cells centred on the probe points at 1/4, 1/2, 3/4 of the floor
            lx, ly = q.length_mm / 8, q.width_mm / 8
            image = ax.imshow((e * _UM).reshape(3, 3), origin="lower", cmap="RdBu_r", vmin=-vmax, vmax=vmax,
                              extent=(q.x_mm[0] + lx, q.x_mm[1] - lx, q.y_mm[0] + ly, q.y_mm[1] - ly))
            ax.add_patch(plt.Rectangle((q.x_mm[0], q.y_mm[0]), q.length_mm, q.width_mm, fill=False, lw=0.6))
            ax.text(q.x_mm[0] + 3, q.y_mm[1] - 12, str(f.pocket), fontsize=8)
        ax.set_xlim(0, profile.length_mm)
        ax.set_ylim(0, profile.width_mm)
        ax.set_aspect("equal")
        ax.set_title(label)
        ax.set_xlabel("x [mm]")
        ax.set_ylabel("y [mm]")
    fig.colorbar(image, ax=axes, label="floor error at the 9 probe points [um] (> 0 undercut)")
    return fig


def build(context) -> SectionResult:
    """The thesis report's section, on the shipped part's default model."""
    return _section(*_study(context), part_name="pocket_profile")


def build_part(part) -> SectionResult:
    """The same section for a user's pocketed part (``thinwall report --part``): its [pocket], clamps, pad."""
    from pocket_milling.cache import cached_pocket_study
    from pocket_milling.part_file import pocket_setup
    from pocket_milling.process import published_coefficients

    _, pad, model = pocket_setup(part, element_mm=None)
    model = replace(model, element_mm=max(model.element_mm, ELEMENT_MM))
    coefficients, source = published_coefficients()
    return _section(model, pad, source, cached_pocket_study(model, pad, coefficients), part_name=part.name,
                    synthetic=bool(getattr(part, "synthetic", False)),
                    title="7. Pocket milling: the part's floors and side walls, with and without the pad")


def _section(model, pad, source, study, *, part_name: str, synthetic: bool = False,
             title: str | None = None) -> SectionResult:
    from pocket_milling.cycle_time import identify_overheads, nominal_cycle_time
    from pocket_milling.process import load_process, pocket_tool
    from pocket_milling.study import carried_comparison, d1_comparison

    comparison = pd.DataFrame(d1_comparison(study))
    per_pocket = pd.DataFrame([{
        "pocket": f.pocket, "floor_AU_CU_max_um": float(np.max(np.abs(f.unsupported_mm)) * _UM),
        "floor_AS_force_controlled_max_um": float(np.max(np.abs(f.pad_force_controlled_mm)) * _UM),
        "floor_AS_pad_held_max_um": float(np.max(np.abs(f.pad_held_mm)) * _UM),
        "floor_centre_stiffness_gain_pct": float(100 * (f.stiffness_pad_N_per_mm[4] / f.stiffness_unsupported_N_per_mm[4] - 1)),
        "wall_AU_max_um": float(np.max(np.abs(w.unsupported_mm)) * _UM),
        "wall_stiffness_gain_max_pct": float(np.max(100 * (w.stiffness_pad_N_per_mm / w.stiffness_unsupported_N_per_mm - 1))),
    } for f, w in zip(study["floors"], study["walls"])])
    tool = pocket_tool()
    cycle = pd.DataFrame([{"condition": c, "model_total_min": nominal_cycle_time(model.profile, load_process(c), tool).total_min,
                           "d1_total_min": t, "model_mrr_mm3_per_min": nominal_cycle_time(model.profile, load_process(c),
                                                                                         tool).material_removal_rate_mm3_per_min,
                           "d1_mrr_mm3_per_min": m}
                          for c, t, m in (("aggressive", 6.14, 52456.0), ("conservative", 9.75, 33033.0))])
    split = identify_overheads(6.14, 9.75)
    figure = ReportFigure(
        name="pocket_floor_error_maps", figure=_maps_figure(model, study),
        caption="Static floor error of the floor-finishing pass at the 9 probe points of each pocket, in the part's plan "
                "view, unsupported (AU = CU) and with the 60 N pad under the floor being cut (AS)",
        source=f"pocket_milling on the part {part_name} ({model.element_mm:g} mm grid); Table 5.1 "
               f"(pocket_conditions); coefficients: {source}")
    tables = (
        ReportTable(name="pocket_vs_d1", frame=comparison, caption="AU / AS / CU maxima against D.1 and thesis 5.2.2",
                    source="pocket_milling.study.d1_comparison; reported_values (D.1 4.2, thesis Figs 5.18, 5.19)"),
        ReportTable(name="pocket_vs_d1_roughing_carried", frame=pd.DataFrame(carried_comparison(study)),
                    caption="AU / AS / CU with roughing's error carried into finishing (the stock the finishing "
                            "pass really meets): AU and CU now differ",
                    source="pocket_milling.carried, pocket_milling.study.carried_comparison"),
        ReportTable(name="pocket_per_pocket", frame=per_pocket,
                    caption="Per pocket: floor and wall maxima and how much the floor pad stiffens the floor centre "
                            "(point 5) and, at most, any side-wall point",
                    source="pocket_milling.study.pocket_study"),
        ReportTable(name="pocket_cycle_time", frame=cycle, caption="Cycle time and MRR per closed pocket",
                    source="pocket_milling.cycle_time; D.1 Table 2"),
    )
    row = {r["quantity"]: r["model"] for r in d1_comparison(study)}
    fc = row["floor max |error| AS, force-controlled pad"]
    cu = row["floor max |error| CU (= AU)"]
    notes = (
        "AU = CU in the finishing-only models: the two condition sets finish with the same feed (0.075 mm/tooth). "
        "Carrying roughing's error into finishing (second table) separates them: the aggressive roughing feed "
        "leaves more wall stock and pulls the floor further up (the helix's axial force); its roughing errors use "
        "the finished part's compliance, an upper bound.",
        "The pad is a 40 x 40 mm spring bed of 0.88 N/mm^3 pressed with 60 N (CHOSEN: the seed gives no pad data). "
        "Pressed, it pushes the floor towards the tool; held in place it also stiffens it; under an ideal force "
        "controller it only pushes. D.1's result (about 40 um, 63 % below CU) sits between the two limits.",
        f"Cycle time: the nominal path (no air moves) takes about half D.1's times; only the roughing feed differs "
        f"between the sets, so D.1's two times give the real roughing time at 0.30 mm/tooth, "
        f"{split['roughing_aggressive_min']:.2f} min, and {split['finishing_and_air_min']:.2f} min of finishing and "
        "air; the 37 % is the time saved, 1 - 6.14/9.75.",
        "Not in this section: the chatter limit of the 29.5 x 2 mm roughing cut on a wall (`thinwall pocket lobes`, "
        "zero-order approximation on this solid's modes, with and without the pad; too slow for the report), the "
        "floors' chatter along the tool axis (outside the lateral stability model), and the machining sequence "
        "(every pocket is computed on the finished part).",
    )
    return SectionResult(
        key=KEY, title=title or section_title(KEY),
        intro="The other study of the thesis: eight pockets of 122 x 88 x 30 mm with 2 mm floors and walls in an "
              "Al 7075-T6 L-profile, finished with a 16 mm bull-nose cutter, the floor supported by a rubber pad "
              "pressed with 60 N. A 3-D solid of the shipped part (its layout, clamping and pad chosen where the "
              "seed is silent) gives the static floor and wall errors of the three D.1 parts.",
        answer=f"Floors: max {cu * _UM:.0f} um unsupported, {fc * _UM:.0f} um with the force-controlled 60 N pad "
               f"({100 * (1 - fc / cu):.0f} % lower; D.1: about 40 um, 63 %). Walls: the floor pad changes the worst "
               f"wall error by {row['wall decrease AS vs AU']:.1f} % (D.1: 1 %): it pushes normal to the floor, the "
               "walls bend normal to themselves.",
        figures=(figure,), tables=tables, notes=notes,
        undecided=(("every measurement of this part is SYNTHETIC",) if synthetic else ()),
        summary={"floor_max_cu_mm": cu, "floor_max_as_force_controlled_mm": fc,
                 "wall_decrease_as_pct": row["wall decrease AS vs AU"], "element_mm": model.element_mm})
