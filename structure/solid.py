"""A solid part: geometry + material + clamps -> mesh, one factorisation, patch stiffness, modes.

Load and read-out (a point load on a solid has no finite stiffness): a
uniform traction of total 1 N along ``direction`` (default: into the surface,
-n) on a square patch of side ``patch_mm`` (default 4 mm) in the surface's
tangent plane, centred on the point's nearest surface point; the patch is
the part of the flat face under the square (the boundary triangles within
the square whose normal is within 30 degrees of the point's normal),
integrated with a 6th-order facet rule and normalised to exactly 1 N. The
stiffness is 1 N over the displacement along ``direction`` at the patch
centre, read on the loaded face (``read="front"``), on the opposite face
where the inward normal first leaves the part (``read="back"``), or as the
patch-averaged, work-conjugate displacement (``read="patch"``, what
:mod:`stiffness.solid` computes).

Everything is computed once per part and cached on disk (:mod:`structure.cache`):
the mesh and matrices, the modes, and each set of stiffness points.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from structure.clamps import Clamp, flat_faces, nothing_selected, select_facets
from structure.fem import Material, assemble, factorise
from structure.geometry import Geometry
from structure.mesh import MeshOptions, TetMesh, mesh_geometry
from thinwall_base.errors import InvalidParameterError, OutOfDomainError

__all__ = ["SolidPart", "SolidModel", "READ_FACES", "DEFAULT_PATCH_MM", "MAX_SURFACE_DISTANCE_MM", "Modes"]

READ_FACES = ("front", "back", "patch")
#: Side of the square load patch. [mm]
DEFAULT_PATCH_MM = 4.0
#: A probe or tap point farther than this from the surface is refused. [mm]
MAX_SURFACE_DISTANCE_MM = 0.5
#: Patch triangles: normal within this angle of the point's normal. [degrees]
_PATCH_ANGLE_DEG = 30.0


@dataclass(frozen=True, slots=True, kw_only=True)
class SolidPart:
    """Everything that defines a solid model: geometry, material, clamps, mesh options."""

    geometry: Geometry
    material: Material = field(default_factory=Material)
    clamps: tuple = ()
    mesh: MeshOptions = field(default_factory=MeshOptions)

    def __post_init__(self):
        object.__setattr__(self, "clamps", tuple(self.clamps))
        if not all(isinstance(c, Clamp) for c in self.clamps):
            raise InvalidParameterError("SolidPart.clamps must be Clamp objects")

    def cache_key(self) -> str:
        """Digest of geometry (file contents), material, clamps and mesh options. [-]"""
        import hashlib
        return hashlib.sha256(repr((self.geometry.cache_key(), self.material, self.clamps, self.mesh))
                              .encode()).hexdigest()[:24]

    def with_mesh(self, mesh: MeshOptions) -> "SolidPart":
        return SolidPart(geometry=self.geometry, material=self.material, clamps=self.clamps, mesh=mesh)

    def with_modulus_scale(self, scale: float) -> "SolidPart":
        m = self.material
        return SolidPart(geometry=self.geometry, material=Material(m.E_MPa * scale, m.poisson, m.density_t_per_mm3),
                         clamps=self.clamps, mesh=self.mesh)


@dataclass(frozen=True, slots=True)
class Modes:
    """Natural frequencies [Hz] and mass-normalised mode shapes (free DOFs x modes)."""

    natural_frequency_Hz: np.ndarray
    shapes: np.ndarray


class SolidModel:
    """The meshed, assembled part; factorises lazily (only when a new load case needs it)."""

    def __init__(self, part: SolidPart, mesh: TetMesh | None = None, *, require_clamps: bool = True):
        self.part = part
        t0 = time.perf_counter()
        self.mesh = mesh if mesh is not None else mesh_geometry(part.geometry, part.mesh)
        self.times_s = {"mesh_s": time.perf_counter() - t0}
        asm = assemble(self.mesh.points, self.mesh.tets, part.material)
        self.basis = asm.basis
        self.times_s.update(asm.times_s)
        self.n_dofs = asm.K.shape[0]
        self._boundary()
        fixed = self._clamped_dofs(require_clamps)
        self.free = np.setdiff1d(np.arange(self.n_dofs), fixed)
        self.K = asm.K[self.free][:, self.free].tocsr()
        self.M = asm.M[self.free][:, self.free].tocsr()
        self._solver = None

    # --- surface --------------------------------------------------------------------------------------
    def _boundary(self) -> None:
        import trimesh

        m = self.basis.mesh
        bf = m.boundary_facets()
        tri = m.facets[:, bf].T.copy()
        # outward: away from the fourth vertex of the tetrahedron that owns the facet
        owner = m.t[:, m.f2t[0, bf]].T
        fourth = np.array([[v for v in row if v not in f][0] for row, f in zip(owner, tri)])
        p = m.p.T
        nrm = np.cross(p[tri[:, 1]] - p[tri[:, 0]], p[tri[:, 2]] - p[tri[:, 0]])
        flip = np.einsum("ij,ij->i", nrm, p[fourth] - p[tri[:, 0]]) > 0
        tri[flip] = tri[flip][:, ::-1]
        self.boundary_facets = bf
        self.surface = trimesh.Trimesh(vertices=p, faces=tri, process=False)
        self.faces = flat_faces(p, tri, self.surface.face_normals)

    def _clamped_dofs(self, require: bool) -> np.ndarray:
        if not self.part.clamps:
            if require:
                raise InvalidParameterError("the part has no [[clamp]]: a free body has no static stiffness; clamp "
                                            f"a face, e.g. one of: {'; '.join(f.describe() for f in self.faces[:4])}")
            return np.zeros(0, dtype=int)
        held = []
        for clamp in self.part.clamps:
            sel = select_facets(clamp, self.surface.vertices, self.surface.faces)
            if sel.size == 0:
                raise nothing_selected(clamp, self.faces)
            held.append(self.boundary_facets[sel])
        scalar = self.basis.get_dofs(facets=np.unique(np.concatenate(held))).all()
        return np.unique((3 * scalar[:, None] + np.arange(3)).reshape(-1))

    # --- solver ---------------------------------------------------------------------------------------
    @property
    def solver(self):
        if self._solver is None:
            self._solver = factorise(self.K)
            self.times_s["factor_s"] = self._solver.factor_s
        return self._solver

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """K^-1 rhs on the free DOFs (one factorisation). [mm]"""
        return self.solver.solve(rhs)

    # --- points ---------------------------------------------------------------------------------------
    def surface_points(self, points_mm) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Nearest surface point and outward normal of each point; refuse any farther than 0.5 mm."""
        pts = np.asarray(points_mm, dtype=float).reshape(-1, 3)
        closest, dist, tri = self.surface.nearest.on_surface(pts)
        far = np.flatnonzero(dist > MAX_SURFACE_DISTANCE_MM)
        if far.size:
            i = int(far[0])
            raise OutOfDomainError(f"point ({pts[i, 0]:g}, {pts[i, 1]:g}, {pts[i, 2]:g}) mm lies {dist[i]:.3g} mm "
                                   f"from the part's surface (more than {MAX_SURFACE_DISTANCE_MM:g} mm); give a point "
                                   f"on the surface")
        return closest, self.surface.face_normals[tri], dist

    def _inside(self, pts: np.ndarray, towards: np.ndarray) -> np.ndarray:
        """Points moved a hair into the part along ``towards`` so that an element contains them. [mm]"""
        return pts + 1e-4 * towards

    def readout_matrix(self, pts: np.ndarray, directions: np.ndarray) -> scipy.sparse.csr_matrix:
        """(free DOFs x points): column p reads the displacement along directions[p] at pts[p]. [-]"""
        P = self.basis.probes(np.ascontiguousarray(pts.T)).tocoo()    # (points, scalar DOFs)
        rows = np.concatenate([3 * P.col + i for i in range(3)])
        cols = np.concatenate([P.row] * 3)
        vals = np.concatenate([P.data * directions[P.row, i] for i in range(3)])
        R = scipy.sparse.csr_matrix((vals, (rows, cols)), shape=(self.n_dofs, pts.shape[0]))
        return R[self.free]

    def back_points(self, centres: np.ndarray, normals: np.ndarray) -> np.ndarray:
        """Where the inward normal from each centre leaves the part (the opposite face). [mm]"""
        inward = -normals
        locs, ray, _ = self.surface.ray.intersects_location(centres + 1e-6 * inward, inward, multiple_hits=True)
        out = np.full(centres.shape, np.nan)
        d = np.einsum("ij,ij->i", locs - centres[ray], inward[ray])
        best = np.full(centres.shape[0], np.inf)
        ok = d > 1e-5
        np.minimum.at(best, ray[ok], d[ok])
        if not np.all(np.isfinite(best)):
            i = int(np.flatnonzero(~np.isfinite(best))[0])
            raise OutOfDomainError(f"no opposite face behind ({centres[i, 0]:g}, {centres[i, 1]:g}, "
                                   f"{centres[i, 2]:g}) mm along the inward normal")
        out = centres + best[:, None] * inward
        return out

    def patch_loads(self, centres: np.ndarray, normals: np.ndarray, directions: np.ndarray,
                    patch_mm: float) -> scipy.sparse.csc_matrix:
        """(free DOFs x points), sparse: 1 N uniform traction along directions[p] on the patch at centres[p]. [N]

        All points at once: the (point, boundary triangle) pairs within reach come from one
        KD-tree query, each pair's quadrature points are tested against its point's square,
        and the nodal forces of every pair go into one sparse matrix (duplicates summed).
        """
        import skfem
        from scipy.spatial import cKDTree

        surf = self.surface
        n_pts = centres.shape[0]
        edge = float(np.max(surf.edges_unique_length)) if len(surf.edges_unique) else patch_mm
        radius = patch_mm / math.sqrt(2) + edge
        pairs = cKDTree(centres).sparse_distance_matrix(cKDTree(surf.triangles_center), radius,
                                                        output_type="coo_matrix")
        point, tri = pairs.row.astype(np.int64), pairs.col.astype(np.int64)
        keep = np.einsum("ij,ij->i", surf.face_normals[tri], normals[point]) > math.cos(math.radians(_PATCH_ANGLE_DEG))
        point, tri = point[keep], tri[keep]
        union, where = np.unique(tri, return_inverse=True)
        fb = skfem.FacetBasis(self.basis.mesh, skfem.ElementTetP2(), facets=self.boundary_facets[union], intorder=6)
        x = fb.global_coordinates().value                                  # (3, nf, nq)
        phi = np.stack([fb.basis[a][0].value for a in range(10)])          # (10, nf, nq)
        dofs = fb.element_dofs                                             # (10, nf)
        t1, t2 = _tangents(normals)                                        # (points, 3) each
        rel = x[:, where] - centres[point].T[:, :, None]                   # (3, pairs, nq)
        half = patch_mm / 2
        inside = (np.abs(np.einsum("pi,ipq->pq", t1[point], rel)) <= half) & \
                 (np.abs(np.einsum("pi,ipq->pq", t2[point], rel)) <= half)
        w = fb.dx[where] * inside                                          # (pairs, nq)
        area = np.bincount(point, weights=w.sum(axis=1), minlength=n_pts)
        small = np.flatnonzero(area <= 0.25 * patch_mm**2)
        if small.size:
            p = int(small[0])
            raise OutOfDomainError(f"the {patch_mm:g} mm load patch at ({centres[p, 0]:g}, {centres[p, 1]:g}, "
                                   f"{centres[p, 2]:g}) mm covers {area[p]:.3g} mm^2 of flat face: the point is too "
                                   f"close to an edge of the face; move it inwards or use a smaller --patch-mm")
        nodal = np.einsum("apq,pq->ap", phi[:, where], w) / area[point]   # (10, pairs)
        rows = (3 * dofs[:, where][:, :, None] + np.arange(3)).reshape(-1)
        cols = np.broadcast_to(point[None, :, None], (10, point.size, 3)).reshape(-1)
        vals = (nodal[:, :, None] * directions[point][None, :, :]).reshape(-1)
        F = scipy.sparse.csr_matrix((vals, (rows, cols)), shape=(self.n_dofs, n_pts))
        return scipy.sparse.csc_matrix(F[self.free])

    # --- results --------------------------------------------------------------------------------------
    def load_cases(self, points_mm, *, direction=None, patch_mm: float = DEFAULT_PATCH_MM, read: str = "front"):
        """(F, R, info): load vectors and read-out vectors (free DOFs x points) for the points."""
        if read not in READ_FACES:
            raise InvalidParameterError(f"read must be one of {', '.join(READ_FACES)}, got {read!r}")
        if not (math.isfinite(patch_mm) and patch_mm > 0):
            raise InvalidParameterError(f"patch_mm must be > 0 mm, got {patch_mm!r}")
        centres, normals, dist = self.surface_points(points_mm)
        if direction is None:
            directions = -normals
        else:
            d = np.asarray(direction, dtype=float).reshape(-1, 3)
            nrm = np.linalg.norm(d, axis=1)
            if np.any(~np.isfinite(nrm)) or np.any(nrm == 0):
                raise InvalidParameterError(f"direction must be a non-zero vector, got {direction!r}")
            directions = np.broadcast_to(d / nrm[:, None], centres.shape).copy()
        F = self.patch_loads(centres, normals, directions, patch_mm)
        if read == "patch":
            R = F
            at = centres
        else:
            at = centres if read == "front" else self.back_points(centres, normals)
            inward = -normals if read == "front" else normals
            R = self.readout_matrix(self._inside(at, inward), directions)
        return F, R, {"surface_points_mm": centres, "normals": normals, "read_points_mm": at,
                      "directions": directions, "distance_mm": dist}

    def stiffness(self, points_mm, *, direction=None, patch_mm: float = DEFAULT_PATCH_MM, read: str = "front"):
        """Stiffness at the points: 1 N over the read displacement along the load. [N/mm]"""
        F, R, info = self.load_cases(points_mm, direction=direction, patch_mm=patch_mm, read=read)
        t0 = time.perf_counter()
        u = self.solver.solve_blocks(F, None if R is F else R)
        self.times_s["solve_s"] = time.perf_counter() - t0
        # a read point on a clamped face reads only fixed DOFs: exactly zero, a rigid point (inf, as the plate)
        if np.any(u < 0):
            i = int(np.flatnonzero(u < 0)[0])
            raise InvalidParameterError(f"point {i + 1}: the read displacement is not along the load "
                                        f"({u[i]:.3g} mm/N); the read face or direction is wrong")
        with np.errstate(divide="ignore"):
            return 1.0 / u, info

    def modes(self, n_modes: int = 20, *, shift: float = 0.0) -> Modes:
        """Lowest modes by shift-invert Lanczos on the factorisation of K - shift M. [Hz]"""
        if not (isinstance(n_modes, (int, np.integer)) and 1 <= n_modes < self.K.shape[0] - 1):
            raise InvalidParameterError(f"n_modes must be an integer in [1, {self.K.shape[0] - 2}], got {n_modes!r}")
        if shift == 0.0:
            solve = self.solve
        else:
            solve = factorise((self.K - shift * self.M).tocsr()).solve
        op = scipy.sparse.linalg.LinearOperator(self.K.shape, matvec=solve, dtype=float)
        v0 = np.random.default_rng(0).uniform(0.5, 1.5, self.K.shape[0])
        w2, phi = scipy.sparse.linalg.eigsh(self.K, k=int(n_modes), M=self.M, sigma=shift, which="LM", OPinv=op,
                                            v0=v0)
        order = np.argsort(w2)
        w2, phi = w2[order], phi[:, order]
        phi = phi / np.sqrt(np.einsum("ir,ir->r", phi, self.M @ phi))
        f = np.sign(w2) * np.sqrt(np.abs(w2)) / (2 * math.pi)
        return Modes(natural_frequency_Hz=f, shapes=phi)

    def mode_shapes_at(self, modes: Modes, points_mm, direction=None) -> np.ndarray:
        """Mode shapes along ``direction`` (default the inward normal) at surface points, (points x modes)."""
        centres, normals, _ = self.surface_points(points_mm)
        d = -normals if direction is None else np.broadcast_to(
            np.asarray(direction, float) / np.linalg.norm(direction), centres.shape)
        R = self.readout_matrix(self._inside(centres, -normals), d)
        return np.asarray(R.T @ modes.shapes)

    def describe(self) -> dict:
        return {"nodes": self.mesh.n_nodes, "elements": self.mesh.n_elements, "dofs": int(self.free.size),
                "solver": self._solver.name if self._solver is not None else None,
                **{k: v for k, v in self.mesh.info.items() if k != "bounds_mm"},
                "times_s": dict(self.times_s)}


def _tangents(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit tangents of the plane(s) with normal(s) n (the first along the axis least aligned with n)."""
    n = np.asarray(n, dtype=float)
    e = np.eye(3)[np.argmin(np.abs(n), axis=-1)]
    t1 = e - np.sum(e * n, axis=-1, keepdims=True) * n
    t1 /= np.linalg.norm(t1, axis=-1, keepdims=True)
    return t1, np.cross(n, t1)
