"""Tensor-grid solids of 27-node hexahedra: the element, the assembly, pressure patches, spring beds, mass.

One piece of code for both hex27 solids: :mod:`stiffness.solid` (the wall
with back-face pockets, the independent reference of the plate) and
:mod:`pocket_milling.model` (the eight-pocket L-profile). Both mesh boxes
minus boxes on a tensor grid whose lines pass through every box face, so the
mesh is exact: an element is material where its centre lies in a box and in
no cut. The element is the triquadratic hexahedron (scikit-fem's
``ElementHex2``; tests/stiffness/test_solid.py checks the element matrix
against scikit-fem's): one element through a 2 mm floor bends without
locking. We assemble it ourselves, vectorised, because scikit-fem's general
``Basis`` takes tens of seconds per few thousand Hex2 elements here; on a
tensor grid every element is a box, so one element matrix per distinct
(hx, hy, hz) serves every element of that size.

Loads and beds live on boundary faces normal to x, y or z:

* a *patch load* is a uniform pressure of total 1 N over a square on the
  face, integrated exactly (3 x 3 Gauss on every piece the grid cuts the
  square into), so the square need not follow grid lines; the stiffness of a
  point is 1 / (f . K^-1 f), force over the patch-averaged normal displacement;
* a *spring bed* (e.g. a rubber pad) adds ``k_a ∫ N_i N_j dA`` on the normal
  displacement over its patch to K: a Winkler foundation of stiffness per unit
  area k_a [N/mm^3]; k_a -> 0 gives the bare solid exactly.

Solves go through :func:`structure.fem.factorise` (PARDISO, CHOLMOD or SuperLU).

Units: mm, N, MPa, t/mm^3; stiffness N/mm; bed stiffness N/mm^3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse

from structure.fem import factorise as _factorise
from thinwall_base.errors import InvalidParameterError

__all__ = ["GridSolid", "FacePatch", "hex27_stiffness", "box_material", "assemble_grid", "build_grid_solid",
           "patch_vector", "spring_bed_matrix", "factorize", "Factorization", "mass_matrix", "grid_axis",
           "MAX_GRID_DOFS"]

#: Refuse grids beyond this many free DOFs (direct sparse solve, 2-core machine). [-]
MAX_GRID_DOFS = 400_000
_MERGE_MM = 1e-6
_GX, _GW = np.polynomial.legendre.leggauss(3)
_GX, _GW = 0.5 * (_GX + 1.0), 0.5 * _GW


def _lagrange2(xi):
    """Quadratic Lagrange functions on [0, 1] (nodes 0, 1/2, 1) and their d/dxi. Shapes (..., 3)."""
    xi = np.asarray(xi, dtype=float)
    l = np.stack([2 * (xi - 0.5) * (xi - 1), -4 * xi * (xi - 1), 2 * xi * (xi - 0.5)], axis=-1)
    dl = np.stack([4 * xi - 3, -8 * xi + 4, 4 * xi - 1], axis=-1)
    return l, dl


def _elasticity_matrix(E: float, nu: float) -> np.ndarray:
    """Isotropic 6x6 Voigt matrix (xx, yy, zz, yz, xz, xy; engineering shear strains). [MPa]"""
    lam = E * nu / ((1 + nu) * (1 - 2 * nu))
    mu = E / (2 * (1 + nu))
    C = np.zeros((6, 6))
    C[:3, :3] = lam
    C[np.arange(3), np.arange(3)] += 2 * mu
    C[np.arange(3, 6), np.arange(3, 6)] = mu
    return C


def hex27_stiffness(hx: float, hy: float, hz: float, E_MPa: float, nu: float) -> np.ndarray:
    """Stiffness of a box-shaped 27-node hexahedron, 3x3x3 Gauss. [N/mm]

    Local node (a, b, c) in {0, 1, 2}^3 has index 9a + 3b + c (a along x, c along z);
    DOF 3·node + component.

    Parameters
    ----------
    hx, hy, hz : float
        Edge lengths. [mm]
    E_MPa, nu : float
        Young's modulus [MPa] and Poisson's ratio [-].

    Returns
    -------
    ndarray, shape (81, 81)
    """
    l, dl = _lagrange2(_GX)                                  # (3 qp, 3 fn)
    # gradient of N_abc at qp (p, q, r): (p, q, r, a, b, c, 3)
    gx = np.einsum("pa,qb,rc->pqrabc", dl / hx, l, l)
    gy = np.einsum("pa,qb,rc->pqrabc", l, dl / hy, l)
    gz = np.einsum("pa,qb,rc->pqrabc", l, l, dl / hz)
    G = np.stack([gx, gy, gz], axis=-1).reshape(27, 27, 3)    # (qp, node, d)
    B = np.zeros((27, 6, 27, 3))
    for d in range(3):
        B[:, d, :, d] = G[:, :, d]
    B[:, 3, :, 1], B[:, 3, :, 2] = G[:, :, 2], G[:, :, 1]     # gamma_yz
    B[:, 4, :, 0], B[:, 4, :, 2] = G[:, :, 2], G[:, :, 0]     # gamma_xz
    B[:, 5, :, 0], B[:, 5, :, 1] = G[:, :, 1], G[:, :, 0]     # gamma_xy
    B = B.reshape(27, 6, 81)
    w = np.einsum("p,q,r->pqr", _GW, _GW, _GW).reshape(27) * hx * hy * hz
    return np.einsum("q,qia,ij,qjb->ab", w, B, _elasticity_matrix(E_MPa, nu), B)


def grid_axis(lo: float, hi: float, h: float, lines) -> np.ndarray:
    """Nodes on [lo, hi]: every given line, and each gap between lines split into pieces <= h. [mm]"""
    v = np.unique(np.clip(np.concatenate([[lo, hi], np.asarray(lines, dtype=float)]), lo, hi))
    v = v[np.concatenate(([True], np.diff(v) > _MERGE_MM))]
    out = [v[:1]]
    for a, b in zip(v[:-1], v[1:]):
        n = max(1, math.ceil((b - a) / h - 1e-9))
        out.append(np.linspace(a, b, n + 1)[1:])
    return np.concatenate(out)


@dataclass(frozen=True, slots=True, kw_only=True)
class FacePatch:
    """A square on a boundary face: the face is ``axis`` = ``at_mm``; material on the ``side`` (-1 below, +1 above).

    ``center_mm`` are the two in-plane coordinates (the other two axes in x, y, z order) [mm];
    ``size_mm`` the side of the square [mm].
    """

    axis: int
    at_mm: float
    side: int
    center_mm: tuple[float, float]
    size_mm: float

    def __post_init__(self):
        if self.axis not in (0, 1, 2) or self.side not in (-1, 1):
            raise InvalidParameterError(f"FacePatch: axis must be 0, 1 or 2 and side -1 or +1, got "
                                        f"{self.axis!r}, {self.side!r}")
        if not (math.isfinite(self.size_mm) and self.size_mm > 0):
            raise InvalidParameterError(f"FacePatch.size_mm must be > 0 mm, got {self.size_mm!r}")

    @property
    def in_plane(self) -> tuple[int, int]:
        return tuple(a for a in range(3) if a != self.axis)


@dataclass(frozen=True, slots=True, kw_only=True)
class GridSolid:
    """An assembled tensor-grid solid: node lines, material elements and the stiffness matrix."""

    lines: tuple            #: (xs, ys, zs) element edges. [mm]
    material: np.ndarray    #: (nex, ney, nez) bool, element is material. [-]
    K: scipy.sparse.csr_matrix   #: stiffness over all grid DOFs. [N/mm]
    fixed: np.ndarray       #: clamped DOFs and DOFs of nodes no element uses. [-]
    youngs_modulus_MPa: float
    poisson_ratio: float

    @property
    def node_shape(self) -> tuple[int, int, int]:
        return tuple(2 * (v.size - 1) + 1 for v in self.lines)

    @property
    def n_dofs(self) -> int:
        return 3 * int(np.prod(self.node_shape))

    @property
    def free(self) -> np.ndarray:
        return np.setdiff1d(np.arange(self.n_dofs), self.fixed)

    def node_index(self, ix, iy, iz):
        Nx, Ny, Nz = self.node_shape
        return (np.asarray(ix) * Ny + np.asarray(iy)) * Nz + np.asarray(iz)


def box_material(lines, boxes, cuts=()) -> np.ndarray:
    """(nex, ney, nez) bool: the element's centre lies strictly inside a box and in no cut. [-]"""
    cx, cy, cz = (0.5 * (v[1:] + v[:-1]) for v in lines)
    X, Y, Z = np.meshgrid(cx, cy, cz, indexing="ij")

    def inside(group):
        hit = np.zeros(X.shape, dtype=bool)
        for lo, hi in group:
            hit |= (X > lo[0]) & (X < hi[0]) & (Y > lo[1]) & (Y < hi[1]) & (Z > lo[2]) & (Z < hi[2])
        return hit

    return inside(boxes) & ~inside(cuts)


def _element_nodes(material: np.ndarray):
    """Global quadratic-node numbers (elements, 27) of the material elements, and their (I, J, K)."""
    I, J, K = np.nonzero(material)
    nex, ney, nez = material.shape
    Ny, Nz = 2 * ney + 1, 2 * nez + 1
    a = np.arange(3)
    node = (((2 * I[:, None, None, None] + a[None, :, None, None]) * Ny
             + 2 * J[:, None, None, None] + a[None, None, :, None]) * Nz
            + 2 * K[:, None, None, None] + a[None, None, None, :]).reshape(-1, 27)
    return node, (I, J, K)


def _size_classes(lines, IJK):
    """Distinct element sizes (classes, 3) and each element's class. [mm]"""
    hx, hy, hz = (np.diff(v)[i] for v, i in zip(lines, IJK))
    classes, inverse = np.unique(np.round(np.column_stack([hx, hy, hz]), 9), axis=0, return_inverse=True)
    return classes, inverse.reshape(-1)


def _clamp_nodes(lines, used: np.ndarray, clamps) -> list:
    """Node numbers of the material nodes inside each clamp box (closed). [-]"""
    Nx, Ny, Nz = (2 * v.size - 1 for v in lines)
    gx, gy, gz = (_quadratic_nodes(v) for v in lines)
    out = []
    for c_lo, c_hi in clamps:
        sel = [np.flatnonzero((g >= l - 1e-9) & (g <= h + 1e-9)) for g, l, h in zip((gx, gy, gz), c_lo, c_hi)]
        if any(s.size == 0 for s in sel):
            continue
        ids = ((sel[0][:, None, None] * Ny + sel[1][None, :, None]) * Nz + sel[2][None, None, :]).reshape(-1)
        ids = ids[used[ids]]
        if ids.size == 0:
            raise InvalidParameterError(f"clamp box {list(c_lo)} .. {list(c_hi)} mm touches no material node")
        out.append(ids)
    return out


def assemble_grid(lines, material: np.ndarray, *, youngs_modulus_MPa: float, poisson_ratio: float,
                  clamps=()) -> GridSolid:
    """Stiffness of the material elements of a tensor grid; clamp boxes fix every material node inside them.

    Parameters
    ----------
    lines : (xs, ys, zs)
        Element edges along x, y, z (increasing). [mm]
    material : ndarray (nex, ney, nez) of bool
        Which elements are material (:func:`box_material`). [-]
    youngs_modulus_MPa, poisson_ratio : float
        Isotropic material. [MPa], [-]
    clamps : sequence of ((x0, y0, z0), (x1, y1, z1))
        Every material node inside one of these boxes (closed) is fixed in x, y and z. [mm]
    """
    lines = tuple(np.asarray(v, dtype=float) for v in lines)
    node, IJK = _element_nodes(material)
    Nx, Ny, Nz = (2 * v.size - 1 for v in lines)
    n = 3 * Nx * Ny * Nz
    dofs = (3 * node[:, :, None] + np.arange(3)[None, None, :]).reshape(-1, 81)
    classes, inverse = _size_classes(lines, IJK)
    blocks = np.stack([hex27_stiffness(*c, youngs_modulus_MPa, poisson_ratio) for c in classes])
    rows = np.repeat(dofs, 81, axis=1).reshape(-1)
    cols = np.tile(dofs, (1, 81)).reshape(-1)
    Kg = scipy.sparse.csr_matrix((blocks[inverse].reshape(-1), (rows, cols)), shape=(n, n))
    used = np.zeros(Nx * Ny * Nz, dtype=bool)
    used[node.reshape(-1)] = True
    fixed_nodes = [np.flatnonzero(~used)] + _clamp_nodes(lines, used, clamps)
    fixed = np.unique((3 * np.concatenate(fixed_nodes)[:, None] + np.arange(3)[None, :]).reshape(-1))
    return GridSolid(lines=lines, material=material, K=Kg, fixed=fixed,
                     youngs_modulus_MPa=float(youngs_modulus_MPa), poisson_ratio=float(poisson_ratio))


def build_grid_solid(boxes, cuts, *, youngs_modulus_MPa: float, poisson_ratio: float, element_mm: float,
                     z_lines=(), xy_lines=((), ()), clamps=()) -> GridSolid:
    """Mesh and assemble a union of boxes minus cuts.

    Parameters
    ----------
    boxes, cuts : sequence of ((x0, y0, z0), (x1, y1, z1))
        Material boxes and the boxes cut from them. [mm]
    youngs_modulus_MPa, poisson_ratio : float
        Isotropic material. [MPa], [-]
    element_mm : float
        Largest in-plane (x, y) element edge. [mm]
    z_lines : sequence of float
        Extra z grid lines (e.g. to split tall walls); z gaps are not split otherwise. [mm]
    xy_lines : (sequence, sequence)
        Extra x and y grid lines (e.g. refinement around load points). [mm]
    clamps : sequence of ((x0, y0, z0), (x1, y1, z1))
        Every material node inside one of these boxes (closed) is fixed in x, y and z. [mm]
    """
    if not (math.isfinite(element_mm) and element_mm > 0):
        raise InvalidParameterError(f"element_mm must be > 0 mm, got {element_mm!r}")
    every = list(boxes) + list(cuts)
    lo = np.min([b[0] for b in boxes], axis=0)
    hi = np.max([b[1] for b in boxes], axis=0)
    faces = [np.array([c[k][a] for c in every for k in (0, 1)]) for a in range(3)]
    xs = grid_axis(lo[0], hi[0], element_mm, np.concatenate([faces[0], xy_lines[0]]))
    ys = grid_axis(lo[1], hi[1], element_mm, np.concatenate([faces[1], xy_lines[1]]))
    zs = grid_axis(lo[2], hi[2], np.inf, np.concatenate([faces[2], np.asarray(z_lines, dtype=float)]))
    solid = assemble_grid((xs, ys, zs), box_material((xs, ys, zs), boxes, cuts), youngs_modulus_MPa=youngs_modulus_MPa,
                          poisson_ratio=poisson_ratio, clamps=clamps)
    if solid.n_dofs - solid.fixed.size > MAX_GRID_DOFS:
        raise InvalidParameterError(f"grid solid: {solid.n_dofs - solid.fixed.size} free DOFs, more than "
                                    f"{MAX_GRID_DOFS}; use a larger element_mm")
    return solid


def _quadratic_nodes(v: np.ndarray) -> np.ndarray:
    """Coordinates of the quadratic node lines (element edges and mid-points). [mm]"""
    out = np.empty(2 * v.size - 1)
    out[0::2] = v
    out[1::2] = 0.5 * (v[:-1] + v[1:])
    return out


def _face_quadrature(solid: GridSolid, patch: FacePatch):
    """Quadrature of the patch: (nodes (q, 9), shape values (q, 9), weights (q,)) on the material face."""
    lines = solid.lines
    n_ax = lines[patch.axis]
    hit = np.flatnonzero(np.abs(n_ax - patch.at_mm) < 1e-6)
    if hit.size == 0:
        raise InvalidParameterError(f"no grid face at {'xyz'[patch.axis]} = {patch.at_mm:g} mm")
    k_line = int(hit[0])
    k_el = k_line if patch.side > 0 else k_line - 1
    if not 0 <= k_el < n_ax.size - 1:
        raise InvalidParameterError(f"no material on side {patch.side:+d} of {'xyz'[patch.axis]} = {patch.at_mm:g} mm")
    end = 0 if patch.side > 0 else 2            # the element's node layer on the face
    p0, p1 = patch.in_plane
    half = patch.size_mm / 2
    pieces = []
    for a, c in zip((p0, p1), patch.center_mm):
        v = lines[a]
        lo_, hi_ = c - half, c + half
        if lo_ < v[0] - 1e-9 or hi_ > v[-1] + 1e-9:
            raise InvalidParameterError(f"load patch of {patch.size_mm:g} mm at {'xyz'[a]} = {c:g} mm leaves the part")
        cuts = np.unique(np.concatenate([[lo_, hi_], v[(v > lo_) & (v < hi_)]]))
        seg_lo, seg_hi = cuts[:-1], cuts[1:]
        el = np.clip(np.searchsorted(v, 0.5 * (seg_lo + seg_hi)) - 1, 0, v.size - 2)
        # Gauss points of every segment, their element and local coordinate
        pts = seg_lo[:, None] + _GX[None, :] * (seg_hi - seg_lo)[:, None]
        wts = _GW[None, :] * (seg_hi - seg_lo)[:, None]
        xi = (pts - v[el][:, None]) / (v[el + 1] - v[el])[:, None]
        pieces.append((np.repeat(el, 3), xi.reshape(-1), wts.reshape(-1)))
    (e0, x0, w0), (e1, x1, w1) = pieces
    E0, E1 = np.meshgrid(e0, e1, indexing="ij")
    X0, X1 = np.meshgrid(x0, x1, indexing="ij")
    W = np.outer(w0, w1).reshape(-1)
    E0, E1, X0, X1 = (a.reshape(-1) for a in (E0, E1, X0, X1))
    idx = [None, None, None]
    idx[patch.axis], idx[p0], idx[p1] = np.full(E0.size, k_el), E0, E1
    if not np.all(solid.material[idx[0], idx[1], idx[2]]):
        raise InvalidParameterError(f"load patch at {'xyz'[p0]}, {'xyz'[p1]} = {patch.center_mm} mm on "
                                    f"{'xyz'[patch.axis]} = {patch.at_mm:g} mm is not all on material")
    l0, _ = _lagrange2(X0)
    l1, _ = _lagrange2(X1)
    shape = (l0[:, :, None] * l1[:, None, :]).reshape(-1, 9)
    a = np.arange(3)
    q_idx = [None, None, None]
    q_idx[patch.axis] = np.full((E0.size, 3, 3), 2 * k_el + end)
    q_idx[p0] = np.broadcast_to((2 * E0[:, None] + a[None, :])[:, :, None], (E0.size, 3, 3))
    q_idx[p1] = np.broadcast_to((2 * E1[:, None] + a[None, :])[:, None, :], (E0.size, 3, 3))
    nodes = solid.node_index(*q_idx).reshape(-1, 9)
    return nodes, shape, W


def patch_vector(solid: GridSolid, patch: FacePatch) -> np.ndarray:
    """Consistent nodal forces of 1 N uniform pressure over the patch, normal to the face, pointing into the material. [N]"""
    nodes, shape, w = _face_quadrature(solid, patch)
    area = w.sum()
    f = np.zeros(solid.n_dofs)
    np.add.at(f, 3 * nodes + patch.axis, patch.side * shape * (w / area)[:, None])
    return f


def spring_bed_matrix(solid: GridSolid, patch: FacePatch, stiffness_N_per_mm3: float) -> scipy.sparse.csr_matrix:
    """Winkler bed on the patch: k_a ∫ N_i N_j dA on the face-normal displacement. [N/mm]"""
    if not (math.isfinite(stiffness_N_per_mm3) and stiffness_N_per_mm3 >= 0):
        raise InvalidParameterError(f"pad stiffness must be >= 0 N/mm^3, got {stiffness_N_per_mm3!r}")
    nodes, shape, w = _face_quadrature(solid, patch)
    d = 3 * nodes + patch.axis
    vals = stiffness_N_per_mm3 * w[:, None, None] * shape[:, :, None] * shape[:, None, :]
    rows = np.broadcast_to(d[:, :, None], vals.shape).reshape(-1)
    cols = np.broadcast_to(d[:, None, :], vals.shape).reshape(-1)
    return scipy.sparse.csr_matrix((vals.reshape(-1), (rows, cols)), shape=(solid.n_dofs, solid.n_dofs))


class Factorization:
    """K (+ extra) factorised once on the free DOFs (:func:`structure.fem.factorise`); ``solve(F)`` takes
    full-length loads (columns) and returns free-DOF displacements."""

    def __init__(self, solid: GridSolid, extra=None):
        self.free = solid.free
        K = solid.K if extra is None else solid.K + extra
        self.matrix = K[self.free][:, self.free].tocsr()
        self._solver = _factorise(self.matrix)
        self.solver_name = self._solver.name

    def solve(self, F: np.ndarray) -> np.ndarray:
        """Displacements on the free DOFs for full-length load vector(s) F. [mm]"""
        return self._solver.solve(np.ascontiguousarray(F[self.free], dtype=float))


def factorize(solid: GridSolid, extra=None) -> Factorization:
    """Factorise K (+ extra, e.g. a pad's spring bed) once on the free DOFs."""
    return Factorization(solid, extra)


def _hex27_mass_scalar(hx: float, hy: float, hz: float) -> np.ndarray:
    """Consistent scalar mass of a box hex27 per unit density, 3x3x3 Gauss (exact for the quadratics' product: 5th order). [mm^3]"""
    l, _ = _lagrange2(_GX)
    N = np.einsum("pa,qb,rc->pqrabc", l, l, l).reshape(27, 27)        # (qp, node)
    w = np.einsum("p,q,r->pqr", _GW, _GW, _GW).reshape(27) * hx * hy * hz
    return np.einsum("q,qa,qb->ab", w, N, N)


def mass_matrix(solid: GridSolid, density_t_per_mm3: float) -> scipy.sparse.csr_matrix:
    """Consistent mass matrix over all grid DOFs. [t]"""
    node, IJK = _element_nodes(solid.material)
    classes, inverse = _size_classes(solid.lines, IJK)
    blocks = np.stack([density_t_per_mm3 * _hex27_mass_scalar(*c) for c in classes])[inverse]
    rows, cols, vals = [], [], []
    for d in range(3):   # the same scalar block on each displacement component
        dofs = 3 * node + d
        rows.append(np.repeat(dofs, 27, axis=1).reshape(-1))
        cols.append(np.tile(dofs, (1, 27)).reshape(-1))
        vals.append(blocks.reshape(-1))
    n = solid.n_dofs
    return scipy.sparse.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n))
