"""The solid calibrated to probe points: a modulus scale and clamp compliance as boundary springs (issue 16 §4).

The rigidly clamped solid (:mod:`structure`) fixes every DOF of its clamp faces. A real clamp
gives a little: here it is a layer of boundary springs, traction = u / q on every clamped facet
(q [mm^3/N] the clamp compliance per unit area; q = 0 is the rigid clamp). With the modulus
scale s the stiffness matrix is s K + S / q (S the facet mass matrix of the clamp faces), so

    c(s, q) = c1(s q) / s,   c1(q) = r . (K + S / q)^-1 f

and one family c1 of the unscaled solid covers every (s, q). c1 is computed at the probe
points on a grid of q (one factorisation each, :data:`COMPLIANCE_GRID`) and interpolated
(monotone PCHIP in log(1 + q / q_min)). The compliance is reported as q / q0, q0 = thinnest
section / E: 1 is the compliance of a layer of the part's own material as thick as its thinnest
section. The fit, its at-bound decision (q at 0 = rigid unless the one-sided gradient says
otherwise), chi^2 and the identifiability warnings are the plate calibration's own
(:func:`stiffness.calibrated._fit_with_bound_decision`). The clamp compliance is kept only where
the points identify it (:func:`calibrate_solid`: three points or more, a significant drop of
chi^2, a plausible modulus beside it); otherwise the modulus alone is fitted, with rigid clamps.

Simplification: a load patch is applied to the free DOFs of the rigid model, so a patch that
reaches onto a clamp face loses that part of its load in the spring model; probe points are
never on a clamp face.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse

from stiffness.calibrated import (_BOUNDS, _fit_with_bound_decision, _identifiability_warnings, _misfit_warnings,
                                  DEFAULT_RELATIVE_UNCERTAINTY)
from thinwall_base.errors import InvalidParameterError

__all__ = ["COMPLIANCE_GRID", "SolidCalibration", "SpringClampedSolid", "calibrate_solid"]

#: Clamp compliances (units of q0) at which the unscaled solid is solved at the probe points. [-]
COMPLIANCE_GRID = (0.0, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 50.0)
#: A fitted modulus scale outside this range gets a warning (no alloy's E is that far from its handbook value). [-]
PLAUSIBLE_MODULUS_SCALE = (0.7, 1.4)
#: Least probe points for fitting the clamp compliance beside the modulus. [-]
MIN_POINTS_FOR_CLAMP = 3


class SpringClampedSolid:
    """A ``structure.SolidModel``'s part with its clamp faces on boundary springs of compliance q [mm^3/N].

    ``modulus_scale`` multiplies K. The FE interface (``fe_matrices``, ``solve``, ``load_vector``,
    ``readout_vector``) acts on every DOF (nothing is eliminated: the springs hold the part).
    """

    name = "solid"

    def __init__(self, solid_map, compliance_mm3_per_N: float, modulus_scale: float = 1.0):
        if not (math.isfinite(compliance_mm3_per_N) and compliance_mm3_per_N > 0):
            raise InvalidParameterError(f"clamp compliance must be > 0 mm^3/N, got {compliance_mm3_per_N!r}")
        self.base = solid_map                 # stiffness.solid_map.SolidStiffnessMap (rigid clamps)
        self.wall, self.patch_mm = solid_map.wall, solid_map.patch_mm
        self.compliance_mm3_per_N, self.modulus_scale = float(compliance_mm3_per_N), float(modulus_scale)
        self._model = solid_map.model
        self._K = self._M = self._solver = None

    def _matrices(self):
        if self._K is None:
            K, M, S = _spring_parts(self._model)
            self._K, self._M = (self.modulus_scale * K + S / self.compliance_mm3_per_N).tocsr(), M
        return self._K, self._M

    def face_points(self, x_mm, y_mm):
        return self.base.face_points(x_mm, y_mm)

    @property
    def part(self):
        return self._model.part

    def _embed(self, free_vectors):
        """Free-DOF vectors of the rigid model -> every DOF (zero on the clamp faces)."""
        m = self._model
        if scipy.sparse.issparse(free_vectors):
            coo = free_vectors.tocoo()
            return scipy.sparse.csr_matrix((coo.data, (m.free[coo.row], coo.col)), shape=(m.n_dofs, coo.shape[1]))
        out = np.zeros((m.n_dofs,) + np.shape(free_vectors)[1:])
        out[m.free] = free_vectors
        return out

    def fe_matrices(self):
        return self._matrices()

    def solve(self, rhs):
        if self._solver is None:
            from structure.fem import factorise
            self._solver = factorise(self._matrices()[0])
        return self._solver.solve(rhs)

    def _compliance(self, points_mm) -> np.ndarray:
        F, R, _ = self._model.load_cases(points_mm, patch_mm=self.patch_mm, read=self.base.read_face)
        U = self.solve(self._embed(F))
        R = self._embed(R)
        return np.asarray(R.multiply(U).sum(axis=0)).ravel() if scipy.sparse.issparse(R) else \
            np.einsum("ij,ij->j", R, U)

    def compliance_at(self, points_mm) -> np.ndarray:
        """Point compliance r . K^-1 f at surface points (the rigid model's patch and read-out), through the
        disk cache of :mod:`structure` (keyed by the part, q, s, the points, patch and read face). [mm/N]"""
        import joblib

        from structure.cache import versioned_cache_dir

        folder = versioned_cache_dir("structure", "stiffness")   # a change of either package's code: new folder
        pts = np.round(np.asarray(points_mm, dtype=float).reshape(-1, 3), 9)
        memory = joblib.Memory(None if folder is None else str(folder), verbose=0)
        return memory.cache(_cached_compliance, ignore=["spring"])(
            self.part.cache_key(), round(self.compliance_mm3_per_N, 15), round(self.modulus_scale, 15), pts,
            float(self.patch_mm), self.base.read_face, spring=self)

    def stiffness_N_per_mm(self, x_mm, y_mm) -> np.ndarray:
        return 1.0 / self.compliance_at(self.base.face_points(x_mm, y_mm))

    def load_vector(self, x_mm: float, y_mm: float) -> np.ndarray:
        return self._embed(self.base.load_vector(x_mm, y_mm))

    def readout_vector(self, x_mm: float, y_mm: float) -> np.ndarray:
        return self._embed(self.base.readout_vector(x_mm, y_mm))

    def describe(self) -> dict:
        return {**self.base.describe(), "clamp": f"boundary springs, compliance {self.compliance_mm3_per_N:.4g} mm^3/N"}


def _cached_compliance(key, q, s, pts, patch_mm, read, spring):
    return spring._compliance(pts)


_PARTS: dict = {}


def _spring_parts(model):
    """(K, M, S) of every DOF of ``model``'s mesh, S the vector facet mass of its clamp faces (one per model)."""
    from structure.clamps import select_facets
    from structure.fem import assemble

    key = model.part.cache_key()
    if key not in _PARTS:
        if len(_PARTS) >= 2:
            _PARTS.pop(next(iter(_PARTS)))
        asm = assemble(model.mesh.points, model.mesh.tets, model.part.material)
        facets = np.unique(np.concatenate([model.boundary_facets[select_facets(c, model.surface.vertices,
                                                                               model.surface.faces)]
                                           for c in model.part.clamps]))
        S = scipy.sparse.kron(_facet_mass(model.basis, facets), scipy.sparse.identity(3), format="csr")
        _PARTS[key] = (asm.K, asm.M, S)
    return _PARTS[key]


def _facet_mass(basis, facets) -> scipy.sparse.csr_matrix:
    """Scalar P2 mass matrix over the given boundary facets (int N_a N_b dA). [mm^2]"""
    import skfem

    fb = skfem.FacetBasis(basis.mesh, skfem.ElementTetP2(), facets=facets, intorder=4)

    @skfem.BilinearForm
    def mass(u, v, _):
        return u * v

    return mass.assemble(fb).tocsr()


@dataclass(frozen=True, slots=True)
class SolidCalibration:
    """The solid's calibration: parameters, sigma, chi^2, at-bound decision, warnings, residual per point."""

    free: tuple
    parameters: dict
    standard_deviation: dict
    at_bound: tuple
    chi_square: float
    degrees_of_freedom: int
    uncertainty: float
    x_mm: np.ndarray
    y_mm: np.ndarray
    measured_N_per_mm: np.ndarray
    predicted_N_per_mm: np.ndarray
    q0_mm3_per_N: float
    warnings: tuple

    @property
    def modulus_scale(self) -> float:
        return self.parameters["modulus_scale"]

    @property
    def clamp_compliance_mm3_per_N(self) -> float:
        """0 = the rigid clamp. [mm^3/N]"""
        return self.parameters.get("clamp_compliance", 0.0) * self.q0_mm3_per_N

    @property
    def relative_residuals(self) -> np.ndarray:
        return self.predicted_N_per_mm / self.measured_N_per_mm - 1.0

    def as_dict(self) -> dict:
        """For --json: every field, the clamp compliance also in mm^3/N."""
        return {"free": list(self.free), "parameters": dict(self.parameters),
                "standard_deviation": dict(self.standard_deviation), "at_bound": list(self.at_bound),
                "chi_square": self.chi_square, "degrees_of_freedom": self.degrees_of_freedom,
                "uncertainty": self.uncertainty, "clamp_compliance_mm3_per_N": self.clamp_compliance_mm3_per_N,
                "clamp_compliance_unit_mm3_per_N": self.q0_mm3_per_N,
                "modulus_scale": self.modulus_scale, "warnings": list(self.warnings),
                "points": [{"x_mm": float(a), "y_mm": float(b), "measured_N_per_mm": float(m),
                            "calibrated_N_per_mm": float(p), "relative_residual": float(p / m - 1)}
                           for a, b, m, p in zip(self.x_mm, self.y_mm, self.measured_N_per_mm,
                                                 self.predicted_N_per_mm)]}

    def text(self) -> str:
        lines = [f"calibration of the solid: {self.measured_N_per_mm.size} probe points, uncertainty "
                 f"{self.uncertainty:g}, chi^2/dof = {self.chi_square:.3g}/{self.degrees_of_freedom}"]
        for name in self.free:
            v, sd = self.parameters[name], self.standard_deviation[name]
            spread = "at its bound (rigid clamp)" if name in self.at_bound else f"+- {sd:.2g}"
            unit = (f" x q0 = {v * self.q0_mm3_per_N:.3g} mm^3/N (q0 = thinnest section / E = "
                    f"{self.q0_mm3_per_N:.3g} mm^3/N)") if name == "clamp_compliance" else ""
            lines.append(f"  {name} {v:.4g} {spread}{unit}")
        if "clamp_compliance" not in self.free:
            lines.append("  clamp_compliance not fitted or not identified (see the warnings; fewer than "
                         f"{MIN_POINTS_FOR_CLAMP} points are never enough): rigid clamp")
        lines += [f"  ({a:g}, {b:g}) mm: measured {m:.5g}, calibrated {p:.5g} N/mm ({100 * (p / m - 1):+.2f} %)"
                  for a, b, m, p in zip(self.x_mm, self.y_mm, self.measured_N_per_mm, self.predicted_N_per_mm)]
        lines += [f"  warning: {w}" for w in self.warnings]
        return "\n".join(lines)


#: The clamp compliance is kept only if it lowers chi^2 by more than this (chi^2 with 1 dof, 95 %). [-]
CLAMP_CHI_SQUARE_GAIN = 3.84


def calibrate_solid(solid_map, x_mm, y_mm, measured_N_per_mm, *, fit_clamp: bool | None = None,
                    uncertainty: float = DEFAULT_RELATIVE_UNCERTAINTY) -> SolidCalibration:
    """Fit the modulus scale and, where the points identify it, the clamp compliance (module doc).

    With ``fit_clamp`` None the clamp compliance is fitted with three points or more and kept only
    where the points identify it: off its bound, a chi^2 lower by more than
    :data:`CLAMP_CHI_SQUARE_GAIN` than the modulus alone (a likelihood-ratio test at 95 %), and a
    plausible modulus beside it; otherwise the modulus-alone fit is returned with a warning saying why.
    ``fit_clamp`` True or False forces either fit. Other parameters as :func:`_calibrate_solid`.
    """
    if fit_clamp is not None:
        return _calibrate_solid(solid_map, x_mm, y_mm, measured_N_per_mm, fit_clamp=fit_clamp,
                                uncertainty=uncertainty)
    alone = _calibrate_solid(solid_map, x_mm, y_mm, measured_N_per_mm, fit_clamp=False, uncertainty=uncertainty)
    if alone.measured_N_per_mm.size < MIN_POINTS_FOR_CLAMP:
        return alone
    both = _calibrate_solid(solid_map, x_mm, y_mm, measured_N_per_mm, fit_clamp=True, uncertainty=uncertainty)
    if "clamp_compliance" in both.at_bound:
        return both                                   # the points say: rigid
    gain = alone.chi_square - both.chi_square
    s = both.modulus_scale
    why = ("its modulus scale {:.3g} beside it is implausible".format(s)
           if not PLAUSIBLE_MODULUS_SCALE[0] <= s <= PLAUSIBLE_MODULUS_SCALE[1] else
           f"it lowers chi^2 by only {gain:.3g} (< {CLAMP_CHI_SQUARE_GAIN})" if gain <= CLAMP_CHI_SQUARE_GAIN else None)
    if why is None:
        return both
    note = (f"clamp compliance not identified by these points: fitted beside the modulus it is "
            f"{both.parameters['clamp_compliance']:.3g} q0 (chi^2 {both.chi_square:.3g}/{both.degrees_of_freedom} "
            f"against {alone.chi_square:.3g}/{alone.degrees_of_freedom} with the modulus alone), but {why}; the "
            "modulus alone is given, with rigid clamps")
    return dataclasses.replace(alone, warnings=alone.warnings + (note,))


def _calibrate_solid(solid_map, x_mm, y_mm, measured_N_per_mm, *, fit_clamp: bool,
                     uncertainty: float = DEFAULT_RELATIVE_UNCERTAINTY) -> SolidCalibration:
    """One fit: the modulus scale and, with ``fit_clamp``, the clamp compliance of ``solid_map``'s part.

    Parameters
    ----------
    solid_map : stiffness.solid_map.SolidStiffnessMap
        The rigidly clamped solid (its patch and read face are used). [-]
    x_mm, y_mm, measured_N_per_mm : array_like
        Probe points on the machined face and their stiffness. [mm], [N/mm]
    fit_clamp : bool
        Fit the clamp compliance beside the modulus. [-]
    uncertainty : float
        Relative standard uncertainty of every point. [-]
    """
    from scipy.interpolate import PchipInterpolator

    x, y = np.asarray(x_mm, float).reshape(-1), np.asarray(y_mm, float).reshape(-1)
    m = np.asarray(measured_N_per_mm, float).reshape(-1)
    if m.size == 0 or m.size != x.size or np.any(~np.isfinite(m)) or np.any(m <= 0):
        raise InvalidParameterError("solid calibration: measured stiffness must be finite and > 0 N/mm, one per point")
    model = solid_map.model
    thinnest = float(model.describe().get("thinnest_mm") or solid_map.wall.thickness_mm)
    q0 = thinnest / model.part.material.E_MPa
    c_rigid = 1.0 / np.asarray(solid_map.stiffness_N_per_mm(x, y), float)
    free = ("modulus_scale", "clamp_compliance") if fit_clamp else ("modulus_scale",)
    if fit_clamp:
        pts = solid_map.face_points(x, y)
        grid = np.asarray(COMPLIANCE_GRID)
        table = np.vstack([c_rigid] + [SpringClampedSolid(solid_map, q * q0).compliance_at(pts) for q in grid[1:]])
        axis = np.log1p(grid / grid[1])
        c1 = PchipInterpolator(axis, table, axis=0, extrapolate=False)

        def compliance(s, qn):
            t = np.log1p(min(s * qn, grid[-1]) / grid[1])   # beyond the grid: its softest clamp
            return c1(t) / s
    else:
        def compliance(s, qn):
            return c_rigid / s
    names = list(free)

    def residual(p):
        s, qn = p[0], (p[1] if fit_clamp else 0.0)
        return (1.0 / compliance(s, qn) - m) / (uncertainty * m)

    lower = np.array([_BOUNDS[n][0] for n in names])
    upper = np.array([_BOUNDS[n][1] for n in names])
    x0 = np.array([float(np.mean(c_rigid * m))] + ([0.3] if fit_clamp else []))   # closed-form s for rigid
    x0 = np.clip(x0, lower + 1e-9, upper - 1e-9)
    sol, at = _fit_with_bound_decision(residual, x0, lower, upper)
    jac = sol.jac
    try:
        cov = np.linalg.inv(jac.T @ jac)
        sd = np.sqrt(np.abs(np.diag(cov)))
    except np.linalg.LinAlgError:
        sd = np.full(len(names), np.inf)
    at_bound = tuple(names[i] for i in at)
    chi2 = float(np.sum(sol.fun ** 2))
    dof = int(m.size - (len(names) - len(at_bound)))
    predicted = 1.0 / compliance(sol.x[0], sol.x[1] if fit_clamp else 0.0)
    warnings = _misfit_warnings(chi2, dof, x, y, m, predicted) + _identifiability_warnings(names, jac, at_bound, y)
    warnings = [w.replace("calibrated plate", "calibrated solid") for w in warnings]
    if not PLAUSIBLE_MODULUS_SCALE[0] <= sol.x[0] <= PLAUSIBLE_MODULUS_SCALE[1]:
        warnings.append(f"modulus scale {sol.x[0]:.3g} (E = {sol.x[0] * model.part.material.E_MPa:.4g} MPa) is "
                        f"implausible for {model.part.material.E_MPa:g} MPa material: the solid misses the part "
                        "(its clamps, geometry or read face) or the points' units, rather than the modulus")
    if fit_clamp and "clamp_compliance" not in at_bound and sol.x[0] * sol.x[1] >= COMPLIANCE_GRID[-1]:
        warnings.append(f"clamp compliance {sol.x[1]:.3g} q0 reaches the end of the solved grid "
                        f"({COMPLIANCE_GRID[-1]:g} q0): the clamp is softer than the model spans; check the clamps")
    return SolidCalibration(free=free, parameters={n: float(v) for n, v in zip(names, sol.x)},
                            standard_deviation={n: (0.0 if n in at_bound else float(v)) for n, v in zip(names, sd)},
                            at_bound=at_bound, chi_square=chi2, degrees_of_freedom=dof, uncertainty=uncertainty,
                            x_mm=x, y_mm=y, measured_N_per_mm=m, predicted_N_per_mm=np.asarray(predicted, float),
                            q0_mm3_per_N=q0, warnings=tuple(warnings))
