"""Kirchhoff plate finite-element model of the wall (any size; clamped along the bottom and/or side edges).

Element: the Bogner–Fox–Schmit (BFS) rectangle — bicubic Hermite, DOFs
(w, w_x, w_y, w_xy) at each node, C1-conforming on a rectangular grid, so
the bending energy is exact for the element space and a point value of w is
well defined. We chose a Kirchhoff element because

* a Kirchhoff plate has a finite deflection under a point load (its Green
  function behaves as r^2 log r), so the stiffness at a point is simply
  force / deflection at the point under a unit point force there — no
  contact patch is needed (a Mindlin plate's deflection under a point load
  is logarithmically infinite);
* it matches the Euler–Bernoulli beam of the thesis (no shear strain), which
  the "wide plate under a line load approaches the beam" check relies on;
* on the wall's rectangle BFS is conforming and converges fast (the point
  stiffness changes well below 1 % between 5 mm and 2.5 mm elements).

What it leaves out: transverse shear. For t/H = 9.5/101.6 the shear
compliance of a cantilever strip is about 0.7 % of the bending compliance
at the top edge and grows towards the clamp (~15 % at 20 mm above it), so
near the clamp this model (like the beam) is too stiff.

scikit-fem ships this element (``ElementQuadBFS``), but as a "global"
element whose basis is recomputed per element (about 6 s per 1000
elements), far too slow for 30 000 DOFs. On the tensor grid of the wall all
elements share one reference element, so we assemble it directly and
vectorized (the tests check our matrices against scikit-fem's on a coarse
mesh). Thickness enters at the quadrature points, D = E t^3 / (12 (1 - nu^2)).

Boundary conditions: every edge in ``wall.clamped`` ("bottom" Yw = -height,
"left" Xw = -length, "right" Xw = 0) is clamped (w = w_x = w_y = w_xy = 0 at
its nodes); the bottom edge may instead be elastic — a rotational spring per
unit length k_theta(x) [N·mm/rad per mm] and/or a translational spring per
unit length k_w(x) [N/mm per mm]; the other edges are free (natural
conditions). The top edge (Yw = 0) is always free: it is the machined edge.

Thickness steps (pockets). The grid is a tensor grid: uniform at
``mesh_size_mm``, with a mesh line through every break line of the thickness
field (``ThicknessField.breaks_x_mm/breaks_y_mm``: the pocket edges of
:func:`stiffness.thickness.pocketed_thickness`); a uniform node closer than
0.35 element to a break line is moved onto it rather than kept. So no element
straddles a pocket edge: the jump of D = E t^3/12(1-nu^2), and of w'' with
it, falls on element boundaries, where the C1 element allows it. Without
that, a misaligned pocket converges slowly (the bicubic w cannot kink inside
an element; measured +4 % at 5 mm, +1.7 % at 1.25 mm on a 2 mm pocket of a
5 mm wall). For thickness fields without break lines (STL ray casting) each
element of a non-uniform field is integrated with a composite Gauss rule
(``quadrature_subdivisions``^2 sub-cells of 4 x 4 points), so a step is at
least located to 1/16 of an element. A uniform wall keeps the plain 4 x 4 rule
(exact there) and the uniform grid.

Solver: the free-DOF stiffness is banded (nodes numbered along the short
side, bandwidth ~ 4·(ny+2)); one banded Cholesky factorization K = U^T U
serves any number of points, since the compliance at a point with load
vector b is b^T K^-1 b = |U^-T b|^2: one forward substitution per point,
done in blocks with dense level-3 kernels.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg
import scipy.sparse

from stiffness._blas import blas_threads
from stiffness.maps import StiffnessMap, Wall
from stiffness.thickness import ThicknessField
from thinwall_base.errors import InvalidParameterError

__all__ = ["PlateModel", "PlateSystem", "PlateStiffnessMap", "assemble_plate", "plate_map",
           "hermite_1d", "top_edge_line_stiffness", "edge_line_stiffness", "bottom_edge_spring_matrix", "DEFAULT_PLATE_MESH_MM", "MAX_PLATE_DOFS"]

#: Default plate element size: 50 x 21 elements, ~4500 DOFs, point stiffness converged to ~0.1 %. [mm]
DEFAULT_PLATE_MESH_MM = 5.0
#: Refuse meshes beyond this many DOFs (memory of the banded factor). [-]
MAX_PLATE_DOFS = 400_000
#: Gauss–Legendre points per direction (exact for the constant-thickness bicubic energy). [-]
_GAUSS_POINTS = 4
#: Sub-cells per direction of the composite rule used for a non-uniform thickness field. [-]
DEFAULT_QUADRATURE_SUBDIVISIONS = 4
#: BLAS threads for the dense kernels (see stiffness._blas; None = the library default). [-]
BLAS_THREADS = 1
#: Columns per block of the forward substitution. [-]
_RHS_CHUNK = 256

_G_XI, _G_W = np.polynomial.legendre.leggauss(_GAUSS_POINTS)
_G_XI = 0.5 * (_G_XI + 1.0)
_G_W = 0.5 * _G_W


def hermite_1d(xi, h):
    """Cubic Hermite functions on an interval of length h, and their x-derivatives.

    Parameters
    ----------
    xi : array_like
        Local coordinate in [0, 1]. [-]
    h : float or array_like
        Interval length. [mm]

    Returns
    -------
    H, dH, ddH : ndarray, shape (..., 4)
        Values, first and second derivatives w.r.t. x of the functions for
        (value at 0, slope at 0, value at 1, slope at 1). [-, mm; 1/mm, -; 1/mm^2, 1/mm]
    """
    xi = np.asarray(xi, dtype=float)
    h = np.broadcast_to(np.asarray(h, dtype=float), xi.shape)
    H = np.stack([1 - 3 * xi**2 + 2 * xi**3, h * (xi - 2 * xi**2 + xi**3),
                  3 * xi**2 - 2 * xi**3, h * (-xi**2 + xi**3)], axis=-1)
    dH = np.stack([(-6 * xi + 6 * xi**2) / h, 1 - 4 * xi + 3 * xi**2,
                   (6 * xi - 6 * xi**2) / h, -2 * xi + 3 * xi**2], axis=-1)
    ddH = np.stack([(-6 + 12 * xi) / h**2, (-4 + 6 * xi) / h,
                    (6 - 12 * xi) / h**2, (-2 + 6 * xi) / h], axis=-1)
    return H, dH, ddH


EdgeSpring = float | Callable[[np.ndarray], np.ndarray] | None


@dataclass(frozen=True, slots=True, kw_only=True)
class PlateModel:
    """Kirchhoff plate model of the wall.

    Parameters
    ----------
    wall : Wall
        Dimensions and material. [-]
    mesh_size_mm : float
        Target element size; the grid has ceil(length/size) x ceil(height/size) elements. [mm]
    thickness : ThicknessField or None
        Thickness over the wall; None = ``wall.thickness_mm`` everywhere. [mm]
    base_rotation_stiffness_N_per_rad : float, callable or None
        Rotational spring per unit length along the bottom edge, k_theta(x) (a callable
        takes x [mm] and returns N·mm/rad per mm); None = clamped rotation. [N/rad]
    base_translation_stiffness_N_per_mm2 : float, callable or None
        Translational spring per unit length along the bottom edge, k_w(x); None = no
        translation. [N/mm per mm]
    quadrature_subdivisions : int or None
        Sub-cells per direction of the composite quadrature of each element; None = 1 for a
        uniform wall or a field with break lines (pockets), :data:`DEFAULT_QUADRATURE_SUBDIVISIONS`
        for another non-uniform thickness (STL). [-]

    The clamped edges are ``wall.clamped``; the base springs need "bottom" among them.
    """

    wall: Wall = field(default_factory=Wall)
    mesh_size_mm: float = DEFAULT_PLATE_MESH_MM
    thickness: ThicknessField | None = None
    base_rotation_stiffness_N_per_rad: EdgeSpring = None
    base_translation_stiffness_N_per_mm2: EdgeSpring = None
    quadrature_subdivisions: int | None = None

    def __post_init__(self):
        if not isinstance(self.wall, Wall):
            raise InvalidParameterError(f"PlateModel.wall must be a Wall, got {type(self.wall).__name__}")
        h = self.mesh_size_mm
        if not (isinstance(h, (int, float)) and math.isfinite(h) and h > 0):
            raise InvalidParameterError(f"PlateModel.mesh_size_mm must be > 0 mm, got {h!r}")
        if h > max(self.wall.length_mm, self.wall.height_mm):
            raise InvalidParameterError(
                f"PlateModel.mesh_size_mm must not exceed the wall size, got {h!r} mm")
        if self.thickness is not None and not isinstance(self.thickness, ThicknessField):
            raise InvalidParameterError(
                f"PlateModel.thickness must be a ThicknessField or None, got {type(self.thickness).__name__}")
        for name in ("base_rotation_stiffness_N_per_rad", "base_translation_stiffness_N_per_mm2"):
            value = getattr(self, name)
            if value is None or callable(value):
                continue
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise InvalidParameterError(
                    f"PlateModel.{name} must be > 0, a callable of x [mm], or None, got {value!r}")
        q = self.quadrature_subdivisions
        if q is not None and not (isinstance(q, (int, np.integer)) and 1 <= q <= 16):
            raise InvalidParameterError(f"PlateModel.quadrature_subdivisions must be an integer in [1, 16], got {q!r}")
        if "bottom" not in self.wall.clamped and not self.clamped:
            raise InvalidParameterError("PlateModel base springs act on the bottom edge, which this wall does not "
                                        f"clamp (clamped: {', '.join(self.wall.clamped)})")
        if self.n_dofs > MAX_PLATE_DOFS:
            raise InvalidParameterError(
                f"PlateModel.mesh_size_mm={h!r} mm gives {self.n_dofs} DOFs, more than {MAX_PLATE_DOFS}")

    @property
    def shape(self) -> tuple[int, int]:
        """Elements along the length and along the height. [-]"""
        x, y = _grid(self)
        return x.size - 1, y.size - 1

    @property
    def n_dofs(self) -> int:
        nx, ny = self.shape
        return 4 * (nx + 1) * (ny + 1)

    @property
    def clamped(self) -> bool:
        return self.base_rotation_stiffness_N_per_rad is None and self.base_translation_stiffness_N_per_mm2 is None

    @property
    def subdivisions(self) -> int:
        """Sub-cells per direction of the element quadrature actually used. [-]"""
        if self.quadrature_subdivisions is not None:
            return int(self.quadrature_subdivisions)
        t = self.thickness
        # a field with break lines is smooth between them (mesh lines sit on them): 4 x 4 Gauss suffices
        plain = t is None or t.is_uniform() or bool(t.breaks_x_mm or t.breaks_y_mm)
        return 1 if plain else DEFAULT_QUADRATURE_SUBDIVISIONS

    def thickness_at(self, x_mm, y_mm) -> np.ndarray:
        if self.thickness is None:
            return np.full(np.broadcast(x_mm, y_mm).shape, self.wall.thickness_mm)
        return self.thickness.at(x_mm, y_mm)


@dataclass(frozen=True, slots=True, kw_only=True)
class PlateSystem:
    """Assembled plate on its free DOFs: K [N/mm-consistent], M [t-consistent], grid and DOF maps."""

    stiffness: scipy.sparse.csr_matrix
    mass: scipy.sparse.csr_matrix
    free: np.ndarray            # global DOFs kept
    global_to_free: np.ndarray  # -1 for fixed DOFs
    x_nodes_mm: np.ndarray
    y_nodes_mm: np.ndarray


#: A uniform node closer than this fraction of an element to a break line is moved onto it. [-]
_SNAP_FRACTION = 0.35


def _grid(model: PlateModel):
    """Node positions along the length and the height: uniform plus the thickness field's break lines. [mm]"""
    breaks = ((), ()) if model.thickness is None else (model.thickness.breaks_x_mm, model.thickness.breaks_y_mm)
    return tuple(_axis_nodes(size, model.mesh_size_mm, b) for size, b in
                 ((model.wall.length_mm, breaks[0]), (model.wall.height_mm, breaks[1])))


def _axis_nodes(size: float, h: float, breaks) -> np.ndarray:
    n = max(1, math.ceil(size / h - 1e-9))
    u = np.linspace(-size, 0.0, n + 1)
    b = np.asarray(breaks, dtype=float)
    b = np.unique(b[(b > -size + 1e-9 * size) & (b < -1e-9 * size)])
    if b.size == 0:
        return u
    step = size / n
    near = np.min(np.abs(u[1:-1, None] - b[None, :]), axis=1) < _SNAP_FRACTION * step
    nodes = np.unique(np.concatenate(([u[0]], u[1:-1][~near], b, [u[-1]])))
    return nodes[np.concatenate(([True], np.diff(nodes) > 1e-9 * size))]


def _element_dofs(nx: int, ny: int) -> np.ndarray:
    """Global DOFs of each element (e = i*ny + j), local order 4*a + b. Shape (ne, 16)."""
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    return _dofs_of_elements(i.reshape(-1), j.reshape(-1), ny)


def _dofs_of_elements(i: np.ndarray, j: np.ndarray, ny: int) -> np.ndarray:
    """Global DOFs of the elements (i, j) of a grid with ``ny`` elements along y. Shape (m, 16)."""
    a = np.arange(4)
    ni = i[:, None, None] + (a // 2)[None, :, None]          # x node of local (a, b)
    nj = j[:, None, None] + (a // 2)[None, None, :]          # y node
    kind = (a % 2)[None, :, None] + 2 * (a % 2)[None, None, :]
    return (4 * (ni * (ny + 1) + nj) + kind).reshape(len(i), 16)


def _quadrature_1d(subdivisions: int = 1):
    """Composite Gauss rule on [0, 1]: ``subdivisions`` sub-intervals of 4 points. [-]"""
    k = np.arange(subdivisions)[:, None]
    return ((k + _G_XI[None, :]) / subdivisions).reshape(-1), np.tile(_G_W / subdivisions, subdivisions)


def _reference_operators(hx: float, hy: float, nu: float, subdivisions: int = 1):
    """Per-quadrature-point element energy and mass operators (nq, 16, 16), weights included."""
    xi, wq = _quadrature_1d(subdivisions)
    Hx, dHx, ddHx = hermite_1d(xi, hx)
    Hy, dHy, ddHy = hermite_1d(xi, hy)
    # qp index p*nq1 + q <-> (xi_p, eta_q); basis index a*4+b
    prod = lambda fx, fy: np.einsum("pa,qb->pqab", fx, fy).reshape(xi.size**2, 16)
    N, Bxx, Byy, Bxy = prod(Hx, Hy), prod(ddHx, Hy), prod(Hx, ddHy), prod(dHx, dHy)
    w = np.outer(wq, wq).reshape(-1) * hx * hy
    outer = lambda A, B: np.einsum("qi,qj->qij", A, B)
    energy = (outer(Bxx, Bxx) + outer(Byy, Byy) + nu * (outer(Bxx, Byy) + outer(Byy, Bxx))
              + 2.0 * (1.0 - nu) * outer(Bxy, Bxy))
    return energy * w[:, None, None], outer(N, N) * w[:, None, None]


def _edge_spring_matrix(spring: EdgeSpring, x_nodes: np.ndarray) -> np.ndarray:
    """Element matrices int k(x) Hx_a Hx_c dx along the bottom edge, shape (nx, 4, 4)."""
    hx = np.diff(x_nodes)[:, None]                                       # (nx, 1)
    xi = np.broadcast_to(_G_XI[None, :], (hx.size, _G_XI.size))
    H, _, _ = hermite_1d(xi, hx)                                         # (nx, nq, 4)
    xq = x_nodes[:-1, None] + _G_XI[None, :] * hx                      # (nx, nq)
    k = np.broadcast_to(np.asarray(spring(xq) if callable(spring) else spring, dtype=float), xq.shape)
    if not (np.all(np.isfinite(k)) and np.all(k > 0)):
        raise InvalidParameterError("PlateModel base spring must be finite and > 0 along the bottom edge")
    return np.einsum("eq,eq,eqa,eqc->eac", k, _G_W[None, :] * hx, H, H)


#: Bottom-edge DOFs a spring per unit length acts on: translation (w, w_x) or rotation about the edge
#: (w_y, w_xy); along the edge each pair is a 1D Hermite field in x.
_EDGE_KINDS = {"translation": (0, 1), "rotation": (2, 3)}


def _edge_spring(spring: EdgeSpring, x_nodes: np.ndarray, ny: int, kind: str, n: int,
                 dof_map: np.ndarray | None = None) -> scipy.sparse.csr_matrix:
    """Sparse (n x n) stiffness of a bottom-edge spring; ``dof_map`` maps global DOFs to the n (None: global)."""
    first, second = _EDGE_KINDS[kind]
    bottom = 4 * np.arange(x_nodes.size) * (ny + 1)                     # w DOF of the bottom nodes
    edge = np.stack([bottom[:-1] + first, bottom[:-1] + second, bottom[1:] + first, bottom[1:] + second], axis=1)
    if dof_map is not None:
        edge = dof_map[edge]
        if np.all(edge < 0):
            raise InvalidParameterError(f"bottom-edge {kind} DOFs are clamped in this plate system")
    ks = _edge_spring_matrix(spring, x_nodes).reshape(-1)
    rows, cols = np.repeat(edge, 4, axis=1).reshape(-1), np.tile(edge, (1, 4)).reshape(-1)
    keep = (rows >= 0) & (cols >= 0)   # corner nodes held by a side clamp: the spring adds nothing there
    return scipy.sparse.csr_matrix((ks[keep], (rows[keep], cols[keep])), shape=(n, n))


def bottom_edge_spring_matrix(model: PlateModel, system: PlateSystem, spring: EdgeSpring,
                              kind: str = "rotation") -> scipy.sparse.csr_matrix:
    """Stiffness of a spring per unit length along the bottom edge, on ``system``'s free DOFs.

    Parameters
    ----------
    model : PlateModel
        The model ``system`` was assembled from. [-]
    system : PlateSystem
        Assembled system; the spring's DOFs (w_y, w_xy for rotation; w, w_x for translation)
        must be free in it. [-]
    spring : float or callable
        k(x) [N/rad for rotation, N/mm per mm for translation]. [-]
    kind : {"rotation", "translation"}
        Which edge DOFs the spring acts on. [-]
    """
    return _edge_spring(spring, system.x_nodes_mm, model.shape[1], kind, system.free.size, system.global_to_free)


def assemble_plate(model: PlateModel) -> PlateSystem:
    """Assemble the plate's stiffness and consistent mass on the free DOFs (vectorized)."""
    x_nodes, y_nodes = _grid(model)
    nx, ny = x_nodes.size - 1, y_nodes.size - 1
    wall = model.wall
    sub = model.subdivisions
    xi, _ = _quadrature_1d(sub)
    # element sizes, grouped (a uniform grid has one size per direction: one reference element)
    hx_all, hy_all = np.diff(x_nodes), np.diff(y_nodes)
    hx_u, ix = _size_classes(hx_all)
    hy_u, iy = _size_classes(hy_all)
    ie, je = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    ie, je = ie.reshape(-1), je.reshape(-1)
    # thickness at every quadrature point of every element (e = i*ny + j)
    xq = x_nodes[ie][:, None] + np.repeat(xi, xi.size)[None, :] * hx_all[ie][:, None]
    yq = y_nodes[je][:, None] + np.tile(xi, xi.size)[None, :] * hy_all[je][:, None]
    t = model.thickness_at(xq, yq)
    D = wall.youngs_modulus_MPa * t**3 / (12.0 * (1.0 - wall.poisson_ratio**2))
    ke = np.empty((ie.size, 16, 16))
    me = np.empty((ie.size, 16, 16))
    group = ix[ie] * hy_u.size + iy[je]
    for g in np.unique(group):
        sel = group == g
        energy, mass = _reference_operators(hx_u[g // hy_u.size], hy_u[g % hy_u.size], wall.poisson_ratio, sub)
        ke[sel] = (D[sel] @ energy.reshape(energy.shape[0], -1)).reshape(-1, 16, 16)
        me[sel] = ((wall.density_t_per_mm3 * t[sel]) @ mass.reshape(mass.shape[0], -1)).reshape(-1, 16, 16)
    dofs = _element_dofs(nx, ny)
    rows = np.repeat(dofs, 16, axis=1).reshape(-1)
    cols = np.tile(dofs, (1, 16)).reshape(-1)
    n = model.n_dofs
    K = scipy.sparse.csr_matrix((ke.reshape(-1), (rows, cols)), shape=(n, n))
    M = scipy.sparse.csr_matrix((me.reshape(-1), (rows, cols)), shape=(n, n))
    bottom = 4 * np.arange(nx + 1) * (ny + 1)                           # w DOF of bottom nodes
    fixed = []
    if "bottom" in wall.clamped:
        for kind, spring in (("translation", model.base_translation_stiffness_N_per_mm2),
                             ("rotation", model.base_rotation_stiffness_N_per_rad)):
            if spring is None:   # no spring: those edge DOFs are clamped
                fixed.extend((bottom[:, None] + np.array(_EDGE_KINDS[kind])[None, :]).reshape(-1))
            else:
                K = K + _edge_spring(spring, x_nodes, ny, kind, n)
    for edge, i in (("left", 0), ("right", nx)):
        if edge in wall.clamped:   # all four DOFs of the edge's nodes
            fixed.extend((4 * (i * (ny + 1) + np.arange(ny + 1))[:, None] + np.arange(4)[None, :]).reshape(-1))
    free = np.setdiff1d(np.arange(n), np.asarray(fixed, dtype=int))
    g2f = np.full(n, -1)
    g2f[free] = np.arange(free.size)
    K = K[free][:, free].tocsr()
    M = M[free][:, free].tocsr()
    for arr in (free, g2f, x_nodes, y_nodes):
        arr.flags.writeable = False
    return PlateSystem(stiffness=K, mass=M, free=free, global_to_free=g2f, x_nodes_mm=x_nodes, y_nodes_mm=y_nodes)


def _size_classes(h: np.ndarray):
    """Distinct element sizes (equal to 1e-9 relative) and each element's class index. [mm], [-]"""
    key = np.round(h / h.max(), 9)
    _, first, inverse = np.unique(key, return_index=True, return_inverse=True)
    return h[first], inverse.reshape(-1)


class _BandedCholesky:
    """K = U^T U in LAPACK upper band storage; blocked forward/backward substitution."""

    def __init__(self, K: scipy.sparse.csr_matrix):
        coo = K.tocoo()
        upper = coo.col >= coo.row
        r, c, v = coo.row[upper], coo.col[upper], coo.data[upper]
        self.n = K.shape[0]
        self.bandwidth = b = int(np.max(c - r)) if r.size else 0
        ab = np.zeros((b + 1, self.n))
        np.add.at(ab, (b + r - c, c), v)
        try:
            with blas_threads(BLAS_THREADS):
                self.ab = scipy.linalg.cholesky_banded(ab, lower=False, overwrite_ab=True, check_finite=False)
        except np.linalg.LinAlgError as exc:
            raise InvalidParameterError(f"plate stiffness matrix is not positive definite ({exc}); "
                                        f"check the boundary conditions and thickness") from None
        self.block = max(b, 64)

    def _dense(self, rows: slice, cols: slice) -> np.ndarray:
        """Dense block U[rows, cols] from the band storage."""
        i = np.arange(rows.start, rows.stop)[:, None]
        j = np.arange(cols.start, cols.stop)[None, :]
        d = self.bandwidth + i - j
        ok = (d >= 0) & (d <= self.bandwidth)
        out = np.zeros(ok.shape)
        out[ok] = self.ab[d[ok], np.broadcast_to(j, ok.shape)[ok]]
        return out

    def forward(self, B: np.ndarray, start: int = 0) -> np.ndarray:
        """Solve U^T Y = B, given that B is zero above row ``start``."""
        with blas_threads(BLAS_THREADS):
            return self._forward(B, start)

    def _forward(self, B: np.ndarray, start: int) -> np.ndarray:
        Y = np.zeros_like(B)
        s, b = self.block, self.bandwidth
        r0 = (start // s) * s
        while r0 < self.n:
            r1 = min(self.n, r0 + s)
            rhs = B[r0:r1].copy()
            p0 = max(0, r0 - b)
            if p0 < r0:
                rhs -= self._dense(slice(p0, r0), slice(r0, r1)).T @ Y[p0:r0]
            Y[r0:r1] = scipy.linalg.solve_triangular(self._dense(slice(r0, r1), slice(r0, r1)), rhs,
                                                     trans="T", lower=False, check_finite=False)
            r0 = r1
        return Y

    def solve(self, B: np.ndarray) -> np.ndarray:
        """Solve K X = B (any number of columns)."""
        with blas_threads(BLAS_THREADS):
            return scipy.linalg.cho_solve_banded((self.ab, False), B, check_finite=False)


class PlateStiffnessMap(StiffnessMap):
    """Point stiffness of the Kirchhoff plate: unit point force, deflection at the same point. [N/mm]

    The stiffness is 1 / (b^T K^-1 b) with b the point-evaluation vector of w at the
    point (force and deflection normal to the wall, Zw). One factorization at
    construction serves every query. On a rigidly clamped bottom edge it is +inf.

    Parameters
    ----------
    model : PlateModel
        The plate. [-]
    """

    name = "plate"

    def __init__(self, model: PlateModel = PlateModel(), *, system: PlateSystem | None = None):
        if not isinstance(model, PlateModel):
            raise InvalidParameterError(f"PlateStiffnessMap needs a PlateModel, got {type(model).__name__}")
        super().__init__(model.wall)
        self.model = model
        # ``system``: an already assembled system of this model (calibration re-uses its assembly)
        self.system = assemble_plate(model) if system is None else system
        self._chol = _BandedCholesky(self.system.stiffness)

    # --- load vectors --------------------------------------------------------------------
    def _point_rows(self, x_mm: np.ndarray, y_mm: np.ndarray):
        """Free-DOF indices (m, 16) and values (m, 16) of point-evaluation vectors."""
        sysm = self.system
        xn, yn = sysm.x_nodes_mm, sysm.y_nodes_mm
        nx, ny = xn.size - 1, yn.size - 1
        x, y = x_mm.reshape(-1), y_mm.reshape(-1)
        i = np.clip(np.searchsorted(xn, x, side="right") - 1, 0, nx - 1)
        j = np.clip(np.searchsorted(yn, y, side="right") - 1, 0, ny - 1)
        hx, hy = xn[i + 1] - xn[i], yn[j + 1] - yn[j]
        Hx, _, _ = hermite_1d(np.clip((x - xn[i]) / hx, 0, 1), hx)
        Hy, _, _ = hermite_1d(np.clip((y - yn[j]) / hy, 0, 1), hy)
        values = np.einsum("ma,mb->mab", Hx, Hy).reshape(-1, 16)
        dofs = sysm.global_to_free[_dofs_of_elements(i, j, ny)]
        values = np.where(dofs >= 0, values, 0.0)
        return np.where(dofs >= 0, dofs, 0), values

    def load_vector(self, x_mm: float, y_mm: float) -> np.ndarray:
        """Free-DOF load vector of a unit normal point force at (x, y). [1 per DOF]"""
        x, y = self.wall.check_points(x_mm, y_mm)
        dofs, values = self._point_rows(np.atleast_1d(x), np.atleast_1d(y))
        b = np.zeros(self.system.free.size)
        np.add.at(b, dofs[0], values[0])
        return b

    def load_matrix(self, x_mm, y_mm) -> scipy.sparse.csc_matrix:
        """Load vectors of unit normal point forces at many points at once: column p is
        ``load_vector(x[p], y[p])`` (the points checked as one set). Shape (free DOFs, points). [1 per DOF]"""
        x, y = self.wall.check_points(x_mm, y_mm)
        dofs, values = self._point_rows(np.atleast_1d(x), np.atleast_1d(y))
        cols = np.broadcast_to(np.arange(dofs.shape[0])[:, None], dofs.shape)
        return scipy.sparse.csc_matrix((values.ravel(), (dofs.ravel(), cols.ravel())),
                                       shape=(self.system.free.size, dofs.shape[0]))

    def compliance_mm_per_N(self, x_mm, y_mm) -> np.ndarray:
        """Point compliance b^T K^-1 b at validated or unvalidated points. [mm/N]"""
        x, y = self.wall.check_points(x_mm, y_mm)
        return self._compliance(x, y)

    def _compliance(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        shape = x.shape
        dofs, values = self._point_rows(x, y)
        m = dofs.shape[0]
        out = np.empty(m)
        # sort by first DOF so each block's forward sweep starts as late as possible
        start = np.where(values != 0, dofs, self.system.free.size).min(axis=1)
        order = np.argsort(start, kind="stable")
        n = self.system.free.size
        for c0 in range(0, m, _RHS_CHUNK):
            idx = order[c0:c0 + _RHS_CHUNK]
            B = np.zeros((n, idx.size))
            cols = np.broadcast_to(np.arange(idx.size)[:, None], dofs[idx].shape)
            np.add.at(B, (dofs[idx], cols), values[idx])
            first = int(min(start[idx].min(), n - 1))
            Y = self._chol.forward(B, start=first)
            out[idx] = np.einsum("ij,ij->j", Y, Y)
        return out.reshape(shape)

    def _evaluate(self, x_mm, y_mm):
        with np.errstate(divide="ignore"):
            return 1.0 / self._compliance(x_mm, y_mm)

    # --- FE access for modal analysis --------------------------------------------------
    def fe_matrices(self):
        """(K, M) on the free DOFs. [N/mm, t]"""
        return self.system.stiffness, self.system.mass

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """K^-1 rhs with the stored factorization. [mm]"""
        return self._chol.solve(rhs)

    def describe(self) -> dict:
        m = self.model
        nx, ny = m.shape
        return {"model": self.name, "element": "Bogner-Fox-Schmit Kirchhoff plate", "mesh_size_mm": m.mesh_size_mm,
                "elements": [nx, ny], "dofs": int(self.system.free.size),
                "bandwidth": self._chol.bandwidth, "clamp": "rigid" if m.clamped else "elastic",
                "clamped_edges": list(m.wall.clamped), "quadrature_subdivisions": m.subdivisions,
                "youngs_modulus_MPa": m.wall.youngs_modulus_MPa, "poisson_ratio": m.wall.poisson_ratio,
                "thickness": (m.thickness.describe() if m.thickness is not None
                              else {"uniform_mm": m.wall.thickness_mm}),
                "stiffness_definition": "unit point force normal to the wall, deflection at the same point"}


def plate_map(wall: Wall = Wall(), mesh_size_mm: float = DEFAULT_PLATE_MESH_MM, *,
              thickness: ThicknessField | None = None) -> PlateStiffnessMap:
    """Convenience: the clamped plate of ``wall`` with this mesh size and thickness field."""
    return PlateStiffnessMap(PlateModel(wall=wall, mesh_size_mm=mesh_size_mm, thickness=thickness))


def top_edge_line_stiffness(plate: PlateStiffnessMap) -> float:
    """Total force over mean deflection for a uniform line load along the free top edge. [N/mm]

    For a wide plate this approaches the beam's 3EI/H^3 (times 1/(1 - nu^2) in pure
    cylindrical bending); the tests use it to tie the plate to the beam.
    """
    return edge_line_stiffness(plate, "top")


#: For each edge: (axis along the edge, node index across it, DOF kinds of the along-edge Hermite pair).
_EDGE_LINES = {"top": ("x", -1, (0, 1)), "bottom": ("x", 0, (0, 1)), "left": ("y", 0, (0, 2)),
               "right": ("y", -1, (0, 2))}


def edge_line_stiffness(plate: PlateStiffnessMap, edge: str = "top") -> float:
    """Total force over mean deflection for a uniform line load along one edge. [N/mm]

    Parameters
    ----------
    plate : PlateStiffnessMap
        The plate. [-]
    edge : {"top", "bottom", "left", "right"}
        The loaded edge (a free one). [-]
    """
    if edge not in _EDGE_LINES:
        raise InvalidParameterError(f"edge must be one of {', '.join(_EDGE_LINES)}, got {edge!r}")
    sysm = plate.system
    xn, yn = sysm.x_nodes_mm, sysm.y_nodes_mm
    nx, ny = xn.size - 1, yn.size - 1
    axis, across, (k_value, k_slope) = _EDGE_LINES[edge]
    along = xn if axis == "x" else yn
    h = np.diff(along)
    if axis == "x":
        nodes = np.arange(nx + 1) * (ny + 1) + (ny if across == -1 else 0)
    else:
        nodes = (nx if across == -1 else 0) * (ny + 1) + np.arange(ny + 1)
    # int H_a ds over each segment: value functions h/2, slope functions +-h^2/12
    phi = np.zeros(4 * (nx + 1) * (ny + 1))
    np.add.at(phi, 4 * nodes[:-1] + k_value, h / 2)
    np.add.at(phi, 4 * nodes[1:] + k_value, h / 2)
    np.add.at(phi, 4 * nodes[:-1] + k_slope, h**2 / 12)
    np.add.at(phi, 4 * nodes[1:] + k_slope, -(h**2) / 12)
    g2f = sysm.global_to_free
    phi_free = np.zeros(sysm.free.size)
    phi_free[g2f[sysm.free]] = phi[sysm.free]
    span = along[-1] - along[0]
    mean_deflection_per_N = phi_free @ plate.solve(phi_free) / span**2
    return float(1.0 / mean_deflection_per_N)


def _build_plate(wall, *, mesh_size_mm=None, thickness=None):
    """Registry factory (stiffness.registry)."""
    return PlateStiffnessMap(PlateModel(wall=wall, thickness=thickness,
                                        mesh_size_mm=DEFAULT_PLATE_MESH_MM if mesh_size_mm is None else mesh_size_mm))
