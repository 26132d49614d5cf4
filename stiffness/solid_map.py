"""The 3-D solid as a stiffness map: the model of record for 3-D parts (``build_map("solid")``).

The map's (x, y) are points of the machined face (outward normal ±z, from the
part's [machined] section): each is lifted onto that face of the solid by a
ray along -normal from outside the part, loaded by a 1 N patch and read as
:mod:`structure.solid` describes. Unlike the plate and the beam it needs no
near-clamp warning: it models the clamp root, the ribs and the pockets. The
same object offers the FE interface :func:`stiffness.modal.point_frf` uses
(``fe_matrices``, ``solve``, ``load_vector``, ``readout_vector``,
``modal_basis``), so FRFs, SLE models and lobes take it by name like the plate.
"""

from __future__ import annotations

import numpy as np

from stiffness.maps import StiffnessMap, Wall
from thinwall_base.errors import InvalidParameterError, OutOfDomainError

__all__ = ["SolidStiffnessMap", "wall_solid", "calibrate_solid_modulus"]


def wall_solid(wall: Wall, *, max_size_mm: float | None = None):
    """The wall as a ``structure.SolidPart``: one box, clamp planes on its clamped edges. [mm]"""
    from structure import Clamp, Geometry, Material, MeshOptions, SolidPart

    edges = {"bottom": ("y", -wall.height_mm), "left": ("x", -wall.length_mm), "right": ("x", 0.0)}
    return SolidPart(geometry=Geometry.box_wall(wall.length_mm, wall.height_mm, wall.thickness_mm),
                     material=Material(wall.youngs_modulus_MPa, wall.poisson_ratio, wall.density_t_per_mm3),
                     clamps=tuple(Clamp(plane=edges[e][0], at_mm=edges[e][1]) for e in wall.clamped),
                     mesh=MeshOptions(max_size_mm=max_size_mm))


class SolidStiffnessMap(StiffnessMap):
    """Stiffness normal to the machined face of a solid part, 1 N on a square patch. [N/mm]"""

    name = "solid"
    near_clamp_band = False

    def __init__(self, wall: Wall, part, *, patch_mm: float = 4.0, read_face: str = "front",
                 machined_normal=(0.0, 0.0, 1.0)):
        super().__init__(wall)
        n = np.asarray(machined_normal, dtype=float)
        n = n / np.linalg.norm(n)
        if abs(abs(n[2]) - 1.0) > 1e-9:
            raise InvalidParameterError(f"the solid map over (x, y) needs a machined face with normal +z or -z, got "
                                        f"{n.tolist()}; query other faces with --points X,Y,Z")
        self.part = part
        self.patch_mm = float(patch_mm)
        self.read_face = read_face
        self.normal = n
        self._surface = None

    # --- points on the machined face -----------------------------------------------------------------
    @property
    def surface(self):
        if self._surface is None:
            from structure import surface_of
            self._surface = surface_of(self.part.geometry)
        return self._surface

    def face_points(self, x_mm, y_mm) -> np.ndarray:
        """(n, 3) points of the machined face above (x, y): the first surface hit along -normal. [mm]"""
        x, y = np.asarray(x_mm, float).reshape(-1), np.asarray(y_mm, float).reshape(-1)
        lo, hi = self.surface.bounds
        start = hi[2] + 1.0 if self.normal[2] > 0 else lo[2] - 1.0
        origins = np.column_stack([x, y, np.full(x.size, start)])
        dirs = np.broadcast_to(-self.normal, origins.shape)
        locs, ray, _ = self.surface.ray.intersects_location(origins, dirs, multiple_hits=False)
        z = np.full(x.size, np.nan)
        z[ray] = locs[:, 2]
        if np.any(np.isnan(z)):
            i = int(np.flatnonzero(np.isnan(z))[0])
            raise OutOfDomainError(f"point (x={x[i]:g}, y={y[i]:g}) mm is not over the part's machined face "
                                   f"(normal {self.normal.tolist()})")
        return np.column_stack([x, y, z])

    def _evaluate(self, x_mm, y_mm):
        from structure import stiffness_at

        shape = np.shape(x_mm)
        k, self.last_info = stiffness_at(self.part, self.face_points(x_mm, y_mm), patch_mm=self.patch_mm,
                                         read=self.read_face)
        return k.reshape(shape)

    # --- FE interface (stiffness.modal.point_frf) ------------------------------------------------------
    @property
    def model(self):
        from structure import solid_model
        return solid_model(self.part)

    def fe_matrices(self):
        return self.model.K, self.model.M

    def solve(self, rhs):
        return self.model.solve(rhs)

    def load_vector(self, x_mm: float, y_mm: float) -> np.ndarray:
        F, _, _ = self.model.load_cases(self.face_points(x_mm, y_mm), patch_mm=self.patch_mm, read=self.read_face)
        return _column(F, 0)

    def readout_vector(self, x_mm: float, y_mm: float) -> np.ndarray:
        _, R, _ = self.model.load_cases(self.face_points(x_mm, y_mm), patch_mm=self.patch_mm, read=self.read_face)
        return _column(R, 0)

    def modal_basis(self, n_modes: int):
        from stiffness.modal import ModalBasis
        from structure import modes_of

        modes = modes_of(self.part, n_modes)
        return ModalBasis(natural_frequency_Hz=modes.natural_frequency_Hz, shapes=modes.shapes)

    def describe(self) -> dict:
        return {"model": self.name, "patch_mm": self.patch_mm, "read_face": self.read_face,
                "clamps": [c.describe() for c in self.part.clamps]}


def _column(A, j: int) -> np.ndarray:
    """Column j of a sparse or dense matrix as a 1-D array."""
    return (A[:, [j]].toarray() if hasattr(A, "toarray") else np.asarray(A)[:, [j]]).reshape(-1)


def _build_solid(wall, *, solid=None, patch_mm=None, read_face=None, mesh_size_mm=None, machined_normal=None):
    """Registry factory (stiffness.registry): the part's solid, or the wall as a box."""
    from structure import MeshOptions

    if solid is None:
        solid = wall_solid(wall, max_size_mm=mesh_size_mm)
    elif mesh_size_mm is not None:
        o = solid.mesh
        solid = solid.with_mesh(MeshOptions(elements_through=o.elements_through, max_size_mm=mesh_size_mm,
                                            refine_points_mm=o.refine_points_mm, refine_size_mm=o.refine_size_mm))
    return SolidStiffnessMap(wall, solid, patch_mm=4.0 if patch_mm is None else patch_mm,
                             read_face="front" if read_face is None else read_face,
                             machined_normal=(0.0, 0.0, 1.0) if machined_normal is None else machined_normal)


def calibrate_solid_modulus(smap: SolidStiffnessMap, x_mm, y_mm, measured_N_per_mm, *,
                            uncertainty: float = 0.05) -> dict:
    """Fit a modulus scale s to probe points: the solid's stiffness is linear in E (Poisson fixed).

    Minimises chi^2 = sum(((s k_i - m_i) / (uncertainty m_i))^2) over s in closed form,
    s = sum(r_i) / sum(r_i^2) with r_i = k_i / m_i; sigma_s = 1 / sqrt(sum((k_i / (uncertainty
    m_i))^2)). One parameter is identified by any point; clamp compliance (boundary springs) is
    not fitted here. [-]

    Returns
    -------
    dict
        ``modulus_scale``, ``standard_deviation``, ``chi_square``, ``degrees_of_freedom``,
        ``predicted_N_per_mm`` (calibrated), ``relative_residuals``, ``E_MPa``.
    """
    m = np.asarray(measured_N_per_mm, dtype=float).reshape(-1)
    if m.size == 0 or np.any(~np.isfinite(m)) or np.any(m <= 0):
        raise InvalidParameterError("calibration: measured stiffness must be finite and > 0 N/mm")
    k = np.asarray(smap.stiffness_N_per_mm(x_mm, y_mm), dtype=float).reshape(-1)
    r = k / m
    s = float(r.sum() / (r * r).sum())
    predicted = s * k
    chi2 = float(np.sum(((predicted - m) / (uncertainty * m)) ** 2))
    sigma = float(1.0 / np.sqrt(np.sum((k / (uncertainty * m)) ** 2)))
    return {"modulus_scale": s, "standard_deviation": sigma, "chi_square": chi2,
            "degrees_of_freedom": int(m.size - 1), "predicted_N_per_mm": predicted.tolist(),
            "relative_residuals": (predicted / m - 1).tolist(),
            "E_MPa": s * smap.part.material.E_MPa, "uncertainty": uncertainty}
