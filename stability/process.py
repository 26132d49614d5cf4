"""The cutting process as the stability models see it: a specific force h(t).

Only the dynamic chip matters for stability. With the tool rigid and the wall
flexible normal to itself (tool-frame Y), let y be the displacement of the
tool relative to the wall along +Y (y = -w for a wall deflection w). The
dynamic chip of flute j is ``(y(t) - y(t - tau)) cos(phi_j)`` (the radial
unit vector of a flute at immersion phi is (sin phi, cos phi) in tool X, Y;
see ``forcecoef.model``), and the Y force on the tool is
``a (Ktc sin phi_j - Krc cos phi_j) h_j``. Summed over the flutes in the cut::

    F_y(t) = -a h(t) (y(t) - y(t - tau)),
    h(t)   = sum_j g_j(t) (Krc cos^2 phi_j - Ktc sin phi_j cos phi_j)     [N/mm^2]

with g_j = 1 inside the engagement arc [phi_st, phi_ex] (thesis Eq 3.5/3.6)
and tau = 60 / (N n) the tooth period. Because y is the relative displacement
and the force on the wall is -F_y, ``y = G * F_y`` with G the wall's direct
receptance normal to it, exactly as for a flexible tool.

The helix angle is taken as zero (the two-dimensional model of Altintas and
Budak and of Insperger and Stepan): the flutes are straight, so the engagement
switches on and off sharply. The edge coefficients (Kte, Kre) and Kac do not
enter: they give no dynamic chip.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from forcecoef.model import immersion_angles
from thinwall_base.errors import InvalidParameterError

__all__ = ["CuttingProcess", "process_from_scenario"]

TWO_PI = 2.0 * math.pi


@dataclass(frozen=True, slots=True, kw_only=True)
class CuttingProcess:
    """Flutes, engagement and cutting coefficients of a peripheral cut.

    Parameters
    ----------
    flutes : int
        Number of flutes N, evenly pitched. [-]
    ktc_N_per_mm2, krc_N_per_mm2 : float
        Tangential and radial cutting coefficients. [N/mm^2]
    radial_immersion : float
        Radial depth over diameter, b / D, in (0, 1]. [-]
    milling : {"down", "up"}
        Down (climb) or up (conventional) milling. [-]
    helix_deg : float
        Helix angle; the zero-order solution and the plain sdm take it as zero (see the module),
        ``stability.sdm_helix`` resolves it with axial discs. [deg]
    diameter_mm : float or None
        Tool diameter D, needed for the helix lag 2 tan(beta) / D per mm of depth. [mm]
    """

    flutes: int
    ktc_N_per_mm2: float
    krc_N_per_mm2: float
    radial_immersion: float
    milling: str = "down"
    helix_deg: float = 0.0
    diameter_mm: float | None = None

    def __post_init__(self):
        if isinstance(self.flutes, bool) or not isinstance(self.flutes, (int, np.integer)) or self.flutes < 1:
            raise InvalidParameterError(f"CuttingProcess.flutes must be an integer >= 1, got {self.flutes!r}")
        for name in ("ktc_N_per_mm2", "krc_N_per_mm2", "radial_immersion", "helix_deg"):
            if not math.isfinite(float(getattr(self, name))):
                raise InvalidParameterError(f"CuttingProcess.{name} must be finite, got {getattr(self, name)!r}")
        if self.ktc_N_per_mm2 <= 0:
            raise InvalidParameterError(f"CuttingProcess.ktc_N_per_mm2 must be > 0 N/mm^2, got {self.ktc_N_per_mm2!r}")
        if not 0.0 < self.radial_immersion <= 1.0:
            raise InvalidParameterError(
                f"CuttingProcess.radial_immersion (b/D) must lie in (0, 1], got {self.radial_immersion!r}")
        if self.diameter_mm is not None and not (math.isfinite(float(self.diameter_mm)) and self.diameter_mm > 0):
            raise InvalidParameterError(f"CuttingProcess.diameter_mm must be finite and > 0 mm, got {self.diameter_mm!r}")
        if self.milling not in ("up", "down"):
            raise InvalidParameterError(f"CuttingProcess.milling must be 'up' or 'down', got {self.milling!r}")

    @property
    def engagement_rad(self) -> tuple[float, float]:
        """Start and exit angles of the cut, phi_st and phi_ex (thesis Eq 3.5/3.6). [rad]"""
        start, exit_ = immersion_angles(self.radial_immersion, 1.0, self.milling)
        return float(start), float(exit_)

    @property
    def tooth_angle_rad(self) -> float:
        """Angle between flutes, 2 pi / N. [rad]"""
        return TWO_PI / self.flutes

    def _primitive(self, phi):
        """Antiderivative of Krc cos^2 - Ktc sin cos. [N/mm^2 rad]"""
        return (self.krc_N_per_mm2 * (0.5 * phi + 0.25 * np.sin(2.0 * phi))
                - self.ktc_N_per_mm2 * 0.5 * np.sin(phi) ** 2)

    def _engaged_integral(self, phi):
        """Integral from 0 to ``phi`` of one flute's g (Krc cos^2 - Ktc sin cos), any phi >= 0. [N/mm^2 rad]"""
        start, exit_ = self.engagement_rad
        phi = np.asarray(phi, dtype=float)
        turns, rest = np.divmod(phi, TWO_PI)
        per_turn = self._primitive(exit_) - self._primitive(start)
        return turns * per_turn + self._primitive(np.clip(rest, start, exit_)) - self._primitive(start)

    def mean_specific_force(self, phi_a, phi_b) -> np.ndarray:
        """Mean of h over tooth-1 rotation angles [phi_a, phi_b] (all flutes summed), exact. [N/mm^2]

        ``phi_a < phi_b`` elementwise, both >= 0.
        """
        phi_a = np.asarray(phi_a, dtype=float)[..., None]
        phi_b = np.asarray(phi_b, dtype=float)[..., None]
        offsets = np.arange(self.flutes) * self.tooth_angle_rad
        total = self._engaged_integral(phi_b + offsets) - self._engaged_integral(phi_a + offsets)
        return total.sum(axis=-1) / (phi_b - phi_a)[..., 0]

    @property
    def directional_factor(self) -> float:
        """alpha_yy: the mean over a tooth period of sum_j g_j (Kr cos^2 phi_j - sin phi_j cos phi_j). [-]

        Equals (N / 2 pi) * integral over [phi_st, phi_ex] of (Kr cos^2 - sin cos) d phi, with
        Kr = Krc / Ktc; the mean specific force is h0 = Ktc alpha_yy.
        """
        start, exit_ = self.engagement_rad
        per_tooth = (self._primitive(exit_) - self._primitive(start)) / self.ktc_N_per_mm2
        return float(self.flutes * per_tooth / TWO_PI)

    @property
    def cuts_all_the_time(self) -> bool:
        """True when the flutes' arcs cover the whole tooth period (arc >= 2 pi / N). [-]"""
        start, exit_ = self.engagement_rad
        return exit_ - start >= self.tooth_angle_rad * (1.0 - 1e-12)

    def as_dict(self) -> dict:
        start, exit_ = self.engagement_rad
        return {"flutes": self.flutes, "ktc_N_per_mm2": self.ktc_N_per_mm2, "krc_N_per_mm2": self.krc_N_per_mm2,
                "radial_immersion": self.radial_immersion, "milling": self.milling,
                "engagement_deg": [math.degrees(start), math.degrees(exit_)],
                "directional_factor": self.directional_factor, "helix_deg": self.helix_deg,
                "diameter_mm": self.diameter_mm}

    @property
    def helix_lag_rad_per_mm(self) -> float:
        """Angle by which a flute's edge lags per mm up the tool axis, 2 tan(beta) / D. [rad/mm]"""
        if self.helix_deg == 0:
            return 0.0
        if self.diameter_mm is None:
            raise InvalidParameterError("the helix lag needs the tool diameter (CuttingProcess.diameter_mm)")
        return 2.0 * math.tan(math.radians(self.helix_deg)) / float(self.diameter_mm)


def process_from_scenario(scenario, *, radial_immersion: float | None = None,
                          milling: str | None = None) -> CuttingProcess:
    """The :class:`CuttingProcess` of a ``forcecoef.scenario.Scenario`` (or anything with tool, cut, coefficients).

    Parameters
    ----------
    scenario : forcecoef.scenario.Scenario
        Tool, cut and coefficients. [-]
    radial_immersion : float or None
        b / D overriding the scenario's radial depth. [-]
    milling : {"down", "up"} or None
        Overrides the scenario's milling direction. [-]
    """
    tool, cut, coefficients = scenario.tool, scenario.cut, scenario.coefficients
    if tool.pitch_deg is not None and np.ptp(tool.pitch_deg) > 1e-9:
        raise InvalidParameterError(
            f"{getattr(scenario, 'source', 'scenario')}: uneven pitch {tool.pitch_deg} deg is not supported by the "
            "stability models (they need one delay, the tooth period)")
    immersion = cut.radial_depth_mm / tool.diameter_mm if radial_immersion is None else radial_immersion
    return CuttingProcess(flutes=int(tool.flutes), ktc_N_per_mm2=float(coefficients.ktc),
                          krc_N_per_mm2=float(coefficients.krc), radial_immersion=float(immersion),
                          milling=milling or cut.milling, helix_deg=float(tool.helix_deg),
                          diameter_mm=float(tool.diameter_mm))
