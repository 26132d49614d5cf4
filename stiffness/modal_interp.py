"""Modal parameters between tapped points.

A tap test gives a :class:`~stiffness.frf.ModalFRF` at a few points; the SLE
models want one at every tool position. :func:`interpolate_modal` interpolates
each mode's parameters piecewise linearly between the tapped points:

* natural frequency and damping ratio, mode by mode (mode r at one point is
  taken to be mode r at the next: fit every point with the same mode count);
* the static compliance either from the FRFs themselves (``static_from="frfs"``,
  default: the modal compliances and the residual are interpolated, so H(0)
  is the linear interpolation of the points' own H(0)), or from a static
  stiffness map (``static_from="map"``: the interpolated modes are scaled so
  that H(0) = 1/k(x, y) of the map).

Points on one line (usually the same height y, along the wall) interpolate
along that line, and a query must lie on it; points that span an area are
triangulated (Delaunay) and interpolated linearly over each triangle. A query
outside the tapped span is refused; with ``extrapolate=True`` it takes the
values of the nearest tapped point and a warning says so.
"""

from __future__ import annotations

import warnings

import numpy as np

from stiffness.frf import ModalFRF
from thinwall_base.errors import InvalidParameterError, OutOfDomainError

__all__ = ["interpolate_modal", "static_limit_ratio", "static_limit_warning", "first_mode_warning",
           "STATIC_RATIO_FACTOR", "MODE_RATIO_FACTOR"]

_STATIC_FROM = ("frfs", "map")


def _as_modal(item) -> ModalFRF:
    modes = getattr(item, "modes", item)  # a ModalFit carries its ModalFRF as .modes
    if not isinstance(modes, ModalFRF):
        raise InvalidParameterError(f"frfs_at_points: expected ModalFRF or ModalFit items, got {type(item).__name__}")
    if not (np.isfinite(modes.x_mm) and np.isfinite(modes.y_mm)):
        raise InvalidParameterError("frfs_at_points: every FRF needs its tapped point (x_mm, y_mm)")
    return modes


def _weights(points, x, y, extrapolate):
    """Interpolation weights of the tapped points at (x, y), shape (n_points,)."""
    centre = points.mean(axis=0)
    extent = float(np.ptp(points, axis=0).max())
    tol = 1e-6 * max(extent, 1.0)
    q = np.array([x, y]) - centre
    _, s, vt = np.linalg.svd(points - centre)
    rank = int(np.sum(s > tol))
    span = f"x {points[:, 0].min():g}..{points[:, 0].max():g} mm, y {points[:, 1].min():g}..{points[:, 1].max():g} mm"
    nearest = int(np.argmin(np.hypot(*(points - [x, y]).T)))
    w_near = np.eye(points.shape[0])[nearest]

    def outside(why):
        if not extrapolate:
            raise OutOfDomainError(f"point ({x:g}, {y:g}) mm lies outside the tapped points ({span}): {why}; "
                                   "pass extrapolate=True (CLI: --extrapolate) to use the nearest tapped point")
        distance = float(np.hypot(*(points[nearest] - [x, y])))
        warnings.warn(f"interpolate_modal: ({x:g}, {y:g}) mm is outside the tapped points ({span}); "
                      f"using the nearest one ({points[nearest, 0]:g}, {points[nearest, 1]:g}) mm, "
                      f"{distance:.1f} mm away", UserWarning, stacklevel=3)
        return w_near

    if rank == 1:
        t = (points - centre) @ vt[0]
        tq = q @ vt[0]
        if abs(q @ vt[1]) > tol:
            return outside(f"off the line of the tapped points by {abs(q @ vt[1]):.3g} mm")
        order = np.argsort(t)
        ts = t[order]
        if tq < ts[0] - tol or tq > ts[-1] + tol:
            return outside("beyond the end of their line")
        j = int(np.clip(np.searchsorted(ts, tq) - 1, 0, ts.size - 2))
        a = float(np.clip((tq - ts[j]) / (ts[j + 1] - ts[j]), 0.0, 1.0))
        w = np.zeros(points.shape[0])
        w[order[j]], w[order[j + 1]] = 1.0 - a, a
        return w
    from scipy.spatial import Delaunay

    tri = Delaunay(points)
    simplex = int(tri.find_simplex([x, y], tol=tol))
    if simplex < 0:
        return outside("outside their convex hull")
    b = tri.transform[simplex, :2] @ (np.array([x, y]) - tri.transform[simplex, 2])
    w = np.zeros(points.shape[0])
    w[tri.simplices[simplex]] = np.r_[b, 1.0 - b.sum()]
    return w


def interpolate_modal(frfs_at_points, x_mm: float, y_mm: float, *, static_from: str = "frfs",
                      stiffness_map=None, extrapolate: bool = False) -> ModalFRF:
    """The modal FRF at (x_mm, y_mm), interpolated between tapped points.

    Parameters
    ----------
    frfs_at_points : sequence of ModalFRF or ModalFit
        One per tapped point (at least two), each with its point set and the same mode count.
    x_mm, y_mm : float
        The query point, workpiece frame. [mm]
    static_from : {"frfs", "map"}
        Static compliance H(0) from the FRFs (default) or from ``stiffness_map``.
    stiffness_map : StiffnessMap, optional
        Needed with ``static_from="map"``. [N/mm]
    extrapolate : bool
        Outside the tapped span, use the nearest tapped point (with a warning) instead of refusing.

    Returns
    -------
    ModalFRF
        At the query point. [Hz, -, mm/N]
    """
    if static_from not in _STATIC_FROM:
        raise InvalidParameterError(f"static_from: expected 'frfs' or 'map', got {static_from!r}")
    if static_from == "map" and stiffness_map is None:
        raise InvalidParameterError("static_from='map' needs stiffness_map")
    modal = [_as_modal(item) for item in frfs_at_points]
    if len(modal) < 2:
        raise InvalidParameterError(f"frfs_at_points: at least two tapped points needed, got {len(modal)}")
    counts = {m.natural_frequency_Hz.size for m in modal}
    if len(counts) > 1:
        listing = ", ".join(f"{m.natural_frequency_Hz.size} at ({m.x_mm:g}, {m.y_mm:g})" for m in modal)
        raise InvalidParameterError(f"frfs_at_points: mode counts differ ({listing}); "
                                    "fit every point with the same n_modes")
    points = np.array([[m.x_mm, m.y_mm] for m in modal])
    if np.unique(points, axis=0).shape[0] != points.shape[0]:
        raise InvalidParameterError("frfs_at_points: two FRFs at the same point")
    w = _weights(points, float(x_mm), float(y_mm), extrapolate)

    def blend(name):
        return w @ np.array([np.atleast_1d(getattr(m, name)) for m in modal])

    out = ModalFRF(natural_frequency_Hz=blend("natural_frequency_Hz"), damping_ratio=blend("damping_ratio"),
                   modal_compliance_mm_per_N=blend("modal_compliance_mm_per_N"),
                   residual_mm_per_N=float(blend("residual_mm_per_N")[0]), x_mm=float(x_mm), y_mm=float(y_mm))
    if static_from == "frfs":
        return out
    k = float(np.asarray(stiffness_map.stiffness_N_per_mm(np.array([x_mm]), np.array([y_mm]))).reshape(-1)[0])
    h0 = out.static_compliance_mm_per_N
    if not (np.isfinite(k) and k > 0 and h0 > 0):
        raise InvalidParameterError(f"cannot scale to the map at ({x_mm:g}, {y_mm:g}) mm: k = {k:g} N/mm, "
                                    f"interpolated H(0) = {h0:g} mm/N")
    return out.scaled_compliance(1.0 / (k * h0))


#: H(0)·k beyond this factor either way is not the tap test's known factor of about 2 but a unit slip
#: (m/N labelled mm/N: 1e-3) or the wrong point. [-]
STATIC_RATIO_FACTOR = 3.0


def static_limit_warning(frf: ModalFRF, stiffness_N_per_mm: float, where: str) -> str | None:
    """A warning when an FRF's static limit H(0) is more than a factor 3 off 1/k of the map, else None."""
    ratio = static_limit_ratio(frf, stiffness_N_per_mm)
    if 1.0 / STATIC_RATIO_FACTOR <= ratio <= STATIC_RATIO_FACTOR:
        return None
    hint = (" (m/N labelled mm/N gives 1e-3, um/N gives 1e3)" if ratio < 1e-2 or ratio > 1e2 else "")
    return (f"{where}: static limit H(0)*k = {ratio:.3g}, beyond a factor {STATIC_RATIO_FACTOR:g} of the "
            f"stiffness map's 1/k at the tapped point ({stiffness_N_per_mm:.4g} N/mm): a unit slip in the FRF "
            f"file{hint}, the wrong point, or a wrong map")


#: The FE model's first natural frequency beyond this factor of the tap tests' lowest is flagged. [-]
MODE_RATIO_FACTOR = 1.25


def first_mode_warning(fe_first_Hz: float, tapped_Hz, where: str) -> str | None:
    """A warning when the FE model's first mode is more than 25 % off the tap tests' lowest fitted mode."""
    tapped = np.asarray(tapped_Hz, dtype=float)
    if tapped.size == 0 or not np.isfinite(fe_first_Hz):
        return None
    lowest = float(tapped.min())
    ratio = fe_first_Hz / lowest
    if 1.0 / MODE_RATIO_FACTOR <= ratio <= MODE_RATIO_FACTOR:
        return None
    return (f"{where}: the FE model's first mode {fe_first_Hz:.0f} Hz is {ratio:.2f} x the tap tests' lowest "
            f"fitted mode {lowest:.0f} Hz (beyond a factor {MODE_RATIO_FACTOR:g}): the model's mass, thickness or "
            "clamping differs from the part (or every tapped point sits on a node of the first mode); the "
            "frequency-domain models use the tap tests")


def static_limit_ratio(frf: ModalFRF, stiffness_N_per_mm: float) -> float:
    """H(0)·k: the FRF's own static limit over the static compliance 1/k of a map. [-]

    D.2's frequency-domain model takes the static stiffness from the tap-test
    FRF, its hybrid model from the direct static measurement (Table 1); the
    two differ only because the tap-test H(0) is not 1/k (about twice, per
    issue 9). Forcing H(0) = 1/k makes this ratio 1 and the two models
    identical by construction, so keep a measured FRF's own H(0).
    """
    return float(frf.static_compliance_mm_per_N * stiffness_N_per_mm)
