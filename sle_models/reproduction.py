"""The thesis's peripheral simulation numbers (§4.2, Fig 4.2-4.5) beside ours.

:func:`reproduce_peripheral_simulations` runs the EPM (the thesis's
simulation model) along the wall for the Table 3.4 cut and lists each
number the thesis reports next to ours, for up to three configurations:

- ``"default"``: the toolkit's defaults, the least-squares parabola through
  D.2 Table 1 (``stiffness.measured_map``: 4285 N/mm at X = -125, 2035 N/mm
  at X = 0 and -250) and 0.1 mm axial discs;
- ``"listing-discs"``: the same map with 30 axial discs, the ``L = 30`` of
  the thesis's initialisation listing (App. B.2). The coarse discretisation
  raises the nominal-depth peak force from 458 N to 462 N at 0.5 deg
  sampling, and to 468.3 N with fine angular sampling - the "around 468 N"
  of §4.2.2 and, nearly, the measured 467 N (0.1 mm discs converge to 458 N);
- ``"p1-p4"``: 30 discs and a parabola fitted by least squares through the
  points numbered P1-P4 of D.2 Table 1 only (X = -10, -125, -240, -67.5;
  P5 at -182.5 left out): 4545 N/mm at X = -125, 1875 at X = 0, 2204 at
  X = -250. This is a hypothesis about how Fig 4.1 was made, found by trying
  every subset of Table 1 (26 fits); nothing in the thesis says so. It is the
  only one of them that gives the 0.062 mm minimum push at 280 N and the
  0.098 mm minimum SLE, and its asymmetry puts the largest SLE at X = 0 rather
  than at both ends, as Fig 4.3 reports.

:func:`implied_stiffness_N_per_mm` answers the inverse question: which static
stiffness makes the EPM give a target SLE at a position (e.g. 0.098 mm and
0.231 mm for Fig 4.3).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import scipy.optimize

from sle_models._common import resolve_discs
from sle_models.epm import coupled_sle
from calibration_data.geometry import PROBING_LINE_Y_MM
from sle_models.prediction import SLECase
from sle_models.simulations import (THESIS_SWEEP_FORCES_N, null_mean_support_force, support_force_profile,
                                    support_sweep)
from sle_models.thesis import peripheral_scenario, wall_positions_mm
from thinwall_base.errors import InvalidParameterError

__all__ = ["CONFIGURATIONS", "configuration_case", "reproduce_peripheral_simulations",
           "implied_stiffness_N_per_mm", "THESIS_LISTING_DISCS", "P1_P4_POINTS"]

#: Axial discs of the thesis's listing (App. B.2, ``L = 30``). [-]
THESIS_LISTING_DISCS = 30
#: Table 1 point labels of the "p1-p4" hypothesis.
P1_P4_POINTS = ("P1", "P2", "P3", "P4")

CONFIGURATIONS = {
    "default": "least-squares parabola through D.2 Table 1 (5 points), 0.1 mm axial discs",
    "listing-discs": "least-squares parabola through D.2 Table 1 (5 points), 30 axial discs (App. B.2 L = 30)",
    "p1-p4": "least-squares parabola through D.2 Table 1 points P1-P4 only (hypothesis), 30 axial discs",
}


def configuration_case(configuration: str, x_mm=None, *, y_mm: float = PROBING_LINE_Y_MM):
    """The SLECase and EPM options of a configuration of :data:`CONFIGURATIONS`.

    Returns
    -------
    case : SLECase
    options : dict
        Model options (``n_discs``).
    """
    import calibration_data
    from stiffness import measured_map

    if configuration not in CONFIGURATIONS:
        raise InvalidParameterError(f"configuration must be one of {', '.join(CONFIGURATIONS)}, got {configuration!r}")
    if configuration == "p1-p4":
        table, _ = calibration_data.load_table("stiffness_measured")
        sub = table[table["point"].isin(P1_P4_POINTS)]
        stiffness = measured_map(x_mm=sub["x_mm"].to_numpy(float), stiffness_N_per_mm=sub["stiffness_N_per_mm"].to_numpy(float))
    else:
        stiffness = measured_map()
    scenario = peripheral_scenario()
    x = wall_positions_mm(5.0) if x_mm is None else np.asarray(x_mm, dtype=float)
    case = SLECase(scenario=scenario, x_mm=x, y_mm=y_mm,
                   stiffness=stiffness)
    options = {} if configuration == "default" else {"n_discs": THESIS_LISTING_DISCS}
    return case, options


def _thesis_value(name: str) -> float:
    import calibration_data

    params, _ = calibration_data.load_parameters("reported_values")
    return float(params[name]["value"])


#: (quantity, reported_values key, unit) in the order of the thesis's text.
_QUANTITIES = (
    ("max cutting force, unsupported (Fig 4.2)", "peripheral_max_Fy_simulated", "N"),
    ("SLE at X = -125 mm, unsupported (Fig 4.3)", "peripheral_sle_unsupported_min", "mm"),
    ("SLE at X = 0 mm, unsupported (Fig 4.3)", "peripheral_sle_unsupported_max", "mm"),
    ("push at 280 N, minimum (Fig 4.4)", "peripheral_push_280N_min", "mm"),
    ("push at 280 N, maximum (Fig 4.4)", "peripheral_push_280N_max", "mm"),
    ("max cutting force at 280 N (Fig 4.4)", "peripheral_max_Fy_280N_support", "N"),
    ("max cutting force increase 0 -> 280 N", "peripheral_force_increase_280N", "%"),
    ("mean SLE decrease at 280 N", "peripheral_sle_mean_decrease_280N", "mm"),
    ("mean SLE decrease at 280 N", "peripheral_sle_mean_decrease_280N_pct", "%"),
    ("max cutting force at 450 N (Fig 4.5)", "peripheral_cutting_force_at_450N_support", "N"),
    ("max cutting force at 600 N (Fig 4.5)", "peripheral_cutting_force_at_600N_support", "N"),
    ("max cutting force increase 0 -> 600 N", "peripheral_force_increase_600N", "%"),
    ("support force nulling the mean SLE", "peripheral_support_force_null_sle", "N"),
)


def reproduce_peripheral_simulations(configurations=tuple(CONFIGURATIONS), *, step_mm: float = 5.0,
                                     force_limit_N: float | None = None) -> tuple[pd.DataFrame, dict]:
    """Thesis §4.2 numbers beside the EPM's, per configuration.

    Parameters
    ----------
    configurations : sequence of str
        Keys of :data:`CONFIGURATIONS`. [-]
    step_mm : float
        Spacing of the positions along the wall (X = -250 .. 0). [mm]
    force_limit_N : float, optional
        Limit for the support-force profile (e.g. 350 N safe mode). [N]

    Returns
    -------
    numbers : DataFrame
        quantity, unit, thesis, and one column per configuration.
    details : dict
        Per configuration: the :class:`SupportSweep`, the null force and the
        :class:`SupportProfile` (for figures).
    """
    numbers = pd.DataFrame({"quantity": [q for q, _, _ in _QUANTITIES], "unit": [u for _, _, u in _QUANTITIES],
                            "thesis": [_thesis_value(k) for _, k, _ in _QUANTITIES]})
    details = {}
    x = wall_positions_mm(step_mm)
    for name in configurations:
        case, options = configuration_case(name, x)
        sweep = support_sweep("epm", case, THESIS_SWEEP_FORCES_N, options=options)
        summary = sweep.summary().set_index("support_force_N")
        p0 = sweep.predictions[0]

        def at(pred, x_value):
            return float(pred.sle_mm[np.argmin(np.abs(pred.x_mm - x_value))])

        f0 = summary.loc[0.0, "max_cutting_force_N"]
        null = null_mean_support_force("epm", case, options=options)
        profile = support_force_profile("epm", case, force_limit_N=force_limit_N, options=options)
        numbers[name] = [
            f0, at(p0, -125.0), at(p0, 0.0), summary.loc[280.0, "push_min_mm"], summary.loc[280.0, "push_max_mm"],
            summary.loc[280.0, "max_cutting_force_N"], 100.0 * (summary.loc[280.0, "max_cutting_force_N"] / f0 - 1.0),
            summary.loc[280.0, "mean_sle_decrease_mm"], summary.loc[280.0, "mean_sle_decrease_pct"],
            summary.loc[450.0, "max_cutting_force_N"], summary.loc[600.0, "max_cutting_force_N"],
            100.0 * (summary.loc[600.0, "max_cutting_force_N"] / f0 - 1.0), null]
        details[name] = {"sweep": sweep, "null_mean_support_force_N": null, "profile": profile,
                         "description": CONFIGURATIONS[name], "options": options}
    return numbers, details


def implied_stiffness_N_per_mm(target_sle_mm: float, *, support_force_N: float = 0.0, n_discs: int | None = None,
                               steps_per_tooth: int = 360, y_mm: float = PROBING_LINE_Y_MM,
                               x_mm: float = -125.0) -> float:
    """Static stiffness at which the EPM (peak force, Table 3.4 cut) gives ``target_sle_mm``. [N/mm]

    The EPM's SLE falls monotonically with the stiffness, so the root is
    bracketed and found by Brent's method on log k.

    Raises
    ------
    InvalidParameterError
        A target the model cannot reach in 10..1e7 N/mm.
    """
    case = SLECase(scenario=peripheral_scenario(), x_mm=[x_mm], y_mm=y_mm)
    discs = resolve_discs(case, n_discs)

    def gap(log_k):
        pred = coupled_sle(case, np.array([np.exp(log_k)]), np.array([float(support_force_N)]),
                           generating_force="peak", n_discs=discs, steps_per_tooth=steps_per_tooth)
        return float(pred.sle_mm[0]) - float(target_sle_mm)

    lo, hi = np.log(10.0), np.log(1e7)
    if gap(lo) * gap(hi) > 0:
        raise InvalidParameterError(f"no stiffness in 10..1e7 N/mm gives an SLE of {target_sle_mm:g} mm")
    return float(np.exp(scipy.optimize.brentq(gap, lo, hi, xtol=1e-6)))

