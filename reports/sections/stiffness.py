"""Section 3: stiffness of the wall (thesis Fig 3.5, 4.1, 4.19, Table 4.4; paper D.2 Table 1).

Every stiffness model of :mod:`stiffness` (``available_maps()``: beam,
calibrated, measured, plate, separable) is built with its default options
through :func:`stiffness.build_map` and shown three ways: along the
measurement line Yw = -6 mm with the five measured points (Fig 3.5, 4.1),
down the height (Fig 4.19) and as a contour map over the whole wall face
with the measured points overlaid. The mean stiffness along the rectangle
and circle paths is compared with Table 4.4 via
:func:`stiffness.path_means`.
"""

from __future__ import annotations

import matplotlib
import numpy as np
import pandas as pd

from calibration_data.geometry import PROBING_LINE_Y_MM
from reports.content import ReportFigure, ReportTable, SectionResult, SectionUnavailable
from reports.figures import COLORS, REPORT_RC, WALL_X_LABEL, WALL_Y_LABEL, contour_map, mark_points, new_figure
from reports.sections import section_title
from reports.thesis import reported, table_source

__all__ = ["build", "GRID_X", "GRID_Y", "stiffness_map_panel", "stiffness_map_figure"]

KEY = "stiffness"
#: Contour grid: 5 mm along the length, ~5 mm down the height. Enough for
#: smooth maps; the FE maps cost a few ms per point, so a finer grid would
#: dominate the report's build time (benchmarks/report_build.py). [points]
GRID_X, GRID_Y = 51, 21
#: Path sampling for the Table 4.4 means: the means change < 1e-5 relative
#: between 0.1 mm and 1 mm (checked for the separable map). [mm]
PATH_SPACING_MM = 1.0


def _maps(context):
    """{name: map} for every model that builds; {name: reason} for those that do not."""
    from stiffness import available_maps
    maps, missing = {}, {}
    for name in available_maps():
        try:
            maps[name] = context.stiffness_map(name)
        except ImportError as exc:  # a registered model whose module has not landed yet
            missing[name] = f"stiffness model {name!r} not importable yet ({exc})"
    return maps, missing


def _measured(context):
    from stiffness import measured_points
    return context.memo("stiffness:measured_points", measured_points)


def _fig_3_5(context, maps):
    x, _y, k = _measured(context)
    fig, axes = new_figure(width_in=6.5, height_in=3.4)
    ax = axes[0, 0]
    mark_points(ax, x, k, label="measured (D.2 Table 1)")
    xs = np.linspace(x.min(), x.max(), 200)
    ax.plot(xs, maps["measured"].stiffness_N_per_mm(xs, np.full_like(xs, PROBING_LINE_Y_MM)),
            color=COLORS[0], label="least-squares parabola")
    ax.set_xlabel(WALL_X_LABEL)
    ax.set_ylabel("static stiffness [N/mm]")
    ax.set_title("Static stiffness measured along the wall at Y_w = -6 mm (like Fig 3.5)")
    ax.legend(fontsize=8)
    return ReportFigure(
        name="fig_3_5_measured_stiffness", figure=fig,
        caption="The five measured static stiffness points along X_w and the least-squares parabola "
                "through them (the fit the thesis uses for its simulations)",
        source=f"stiffness_measured: {table_source('stiffness_measured')}; fit stiffness.measured_map")


def _fig_4_1(context, maps):
    x, _y, k = _measured(context)
    fig, axes = new_figure(width_in=7.0, height_in=3.6)
    ax = axes[0, 0]
    xs = np.linspace(-250.0, 0.0, 251)
    ys = np.full_like(xs, PROBING_LINE_Y_MM)
    for color, (name, m) in zip(COLORS, maps.items()):
        ax.plot(xs, m.stiffness_N_per_mm(xs, ys), color=color, label=name,
                linewidth=2.0 if name == "measured" else 1.2)
    mark_points(ax, x, k, label="measured points")
    ax.set_xlabel(WALL_X_LABEL)
    ax.set_ylabel("static stiffness at Y_w = -6 mm [N/mm]")
    ax.set_title("Stiffness profile along the wall, every model (like Fig 4.1)")
    ax.legend(fontsize=8, ncol=2)
    return ReportFigure(
        name="fig_4_1_stiffness_along_x", figure=fig,
        caption="Static stiffness along the full length at the measurement height Y_w = -6 mm: the "
                "measured parabola extrapolated to X_w = -250..0 mm (Fig 4.1) and every FE/derived model",
        source=f"stiffness_measured ({table_source('stiffness_measured')}); models stiffness.build_map("
               f"{', '.join(maps)}) with default options")


def _fig_4_19(context, maps):
    from stiffness import beam_height_profile, BeamModel
    y, k_beam = beam_height_profile(BeamModel())
    finite = np.isfinite(k_beam)
    fig, axes = new_figure(1, 2, width_in=7.5, height_in=3.6)
    ax, ax_ratio = axes[0]
    ax.semilogx(k_beam[finite], y[finite], "o-", color=COLORS[0], markersize=3, label="beam (App. B.4)")
    ys = np.linspace(0.0, -100.0, 101)
    for color, (name, m) in zip(COLORS[1:], ((n, m) for n, m in maps.items() if n != "beam")):
        ax.semilogx(m.stiffness_N_per_mm(np.full_like(ys, -125.0), ys), ys, color=color,
                    label=f"{name} at X_w = -125 mm")
    ax.set_xlabel("static stiffness [N/mm]")
    ax.set_ylabel(WALL_Y_LABEL)
    ax.set_title("Stiffness down the height (like Fig 4.19)")
    ax.legend(fontsize=7)
    ratio = k_beam[finite] / k_beam[finite][np.argmax(y[finite])]
    ax_ratio.semilogx(ratio, y[finite], "o-", color=COLORS[0], markersize=3)
    ax_ratio.axvline(reported("beam_stiffness_ratio_bottom_to_top")["value"], color="gray", linestyle="--",
                     label="thesis: 'over 500 times'")
    ax_ratio.set_xlabel("k(Y_w) / k(top) [-]")
    ax_ratio.set_ylabel(WALL_Y_LABEL)
    ax_ratio.set_title("Beam stiffness relative to the top edge")
    ax_ratio.legend(fontsize=7)
    figure = ReportFigure(
        name="fig_4_19_stiffness_height_profile", figure=fig,
        caption="Static stiffness down the wall height: the 21-element cantilever beam on the "
                "dynamometer spring (thesis App. B.4, Fig 4.19) and the other models at mid-length; "
                "right, the beam's ratio to its value at the top edge (the thesis: 1 to over 500)",
        source="beam_fe_parameters (thesis App. B.4) via stiffness.beam_height_profile; models "
               "stiffness.build_map; thesis ratio from reported_values (Fig 4.19)")
    return figure, float(ratio.max())


def _grid(m):
    xs = np.linspace(-m.wall.length_mm, 0.0, GRID_X)
    ys = np.linspace(0.0, -m.wall.height_mm, GRID_Y)
    X, Y = np.meshgrid(xs, ys)
    return xs, ys, m.stiffness_N_per_mm(X, Y)


#: Most query points drawn as markers on a single-map figure (more would hide the map). [points]
MAX_MARKED_QUERY_POINTS = 500


def stiffness_map_panel(ax, smap, *, measured=None, paths=(), query=None, title=None, levels=14,
                        colorbar=True, grid=None):
    """One stiffness map over the wall face on ``ax``: log contour, measured points, paths, query points.

    Parameters
    ----------
    ax : matplotlib Axes
    smap : stiffness.StiffnessMap
        The map, evaluated on a GRID_X x GRID_Y grid over its wall. [-]
    measured : (x_mm, y_mm) or None
        Measured points to mark (D.2 Table 1). [mm]
    paths : sequence of (stiffness.ToolPath, matplotlib format string)
        Tool paths to draw. [-]
    query : (x_mm, y_mm) or None
        Query points to mark with ``+`` (at most :data:`MAX_MARKED_QUERY_POINTS`). [mm]
    title : str or None
        Panel title (default: the map's name). [-]
    levels : int or array_like
        Contour levels in log10(N/mm) (one array shared by panels compared side by side). [-]
    colorbar : bool
        Draw the panel's own colour bar. [-]
    grid : (xs, ys, k) or None
        The map already evaluated on its grid (:func:`_grid`), to skip a second evaluation. [mm, N/mm]

    Returns
    -------
    QuadContourSet
    """
    xs, ys, k = _grid(smap) if grid is None else grid
    cs = contour_map(ax, xs, ys, k, label="stiffness [N/mm]", log=True, levels=levels, colorbar=colorbar)
    if measured is not None:
        mark_points(ax, *measured, label="measured points")
    for path, style in paths:
        ax.plot(path.x_mm, path.y_mm, style, linewidth=0.8, label=f"path {path.name}")
    if query is not None and len(query[0]) <= MAX_MARKED_QUERY_POINTS:
        ax.plot(query[0], query[1], "+", color="tab:red", markersize=6, linestyle="none", label="query points")
    ax.set_title(smap.name if title is None else title, size=9)
    return cs


def stiffness_map_figure(smap, *, path=None, query=None):
    """The report's stiffness-map panel as a figure of its own (``thinwall stiffness --png``).

    Parameters
    ----------
    smap : stiffness.StiffnessMap
    path : stiffness.ToolPath or None
        A tool path to draw (``--path``). [-]
    query : (x_mm, y_mm) or None
        Query points to mark (``--points``, ``--grid``). [mm]

    Returns
    -------
    matplotlib.figure.Figure
    """
    from stiffness import measured_points

    mx, my, _mk = measured_points()
    with matplotlib.rc_context(REPORT_RC):
        fig, axes = new_figure(1, 1, width_in=7.0, height_in=3.4)
        stiffness_map_panel(axes[0, 0], smap, measured=(mx, my), paths=[(path, "w-")] if path is not None else (),
                            query=None if path is not None else query,
                            title=f"static stiffness, model {smap.name}")
        axes[0, 0].legend(loc="lower left", fontsize=7)
    return fig


def _fig_maps(context, maps):
    x, y, _k = _measured(context)
    from stiffness import path_by_name
    names = list(maps)
    ncols = 2
    nrows = (len(names) + ncols - 1) // ncols
    fig, axes = new_figure(nrows, ncols, width_in=9.0, height_in=2.3 * nrows + 0.4)
    paths = [(path_by_name(path_name, 1.0), style) for path_name, style in (("rectangle", "w-"), ("circle", "w--"))]
    grids = {name: _grid(maps[name]) for name in names}
    levels = _shared_log_levels([g[2] for g in grids.values()])
    for ax, name in zip(axes.flat, names):
        cs = stiffness_map_panel(ax, maps[name], measured=(x, y), paths=paths, title=f"{name}", levels=levels,
                                 colorbar=False, grid=grids[name])
    for ax in list(axes.flat)[len(names):]:
        ax.set_visible(False)
    bar = fig.colorbar(cs, ax=[ax for ax in axes.flat if ax.get_visible()], shrink=0.8)
    bar.set_label("log10 stiffness [N/mm], one scale for every panel")
    return ReportFigure(
        name="stiffness_maps", figure=fig,
        caption="Static stiffness over the wall face for every model (one log colour scale shared by all panels; the clamp is at "
                "Y_w = -101.6 mm, the free edge at 0), with the five measured points (red) and the "
                "rectangle (solid) and circle (dashed) paths of section 4.3.4.2 (Fig 4.22)",
        source=f"stiffness.build_map({', '.join(names)}); measured points "
               f"{table_source('stiffness_measured')}; paths stiffness.path_by_name")


def _shared_log_levels(fields, step: float = 0.25):
    """Contour levels every ``step`` decades spanning every finite positive value of ``fields``. [log10 N/mm]"""
    logs = [np.log10(f[np.isfinite(f) & (f > 0)]) for f in map(np.asarray, fields)]
    lo, hi = min(float(v.min()) for v in logs), max(float(v.max()) for v in logs)
    return np.arange(np.floor(lo / step) * step, np.ceil(hi / step) * step + step / 2, step)


def _points_table(context, maps):
    x, y, k = _measured(context)
    rows = []
    for name, m in maps.items():
        model_k = m.stiffness_N_per_mm(x, y)
        for xi, yi, ki, mi in zip(x, y, k, model_k):
            rows.append({"model": name, "x_mm": xi, "y_mm": yi, "measured_N_per_mm": ki,
                         "model_N_per_mm": mi, "error_pct": 100.0 * (mi - ki) / ki})
    frame = pd.DataFrame(rows)
    rms = (frame.groupby("model", sort=False)["error_pct"]
           .apply(lambda e: float(np.sqrt(np.mean(e ** 2)))).rename("rms_error_pct").reset_index())
    return frame, rms


def _path_table(maps):
    from stiffness import path_means
    rows = []
    for name, m in maps.items():
        for path, entry in path_means(m, spacing_mm=PATH_SPACING_MM).items():
            rows.append({"model": name, "path": path, "mean_stiffness_N_per_mm": entry["mean_N_per_mm"],
                         "table_4_4_N_per_mm": entry["table_4_4_N_per_mm"],
                         "ratio_to_table": entry["ratio_to_table"]})
    return pd.DataFrame(rows)


def build(context) -> SectionResult:
    """Measured points, every model's profile and map, errors at the points, path means."""
    maps, missing = _maps(context)
    if "measured" not in maps:
        raise SectionUnavailable("the measured-stiffness map is not available")
    fig_45, ratio_max = _fig_4_19(context, maps)
    figures = (_fig_3_5(context, maps), _fig_4_1(context, maps), fig_45, _fig_maps(context, maps))
    points, rms = _points_table(context, maps)
    paths = _path_table(maps)
    descriptions = pd.DataFrame([{"model": n, "description": _describe(m)} for n, m in maps.items()])
    tables = (
        ReportTable(name="stiffness_at_measured_points", frame=points,
                    caption="Every model at the five measured points, and its error relative to the "
                            "measurement",
                    source=f"stiffness_measured: {table_source('stiffness_measured')}; stiffness.build_map"),
        ReportTable(name="stiffness_rms_error", frame=rms,
                    caption="RMS relative error of each model over the five measured points",
                    source="computed from the table above"),
        ReportTable(name="path_mean_stiffness", frame=paths,
                    caption="Arc-length mean stiffness along the rectangle and circle paths (section "
                            "4.3.4.2) next to the means Table 4.4 prints",
                    source=f"paths_force_limits: {table_source('paths_force_limits')}; stiffness.path_means"),
        ReportTable(name="stiffness_models", frame=descriptions,
                    caption="The stiffness models and their parameters (describe())",
                    source="stiffness.build_map(name).describe()"),
    )
    sep = paths[paths["model"] == "separable"].set_index("path") if "separable" in maps else None
    notes = [
        "The least-squares parabola through the five measured points does not pass through them: it "
        f"gives {maps['measured'].stiffness_N_per_mm(-125.0, PROBING_LINE_Y_MM):.0f} N/mm at X_w = -125 mm "
        "where 5000 N/mm was measured (residuals in the table above). The thesis uses this parabola "
        "for all its simulations.",
        f"The beam's stiffness grows by a factor {ratio_max:.0f} from the top edge down to the clamp "
        "(thesis Fig 4.19: 'from 1 to over 500 times'; a rigid clamp would make it infinite at the base, "
        "the dynamometer spring keeps it finite).",
    ]
    if sep is not None:
        ratio_line = float(maps["separable"].stiffness_N_per_mm(-125.0, PROBING_LINE_Y_MM)
                           / maps["measured"].stiffness_N_per_mm(-125.0, PROBING_LINE_Y_MM))
        notes.append(
            f"Separable map (thesis section 4.3.4.1) path means: rectangle "
            f"{sep.loc['rectangle', 'mean_stiffness_N_per_mm']:.3g} N/mm, circle "
            f"{sep.loc['circle', 'mean_stiffness_N_per_mm']:.3g} N/mm against Table 4.4's 3.99e3 / 5.82e4 N/mm "
            f"(ratios {sep.loc['rectangle', 'ratio_to_table']:.2f} / {sep.loc['circle', 'ratio_to_table']:.2f}); "
            "the map scales the measured profile by the beam's ratio to the TOP edge, so on the "
            f"measurement line itself (Y_w = -6 mm) it is {100 * (ratio_line - 1):.0f} % stiffer than the "
            "measured parabola. "
            "The printed rectangle repeats the corner (-90, 0); we use (-90, -5) for the missing one.")
    notes.extend(f"not available: {reason}" for reason in missing.values())
    summary = {
        "models": list(maps),
        "rms_error_pct_at_measured_points": dict(zip(rms["model"], rms["rms_error_pct"])),
        "path_mean_stiffness_N_per_mm": {f"{r.model}:{r.path}": r.mean_stiffness_N_per_mm
                                         for r in paths.itertuples()},
        "beam_ratio_bottom_to_top": ratio_max,
    }
    return SectionResult(
        key=KEY, title=section_title(KEY),
        intro="The static stiffness normal to the wall, k(X_w, Y_w), from the five measured points "
              "(paper D.2 Table 1) and from the finite-element and derived models of the stiffness "
              "package; every later simulation samples one of these maps.",
        answer=_answer(summary["rms_error_pct_at_measured_points"]),
        undecided=(f"The stiffness away from the {points['x_mm'].nunique()} measured points, all on one line "
                   f"{abs(PROBING_LINE_Y_MM):g} mm below the free edge: there only the models speak, and they "
                   f"already differ by {min(summary['rms_error_pct_at_measured_points'].values()):.0f}-"
                   f"{max(summary['rms_error_pct_at_measured_points'].values()):.0f} % RMS at the points.",),
        figures=figures, tables=tables, notes=tuple(notes), summary=summary)


def _answer(rms_pct: dict) -> str:
    """Which map to trust: the models ranked by their RMS error at the five measured points."""
    ranked = sorted(rms_pct, key=rms_pct.get)
    models = [m for m in ranked if m != "measured"]
    text = (f"Of the wall models, {models[0]} fits the five measured points best (RMS error "
            f"{rms_pct[models[0]]:.1f} %, next {models[1]} {rms_pct[models[1]]:.1f} %)" if len(models) > 1 else "")
    text = text.replace("the five measured points", "the measured points")
    if "measured" in rms_pct:
        text += (("; " if text else "") + f"the thesis's parabola through the points itself misses them by "
                 f"{rms_pct['measured']:.1f} % RMS, so the points cannot tell maps apart below about that level")
    return text + "."


def _describe(m) -> str:
    d = m.describe()
    return "; ".join(f"{k}={v}" for k, v in d.items() if not isinstance(v, (dict, list)))
