"""Matplotlib helpers shared by the report sections (Agg backend, no pyplot state).

Figures are built with :class:`matplotlib.figure.Figure` directly, so the
report never touches pyplot's global figure manager and never opens a window;
:func:`render_png` turns a figure into PNG bytes. Every axis label carries its
unit (``"X_w [mm]"``), as the style guide asks.
"""

from __future__ import annotations

import io

import matplotlib

matplotlib.use("Agg")  # headless; set before anything imports pyplot

import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

__all__ = ["new_figure", "render", "render_png", "DPI", "REPORT_RC", "WALL_X_LABEL", "WALL_Y_LABEL", "contour_map",
           "mark_points", "style_axes", "COLORS"]

#: Resolution of the PNGs: sharp when pasted into a document at its 7-inch size; the
#: whole report build stays under a minute (benchmarks/report_build.py). [dots/inch]
DPI = 150
WALL_X_LABEL = "X_w along the wall [mm]"
WALL_Y_LABEL = "Y_w down the height [mm]"
#: Font sizes of every report figure, applied with ``matplotlib.rc_context`` while a
#: section builds (never set globally).
REPORT_RC = {"font.size": 8.5, "axes.titlesize": 9.5, "axes.labelsize": 9, "xtick.labelsize": 8,
             "ytick.labelsize": 8, "legend.fontsize": 7.5, "figure.titlesize": 10}
#: A colour cycle that stays readable in print (matplotlib's tab10).
COLORS = tuple(matplotlib.colormaps["tab10"].colors)


def new_figure(nrows: int = 1, ncols: int = 1, *, width_in: float = 7.0, height_in: float = 3.6,
               sharex: bool = False, sharey: bool = False):
    """A constrained-layout figure and its axes (always a 2-D array).

    Parameters
    ----------
    nrows, ncols : int
        Grid of axes. [-]
    width_in, height_in : float
        Figure size. [inch]
    sharex, sharey : bool
        Share axes between panels. [-]

    Returns
    -------
    fig : matplotlib.figure.Figure
    axes : ndarray of Axes, shape (nrows, ncols)
    """
    fig = Figure(figsize=(width_in, height_in), layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False, sharex=sharex, sharey=sharey)
    for ax in axes.flat:
        style_axes(ax)
    return fig, axes


def style_axes(ax) -> None:
    """Light grid: the look of every report axis (fonts come from :data:`REPORT_RC`)."""
    ax.grid(True, alpha=0.3, linewidth=0.6)


def render(fig, *, fmt: str = "png", dpi: int = DPI) -> bytes:
    """``fig`` encoded as ``fmt`` (png, pdf, svg; the figure is left intact). [-]"""
    buffer = io.BytesIO()
    fig.savefig(buffer, format=fmt, dpi=dpi)
    return buffer.getvalue()


def render_png(fig, dpi: int = DPI) -> bytes:
    """PNG bytes of ``fig`` (the figure is left intact; the caller drops it). [-]"""
    return render(fig, fmt="png", dpi=dpi)


def contour_map(ax, x_mm, y_mm, values, *, label: str, levels=14, log: bool = False, colorbar: bool = True):
    """Filled contour plot of a field over the wall, with a colour bar.

    Parameters
    ----------
    ax : Axes
    x_mm, y_mm : ndarray
        1-D grid along X_w and Y_w. [mm]
    values : ndarray, shape (len(y_mm), len(x_mm))
        Field on the grid (e.g. stiffness [N/mm]); non-finite values are masked.
    label : str
        Colour-bar label with its unit, e.g. ``"stiffness [N/mm]"``.
    levels : int or array_like
        Number of contour levels, or the levels themselves (in log10 units with ``log``): pass the
        same array to maps compared side by side so they share one colour scale. [-]
    log : bool
        Contour log10 of the field (stiffness spans orders of magnitude down the
        height); the colour bar then reads ``log10 <label>``. [-]
    colorbar : bool
        Draw this panel's colour bar (False when one bar serves several panels). [-]

    Returns
    -------
    QuadContourSet
    """
    z = np.asarray(values, dtype=float)
    if log:
        with np.errstate(divide="ignore", invalid="ignore"):
            z = np.log10(np.where(z > 0, z, np.nan))
        label = f"log10 {label}"
    z = np.ma.masked_invalid(z)
    cs = ax.contourf(x_mm, y_mm, z, levels=levels, cmap="viridis", extend="neither")
    if colorbar:
        bar = ax.figure.colorbar(cs, ax=ax, shrink=0.9)
        bar.set_label(label)
    ax.set_xlabel(WALL_X_LABEL)
    ax.set_ylabel(WALL_Y_LABEL)
    ax.set_aspect("equal", adjustable="box")
    return cs


def mark_points(ax, x_mm, y_mm, labels=None, *, label: str = "measured points"):
    """Overlay measured points (white-edged red dots, optional text labels)."""
    handle = ax.plot(x_mm, y_mm, "o", color="tab:red", markeredgecolor="white", markersize=6,
                     label=label, linestyle="none")[0]
    if labels is not None:
        for x, y, text in zip(x_mm, y_mm, labels):
            ax.annotate(str(text), (x, y), textcoords="offset points", xytext=(4, -10), fontsize=7,
                        color="white")
    return handle
