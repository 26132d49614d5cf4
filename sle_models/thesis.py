"""The thesis's peripheral-milling inputs, built from the shipped calibration data.

- cut, tool, coefficients: ``scenario_peripheral`` (thesis Table 3.4 = 4.1,
  coefficients Table 3.2; c = 0.107 mm/tooth as in the thesis's simulations;
  D.2's experiments ran at 0.1 mm/tooth);
- static stiffness: the least-squares parabola through D.2 Table 1
  (``stiffness.measured_map``, Fig 3.5/4.1), constant over the height;
- measured SLE: Table 6.3 (``sle_measured``), probed at Yw = -6 mm,
  Xw = -10 .. -230 mm every 20 mm;
- FRFs: the stiffness package's plate FE model (Kirchhoff, clamped bottom
  edge, Rayleigh damping C = 1 M + 2e-5 K of App. B.4), each FRF scaled so its
  static limit equals the measured map at that position (the thesis's
  tap-test FRFs, App. C.5 / D.2 Fig 5-6, are not tabulated).
"""

from __future__ import annotations

import numpy as np

from calibration_data.geometry import PROBING_LINE_Y_MM
from sle_models.prediction import MeasuredSLE, SLECase
from thinwall_base.errors import InvalidParameterError

__all__ = ["peripheral_scenario", "measured_sle_table", "probe_positions_mm", "wall_positions_mm",
           "thesis_case", "FRF_SOURCES", "thesis_frfs"]

#: FE models the FRFs can come from, and how their static limit is set.
FRF_SOURCES = ("plate", "beam")
FRF_SCALINGS = ("measured", "fe")


def peripheral_scenario():
    """Tool, cut and coefficients of thesis Table 3.4 (``scenario_peripheral``)."""
    from forcecoef.scenario import load_scenario

    return load_scenario("scenario_peripheral")


def measured_sle_table() -> MeasuredSLE:
    """Thesis Table 6.3 (``calibration_data`` table ``sle_measured``)."""
    import calibration_data

    frame, meta = calibration_data.load_table("sle_measured")
    return MeasuredSLE.from_frame(frame, source=f"sle_measured ({meta.get('source', '')})")


def probe_positions_mm() -> np.ndarray:
    """The 12 probing positions of Table 6.3, ascending. [mm]"""
    return np.unique(measured_sle_table().x_mm)


def wall_positions_mm(step_mm: float = 1.0, length_mm: float = 250.0) -> np.ndarray:
    """Positions from X = -length to 0 every ``step_mm`` (the tool's pass, Fig 4.2-4.5). [mm]"""
    if not (np.isfinite(step_mm) and 0 < step_mm <= length_mm):
        raise InvalidParameterError(f"step_mm must lie in (0, {length_mm:g}] mm, got {step_mm!r}")
    n = int(round(length_mm / step_mm))
    return np.linspace(-length_mm, 0.0, n + 1)


def thesis_frfs(x_mm, *, stiffness, source: str = "plate", scaling: str = "measured", y_mm=PROBING_LINE_Y_MM,
                n_modes: int = 20):
    """FE FRFs along the wall (see module doc); ``scaling="fe"`` keeps the FE static limit."""
    from stiffness import build_map

    from sle_models.frfs import fe_wall_frfs

    if source not in FRF_SOURCES:
        raise InvalidParameterError(f"FRF source must be one of {', '.join(FRF_SOURCES)}, got {source!r}")
    if scaling not in FRF_SCALINGS:
        raise InvalidParameterError(f"FRF scaling must be one of {', '.join(FRF_SCALINGS)}, got {scaling!r}")
    return fe_wall_frfs(x_mm, y_mm, fe_model=build_map(source),
                        scale_to=stiffness if scaling == "measured" else None, n_modes=n_modes)


def thesis_case(x_mm=None, *, stiffness=None, frf_source: str | None = "plate", frf_scaling: str = "measured",
                measured: MeasuredSLE | None = None, y_mm: float = PROBING_LINE_Y_MM,
                scenario=None) -> SLECase:
    """An :class:`SLECase` with the thesis's inputs.

    Parameters
    ----------
    x_mm : array_like, optional
        Positions; default the 12 probing positions of Table 6.3. [mm]
    stiffness : StiffnessMap, optional
        Default ``stiffness.measured_map()`` (D.2 Table 1 parabola). [N/mm]
    frf_source : {"plate", "beam"} or None
        FE model for the FRFs; None builds no FRF (static, EPM, NPM only). [-]
    frf_scaling : {"measured", "fe"}
        Scale the FRFs' static limit to ``stiffness`` (default) or keep the FE one. [-]
    measured : MeasuredSLE, optional
        Default Table 6.3. [mm]
    y_mm : float
        Height of the line (Yw = -6 mm). [mm]
    scenario : Scenario, optional
        Tool, cut and coefficients; default Table 3.4. [-]
    """
    from stiffness import measured_map

    scenario = scenario if scenario is not None else peripheral_scenario()
    stiffness = stiffness if stiffness is not None else measured_map()
    measured = measured if measured is not None else measured_sle_table()
    x = probe_positions_mm() if x_mm is None else np.asarray(x_mm, dtype=float).reshape(-1)
    frf = None if frf_source is None else thesis_frfs(x, stiffness=stiffness, source=frf_source,
                                                        scaling=frf_scaling, y_mm=y_mm)
    return SLECase(scenario=scenario, x_mm=x, y_mm=y_mm,
                   stiffness=stiffness, frf=frf, measured_sle=measured)
