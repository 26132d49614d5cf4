"""Figures of the report on a user's part (``thinwall report --part``) that the CLI does not draw.

The map and the FRF fit come from :mod:`reports.figures_part`; this module adds the SLE
against the part's own measurements and the controller comparison.
"""

from __future__ import annotations

import numpy as np

from reports.figures import new_figure, style_axes

__all__ = ["measured_vs_predicted_figure", "controller_bars_figure"]


def measured_vs_predicted_figure(measured, predictions, *, title: str):
    """Measured SLE per support force (markers) against one model's prediction with its 95 % band.

    Parameters
    ----------
    measured : pandas.DataFrame
        x_mm, support_force_N, sle_mm (repeat rows allowed). [mm, N]
    predictions : mapping support_force_N -> (x_mm, sle_mm, low_mm, high_mm)
        The model's prediction at each measured support force (NaN band where none). [mm]
    title : str
        Figure title (the part and the model). [-]
    """
    fig, axes = new_figure(width_in=7.5, height_in=3.8)
    ax = axes[0, 0]
    forces = sorted(predictions)
    colours = [f"C{i % 10}" for i in range(len(forces))]
    for force, colour in zip(forces, colours):
        x, sle, low, high = (np.asarray(v, dtype=float) for v in predictions[force])
        order = np.argsort(x)
        ax.plot(x[order], 1e3 * sle[order], "-", color=colour, linewidth=1.4, label=f"model, {force:g} N")
        if np.all(np.isfinite(low)) and np.all(np.isfinite(high)):
            ax.fill_between(x[order], 1e3 * low[order], 1e3 * high[order], color=colour, alpha=0.15, linewidth=0)
        rows = measured[measured.support_force_N == force]
        ax.plot(rows.x_mm, 1e3 * rows.sle_mm, "o", color=colour, markersize=4, markerfacecolor="none",
                label=f"measured, {force:g} N")
    ax.axhline(0.0, color="0.5", linewidth=0.6)
    ax.set_xlabel("Xw [mm]")
    ax.set_ylabel("SLE [µm] (> 0 undercut)")
    ax.set_title(title, fontsize=9)
    style_axes(ax)
    ax.legend(fontsize=7, ncol=2, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    return fig


def controller_bars_figure(records, *, title: str):
    """Mean SLE (bars, log scale) of each controller on each path, the unsupported pass beside it.

    Parameters
    ----------
    records : list of dict
        ``thinwall control sweep --part`` records (controller, path, mean_sle_mm,
        unsupported_mean_sle_mm, contact_lost). [mm]
    title : str
        Figure title. [-]
    """
    fig, axes = new_figure(width_in=7.5, height_in=3.4)
    ax = axes[0, 0]
    paths = list(dict.fromkeys(r["path"] for r in records))
    controllers = list(dict.fromkeys(r["controller"] for r in records))
    width = 0.8 / max(len(controllers), 1)
    for j, controller in enumerate(controllers):
        values = []
        for path in paths:
            match = [r for r in records if r["path"] == path and r["controller"] == controller]
            values.append(abs(match[0]["mean_sle_mm"]) * 1e3 if match else np.nan)
        positions = np.arange(len(paths)) + (j - (len(controllers) - 1) / 2) * width
        bars = ax.bar(positions, np.maximum(values, 1e-4), width=width, color=f"C{j % 10}", label=controller)
        for bar, path in zip(bars, paths):
            match = [r for r in records if r["path"] == path and r["controller"] == controller]
            if match and match[0]["contact_lost"]:
                bar.set_hatch("//")
    ax.set_yscale("log")
    ax.set_xticks(np.arange(len(paths)), paths)
    ax.set_ylabel("|mean SLE| [µm] (log)")
    ax.set_title(title + " (hatched: contact lost)", fontsize=9)
    style_axes(ax)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    return fig
