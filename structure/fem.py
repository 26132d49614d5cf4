"""Linear elasticity on quadratic tetrahedra (scikit-fem) and the sparse solvers that factorise it once.

Elements: ``ElementVector(ElementTetP2())`` on the gmsh mesh; stiffness with
scikit-fem's ``linear_elasticity`` form (2nd-order quadrature, exact on
straight tetrahedra), consistent mass with 4th order.

Solvers, fastest first (:func:`factorise`): MKL PARDISO through pypardiso,
CHOLMOD through scikit-sparse, scipy's SuperLU; above ``ITERATIVE_DOFS``
free DOFs pyamg's smoothed-aggregation multigrid preconditions a conjugate-
gradient solve (no factor to store). ``Solver.name`` says which one ran.
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from thinwall_base.errors import InvalidParameterError

__all__ = ["Material", "Assembly", "assemble", "scalar_basis", "Solver", "factorise", "ITERATIVE_DOFS", "available_solvers"]

#: Above this many free DOFs the direct factor outgrows memory; use AMG-preconditioned CG. [-]
ITERATIVE_DOFS = 3_000_000


@dataclass(frozen=True, slots=True)
class Material:
    """Isotropic linear-elastic material, mm-N-s units."""

    E_MPa: float = 70_000.0
    poisson: float = 0.33
    density_t_per_mm3: float = 2.70e-9

    def __post_init__(self):
        if not (math.isfinite(self.E_MPa) and self.E_MPa > 0):
            raise InvalidParameterError(f"Young's modulus must be > 0 MPa, got {self.E_MPa!r}")
        if not -1.0 < self.poisson < 0.5:
            raise InvalidParameterError(f"Poisson's ratio must lie in (-1, 0.5), got {self.poisson!r}")
        if not (math.isfinite(self.density_t_per_mm3) and self.density_t_per_mm3 > 0):
            raise InvalidParameterError(f"density must be > 0 t/mm^3, got {self.density_t_per_mm3!r}")

    @property
    def lame(self) -> tuple[float, float]:
        E, nu = self.E_MPa, self.poisson
        return E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))


@dataclass(eq=False)
class Assembly:
    """The global matrices of one mesh: ``K`` [N/mm], ``M`` [t], the scikit-fem basis, timings [s]."""

    basis: object
    K: scipy.sparse.csr_matrix
    M: scipy.sparse.csr_matrix | None
    times_s: dict


def scalar_basis(points: np.ndarray, tets: np.ndarray, intorder: int = 2):
    """scikit-fem's scalar P2 basis on the mesh; vector DOF ``3 * scalar_dof + component``."""
    import skfem

    mesh = skfem.MeshTet(np.ascontiguousarray(points.T, dtype=float), np.ascontiguousarray(tets.T))
    return skfem.Basis(mesh, skfem.ElementTetP2(), intorder=intorder)


#: Elements per chunk of the element-matrix contraction (bounds its memory). [-]
_CHUNK = 20_000


def assemble(points: np.ndarray, tets: np.ndarray, material: Material, *, mass: bool = True) -> Assembly:
    """Stiffness (and mass) of the mesh with quadratic tetrahedra. [N/mm], [t]

    scikit-fem's basis gives the P2 shape functions, their gradients and the quadrature weights
    on every element; the elasticity form is contracted over them in one einsum per chunk of
    elements (scikit-fem's own ``asm(linear_elasticity)`` gives the same matrix, checked in
    tests/structure, but evaluates the form once per pair of the 30 basis functions and took
    5.6 s instead of about 1 s for 12 600 elements here). The mass uses the reference element's
    exact P2 mass matrix times each element's volume (straight-sided tetrahedra).
    """
    t0 = time.perf_counter()
    basis = scalar_basis(points, tets, 2)
    t1 = time.perf_counter()
    lam, mu = material.lame
    dofs = basis.element_dofs                      # (10, nel) scalar DOFs
    nel = dofs.shape[1]
    vdofs = (3 * dofs.T[:, :, None] + np.arange(3)).reshape(nel, 30)   # element -> vector DOFs
    G = np.stack([basis.basis[a][0].grad for a in range(10)], axis=0)  # (10, 3, nel, nq)
    dx = basis.dx                                                       # (nel, nq)
    n = 3 * basis.N
    blocks = []
    for s in range(0, nel, _CHUNK):
        # X[e, (a i), q] = d_i N_a at quadrature point q; A = X w X^T: a batched matrix product
        X = G[:, :, s:s + _CHUNK].transpose(2, 0, 1, 3).reshape(-1, 30, G.shape[-1])
        A = np.matmul(X * dx[s:s + _CHUNK, None, :], X.transpose(0, 2, 1)).reshape(-1, 10, 3, 10, 3)
        # K_(a i),(b j) = int lam d_i N_a d_j N_b + mu (d_j N_a d_i N_b + delta_ij grad N_a . grad N_b)
        Ke = lam * A + mu * A.transpose(0, 1, 4, 3, 2)
        lap = np.einsum("eaibi->eab", A)
        for i in range(3):
            Ke[:, :, i, :, i] += mu * lap
        blocks.append(Ke.reshape(-1, 30, 30))
    pattern = _Pattern(dofs, basis.N)
    K = pattern.matrix(np.concatenate(blocks))
    t2 = time.perf_counter()
    M = None
    if mass:
        M = _mass(basis, pattern, material.density_t_per_mm3)
    t3 = time.perf_counter()
    return Assembly(basis=basis, K=K, M=M, times_s={"basis_s": t1 - t0, "stiffness_s": t2 - t1, "mass_s": t3 - t2})


class _Pattern:
    """The sparse pattern of element matrices in 3 x 3 blocks (one per pair of P2 nodes), built once.

    Element matrices are (elements, 10, 3, 10, 3); sorting the 100 node pairs per element
    instead of the 900 DOF pairs makes building the pattern nine times cheaper.
    """

    def __init__(self, dofs: np.ndarray, n_nodes: int):
        nel = dofs.shape[1]
        rows = np.repeat(dofs.T, 10, axis=1).reshape(-1).astype(np.int64)
        cols = np.tile(dofs.T, (1, 10)).reshape(-1).astype(np.int64)
        keys, self.inverse = np.unique(rows * n_nodes + cols, return_inverse=True)
        self.indices = (keys % n_nodes).astype(np.int32)
        self.indptr = np.searchsorted(keys // n_nodes, np.arange(n_nodes + 1)).astype(np.int32)
        self.n_nodes = n_nodes
        self.nel = nel

    def matrix(self, element_matrices: np.ndarray) -> scipy.sparse.csr_matrix:
        blocks = element_matrices.reshape(self.nel, 10, 3, 10, 3).transpose(0, 1, 3, 2, 4).reshape(-1, 9)
        data = np.stack([np.bincount(self.inverse, weights=blocks[:, c], minlength=self.indices.size)
                         for c in range(9)], axis=1).reshape(-1, 3, 3)
        n = 3 * self.n_nodes
        return scipy.sparse.bsr_matrix((data, self.indices, self.indptr), shape=(n, n)).tocsr()


def _mass(basis, pattern, rho):
    """Consistent mass: the P2 reference mass (exact, 4th-order rule) times each element's volume. [t]"""
    import skfem

    unit = skfem.MeshTet(np.array([[0.0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]), np.array([[0], [1], [2], [3]]))
    ref = skfem.Basis(unit, skfem.ElementTetP2(), intorder=4)
    m_ref = skfem.asm(skfem.BilinearForm(lambda u, v, w: u * v), ref).toarray()   # volume 1/6
    order = ref.element_dofs[:, 0]
    m_ref = m_ref[np.ix_(order, order)] * 6.0                                    # per unit volume
    vol = basis.dx.sum(axis=1)                                                  # (nel,)
    me = np.kron(m_ref, np.eye(3))                                              # (30, 30), DOF (a, i)
    return pattern.matrix(rho * vol[:, None, None] * me[None])


#: Right-hand sides per block of :meth:`Solver.solve_blocks` are chosen so one dense block holds
#: about this many numbers (bounds the memory of a 1000-point map to ~2 x 200 MB). [-]
_BLOCK_ENTRIES = 25_000_000


class Solver:
    """Solves ``A x = b`` for one SPD matrix, factorised once; ``name`` is the library that ran.

    ``b`` may be a dense array or a sparse matrix of right-hand sides; :meth:`solve_blocks`
    solves many sparse right-hand sides in dense blocks (one library call per block, BLAS-3 in
    the factor), and :meth:`forward` gives ``y = L^-1 P b`` where the back end exposes it
    (PARDISO), so that ``b^T A^-1 b = |y|^2`` costs half a solve.
    """

    def __init__(self, A: scipy.sparse.spmatrix, prefer: str | None = None):
        A = scipy.sparse.csr_matrix(A)
        self.shape = A.shape
        self.A = A
        self._forward = None
        order = [prefer] if prefer else list(available_solvers())
        if A.shape[0] > ITERATIVE_DOFS and prefer is None:
            order = ["pyamg"] + order
        t0 = time.perf_counter()
        last = None
        for name in order:
            try:
                self._solve = getattr(self, f"_setup_{name}")(A)
                self.name = name
                break
            except (ImportError, OSError, RuntimeError) as exc:  # a missing or broken library: try the next
                last = exc
        else:
            raise InvalidParameterError(f"no sparse solver could factorise the matrix ({last})")
        self.factor_s = time.perf_counter() - t0

    def solve(self, b) -> np.ndarray:
        b = b.toarray() if scipy.sparse.issparse(b) else np.asarray(b, dtype=float)
        return self._solve(b)

    __call__ = solve

    @property
    def has_forward(self) -> bool:
        return self._forward is not None

    def forward(self, b) -> np.ndarray:
        """``L^-1 P b`` of the Cholesky factor ``A = P^T L L^T P`` (PARDISO only). [-]"""
        if self._forward is None:
            raise InvalidParameterError(f"the {self.name} back end has no forward substitution")
        b = b.toarray() if scipy.sparse.issparse(b) else np.asarray(b, dtype=float)
        return self._forward(b)

    def block_size(self) -> int:
        """Right-hand sides per dense block (:data:`_BLOCK_ENTRIES`). [-]"""
        return int(max(8, min(512, _BLOCK_ENTRIES // max(self.shape[0], 1))))

    def solve_blocks(self, F: scipy.sparse.spmatrix, R: scipy.sparse.spmatrix | None = None) -> np.ndarray:
        """``diag(R^T A^-1 F)`` for many sparse load columns F and read-out columns R (R = F when None).

        Solves F in dense blocks of :meth:`block_size` columns; with R = F and a back end that
        has :meth:`forward`, only the forward substitution runs (``f^T A^-1 f = |L^-1 P f|^2``). [-]
        """
        F = scipy.sparse.csc_matrix(F)
        R = F if R is None else scipy.sparse.csc_matrix(R)
        out = np.empty(F.shape[1])
        step = self.block_size()
        for s in range(0, F.shape[1], step):
            cols = slice(s, min(s + step, F.shape[1]))
            Fb = F[:, cols].toarray()
            if R is F and self.has_forward:
                Y = self._forward(np.asfortranarray(Fb))
                out[cols] = np.einsum("ij,ij->j", Y, Y)
            else:
                X = self._solve(np.asfortranarray(Fb))
                out[cols] = np.asarray(R[:, cols].multiply(X).sum(axis=0)).ravel()
        return out

    # --- back ends -----------------------------------------------------------------------------------
    def _setup_pardiso(self, A):
        pardiso = _Pardiso(A)
        self._forward = pardiso.forward
        return pardiso.solve

    @staticmethod
    def _setup_cholmod(A):
        from sksparse.cholmod import cholesky

        factor = cholesky(scipy.sparse.csc_matrix(A))
        return factor

    @staticmethod
    def _setup_splu(A):
        lu = scipy.sparse.linalg.splu(scipy.sparse.csc_matrix(A), permc_spec="MMD_AT_PLUS_A")
        return lu.solve

    @staticmethod
    def _setup_pyamg(A):
        import pyamg

        ml = pyamg.smoothed_aggregation_solver(A, symmetry="symmetric", max_coarse=500)
        M = ml.aspreconditioner()

        def solve(b):
            cols = b.reshape(b.shape[0], -1)
            out = np.empty_like(cols)
            for j in range(cols.shape[1]):
                x, info = scipy.sparse.linalg.cg(A, cols[:, j], M=M, rtol=1e-10, maxiter=2000)
                if info:
                    raise InvalidParameterError(f"pyamg-preconditioned CG did not converge ({info})")
                out[:, j] = x
            return out.reshape(b.shape)
        return solve


class _Pardiso:
    """MKL PARDISO (through pypardiso's library handle) for one SPD matrix, factorised once.

    pypardiso's ``solve`` hashes the whole matrix on every call to check that it is still the
    factorised one (0.15 s per call at 200 000 DOFs, paid ~100 times by the Lanczos modes) and
    rebuilds the 1-based index arrays; here the index arrays are built once and the solve
    phases (33 = solve, 331 = forward substitution only) are called directly.
    """

    def __init__(self, A):
        import ctypes

        import pypardiso

        self._lib = pypardiso.PyPardisoSolver(mtype=2)   # real SPD: upper triangle, CSR, 1-based
        # pypardiso searches sys.prefix recursively for mkl_rt at every construction (~3 s each on a
        # venv, paid once per factorisation); tell it where the library is for the next ones
        os.environ.setdefault("PYPARDISO_MKL_RT", str(self._lib.libmkl._name))
        upper = scipy.sparse.triu(A, format="csr")
        upper.sort_indices()
        self.n = upper.shape[0]
        self.data = np.ascontiguousarray(upper.data, dtype=float)
        self.ia = (upper.indptr + 1).astype(np.int32)
        self.ja = (upper.indices + 1).astype(np.int32)
        self._ctypes = ctypes
        self._call(12, np.zeros((self.n, 1), order="F"))      # analysis + numerical factorisation

    def _call(self, phase: int, b: np.ndarray) -> np.ndarray:
        ct = self._ctypes
        lib = self._lib
        b = np.asfortranarray(b, dtype=float)
        x = np.zeros_like(b, order="F")
        err = ct.c_int32(0)
        i32 = ct.POINTER(ct.c_int32)
        f64 = ct.POINTER(ct.c_double)
        lib._mkl_pardiso(lib.pt.ctypes.data_as(ct.POINTER(lib._pt_type[0])), ct.byref(ct.c_int32(1)),
                         ct.byref(ct.c_int32(1)), ct.byref(ct.c_int32(2)), ct.byref(ct.c_int32(phase)),
                         ct.byref(ct.c_int32(self.n)), self.data.ctypes.data_as(f64), self.ia.ctypes.data_as(i32),
                         self.ja.ctypes.data_as(i32), lib.perm.ctypes.data_as(i32),
                         ct.byref(ct.c_int32(1 if b.ndim == 1 else b.shape[1])), lib.iparm.ctypes.data_as(i32),
                         ct.byref(ct.c_int32(0)), b.ctypes.data_as(f64), x.ctypes.data_as(f64), ct.byref(err))
        if err.value:
            raise RuntimeError(f"PARDISO error {err.value} in phase {phase}")
        return x

    def solve(self, b):
        return self._call(33, b).reshape(np.shape(b))

    def forward(self, b):
        return self._call(331, b).reshape(np.shape(b))

    def __del__(self):
        try:
            self._call(-1, np.zeros((self.n, 1), order="F"))   # release PARDISO's memory
        except Exception:   # interpreter shutdown: the library may be gone already
            pass


def available_solvers() -> tuple[str, ...]:
    """Direct solvers that import here, fastest first: pardiso, cholmod, splu. [-]"""
    names = []
    for name, module in (("pardiso", "pypardiso"), ("cholmod", "sksparse.cholmod")):
        try:
            __import__(module)
            names.append(name)
        except (ImportError, OSError):
            pass
    return tuple(names) + ("splu",)


def factorise(A, prefer: str | None = None) -> Solver:
    """Factorise the SPD matrix once (see the module doc for the order of solvers)."""
    return Solver(A, prefer)
