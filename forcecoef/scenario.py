"""Cutting scenarios: a tool, a cut and coefficients, and the force they make at a depth.

:class:`Scenario` is the one record of (tool, cut, coefficients) that the SLE
models and the support controllers build on; :meth:`Scenario.force_N` is the
one place where "the force of this process at depth d" is evaluated (which
depth varies, which component, how many discs).

A scenario is a TOML parameter set with three sections (units in the key
names, as everywhere in thinwall)::

    [tool]          flutes, diameter_mm, helix_deg, corner_radius_mm (opt.), pitch_deg (opt.),
                    runout_mm (opt.), runout_angle_deg (opt.)
    [cut]           feed_mm_per_tooth, rpm, axial_depth_mm, radial_depth_mm, milling
    [coefficients]  ktc, krc, kac, kte, kre, kae     (N/mm^2 and N/mm)

The thesis's sets ship in ``calibration_data`` (``scenario_peripheral``:
Table 3.4/4.1; ``scenario_face``: Table 4.2, helix -35 deg;
``scenario_face_positive_helix``: Table 3.5, helix +35 deg).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from forcecoef.model import (DEFAULT_DISC_HEIGHT_MM, MIN_DISCS, Cut, CuttingCoefficients, Tool, cutting_forces,
                             disc_count)
from thinwall_base.errors import InputFileError, InvalidParameterError

__all__ = ["Scenario", "HasScenario", "load_scenario", "scenario_from_dict", "force_period_rad", "SCENARIO_NAMES", "COMPONENTS",
           "DEPTH_KINDS"]

#: Force components on the tool (tool frame), in the order cutting_forces returns them.
COMPONENTS = ("Fx", "Fy", "Fz")
#: Which depth of cut a deflection changes: the axial (face milling) or the radial (peripheral) one.
DEPTH_KINDS = ("axial", "radial")

#: The thesis scenarios shipped in calibration_data.
SCENARIO_NAMES = ("scenario_peripheral", "scenario_face", "scenario_face_positive_helix")

_TOOL_KEYS = {"flutes", "diameter_mm", "helix_deg", "corner_radius_mm", "pitch_deg", "runout_mm",
              "runout_angle_deg"}
_CUT_KEYS = {"feed_mm_per_tooth", "rpm", "axial_depth_mm", "radial_depth_mm", "milling"}
_COEFF_KEYS = {"ktc", "krc", "kac", "kte", "kre", "kae"}


class HasScenario:
    """Mixin of the records that hold a ``scenario``: its tool, cut and coefficients as attributes."""

    __slots__ = ()

    @property
    def tool(self):
        return self.scenario.tool

    @property
    def cut(self):
        return self.scenario.cut

    @property
    def coefficients(self):
        return self.scenario.coefficients


@dataclass(frozen=True, slots=True)
class Scenario:
    """A tool, a cut and cutting coefficients, with where they came from.

    Parameters
    ----------
    tool, cut, coefficients : Tool, Cut, CuttingCoefficients
        The cutter, the nominal cutting conditions and the edge-force coefficients. [-]
    source : str
        Where the parameters come from. [-]
    """

    tool: Tool
    cut: Cut
    coefficients: CuttingCoefficients
    source: str = ""

    def __post_init__(self):
        for name, kind in (("tool", Tool), ("cut", Cut), ("coefficients", CuttingCoefficients)):
            if not isinstance(getattr(self, name), kind):
                raise InvalidParameterError(f"{name} must be a forcecoef.model.{kind.__name__}, "
                                            f"got {type(getattr(self, name)).__name__}")
        self.cut.check_tool(self.tool)

    def nominal_depth_mm(self, depth_kind: str) -> float:
        """The programmed axial or radial depth of cut. [mm]"""
        return self.cut.axial_depth_mm if _check_kind(depth_kind) == "axial" else self.cut.radial_depth_mm

    def disc_count(self, disc_height_mm: float = DEFAULT_DISC_HEIGHT_MM, *, axial_depth_mm: float | None = None,
                   minimum: int = MIN_DISCS) -> int:
        """Axial discs of about ``disc_height_mm`` over ``axial_depth_mm`` (default: the cut's). [-]"""
        depth = self.cut.axial_depth_mm if axial_depth_mm is None else axial_depth_mm
        return disc_count(depth, disc_height_mm, minimum=minimum)

    def force_N(self, phi_rad, depth_mm=None, *, depth_kind: str = "radial", component: str = "Fy",
                n_discs: int | None = None) -> np.ndarray:
        """One force component on the tool at rotation angles, at a varying depth of cut. [N]

        Parameters
        ----------
        phi_rad : array_like
            Rotation angles of the tool. [rad]
        depth_mm : array_like or None
            The ``depth_kind`` depth of cut, broadcast against ``phi_rad``
            (a depth per sample, or a grid of depths); None = the nominal one. [mm]
        depth_kind : {"axial", "radial"}
            Which depth ``depth_mm`` replaces; the other stays the cut's. [-]
        component : {"Fx", "Fy", "Fz"}
            Force component on the tool, tool frame. [-]
        n_discs : int or None
            Axial discs of the force model; None = :meth:`disc_count` of the cut. [-]

        Returns
        -------
        ndarray
            Shape of ``phi_rad`` broadcast with ``depth_mm``. [N]
        """
        _check_kind(depth_kind)
        if component not in COMPONENTS:
            raise InvalidParameterError(f"component must be one of {', '.join(COMPONENTS)}, got {component!r}")
        axial, radial = self.cut.axial_depth_mm, self.cut.radial_depth_mm
        phi = np.asarray(phi_rad, dtype=float)
        if depth_mm is not None:
            depth = np.asarray(depth_mm, dtype=float)
            shape = np.broadcast_shapes(phi.shape, depth.shape)
            phi, depth = np.broadcast_to(phi, shape), np.broadcast_to(depth, shape)
            axial, radial = (depth, radial) if depth_kind == "axial" else (axial, depth)
        forces = cutting_forces(phi, tool=self.tool, coefficients=self.coefficients,
                                feed_mm_per_tooth=self.cut.feed_mm_per_tooth, axial_depth_mm=axial,
                                radial_depth_mm=radial, milling=self.cut.milling,
                                n_discs=self.disc_count() if n_discs is None else n_discs)
        return forces[COMPONENTS.index(component)]


def force_period_rad(tool: Tool) -> float:
    """Rotation over which the force repeats: one tooth pitch if the flutes are alike, else a turn. [rad]"""
    if tool.pitch_deg is None and tool.runout_mm == 0.0:
        return 2.0 * math.pi / tool.flutes
    return 2.0 * math.pi


def _check_kind(depth_kind: str) -> str:
    if depth_kind not in DEPTH_KINDS:
        raise InvalidParameterError(f"depth_kind must be one of {', '.join(DEPTH_KINDS)}, got {depth_kind!r}")
    return depth_kind


def scenario_from_dict(params: dict, source: str, *, coefficients_optional: bool = False) -> Scenario:
    """Build a :class:`Scenario` from parsed TOML; errors name ``source`` and the key.

    ``coefficients_optional``: a missing [coefficients] section is allowed (the
    caller supplies the coefficients, e.g. a part file); they are then zero
    placeholders and ``source`` says so.
    """
    sections = {}
    if coefficients_optional and "coefficients" not in params:
        params = {**params, "coefficients": {"ktc": 0.0, "krc": 0.0}}
        source = f"{source} (no [coefficients]: supplied by the caller)"
    for section, allowed in (("tool", _TOOL_KEYS), ("cut", _CUT_KEYS), ("coefficients", _COEFF_KEYS)):
        values = params.get(section)
        if not isinstance(values, dict):
            raise InputFileError(f"{source}: missing section [{section}]")
        unknown = sorted(set(values) - allowed)
        if unknown:
            raise InputFileError(f"{source}: unknown key(s) in [{section}]: {', '.join(unknown)}; "
                                 f"allowed: {', '.join(sorted(allowed))}")
        sections[section] = dict(values)
    if "pitch_deg" in sections["tool"]:
        sections["tool"]["pitch_deg"] = tuple(sections["tool"]["pitch_deg"])
    try:
        tool = Tool(**sections["tool"])
        cut = Cut(**sections["cut"])
        coefficients = CuttingCoefficients(**sections["coefficients"])
        cut.check_tool(tool)
    except TypeError as exc:  # a required key is missing
        raise InputFileError(f"{source}: {exc}") from None
    except InvalidParameterError as exc:
        raise InputFileError(f"{source}: {exc}") from None
    return Scenario(tool, cut, coefficients, source)


def load_scenario(name_or_path: str | Path, *, coefficients_optional: bool = False) -> Scenario:
    """Load a shipped scenario by name, or a TOML file by path (see :func:`scenario_from_dict`)."""
    text = str(name_or_path)
    path = Path(text)
    if path.suffix.lower() == ".toml" or path.exists():
        try:
            params = tomllib.loads(path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise InputFileError(f"{path}: no such scenario file") from None
        except tomllib.TOMLDecodeError as exc:
            raise InputFileError(f"{path}: not valid TOML ({exc})") from None
        return scenario_from_dict(params, str(path), coefficients_optional=coefficients_optional)
    import calibration_data

    params, meta = calibration_data.load_parameters(text)
    return scenario_from_dict(params, f"{text} ({meta.get('source', 'calibration_data')})")
