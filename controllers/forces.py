"""The deflecting force of a process at rotation angles and effective depths, for the closed loop.

:class:`DeflectingForce` answers F(angle, depth) and dF/d(depth) of the
force that deflects the wall (:attr:`controllers.process.Process.component`)
either from a :class:`controllers.forcetable.ForceTable` (the default:
built once per cut, widened when the solved depths leave it) or directly
from :meth:`forcecoef.scenario.Scenario.force_N` at every call
(``force_evaluation="direct"``, the reference the tests check the table with).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from controllers.forcetable import ForceTable, build_force_table
from controllers.process import Process
from forcecoef.scenario import force_period_rad
from thinwall_base.errors import InvalidParameterError

__all__ = ["DeflectingForce", "force_operating_point", "FORCE_EVALUATIONS"]

FORCE_EVALUATIONS = ("table", "direct")

#: Table depth ranges are rounded out to multiples of this, so that nearby runs share a cached table. [mm]
_RANGE_ROUNDING_MM = 0.05
#: When the solved depths leave the table, the new range reaches 20 % beyond the deepest
#: plus 0.1 mm (and 0.1 mm below the shallowest): one widening usually covers the next sweeps. [-], [mm]
_WIDEN_FACTOR = 1.2
_WIDEN_MARGIN_MM = 0.1
#: Central-difference step of the direct slope dF/d(depth): far below the 0.025 mm discs
#: (the force is piecewise linear between disc boundaries) and far above rounding. [mm]
_SLOPE_STEP_MM = 1e-4
#: Samples over one force period for the operating point: 1/12 deg over a 120 deg tooth pitch,
#: fine enough to catch the peak force of a pulse. [-]
_OPERATING_POINT_SAMPLES = 1440
#: Depth range of the table built for an operating point: half to one and a half times the depth. [-]
_OPERATING_RANGE = (0.5, 1.5)


@lru_cache(maxsize=16)
def _cached_table(process: Process, lo: float, hi: float, angle_step_deg: float, disc_height_mm: float):
    return build_force_table(process.scenario, depth_kind=process.depth_kind, component=process.component,
                             depth_range_mm=(lo, hi), angle_step_deg=angle_step_deg,
                             disc_height_mm=disc_height_mm)


class DeflectingForce:
    """Deflecting force F(angle, depth) of a process, by table (auto-widened) or directly.

    Parameters
    ----------
    process : Process
        The cut and its coupling. [-]
    depth_range_mm : (float, float)
        Depths the table must cover at first. [mm]
    evaluation : {"table", "direct"}
        Force table or the force model at every call. [-]
    table_angle_step_deg, disc_height_mm : float
        Table angle spacing [deg] and axial disc height [mm].
    table : ForceTable or None
        A table of this process to start from (overrides ``evaluation``). [-]
    """

    def __init__(self, process: Process, depth_range_mm: tuple[float, float], *, evaluation: str = "table",
                 table_angle_step_deg: float = 0.5, disc_height_mm: float = 0.025,
                 table: ForceTable | None = None):
        if evaluation not in FORCE_EVALUATIONS:
            raise InvalidParameterError(f"force evaluation must be one of {', '.join(FORCE_EVALUATIONS)}, "
                                        f"got {evaluation!r}")
        self.process = process
        self.table_angle_step_deg = table_angle_step_deg
        self.disc_height_mm = disc_height_mm
        self.table: ForceTable | None = None
        self._range = tuple(depth_range_mm)
        if table is not None:
            if (table.depth_kind, table.component) != (process.depth_kind, process.component):
                raise InvalidParameterError(
                    f"force table holds {table.component}({table.depth_kind} depth); this process needs "
                    f"{process.component}({process.depth_kind} depth)")
            self.table = table
            self._range = (table.min_table_depth_mm, table.max_depth_mm)
        elif evaluation == "table":
            self._build(*self._range)

    def _build(self, lo, hi):
        step = _RANGE_ROUNDING_MM
        lo = max(0.0, math.floor(lo / step) * step)
        hi = math.ceil(hi / step) * step
        self._range = (lo, hi)
        self.table = _cached_table(self.process, lo, hi, self.table_angle_step_deg, self.disc_height_mm)

    def covers(self, depth: np.ndarray) -> bool:
        """Every depth is 0 or inside the table (always True without a table)."""
        if self.table is None:
            return True
        inside = (depth == 0) | ((depth >= self.table.min_table_depth_mm) & (depth <= self.table.max_depth_mm))
        return bool(np.all(inside))

    def extend(self, depth: np.ndarray) -> None:
        """Widen the table so that it covers ``depth``. [mm]"""
        positive = depth[depth > 0]
        lo = min(self._range[0], float(positive.min()) - _WIDEN_MARGIN_MM) if positive.size else self._range[0]
        hi = max(self._range[1], float(depth.max()) * _WIDEN_FACTOR + _WIDEN_MARGIN_MM)
        self._build(max(lo, 0.0), hi)

    def _direct(self, phi, depth):
        # one disc grid over the deepest depth the run may reach
        n_discs = self.process.disc_count(self.disc_height_mm, self._range[1])
        return self.process.deflecting_force_N(phi, depth, n_discs=n_discs)

    def force(self, phi, depth):
        """Force on the tool at rotation angles and effective depths (broadcast). [N]"""
        if self.table is not None:
            return self.table.force_N(phi, depth)
        return self._direct(phi, np.clip(depth, 0.0, None))

    def force_and_slope(self, phi, depth):
        """Force [N] and its slope dF/d(depth) [N/mm]."""
        if self.table is not None:
            return self.table.force_and_slope(phi, depth)
        h = _SLOPE_STEP_MM
        f = self._direct(phi, np.clip(depth, 0.0, None))
        up = self._direct(phi, depth + h)
        down = self._direct(phi, np.clip(depth - h, 0.0, None))
        width = (depth + h) - np.clip(depth - h, 0.0, None)
        return f, (up - down) / width

    def operating_point(self, depth: float, *, at_peak: bool) -> tuple[float, float]:
        """Force [N] and slope dF/d(depth) [N/mm] at a constant depth: mean over one
        force period, or at the peak force of the period (surface generation, peripheral)."""
        period = force_period_rad(self.process.tool)
        phi = np.linspace(0.0, period, _OPERATING_POINT_SAMPLES, endpoint=False)
        f, s = self.force_and_slope(phi, np.full(phi.shape, depth))
        if at_peak:
            i = int(np.argmax(f))
            return float(f[i]), float(s[i])
        return float(np.mean(f)), float(np.mean(s))


def force_operating_point(process: Process, depth_mm: float, *, at_peak: bool = False,
                          settings=None) -> tuple[float, float]:
    """Deflecting force [N] and its slope dF/d(depth) [N/mm] at a constant depth.

    The mean over one force period, or (``at_peak``) the values at the peak
    force, from the same force evaluation the closed loop uses
    (``settings``: a :class:`controllers.loop.SimulationSettings`, default its defaults).
    """
    if settings is None:
        from controllers.config import SimulationSettings

        settings = SimulationSettings()
    lo, hi = _OPERATING_RANGE
    forces = DeflectingForce(process, (max(0.0, lo * depth_mm), hi * depth_mm),
                             evaluation=settings.force_evaluation,
                             table_angle_step_deg=settings.table_angle_step_deg,
                             disc_height_mm=settings.disc_height_mm)
    return forces.operating_point(depth_mm, at_peak=at_peak)
