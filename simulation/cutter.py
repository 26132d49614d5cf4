"""The cutter cut into discs and flutes, as tables the time-step kernel reads.

Everything geometric comes from ``forcecoef.model`` (the same disc model as
the force model, not a copy): the per-disc edge integrals (``disc_weights``:
corner radius), the helix lag 2 tan(beta) z / D, the flute angles and chip
loads (uneven pitch), the runout offsets R_j - R_ahead and the engagement arc
(``immersion_angles``). ``element_forces`` gives each element's tangential and
lateral force, which are affine in the in-plane chip u::

    dFt = At_d u + Bt_jd,      lateral = Al_d u + Bl_jd

so the kernel only evaluates two affine forms per flute-disc and projects them
with the flute's angle (``forcecoef.model.cutting_forces``, Notes: dFy = dFt sin phi
- lateral cos phi, dFx = -dFt cos phi - lateral sin phi). The tables are the
force model evaluated at u = 0 and u = 1 (the model is exactly affine in u).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from forcecoef.model import disc_weights, element_forces, immersion_angles
from thinwall_base.errors import InvalidParameterError

__all__ = ["CutterTables", "cutter_tables"]

TWO_PI = 2.0 * math.pi


@dataclass(frozen=True, slots=True)
class CutterTables:
    """Per-disc (D) and per-flute (J) constants of one cut.

    Attributes
    ----------
    z_mm : (D,) height of each disc's middle above the tool tip [mm]
    lag_rad : (D,) helix lag of each disc [rad]
    flute_rad : (J,) angle of each flute from flute 1 [rad]
    feed_mm : (J,) feed of each flute, c times its chip load factor [mm]
    rho_mm : (J,) runout offset R_j - R_ahead [mm]
    radius_offset_mm : (J,) R_j - R, the radius each flute's runout adds (surface it leaves) [mm]
    mid_sin_k : (D,) sin(kappa) at mid-disc (h > 0 test) [-]
    at, al : (D,) dFt and lateral per mm of in-plane chip [N/mm]
    bt, bl : (J, D) dFt and lateral at zero in-plane chip (edge forces, runout) [N]
    start_rad, exit_rad : engagement arc [rad]
    generation_rad : angle at which a flute generates the finished surface (pi, down milling) [rad]
    """

    z_mm: np.ndarray
    lag_rad: np.ndarray
    flute_rad: np.ndarray
    feed_mm: np.ndarray
    rho_mm: np.ndarray
    radius_offset_mm: np.ndarray
    mid_sin_k: np.ndarray
    at: np.ndarray
    al: np.ndarray
    bt: np.ndarray
    bl: np.ndarray
    start_rad: float
    exit_rad: float
    generation_rad: float

    @property
    def n_discs(self) -> int:
        return int(self.z_mm.size)

    @property
    def n_flutes(self) -> int:
        return int(self.flute_rad.size)


def cutter_tables(scenario, *, axial_depth_mm: float, radial_depth_mm: float, disc_height_mm: float = 0.1
                  ) -> CutterTables:
    """Tables of ``scenario``'s tool, coefficients and feed at the given depths (down milling).

    Parameters
    ----------
    scenario : forcecoef.scenario.Scenario
        Tool, cut (feed, milling) and coefficients. [-]
    axial_depth_mm, radial_depth_mm : float
        Depths of cut (axial 0 gives no force at all). [mm]
    disc_height_mm : float
        Largest disc height; the depth is cut into ``forcecoef.model.disc_count`` equal discs. [mm]
    """
    from forcecoef.model import disc_count

    tool, cut = scenario.tool, scenario.cut
    if cut.milling != "down":
        raise InvalidParameterError("simulation: the machined surface is generated for down milling (the thesis "
                                    f"and D.2 cuts, as in the SLE models), got milling = {cut.milling!r}")
    if not (math.isfinite(axial_depth_mm) and axial_depth_mm >= 0):
        raise InvalidParameterError(f"--depth must be >= 0 mm, got {axial_depth_mm!r}")
    if not (math.isfinite(radial_depth_mm) and 0 < radial_depth_mm <= tool.diameter_mm):
        raise InvalidParameterError(f"--radial-depth must lie in (0, D = {tool.diameter_mm:g}] mm, "
                                    f"got {radial_depth_mm!r}")
    if not disc_height_mm > 0:
        raise InvalidParameterError(f"disc height must be > 0 mm, got {disc_height_mm!r}")
    n = disc_count(axial_depth_mm, disc_height_mm) if axial_depth_mm > 0 else 1
    dz = axial_depth_mm / n
    disc = disc_weights(tool, n, dz)
    z = (np.arange(n) + 0.5) * dz
    lag = 2.0 * math.tan(math.radians(tool.helix_deg)) / tool.diameter_mm * z
    theta = tool.flute_angles_rad()
    feed = cut.feed_mm_per_tooth * tool.chip_load_factors()
    rho = tool.runout_offsets_mm()
    # the radius of flute j: R + runout cos(theta_j - angle) (forcecoef.model.Tool.runout_offsets_mm)
    radius_offset = tool.runout_mm * np.cos(theta - math.radians(tool.runout_angle_deg))
    coefficients = scenario.coefficients
    zero_t, zero_l, _, _ = element_forces(0.0 * rho[:, None], rho[:, None], disc, coefficients, tool.helix_deg)
    one_t, one_l, _, _ = element_forces(1.0 + 0.0 * rho[:, None], rho[:, None], disc, coefficients, tool.helix_deg)
    start, exit_ = (float(v) for v in immersion_angles(radial_depth_mm, tool.diameter_mm, cut.milling))
    return CutterTables(z_mm=z, lag_rad=lag, flute_rad=theta, feed_mm=feed, rho_mm=rho,
                        radius_offset_mm=radius_offset, mid_sin_k=np.asarray(disc.mid_sin_k, dtype=float),
                        at=(one_t - zero_t)[0].copy(), al=(one_l - zero_l)[0].copy(),
                        bt=np.ascontiguousarray(zero_t), bl=np.ascontiguousarray(zero_l),
                        start_rad=start, exit_rad=exit_, generation_rad=math.pi)
