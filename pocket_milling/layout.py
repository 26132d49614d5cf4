"""The eight-pocket L-profile as a union of boxes minus pockets, and the pockets' own coordinates.

What the seed gives (D.1 Table 1, calibration_data ``pocket_part``): Al 7075-T6,
496 x 215 x 72 mm, L-shaped, eight 122 x 88 x 30 mm pockets (six closed, two
open), 2 mm floors and side walls. What it does not give, and this module
chooses (and the part file ``pocket_profile`` repeats):

* **The L.** Workpiece frame x along the 496 mm length, y across the 215 mm
  width, z up the 72 mm height. The pocketed leg is a plate 496 x 215 mm and
  ``depth + floor`` = 32 mm thick (z in [0, 32]); the other leg stands on its
  edge along y = 182..215 mm, 33 mm thick and 72 mm tall (z in [0, 72]).
* **The pockets.** Two rows of four along x, open upward (+z); their floors
  are z in [0, 2] mm, so the back face of every floor is the z = 0 face the pad
  pushes on. Along x: 4 x 122 mm + 3 ribs of 2 mm = 494 mm, and one 2 mm end
  wall: row 1 is open at x = 0, row 2 at x = 496 (the "two open pockets", one
  per row, on opposite ends, as the pockets alternate from side to side).
  Along y: 2 + 88 + 2 + 88 + 2 = 182 mm, then the standing leg.
* **Fillets.** None in the model: pocket corners (tool radius 8 mm in plan,
  corner radius 4 mm at the floor) are sharp. Fillets stiffen the floor's edge
  a little; the model errs on the flexible side there.
* **Numbering.** Pocket 1..4 in row 1 (y = 2..90 mm) from x = 0, pocket 5..8 in
  row 2 (y = 92..180 mm) from x = 0.

Pocket coordinates: a floor point is (pocket, u, v), u along x from the
pocket's low-x edge, v along y from its low-y edge [mm], on the floor; a side
wall point is (pocket, wall, s, h): wall in {"x0", "x1", "y0", "y1"} (the wall
at the pocket's low/high x or y), s along the wall from its low end, h up the
wall from the floor's top face (z = floor thickness) [mm]. The 9 probe points
of D.1 Fig 8 are not dimensioned in the seed: a 3 x 3 grid at 1/4, 1/2, 3/4
of each floor span, point 5 in the centre (the point D.1 Fig 9 taps).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from thinwall_base.errors import InvalidParameterError

__all__ = ["PocketProfile", "Pocket", "WALLS", "default_profile"]

#: Side walls of a pocket: the wall at its low/high x or y edge.
WALLS = ("x0", "x1", "y0", "y1")


@dataclass(frozen=True, slots=True, kw_only=True)
class Pocket:
    """One pocket: its number, rectangle, depth and whether a side is open. [mm]"""

    number: int
    x_mm: tuple[float, float]
    y_mm: tuple[float, float]
    floor_mm: float          #: floor thickness; the floor is z in [0, floor_mm]. [mm]
    top_mm: float            #: top of the side walls. [mm]
    open_side: str | None = None   #: the wall that is missing (an open pocket), or None. [-]

    @property
    def length_mm(self) -> float:
        return self.x_mm[1] - self.x_mm[0]

    @property
    def width_mm(self) -> float:
        return self.y_mm[1] - self.y_mm[0]

    def floor_point(self, u_mm: float, v_mm: float) -> np.ndarray:
        """Workpiece point (x, y, 0) under floor point (u, v): the floor's back face. [mm]"""
        self._check_uv(u_mm, v_mm)
        return np.array([self.x_mm[0] + u_mm, self.y_mm[0] + v_mm, 0.0])

    def _check_uv(self, u_mm, v_mm):
        if not (0.0 <= u_mm <= self.length_mm and 0.0 <= v_mm <= self.width_mm):
            raise InvalidParameterError(
                f"pocket {self.number}: floor point u={u_mm:g}, v={v_mm:g} mm lies outside the floor "
                f"(u in [0, {self.length_mm:g}], v in [0, {self.width_mm:g}] mm)")

    def probe_points_uv(self) -> np.ndarray:
        """The 9 probe / tap points, (9, 2) u, v: a 3 x 3 grid at 1/4, 1/2, 3/4 (point 5 central). [mm]"""
        f = np.array([0.25, 0.5, 0.75])
        uu, vv = np.meshgrid(f * self.length_mm, f * self.width_mm, indexing="xy")
        return np.column_stack([uu.reshape(-1), vv.reshape(-1)])

    def wall_point(self, wall: str, s_mm: float, h_mm: float) -> tuple[np.ndarray, np.ndarray]:
        """Point on the pocket-side face of a side wall and that face's outward normal (into the pocket). [mm]"""
        if wall not in WALLS:
            raise InvalidParameterError(f"pocket {self.number}: wall must be one of {', '.join(WALLS)}, got {wall!r}")
        if wall == self.open_side:
            raise InvalidParameterError(f"pocket {self.number} is open on side {wall}: there is no wall there")
        span = self.length_mm if wall in ("y0", "y1") else self.width_mm
        height = self.top_mm - self.floor_mm
        if not (0.0 <= s_mm <= span and 0.0 <= h_mm <= height):
            raise InvalidParameterError(f"pocket {self.number} wall {wall}: s={s_mm:g}, h={h_mm:g} mm lies off "
                                        f"the wall (s in [0, {span:g}], h in [0, {height:g}] mm)")
        z = self.floor_mm + h_mm
        if wall == "x0":
            return np.array([self.x_mm[0], self.y_mm[0] + s_mm, z]), np.array([1.0, 0.0, 0.0])
        if wall == "x1":
            return np.array([self.x_mm[1], self.y_mm[0] + s_mm, z]), np.array([-1.0, 0.0, 0.0])
        if wall == "y0":
            return np.array([self.x_mm[0] + s_mm, self.y_mm[0], z]), np.array([0.0, 1.0, 0.0])
        return np.array([self.x_mm[0] + s_mm, self.y_mm[1], z]), np.array([0.0, -1.0, 0.0])


@dataclass(frozen=True, slots=True, kw_only=True)
class PocketProfile:
    """The L-profile's parameters (defaults: D.1 Table 1 plus this module's choices). [mm]"""

    length_mm: float = 496.0
    width_mm: float = 215.0
    height_mm: float = 72.0
    pocket_length_mm: float = 122.0
    pocket_width_mm: float = 88.0
    pocket_depth_mm: float = 30.0
    floor_mm: float = 2.0
    wall_mm: float = 2.0
    columns: int = 4          #: pockets per row along x. [-]
    rows: int = 2             #: rows along y. [-]

    def __post_init__(self):
        for name in ("length_mm", "width_mm", "height_mm", "pocket_length_mm", "pocket_width_mm",
                     "pocket_depth_mm", "floor_mm", "wall_mm"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise InvalidParameterError(f"PocketProfile.{name} must be > 0 mm, got {v!r}")
        used_x = self.columns * self.pocket_length_mm + self.columns * self.wall_mm
        if abs(used_x - self.length_mm) > 1e-9:
            raise InvalidParameterError(
                f"PocketProfile: {self.columns} pockets of {self.pocket_length_mm:g} mm with {self.columns - 1} "
                f"ribs and one end wall of {self.wall_mm:g} mm need length_mm = {used_x:g}, got {self.length_mm:g}")
        if self.leg_thickness_mm <= 0:
            raise InvalidParameterError(f"PocketProfile: {self.rows} rows of {self.pocket_width_mm:g} mm pockets "
                                        f"do not fit in width_mm = {self.width_mm:g}")
        if self.height_mm <= self.plate_thickness_mm:
            raise InvalidParameterError(f"PocketProfile.height_mm ({self.height_mm:g}) must exceed the pocketed "
                                        f"leg's thickness ({self.plate_thickness_mm:g} mm)")

    @property
    def plate_thickness_mm(self) -> float:
        """Thickness of the pocketed leg: pocket depth + floor. [mm]"""
        return self.pocket_depth_mm + self.floor_mm

    @property
    def pocketed_width_mm(self) -> float:
        return self.rows * self.pocket_width_mm + (self.rows + 1) * self.wall_mm

    @property
    def leg_thickness_mm(self) -> float:
        """Thickness (along y) of the standing leg. [mm]"""
        return self.width_mm - self.pocketed_width_mm

    def boxes(self) -> list[tuple[tuple, tuple]]:
        """The union: the pocketed leg and the standing leg, as (lo, hi) corners. [mm]"""
        return [((0.0, 0.0, 0.0), (self.length_mm, self.width_mm, self.plate_thickness_mm)),
                ((0.0, self.pocketed_width_mm, 0.0), (self.length_mm, self.width_mm, self.height_mm))]

    def pockets(self) -> list[Pocket]:
        """The eight pockets, numbered 1..4 (row 1) and 5..8 (row 2) from x = 0."""
        out = []
        for r in range(self.rows):
            y0 = self.wall_mm + r * (self.pocket_width_mm + self.wall_mm)
            # row 1 open at x = 0 (its end wall at x = length); row 2 the other way round
            x_start = 0.0 if r % 2 == 0 else self.wall_mm
            for c in range(self.columns):
                x0 = x_start + c * (self.pocket_length_mm + self.wall_mm)
                open_side = None
                if r % 2 == 0 and c == 0:
                    open_side = "x0"
                if r % 2 == 1 and c == self.columns - 1:
                    open_side = "x1"
                out.append(Pocket(number=r * self.columns + c + 1, x_mm=(x0, x0 + self.pocket_length_mm),
                                  y_mm=(y0, y0 + self.pocket_width_mm), floor_mm=self.floor_mm,
                                  top_mm=self.plate_thickness_mm, open_side=open_side))
        return out

    def cuts(self) -> list[tuple[tuple, tuple]]:
        """The pockets as cut boxes (open pockets run through their open end). [mm]"""
        out = []
        for p in self.pockets():
            x0, x1 = p.x_mm
            if p.open_side == "x0":
                x0 = -1.0
            if p.open_side == "x1":
                x1 = self.length_mm + 1.0
            out.append(((x0, p.y_mm[0], p.floor_mm), (x1, p.y_mm[1], self.plate_thickness_mm + 1.0)))
        return out

    def pocket(self, number: int) -> Pocket:
        pockets = self.pockets()
        if not (isinstance(number, (int, np.integer)) and 1 <= number <= len(pockets)):
            raise InvalidParameterError(f"pocket must be 1..{len(pockets)}, got {number!r}")
        return pockets[int(number) - 1]

    def pocket_volume_mm3(self) -> float:
        """Volume of one pocket, length x width x depth (what D.1 Table 2's MRR divides). [mm^3]"""
        return self.pocket_length_mm * self.pocket_width_mm * self.pocket_depth_mm


def default_profile() -> PocketProfile:
    """The shipped profile: D.1 Table 1's dimensions (calibration_data ``pocket_part``) and the layout above."""
    import calibration_data

    d, _ = calibration_data.load_parameters("pocket_part")
    return PocketProfile(length_mm=d["length_mm"], width_mm=d["width_mm"], height_mm=d["height_mm"],
                         pocket_length_mm=d["pocket_length_mm"], pocket_width_mm=d["pocket_width_mm"],
                         pocket_depth_mm=d["pocket_depth_mm"], floor_mm=d["floor_thickness_mm"],
                         wall_mm=d["wall_thickness_mm"])
