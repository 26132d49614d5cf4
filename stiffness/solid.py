"""Independent check of the plate: a 3-D solid finite-element model of the wall (reference, not the default).

Linear elasticity on a tensor grid of 27-node triquadratic hexahedra,
assembled by :mod:`structure.hex_grid` (the element, assembly, patch loads
and solver shared with the pocket part's solid). Quadratic in every
direction, one or two elements through the thickness bend without locking.

What it models that the Kirchhoff plate does not: transverse shear, the
through-thickness stress under the load and at the clamp root, and a load
spread over a small patch instead of a point. It is what the plate is
checked against (tests/stiffness/test_solid.py).

Geometry: back face Zw = 0, front face Zw = thickness; a pocket removes the
elements between the back face and its floor (z < thickness - floor_mm)
over its rectangle; mesh lines pass through every pocket edge, every pocket
floor and every load patch edge. Clamped edges (``wall.clamped``) fix all
displacements on their end faces (Xw = -length, Xw = 0, Yw = -height).

Load and stiffness: a uniform pressure of total 1 N normal to the front face
over a square patch of side ``patch_mm`` (default: the wall thickness)
centred on the point; the stiffness is 1 / (f . u), i.e. force over the
patch-averaged normal displacement (the work-conjugate displacement). All
points share one factorization (their patch edges are all mesh lines).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from stiffness.maps import Wall
from structure.hex_grid import FacePatch, assemble_grid, box_material, factorize, hex27_stiffness, patch_vector
from stiffness.thickness import Pocket
from thinwall_base.errors import InvalidParameterError

__all__ = ["SolidModel", "solid_stiffness_N_per_mm", "hex27_stiffness", "MAX_SOLID_DOFS"]

#: Refuse solid meshes beyond this many DOFs (direct sparse solve). [-]
MAX_SOLID_DOFS = 300_000
#: Mesh lines closer than this are merged (a patch edge next to a grid line). [mm]
_MERGE_MM = 1e-6

@dataclass(frozen=True, slots=True, kw_only=True)
class SolidModel:
    """3-D solid model of the wall (27-node hexahedra).

    Parameters
    ----------
    wall : Wall
        Dimensions, material, clamped edges. [-]
    pockets : tuple of Pocket
        Pockets milled into the back face (Zw = 0). [-]
    mesh_size_mm : float or None
        In-plane element size; None = the wall thickness. [mm]
    layers : int
        Elements through each z segment (full thickness, or pocket floor and the rest). [-]
    patch_mm : float or None
        Side of the square load patch; None = the wall thickness. [mm]
    """

    wall: Wall = field(default_factory=Wall)
    pockets: tuple = ()
    mesh_size_mm: float | None = None
    layers: int = 1
    patch_mm: float | None = None

    def __post_init__(self):
        if not isinstance(self.wall, Wall):
            raise InvalidParameterError(f"SolidModel.wall must be a Wall, got {type(self.wall).__name__}")
        pockets = tuple(self.pockets)
        if not all(isinstance(p, Pocket) for p in pockets):
            raise InvalidParameterError("SolidModel.pockets must be Pocket objects")
        for p in pockets:
            p.check_on(self.wall, self.wall.thickness_mm)
        object.__setattr__(self, "pockets", pockets)
        for name in ("mesh_size_mm", "patch_mm"):
            v = getattr(self, name)
            if v is not None and not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise InvalidParameterError(f"SolidModel.{name} must be > 0 mm or None, got {v!r}")
        if not (isinstance(self.layers, int) and 1 <= self.layers <= 8):
            raise InvalidParameterError(f"SolidModel.layers must be an integer in [1, 8], got {self.layers!r}")

    @property
    def element_size_mm(self) -> float:
        return float(self.wall.thickness_mm if self.mesh_size_mm is None else self.mesh_size_mm)

    @property
    def patch_size_mm(self) -> float:
        return float(self.wall.thickness_mm if self.patch_mm is None else self.patch_mm)


def _axis(lo: float, hi: float, h: float, lines) -> np.ndarray:
    """Uniform nodes of size ~h on [lo, hi] plus the given lines, merged when closer than _MERGE_MM. [mm]"""
    n = max(1, math.ceil((hi - lo) / h - 1e-9))
    v = np.concatenate([np.linspace(lo, hi, n + 1), np.clip(np.asarray(lines, dtype=float), lo, hi)])
    v = np.unique(v)
    return v[np.concatenate(([True], np.diff(v) > _MERGE_MM))]


def _subdivide(v: np.ndarray, k: int) -> np.ndarray:
    """Split every interval of v into k equal parts. [mm]"""
    if k == 1:
        return v
    s = np.linspace(0.0, 1.0, k + 1)[:-1]
    return np.concatenate([(v[:-1, None] + s[None, :] * np.diff(v)[:, None]).reshape(-1), v[-1:]])


def solid_stiffness_N_per_mm(model: SolidModel, x_mm, y_mm, *, return_info: bool = False):
    """Stiffness of the solid wall under a 1 N patch load at each point (one factorization). [N/mm]

    Parameters
    ----------
    model : SolidModel
        The solid. [-]
    x_mm, y_mm : array_like
        Load points (patch centres), workpiece frame; the patch must lie on the wall and not
        on a pocket (the front face is flat, so that is fine). [mm]
    return_info : bool
        Also return a dict with mesh size, DOFs and times. [-]

    Returns
    -------
    ndarray (and dict)
        Force over the patch-averaged normal displacement. [N/mm]
    """
    import time

    t0 = time.perf_counter()
    wall = model.wall
    x, y = wall.check_points(x_mm, y_mm)
    shape = x.shape
    x, y = x.reshape(-1), y.reshape(-1)
    c = model.patch_size_mm / 2
    if np.any(x - c < -wall.length_mm - 1e-9) or np.any(x + c > 1e-9) or np.any(y - c < -wall.height_mm - 1e-9) \
            or np.any(y + c > 1e-9):
        raise InvalidParameterError(f"solid model: a load patch of {2 * c:g} mm must lie on the wall "
                                    f"({wall.extent}); move the point inwards")
    h = model.element_size_mm
    t = wall.thickness_mm
    xs = _axis(-wall.length_mm, 0.0, h, np.concatenate([x - c, x + c] + [list(p.x_mm) for p in model.pockets]))
    ys = _axis(-wall.height_mm, 0.0, h, np.concatenate([y - c, y + c] + [list(p.y_mm) for p in model.pockets]))
    zs = _subdivide(np.unique(np.concatenate([[0.0, t], [t - p.floor_mm for p in model.pockets]])), model.layers)
    n = 3 * (2 * xs.size - 1) * (2 * ys.size - 1) * (2 * zs.size - 1)
    if n > MAX_SOLID_DOFS:
        raise InvalidParameterError(f"solid model: {n} DOFs, more than {MAX_SOLID_DOFS}; use a coarser mesh_size_mm")
    lines = (xs, ys, zs)
    # a pocket removes the elements between the back face and its floor
    cuts = [((p.x_mm[0], p.y_mm[0], -1.0), (p.x_mm[1], p.y_mm[1], t - p.floor_mm)) for p in model.pockets]
    material = box_material(lines, [((-wall.length_mm, -wall.height_mm, 0.0), (0.0, 0.0, t))], cuts)
    # clamped edges fix every node of their end face
    faces = {"left": ((-wall.length_mm, -wall.height_mm, 0.0), (-wall.length_mm, 0.0, t)),
             "right": ((0.0, -wall.height_mm, 0.0), (0.0, 0.0, t)),
             "bottom": ((-wall.length_mm, -wall.height_mm, 0.0), (0.0, -wall.height_mm, t))}
    solid = assemble_grid(lines, material, youngs_modulus_MPa=wall.youngs_modulus_MPa,
                          poisson_ratio=wall.poisson_ratio, clamps=[faces[e] for e in wall.clamped])
    t_assembly = time.perf_counter() - t0
    F = np.column_stack([patch_vector(solid, FacePatch(axis=2, at_mm=t, side=-1, center_mm=(float(xp), float(yp)),
                                                       size_mm=2 * c)) for xp, yp in zip(x, y)])
    fac = factorize(solid)
    t_factor = time.perf_counter() - t0 - t_assembly
    compliance = np.einsum("ij,ij->j", F[fac.free], fac.solve(F))
    k = (1.0 / compliance).reshape(shape)
    if not return_info:
        return k
    return k, {"elements": int(material.sum()), "dofs": int(fac.free.size), "solver": fac.solver_name,
               "mesh_size_mm": h, "layers": model.layers, "patch_mm": 2 * c, "assembly_s": t_assembly, "factor_s": t_factor,
               "total_s": time.perf_counter() - t0}
