"""The milling processes the support controllers run on (thesis Tables 4.1/4.2).

Face milling (§3.2.3.2, §4.3): the wall's deflection along the tool axis
changes the *axial* depth, and the force that deflects it is Fz on the tool
(positive with the negative helix of Table 4.2: the tool pushes the wall onto
the support). Peripheral milling (§3.2.3.1, §4.2): the deflection normal to
the wall changes the *radial* depth, and the deflecting force is Fy. In both
the plant is d' = d0 + (Fs - Fc(d'))/k + delta_pe, solved by
:func:`sle_models.coupling.solve_deflected_depth`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from forcecoef.scenario import HasScenario, Scenario, load_scenario
from thinwall_base.errors import InvalidParameterError, UnknownModelError
from thinwall_base.units import RPM_TO_RAD_PER_S

__all__ = ["Process", "face_process", "peripheral_process", "OPERATIONS"]

#: operation -> (which depth the deflection changes, which force component deflects the wall)
OPERATIONS = {"face": ("axial", "Fz"), "peripheral": ("radial", "Fy")}


@dataclass(frozen=True, slots=True, kw_only=True)
class Process(HasScenario):
    """A cutting scenario and how the wall's deflection couples to it.

    Parameters
    ----------
    scenario : forcecoef.scenario.Scenario
        The nominal cut: tool, cut, coefficients and their source. [-]
    operation : {"face", "peripheral"}
        Face milling (axial depth, Fz) or peripheral milling (radial depth, Fy). [-]
    """

    scenario: Scenario
    operation: str

    def __post_init__(self):
        if not isinstance(self.scenario, Scenario):
            raise InvalidParameterError(f"Process.scenario must be a forcecoef.scenario.Scenario, "
                                        f"got {type(self.scenario).__name__}")
        if self.operation not in OPERATIONS:
            raise UnknownModelError(
                f"unknown operation {self.operation!r}; known: {', '.join(sorted(OPERATIONS))}")

    @property
    def source(self) -> str:
        return self.scenario.source

    @property
    def depth_kind(self) -> str:
        """"axial" (face) or "radial" (peripheral). [-]"""
        return OPERATIONS[self.operation][0]

    @property
    def component(self) -> str:
        """Force component on the tool that deflects the wall: "Fz" or "Fy". [-]"""
        return OPERATIONS[self.operation][1]

    @property
    def nominal_depth_mm(self) -> float:
        """d0: the programmed axial (face) or radial (peripheral) depth. [mm]"""
        return self.scenario.nominal_depth_mm(self.depth_kind)

    def deflecting_force_N(self, phi_rad, depth_mm, *, n_discs: int) -> np.ndarray:
        """The force that deflects the wall (Fz face, Fy peripheral) at the effective depth d'. [N]

        :meth:`forcecoef.scenario.Scenario.force_N` with this operation's depth and component.
        """
        return self.scenario.force_N(phi_rad, depth_mm, depth_kind=self.depth_kind, component=self.component,
                                     n_discs=n_discs)

    def disc_count(self, disc_height_mm: float, depth_mm: float) -> int:
        """Axial discs of about ``disc_height_mm`` for the axial extent at deflecting depth ``depth_mm``. [-]"""
        axial = depth_mm if self.depth_kind == "axial" else self.cut.axial_depth_mm
        return self.scenario.disc_count(disc_height_mm, axial_depth_mm=axial)

    @property
    def feed_speed_mm_per_s(self) -> float:
        """Table feed c N n / 60: the speed the tool moves along the path. [mm/s]"""
        return self.cut.feed_speed_mm_per_s(self.tool)

    @property
    def spindle_rad_per_s(self) -> float:
        """Spindle angular speed. [rad/s]"""
        return self.cut.rpm * RPM_TO_RAD_PER_S

    @property
    def radial_immersion_pct(self) -> float:
        """Radial depth over diameter. [%]"""
        return 100.0 * self.cut.radial_depth_mm / self.tool.diameter_mm

    def with_radial_immersion(self, percent: float) -> "Process":
        """The same process at another radial immersion b/D (thesis §4.3.4.3). [%]"""
        if not (isinstance(percent, (int, float)) and math.isfinite(percent) and 0 < percent <= 100):
            raise InvalidParameterError(f"radial immersion must lie in (0, 100] %, got {percent!r}")
        cut = replace(self.cut, radial_depth_mm=self.tool.diameter_mm * percent / 100.0)
        scenario = replace(self.scenario, cut=cut, source=f"{self.source}, radial immersion {percent:g} %")
        return replace(self, scenario=scenario)


def face_process(radial_immersion_pct: float = 100.0) -> Process:
    """Thesis Table 4.2 (full slot, helix -35 deg), optionally at a smaller radial immersion. [%]"""
    process = Process(scenario=load_scenario("scenario_face"), operation="face")
    if radial_immersion_pct != 100.0:
        process = process.with_radial_immersion(radial_immersion_pct)
    return process


def peripheral_process() -> Process:
    """Thesis Table 4.1/3.4 (2 flutes, D = 20 mm, a = 10 mm, b = 2 mm, down milling)."""
    return Process(scenario=load_scenario("scenario_peripheral"), operation="peripheral")
