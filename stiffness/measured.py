"""Stiffness map fitted through measured points along the length (thesis Fig 3.5 / 4.1).

The thesis measured the static stiffness of the T-profile at five points of
the line Yw = -6 mm (paper D.2, Table 1: 2500, 3333, 5000, 3333, 2500 N/mm at
Xw = -10, -67.5, -125, -182.5, -240 mm), fitted a parabola through them
(§3.2.2.3, Fig 3.5) and used that parabola, extrapolated over the whole
length (Fig 4.1) and taken constant over the height, in every simulation.

A least-squares parabola through those five points does not pass through
them: it peaks at about 4286 N/mm at Xw = -125 mm (not 5000) and falls to
about 2036 N/mm at the ends Xw = 0 and -250 mm. That is what "a parabolic fit"
of the printed table gives; at the centre it is 14 % below the measured
5000 N/mm (the measurement is 17 % above the fit).
"""

from __future__ import annotations

import math

import numpy as np

from stiffness.maps import TRUST_BAND_THICKNESSES, StiffnessMap, Wall
from thinwall_base.errors import FitError, InputFileError, InvalidParameterError

__all__ = ["MeasuredStiffnessMap", "measured_map", "measured_map_from_points", "measured_points",
           "fit_polynomial_stiffness"]

#: Name of the calibration_data table with the D.2 Table 1 measurements.
MEASURED_TABLE = "stiffness_measured"

#: Points at which a fitted polynomial is checked for positivity over the length. [-]
_POSITIVITY_SAMPLES = 2001
#: Points whose heights differ by more than this lie on several lines, not one probing line. [mm]
HEIGHT_SPREAD_MM = 1.0


def fit_polynomial_stiffness(x_mm, stiffness_N_per_mm, degree: int = 2) -> np.ndarray:
    """Least-squares polynomial k(x) through measured points.

    Parameters
    ----------
    x_mm : array_like
        Positions along the length, workpiece frame. [mm]
    stiffness_N_per_mm : array_like
        Measured stiffness at those positions. [N/mm]
    degree : int
        Polynomial degree (2 = the thesis's parabola). [-]

    Returns
    -------
    ndarray
        Coefficients, highest power first (``numpy.polyval`` order), for x in mm. [N/mm per mm^i]

    Raises
    ------
    FitError
        Fewer distinct positions than ``degree + 1``.
    """
    x = np.asarray(x_mm, dtype=float).reshape(-1)
    k = np.asarray(stiffness_N_per_mm, dtype=float).reshape(-1)
    if x.shape != k.shape:
        raise InvalidParameterError(
            f"measured stiffness: {x.size} positions but {k.size} stiffness values")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(k))):
        raise InvalidParameterError("measured stiffness: positions [mm] and stiffness [N/mm] must be finite")
    if np.any(k <= 0):
        raise InvalidParameterError(
            f"measured stiffness must be > 0 N/mm, got {k[k <= 0][0]!r}")
    if not (isinstance(degree, (int, np.integer)) and degree >= 0):
        raise InvalidParameterError(f"polynomial degree must be an integer >= 0, got {degree!r}")
    distinct = len(set(x.tolist()))   # not np.unique: it imports numpy.ma (start-up time of thinwall control)
    if distinct < degree + 1:
        raise FitError(f"a degree-{degree} fit needs at least {degree + 1} distinct positions, "
                       f"got {distinct}")
    # Centre and scale x before the Vandermonde solve (x ~ 1e2 mm, x^2 ~ 1e4), then
    # convert back to coefficients in plain x [mm] (Horner in u = (x - centre) / scale).
    centre, scale = x.mean(), max(float(np.ptp(x)), 1.0)
    coef_u = np.linalg.lstsq(np.vander((x - centre) / scale, degree + 1), k, rcond=None)[0]
    poly_x = coef_u[:1]
    for c in coef_u[1:]:
        poly_x = np.polyadd(np.polymul(poly_x, [1.0 / scale, -centre / scale]), [c])
    return np.asarray(poly_x, dtype=float).copy()


class MeasuredStiffnessMap(StiffnessMap):
    """Least-squares polynomial k(x) through measured points, constant over the height.

    Parameters
    ----------
    x_mm : array_like
        Measured positions along the length, workpiece frame. [mm]
    stiffness_N_per_mm : array_like
        Measured stiffness. [N/mm]
    wall : Wall
        The wall the map covers (its length bounds the valid Xw). [-]
    degree : int
        Polynomial degree, default 2 (the thesis's parabola). [-]
    y_mm : array_like or None
        Heights of the measurements (recorded for reports; the map is constant
        over the height). [mm]

    Raises
    ------
    FitError
        Too few distinct points, or the polynomial is not positive over the whole length.
    """

    name = "measured"
    near_clamp_band = False   # measured data: no thin-plate model error near the clamp

    def __init__(self, x_mm, stiffness_N_per_mm, *, wall: Wall = Wall(), degree: int = 2, y_mm=None):
        super().__init__(wall)
        self.degree = int(degree)
        self.coefficients = fit_polynomial_stiffness(x_mm, stiffness_N_per_mm, degree)
        self.coefficients.flags.writeable = False
        self.x_points_mm = np.array(x_mm, dtype=float).reshape(-1)
        self.k_points_N_per_mm = np.array(stiffness_N_per_mm, dtype=float).reshape(-1)
        self.y_points_mm = (np.full_like(self.x_points_mm, np.nan) if y_mm is None
                            else np.broadcast_to(np.asarray(y_mm, dtype=float), self.x_points_mm.shape).copy())
        for arr in (self.x_points_mm, self.k_points_N_per_mm, self.y_points_mm):
            arr.flags.writeable = False
        # The fit is extrapolated over the whole length (Fig 4.1); it must stay positive there.
        xs = np.linspace(-wall.length_mm, 0.0, _POSITIVITY_SAMPLES)
        k_min = float(np.min(np.polyval(self.coefficients, xs)))
        if not (math.isfinite(k_min) and k_min > 0):
            raise FitError(f"the degree-{degree} fit through the measured stiffness is not positive over "
                           f"the wall length (minimum {k_min:g} N/mm); use a lower degree")

    def _evaluate(self, x_mm, y_mm):
        return np.polyval(self.coefficients, x_mm) + 0.0 * y_mm

    @property
    def height_spread_mm(self) -> float:
        """Spread of the measured points' heights (0 when unknown or on one line). [mm]"""
        y = self.y_points_mm[np.isfinite(self.y_points_mm)]
        return float(np.ptp(y)) if y.size else 0.0

    def warnings_for(self, x_mm, y_mm, band_thicknesses: float = TRUST_BAND_THICKNESSES) -> list[str]:
        """Besides the checks of every map: points measured at several heights, fitted as one line."""
        out = super().warnings_for(x_mm, y_mm, band_thicknesses)
        if self.height_spread_mm > HEIGHT_SPREAD_MM:
            y = self.y_points_mm[np.isfinite(self.y_points_mm)]
            out.append(f"the measured points lie at Yw = {y.max():g} .. {y.min():g} mm, but the measured model "
                       "fits one k(x) for every height (constant over the height, as the thesis's parabola): "
                       "points at different heights are averaged as if the stiffness did not change with the "
                       "height; use --model separable (each point brought to one line by the beam's height "
                       "ratio) or calibrated (the plate)")
        return out

    def residuals_N_per_mm(self) -> np.ndarray:
        """Fit minus measurement at the measured points. [N/mm]"""
        return np.polyval(self.coefficients, self.x_points_mm) - self.k_points_N_per_mm

    def describe(self) -> dict:
        return {"model": self.name, "degree": self.degree,
                "coefficients_highest_power_first": self.coefficients.tolist(),
                "points": [{"x_mm": float(x), "y_mm": float(y), "stiffness_N_per_mm": float(k)}
                           for x, y, k in zip(self.x_points_mm, self.y_points_mm, self.k_points_N_per_mm)],
                "residuals_N_per_mm": self.residuals_N_per_mm().tolist()}


def measured_points():
    """The measured stiffness points of paper D.2, Table 1, from ``calibration_data``.

    Returns
    -------
    x_mm, y_mm, stiffness_N_per_mm : ndarray
        Positions [mm] (workpiece frame) and measured stiffness [N/mm].

    Raises
    ------
    InputFileError
        The table is missing or lacks a column.
    """
    from calibration_data.load import load_columns

    # the numeric columns without pandas: this table is all ``thinwall control`` reads (start-up time)
    columns = load_columns(MEASURED_TABLE, ("x_mm", "y_mm", "stiffness_N_per_mm"))
    return columns["x_mm"], columns["y_mm"], columns["stiffness_N_per_mm"]


def measured_map(wall: Wall = Wall(), degree: int = 2, *, x_mm=None, stiffness_N_per_mm=None) -> MeasuredStiffnessMap:
    """The thesis's measured-stiffness map: a polynomial through D.2 Table 1.

    Parameters
    ----------
    wall : Wall
        The wall. [-]
    degree : int
        Polynomial degree (2 = the thesis's parabola, Fig 3.5/4.1). [-]
    x_mm, stiffness_N_per_mm : array_like, optional
        Explicit measured points; default: the ``stiffness_measured`` table. [mm], [N/mm]

    Returns
    -------
    MeasuredStiffnessMap
    """
    if (x_mm is None) != (stiffness_N_per_mm is None):
        raise InvalidParameterError("measured_map: give both x_mm and stiffness_N_per_mm, or neither")
    y = None
    if x_mm is None:
        x_mm, y, stiffness_N_per_mm = measured_points()
    return MeasuredStiffnessMap(x_mm, stiffness_N_per_mm, wall=wall, degree=degree, y_mm=y)


def measured_map_from_points(wall: Wall = Wall(), degree: int = 2, points=None) -> MeasuredStiffnessMap:
    """The measured map through ``points`` = (x_mm, y_mm, stiffness_N_per_mm) of this wall; None = D.2 Table 1.

    The points are checked against the wall (in mm, on it). The map is a polynomial in x only:
    points at several heights are fitted together, as if the stiffness did not vary over the
    height (the separable map adds the height dependence). [mm, mm, N/mm]
    """
    if points is None:
        return measured_map(wall, degree)
    try:
        x, y, k = (np.asarray(v, dtype=float).reshape(-1) for v in points)
    except (TypeError, ValueError):
        raise InvalidParameterError("points must be (x_mm, y_mm, stiffness_N_per_mm) arrays") from None
    if not (x.size == y.size == k.size):
        raise InvalidParameterError(f"points: {x.size} x, {y.size} y and {k.size} stiffness values")
    wall.check_points(x, y)
    return MeasuredStiffnessMap(x, k, wall=wall, degree=degree, y_mm=y)
