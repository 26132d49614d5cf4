"""Figures of a simulated pass (``thinwall simulate --png``, the report's virtual-machining section).

One PNG of four panels: the machined surface as an image (x along the pass, height, one colour
scale for the SLE), the SLE along the probing line next to the shortcut models, the cutting and
support forces along the pass, and the spectrum of the wall's motion with the chatter frequency
marked when the cut chatters.
"""

from __future__ import annotations

import numpy as np

from reports.figures import COLORS, new_figure, render_png, style_axes

__all__ = ["simulation_figure", "simulation_png"]


def _envelope(x, y, per_bin: int):
    """Min/max of a long history over bins of ``per_bin`` samples (whole tooth periods: every peak kept)."""
    m = x.size // per_bin * per_bin
    if m == 0:
        return x, y, y
    return (x[:m].reshape(-1, per_bin).mean(axis=1), y[:m].reshape(-1, per_bin).min(axis=1),
            y[:m].reshape(-1, per_bin).max(axis=1))


def simulation_figure(result, *, probe_y_mm: float, shortcuts: dict | None = None, title: str = ""):
    """The four panels of one simulated pass (module docstring).

    ``result`` is a ``simulation.PassResult``; ``shortcuts`` maps a model name to its SLE
    [mm] at ``result.surface_x_mm`` on the line ``probe_y_mm``.
    """
    from simulation.chatter import displacement_spectrum

    fig, axes = new_figure(2, 2, width_in=11.0, height_in=7.6)
    ax = axes[0, 0]
    sle_um = 1e3 * result.surface_sle_mm.T
    finite = sle_um[np.isfinite(sle_um)]
    top = float(np.max(np.abs(finite))) if finite.size else 1.0
    x = result.surface_x_mm
    dx = (x[1] - x[0]) if x.size > 1 else 1.0
    y = result.surface_y_mm
    dy = (y[1] - y[0]) if y.size > 1 else 1.0
    image = ax.imshow(sle_um, origin="lower", aspect="auto", cmap="RdBu_r", vmin=-top, vmax=top,
                      extent=(x[0] - dx / 2, x[-1] + dx / 2, y[0] - dy / 2, y[-1] + dy / 2))
    fig.colorbar(image, ax=ax, label="SLE [um] (> 0 material left)")
    ax.axhline(probe_y_mm, color="k", lw=0.8, ls=":")
    ax.set_xlabel("Xw along the pass [mm]")
    ax.set_ylabel("Yw height [mm]")
    ax.set_title("machined surface (simulated)")

    ax = axes[0, 1]
    xs, line = result.sle_along(probe_y_mm)
    ax.plot(xs, 1e3 * line, color="k", lw=1.6, label="simulation (time domain)")
    for i, (name, values) in enumerate((shortcuts or {}).items()):
        ax.plot(xs, 1e3 * np.asarray(values), color=COLORS[i + 1], lw=1.0, ls="--", label=name)
    ax.set_xlabel("Xw [mm]")
    ax.set_ylabel(f"SLE at Yw = {probe_y_mm:g} mm [um]")
    ax.legend(fontsize=8)
    ax.set_title("probing line: simulation vs shortcut models")
    style_axes(ax)

    ax = axes[1, 0]
    teeth = max(1, result.time_s.size // result.steps_per_tooth)
    per_bin = result.steps_per_tooth * int(np.ceil(teeth / 1500))
    xd, low, high = _envelope(result.x_mm, result.force_y_N, per_bin)
    ax.fill_between(xd, low, high, color=COLORS[0], alpha=0.6, lw=0, label="cutting force Fy on the tool")
    if result.supported:
        xd, low, high = _envelope(result.x_mm, result.support_force_N, per_bin)
        ax.fill_between(xd, low, high, color=COLORS[3], alpha=0.6, lw=0, label="support force")
        for a, b in result.contact_lost_mm:
            ax.axvspan(min(a, b), max(a, b), color="0.5", alpha=0.3, lw=0)
    ax.set_xlabel("Xw (tool position) [mm]")
    ax.set_ylabel("force [N]")
    ax.legend(fontsize=8, loc="upper right")
    ax.set_title("forces, min-max per tooth" + (" (grey: contact lost)" if result.contact_lost_mm else ""))
    style_axes(ax)

    ax = axes[1, 1]
    f, amp = displacement_spectrum(result.wall_at_cut_mm, result.dt_s)
    top_f = max(5.0 / result.tooth_period_s, 1.3 * (result.chatter.frequency_Hz or 0.0))
    keep = f <= top_f
    ax.semilogy(f[keep], np.maximum(amp[keep], 1e-12) * 1e3, color=COLORS[0], lw=0.9)
    for k in range(1, 6):
        ax.axvline(k / result.tooth_period_s, color="0.6", lw=0.6, ls=":")
    if result.chatter.chatter and result.chatter.frequency_Hz:
        ax.axvline(result.chatter.frequency_Hz, color=COLORS[3], lw=1.2,
                   label=f"chatter {result.chatter.frequency_Hz:.0f} Hz")
        ax.legend(fontsize=8)
    ax.set_xlabel("frequency [Hz] (dotted: tooth-passing harmonics)")
    ax.set_ylabel("wall motion at the cut [um]")
    verdict = "CHATTER" if result.chatter.chatter else "stable"
    ax.set_title(f"spectrum (last half): {verdict}" + (" - DIVERGED" if result.diverged else ""))
    style_axes(ax)
    if title:
        fig.suptitle(title)
    return fig


def simulation_png(result, **kwargs) -> bytes:
    """:func:`simulation_figure` as PNG bytes."""
    return render_png(simulation_figure(result, **kwargs))
