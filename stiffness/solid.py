"""Independent check of the plate: a 3-D solid finite-element model of the wall (reference, not the default).

Linear elasticity on a tensor grid of 27-node triquadratic hexahedra (the
element scikit-fem calls ``ElementHex2``; the tests check our element matrix
against scikit-fem's on one element). Quadratic in every direction, one or
two elements through the thickness bend without locking. We assemble it
ourselves, vectorised, because scikit-fem's general ``Basis`` takes tens of
seconds per few thousand Hex2 elements on this machine; on a tensor grid
every element is a box, so one element matrix per distinct (hx, hy, hz)
serves all elements of that size.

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
import scipy.sparse
import scipy.sparse.linalg

from stiffness.maps import Wall
from stiffness.thickness import Pocket
from thinwall_base.errors import InvalidParameterError

__all__ = ["SolidModel", "solid_stiffness_N_per_mm", "hex27_stiffness", "MAX_SOLID_DOFS"]

#: Refuse solid meshes beyond this many DOFs (direct sparse solve). [-]
MAX_SOLID_DOFS = 300_000
#: Mesh lines closer than this are merged (a patch edge next to a grid line). [mm]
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
    nex, ney, nez = xs.size - 1, ys.size - 1, zs.size - 1
    # element centres and the elements a pocket removes
    cx, cy, cz = 0.5 * (xs[1:] + xs[:-1]), 0.5 * (ys[1:] + ys[:-1]), 0.5 * (zs[1:] + zs[:-1])
    I, J, K = np.meshgrid(np.arange(nex), np.arange(ney), np.arange(nez), indexing="ij")
    I, J, K = I.reshape(-1), J.reshape(-1), K.reshape(-1)
    keep = np.ones(I.size, dtype=bool)
    for p in model.pockets:
        keep &= ~((cx[I] > p.x_mm[0]) & (cx[I] < p.x_mm[1]) & (cy[J] > p.y_mm[0]) & (cy[J] < p.y_mm[1])
                  & (cz[K] < t - p.floor_mm))
    I, J, K = I[keep], J[keep], K[keep]
    # quadratic node grid: (2 nex + 1) x (2 ney + 1) x (2 nez + 1); z fastest, x slowest
    Nx, Ny, Nz = 2 * nex + 1, 2 * ney + 1, 2 * nez + 1
    a = np.arange(3)
    node = (((2 * I[:, None, None, None] + a[None, :, None, None]) * Ny
             + 2 * J[:, None, None, None] + a[None, None, :, None]) * Nz
            + 2 * K[:, None, None, None] + a[None, None, None, :]).reshape(-1, 27)
    dofs = (3 * node[:, :, None] + np.arange(3)[None, None, :]).reshape(-1, 81)
    n = 3 * Nx * Ny * Nz
    if n > MAX_SOLID_DOFS:
        raise InvalidParameterError(f"solid model: {n} DOFs, more than {MAX_SOLID_DOFS}; use a coarser mesh_size_mm")
    hx, hy, hz = np.diff(xs)[I], np.diff(ys)[J], np.diff(zs)[K]
    key = np.round(np.column_stack([hx, hy, hz]) / h, 9)
    classes, inverse = np.unique(key, axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    ke = np.empty((I.size, 81, 81))
    for g in range(classes.shape[0]):
        sel = inverse == g
        i0 = np.flatnonzero(sel)[0]
        ke[sel] = hex27_stiffness(hx[i0], hy[i0], hz[i0], wall.youngs_modulus_MPa, wall.poisson_ratio)
    rows = np.repeat(dofs, 81, axis=1).reshape(-1)
    cols = np.tile(dofs, (1, 81)).reshape(-1)
    Kg = scipy.sparse.csr_matrix((ke.reshape(-1), (rows, cols)), shape=(n, n))
    t_assembly = time.perf_counter() - t0
    # fixed: clamped faces, and nodes of no element (inside a pocket)
    used = np.zeros(Nx * Ny * Nz, dtype=bool)
    used[node.reshape(-1)] = True
    ix, iy = np.meshgrid(np.arange(Nx), np.arange(Ny), indexing="ij")
    fixed_nodes = [np.flatnonzero(~used)]
    face = {"left": np.arange(Ny * Nz), "right": (Nx - 1) * Ny * Nz + np.arange(Ny * Nz),
            "bottom": ((np.arange(Nx)[:, None] * Ny) * Nz + np.arange(Nz)[None, :]).reshape(-1)}
    for edge in wall.clamped:
        fixed_nodes.append(face[edge])
    fixed = np.unique((3 * np.concatenate(fixed_nodes)[:, None] + np.arange(3)[None, :]).reshape(-1))
    free = np.setdiff1d(np.arange(n), fixed)
    F = _patch_loads(xs, ys, Nx, Ny, Nz, x, y, c, n)
    Kf = Kg[free][:, free].tocsc()
    lu = scipy.sparse.linalg.splu(Kf, permc_spec="MMD_AT_PLUS_A")
    t_factor = time.perf_counter() - t0 - t_assembly
    Ff = F[free]
    U = lu.solve(Ff)
    compliance = np.einsum("ij,ij->j", Ff, U)
    k = (1.0 / compliance).reshape(shape)
    if not return_info:
        return k
    return k, {"elements": int(I.size), "dofs": int(free.size), "mesh_size_mm": h, "layers": model.layers,
               "patch_mm": 2 * c, "assembly_s": t_assembly, "factor_s": t_factor,
               "total_s": time.perf_counter() - t0}


def _patch_loads(xs, ys, Nx, Ny, Nz, x, y, c, n) -> np.ndarray:
    """Consistent nodal z-forces of a 1 N uniform pressure on each front-face patch, (n, points). [N]"""
    # quadratic Lagrange weights of an interval: int l_a = (1/6, 2/3, 1/6) h
    wq = np.array([1 / 6, 2 / 3, 1 / 6])
    F = np.zeros((n, x.size))
    for p in range(x.size):
        ei = np.flatnonzero((xs[:-1] >= x[p] - c - _MERGE_MM) & (xs[1:] <= x[p] + c + _MERGE_MM))
        ej = np.flatnonzero((ys[:-1] >= y[p] - c - _MERGE_MM) & (ys[1:] <= y[p] + c + _MERGE_MM))
        hx, hy = np.diff(xs)[ei], np.diff(ys)[ej]
        area = hx.sum() * hy.sum()
        # nodes (2i + a, 2j + b, top) with weight wq[a] hx wq[b] hy / area
        nx_ = (2 * ei[:, None] + np.arange(3)[None, :]).reshape(-1)
        ny_ = (2 * ej[:, None] + np.arange(3)[None, :]).reshape(-1)
        wx = (wq[None, :] * hx[:, None]).reshape(-1)
        wy = (wq[None, :] * hy[:, None]).reshape(-1)
        nodes = ((nx_[:, None] * Ny + ny_[None, :]) * Nz + (Nz - 1)).reshape(-1)
        np.add.at(F[:, p], 3 * nodes + 2, (wx[:, None] * wy[None, :]).reshape(-1) / area)
    return F
