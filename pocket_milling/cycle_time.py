"""Cycle time and material removal rate of one closed pocket from its volume and the feeds.

D.1 Table 2's MRR is the pocket volume over the cycle time: 122 x 88 x 30 =
322,080 mm^3; / 6.14 min = 52,456 mm^3/min, / 9.75 min = 33,034 (D.1 prints
33,033: truncated, not rounded). The 37 % "productivity increase" is the
time saved, 1 - 6.14/9.75 = 37.0 % (the MRR rises by 58.8 %).

The nominal time from the feeds (:func:`nominal_cycle_time`) cuts at the
nominal engagement all the time and moves in no air:

* roughing removes (L - 2 s_w)(W - 2 s_w)(depth - s_f) at a_p a_e v_f;
* floor finishing covers the floor in strips of the step-over at the
  finishing feed; wall finishing runs the perimeter once (30 mm < the 32 mm
  cutting length).

It comes out near half of D.1's times. What the nominal model leaves out, the
two D.1 times identify (:func:`identify_overheads`): only the roughing feed
differs between the two sets, so the difference of the two times is the
roughing time at 0.30 mm/tooth; what is left is finishing plus non-cutting
time. Two numbers, two unknowns: this is an identification, not a check.
"""

from __future__ import annotations

from dataclasses import dataclass

from forcecoef.model import Tool
from pocket_milling.layout import PocketProfile
from pocket_milling.process import PocketProcess

__all__ = ["CycleTime", "nominal_cycle_time", "material_removal_rate_mm3_per_min", "identify_overheads"]


@dataclass(frozen=True, slots=True, kw_only=True)
class CycleTime:
    """Times of one closed pocket. [min]; volume [mm^3]; MRR [mm^3/min]."""

    roughing_min: float
    floor_finishing_min: float
    wall_finishing_min: float
    pocket_volume_mm3: float

    @property
    def total_min(self) -> float:
        return self.roughing_min + self.floor_finishing_min + self.wall_finishing_min

    @property
    def material_removal_rate_mm3_per_min(self) -> float:
        return material_removal_rate_mm3_per_min(self.pocket_volume_mm3, self.total_min)


def material_removal_rate_mm3_per_min(volume_mm3: float, time_min: float) -> float:
    """MRR as D.1 Table 2 defines it: pocket volume / cycle time. [mm^3/min]"""
    return float(volume_mm3) / float(time_min)


def nominal_cycle_time(profile: PocketProfile, process: PocketProcess, tool: Tool) -> CycleTime:
    """Cutting time at the nominal engagement, no air moves (module docstring). [min]"""
    L, W, depth = profile.pocket_length_mm, profile.pocket_width_mm, profile.pocket_depth_mm
    sw, sf = process.wall_stock_mm, process.floor_stock_mm
    feed_speed = lambda fz: fz * tool.flutes * process.rpm  # noqa: E731  [mm/min]
    rough_volume = (L - 2 * sw) * (W - 2 * sw) * (depth - sf)
    roughing = rough_volume / (process.roughing_axial_mm * process.roughing_radial_mm
                               * feed_speed(process.roughing_feed_mm_per_tooth))
    # strips of the step-over across the floor inside the tool radius from the walls
    floor_path = (L - tool.diameter_mm) * (W - tool.diameter_mm) / process.floor_stepover_mm + 2 * (L + W)
    floor = floor_path / feed_speed(process.finishing_feed_mm_per_tooth)
    walls = 2 * (L + W) / feed_speed(process.finishing_feed_mm_per_tooth)
    return CycleTime(roughing_min=roughing, floor_finishing_min=floor, wall_finishing_min=walls,
                     pocket_volume_mm3=profile.pocket_volume_mm3())


def identify_overheads(aggressive_min: float, conservative_min: float, *, roughing_feed_ratio: float = 2.0) -> dict:
    """Split two measured cycle times into roughing and the rest (module docstring). [min]

    With roughing time proportional to 1/feed and ``conservative_feed = aggressive_feed / ratio``:
    t_c - t_a = (ratio - 1) t_rough_a.
    """
    rough_a = (conservative_min - aggressive_min) / (roughing_feed_ratio - 1.0)
    return {"roughing_aggressive_min": rough_a, "roughing_conservative_min": roughing_feed_ratio * rough_a,
            "finishing_and_air_min": aggressive_min - rough_a}
