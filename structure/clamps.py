"""Clamps (all boundary faces on a plane, or inside a box) and the part's flat faces.

Selection works on the boundary triangles of the mesh, so it is the same for
boxes, CAD and mesh files: a triangle is clamped when its three corners lie
on the plane (within ``tolerance_mm``) or inside the box. A clamp that selects
nothing is an error listing the planes of the part's largest flat faces.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from structure.geometry import Box
from thinwall_base.errors import InvalidParameterError

__all__ = ["Clamp", "FlatFace", "flat_faces", "select_facets", "AXES"]

AXES = ("x", "y", "z")


@dataclass(frozen=True, slots=True, kw_only=True)
class Clamp:
    """All DOF fixed on every boundary face on ``plane = at_mm`` (plane "x" | "y" | "z"), or inside ``box``."""

    plane: str | None = None
    at_mm: float | None = None
    box: Box | None = None
    tolerance_mm: float = 1e-3

    def __post_init__(self):
        if (self.plane is None) == (self.box is None):
            raise InvalidParameterError("a clamp is either plane + at_mm or box_mm (exactly one)")
        if self.plane is not None:
            if self.plane not in AXES:
                raise InvalidParameterError(f"clamp.plane must be one of x, y, z, got {self.plane!r}")
            if not (isinstance(self.at_mm, (int, float)) and math.isfinite(self.at_mm)):
                raise InvalidParameterError(f"clamp.at_mm must be a number [mm], got {self.at_mm!r}")
            object.__setattr__(self, "at_mm", float(self.at_mm))

    def describe(self) -> str:
        if self.plane is not None:
            return f"{self.plane} = {self.at_mm:g} mm"
        return f"box {list(self.box.lo_mm)} .. {list(self.box.hi_mm)} mm"


@dataclass(frozen=True, slots=True)
class FlatFace:
    """A flat face of the part: outward normal axis and sign, position and area. [mm], [mm^2]"""

    plane: str
    at_mm: float
    normal_sign: int
    area_mm2: float

    def describe(self) -> str:
        return f"{self.plane} = {self.at_mm:g} mm (normal {'+' if self.normal_sign > 0 else '-'}{self.plane}, " \
               f"{self.area_mm2:.4g} mm^2)"


def flat_faces(vertices: np.ndarray, triangles: np.ndarray, normals: np.ndarray, *, limit: int = 12) -> list[FlatFace]:
    """Axis-aligned flat faces of a closed surface, largest first (total area per plane and side)."""
    tri = vertices[triangles]
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    faces = []
    for ax, name in enumerate(AXES):
        for sign in (1, -1):
            sel = sign * normals[:, ax] > 1 - 1e-6
            if not np.any(sel):
                continue
            at = np.round(tri[sel, :, ax].mean(axis=1), 3)
            levels, inv = np.unique(at, return_inverse=True)
            sums = np.bincount(inv, weights=area[sel])
            faces += [FlatFace(name, float(lv), sign, float(a)) for lv, a in zip(levels, sums)]
    faces.sort(key=lambda f: -f.area_mm2)
    return faces[:limit]


def select_facets(clamp: Clamp, vertices: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Indices of the boundary triangles the clamp holds (may be empty)."""
    tri = vertices[triangles]                       # (n, 3 corners, 3)
    if clamp.plane is not None:
        ax = AXES.index(clamp.plane)
        on = np.abs(tri[:, :, ax] - clamp.at_mm) <= clamp.tolerance_mm
        return np.flatnonzero(on.all(axis=1))
    lo = np.asarray(clamp.box.lo_mm) - clamp.tolerance_mm
    hi = np.asarray(clamp.box.hi_mm) + clamp.tolerance_mm
    inside = np.all((tri >= lo) & (tri <= hi), axis=2)
    return np.flatnonzero(inside.all(axis=1))


def nothing_selected(clamp: Clamp, faces: list[FlatFace]) -> InvalidParameterError:
    """The error for a clamp that holds no face, listing the largest flat faces."""
    listed = "; ".join(f.describe() for f in faces[:6]) or "none found"
    return InvalidParameterError(f"clamp {clamp.describe()} holds no face of the part; its largest flat faces are: "
                                 f"{listed}")
