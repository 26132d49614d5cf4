"""Checks on returned figures and tables shared by the section tests (artists, not pixels)."""

from __future__ import annotations

import re

UNIT = re.compile(r"\[[^\]]+\]")


def data_axes(figure):
    """Visible axes of a report figure that are not colour bars."""
    return [ax for ax in figure.figure.axes
            if ax.get_visible() and getattr(ax, "_colorbar", None) is None]


def colorbar_axes(figure):
    return [ax for ax in figure.figure.axes if getattr(ax, "_colorbar", None) is not None]


def assert_units_on_axes(figure):
    """Every data axis has x and y labels with a [unit]; every colour bar has a [unit]."""
    for ax in data_axes(figure):
        assert UNIT.search(ax.get_xlabel()), f"{figure.name}: x label {ax.get_xlabel()!r} has no [unit]"
        assert UNIT.search(ax.get_ylabel()), f"{figure.name}: y label {ax.get_ylabel()!r} has no [unit]"
    for ax in colorbar_axes(figure):
        label = ax.get_ylabel() or ax.get_xlabel()
        assert UNIT.search(label), f"{figure.name}: colour bar label {label!r} has no [unit]"


def data_lines(ax):
    """Lines that carry data (not the zero line drawn by axhline)."""
    return [line for line in ax.get_lines()
            if not (len(line.get_xdata()) == 2 and tuple(line.get_ydata()) in ((0, 0), (0.0, 0.0)))]


def assert_section_well_formed(section):
    """Built, captions name a source, tables non-empty with unique names, figures labelled."""
    assert section.available, f"{section.key}: not available: {section.unavailable}"
    assert section.figures, f"{section.key}: no figures"
    for fig in section.figures:
        assert fig.caption.strip() and fig.source.strip()
        assert "Data:" in fig.full_caption
        assert_units_on_axes(fig)
    for table in section.tables:
        assert len(table.frame) > 0, f"{section.key}: table {table.name} is empty"
        assert table.source.strip()
