"""Plate FE parameters fitted to the measured stiffness points (D.2 Table 1).

What the measurements say. At Yw = -6 mm the measured stiffness is 2500,
3333, 5000, 3333, 2500 N/mm (Xw = -10 ... -240 mm). The nominal plate
(E = 70 GPa, 9.5 mm, rigid clamp) gives about 1792, 3012, 3445, 3012, 1792
N/mm there: its centre/edge ratio is already 1.92 — a cantilever plate with
free side edges is much softer near its free corners than at mid-length,
so the measured 2:1 is *not* evidence of a compliant clamp by itself — but
it is 28-31 % softer than the measurements at the centre and the ends and
only 10 % softer at Xw = -67.5 / -182.5 mm. No clamp compliance can make a
plate stiffer than the rigid clamp, so the nominal model cannot reach any
measured value; something stiffens the real wall (an effective modulus or
thickness above nominal, a shorter free height — the 101.6 mm may be the
overall depth of a 4 x 4 x 3/8 in tee, leaving 92.1 mm above the flange,
which alone stiffens the wall by about (101.6/92.1)^3 = 1.34 —, or a
contact that spreads the load).

The model fitted here. Up to three parameters:

* ``modulus_scale`` = E_eff / E: the effective bending rigidity (it stands for
  any of the stiffening causes above, which single-height data cannot tell apart);
* ``clamp_compliance_center`` and ``clamp_compliance_edge``: the rotational
  compliance of the clamp per unit length, c(x) = c_c + (c_e - c_c) (2u/L)^2
  with u = x + L/2 (a T-flange held more firmly at mid-length than at its
  ends), in units of the nominal plate's own rotational compliance H/D (1
  means a clamp as compliant as the wall); k_theta(x) = D / (H c(x)).

Residuals are in compliance, the measured quantity, weighted by the
measurement's resolution: 2500, 3333 and 5000 N/mm are exactly 1/0.4, 1/0.3
and 1/0.2 um/N, i.e. the table's compliances are rounded to 0.1 um/N, so we
take sigma = 0.1/sqrt(12) um/N (uniform rounding). That resolution is 12 %,
17 % and 25 % of the three values: the data cannot discriminate finely.

Findings (10 mm fit mesh; the report lists the numbers):

* ``free=("modulus_scale",)`` (the default): scale 1.317 +/- 0.052,
  chi^2 = 7.3 for 4 degrees of freedom — residuals within the rounding;
  the centre/edge ratio stays the nominal plate's 1.92 (a uniform scale
  cannot change it). 1.32 is close to (101.6/92.1)^3 = 1.34, the free-height
  hypothesis above.
* all three free: chi^2 = 2.5 for 2 degrees of freedom, but the optimum is
  unphysical and not identified — scale 5.2 +/- 1.0 with the edge compliance
  20 +/- 11 (correlation 0.96) and the centre compliance at its bound 0; its
  centre/edge ratio is 1.74, further from 2 than the nominal plate: the
  compliance-weighted fit trades the ratio for the intermediate points.

So the measured 2:1 is reproduced within the data's resolution by the
nominal plate's own free-edge effect (1.92), and a clamp compliance varying
along the flange is neither needed nor identifiable from five points at one
height. What no variant can represent: the height dependence (all points are
at Yw = -6 mm), asymmetry along the length, and stiffening that is not a
uniform scale of the bending rigidity.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass

import numpy as np

from calibration_data.geometry import PROBING_LINE_Y_MM
from stiffness.maps import Wall
from stiffness.measured import measured_points
from stiffness.plate import (DEFAULT_PLATE_MESH_MM, PlateModel, PlateStiffnessMap, assemble_plate,
                             bottom_edge_spring_matrix)
from stiffness.thickness import ThicknessField
from thinwall_base.errors import FitError, InvalidParameterError

__all__ = ["CalibrationResult", "CalibratedStiffnessMap", "calibrate_plate", "calibrated_map",
           "calibrated_plate_model", "PARAMETER_NAMES", "FREE_NAMES", "DEFAULT_FREE", "COMPLIANCE_RESOLUTION_MM_PER_N",
           "DEFAULT_RELATIVE_UNCERTAINTY", "CORRELATION_LIMIT"]

PARAMETER_NAMES = ("modulus_scale", "clamp_compliance_center", "clamp_compliance_edge")
#: Names ``free`` accepts: the three above, or "clamp_compliance" (one compliance along the whole clamp).
FREE_NAMES = PARAMETER_NAMES + ("clamp_compliance",)
#: Parameters fitted by default (see the module docstring for the choice).
DEFAULT_FREE = ("modulus_scale",)
#: Compliance floor that stands for "rigid" in the clamp spring (relative to H/D). [-]
_RIGID_FLOOR = 1e-6


def calibrated_plate_model(wall: Wall, parameters, *, mesh_size_mm: float = DEFAULT_PLATE_MESH_MM,
                           thickness: ThicknessField | None = None) -> PlateModel:
    """Plate model for ``parameters`` = (modulus_scale, clamp_compliance_center, clamp_compliance_edge).

    Parameters
    ----------
    wall : Wall
        Nominal wall (its E is scaled). [-]
    parameters : sequence of 3 floats
        See the module docstring; compliances in units of H/D_nominal. [-]
    mesh_size_mm : float
        Plate element size. [mm]
    thickness : ThicknessField or None
        Thickness field (the nominal D for the clamp units uses ``wall.thickness_mm``). [mm]
    """
    scale, c_c, c_e = (float(p) for p in parameters)
    if not (math.isfinite(scale) and scale > 0):
        raise InvalidParameterError(f"modulus_scale must be > 0, got {scale!r}")
    if not (math.isfinite(c_c) and math.isfinite(c_e) and c_c >= 0 and c_e >= 0):
        raise InvalidParameterError(f"clamp compliances must be >= 0, got {c_c!r}, {c_e!r}")
    D0 = wall.youngs_modulus_MPa * wall.thickness_mm**3 / (12.0 * (1.0 - wall.poisson_ratio**2))
    H, L = wall.height_mm, wall.length_mm
    model_wall = dataclasses.replace(wall, youngs_modulus_MPa=wall.youngs_modulus_MPa * scale)
    if "bottom" not in wall.clamped:   # no bottom clamp, no clamp spring: only the modulus scale applies
        if c_c or c_e:
            raise InvalidParameterError("clamp compliances need a clamped bottom edge; this wall is clamped on "
                                        f"{', '.join(wall.clamped)}")
        return PlateModel(wall=model_wall, mesh_size_mm=mesh_size_mm, thickness=thickness)

    def k_theta(x_mm):
        u2 = (2.0 * (np.asarray(x_mm) + L / 2.0) / L) ** 2
        return D0 / (H * (c_c + (c_e - c_c) * u2 + _RIGID_FLOOR))

    return PlateModel(wall=model_wall, mesh_size_mm=mesh_size_mm, thickness=thickness,
                      base_rotation_stiffness_N_per_rad=k_theta)


@dataclass(frozen=True, slots=True, kw_only=True)
class CalibrationResult:
    """Fitted parameters, their uncertainty and the residuals at the measured points.

    ``standard_deviation`` and ``correlation`` come from the Jacobian at the optimum,
    cov = (J^T J)^-1 with residuals weighted by the measurement resolution (known sigma);
    fixed parameters have standard deviation 0.
    """

    parameters: dict
    free: tuple
    at_bound: tuple
    standard_deviation: dict
    correlation: np.ndarray
    x_mm: np.ndarray
    y_mm: np.ndarray
    measured_N_per_mm: np.ndarray
    predicted_N_per_mm: np.ndarray
    nominal_N_per_mm: np.ndarray
    chi_square: float
    degrees_of_freedom: int
    compliance_sigma_mm_per_N: np.ndarray
    uncertainty: str
    center_edge_ratio: dict
    message: str
    n_evaluations: int
    fit_mesh_size_mm: float
    warnings: tuple = ()
    #: One-sided 95 % upper limit of each parameter at its lower bound (linearised). [-]
    upper_limit_95: dict = dataclasses.field(default_factory=dict)

    @property
    def residuals_N_per_mm(self) -> np.ndarray:
        """Model minus measurement. [N/mm]"""
        return self.predicted_N_per_mm - self.measured_N_per_mm

    @property
    def relative_residuals(self) -> np.ndarray:
        """Model / measurement - 1. [-]"""
        return self.predicted_N_per_mm / self.measured_N_per_mm - 1.0

    def as_dict(self) -> dict:
        return {"parameters": dict(self.parameters), "free": list(self.free), "at_bound": list(self.at_bound),
                "standard_deviation": dict(self.standard_deviation),
                "upper_limit_95": dict(self.upper_limit_95),
                "correlation": self.correlation.tolist(), "chi_square": self.chi_square,
                "degrees_of_freedom": self.degrees_of_freedom,
                "compliance_sigma_mm_per_N": np.asarray(self.compliance_sigma_mm_per_N).tolist(),
                "uncertainty": self.uncertainty, "warnings": list(self.warnings),
                "points": [{"x_mm": float(x), "y_mm": float(y), "measured_N_per_mm": float(m),
                            "calibrated_N_per_mm": float(p), "nominal_plate_N_per_mm": float(n),
                            "residual_N_per_mm": float(p - m), "relative_residual": float(p / m - 1.0)}
                           for x, y, m, p, n in zip(self.x_mm, self.y_mm, self.measured_N_per_mm,
                                                    self.predicted_N_per_mm, self.nominal_N_per_mm)],
                "center_edge_ratio": dict(self.center_edge_ratio), "message": self.message,
                "n_evaluations": self.n_evaluations, "fit_mesh_size_mm": self.fit_mesh_size_mm}


class _FastPlate:
    """K(scale, c) = scale * K_bending + K_clamp(c) on one assembly (E enters K linearly)."""

    def __init__(self, wall: Wall, mesh_size_mm: float, thickness: ThicknessField | None):
        self.wall = wall
        self.spring = "bottom" in wall.clamped
        self.base = PlateModel(wall=wall, mesh_size_mm=mesh_size_mm, thickness=thickness,
                               base_rotation_stiffness_N_per_rad=1.0 if self.spring else None)
        self.system = assemble_plate(self.base)
        self.bending = self.system.stiffness
        if self.spring:
            self.bending = (self.bending - bottom_edge_spring_matrix(self.base, self.system, 1.0)).tocsr()

    def map(self, params) -> PlateStiffnessMap:
        model = calibrated_plate_model(self.wall, params, mesh_size_mm=self.base.mesh_size_mm,
                                       thickness=self.base.thickness)
        K = params[0] * self.bending
        if self.spring:
            K = K + bottom_edge_spring_matrix(self.base, self.system, model.base_rotation_stiffness_N_per_rad)
        return PlateStiffnessMap(model, system=dataclasses.replace(self.system, stiffness=K.tocsr()))


#: Default resolution of the measured compliance: D.2 Table 1's 2500, 3333, 5000 N/mm are
#: exactly 1/(0.4, 0.3, 0.2 um/N), i.e. compliances rounded to 0.1 um/N. [mm/N]
COMPLIANCE_RESOLUTION_MM_PER_N = 1e-4
#: Mesh of the fit: point stiffness within 0.03 % of a 2.5 mm mesh. [mm]
FIT_MESH_MM = 10.0
_BOUNDS = {"modulus_scale": (0.05, 20.0), "clamp_compliance_center": (0.0, 50.0),
           "clamp_compliance_edge": (0.0, 50.0), "clamp_compliance": (0.0, 50.0)}
_NOMINAL = {"modulus_scale": 1.0, "clamp_compliance_center": 0.0, "clamp_compliance_edge": 0.0,
            "clamp_compliance": 0.0}
#: Default standard uncertainty of measured stiffness points given by the user (relative). [-]
DEFAULT_RELATIVE_UNCERTAINTY = 0.05


def calibrate_plate(wall: Wall = Wall(), x_mm=None, y_mm=None, stiffness_N_per_mm=None, *, free=None,
                    thickness: ThicknessField | None = None, relative_uncertainty: float | None = None,
                    compliance_resolution_mm_per_N: float | None = None,
                    fit_mesh_size_mm: float = FIT_MESH_MM) -> CalibrationResult:
    """Fit modulus scale and clamp compliance to measured stiffness points of any wall.

    Residuals are in compliance (the measured quantity: deflection per force), weighted by
    the measurement uncertainty: either a relative uncertainty of each measured value
    (default :data:`DEFAULT_RELATIVE_UNCERTAINTY`, 5 %, for points you give) or, for D.2
    Table 1 (no points given), its rounding, sigma = resolution / sqrt(12).

    Parameters
    ----------
    wall : Wall
        Nominal wall (dimensions, material, clamped edges). [-]
    x_mm, y_mm, stiffness_N_per_mm : array_like or None
        Measured points, workpiece frame; None = D.2 Table 1 from ``calibration_data``. [mm], [N/mm]
    free : sequence of str or None
        Parameters to fit, from :data:`FREE_NAMES`: "modulus_scale"; "clamp_compliance" (one
        rotational compliance along the whole bottom clamp) or the profile
        "clamp_compliance_center" / "clamp_compliance_edge". None = all three of
        :data:`PARAMETER_NAMES` for D.2 Table 1 (today's behaviour), and for given points
        ("modulus_scale", "clamp_compliance") when the bottom edge is clamped, else
        ("modulus_scale",). The others stay nominal (scale 1, rigid clamp). [-]
    thickness : ThicknessField or None
        Thickness field of the wall. [mm]
    relative_uncertainty : float or None
        Standard uncertainty of each measurement relative to its value. [-]
    compliance_resolution_mm_per_N : float or None
        Rounding step of the measured compliance (alternative to ``relative_uncertainty``). [mm/N]
    fit_mesh_size_mm : float
        Plate element size used in the fit. [mm]

    Returns
    -------
    CalibrationResult
        With ``warnings`` naming parameters the points do not identify (correlation above
        :data:`CORRELATION_LIMIT`, no sensitivity, or at a bound).

    Raises
    ------
    FitError
        Fewer points than free parameters, or the optimiser failed.
    """
    if x_mm is None and y_mm is None and stiffness_N_per_mm is None:
        x, y, k = measured_points()
        thesis_points = True
    elif x_mm is None or y_mm is None or stiffness_N_per_mm is None:
        raise InvalidParameterError("calibrate_plate: give x_mm, y_mm and stiffness_N_per_mm together, or none")
    else:
        x, y, k = (np.array(v, dtype=float) for v in np.broadcast_arrays(
            *(np.asarray(v, dtype=float).reshape(-1) for v in (x_mm, y_mm, stiffness_N_per_mm))))
        thesis_points = False
    if free is None:
        free = (PARAMETER_NAMES if thesis_points else
                ("modulus_scale", "clamp_compliance") if "bottom" in wall.clamped else ("modulus_scale",))
    free = tuple(free)
    unknown = [p for p in free if p not in FREE_NAMES]
    if unknown or not free or len(set(free)) != len(free):
        raise InvalidParameterError(
            f"free parameters must be distinct names from {', '.join(FREE_NAMES)}, got {free!r}")
    if "clamp_compliance" in free and set(free) & {"clamp_compliance_center", "clamp_compliance_edge"}:
        raise InvalidParameterError("free: clamp_compliance (uniform) excludes clamp_compliance_center/_edge")
    if set(free) - {"modulus_scale"} and "bottom" not in wall.clamped:
        raise InvalidParameterError(f"free: the clamp compliance is a spring along the bottom clamp, and this wall "
                                    f"is clamped on {', '.join(wall.clamped)} only; fit modulus_scale alone")
    if np.any(~np.isfinite(k)) or np.any(k <= 0):
        raise InvalidParameterError("measured stiffness must be finite and > 0 N/mm")
    wall.check_points(x, y)
    if x.size < len(free):
        raise FitError(f"calibration of {len(free)} parameters needs at least {len(free)} measured points, "
                       f"got {x.size}")
    sigma, uncertainty = _compliance_sigma(k, thesis_points, relative_uncertainty, compliance_resolution_mm_per_N)
    fast = _FastPlate(wall, fit_mesh_size_mm, thickness)

    def full(p):
        values = dict(_NOMINAL)
        values.update(zip(free, p))
        if "clamp_compliance" in free:   # one compliance along the whole clamp
            values["clamp_compliance_center"] = values["clamp_compliance_edge"] = values["clamp_compliance"]
        return np.array([values[n] for n in PARAMETER_NAMES])

    def residual(p):
        return (1.0 / fast.map(full(p)).stiffness_N_per_mm(x, y) - 1.0 / k) / sigma

    nominal_map = fast.map(full([_NOMINAL[n] for n in free]))
    nominal = nominal_map.stiffness_N_per_mm(x, y)
    start = {"modulus_scale": float(np.mean(k / nominal)), "clamp_compliance_center": 0.05,
             "clamp_compliance_edge": 0.2, "clamp_compliance": 0.1}
    lower = [_BOUNDS[n][0] for n in free]
    upper = [_BOUNDS[n][1] for n in free]
    x0 = np.clip([start[n] for n in free], np.array(lower) * 1.001, np.array(upper) * 0.999)
    sol, at_bound_idx = _fit_with_bound_decision(residual, x0, np.array(lower), np.array(upper))
    params = full(sol.x)
    dof = int(x.size - len(free))
    # uncertainty of the parameters off their bounds (a parameter at a bound has no
    # two-sided standard deviation: reported as NaN, listed in ``at_bound``, with a
    # one-sided 95 % upper limit from the linearised sensitivity at the bound; the profile is
    # curved, so the linearised limit is conservative: on pocketed_rib 0.037 where the
    # profile's Delta chi^2 = 2.71 falls near 0.027)
    interior = np.array([i for i in range(len(free)) if i not in at_bound_idx], dtype=int)
    std_free = np.full(len(free), np.nan)
    corr = np.full((len(free), len(free)), np.nan)
    if interior.size:
        J = sol.jac[:, interior]
        try:
            cov = np.linalg.inv(J.T @ J)
            s_int = np.sqrt(np.abs(np.diag(cov)))
            std_free[interior] = s_int
            corr[np.ix_(interior, interior)] = cov / np.outer(s_int, s_int)
        except np.linalg.LinAlgError:
            pass
    upper_limit = {}
    if at_bound_idx:
        try:
            cov_all = np.linalg.inv(sol.jac.T @ sol.jac)
            for i in at_bound_idx:
                upper_limit[free[i]] = float(lower[i] + ONE_SIDED_95 * math.sqrt(abs(cov_all[i, i])))
        except np.linalg.LinAlgError:
            pass
    at_bound = tuple(free[i] for i in at_bound_idx)
    std = dict.fromkeys(FREE_NAMES, 0.0)
    std.update(zip(free, std_free.tolist()))
    fitted = fast.map(params)
    predicted = fitted.stiffness_N_per_mm(x, y)
    if thesis_points:
        ratio = {"calibrated": _center_edge(fitted), "nominal_plate": _center_edge(nominal_map),
                 "x_center_mm": -wall.length_mm / 2, "x_edge_mm": EDGE_X_MM, "y_mm": PROBING_LINE_Y_MM}
        centre = np.argmin(np.abs(x + wall.length_mm / 2))
        edge = np.argmin(np.abs(x - EDGE_X_MM))
        ratio["measured"] = float(k[centre] / k[edge])
    else:
        ratio = {}
    corr.flags.writeable = False
    parameters = dict(zip(PARAMETER_NAMES, params.tolist()))
    if "clamp_compliance" in free:
        parameters["clamp_compliance"] = parameters["clamp_compliance_center"]
    return CalibrationResult(parameters=parameters, free=free, at_bound=at_bound,
                             standard_deviation=std, correlation=corr, x_mm=x, y_mm=y, measured_N_per_mm=k,
                             predicted_N_per_mm=predicted, nominal_N_per_mm=nominal,
                             chi_square=float(np.sum(sol.fun**2)), degrees_of_freedom=dof,
                             compliance_sigma_mm_per_N=sigma, uncertainty=uncertainty,
                             center_edge_ratio=ratio, message=str(sol.message),
                             n_evaluations=int(sol.nfev), fit_mesh_size_mm=float(fit_mesh_size_mm),
                             upper_limit_95=upper_limit,
                             warnings=tuple(_identifiability_warnings(free, sol.jac, at_bound, y)
                                            + _misfit_warnings(float(np.sum(sol.fun**2)), dof, x, y, k, predicted)))


#: z of a one-sided 95 % limit. [-]
ONE_SIDED_95 = 1.6448536269514722
#: A parameter near its lower bound stays there unless moving it off lowers the weighted residual
#: along its direction by more than this (in units of the measurement sigma). The decision is
#: made on the gradient at the bound (KKT), not on where the optimiser happened to stop: an
#: optimiser's last step next to a bound flips with the BLAS kernel, thread count and CPU. [-]
BOUND_GRADIENT_MARGIN = 1e-3
#: Candidates for "at the bound": within this many of their own standard deviations of it. [-]
_NEAR_BOUND_SIGMA = 0.1
#: Forward step of the one-sided derivative at a bound (parameter units). [-]
_BOUND_STEP = 1e-4


@dataclass(frozen=True, slots=True)
class _Solution:
    x: np.ndarray
    fun: np.ndarray
    jac: np.ndarray          # weighted residual Jacobian over every free parameter
    nfev: int
    message: str


def _least_squares(residual, x0, lower, upper):
    import scipy.optimize   # here: a calibration read back from the disk cache needs none (start-up time)

    sol = scipy.optimize.least_squares(residual, x0, bounds=(lower, upper),
                                       x_scale=0.1, diff_step=1e-4, xtol=1e-10, ftol=1e-12)
    if not sol.success:
        raise FitError(f"calibration did not converge: {sol.message}")
    return sol


def _fit_with_bound_decision(residual, x0, lower, upper):
    """Least squares with a deterministic decision on which parameters sit at their lower bound.

    1. Fit every parameter within its bounds.
    2. Parameters within ``_NEAR_BOUND_SIGMA`` of their own sigma from the lower bound are
       candidates: fix them at the bound and refit the others.
    3. Keep a candidate at the bound unless the one-sided derivative there says the fit improves
       off it by more than :data:`BOUND_GRADIENT_MARGIN` (the KKT condition with a margin);
       release those and refit.
    Returns the solution (Jacobian over all parameters, one-sided at the bound) and the
    indices at the bound.
    """
    n = len(x0)
    sol = _least_squares(residual, x0, lower, upper)
    x = np.array(sol.x, dtype=float)
    nfev = int(sol.nfev)
    jac = np.array(sol.jac, dtype=float)
    try:
        sigma = np.sqrt(np.abs(np.diag(np.linalg.inv(jac.T @ jac))))
    except np.linalg.LinAlgError:
        sigma = np.full(n, np.inf)
    near = [i for i in range(n) if lower[i] == 0.0 and
            (sol.active_mask[i] < 0 or x[i] - lower[i] <= _NEAR_BOUND_SIGMA * sigma[i])]
    if not near:
        return _Solution(x, np.asarray(sol.fun), jac, nfev, str(sol.message)), ()
    at_bound = list(near)
    while True:
        fixed = np.array(at_bound, dtype=int)
        rest = np.array([i for i in range(n) if i not in at_bound], dtype=int)
        x_r = x.copy()
        x_r[fixed] = lower[fixed]

        def restricted(q, x_r=x_r, rest=rest):
            z = x_r.copy()
            z[rest] = q
            return residual(z)

        if rest.size:
            sub = _least_squares(restricted, np.clip(x[rest], lower[rest], upper[rest]), lower[rest], upper[rest])
            x_r[rest] = sub.x
            nfev += int(sub.nfev)
        r0 = residual(x_r)
        nfev += 1
        full_jac = np.empty((r0.size, n))
        if rest.size:
            full_jac[:, rest] = sub.jac
        for i in fixed:   # one-sided derivative into the feasible side
            z = x_r.copy()
            z[i] += _BOUND_STEP
            full_jac[:, i] = (residual(z) - r0) / _BOUND_STEP
            nfev += 1
        # d(chi^2/2)/dp_i = J_i . r; moving off the bound helps if it is negative
        slope = np.array([full_jac[:, i] @ r0 / max(np.linalg.norm(full_jac[:, i]), 1e-300) for i in fixed])
        release = [int(i) for i, g in zip(fixed, slope) if g < -BOUND_GRADIENT_MARGIN]
        if not release:
            message = f"{sol.message}; {len(fixed)} parameter(s) held at the lower bound by the one-sided gradient"
            return _Solution(x_r, r0, full_jac, nfev, message), tuple(int(i) for i in fixed)
        for i in release:
            at_bound.remove(i)
        # released parameters restart just off the bound; the others from the restricted fit
        x = x_r.copy()
        x[release] = lower[release] + np.maximum(sigma[release], 1e-3)
        if not at_bound:
            free_sol = _least_squares(residual, np.clip(x, lower, upper), lower, upper)
            return (_Solution(np.asarray(free_sol.x), np.asarray(free_sol.fun), np.asarray(free_sol.jac),
                              nfev + int(free_sol.nfev), str(free_sol.message)), ())


def _compliance_sigma(k: np.ndarray, thesis_points: bool, relative: float | None, resolution: float | None):
    """Standard uncertainty of each measured compliance [mm/N] and a sentence saying which."""
    if relative is not None and resolution is not None:
        raise InvalidParameterError("give relative_uncertainty or compliance_resolution_mm_per_N, not both")
    if relative is None and resolution is None:
        if thesis_points:
            resolution = COMPLIANCE_RESOLUTION_MM_PER_N
        else:
            relative = DEFAULT_RELATIVE_UNCERTAINTY
    if resolution is not None:
        if not (math.isfinite(resolution) and resolution > 0):
            raise InvalidParameterError(f"compliance_resolution_mm_per_N must be > 0 mm/N, got {resolution!r}")
        sigma = np.full(k.shape, resolution / math.sqrt(12.0))
        return sigma, f"compliance rounded to {resolution:g} mm/N: sigma = {sigma[0]:.3g} mm/N (uniform rounding)"
    if not (math.isfinite(relative) and relative > 0):
        raise InvalidParameterError(f"relative_uncertainty must be > 0, got {relative!r}")
    return relative / k, f"{100 * relative:g} % of each measured value (standard uncertainty)"


#: Parameters correlated beyond this (|r|) are reported as not separately identifiable. [-]
CORRELATION_LIMIT = 0.99


#: A chi-square above its upper CHI_SQUARE_WARNING_Q point gets a warning: the model misses the points. [-]
CHI_SQUARE_WARNING_Q = 0.99


def chi_square_quantile(q: float, dof: int) -> float:
    """Upper point of chi-square with ``dof`` degrees of freedom (Wilson-Hilferty; within about 1 % for
    dof >= 3 at q = 0.99, enough for a warning threshold). [-]"""
    from statistics import NormalDist

    z = NormalDist().inv_cdf(q)
    return dof * (1.0 - 2.0 / (9 * dof) + z * math.sqrt(2.0 / (9 * dof))) ** 3


def _misfit_warnings(chi_square: float, dof: int, x, y, measured, predicted) -> list[str]:
    """The calibrated plate misses the points by more than their uncertainty allows: say where, and why it may."""
    if dof < 1 or not chi_square > chi_square_quantile(CHI_SQUARE_WARNING_Q, dof):
        return []
    rel = (predicted - measured) / measured
    i = int(np.argmax(np.abs(rel)))
    return [f"chi^2 = {chi_square:.3g} for {dof} degree(s) of freedom is above its "
            f"{100 * CHI_SQUARE_WARNING_Q:g} % point ({chi_square_quantile(CHI_SQUARE_WARNING_Q, dof):.3g}): the "
            f"calibrated plate misses the points by more than their assumed uncertainty (largest residual "
            f"{100 * rel[i]:+.0f} % at x={x[i]:g}, y={y[i]:g} mm); check the points, the clamped edges, the "
            f"thickness and the pockets of the part, or the uncertainty"]


def _identifiability_warnings(free, jac: np.ndarray, at_bound, y_mm: np.ndarray) -> list[str]:
    """Warnings for parameters the points do not identify, from the weighted Jacobian at the optimum."""
    out = []
    norms = np.linalg.norm(jac, axis=0)
    dead = [free[i] for i in np.flatnonzero(norms <= 1e-9 * max(float(norms.max()), 1e-300))]
    for name in dead:
        out.append(f"{name} is not identifiable: the measured points are insensitive to it")
    live = [i for i in range(len(free)) if free[i] not in dead]
    if len(live) >= 2:
        Jn = jac[:, live] / norms[live]
        sv = np.linalg.svd(Jn, compute_uv=False)
        one_height = np.ptp(y_mm) < 1e-9
        where = " (all points are at one height)" if one_height else ""
        if sv[-1] <= 1e-7 * sv[0]:
            rank = int(np.sum(sv > 1e-7 * sv[0]))
            names = ", ".join(free[i] for i in live)
            return out + [f"{names} are not identifiable from these points{where}: they determine only {rank} "
                          f"combination(s) of them (condition number {sv[0] / max(sv[-1], 1e-300):.3g}); fit fewer "
                          f"parameters or add points"]
        cov = np.linalg.inv(Jn.T @ Jn)
        d = np.sqrt(np.diag(cov))
        corr = cov / np.outer(d, d)
        for a in range(len(live)):
            for b in range(a + 1, len(live)):
                r = abs(float(corr[a, b]))
                if r > CORRELATION_LIMIT:
                    out.append(f"{free[live[a]]} and {free[live[b]]} are not separately identifiable from these "
                               f"points{where}: correlation {r:.3f} > {CORRELATION_LIMIT}; fix one (e.g. fit "
                               f"modulus_scale alone) or add points at other heights")
    for name in at_bound:
        out.append(f"{name} is held at its lower bound {_BOUNDS[name][0]:g}: moving it off would fit the points "
                   f"worse (one-sided gradient), so it has no two-sided uncertainty, only a one-sided upper limit")
    return out


#: Edge point of the centre/edge ratio (the measured P1). [mm]
EDGE_X_MM = -10.0


def _center_edge(plate: PlateStiffnessMap) -> float:
    """k(mid-length) / k(Xw = -10 mm) at the measurement height. [-]"""
    k = plate.stiffness_N_per_mm(np.array([-plate.wall.length_mm / 2, EDGE_X_MM]), PROBING_LINE_Y_MM)
    return float(k[0] / k[1])


class CalibratedStiffnessMap(PlateStiffnessMap):
    """The plate with fitted modulus scale and clamp compliance profile. [N/mm]

    Parameters
    ----------
    result : CalibrationResult
        A fit from :func:`calibrate_plate`. [-]
    wall : Wall
        The nominal wall the fit was made for. [-]
    thickness : ThicknessField or None
        Thickness field. [mm]
    """

    name = "calibrated"

    def __init__(self, result: CalibrationResult, wall: Wall = Wall(), *, mesh_size_mm: float = DEFAULT_PLATE_MESH_MM,
                 thickness: ThicknessField | None = None):
        params = [result.parameters[n] for n in PARAMETER_NAMES]
        super().__init__(calibrated_plate_model(wall, params, mesh_size_mm=mesh_size_mm, thickness=thickness))
        # queries are validated against the nominal wall (same dimensions)
        self.wall = wall
        self.calibration = result

    def describe(self) -> dict:
        return {**super().describe(), "model": self.name, "calibration": self.calibration.as_dict()}


@functools.lru_cache(maxsize=8)
def _cached_fit(wall: Wall, free: tuple) -> CalibrationResult:
    return calibrate_plate(wall, free=free)


def calibrated_map(wall: Wall = Wall(), *, free=None, mesh_size_mm: float = DEFAULT_PLATE_MESH_MM,
                   thickness: ThicknessField | None = None, points=None,
                   relative_uncertainty: float | None = None) -> CalibratedStiffnessMap:
    """Calibrate the plate to measured points and return its map (D.2 fits of a uniform wall are cached).

    Parameters
    ----------
    wall : Wall
        Nominal wall. [-]
    free : sequence of str or None
        Fitted parameters; None = :data:`DEFAULT_FREE` for D.2 Table 1, the default of
        :func:`calibrate_plate` for given points. [-]
    mesh_size_mm : float
        Element size of the returned map. [mm]
    thickness : ThicknessField or None
        Thickness field. [mm]
    points : (x_mm, y_mm, stiffness_N_per_mm) or None
        The wall's own measured points; None = D.2 Table 1. [mm, mm, N/mm]
    relative_uncertainty : float or None
        Measurement uncertainty for given points (default 5 %). [-]
    """
    if points is None:
        free = DEFAULT_FREE if free is None else free
        result = (_cached_fit(wall, tuple(free)) if thickness is None
                  else calibrate_plate(wall, free=free, thickness=thickness))
    else:
        x, y, k = _points(points)
        result = _disk_cached(calibrate_plate, wall, x, y, k, free=free, thickness=thickness,
                              relative_uncertainty=relative_uncertainty)
    return CalibratedStiffnessMap(result, wall, mesh_size_mm=mesh_size_mm, thickness=thickness)


def _cache_key(*args, **kwargs) -> str:
    """Digest of a calibration's inputs: the wall's fields, the points' and thickness field's values."""
    import hashlib

    h = hashlib.sha256()

    def feed(value):
        if isinstance(value, np.ndarray) or (isinstance(value, (list, tuple)) and value
                                             and all(isinstance(v, (int, float)) for v in value)):
            a = np.ascontiguousarray(np.asarray(value, dtype=float))
            h.update(repr(a.shape).encode() + a.tobytes())
        elif isinstance(value, ThicknessField):
            for name in ("x_mm", "y_mm", "thickness_mm", "source", "breaks_x_mm", "breaks_y_mm"):
                feed(getattr(value, name))
        elif isinstance(value, (list, tuple)):
            h.update(b"(")
            for v in value:
                feed(v)
            h.update(b")")
        else:   # Wall (a dataclass of numbers and names), str, float, None: repr is exact
            h.update(repr(value).encode())
        h.update(b"|")

    for value in args:
        feed(value)
    for name in sorted(kwargs):
        h.update(name.encode())
        feed(kwargs[name])
    return h.hexdigest()[:32]


def _disk_cached(fit, *args, **kwargs) -> CalibrationResult:
    """``fit(*args, **kwargs)``, read back from the disk cache when the same inputs were fitted by the same code.

    A part's calibration is the same at every command on the part (issue 20 §4: ``thinwall control
    --part`` spent half its time importing scipy.optimize and fitting). The cache is
    :func:`structure.cache.cache_dir` (``$THINWALL_CACHE_DIR``, ``off`` disables it) / ``calibration`` /
    the digest of the stiffness package's source, so a result of other code is never read back; an
    unreadable entry is fitted again.
    """
    import pickle

    from structure.cache import cache_dir, code_digest
    from thinwall_base.outputs import atomic_write_bytes

    base = cache_dir()
    if base is None:
        return fit(*args, **kwargs)
    folder = base / "calibration" / code_digest("stiffness", "thinwall_base")
    file = folder / f"{_cache_key(*args, **kwargs)}.pkl"
    try:
        result = pickle.loads(file.read_bytes())
        if isinstance(result, CalibrationResult):
            return result
    except (OSError, pickle.UnpicklingError, EOFError, AttributeError, TypeError, ValueError):
        pass
    result = fit(*args, **kwargs)
    try:
        file.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_bytes(file, pickle.dumps(result), force=True)
    except OSError:   # a read-only cache folder: the result is still right, only not kept
        pass
    return result


def _points(points):
    """(x_mm, y_mm, stiffness_N_per_mm) arrays from a 3-sequence; one clear error otherwise."""
    try:
        x, y, k = points
    except (TypeError, ValueError):
        raise InvalidParameterError("points must be (x_mm, y_mm, stiffness_N_per_mm) arrays") from None
    return x, y, k


def _build_calibrated(wall, *, mesh_size_mm=None, thickness=None, points=None):
    """Registry factory (stiffness.registry)."""
    return calibrated_map(wall, thickness=thickness, points=points,
                          mesh_size_mm=DEFAULT_PLATE_MESH_MM if mesh_size_mm is None else mesh_size_mm)
