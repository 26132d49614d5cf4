"""Thickness fields over the wall (material removal, pockets, steps).

A :class:`ThicknessField` is the wall thickness t(x, y) [mm] on a regular
grid in the workpiece frame, interpolated bilinearly between grid points and
held constant beyond the outermost ones. The plate model evaluates it at its
quadrature points; the beam averages it over the length at each element.
:func:`stiffness.geometry.thickness_field_from_mesh` builds one from a
watertight mesh by ray casting. :func:`pocketed_thickness` builds one from
rectangular pockets milled into the back face.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from stiffness.maps import Wall
from thinwall_base.errors import InvalidParameterError

__all__ = ["ThicknessField", "uniform_thickness", "Pocket", "pocketed_thickness", "POCKET_STEP_MM"]

#: Width of the linear ramp that stands for a pocket's vertical side in the bilinear field
#: (the plate's composite quadrature resolves steps to ~0.3 mm, so this is a sharp step). [mm]
POCKET_STEP_MM = 1e-3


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
    breaks_x_mm, breaks_y_mm : tuple of float
        Lines x = const / y = const along which the thickness jumps (pocket edges); the plate
        puts mesh lines on them. [mm]
    """

    x_mm: np.ndarray
    y_mm: np.ndarray
    thickness_mm: np.ndarray
    source: str = ""
    breaks_x_mm: tuple = ()
    breaks_y_mm: tuple = ()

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
        for name in ("breaks_x_mm", "breaks_y_mm"):
            b = tuple(float(v) for v in np.asarray(getattr(self, name), dtype=float).reshape(-1))
            if not all(math.isfinite(v) for v in b):
                raise InvalidParameterError(f"ThicknessField.{name} must be finite [mm]")
            object.__setattr__(self, name, b)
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
                "break_lines_x_mm": list(self.breaks_x_mm), "break_lines_y_mm": list(self.breaks_y_mm),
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


@dataclass(frozen=True, slots=True, kw_only=True)
class Pocket:
    """A rectangular pocket milled into the back face of the wall.

    Parameters
    ----------
    x_mm : (float, float)
        Extent along the length (lo, hi), workpiece frame. [mm]
    y_mm : (float, float)
        Extent along the height (lo, hi), workpiece frame. [mm]
    floor_mm : float
        Wall thickness left at the pocket floor. [mm]
    name : str
        Name for messages (e.g. "pockets[0]"). [-]
    """

    x_mm: tuple
    y_mm: tuple
    floor_mm: float
    name: str = "pocket"

    def __post_init__(self):
        for key in ("x_mm", "y_mm"):
            value = getattr(self, key)
            try:
                lo, hi = (float(v) for v in value)
            except (TypeError, ValueError):
                raise InvalidParameterError(f"{self.name}: {key} must be two numbers (lo, hi) [mm], "
                                            f"got {value!r}") from None
            if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
                raise InvalidParameterError(f"{self.name}: {key} must be finite with lo < hi [mm], got {value!r}")
            object.__setattr__(self, key, (lo, hi))
        f = self.floor_mm
        if not (isinstance(f, (int, float)) and math.isfinite(f) and f > 0):
            raise InvalidParameterError(f"{self.name}: floor_mm must be > 0 mm (a floor of 0 is a hole through "
                                        f"the wall), got {f!r}")

    def check_on(self, wall: Wall, thickness_mm: float) -> None:
        """Raise unless the pocket lies on ``wall`` and leaves a floor thinner than ``thickness_mm``."""
        (x0, x1), (y0, y1) = self.x_mm, self.y_mm
        tol = 1e-9
        if x0 < -wall.length_mm - tol or x1 > tol or y0 < -wall.height_mm - tol or y1 > tol:
            raise InvalidParameterError(
                f"{self.name}: x_mm=[{x0:g}, {x1:g}], y_mm=[{y0:g}, {y1:g}] does not lie on the wall ({wall.extent})")
        if self.floor_mm >= thickness_mm:
            raise InvalidParameterError(f"{self.name}: floor_mm={self.floor_mm:g} mm is not thinner than the wall "
                                        f"({thickness_mm:g} mm there): nothing is removed")


def pocketed_thickness(wall: Wall, pockets, *, base: ThicknessField | None = None) -> ThicknessField:
    """Thickness field of a wall with rectangular pockets milled into its back face.

    Inside a pocket the thickness is its ``floor_mm``; where pockets overlap, the thinnest floor
    wins. The field is bilinear on a grid through every pocket edge, with a ramp of
    :data:`POCKET_STEP_MM` for each side wall (a step, for the plate's quadrature).

    Parameters
    ----------
    wall : Wall
        The wall (its ``thickness_mm`` outside the pockets). [-]
    pockets : sequence of Pocket or dict
        The pockets; a dict takes the keys ``x_mm``, ``y_mm``, ``floor_mm``. [-]
    base : ThicknessField or None
        Thickness before the pockets; None = uniform ``wall.thickness_mm``. (A base field
        is sampled at the grid points only.) [mm]

    Returns
    -------
    ThicknessField

    Raises
    ------
    InvalidParameterError
        A pocket off the wall, or a floor >= the wall thickness or <= 0 (the message names
        the pocket).
    """
    items = []
    for n, p in enumerate(pockets):
        if isinstance(p, dict):
            unknown = sorted(set(p) - {"x_mm", "y_mm", "floor_mm"})
            if unknown:
                raise InvalidParameterError(f"pockets[{n}]: unknown key {unknown[0]!r} (keys: x_mm, y_mm, floor_mm)")
            missing = [k for k in ("x_mm", "y_mm", "floor_mm") if k not in p]
            if missing:
                raise InvalidParameterError(f"pockets[{n}]: missing key {missing[0]!r}")
            p = Pocket(name=f"pockets[{n}]", **p)
        elif not isinstance(p, Pocket):
            raise InvalidParameterError(f"pockets[{n}] must be a Pocket or a dict, got {type(p).__name__}")
        items.append(p)
    d = POCKET_STEP_MM
    xs = [-wall.length_mm, 0.0]
    ys = [-wall.height_mm, 0.0]
    for p in items:
        xs += [p.x_mm[0] - d, p.x_mm[0], p.x_mm[1], p.x_mm[1] + d]
        ys += [p.y_mm[0] - d, p.y_mm[0], p.y_mm[1], p.y_mm[1] + d]
    if base is not None:
        xs += list(base.x_mm)
        ys += list(base.y_mm)
    x = _grid_points(xs, -wall.length_mm, 0.0)
    y = _grid_points(ys, -wall.height_mm, 0.0)
    X, Y = np.meshgrid(x, y)
    t = np.full(X.shape, wall.thickness_mm) if base is None else base.at(X, Y)
    for p in items:
        inside = (X >= p.x_mm[0]) & (X <= p.x_mm[1]) & (Y >= p.y_mm[0]) & (Y <= p.y_mm[1])
        p.check_on(wall, float(t[inside].min()) if inside.any() else wall.thickness_mm)
        t = np.where(inside, np.minimum(t, p.floor_mm), t)
    source = "uniform" if base is None else base.source
    return ThicknessField(x_mm=x, y_mm=y, thickness_mm=t,
                          source=f"{source} with {len(items)} pocket(s)" if items else source,
                          breaks_x_mm=tuple(v for p in items for v in p.x_mm) + (base.breaks_x_mm if base else ()),
                          breaks_y_mm=tuple(v for p in items for v in p.y_mm) + (base.breaks_y_mm if base else ()))


def _grid_points(values, lo: float, hi: float) -> np.ndarray:
    """Sorted distinct grid points within [lo, hi] (points closer than 1e-9 mm merged). [mm]"""
    v = np.unique(np.clip(np.asarray(values, dtype=float), lo, hi))
    return v[np.concatenate(([True], np.diff(v) > 1e-9))]
