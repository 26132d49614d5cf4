"""Tetrahedral meshes of a :class:`~structure.geometry.Geometry` with gmsh, sized from the local thickness.

The finite elements are quadratic (scikit-fem's P2 tetrahedron builds its
mid-edge nodes on the straight-sided tetrahedra gmsh returns), so the mesh
is first order. Size field: the part's local thickness is measured on its
surface (a ray from each sample point inward along the normal; the first
exit is the thickness there) and stored on a voxel grid as
``thickness / elements_through``; the field is graded (an element may grow
by ``grading`` of the grid spacing per spacing) and capped at ``max_size_mm``.
Refinement points (probe, tap, support points) shrink it to ``refine_size_mm``
within ``refine_radius_mm``. gmsh reads the grid through a size callback.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field

import numpy as np

from structure._gmsh import gmsh_session
from structure.geometry import Geometry, self_intersection_error
from thinwall_base.errors import InvalidParameterError

__all__ = ["MeshOptions", "TetMesh", "mesh_geometry", "surface_of", "measure_thickness"]

#: Most surface samples for the thickness measurement. [-]
_MAX_SAMPLES = 20_000
#: Most voxels of the size grid. [-]
_MAX_VOXELS = 2_000_000


@dataclass(frozen=True, slots=True, kw_only=True)
class MeshOptions:
    """How to mesh a part.

    Parameters
    ----------
    elements_through : int
        Quadratic elements through every thin section (at least 2). [-]
    max_size_mm : float or None
        Largest element; None = 4 x the thinnest section. [mm]
    size_mm : float or None
        A uniform element size instead of the thickness field (convergence studies). [mm]
    refine_points_mm : tuple of (x, y, z)
        Points where the mesh is refined (probe, tap, support points). [mm]
    refine_size_mm : float
        Element size at the refinement points. [mm]
    refine_radius_mm : float
        Radius of the refined zone around each point. [mm]
    grading : float
        Growth of the element size per unit distance. [-]
    """

    elements_through: int = 2
    max_size_mm: float | None = None
    size_mm: float | None = None
    refine_points_mm: tuple = ()
    refine_size_mm: float = 2.0
    refine_radius_mm: float = 4.0
    grading: float = 0.3

    def __post_init__(self):
        if not (isinstance(self.elements_through, int) and self.elements_through >= 1):
            raise InvalidParameterError(f"elements_through must be an integer >= 1, got {self.elements_through!r}")
        for name in ("max_size_mm", "size_mm"):
            v = getattr(self, name)
            if v is not None and not (math.isfinite(v) and v > 0):
                raise InvalidParameterError(f"{name} must be > 0 mm or None, got {v!r}")
        for name in ("refine_size_mm", "refine_radius_mm", "grading"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise InvalidParameterError(f"{name} must be > 0, got {v!r}")
        pts = np.asarray(self.refine_points_mm, dtype=float).reshape(-1, 3)
        object.__setattr__(self, "refine_points_mm", tuple(map(tuple, np.round(pts, 9))))

    def refined(self, factor: float = 0.5) -> "MeshOptions":
        """Every size times ``factor`` (the --check-mesh refinement). [-]"""
        def scale(v):
            return None if v is None else v * factor
        return MeshOptions(elements_through=max(1, round(self.elements_through / factor)),
                           max_size_mm=scale(self.max_size_mm),
                           size_mm=scale(self.size_mm), refine_points_mm=self.refine_points_mm,
                           refine_size_mm=self.refine_size_mm * factor, refine_radius_mm=self.refine_radius_mm,
                           grading=self.grading)


@dataclass(frozen=True, slots=True, eq=False)
class TetMesh:
    """Linear tetrahedra: ``points`` (n, 3) [mm], ``tets`` (m, 4) node indices, plus how they were sized."""

    points: np.ndarray
    tets: np.ndarray
    info: dict = field(default_factory=dict)

    @property
    def n_nodes(self) -> int:
        return int(self.points.shape[0])

    @property
    def n_elements(self) -> int:
        return int(self.tets.shape[0])


def surface_of(geometry: Geometry, size_mm: float | None = None):
    """The placed part's surface as a trimesh (a coarse gmsh surface mesh, or the mesh file itself)."""
    import trimesh

    if geometry.kind == "mesh":
        from structure.geometry import load_surface_mesh
        return load_surface_mesh(geometry.file, geometry.placement)
    with gmsh_session() as gmsh:
        geometry.add_to_gmsh()
        if size_mm is not None:
            gmsh.option.setNumber("Mesh.MeshSizeMax", size_mm)
        gmsh.model.mesh.generate(2)
        tags, coords, _ = gmsh.model.mesh.getNodes()
        _, faces = gmsh.model.mesh.getElementsByType(2)
    index = np.zeros(int(tags.max()) + 1, dtype=np.int64)
    index[tags.astype(np.int64)] = np.arange(tags.size)
    mesh = trimesh.Trimesh(vertices=coords.reshape(-1, 3), faces=index[faces.astype(np.int64)].reshape(-1, 3),
                           process=True)
    trimesh.repair.fix_normals(mesh)
    return mesh


def measure_thickness(surface, n_samples: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Sample points on the surface and the part's thickness there, along the inward normal. [mm]"""
    import trimesh

    area = float(surface.area)
    if n_samples is None:
        # about one sample per (extent / 150)^2, at most _MAX_SAMPLES
        n_samples = int(min(_MAX_SAMPLES, max(2000, 150**2 * area / max(np.max(surface.extents), 1e-9) ** 2)))
    # fewer samples than asked is expected (even spacing rejects some); trimesh logs it as a warning,
    # which Python's last-resort handler would print to the user's terminal
    log = logging.getLogger("trimesh")
    level = log.level
    log.setLevel(logging.ERROR)
    try:
        pts, face = trimesh.sample.sample_surface_even(surface, n_samples, seed=0)
    finally:
        log.setLevel(level)
    inward = -surface.face_normals[face]
    eps = 1e-6 * float(np.max(surface.extents))
    locs, ray, _ = surface.ray.intersects_location(pts + eps * inward, inward, multiple_hits=False)
    t = np.full(len(pts), np.inf)
    np.minimum.at(t, ray, np.linalg.norm(locs - pts[ray], axis=1))
    ok = np.isfinite(t) & (t > 10 * eps)
    return pts[ok], t[ok]


class _SizeGrid:
    """Element size on a voxel grid over the part's box; ``size(x, y, z)`` is a cheap lookup."""

    def __init__(self, lo, hi, spacing):
        self.lo = np.asarray(lo, dtype=float) - spacing
        self.h = float(spacing)
        self.shape = tuple(int(math.ceil((b - a) / spacing)) + 3 for a, b in zip(lo, hi))
        self.values = np.full(self.shape, np.inf)

    def cells(self, pts):
        idx = np.floor((np.asarray(pts) - self.lo) / self.h).astype(int)
        return tuple(np.clip(idx[:, k], 0, self.shape[k] - 1) for k in range(3))

    def grade(self, rate: float, cap: float) -> None:
        """h(cell) <= h(neighbour) + rate * spacing (a few sweeps of a min-plus distance transform)."""
        import scipy.ndimage

        v = np.minimum(self.values, cap)
        step = rate * self.h
        for _ in range(int(math.ceil(cap / step)) + 1):
            new = np.minimum(v, scipy.ndimage.grey_erosion(v, size=(3, 3, 3)) + step)
            if np.array_equal(new, v):
                break
            v = new
        self.values = v
        self._flat = v.reshape(-1).tolist()

    def size(self, x, y, z) -> float:
        h, lo, sh = self.h, self.lo, self.shape
        i = min(max(int((x - lo[0]) / h), 0), sh[0] - 1)
        j = min(max(int((y - lo[1]) / h), 0), sh[1] - 1)
        k = min(max(int((z - lo[2]) / h), 0), sh[2] - 1)
        return self._flat[(i * sh[1] + j) * sh[2] + k]


def _size_grid(geometry: Geometry, options: MeshOptions) -> tuple[_SizeGrid | None, dict]:
    """The size field (None for a uniform size) and what it was made from."""
    surface = surface_of(geometry)
    lo, hi = surface.bounds
    if options.size_mm is not None:
        return None, {"size_mm": options.size_mm, "bounds_mm": [lo.tolist(), hi.tolist()]}
    pts, t = measure_thickness(surface)
    if pts.size == 0:
        raise InvalidParameterError("could not measure the part's thickness (no ray crossed it); give a mesh size")
    thin = geometry.thin_sections_mm()
    t_min = float(np.min(t)) if thin is None else min(thin, float(np.percentile(t, 1)))
    cap = options.max_size_mm if options.max_size_mm is not None else 4.0 * t_min
    target = np.minimum(t / options.elements_through, cap)
    spacing = max(t_min / options.elements_through, float(np.prod(hi - lo) / _MAX_VOXELS) ** (1 / 3))
    grid = _SizeGrid(lo, hi, spacing)
    np.minimum.at(grid.values, grid.cells(pts), target)
    refine = np.asarray(options.refine_points_mm, dtype=float).reshape(-1, 3)
    if refine.size:
        r = options.refine_radius_mm
        offsets = np.arange(-r, r + spacing, spacing)
        ball = np.stack(np.meshgrid(offsets, offsets, offsets, indexing="ij"), axis=-1).reshape(-1, 3)
        ball = ball[np.linalg.norm(ball, axis=1) <= r + 1e-9]
        zone = (refine[:, None, :] + ball[None, :, :]).reshape(-1, 3)
        np.minimum.at(grid.values, grid.cells(zone), options.refine_size_mm)
    grid.grade(options.grading, cap)
    return grid, {"thinnest_mm": t_min, "max_size_mm": cap, "elements_through": options.elements_through,
                  "size_grid_mm": spacing, "bounds_mm": [lo.tolist(), hi.tolist()]}


def mesh_geometry(geometry: Geometry, options: MeshOptions | None = None) -> TetMesh:
    """Mesh the part with linear tetrahedra sized from its local thickness (see the module doc)."""
    options = options or MeshOptions()
    grid, info = _size_grid(geometry, options)
    with gmsh_session() as gmsh:
        geometry.add_to_gmsh()
        for name in ("Mesh.MeshSizeFromPoints", "Mesh.MeshSizeFromCurvature", "Mesh.MeshSizeExtendFromBoundary"):
            gmsh.option.setNumber(name, 0)
        if grid is None:
            gmsh.option.setNumber("Mesh.MeshSizeMax", options.size_mm)
            gmsh.option.setNumber("Mesh.MeshSizeMin", options.size_mm)
        else:
            gmsh.option.setNumber("Mesh.MeshSizeMax", info["max_size_mm"])
            gmsh.model.mesh.setSizeCallback(lambda dim, tag, x, y, z, lc: min(lc, grid.size(x, y, z)))
        gmsh.option.setNumber("Mesh.ElementOrder", 1)
        try:
            gmsh.model.mesh.generate(3)
        except Exception as exc:  # gmsh raises a bare Exception with its last error
            error = self_intersection_error(str(geometry.file or "the boxes"), str(exc))
            raise (error or InvalidParameterError(f"gmsh could not mesh the part: {exc}")) from None
        tags, coords, _ = gmsh.model.mesh.getNodes()
        _, tet_nodes = gmsh.model.mesh.getElementsByType(4)
    if tet_nodes.size == 0:
        raise InvalidParameterError("gmsh made no tetrahedra (is the part a closed solid?)")
    tet_nodes = tet_nodes.astype(np.int64).reshape(-1, 4)
    used, inverse = np.unique(tet_nodes, return_inverse=True)
    index = np.zeros(int(tags.max()) + 1, dtype=np.int64)
    index[tags.astype(np.int64)] = np.arange(tags.size)
    points = coords.reshape(-1, 3)[index[used]]
    tets = inverse.reshape(-1, 4)
    info.update({"nodes": int(points.shape[0]), "elements": int(tets.shape[0])})
    return TetMesh(points=points, tets=tets, info=info)
