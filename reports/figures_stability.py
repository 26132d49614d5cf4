"""Stability-lobe figures: limiting axial depth against spindle speed, and over (position, speed)."""

from __future__ import annotations

import numpy as np

from reports.figures import COLORS, new_figure, render_png, style_axes

__all__ = ["lobes_figure", "lobes_png", "lobes_map_figure", "lobes_map_png", "stability_probability_figure",
           "stability_probability_png"]


def lobes_figure(series, *, title: str = "", depth_top_mm: float | None = None, sle=None, log_depth: bool = False,
                 overlays=None):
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

    overlays : dict or None
        Extra items on the lobes: ``curves`` (list of {label, rpm, depth_mm}: e.g. the spindle's power and
        torque limit, dashed), ``bands`` (list of {label, rpm, low_mm, high_mm}: a credible band, shaded)
        and ``points`` (list of {label, rpm, depth_mm, marker}: the operating point, the recommendation,
        cuts made). [rpm], [mm]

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
    for curve in (overlays or {}).get("curves", []):  # a spindle limit crossing the lobes must show where
        finite = np.isfinite(np.asarray(curve["depth_mm"], dtype=float))
        if np.any(finite):
            top = max(top, min(float(np.min(np.asarray(curve["depth_mm"])[finite])), 2.0 * top if top > 0 else np.inf))
    for point in (overlays or {}).get("points", []):
        top = max(top, float(np.max(point["depth_mm"])))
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
    _overlays(ax, overlays or {}, len(series))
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


def _overlays(ax, overlays, used):
    for i, band in enumerate(overlays.get("bands", [])):
        ax.fill_between(band["rpm"], band["low_mm"], band["high_mm"], color=COLORS[(used + i) % len(COLORS)],
                        alpha=0.25, lw=0, label=band["label"])
    for i, curve in enumerate(overlays.get("curves", [])):
        ax.plot(curve["rpm"], curve["depth_mm"], color="0.3", lw=1.0, ls=("--", "-.", ":")[i % 3],
                label=curve["label"])
    for point in overlays.get("points", []):
        ax.plot(np.atleast_1d(point["rpm"]), np.atleast_1d(point["depth_mm"]), ls="none",
                marker=point.get("marker", "o"), ms=7, mfc=point.get("face", "none"), mec="k",
                label=point["label"])


def lobes_png(series, **kwargs) -> bytes:
    """:func:`lobes_figure` as PNG bytes."""
    return render_png(lobes_figure(series, **kwargs))


def lobes_map_figure(x_mm, rpm, depth_limit_mm, kind, *, title: str = "", depth_top_mm: float | None = None):
    """Limiting depth over (position along the wall, spindle speed) as an image; flip cells marked.

    Parameters
    ----------
    x_mm : array_like (P,)
        Cutting-point positions Xw. [mm]
    rpm : array_like (S,)
        Spindle speeds. [rpm]
    depth_limit_mm : array_like (P, S)
        Limiting depth (inf/nan: no limit found, drawn grey). [mm]
    kind : array_like (P, S) of str
        'hopf', 'flip', 'fold' or 'none'; flip cells get a dot. [-]
    title : str
        Axes title. [-]
    depth_top_mm : float or None
        Top of the colour scale (default: the highest finite limit); deeper limits get its colour. [mm]

    Returns
    -------
    matplotlib.figure.Figure
    """
    x = np.asarray(x_mm, dtype=float)
    r = np.asarray(rpm, dtype=float)
    depth = np.asarray(depth_limit_mm, dtype=float)
    kind = np.asarray(kind)
    if depth.shape != (x.size, r.size) or kind.shape != depth.shape:
        raise ValueError(f"depth_limit_mm and kind must have shape ({x.size}, {r.size}), got {depth.shape}")
    finite = np.isfinite(depth)
    fig, axes = new_figure(1, 1, width_in=7.0, height_in=4.2)
    ax = axes[0, 0]
    ax.set_facecolor("0.85")  # no limit found on the depth grid
    top = depth_top_mm if depth_top_mm else (float(depth[finite].max()) if np.any(finite) else 1.0)
    mesh = ax.pcolormesh(r, x, np.ma.masked_invalid(np.where(finite, depth, np.nan)), shading="nearest",
                         cmap="viridis", vmin=0.0, vmax=top)
    over = bool(np.any(depth[finite] > top))
    fig.colorbar(mesh, ax=ax, label="limiting axial depth [mm]", extend="max" if over else "neither")
    flip = (kind == "flip") & finite
    if np.any(flip):
        rr, xx = np.meshgrid(r, x)
        ax.plot(rr[flip], xx[flip], ".", ms=3, color="r", label="flip (period doubling)")
        ax.legend(loc="upper right")
    ax.set_xlabel("spindle speed [rpm]")
    ax.set_ylabel("cutting point Xw [mm]")
    ax.set_title(title or "limiting depth along the wall (grey: above the depth grid)")
    return fig


def lobes_map_png(x_mm, rpm, depth_limit_mm, kind, **kwargs) -> bytes:
    """:func:`lobes_map_figure` as PNG bytes."""
    return render_png(lobes_map_figure(x_mm, rpm, depth_limit_mm, kind, **kwargs))


def stability_probability_figure(rpm, depth_mm, probability, band, prior_band, cuts=None, *, title: str = ""):
    """P(stable) over (speed, depth) with the posterior's 5/50/95 % lobes, the prior's band and the cuts.

    ``probability`` (S, D); ``band`` and ``prior_band`` (3, S) limiting depths at 5, 50, 95 %; ``cuts``
    a ``stability.cuts.Cuts`` (stable: open circles, chatter: crosses). [rpm], [mm], [-]
    """
    r = np.asarray(rpm, dtype=float)
    d = np.asarray(depth_mm, dtype=float)
    fig, axes = new_figure(1, 1, width_in=7.0, height_in=4.8)
    ax = axes[0, 0]
    mesh = ax.pcolormesh(r, d, np.asarray(probability).T, shading="nearest", cmap="RdYlGn", vmin=0.0, vmax=1.0)
    fig.colorbar(mesh, ax=ax, label="P(stable), posterior")
    ax.plot(r, band[1], color="k", lw=1.2, label="posterior median lobe")
    ax.plot(r, band[0], color="k", lw=0.8, ls="--", label="posterior 5-95 %")
    ax.plot(r, band[2], color="k", lw=0.8, ls="--")
    ax.plot(r, prior_band[1], color="0.4", lw=1.0, ls=":", label="prior median lobe")
    if cuts is not None and len(cuts):
        s = np.asarray(cuts.stable)
        if np.any(s):
            ax.plot(cuts.rpm[s], cuts.axial_depth_mm[s], "o", mfc="none", mec="b", ms=7, label="cut: stable")
        if np.any(~s):
            ax.plot(cuts.rpm[~s], cuts.axial_depth_mm[~s], "x", color="m", ms=7, label="cut: chatter")
    ax.set_ylim(0, float(d.max()))
    ax.set_xlim(float(r.min()), float(r.max()))
    ax.set_xlabel("spindle speed [rpm]")
    ax.set_ylabel("axial depth [mm]")
    ax.set_title(title or "probability of stability")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=3, borderaxespad=0.0, fontsize=7)
    return fig


def stability_probability_png(*args, **kwargs) -> bytes:
    """:func:`stability_probability_figure` as PNG bytes."""
    return render_png(stability_probability_figure(*args, **kwargs))
