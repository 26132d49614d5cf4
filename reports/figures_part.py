"""Figures of one part: its stiffness map (outline, pockets, clamps, probe points) and measured vs fitted FRFs.

Used by ``thinwall stiffness --part P --png`` and ``thinwall frf --part P --measured --png``.
The functions take model objects and plain arrays (``reports`` sits below ``thinwall``
on the import ladder and does not read part files).
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
from matplotlib import patheffects  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

from reports.figures import COLORS, REPORT_RC, WALL_X_LABEL, WALL_Y_LABEL, new_figure  # noqa: E402

__all__ = ["part_stiffness_map_figure", "frf_fit_figure", "PART_DPI"]

#: Resolution of the part figures: print quality at their 7-inch width. [dots/inch]
PART_DPI = 150
#: Grid the map is evaluated on (along the length; the height follows the aspect ratio). [points]
MAP_GRID_X = 161
#: Most query points drawn as markers (more would hide the map). [points]
MAX_MARKED_QUERY_POINTS = 500


#: Background of the white labels on the map (readable on every colour of the colour map).
_LABEL_BOX = {"boxstyle": "round,pad=0.15", "facecolor": "black", "alpha": 0.45, "linewidth": 0}


def _nice_ticks(lo: float, hi: float) -> list[float]:
    """1-2-5 ticks between ``lo`` and ``hi`` (at most about 7). [same unit]"""
    decades = np.arange(np.floor(np.log10(lo)), np.ceil(np.log10(hi)) + 1)
    for steps in ((1, 2, 5), (1, 3), (1,)):
        ticks = [m * 10 ** d for d in decades for m in steps if lo <= m * 10 ** d <= hi]
        if len(ticks) <= 7:
            return ticks
    return ticks


def _clamp_segments(wall):
    """(name, xs, ys) of every clamped edge, workpiece frame. [mm]"""
    L, H = wall.length_mm, wall.height_mm
    edges = {"bottom": ([-L, 0.0], [-H, -H]), "left": ([-L, -L], [-H, 0.0]), "right": ([0.0, 0.0], [-H, 0.0])}
    return [(name, *edges[name]) for name in wall.clamped]


def part_stiffness_map_figure(smap, *, title: str, pockets=(), probes=None, residual_pct=None,
                              path=None, query=None):
    """The stiffness map of one part's wall, with what the part file says about it.

    Parameters
    ----------
    smap : stiffness.StiffnessMap
        The map; its ``wall`` gives the outline and the clamped edges. [-]
    title : str
        Figure title (the part and the model). [-]
    pockets : sequence of ((x0, x1), (y0, y1), floor_mm)
        Pockets milled from the back face: outlined and hatched, floor thickness written. [mm]
    probes : (x_mm, y_mm, labels) or None
        The part's own probe points. [mm]
    residual_pct : array_like or None
        Calibrated-minus-measured stiffness at each probe point, written beside it. [%]
    path : stiffness.ToolPath or None
        A tool path to draw. [-]
    query : (x_mm, y_mm) or None
        Query points, marked with ``+``. [mm]

    Returns
    -------
    matplotlib.figure.Figure
    """
    wall = smap.wall
    L, H = wall.length_mm, wall.height_mm
    nx = MAP_GRID_X
    ny = max(21, int(round(nx * H / L)))
    xs, ys = np.linspace(-L, 0.0, nx), np.linspace(-H, 0.0, ny)
    X, Y = np.meshgrid(xs, ys)
    k = smap.stiffness_N_per_mm(X, Y)
    finite = np.isfinite(k) & (k > 0)
    z = np.ma.masked_where(~finite, np.where(finite, k, 1.0))
    lo = float(k[finite].min())
    # the stiffness grows without bound towards a clamp: the colours span the body of the wall
    # (up to the 97th percentile, at most 300 x the minimum) and the rest is the "more" colour
    hi = float(min(np.quantile(k[finite], 0.97), 300.0 * lo, k[finite].max()))
    aspect = H / L
    with matplotlib.rc_context(REPORT_RC):
        fig, axes = new_figure(1, 1, width_in=7.0, height_in=min(6.0, max(2.8, 7.0 * aspect * 0.8 + 1.2)))
        ax = axes[0, 0]
        ax.grid(False)
        levels = np.geomspace(lo, hi, 15)
        cs = ax.contourf(xs, ys, z, levels=levels, norm=LogNorm(vmin=lo, vmax=hi), cmap="viridis", extend="max")
        bar = fig.colorbar(cs, ax=ax, shrink=0.85, pad=0.02)
        bar.set_label("stiffness normal to the wall [N/mm]")
        ticks = [t for t in _nice_ticks(lo, hi)]
        bar.set_ticks(ticks)
        bar.set_ticklabels([f"{t:g}" for t in ticks])
        bar.minorticks_off()
        ax.add_patch(Rectangle((-L, -H), L, H, fill=False, edgecolor="black", linewidth=1.0))
        for i, ((x0, x1), (y0, y1), floor) in enumerate(pockets):
            ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, edgecolor="white", linewidth=1.0,
                                   hatch="///", alpha=0.9))
            ax.text((x0 + x1) / 2, y1 - 1.5, f"pocket, floor {floor:g} mm", ha="center", va="top", fontsize=7,
                    color="white", bbox=_LABEL_BOX)
        for name, ex, ey in _clamp_segments(wall):
            ax.plot(ex, ey, color="black", linewidth=4.5, solid_capstyle="butt", clip_on=False)
            if name == "bottom":
                ax.annotate("clamped", ((ex[0] + ex[1]) / 2, ey[0]), xytext=(0, -2), textcoords="offset points",
                            ha="center", va="top", fontsize=7.5, fontweight="bold")
            else:
                ax.annotate("clamped", (ex[0], (ey[0] + ey[1]) / 2), xytext=(-4 if name == "left" else 4, 0),
                            textcoords="offset points", ha="right" if name == "left" else "left",
                            va="center", rotation=90, fontsize=7.5, fontweight="bold")
        if probes is not None:
            px, py, labels = probes
            ax.plot(px, py, "o", color="tab:red", markeredgecolor="white", markersize=6, linestyle="none",
                    label="probe points (part file)")
            for j, (x, y, text) in enumerate(zip(px, py, labels)):
                note = str(text) if residual_pct is None else f"{text}: {residual_pct[j]:+.1f} %"
                ax.annotate(note, (x, y), textcoords="offset points", xytext=(0, -7), ha="center", va="top",
                            fontsize=7, color="white", bbox=_LABEL_BOX)
        if path is not None:
            ax.plot(path.x_mm, path.y_mm, "-", color="white", linewidth=1.2, label=f"path {path.name}",
                    path_effects=[patheffects.Stroke(linewidth=2.6, foreground="black"), patheffects.Normal()])
        if query is not None and len(query[0]) <= MAX_MARKED_QUERY_POINTS:
            ax.plot(query[0], query[1], "+", color="black", markersize=7, markeredgewidth=1.2, linestyle="none",
                    label="query points")
        ax.set_xlim(-L * 1.04, L * 0.04)
        ax.set_ylim(-H - 0.12 * H, 0.06 * H)
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel(WALL_X_LABEL)
        ax.set_ylabel(WALL_Y_LABEL)
        ax.set_title(title)
        handles, labels = ax.get_legend_handles_labels()
        if pockets:   # a proxy: the white hatch of the map would not show on the white legend
            handles.insert(0, Rectangle((0, 0), 1, 1, fill=False, edgecolor="black", hatch="///"))
            labels.insert(0, "pocket (from the back face)")
        if residual_pct is not None:
            labels = [f"{t}, label: calibrated vs measured" if t.startswith("probe") else t for t in labels]
        if handles:
            fig.legend(handles, labels, loc="outside lower center", ncols=3, fontsize=7, frameon=False)
    return fig


def _phase_deg(h) -> np.ndarray:
    """Phase of a receptance in (-270, 90] deg: a mode's lag of 0..-180 deg does not wrap. [deg]"""
    p = np.degrees(np.angle(h))
    return np.where(p > 90.0, p - 360.0, p)


def frf_fit_figure(fits, *, title: str):
    """Measured against fitted receptance, magnitude (log) and phase, one colour per tapped point.

    Parameters
    ----------
    fits : sequence of (label, freq_Hz, measured_mm_per_N, fit_freq_Hz, fitted_mm_per_N)
        One entry per tapped point: the measured FRF (points kept after trimming) and the fitted
        model on a grid of its own (drawn as a line across trimmed bands too). [Hz, mm/N]
    title : str
        Figure title. [-]

    Returns
    -------
    matplotlib.figure.Figure
    """
    with matplotlib.rc_context(REPORT_RC):
        fig, axes = new_figure(2, 1, width_in=7.0, height_in=5.2, sharex=True)
        mag, phase = axes[0, 0], axes[1, 0]
        for i, (label, f, measured, f_fit, fitted) in enumerate(fits):
            c = COLORS[i % len(COLORS)]
            mag.semilogy(f, np.abs(measured), ".", color=c, markersize=2.0, alpha=0.5, label=f"{label} measured")
            mag.semilogy(f_fit, np.abs(fitted), "-", color=c, linewidth=1.1, label=f"{label} fitted")
            phase.plot(f, _phase_deg(measured), ".", color=c, markersize=2.0, alpha=0.5)
            phase.plot(f_fit, _phase_deg(fitted), "-", color=c, linewidth=1.1)
        mag.set_ylabel("|H| receptance [mm/N]")
        mag.set_title(title)
        mag.legend(fontsize=7, ncols=2)
        phase.set_ylabel("phase [deg]")
        phase.set_yticks([-270, -180, -90, 0, 90])
        phase.set_xlabel("frequency [Hz]")
    return fig
