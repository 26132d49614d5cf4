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

__all__ = ["Wall", "StiffnessMap", "ScaledStiffnessMap", "looks_like_metres", "CLAMP_EDGES", "FE_DAMPING_MODELS",
           "TRUST_BAND_THICKNESSES"]

#: Points this close outside the wall (rounding in a path or a file) are accepted. [mm]
EDGE_TOLERANCE_MM = 1e-6
#: Edges that can be clamped, and where they lie: "bottom" Yw = -height, "left" Xw = -length, "right" Xw = 0.
CLAMP_EDGES = ("bottom", "left", "right")
#: Damping models of the FE FRFs (stiffness.modal.point_frf). [-]
FE_DAMPING_MODELS = ("rayleigh", "modal")
#: Near-clamp band of a Kirchhoff plate: closer than this many thicknesses to a clamped edge the
#: plate overstates the stiffness (no transverse shear, no clamp-root flexibility; tests/stiffness/
#: test_solid.py measures it against a 3-D solid model). [-]
TRUST_BAND_THICKNESSES = 5.0
#: Query points are suspected to be in metres when every one lies within 1/1000 of the wall's extent
#: from the top-right corner (and the wall itself is at least this long, i.e. given in mm). [mm]
_METRE_CHECK_MIN_LENGTH_MM = 10.0


@dataclass(frozen=True, slots=True, kw_only=True)
class Wall:
    """The thin wall: a rectangular plate clamped along one or more of its edges.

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
    clamped : tuple of str
        Clamped edges, any of :data:`CLAMP_EDGES` ("bottom" Yw = -height, "left" Xw = -length,
        "right" Xw = 0); the other edges are free. At least one. [-]
    damping_ratio : float
        Modal damping ratio of the material, used by the FE FRFs when ``fe_damping`` is
        "modal". [-]
    fe_damping : {"rayleigh", "modal"}
        Damping model of the FE FRFs: "rayleigh" (the thesis's beam coefficients alpha = 1 1/s,
        beta = 2e-5 s, which give plate modes 5-20 %; the default, kept so that the thesis
        wall's outputs do not change) or "modal" (``damping_ratio`` for every mode, what a
        part file should use for a new wall). [-]
    """

    length_mm: float = 250.0
    height_mm: float = 101.6
    thickness_mm: float = 9.5
    youngs_modulus_MPa: float = 70_000.0
    poisson_ratio: float = 0.33
    density_t_per_mm3: float = 2.70e-9
    clamped: tuple[str, ...] = ("bottom",)
    damping_ratio: float = 0.02
    fe_damping: str = "rayleigh"

    def __post_init__(self):
        for name, unit in (("length_mm", "mm"), ("height_mm", "mm"), ("thickness_mm", "mm"),
                           ("youngs_modulus_MPa", "MPa"), ("density_t_per_mm3", "t/mm^3")):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise InvalidParameterError(f"Wall.{name} must be > 0 {unit}, got {value!r}")
        if not -1.0 < self.poisson_ratio < 0.5:
            raise InvalidParameterError(f"Wall.poisson_ratio must lie in (-1, 0.5), got {self.poisson_ratio!r}")
        clamped = (self.clamped,) if isinstance(self.clamped, str) else self.clamped
        try:
            clamped = tuple(clamped)
        except TypeError:
            raise InvalidParameterError(f"Wall.clamped must be a list of edge names from "
                                        f"{', '.join(CLAMP_EDGES)}, got {self.clamped!r}") from None
        unknown = [c for c in clamped if c not in CLAMP_EDGES]
        if unknown:
            raise InvalidParameterError(f"Wall.clamped: unknown edge {unknown[0]!r}; edges are "
                                        f"{', '.join(CLAMP_EDGES)}")
        if not clamped:
            raise InvalidParameterError("Wall.clamped is empty: a wall held on no edge is a free body "
                                        "(rigid-body motion, singular stiffness); clamp at least one edge")
        # canonical order, no duplicates: equal clamp sets give equal (and equally hashed) walls
        object.__setattr__(self, "clamped", tuple(c for c in CLAMP_EDGES if c in clamped))
        z = self.damping_ratio
        if not (isinstance(z, (int, float)) and math.isfinite(z) and 0 <= z < 1):
            raise InvalidParameterError(f"Wall.damping_ratio must lie in [0, 1), got {z!r}")
        if self.fe_damping not in FE_DAMPING_MODELS:
            raise InvalidParameterError(f"Wall.fe_damping must be one of {', '.join(FE_DAMPING_MODELS)}, "
                                        f"got {self.fe_damping!r}")

    @property
    def extent(self) -> str:
        """The wall's extent in the workpiece frame, for messages. [-]"""
        return f"x in [-{self.length_mm:g}, 0] mm, y in [-{self.height_mm:g}, 0] mm, workpiece frame"

    def clamp_distance_mm(self, x_mm, y_mm) -> np.ndarray:
        """Distance of points to the nearest clamped edge. [mm]"""
        x, y = np.broadcast_arrays(np.asarray(x_mm, dtype=float), np.asarray(y_mm, dtype=float))
        d = np.full(x.shape, np.inf)
        edges = {"bottom": y + self.height_mm, "left": x + self.length_mm, "right": -x}
        for name in self.clamped:
            d = np.minimum(d, np.abs(edges[name]))
        return d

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
                f"({self.extent})")
        self._refuse_metres(x, y)
        return (np.clip(x, -self.length_mm, 0.0), np.clip(y, -self.height_mm, 0.0))


    def _refuse_metres(self, x: np.ndarray, y: np.ndarray) -> None:
        """Refuse query points that look like metres: all within 1/1000 of the wall from its corner."""
        if looks_like_metres(self, x, y):
            raise OutOfDomainError(
                f"point(s) (x={x.reshape(-1)[0]:g}, y={y.reshape(-1)[0]:g}) look like metres: every point lies "
                f"within 1/1000 of the wall from its top-right corner; give them in mm ({self.extent})")


def looks_like_metres(wall: Wall, x_mm, y_mm) -> bool:
    """True when every point lies within 1/1000 of the wall's extent from its top-right corner
    (and not all at the corner itself) on a wall given in mm: points typed in metres. [-]"""
    x, y = np.asarray(x_mm, dtype=float), np.asarray(y_mm, dtype=float)
    if x.size == 0 or wall.length_mm < _METRE_CHECK_MIN_LENGTH_MM or not (np.any(x) or np.any(y)):
        return False
    return bool(np.max(-x) <= wall.length_mm / 1000.0 and np.max(-y) <= wall.height_mm / 1000.0)


class StiffnessMap(ABC):
    """Static stiffness normal to the wall at any point of it. [N/mm]

    Subclasses implement :meth:`_evaluate` on validated, broadcast arrays.
    """

    #: Short model name ("beam", "plate", "measured", "separable", "calibrated", ...).
    name: str = "map"
    #: Whether the map is a thin-plate/beam model that overstates the stiffness near a clamp
    #: (maps of measured data set False). [-]
    near_clamp_band: bool = True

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

    def warnings_for(self, x_mm, y_mm, band_thicknesses: float = TRUST_BAND_THICKNESSES) -> list[str]:
        """Warnings about query points where this map is not trustworthy (for the CLI to print).

        A Kirchhoff plate (and the Euler-Bernoulli beam) has no transverse shear and a rigid
        clamp root, so closer than ``band_thicknesses`` wall thicknesses to a clamped edge it
        overstates the stiffness (the thesis wall against :mod:`stiffness.solid`: +180 % at 6 mm
        = 0.6 t from the clamp, +31 % at 1.7 t, +7.7 % at 3.6 t, +3.9 % at 5 t, +1.9 % at 10 t; the
        issue quotes +10 % at 3.6 t from another solid model).

        Parameters
        ----------
        x_mm, y_mm : array_like
            Query points, workpiece frame. [mm]
        band_thicknesses : float
            Width of the band in wall thicknesses. [-]

        Returns
        -------
        list of str
            One line per kind of problem (empty when every point is fine). [-]
        """
        x, y = self.wall.check_points(x_mm, y_mm)
        if not self.near_clamp_band:
            return []
        band = band_thicknesses * self.wall.thickness_mm
        d = self.wall.clamp_distance_mm(x, y).reshape(-1)
        near = np.flatnonzero(d < band)
        if near.size == 0:
            return []
        i = int(near[0])
        return [f"{near.size} of {d.size} point(s) lie closer than {band_thicknesses:g} thicknesses ({band:g} mm) to a "
                f"clamped edge ({', '.join(self.wall.clamped)}), e.g. (x={x.reshape(-1)[i]:g}, y={y.reshape(-1)[i]:g}) "
                f"mm at {d[i]:.3g} mm: the {self.name} model overstates the stiffness there (no transverse shear, "
                f"rigid clamp root; on the thesis wall against the solid model: +8 % at 3.6 t, +31 % at 1.7 t, "
                f"+180 % at 0.6 t)"]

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
