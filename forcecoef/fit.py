"""Cutting-force coefficients from whole-revolution average forces (Altintas' method).

For a trial at feed per tooth c the mean force on the tool over whole
revolutions is linear in c (thesis §3.2.2.2; :func:`forcecoef.model.
average_force_matrices`, any immersion)::

    F(c) = c * A @ [Ktc, Krc, Kac] + B @ [Kte, Kre, Kae]

with A and B fixed by the flutes, axial depth and immersion angles (A
carries the helix sign that multiplies Kac). Within a group of trials that
share A and B, each tool-frame axis is regressed on feed by least squares,
``F = intercept + slope * c``; then ``Kc = A^-1 slope`` and ``Ke = B^-1
intercept``.

A group whose trials differ in axial depth or radial immersion is fitted
jointly instead (:func:`fit_joint`): all trials' equations at once, with
shared coefficients.

Uncertainty: each trial's mean force carries the variance of a mean of its
revolutions (``cov(revolution means) / revolutions``, the variation between
revolutions) plus a between-trial part common to all (the scatter about the
line that the revolutions do not explain, estimated from the residuals by
moments). The three axes share one design, so the OLS slope and intercept
vectors have the sandwich covariance of these (:func:`_line_covariance`; with
equal trial variances it is the usual ``V S``, ``V = (X'X)^-1``, ``S`` the 3x3
residual covariance). It is carried through ``A^-1`` and ``B^-1``; 95 %
intervals use Student's t with ``n - 2`` degrees of freedom (:func:`_uncertainty`).

Linearity check (the premise of the method), per axis; each failure is a
warning in :attr:`FitDiagnostics.warnings` (and so in the CLI text, JSON and
plot), never silenced:

* ``R^2 < 0.95`` (:data:`R2_WARNING`);
* with at least 4 trials and 3 distinct feeds: the quadratic term of
  ``F = b0 + b1 c + b2 c^2`` is significant (t-test, p < 0.01) *and* bends the
  parabola away from its chord between the end feeds by more than 1 % of the
  largest mean force of that axis (so a curvature that noise-free synthetic data
  resolve but no user would see is not flagged);
* only two distinct feeds: linearity cannot be checked (also a warning).
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Iterator, Mapping, Sequence

import numpy as np

from forcecoef.averaging import TrialAverage
from forcecoef.model import CuttingCoefficients, average_force_matrices
from forcecoef.plausibility import coefficient_warnings, dimension_warnings
from thinwall_base.errors import FitError

__all__ = ["FitDiagnostics", "CoefficientFit", "fit", "fit_group", "fit_joint", "AXES", "COEFFICIENT_NAMES",
           "COEFFICIENT_UNITS", "COEFFICIENT_KEY_UNITS", "R2_WARNING", "CURVATURE_P_VALUE", "CURVATURE_FRACTION",
           "r_squared", "student_t_quantile", "recording_warnings", "files_without_offset",
           "dimension_warnings_of"]

AXES = ("Fx", "Fy", "Fz")
COEFFICIENT_NAMES = ("Ktc", "Krc", "Kac", "Kte", "Kre", "Kae")
#: Unit of each coefficient as printed: cutting N/mm^2, edge N/mm.
COEFFICIENT_UNITS = {"Ktc": "N/mm^2", "Krc": "N/mm^2", "Kac": "N/mm^2", "Kte": "N/mm",
                     "Kre": "N/mm", "Kae": "N/mm"}
#: ...and as written in keys and column names (``Ktc_N_per_mm2``).
COEFFICIENT_KEY_UNITS = {name: {"N/mm^2": "N_per_mm2", "N/mm": "N_per_mm"}[unit]
                         for name, unit in COEFFICIENT_UNITS.items()}
#: R^2 below this flags an axis as not linear in feed.
R2_WARNING = 0.95
#: Significance of the quadratic term that flags curvature.
CURVATURE_P_VALUE = 0.01
#: ...if the curvature also moves the force by more than this fraction of its largest value.
CURVATURE_FRACTION = 0.01


@dataclass(frozen=True, slots=True, kw_only=True)
class FitDiagnostics:
    """Everything behind one group's coefficients.

    Parameters
    ----------
    group : str
    rpm : float or None
        Spindle speed of the group (None if its trials differ). [rev/min]
    files : tuple of str
        Recordings, sorted by feed then file.
    feeds_mm_per_tooth : ndarray, shape (n,)
        Feed of each trial. [mm]
    mean_forces_N : ndarray, shape (n, 3)
        Whole-revolution mean Fx, Fy, Fz on the tool (tool frame). [N]
    fitted_N, residuals_N : ndarray, shape (n, 3)
        Straight-line values and measured minus fitted. [N]
    slope_N_per_mm : ndarray, shape (3,)
        dF/dc per axis. [N/mm]
    intercept_N : ndarray, shape (3,)
        F at c = 0 per axis. [N]
    r2 : ndarray, shape (3,)
        Coefficient of determination per axis (NaN when undefined). [-]
    curvature_p : ndarray, shape (3,)
        p-value of the quadratic term per axis (NaN when not tested). [-]
    curvature_fraction : ndarray, shape (3,)
        Largest departure of the quadratic from the line over the feeds,
        relative to the largest |mean force| of the axis (NaN when not tested). [-]
    ci95 : Mapping
        Coefficient name -> (low, high) 95 % interval (read-only); NaN with two
        trials. [N/mm^2, N/mm]
    covariance : ndarray, shape (6, 6)
        Covariance of [Ktc, Krc, Kac, Kte, Kre, Kae]. [(N/mm^2)^2 ...]
    dof : int
        Residual degrees of freedom, n - 2. [-]
    A, B : ndarray, shape (3, 3)
        Average-force matrices of the group. [N/mm per N/mm^2, N per N/mm]
    windows_s : tuple of (float, float)
        Averaging window of each trial. [s]
    revolutions : tuple of int
        Revolutions averaged in each trial. [-]
    warnings : tuple of str
        Linearity and data-quality warnings (empty when none).
    trials : tuple of TrialAverage
        The averages fitted, in the order above.
    """

    group: str
    rpm: float | None
    files: tuple[str, ...]
    feeds_mm_per_tooth: np.ndarray
    mean_forces_N: np.ndarray
    fitted_N: np.ndarray
    residuals_N: np.ndarray
    slope_N_per_mm: np.ndarray
    intercept_N: np.ndarray
    r2: np.ndarray
    curvature_p: np.ndarray
    curvature_fraction: np.ndarray
    ci95: Mapping[str, tuple[float, float]]
    covariance: np.ndarray
    dof: int
    A: np.ndarray
    B: np.ndarray
    windows_s: tuple[tuple[float, float], ...]
    revolutions: tuple[int, ...]
    warnings: tuple[str, ...]
    trials: tuple[TrialAverage, ...] = ()

    def __post_init__(self):
        for name in ("feeds_mm_per_tooth", "mean_forces_N", "fitted_N", "residuals_N",
                     "slope_N_per_mm", "intercept_N", "r2", "curvature_p", "curvature_fraction",
                     "covariance", "A", "B"):
            value = np.array(getattr(self, name), dtype=float)
            value.flags.writeable = False
            object.__setattr__(self, name, value)
        object.__setattr__(self, "ci95", MappingProxyType(dict(self.ci95)))


@dataclass(frozen=True, slots=True, kw_only=True)
class CoefficientFit:
    """Coefficients of one group with their diagnostics; unpacks as ``(coefficients, diagnostics)``."""

    group: str
    coefficients: CuttingCoefficients
    diagnostics: FitDiagnostics

    def __iter__(self) -> Iterator:
        yield self.coefficients
        yield self.diagnostics

    @property
    def rpm(self) -> float | None:
        return self.diagnostics.rpm

    @property
    def warnings(self) -> tuple[str, ...]:
        return self.diagnostics.warnings


def fit(averages: Sequence[TrialAverage]) -> tuple[CoefficientFit, ...]:
    """Fit every group of trials; groups sorted by spindle speed, then name.

    Parameters
    ----------
    averages : sequence of TrialAverage
        Whole-revolution means (:func:`forcecoef.averaging.average_trial`).

    Returns
    -------
    tuple of CoefficientFit
        One per group; each unpacks as ``(coefficients, diagnostics)``.

    Raises
    ------
    FitError
        No trials, a group with fewer than two distinct feeds, or a group
        of several depths/immersions that does not fix all six coefficients
        (:func:`fit_joint`).
    """
    if len(averages) == 0:
        raise FitError("no trials to fit")
    groups: dict[str, list[TrialAverage]] = {}
    for item in averages:
        groups.setdefault(item.group, []).append(item)

    def order(name):
        rpms = sorted({a.cut.rpm for a in groups[name]})
        return (rpms[0], name)

    results = []
    for name in sorted(groups, key=order):
        coefficients, diagnostics = fit_group(groups[name])
        results.append(CoefficientFit(group=name, coefficients=coefficients,
                                      diagnostics=diagnostics))
    return tuple(results)


def fit_group(averages: Sequence[TrialAverage]) -> tuple[CuttingCoefficients, FitDiagnostics]:
    """Coefficients of one group of trials that differ only in feed (module docstring).

    A group whose trials differ in depth or immersion is fitted jointly with
    shared coefficients instead (:func:`fit_joint`).

    Returns
    -------
    (CuttingCoefficients, FitDiagnostics)
    """
    items = sorted(averages, key=lambda a: (a.cut.feed_mm_per_tooth, a.file))
    if not items:
        raise FitError("no trials to fit")
    group = items[0].group
    common = _common_matrices(items, group)
    if common is None:            # several depths or immersions: one joint fit
        return fit_joint(items)
    A, B = common
    feeds = np.array([a.cut.feed_mm_per_tooth for a in items])
    distinct = np.unique(feeds)
    if distinct.size < 2:
        raise FitError(f"group {group!r}: fewer than two distinct feeds "
                       f"({', '.join(f'{c:g}' for c in distinct)} mm/tooth in {len(items)} "
                       f"trial(s)); a slope needs at least two")
    forces = np.vstack([a.mean_force_N for a in items])
    n = feeds.size
    X = np.column_stack([np.ones(n), feeds])
    beta, *_ = np.linalg.lstsq(X, forces, rcond=None)
    intercept, slope = beta[0], beta[1]
    fitted = X @ beta
    residuals = forces - fitted
    dof = n - 2
    A_inv, B_inv = np.linalg.inv(A), np.linalg.inv(B)
    kc = A_inv @ slope
    ke = B_inv @ intercept
    coefficients = CuttingCoefficients(ktc=kc[0], krc=kc[1], kac=kc[2], kte=ke[0], kre=ke[1],
                                       kae=ke[2])
    covariance, ci95 = _uncertainty(X, residuals, dof, A_inv, B_inv, np.concatenate([kc, ke]),
                                    _trial_covariances(items))
    r2 = r_squared(forces, residuals)
    curvature_p, curvature_fraction = _curvature(feeds, forces, distinct.size)
    warnings = _warnings(group, r2, curvature_p, curvature_fraction, distinct.size, items)
    warnings += _quality_warnings(group, items, B_inv, coefficients, ci95)
    rpms = {a.cut.rpm for a in items}
    diagnostics = FitDiagnostics(
        group=group, rpm=rpms.pop() if len(rpms) == 1 else None,
        files=tuple(a.file for a in items), feeds_mm_per_tooth=feeds, mean_forces_N=forces,
        fitted_N=fitted, residuals_N=residuals, slope_N_per_mm=slope, intercept_N=intercept,
        r2=r2, curvature_p=curvature_p, curvature_fraction=curvature_fraction, ci95=ci95,
        covariance=covariance, dof=dof, A=A, B=B,
        windows_s=tuple((a.window.start_s, a.window.end_s) for a in items),
        revolutions=tuple(a.window.revolutions for a in items), warnings=warnings,
        trials=tuple(items))
    return coefficients, diagnostics


def _common_matrices(items, group):
    """The shared (A, B) of the group, or None when its trials differ in tool or immersion."""
    A, B = average_force_matrices(items[0].tool, items[0].cut)
    scale = max(np.abs(A).max(), np.abs(B).max())
    for other in items[1:]:
        A2, B2 = average_force_matrices(other.tool, other.cut)
        if not (np.allclose(A, A2, rtol=1e-9, atol=1e-12 * scale)
                and np.allclose(B, B2, rtol=1e-9, atol=1e-12 * scale)):
            return None
    return A, B


def fit_joint(averages: Sequence[TrialAverage]) -> tuple[CuttingCoefficients, FitDiagnostics]:
    """Shared coefficients of trials at different depths or immersions (one tool material).

    Every trial's mean force is ``F_i = c_i A_i Kc + B_i Ke`` (closed-form
    matrices of its own cut); the 3n equations are solved for the six
    coefficients by least squares. The covariance is ``s^2 (M'M)^-1`` with the
    pooled residual variance of all axes (``3n - 6`` degrees of freedom), an
    approximation where the axes' noise differs. Trials at one feed whose
    designs are proportional (a depth series of one immersion) fix only
    ``a (Kc c + Ke)``: refused with that said; vary the feed too.

    The diagnostics' ``slope_N_per_mm``, ``intercept_N`` and curvature are
    NaN (there is no one line per axis); ``A``, ``B`` are those of the first
    trial (sorted by feed), used only for the offset-bias warning.
    """
    items = sorted(averages, key=lambda a: (a.cut.feed_mm_per_tooth, a.file))
    group = items[0].group
    matrices = [average_force_matrices(a.tool, a.cut) for a in items]
    feeds = np.array([a.cut.feed_mm_per_tooth for a in items])
    M = np.vstack([np.hstack([c * A, B]) for c, (A, B) in zip(feeds, matrices)])   # (3n, 6)
    forces = np.vstack([a.mean_force_N for a in items])
    y = forces.reshape(-1)
    rank = int(np.linalg.matrix_rank(M))
    if rank < 6:
        raise FitError(
            f"group {group!r}: its trials differ in depth or immersion but fix only {rank} of the "
            f"6 coefficients: at one feed a depth series gives only the combination "
            f"a (Kc c + Ke); add trials at other feeds, or give the cuts different groups")
    k, *_ = np.linalg.lstsq(M, y, rcond=None)
    fitted = (M @ k).reshape(-1, 3)
    residuals = forces - fitted
    dof = y.size - 6
    if dof >= 1:
        s2 = float(np.sum(residuals**2)) / dof
        covariance = s2 * np.linalg.inv(M.T @ M)
        half = student_t_quantile(0.975, dof) * np.sqrt(np.clip(np.diag(covariance), 0, None))
    else:
        covariance, half = np.full((6, 6), np.nan), np.full(6, np.nan)
    exact = () if dof >= 1 else (
        f"group {group}: exactly determined: {len(items)} trials give {y.size} equations for the 6 "
        f"coefficients, zero residual degrees of freedom: R^2 = 1 by construction, no intervals; add trials",)
    corner = ()
    if np.unique(feeds).size == 1 and any(a.tool.corner_radius_mm > 0 for a in items):
        # a flat end mill's depth series at one feed fixes only a (Kc c + Ke); the corner radius's
        # edge (db = dz / sin(kappa)) grows differently from the chip area, which is all that separates them
        corner = (f"group {group}: all trials at one feed ({feeds[0]:g} mm/tooth): Kc and Ke are separated only "
                  f"by the corner radius's geometry (its edge length and chip area grow differently with the "
                  f"depth; condition number of the design {np.linalg.cond(M):.3g}); vary the feed to separate "
                  f"them by the chip thickness",)
    ci95 = {n: (float(v - h), float(v + h)) for n, v, h in zip(COEFFICIENT_NAMES, k, half)}
    coefficients = CuttingCoefficients(ktc=k[0], krc=k[1], kac=k[2], kte=k[3], kre=k[4], kae=k[5])
    A, B = matrices[0]
    designs = len({(a.cut.axial_depth_mm, a.cut.radial_depth_mm, a.cut.milling) for a in items})
    warnings = (f"group {group}: joint fit of {len(items)} trials over {designs} depth/immersion "
                f"designs with shared coefficients; no per-axis line in feed, so no linearity "
                f"check",)
    warnings += exact + corner + _quality_warnings(group, items, np.linalg.inv(B), coefficients, ci95)
    rpms = {a.cut.rpm for a in items}
    nan3 = np.full(3, np.nan)
    diagnostics = FitDiagnostics(
        group=group, rpm=rpms.pop() if len(rpms) == 1 else None,
        files=tuple(a.file for a in items), feeds_mm_per_tooth=feeds, mean_forces_N=forces,
        fitted_N=fitted, residuals_N=residuals, slope_N_per_mm=nan3, intercept_N=nan3,
        r2=r_squared(forces, residuals), curvature_p=nan3, curvature_fraction=nan3, ci95=ci95,
        covariance=covariance, dof=dof, A=A, B=B,
        windows_s=tuple((a.window.start_s, a.window.end_s) for a in items),
        revolutions=tuple(a.window.revolutions for a in items), warnings=warnings,
        trials=tuple(items))
    return coefficients, diagnostics


# Student's t from thinwall_base.student_t, not scipy: importing scipy.stats costs about
# 1 s and scipy.special 0.2 s of a 0.6 s `thinwall fit` run (benchmarks/fit_process.py); for
# the integer degrees of freedom of a fit the closed forms agree with scipy to 1e-12.

def student_t_quantile(q, dof):
    """Quantile of Student's t with ``dof`` degrees of freedom at probability ``q``. [-]"""
    from thinwall_base.student_t import student_t_quantile as quantile

    return quantile(q, dof)


def _student_t_sf(t, dof):
    """Upper tail probability P(T > t) of Student's t with ``dof`` degrees of freedom. [-]"""
    from thinwall_base.student_t import student_t_sf

    return student_t_sf(t, dof)


def _trial_covariances(items) -> np.ndarray:
    """Covariance of each trial's mean force: between revolutions, and its baseline. [N^2]

    ``cov(revolution means) / revolutions`` (zero for a trial of one revolution:
    no scatter to measure) plus the variance of the removed baseline, which is
    common to all revolutions of the trial and so not in their scatter
    (shape (n, 3, 3)).
    """
    out = np.zeros((len(items), 3, 3))
    for k, a in enumerate(items):
        means = a.revolution_means_N
        if means.shape[0] >= 2:
            out[k] = np.cov(means, rowvar=False, ddof=1) / means.shape[0]
        out[k] += np.diag(a.baseline_variance_N2)
    return out


def _line_covariance(X, residuals, dof, trial_cov):
    """Covariance of [intercept, slope] of all axes, each shape (2, 2, 3, 3), in two parts.

    Each trial's mean carries its measured between-revolution variance ``Sigma_i``
    plus a common between-trial (lack-of-fit) part ``Tau`` estimated from the
    residuals by moments: ``E[R'R] = sum_i (1 - h_ii) (Sigma_i + Tau)``, clipped
    to be positive semi-definite. The OLS line's covariance is the sandwich
    ``sum_i a_i a_i' (Sigma_i + Tau)``, ``a_i = (X'X)^-1 x_i``; returned as the
    ``Sigma`` part and the ``Tau`` part (their sum is the covariance). With equal
    ``Sigma_i`` the sum is the usual ``(X'X)^-1 S``; where the residuals of a few
    trials are by chance smaller than the scatter within each trial implies, the
    measured scatter keeps the interval from shrinking below it.
    """
    V = np.linalg.inv(X.T @ X)
    a = X @ V                                             # (n, 2): row i is a_i
    leverage = np.sum(X * a, axis=1)
    rss = residuals.T @ residuals
    tau = (rss - np.einsum("i,ijk->jk", 1.0 - leverage, trial_cov)) / dof
    w, vec = np.linalg.eigh(0.5 * (tau + tau.T))
    tau = (vec * np.clip(w, 0.0, None)) @ vec.T
    within = np.einsum("ip,iq,ijk->pqjk", a, a, trial_cov)
    between = np.einsum("ip,iq->pq", a, a)[:, :, None, None] * tau
    return within, between


def _map_line(C, A_inv, B_inv):
    """Covariance (6, 6) of [Kc, Ke] from that of [intercept, slope] (2, 2, 3, 3)."""
    T = np.zeros((6, 6))
    maps = (A_inv, B_inv)                                 # Kc from the slope, Ke from the intercept
    for i, p in ((0, 1), (1, 0)):
        for j, q in ((0, 1), (1, 0)):
            T[3 * i:3 * i + 3, 3 * j:3 * j + 3] = maps[i] @ C[p, q] @ maps[j].T
    return T


def _uncertainty(X, residuals, dof, A_inv, B_inv, values, trial_cov=None):
    """Covariance (6, 6) and 95 % intervals of the coefficients (module docstring).

    The intervals use Student's t with ``n - 2`` degrees of freedom even where the
    within-trial part dominates: the between-trial part is estimated from the
    ``n - 2`` residual degrees of freedom, and with a handful of trials a moment
    estimate of it is often zero by chance (what t with the many within-trial
    degrees of freedom would then miss; measured: 85 % coverage at 3 N noise,
    benchmarks/fit_coverage.py, against 98 % this way).
    """
    nan6 = np.full((6, 6), np.nan)
    if dof < 1:
        ci = {name: (np.nan, np.nan) for name in COEFFICIENT_NAMES}
        return nan6, ci
    if trial_cov is None:
        trial_cov = np.zeros((X.shape[0], 3, 3))
    within, between = _line_covariance(X, residuals, dof, trial_cov)
    T = _map_line(within + between, A_inv, B_inv)
    t = student_t_quantile(0.975, dof)
    half = t * np.sqrt(np.clip(np.diag(T), 0.0, None))
    ci = {name: (float(v - h), float(v + h)) for name, v, h in zip(COEFFICIENT_NAMES, values, half)}
    return T, ci


def r_squared(forces, residuals):
    """R^2 per axis; NaN where the axis does not change with feed (to rounding, 1e-9 of it)."""
    ss_res = np.sum(residuals**2, axis=0)
    ss_tot = np.sum((forces - forces.mean(axis=0)) ** 2, axis=0)
    floor = forces.shape[0] * (1e-9 * np.max(np.abs(forces), axis=0)) ** 2
    defined = ss_tot > floor
    with np.errstate(divide="ignore", invalid="ignore"):
        r2 = np.where(defined, 1.0 - ss_res / np.where(defined, ss_tot, 1.0), np.nan)
    return r2


def _curvature(feeds, forces, n_distinct):
    n = feeds.size
    p = np.full(3, np.nan)
    fraction = np.full(3, np.nan)
    if n < 4 or n_distinct < 3:
        return p, fraction
    centre, span = feeds.mean(), np.ptp(feeds)
    u = (feeds - centre) / span                          # conditioning
    X = np.column_stack([np.ones(n), u, u * u])
    beta, *_ = np.linalg.lstsq(X, forces, rcond=None)
    residuals = forces - X @ beta
    dof = n - 3
    s2 = np.sum(residuals**2, axis=0) / dof
    v22 = np.linalg.inv(X.T @ X)[2, 2]
    # the quadratic departs from its chord over [u_min, u_max] by b2 * (width/2)^2 at mid-range
    width = u.max() - u.min()
    departure = np.abs(beta[2]) * (width / 2) ** 2
    scale = np.max(np.abs(forces), axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        tstat = np.where(s2 > 0, beta[2] / np.sqrt(s2 * v22), np.inf * np.sign(beta[2]))
        fraction = np.where(scale > 0, departure / scale, np.nan)
    p = 2.0 * _student_t_sf(np.abs(tstat), dof)
    p = np.where(departure == 0, 1.0, p)
    return p, fraction


def _quality_warnings(group, items, B_inv, coefficients, ci95):
    """Recording, baseline and plausibility warnings of a group (forcecoef.plausibility)."""
    out = list(recording_warnings(group, items))
    bare = files_without_offset(items)
    if bare:
        # an offset adds a constant to every trial's mean: the intercepts move, the
        # slopes do not, so Kc is unbiased and Ke moves by B^-1 @ offset
        bias = np.abs(B_inv).max(axis=1)
        out.append(f"group {group}: no zero offset removed in {', '.join(bare)} (no air cutting "
                   f"found; give air_start_s/air_end_s or offset_x_N/offset_y_N/offset_z_N in "
                   f"the trial table): Ke is biased by any dynamometer offset, a 1 N offset "
                   f"moves Kte, Kre, Kae by up to {bias[0]:.3g}, {bias[1]:.3g}, {bias[2]:.3g} "
                   f"N/mm (Kc is not affected)")
    out += dimension_warnings_of(group, items)
    out += coefficient_warnings(group, coefficients.as_dict(), ci95)
    return tuple(out)


def recording_warnings(group, items) -> tuple[str, ...]:
    """The warnings of each trial's recording and average (sampling rate, window...), group named."""
    return tuple(f"group {group}: {w}" for a in items for w in a.warnings)


def files_without_offset(items) -> list[str]:
    """Names of the recordings of ``items`` whose zero offset could not be removed (no air cutting)."""
    from pathlib import Path

    return [Path(a.file).name for a in items if a.baseline.kind == "none"]


def dimension_warnings_of(group, items) -> tuple[str, ...]:
    """Tool or cut dimensions of ``items`` that look like metres, each said once."""
    dims = []
    for a in items:
        dims += [w for w in dimension_warnings(
            diameter_mm=a.tool.diameter_mm, axial_depth_mm=a.cut.axial_depth_mm,
            radial_depth_mm=a.cut.radial_depth_mm, feed_mm_per_tooth=a.cut.feed_mm_per_tooth)
            if w not in dims]
    return tuple(f"group {group}: {w}" for w in dims)


def _warnings(group, r2, curvature_p, curvature_fraction, n_distinct, items):
    out = []
    if n_distinct < 3:
        out.append(f"group {group}: only {n_distinct} distinct feeds: linearity in feed cannot be "
                   f"checked" + ("" if len(items) > 2 else
                                 f" and no confidence interval exists: {len(items)} trials fix the two "
                                 f"parameters of each axis's line exactly (zero residual degrees of freedom, "
                                 f"so R^2 = 1 by construction and says nothing)"))
    for axis, value in zip(AXES, r2):
        if np.isfinite(value) and value < R2_WARNING and n_distinct >= 3:
            out.append(f"group {group}: {axis}: R^2 = {value:.3f} < {R2_WARNING}: the mean force "
                       f"is not linear in feed; coefficients from this axis are unreliable")
    for axis, p, frac in zip(AXES, curvature_p, curvature_fraction):
        if np.isfinite(p) and p < CURVATURE_P_VALUE and np.isfinite(frac) and frac > CURVATURE_FRACTION:
            out.append(f"group {group}: {axis}: curved in feed (quadratic term p = {p:.2g}; "
                       f"it bends {100 * frac:.1f} % of the force away from the chord between "
                       f"the end feeds)")
    short = [a.file for a in items if a.window.revolutions < 3]
    if short:
        out.append(f"group {group}: fewer than 3 revolutions averaged in {', '.join(short)}")
    return tuple(out)
