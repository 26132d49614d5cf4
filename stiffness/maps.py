"""Static-stiffness maps k(x, y) of the wall, in the workpiece frame.

Workpiece frame (thesis, DESIGN.md): Xw along the 250 mm length, from 0 to
-250 mm; Yw down the 101.6 mm height, 0 at the free top edge and -101.6 mm
at the clamped bottom; Zw through the thickness. Stiffness is the static
force per unit deflection normal to the wall (Zw) at the point where the
force acts. [N/mm]

Every model (beam, plate, measured, separable, calibrated) returns a
:class:`StiffnessMap`; downstream code (SLE models, controllers) only uses
``stiffness_N_per_mm`` and ``sample_path``.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from thinwall_base.errors import InvalidParameterError, OutOfDomainError

__all__ = ["Wall", "StiffnessMap", "ScaledStiffnessMap"]

#: Points this close outside the wall (rounding in a path or a file) are accepted. [mm]
EDGE_TOLERANCE_MM = 1e-6


@dataclass(frozen=True, slots=True, kw_only=True)
class Wall:
    """The thin wall: a rectangular plate clamped along its bottom edge.

    Defaults are the thesis's T-profile wall (§3.2.2.3, Table 3.1): 250 mm long,
    101.6 mm high, 9.5 mm thick, Al 6082-T6.

    Parameters
    ----------
    length_mm, height_mm, thickness_mm : float
        Wall length (along Xw), height (along Yw) and thickness (Zw). [mm]
    youngs_modulus_MPa : float
        Young's modulus E. [MPa]
    poisson_ratio : float
        Poisson's ratio nu. [-]
    density_t_per_mm3 : float
        Density in the mm-N-s system (2.70 g/cm^3 = 2.70e-9 t/mm^3). [t/mm^3]
    """

    length_mm: float = 250.0
    height_mm: float = 101.6
    thickness_mm: float = 9.5
    youngs_modulus_MPa: float = 70_000.0
    poisson_ratio: float = 0.33
    density_t_per_mm3: float = 2.70e-9

    def __post_init__(self):
        for name, unit in (("length_mm", "mm"), ("height_mm", "mm"), ("thickness_mm", "mm"),
                           ("youngs_modulus_MPa", "MPa"), ("density_t_per_mm3", "t/mm^3")):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise InvalidParameterError(f"Wall.{name} must be > 0 {unit}, got {value!r}")
        if not -1.0 < self.poisson_ratio < 0.5:
            raise InvalidParameterError(f"Wall.poisson_ratio must lie in (-1, 0.5), got {self.poisson_ratio!r}")

    def check_points(self, x_mm, y_mm):
        """Broadcast and validate query points; raise if any lies outside the wall."""
        x, y = np.broadcast_arrays(np.asarray(x_mm, dtype=float), np.asarray(y_mm, dtype=float))
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
            raise OutOfDomainError("stiffness query points must be finite numbers [mm]")
        tol = EDGE_TOLERANCE_MM
        bad = (x > tol) | (x < -self.length_mm - tol) | (y > tol) | (y < -self.height_mm - tol)
        if np.any(bad):
            i = int(np.flatnonzero(bad.reshape(-1))[0])
            raise OutOfDomainError(
                f"point (x={x.reshape(-1)[i]:g}, y={y.reshape(-1)[i]:g}) mm lies outside the wall "
                f"(x in [-{self.length_mm:g}, 0] mm, y in [-{self.height_mm:g}, 0] mm, workpiece frame)")
        return (np.clip(x, -self.length_mm, 0.0), np.clip(y, -self.height_mm, 0.0))


class StiffnessMap(ABC):
    """Static stiffness normal to the wall at any point of it. [N/mm]

    Subclasses implement :meth:`_evaluate` on validated, broadcast arrays.
    """

    #: Short model name ("beam", "plate", "measured", "separable", "calibrated", ...).
    name: str = "map"

    def __init__(self, wall: Wall):
        self.wall = wall

    @abstractmethod
    def _evaluate(self, x_mm: np.ndarray, y_mm: np.ndarray) -> np.ndarray:
        """Stiffness at validated points (same shape as the inputs). [N/mm]"""

    def stiffness_N_per_mm(self, x_mm, y_mm) -> np.ndarray:
        """Stiffness at points (x, y) of the wall, workpiece frame [mm] -> [N/mm]."""
        x, y = self.wall.check_points(x_mm, y_mm)
        k = np.asarray(self._evaluate(x, y), dtype=float)
        return np.broadcast_to(k, x.shape).copy()

    def sample_path(self, path) -> np.ndarray:
        """Stiffness at every point of a :class:`stiffness.paths.ToolPath`. [N/mm]"""
        return self.stiffness_N_per_mm(path.x_mm, path.y_mm)

    def scaled(self, factor: float) -> "StiffnessMap":
        """This map multiplied by ``factor`` (the thesis's stiffness multiples, Eq 4.4)."""
        return ScaledStiffnessMap(self, factor)

    def describe(self) -> dict:
        """Model name and parameters, for reports and --json output."""
        return {"model": self.name}


class ScaledStiffnessMap(StiffnessMap):
    """A stiffness map times a constant factor. [N/mm]"""

    def __init__(self, base: StiffnessMap, factor: float):
        if not (math.isfinite(factor) and factor > 0):
            raise InvalidParameterError(f"stiffness multiple must be > 0, got {factor!r}")
        super().__init__(base.wall)
        self.base = base
        self.factor = float(factor)
        self.name = f"{base.name}x{factor:g}"

    def _evaluate(self, x_mm, y_mm):
        return self.factor * self.base._evaluate(x_mm, y_mm)

    def describe(self) -> dict:
        return {**self.base.describe(), "multiple": self.factor}
