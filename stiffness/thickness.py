"""Thickness fields over the wall (material removal, pockets, steps).

A :class:`ThicknessField` is the wall thickness t(x, y) [mm] on a regular
grid in the workpiece frame, interpolated bilinearly between grid points and
held constant beyond the outermost ones. The plate model evaluates it at its
quadrature points; the beam averages it over the length at each element.
:func:`stiffness.geometry.thickness_field_from_mesh` builds one from a
watertight mesh by ray casting.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from stiffness.maps import Wall
from thinwall_base.errors import InvalidParameterError

__all__ = ["ThicknessField", "uniform_thickness"]


@dataclass(frozen=True, slots=True, kw_only=True)
class ThicknessField:
    """Wall thickness on a regular grid.

    Parameters
    ----------
    x_mm : array_like, shape (nx,)
        Strictly increasing grid positions along the length, workpiece frame. [mm]
    y_mm : array_like, shape (ny,)
        Strictly increasing grid positions along the height, workpiece frame. [mm]
    thickness_mm : array_like, shape (ny, nx)
        Thickness at the grid points; must be finite and > 0 (a zero is a hole through the
        wall, which a plate model cannot represent). [mm]
    source : str
        Where the field came from (file name, "uniform"), for reports. [-]
    """

    x_mm: np.ndarray
    y_mm: np.ndarray
    thickness_mm: np.ndarray
    source: str = ""

    def __post_init__(self):
        x = np.array(self.x_mm, dtype=float).reshape(-1)
        y = np.array(self.y_mm, dtype=float).reshape(-1)
        t = np.array(self.thickness_mm, dtype=float)
        if x.size < 1 or y.size < 1:
            raise InvalidParameterError("ThicknessField needs at least one grid point in x and y")
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y)) and np.all(np.diff(x) > 0)
                and np.all(np.diff(y) > 0)):
            raise InvalidParameterError("ThicknessField.x_mm and y_mm must be finite and strictly increasing [mm]")
        if t.shape != (y.size, x.size):
            raise InvalidParameterError(
                f"ThicknessField.thickness_mm must have shape (ny, nx) = ({y.size}, {x.size}), got {t.shape}")
        bad = ~(np.isfinite(t) & (t > 0))
        if np.any(bad):
            j, i = np.argwhere(bad)[0]
            raise InvalidParameterError(
                f"ThicknessField has a hole or invalid thickness {t[j, i]!r} mm at (x={x[i]:g}, y={y[j]:g}) mm; "
                f"thickness must be > 0 everywhere on the wall")
        for name, arr in (("x_mm", x), ("y_mm", y), ("thickness_mm", t)):
            arr.flags.writeable = False
            object.__setattr__(self, name, arr)

    def at(self, x_mm, y_mm) -> np.ndarray:
        """Thickness at points (bilinear inside the grid, constant beyond it). [mm]"""
        x, y = np.broadcast_arrays(np.asarray(x_mm, dtype=float), np.asarray(y_mm, dtype=float))
        tx = _interp_weights(self.x_mm, x)
        ty = _interp_weights(self.y_mm, y)
        (i0, i1, wx), (j0, j1, wy) = tx, ty
        t = self.thickness_mm
        return ((1 - wy) * ((1 - wx) * t[j0, i0] + wx * t[j0, i1])
                + wy * ((1 - wx) * t[j1, i0] + wx * t[j1, i1]))

    @property
    def min_mm(self) -> float:
        return float(self.thickness_mm.min())

    @property
    def max_mm(self) -> float:
        return float(self.thickness_mm.max())

    def is_uniform(self) -> bool:
        return self.min_mm == self.max_mm

    def beam_thickness_mm(self, n_elements: int, wall: Wall = Wall(), samples_per_element: int = 8) -> np.ndarray:
        """Per-element thickness for the beam: the bending-equivalent mean over the length.

        The beam's EI is b·t^3/12, so the equivalent thickness of a strip is the cube root of
        the mean of t^3 over x (and over the element's height). [mm]
        """
        s = (np.arange(n_elements * samples_per_element) + 0.5) / samples_per_element
        y = -wall.height_mm + s * wall.height_mm / n_elements
        x = np.linspace(-wall.length_mm, 0.0, 201)
        t3 = self.at(x[None, :], y[:, None]) ** 3
        return np.cbrt(t3.mean(axis=1).reshape(n_elements, samples_per_element).mean(axis=1))

    def describe(self) -> dict:
        return {"source": self.source, "nx": int(self.x_mm.size), "ny": int(self.y_mm.size),
                "thickness_mm_min": self.min_mm, "thickness_mm_max": self.max_mm}


def _interp_weights(grid: np.ndarray, q: np.ndarray):
    """Lower/upper grid indices and linear weight for queries q (clamped to the grid)."""
    if grid.size == 1:
        zero = np.zeros(q.shape, dtype=int)
        return zero, zero, np.zeros(q.shape)
    qc = np.clip(q, grid[0], grid[-1])
    i1 = np.clip(np.searchsorted(grid, qc, side="right"), 1, grid.size - 1)
    i0 = i1 - 1
    w = (qc - grid[i0]) / (grid[i1] - grid[i0])
    return i0, i1, w


def uniform_thickness(wall: Wall = Wall(), thickness_mm: float | None = None) -> ThicknessField:
    """A constant thickness field over the wall (default: the wall's thickness). [mm]"""
    t = wall.thickness_mm if thickness_mm is None else float(thickness_mm)
    return ThicknessField(x_mm=[-wall.length_mm, 0.0], y_mm=[-wall.height_mm, 0.0],
                          thickness_mm=np.full((2, 2), t), source="uniform")
