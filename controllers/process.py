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

from forcecoef.model import Cut, CuttingCoefficients, Tool
from thinwall_base.errors import InvalidParameterError, UnknownModelError

__all__ = ["Process", "face_process", "peripheral_process", "OPERATIONS"]

#: operation -> (which depth the deflection changes, which force component deflects the wall)
OPERATIONS = {"face": ("axial", "Fz"), "peripheral": ("radial", "Fy")}


@dataclass(frozen=True, slots=True, kw_only=True)
class Process:
    """A tool, a cut and coefficients, and how the wall's deflection couples to them.

    Parameters
    ----------
    tool, cut, coefficients : forcecoef objects
        The nominal cut. [-]
    operation : {"face", "peripheral"}
        Face milling (axial depth, Fz) or peripheral milling (radial depth, Fy). [-]
    source : str
        Where the parameters come from. [-]
    """

    tool: Tool
    cut: Cut
    coefficients: CuttingCoefficients
    operation: str
    source: str = ""

    def __post_init__(self):
        if self.operation not in OPERATIONS:
            raise UnknownModelError(
                f"unknown operation {self.operation!r}; known: {', '.join(sorted(OPERATIONS))}")
        self.cut.check_tool(self.tool)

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
        return self.cut.axial_depth_mm if self.depth_kind == "axial" else self.cut.radial_depth_mm

    @property
    def feed_speed_mm_per_s(self) -> float:
        """Table feed c N n / 60: the speed the tool moves along the path. [mm/s]"""
        return self.cut.feed_speed_mm_per_s(self.tool)

    @property
    def spindle_rad_per_s(self) -> float:
        """Spindle angular speed. [rad/s]"""
        return self.cut.rpm * 2.0 * math.pi / 60.0

    @property
    def radial_immersion_pct(self) -> float:
        """Radial depth over diameter. [%]"""
        return 100.0 * self.cut.radial_depth_mm / self.tool.diameter_mm

    def with_radial_immersion(self, percent: float) -> "Process":
        """The same process at another radial immersion b/D (thesis §4.3.4.3). [%]"""
        if not (isinstance(percent, (int, float)) and math.isfinite(percent) and 0 < percent <= 100):
            raise InvalidParameterError(f"radial immersion must lie in (0, 100] %, got {percent!r}")
        cut = replace(self.cut, radial_depth_mm=self.tool.diameter_mm * percent / 100.0)
        return replace(self, cut=cut, source=f"{self.source}, radial immersion {percent:g} %")


def _load(name: str, operation: str) -> Process:
    from forcecoef.scenario import load_scenario

    scenario = load_scenario(name)
    return Process(tool=scenario.tool, cut=scenario.cut, coefficients=scenario.coefficients,
                   operation=operation, source=scenario.source)


def face_process(radial_immersion_pct: float = 100.0) -> Process:
    """Thesis Table 4.2 (full slot, helix -35 deg), optionally at a smaller radial immersion. [%]"""
    process = _load("scenario_face", "face")
    if radial_immersion_pct != 100.0:
        process = process.with_radial_immersion(radial_immersion_pct)
    return process


def peripheral_process() -> Process:
    """Thesis Table 4.1/3.4 (2 flutes, D = 20 mm, a = 10 mm, b = 2 mm, down milling)."""
    return _load("scenario_peripheral", "peripheral")
