"""Stability-lobe figure: limiting axial depth against spindle speed, one curve per case."""

from __future__ import annotations

import numpy as np

from reports.figures import COLORS, new_figure, render_png, style_axes

__all__ = ["lobes_figure", "lobes_png"]


def lobes_figure(series, *, title: str = "", depth_top_mm: float | None = None):
    """Lobe envelopes; flip (period-doubling) speeds marked.

    Parameters
    ----------
    series : list of dict
        Each with ``label``, ``rpm`` [rpm], ``depth_limit_mm`` [mm] (inf/nan: no limit found) and
        ``kind`` ('hopf', 'flip', 'fold', 'none').
    title : str
        Axes title. [-]
    depth_top_mm : float or None
        Top of the depth axis (default: 1.2 x the highest finite limit). [mm]

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = new_figure(width_in=7.0, height_in=3.8)
    ax = axes[0, 0]
    top = 0.0
    for i, s in enumerate(series):
        rpm = np.asarray(s["rpm"], dtype=float)
        depth = np.asarray(s["depth_limit_mm"], dtype=float)
        kind = np.asarray(s["kind"])
        finite = np.isfinite(depth)
        color = COLORS[i % len(COLORS)]
        ax.plot(rpm, np.where(finite, depth, np.nan), color=color, lw=1.2, label=s["label"])
        ax.fill_between(rpm, 0, np.where(finite, depth, np.nan), color=color, alpha=0.08)
        flip = kind == "flip"
        if np.any(flip & finite):
            ax.plot(rpm[flip & finite], depth[flip & finite], ".", ms=3, color=color,
                    label=f"{s['label']}: flip (period doubling)")
        if np.any(finite):
            top = max(top, float(depth[finite].max()))
    ax.set_ylim(0, depth_top_mm if depth_top_mm else (1.2 * top if top > 0 else 1.0))
    ax.set_xlabel("spindle speed [rpm]")
    ax.set_ylabel("limiting axial depth [mm]")
    ax.set_title(title or "stability lobes (stable below the curve)")
    ax.legend(loc="upper left")
    style_axes(ax)
    return fig


def lobes_png(series, **kwargs) -> bytes:
    """:func:`lobes_figure` as PNG bytes."""
    return render_png(lobes_figure(series, **kwargs))
