"""Tool paths over the wall face (thesis §4.3.4.2, Fig 4.22).

A :class:`ToolPath` is a polyline sampled at a fixed spacing, in the
workpiece frame [mm], with its arc length, so that a model moving at the feed
speed knows where the tool is at every instant.

The rectangle of §4.3.4.2 is printed with the corners (-160, 0), (-160, -5),
(-90, 0) and (-90, 0): the corner (-90, 0) appears twice and (-90, -5) is
missing. We use the rectangle those corners evidently describe,
(-160, 0) -> (-160, -5) -> (-90, -5) -> (-90, 0) -> (-160, 0), 70 x 5 mm
below the top edge, traversed once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from calibration_data.geometry import PROBING_LINE_Y_MM
from thinwall_base.errors import InvalidParameterError, UnknownModelError

__all__ = ["ToolPath", "polyline_path", "straight_path", "rectangle_path", "circle_path",
           "path_by_name", "available_paths", "RECTANGLE_CORNERS_MM", "CIRCLE_CENTER_MM",
           "CIRCLE_RADIUS_MM"]

#: Corners of the §4.3.4.2 rectangle as we read them (see module docstring). [mm]
RECTANGLE_CORNERS_MM = ((-160.0, 0.0), (-160.0, -5.0), (-90.0, -5.0), (-90.0, 0.0), (-160.0, 0.0))
#: Centre and radius of the §4.3.4.2 circle. [mm]
CIRCLE_CENTER_MM = (-125.0, -50.0)
CIRCLE_RADIUS_MM = 25.0


@dataclass(frozen=True, slots=True)
class ToolPath:
    """Sampled tool path: points (x_mm, y_mm) and arc length s_mm from the start. [mm]"""

    name: str
    x_mm: np.ndarray
    y_mm: np.ndarray
    s_mm: np.ndarray

    def __post_init__(self):
        for arr in (self.x_mm, self.y_mm, self.s_mm):
            arr.flags.writeable = False

    @property
    def length_mm(self) -> float:
        return float(self.s_mm[-1])

    def __len__(self) -> int:
        return int(self.x_mm.size)


def polyline_path(name: str, vertices_mm, spacing_mm: float = 0.1) -> ToolPath:
    """Sample a polyline through ``vertices_mm`` every ``spacing_mm`` (vertices kept)."""
    if not (math.isfinite(spacing_mm) and spacing_mm > 0):
        raise InvalidParameterError(f"path spacing must be > 0 mm, got {spacing_mm!r}")
    v = np.asarray(vertices_mm, dtype=float)
    if v.ndim != 2 or v.shape[1] != 2 or len(v) < 2:
        raise InvalidParameterError("a path needs at least two (x, y) vertices [mm]")
    seg = np.hypot(*np.diff(v, axis=0).T)
    if np.any(seg <= 0):
        raise InvalidParameterError("a path has two consecutive identical vertices")
    knots = np.concatenate(([0.0], np.cumsum(seg)))
    n = max(2, int(math.ceil(knots[-1] / spacing_mm)) + 1)
    s = np.union1d(np.linspace(0.0, knots[-1], n), knots)
    return ToolPath(name, np.interp(s, knots, v[:, 0]), np.interp(s, knots, v[:, 1]), s)


def straight_path(spacing_mm: float = 0.1, *, y_mm: float = PROBING_LINE_Y_MM,
                  x_start_mm: float = -250.0, x_end_mm: float = 0.0) -> ToolPath:
    """The straight pass along the length at height ``y_mm`` (X-250 to X0, §4.2.1)."""
    return polyline_path("straight", [(x_start_mm, y_mm), (x_end_mm, y_mm)], spacing_mm)


def rectangle_path(spacing_mm: float = 0.1) -> ToolPath:
    """The §4.3.4.2 rectangle (corner list corrected, see the module docstring)."""
    return polyline_path("rectangle", RECTANGLE_CORNERS_MM, spacing_mm)


def circle_path(spacing_mm: float = 0.1) -> ToolPath:
    """The §4.3.4.2 circle: centre (-125, -50) mm, radius 25 mm, one turn."""
    n = max(8, int(math.ceil(2 * math.pi * CIRCLE_RADIUS_MM / spacing_mm)))
    t = np.linspace(0.0, 2 * math.pi, n + 1)
    cx, cy = CIRCLE_CENTER_MM
    return ToolPath("circle", cx + CIRCLE_RADIUS_MM * np.cos(t), cy + CIRCLE_RADIUS_MM * np.sin(t),
                    CIRCLE_RADIUS_MM * t)


_PATHS = {"straight": straight_path, "rectangle": rectangle_path, "circle": circle_path}


def available_paths() -> list[str]:
    return sorted(_PATHS)


def path_by_name(name: str, spacing_mm: float = 0.1) -> ToolPath:
    """One of the named paths; an unknown name lists the known ones."""
    try:
        factory = _PATHS[name]
    except KeyError:
        raise UnknownModelError(f"unknown path {name!r}; known paths: {', '.join(available_paths())}") from None
    return factory(spacing_mm)
