"""Stability-lobe figure: limiting axial depth against spindle speed, one curve per case."""

from __future__ import annotations

import numpy as np

from reports.figures import COLORS, new_figure, render_png, style_axes

__all__ = ["lobes_figure", "lobes_png"]


def lobes_figure(series, *, title: str = "", depth_top_mm: float | None = None, sle=None, log_depth: bool = False):
    """Lobe envelopes; flip (period-doubling) speeds marked; optionally the SLE lobes below.

    Parameters
    ----------
    series : list of dict
        Each with ``label``, ``rpm`` [rpm], ``depth_limit_mm`` [mm] (inf/nan: no limit found) and
        ``kind`` ('hopf', 'flip', 'fold', 'none').
    title : str
        Axes title. [-]
    depth_top_mm : float or None
        Top of the depth axis (default: 1.2 x the highest finite limit). [mm]
    sle : dict or None
        ``rpm`` [rpm], ``sle_mm`` [mm] (nan where the cut is unstable), ``depth_mm`` [mm] (drawn as a
        line on the lobes) and ``tolerance_mm`` [mm] or None: a second panel of SLE against speed.
        Several SLE curves: ``series``, a list of dicts with ``label``, ``rpm`` and ``sle_mm``, in place
        of ``rpm``/``sle_mm``.

    log_depth : bool
        Logarithmic depth axis, for curves an order of magnitude apart (a supported and an unsupported
        wall): both stay readable. [-]

    Legends sit outside the axes (right), so they never cover a lobe.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = new_figure(2 if sle is not None else 1, 1, width_in=7.0, height_in=6.4 if sle is not None else 3.8,
                           sharex=sle is not None)
    ax = axes[0, 0]
    top, bottom = 0.0, np.inf
    for i, s in enumerate(series):
        rpm = np.asarray(s["rpm"], dtype=float)
        depth = np.asarray(s["depth_limit_mm"], dtype=float)
        kind = np.asarray(s["kind"])
        finite = np.isfinite(depth)
        color = COLORS[i % len(COLORS)]
        ax.plot(rpm, np.where(finite, depth, np.nan), color=color, lw=1.2, label=s["label"])
        if not log_depth:
            ax.fill_between(rpm, 0, np.where(finite, depth, np.nan), color=color, alpha=0.08)
        flip = kind == "flip"
        if np.any(flip & finite):
            ax.plot(rpm[flip & finite], depth[flip & finite], ".", ms=3, color=color,
                    label=f"{s['label']}: flip (period doubling)")
        if np.any(finite):
            top = max(top, float(depth[finite].max()))
            bottom = min(bottom, float(depth[finite].min()))
    if log_depth and np.isfinite(bottom) and bottom > 0:
        ax.set_yscale("log")
        ax.set_ylim(bottom / 1.5, depth_top_mm if depth_top_mm else 1.5 * top)
    else:
        ax.set_ylim(0, depth_top_mm if depth_top_mm else (1.2 * top if top > 0 else 1.0))
    ax.set_xlabel("spindle speed [rpm]")
    ax.set_ylabel("limiting axial depth [mm]")
    ax.set_title(title or "stability lobes (stable below the curve)")
    if sle is not None:
        ax.axhline(sle["depth_mm"], color="k", lw=0.8, ls="--", label=f"SLE depth {sle['depth_mm']:g} mm")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    style_axes(ax)
    if sle is not None:
        low = axes[1, 0]
        curves = sle.get("series") or [{"label": "SLE, stable speeds (frequency model)", "rpm": sle["rpm"],
                                        "sle_mm": sle["sle_mm"]}]
        for i, curve in enumerate(curves):
            low.plot(curve["rpm"], curve["sle_mm"], color="k" if len(curves) == 1 else COLORS[i % len(COLORS)],
                     lw=1.0, ls=("-", "--", ":")[i % 3], label=curve["label"])
        if sle.get("tolerance_mm"):
            for level in (-sle["tolerance_mm"], sle["tolerance_mm"]):
                low.axhline(level, color=COLORS[3], lw=0.8, ls=":")
        low.set_xlabel("spindle speed [rpm]")
        low.set_ylabel("SLE [mm] (> 0 undercut)")
        low.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
        style_axes(low)
        ax.set_xlabel("")
    return fig


def lobes_png(series, **kwargs) -> bytes:
    """:func:`lobes_figure` as PNG bytes."""
    return render_png(lobes_figure(series, **kwargs))
