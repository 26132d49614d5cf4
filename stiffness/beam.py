"""Euler–Bernoulli cantilever model of the wall along its height (thesis §4.3.4.1, App. B.4).

The wall is a beam of width ``width_mm`` (by default the whole 250 mm length)
standing on its base at Yw = -101.6 mm and free at the top edge Yw = 0. The
height is split into cubic Hermite elements (deflection w and slope dw/ds at
each node, s = distance from the base); the base node keeps its deflection
on a translational spring (the table dynamometer, 2e9 N/m = 2e6 N/mm in
App. B.4) and has its slope clamped, as the listing does (it removes theta1
and adds K_dyno to x1). ``base_stiffness_N_per_mm=math.inf`` clamps the base
rigidly.

Units are the toolkit's consistent mm–N–s–t system: K in N/mm, M in t,
C in N·s/mm, so eigenvalues come out in (rad/s)^2 and the Rayleigh damping
C = alpha·M + beta·K takes alpha in 1/s and beta in s (thesis: 1 and 2e-5).

The appendix calls the model "a simply supported beam"; the code is a
cantilever on a base spring, and that is what we implement.

Static compliance: one banded Cholesky factorization of K serves every load
point. At a node the FE compliance is exact for a beam whose EI is constant
per element (Hermite cubics contain the exact solution between nodal loads);
between nodes a point load is applied consistently through the Hermite shape
functions N(xi), c = N^T G N with G the element's block of K^-1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg
import scipy.sparse

from stiffness.maps import StiffnessMap, Wall
from thinwall_base.errors import InvalidParameterError

__all__ = ["BeamModel", "BeamSystem", "BeamStiffnessMap", "beam_element_stiffness", "beam_element_mass",
           "hermite_shape_functions", "assemble_beam", "beam_static_compliance", "beam_height_profile",
           "beam_map", "DYNAMOMETER_STIFFNESS_N_PER_MM", "THESIS_BEAM_ELEMENTS"]

#: Table dynamometer stiffness of App. B.4 (K_dyno = 2e9 N/m). [N/mm]
DYNAMOMETER_STIFFNESS_N_PER_MM = 2.0e6
#: Elements of the thesis's beam (n1 = 22 nodes in App. B.4). [-]
THESIS_BEAM_ELEMENTS = 21
#: Largest element count accepted (keeps the per-element flexibility blocks small). [-]
MAX_BEAM_ELEMENTS = 20_000
#: Columns of K^-1 computed per banded solve. [-]
_SOLVE_CHUNK = 512


def beam_element_stiffness(E_MPa, I_mm4, L_mm) -> np.ndarray:
    """Cubic Hermite Euler–Bernoulli element stiffness, DOFs (w1, th1, w2, th2).

    Parameters
    ----------
    E_MPa : float or array_like
        Young's modulus. [MPa]
    I_mm4 : float or array_like
        Second moment of area. [mm^4]
    L_mm : float or array_like
        Element length. [mm]

    Returns
    -------
    ndarray, shape (..., 4, 4)
        Element stiffness in N/mm (w rows/cols), N (mixed), N·mm (theta). [N/mm, N, N·mm]
    """
    E, I, L = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (E_MPa, I_mm4, L_mm)))
    c = E * I / L**3
    zero, one = np.zeros_like(L), np.ones_like(L)
    rows = [[12 * one, 6 * L, -12 * one, 6 * L],
            [6 * L, 4 * L**2, -6 * L, 2 * L**2],
            [-12 * one, -6 * L, 12 * one, -6 * L],
            [6 * L, 2 * L**2, -6 * L, 4 * L**2]]
    k = np.stack([np.stack(r, axis=-1) for r in rows], axis=-2) + zero[..., None, None]
    return c[..., None, None] * k


def beam_element_mass(rho_t_per_mm3, A_mm2, L_mm) -> np.ndarray:
    """Consistent mass matrix of a cubic Hermite beam element, DOFs (w1, th1, w2, th2).

    Parameters
    ----------
    rho_t_per_mm3 : float or array_like
        Density. [t/mm^3]
    A_mm2 : float or array_like
        Cross-section area. [mm^2]
    L_mm : float or array_like
        Element length. [mm]

    Returns
    -------
    ndarray, shape (..., 4, 4)
        Element mass. [t, t·mm, t·mm^2]
    """
    rho, A, L = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (rho_t_per_mm3, A_mm2, L_mm)))
    one = np.ones_like(L)
    rows = [[156 * one, 22 * L, 54 * one, -13 * L],
            [22 * L, 4 * L**2, 13 * L, -3 * L**2],
            [54 * one, 13 * L, 156 * one, -22 * L],
            [-13 * L, -3 * L**2, -22 * L, 4 * L**2]]
    m = np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)
    return (rho * A * L / 420.0)[..., None, None] * m


def hermite_shape_functions(xi, L_mm) -> np.ndarray:
    """Cubic Hermite shape functions at local coordinate xi in [0, 1].

    Parameters
    ----------
    xi : array_like
        Position inside the element, 0 at its lower node, 1 at its upper node. [-]
    L_mm : float or array_like
        Element length. [mm]

    Returns
    -------
    ndarray, shape (..., 4)
        N such that w(xi) = N @ (w1, th1, w2, th2). [-, mm, -, mm]
    """
    xi = np.asarray(xi, dtype=float)
    L = np.broadcast_to(np.asarray(L_mm, dtype=float), xi.shape)
    return np.stack([1 - 3 * xi**2 + 2 * xi**3, L * (xi - 2 * xi**2 + xi**3),
                     3 * xi**2 - 2 * xi**3, L * (-xi**2 + xi**3)], axis=-1)


@dataclass(frozen=True, slots=True, kw_only=True)
class BeamModel:
    """Cantilever beam model of the wall along its height.

    Parameters
    ----------
    wall : Wall
        Wall dimensions and material; the beam spans its height. [-]
    n_elements : int
        Number of equal Hermite elements along the height (thesis: 21). [-]
    width_mm : float or None
        Beam width (the wall length it represents); None = ``wall.length_mm``. [mm]
    base_stiffness_N_per_mm : float
        Translational spring under the base node (table dynamometer); ``math.inf``
        clamps the base rigidly. [N/mm]
    thickness_mm : array_like or None
        Thickness of each element from the base to the top (material removal);
        None = ``wall.thickness_mm`` everywhere. [mm]
    rayleigh_mass_per_s : float
        Rayleigh coefficient alpha of C = alpha·M + beta·K (thesis: 1). [1/s]
    rayleigh_stiffness_s : float
        Rayleigh coefficient beta (thesis: 2e-5). [s]
    """

    wall: Wall = field(default_factory=Wall)
    n_elements: int = THESIS_BEAM_ELEMENTS
    width_mm: float | None = None
    base_stiffness_N_per_mm: float = DYNAMOMETER_STIFFNESS_N_PER_MM
    thickness_mm: np.ndarray | None = None
    rayleigh_mass_per_s: float = 1.0
    rayleigh_stiffness_s: float = 2e-5

    def __post_init__(self):
        if not isinstance(self.wall, Wall):
            raise InvalidParameterError(f"BeamModel.wall must be a Wall, got {type(self.wall).__name__}")
        if self.wall.clamped != ("bottom",):
            raise InvalidParameterError(
                f"the beam model is a cantilever along the height and can only clamp the bottom edge; this wall is "
                f"clamped on {', '.join(self.wall.clamped)} (a side clamp makes the stiffness vary along Xw): "
                f"use the plate model")
        n = self.n_elements
        if not (isinstance(n, (int, np.integer)) and 1 <= n <= MAX_BEAM_ELEMENTS):
            raise InvalidParameterError(
                f"BeamModel.n_elements must be an integer in [1, {MAX_BEAM_ELEMENTS}], got {n!r}")
        if self.width_mm is not None and not (_finite(self.width_mm) and self.width_mm > 0):
            raise InvalidParameterError(f"BeamModel.width_mm must be > 0 mm, got {self.width_mm!r}")
        kb = self.base_stiffness_N_per_mm
        if not (isinstance(kb, (int, float)) and not math.isnan(kb) and kb > 0):
            raise InvalidParameterError(
                f"BeamModel.base_stiffness_N_per_mm must be > 0 N/mm (math.inf = rigid), got {kb!r}")
        for name, unit in (("rayleigh_mass_per_s", "1/s"), ("rayleigh_stiffness_s", "s")):
            value = getattr(self, name)
            if not (_finite(value) and value >= 0):
                raise InvalidParameterError(f"BeamModel.{name} must be >= 0 {unit}, got {value!r}")
        if self.thickness_mm is None:
            t = np.full(int(n), self.wall.thickness_mm)
        else:
            t = np.array(self.thickness_mm, dtype=float).reshape(-1)
            if t.size == 1:
                t = np.full(int(n), float(t[0]))
            if t.size != n:
                raise InvalidParameterError(
                    f"BeamModel.thickness_mm needs one value per element ({n}), got {t.size}")
        if not (np.all(np.isfinite(t)) and np.all(t > 0)):
            bad = t[~(np.isfinite(t) & (t > 0))][0]
            raise InvalidParameterError(f"BeamModel.thickness_mm must be > 0 mm everywhere, got {bad!r}")
        t.flags.writeable = False
        object.__setattr__(self, "thickness_mm", t)

    @property
    def width(self) -> float:
        """Beam width actually used. [mm]"""
        return float(self.wall.length_mm if self.width_mm is None else self.width_mm)

    @property
    def element_length_mm(self) -> float:
        return self.wall.height_mm / self.n_elements

    @property
    def node_y_mm(self) -> np.ndarray:
        """Node heights in the workpiece frame, base (-height) to top (0). [mm]"""
        return np.linspace(-self.wall.height_mm, 0.0, self.n_elements + 1)

    @property
    def rigid_base(self) -> bool:
        return math.isinf(self.base_stiffness_N_per_mm)


def _finite(value) -> bool:
    return isinstance(value, (int, float, np.floating, np.integer)) and math.isfinite(value)


@dataclass(frozen=True, slots=True, kw_only=True)
class BeamSystem:
    """Assembled beam: sparse K, M, C on the free DOFs and the DOF bookkeeping.

    ``free`` lists the global DOFs (2 per node: w, dw/ds; node 0 at the base)
    that remain after the base conditions; K, M and C act on those.
    """

    stiffness: scipy.sparse.csr_matrix
    mass: scipy.sparse.csr_matrix
    damping: scipy.sparse.csr_matrix
    free: np.ndarray
    n_dofs: int


def assemble_beam(model: BeamModel) -> BeamSystem:
    """Assemble K [N/mm], M [t] and Rayleigh C [N·s/mm] of the beam on its free DOFs."""
    n = model.n_elements
    L = model.element_length_mm
    t = model.thickness_mm
    b = model.width
    E, rho = model.wall.youngs_modulus_MPa, model.wall.density_t_per_mm3
    ke = beam_element_stiffness(E, b * t**3 / 12.0, L)          # (n, 4, 4)
    me = beam_element_mass(rho, b * t, L)
    dofs = 2 * np.arange(n)[:, None] + np.arange(4)[None, :]      # element e: nodes e, e+1
    rows = np.repeat(dofs, 4, axis=1).reshape(-1)
    cols = np.tile(dofs, (1, 4)).reshape(-1)
    ndof = 2 * (n + 1)
    K = scipy.sparse.coo_matrix((ke.reshape(-1), (rows, cols)), shape=(ndof, ndof)).tocsr()
    M = scipy.sparse.coo_matrix((me.reshape(-1), (rows, cols)), shape=(ndof, ndof)).tocsr()
    if model.rigid_base:
        free = np.arange(2, ndof)
    else:
        # App. B.4: the base slope is removed, the base deflection sits on K_dyno.
        free = np.concatenate(([0], np.arange(2, ndof)))
        K = K + scipy.sparse.csr_matrix(([model.base_stiffness_N_per_mm], ([0], [0])), shape=(ndof, ndof))
    K = K[free][:, free].tocsr()
    M = M[free][:, free].tocsr()
    C = (model.rayleigh_mass_per_s * M + model.rayleigh_stiffness_s * K).tocsr()
    return BeamSystem(stiffness=K, mass=M, damping=C, free=free, n_dofs=ndof)


def _banded_upper(K: scipy.sparse.csr_matrix, bandwidth: int) -> np.ndarray:
    """Upper banded storage of a symmetric sparse matrix (scipy.linalg convention)."""
    n = K.shape[0]
    ab = np.zeros((bandwidth + 1, n))
    dia = K.todia()
    for offset, data in zip(dia.offsets, dia.data):
        if 0 <= offset <= bandwidth:
            ab[bandwidth - offset, offset:] = data[offset:]
    return ab


#: Upper bandwidth of the free-DOF stiffness: 2 DOFs per node, an element couples 4 consecutive DOFs. [-]
_BANDWIDTH = 3


def _banded_cholesky(K: scipy.sparse.csr_matrix) -> np.ndarray:
    """Upper banded Cholesky factor of the beam stiffness (scipy.linalg band storage)."""
    return scipy.linalg.cholesky_banded(_banded_upper(K, _BANDWIDTH), lower=False)


def _element_flexibility(model: BeamModel, system: BeamSystem, chol: np.ndarray | None = None) -> np.ndarray:
    """4x4 blocks of K^-1 for every element, from ONE banded Cholesky factorization.

    Parameters
    ----------
    model, system : BeamModel, BeamSystem
        The beam and its assembly. [-]
    chol : ndarray or None
        Its factor from :func:`_banded_cholesky`; None factorizes here. [-]

    Returns
    -------
    ndarray, shape (n_elements, 4, 4)
        Flexibility between the element's global DOFs (zero on fixed DOFs). [mm/N, 1/N, 1/(N·mm)]
    """
    K = system.stiffness
    nfree = K.shape[0]
    chol = _banded_cholesky(K) if chol is None else chol
    global_to_free = np.full(system.n_dofs, -1)
    global_to_free[system.free] = np.arange(nfree)
    n = model.n_elements
    blocks = np.zeros((n, 4, 4))
    elem_dofs = 2 * np.arange(n)[:, None] + np.arange(4)[None, :]
    per_chunk = max(1, _SOLVE_CHUNK // 2)
    for e0 in range(0, n, per_chunk):
        e1 = min(n, e0 + per_chunk)
        gcols = np.arange(2 * e0, 2 * e1 + 2)
        fcols = global_to_free[gcols]
        keep = fcols >= 0
        rhs = np.zeros((nfree, int(keep.sum())))
        rhs[fcols[keep], np.arange(rhs.shape[1])] = 1.0
        sol = scipy.linalg.cho_solve_banded((chol, False), rhs)
        # Embed in the global DOF numbering of the chunk's columns (fixed DOFs stay 0).
        full = np.zeros((system.n_dofs, gcols.size))
        full[system.free[:, None], np.flatnonzero(keep)[None, :]] = sol
        ed = elem_dofs[e0:e1]
        blocks[e0:e1] = full[ed[:, :, None], (ed - 2 * e0)[:, None, :]]
    return blocks


def beam_static_compliance(model: BeamModel):
    """Static compliance at every node, from one factorization.

    Parameters
    ----------
    model : BeamModel
        The beam. [-]

    Returns
    -------
    y_mm : ndarray
        Node heights, base to top, workpiece frame. [mm]
    compliance_mm_per_N : ndarray
        Deflection at a node per unit force at that node. [mm/N]
    """
    blocks = _element_flexibility(model, assemble_beam(model))
    c = np.concatenate((blocks[:, 0, 0], blocks[-1:, 2, 2]))
    return model.node_y_mm, c


def _point_compliance(model: BeamModel, blocks: np.ndarray, y_mm) -> np.ndarray:
    """Compliance at heights y (any shape) through the Hermite shape functions. [mm/N]"""
    y = np.asarray(y_mm, dtype=float)
    s = np.clip(y + model.wall.height_mm, 0.0, model.wall.height_mm)
    L = model.element_length_mm
    e = np.minimum((s / L).astype(int), model.n_elements - 1)
    xi = np.clip(s / L - e, 0.0, 1.0)
    N = hermite_shape_functions(xi, L)
    return np.einsum("...i,...ij,...j->...", N, blocks[e], N)


def beam_height_profile(model: BeamModel = BeamModel(), y_mm=None):
    """Stiffness of the beam along the height: the thesis's Fig 4.19.

    Parameters
    ----------
    model : BeamModel
        The beam (its ``width_mm`` is the width the profile is for). [-]
    y_mm : array_like or None
        Heights, workpiece frame (0 top, -height base); None = the nodes. [mm]

    Returns
    -------
    y_mm : ndarray
        The heights. [mm]
    stiffness_N_per_mm : ndarray
        Force per unit deflection at each height, load and deflection at that height. [N/mm]
    """
    if y_mm is None:
        y, c = beam_static_compliance(model)
        return y, _inverse(c)
    y = np.asarray(y_mm, dtype=float)
    model.wall.check_points(np.zeros_like(y), y)
    blocks = _element_flexibility(model, assemble_beam(model))
    return y, _inverse(_point_compliance(model, blocks, y))


def _inverse(compliance_mm_per_N) -> np.ndarray:
    """Stiffness from compliance; +inf on a rigid clamp (zero compliance). [N/mm]"""
    with np.errstate(divide="ignore"):
        return 1.0 / np.asarray(compliance_mm_per_N, dtype=float)


class BeamStiffnessMap(StiffnessMap):
    """k(x, y) from the beam: the height profile, the same at every Xw. [N/mm]

    Parameters
    ----------
    model : BeamModel
        The beam. [-]
    """

    name = "beam"

    def __init__(self, model: BeamModel = BeamModel()):
        if not isinstance(model, BeamModel):
            raise InvalidParameterError(f"BeamStiffnessMap needs a BeamModel, got {type(model).__name__}")
        super().__init__(model.wall)
        self.model = model
        # one assembly and one factorization serve the map, the modal analysis and the FRF solves
        self._system = assemble_beam(model)
        self._chol = _banded_cholesky(self._system.stiffness)
        self._blocks = _element_flexibility(model, self._system, self._chol)
        for arr in (self._chol, self._blocks):
            arr.flags.writeable = False

    def compliance_mm_per_N(self, y_mm) -> np.ndarray:
        """Compliance at heights y (validated against the wall). [mm/N]"""
        y = np.asarray(y_mm, dtype=float)
        self.wall.check_points(np.zeros_like(y), y)
        return _point_compliance(self.model, self._blocks, np.clip(y, -self.wall.height_mm, 0.0))

    def _evaluate(self, x_mm, y_mm):
        return _inverse(_point_compliance(self.model, self._blocks, y_mm)) + 0.0 * x_mm

    # --- FE access for modal analysis (stiffness.modal) ------------------------------------
    def fe_matrices(self):
        """(K, M) on the free DOFs. [N/mm, t]"""
        return self._system.stiffness, self._system.mass

    def load_vector(self, x_mm: float, y_mm: float) -> np.ndarray:
        """Free-DOF load vector of a unit force at height y (consistent, Hermite). [1 per DOF]"""
        _, y = self.wall.check_points(x_mm, y_mm)
        m = self.model
        s = float(np.clip(float(y) + m.wall.height_mm, 0.0, m.wall.height_mm))
        L = m.element_length_mm
        e = min(int(s / L), m.n_elements - 1)
        N = hermite_shape_functions(np.clip(s / L - e, 0.0, 1.0), L)
        system = self._system
        g2f = np.full(system.n_dofs, -1)
        g2f[system.free] = np.arange(system.free.size)
        b = np.zeros(system.free.size)
        dofs = g2f[2 * e + np.arange(4)]
        b[dofs[dofs >= 0]] = N[dofs >= 0]
        return b

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """K^-1 rhs on the free DOFs, with the stored factorization. [mm]"""
        return scipy.linalg.cho_solve_banded((self._chol, False), rhs)

    def describe(self) -> dict:
        m = self.model
        return {"model": self.name, "n_elements": m.n_elements, "width_mm": m.width,
                "base_stiffness_N_per_mm": (None if m.rigid_base else m.base_stiffness_N_per_mm),
                "rigid_base": m.rigid_base, "thickness_mm_min": float(m.thickness_mm.min()),
                "thickness_mm_max": float(m.thickness_mm.max()),
                "youngs_modulus_MPa": m.wall.youngs_modulus_MPa}


def beam_map(wall: Wall = Wall(), n_elements: int = THESIS_BEAM_ELEMENTS, *,
             base_stiffness_N_per_mm: float = DYNAMOMETER_STIFFNESS_N_PER_MM, width_mm: float | None = None,
             thickness_mm=None) -> BeamStiffnessMap:
    """Convenience: :class:`BeamStiffnessMap` of a :class:`BeamModel` with these parameters.

    Parameters are those of :class:`BeamModel`. [mm, N/mm]
    """
    return BeamStiffnessMap(BeamModel(wall=wall, n_elements=n_elements, width_mm=width_mm,
                                      base_stiffness_N_per_mm=base_stiffness_N_per_mm,
                                      thickness_mm=thickness_mm))
