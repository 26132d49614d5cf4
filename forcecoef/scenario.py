"""Named or file-based cutting scenarios: a tool, a cut and coefficients.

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

import tomllib
from dataclasses import dataclass
from pathlib import Path

from forcecoef.model import Cut, CuttingCoefficients, Tool
from thinwall_base.errors import InputFileError, InvalidParameterError

__all__ = ["Scenario", "load_scenario", "scenario_from_dict", "SCENARIO_NAMES"]

#: The thesis scenarios shipped in calibration_data.
SCENARIO_NAMES = ("scenario_peripheral", "scenario_face", "scenario_face_positive_helix")

_TOOL_KEYS = {"flutes", "diameter_mm", "helix_deg", "corner_radius_mm", "pitch_deg", "runout_mm",
              "runout_angle_deg"}
_CUT_KEYS = {"feed_mm_per_tooth", "rpm", "axial_depth_mm", "radial_depth_mm", "milling"}
_COEFF_KEYS = {"ktc", "krc", "kac", "kte", "kre", "kae"}


@dataclass(frozen=True, slots=True)
class Scenario:
    """A tool, a cut and cutting coefficients, with where they came from."""

    tool: Tool
    cut: Cut
    coefficients: CuttingCoefficients
    source: str


def scenario_from_dict(params: dict, source: str) -> Scenario:
    """Build a :class:`Scenario` from parsed TOML; errors name ``source`` and the key."""
    sections = {}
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


def load_scenario(name_or_path: str | Path) -> Scenario:
    """Load a shipped scenario by name, or a TOML file by path."""
    text = str(name_or_path)
    path = Path(text)
    if path.suffix.lower() == ".toml" or path.exists():
        try:
            params = tomllib.loads(path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise InputFileError(f"{path}: no such scenario file") from None
        except tomllib.TOMLDecodeError as exc:
            raise InputFileError(f"{path}: not valid TOML ({exc})") from None
        return scenario_from_dict(params, str(path))
    import calibration_data

    params, meta = calibration_data.load_parameters(text)
    return scenario_from_dict(params, f"{text} ({meta.get('source', 'calibration_data')})")
