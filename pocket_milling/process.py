"""The pocket-milling process of thesis Table 5.1: tool, the three cuts, their forces, Al 7075-T6 coefficients.

Conditions come from calibration_data ``pocket_conditions`` (Table 5.1, D.1
section 3.2); the coefficients from ``coefficients_al7075`` (a published set,
the thesis measured none) unless a user's ``thinwall fit --out``
coefficients.json replaces them. Forces are forcecoef's: its disc model
integrates the corner radius exactly per disc and its average-force matrices
are the closed form of that model (``forcecoef.model.average_force_matrices``).

The three cuts (tool frame: X feed, Y normal to the machined wall, Z tool axis):

* ``roughing``: axial 29.5 mm, radial 2 mm, 0.30 (aggressive) or 0.15
  (conservative) mm/tooth; it leaves 0.5 mm on the floor and 0.2 mm on the walls.
* ``floor_finishing``: the 0.5 mm floor stock, all of it on the 4 mm corner
  radius (0.5 < 4 mm), so the force normal to the floor is the tool's axial
  force Fz, made mostly by the radial edge force tilted by the corner angle
  kappa (dFz = dFr cos kappa - dFa sin kappa); 0.075 mm/tooth. The step-over
  is not in the seed: the flat of the bull nose, D - 2 r_c = 8 mm (CHOSEN).
* ``wall_finishing``: the 0.2 mm wall stock over the full 30 mm wall (cutting
  length 32 mm), 0.075 mm/tooth; the wall-normal force is Fy.

Down milling everywhere (the seed does not say; CHOSEN).
"""

from __future__ import annotations

from dataclasses import dataclass
import numpy as np

from forcecoef.model import Cut, CuttingCoefficients, Tool, average_forces, simulate_forces
from thinwall_base.errors import InvalidParameterError

__all__ = ["PocketProcess", "load_process", "pocket_tool", "published_coefficients", "pocket_cuts",
           "cut_forces", "CONDITIONS", "FLOOR_STEPOVER_MM"]

#: The two condition sets of Table 5.1.
CONDITIONS = ("aggressive", "conservative")
#: Floor-finishing step-over: the flat of the bull nose, D - 2 r_c (the seed gives none; chosen). [mm]
FLOOR_STEPOVER_MM = 8.0


@dataclass(frozen=True, slots=True, kw_only=True)
class PocketProcess:
    """Table 5.1 for one condition set. [mm, mm/tooth, rpm]"""

    condition: str
    rpm: float
    roughing_axial_mm: float
    roughing_radial_mm: float
    roughing_feed_mm_per_tooth: float
    floor_stock_mm: float
    wall_stock_mm: float
    finishing_feed_mm_per_tooth: float
    floor_stepover_mm: float = FLOOR_STEPOVER_MM
    milling: str = "down"


def load_process(condition: str) -> PocketProcess:
    """The shipped Table 5.1 conditions ("aggressive" or "conservative")."""
    import calibration_data

    if condition not in CONDITIONS:
        raise InvalidParameterError(f"condition must be one of {', '.join(CONDITIONS)}, got {condition!r}")
    d, _ = calibration_data.load_parameters("pocket_conditions")
    c = d[condition]
    return PocketProcess(condition=condition, rpm=c["rpm"], roughing_axial_mm=c["roughing_axial_depth_mm"],
                         roughing_radial_mm=c["roughing_radial_depth_mm"],
                         roughing_feed_mm_per_tooth=c["roughing_feed_mm_per_tooth"],
                         floor_stock_mm=c["finishing_stock_floor_mm"], wall_stock_mm=c["finishing_stock_wall_mm"],
                         finishing_feed_mm_per_tooth=c["finishing_feed_mm_per_tooth"])


def pocket_tool() -> Tool:
    """Table 5.1's cutter: 3 flutes, D 16 mm, corner radius 4 mm, helix 30 deg."""
    import calibration_data

    d, _ = calibration_data.load_parameters("pocket_conditions")
    t = d["tool"]
    return Tool(flutes=int(t["flutes"]), diameter_mm=t["diameter_mm"], helix_deg=t["helix_deg"],
                corner_radius_mm=t["corner_radius_mm"])


def published_coefficients() -> tuple[CuttingCoefficients, str]:
    """The published Al 7075-T6 set (calibration_data ``coefficients_al7075``) and its one-line source.

    A user's ``thinwall fit --out`` coefficients.json replaces it at the command line
    (``thinwall pocket --coefficients``), read by the reader every other command uses.
    """
    import calibration_data

    d, meta = calibration_data.load_parameters("coefficients_al7075")
    return (CuttingCoefficients(ktc=d["ktc"], krc=d["krc"], kac=d["kac"], kte=d["kte"], kre=d["kre"], kae=d["kae"]),
            f"published Al 7075-T6 set: {meta['source']}")


def pocket_cuts(process: PocketProcess) -> dict[str, Cut]:
    """The roughing, floor-finishing and wall-finishing cuts of one condition set."""
    return {
        "roughing": Cut(feed_mm_per_tooth=process.roughing_feed_mm_per_tooth, axial_depth_mm=process.roughing_axial_mm,
                        radial_depth_mm=process.roughing_radial_mm, rpm=process.rpm, milling=process.milling),
        "floor_finishing": Cut(feed_mm_per_tooth=process.finishing_feed_mm_per_tooth,
                               axial_depth_mm=process.floor_stock_mm, radial_depth_mm=process.floor_stepover_mm,
                               rpm=process.rpm, milling=process.milling),
        "wall_finishing": Cut(feed_mm_per_tooth=process.finishing_feed_mm_per_tooth,
                              axial_depth_mm=process.roughing_axial_mm + process.floor_stock_mm,
                              radial_depth_mm=process.wall_stock_mm, rpm=process.rpm, milling=process.milling),
    }


def cut_forces(tool: Tool, cut: Cut, coefficients: CuttingCoefficients, *, steps_per_rev: int = 720) -> dict:
    """Mean (closed form) and peak |F| per axis of one cut, force on the tool, tool frame. [N]"""
    mean = average_forces(tool, cut, coefficients)
    history = simulate_forces(tool, cut, coefficients, steps_per_rev=steps_per_rev, revolutions=1.0)
    F = np.vstack([history.Fx_N, history.Fy_N, history.Fz_N])
    return {"mean_N": mean, "max_abs_N": np.max(np.abs(F), axis=1), "history_mean_N": F.mean(axis=1),
            "history": history}
