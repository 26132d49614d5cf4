"""The force model tabulated over rotation angle and depth of cut, for closed loops.

A closed loop along a 250 mm pass evaluates the cutting force at tens of
thousands of samples, several times per solve of the deflected depth and
several solves per run. :class:`ForceTable` calls
:func:`forcecoef.model.cutting_forces` once, on a grid of rotation angles
over one tooth pitch (one revolution for an uneven pitch or runout) times a
grid of depths, and then answers F(angle, depth) and dF/d(depth) by bilinear
interpolation. It does not re-implement the force model: every number comes
out of ``cutting_forces``.

Exactness. In one call of ``cutting_forces`` the axial discs sit on one grid
of height max(depth)/n_discs and a partly covered top disc cuts in proportion
to the covered height, so at a fixed angle the force is *piecewise linear* in
the axial depth with kinks at the disc boundaries. The axial table's depth
rows are those boundaries, so interpolation in depth is exact for that disc
grid; the only approximation is linear interpolation in angle (default 0.25
deg steps). For the radial depth (peripheral milling) the force is not
piecewise linear in depth (the immersion angle moves); rows every 0.01 mm
keep the interpolation error at the level of one disc entering the cut.
:func:`controllers.loop.simulate_pass` can use ``cutting_forces`` directly
instead (``force_evaluation="direct"``), which the tests use to check the
table.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from forcecoef.scenario import COMPONENTS, DEPTH_KINDS, Scenario, force_period_rad
from thinwall_base.errors import InvalidParameterError, OutOfDomainError

__all__ = ["ForceTable", "build_force_table", "force_period_rad", "DEPTH_KINDS", "COMPONENTS"]

#: Fewest angle columns of a table, however coarse the requested step (bilinear interpolation needs a grid). [-]
_MIN_ANGLES = 8


@dataclass(frozen=True, slots=True)
class ForceTable:
    """F(angle, depth) of one force component on a grid, from ``cutting_forces``.

    Attributes
    ----------
    angle_step_rad : float
        Spacing of the angle grid. [rad]
    period_rad : float
        Period of the force in the rotation angle. [rad]
    depths_mm : ndarray
        Depth rows (increasing; the first is 0, where the force is 0). [mm]
    values_N : ndarray
        Force on the tool, shape (depth rows, angles). [N]
    depth_kind : str
        "axial" or "radial". [-]
    component : str
        "Fx", "Fy" or "Fz". [-]
    n_discs : int
        Axial discs of the underlying force-model call. [-]
    """

    angle_step_rad: float
    period_rad: float
    depths_mm: np.ndarray
    values_N: np.ndarray
    depth_kind: str
    component: str
    n_discs: int
    _slopes: np.ndarray = field(repr=False)
    #: [angle array, (j0, j1, wa)] of the last read-only angle array asked for (see _angle_part)
    _angle_cache: list = field(default_factory=list, repr=False, compare=False)

    @property
    def max_depth_mm(self) -> float:
        return float(self.depths_mm[-1])

    @property
    def min_table_depth_mm(self) -> float:
        """Smallest non-zero row; below it the table interpolates linearly to F(0) = 0. [mm]"""
        return float(self.depths_mm[1])

    def _angle_part(self, angle_rad):
        """Columns j0, j1 and weight of the angles; the last array's are kept, since a pass asks
        for the same sample angles at every solve (only the depths change)."""
        cached = self._angle_cache
        if cached and cached[0] is angle_rad:
            return cached[1]
        angle = np.asarray(angle_rad, dtype=float)
        n = self.values_N.shape[1]
        u = np.mod(angle, self.period_rad) / self.angle_step_rad
        j0 = np.floor(u).astype(np.intp)
        wa = u - j0
        j0 %= n
        j1 = (j0 + 1) % n
        part = (j0, j1, wa)
        if isinstance(angle_rad, np.ndarray) and not angle_rad.flags.writeable:   # cannot change under us
            cached[:] = [angle_rad, part]
        return part

    def _depth_part(self, depth_mm):
        depth = np.asarray(depth_mm, dtype=float)
        if np.any(depth > self.max_depth_mm * (1 + 1e-12)):
            raise OutOfDomainError(
                f"depth {float(np.max(depth)):g} mm exceeds the force table's range "
                f"(0..{self.max_depth_mm:g} mm)")
        depth = np.clip(depth, 0.0, self.max_depth_mm)
        # rows: 0, then uniform from depths[1] (index arithmetic instead of a search)
        first = self.depths_mm[1]
        step = (self.depths_mm[-1] - first) / (self.depths_mm.size - 2) if self.depths_mm.size > 2 else first
        above = depth >= first
        i0 = np.where(above, np.clip(np.floor((depth - first) / step).astype(np.intp) + 1, 1,
                                     self.depths_mm.size - 2), 0)
        if self.depths_mm.size == 2:
            i0[...] = 0
        span = self.depths_mm[i0 + 1] - self.depths_mm[i0]
        wd = (depth - self.depths_mm[i0]) / span
        return i0, wd

    def _locate(self, angle_rad, depth_mm):
        j0, j1, wa = self._angle_part(angle_rad)
        i0, wd = self._depth_part(depth_mm)
        return i0, j0, j1, wa, wd   # fancy indexing broadcasts the angle and depth parts

    def force_N(self, angle_rad, depth_mm) -> np.ndarray:
        """Force on the tool at rotation angles and depths (broadcast). [N]"""
        i0, j0, j1, wa, wd = self._locate(angle_rad, depth_mm)
        v = self.values_N
        low = v[i0, j0] * (1 - wa) + v[i0, j1] * wa
        high = v[i0 + 1, j0] * (1 - wa) + v[i0 + 1, j1] * wa
        return low * (1 - wd) + high * wd

    def force_and_slope(self, angle_rad, depth_mm):
        """Force [N] and its derivative with respect to the depth [N/mm] (right derivative at rows)."""
        i0, j0, j1, wa, wd = self._locate(angle_rad, depth_mm)
        v, s = self.values_N, self._slopes
        low = v[i0, j0] * (1 - wa) + v[i0, j1] * wa
        high = v[i0 + 1, j0] * (1 - wa) + v[i0 + 1, j1] * wa
        slope = s[i0, j0] * (1 - wa) + s[i0, j1] * wa
        return low * (1 - wd) + high * wd, slope


def build_force_table(scenario: Scenario, *, depth_kind: str, component: str,
                      depth_range_mm: tuple[float, float], angle_step_deg: float = 0.25,
                      disc_height_mm: float = 0.02, radial_step_mm: float = 0.01) -> ForceTable:
    """Tabulate one force component over angle and depth with :meth:`Scenario.force_N`.

    Parameters
    ----------
    scenario : forcecoef.scenario.Scenario
        The cut; its own depth in ``depth_kind`` is replaced by the grid. [-]
    depth_kind : {"axial", "radial"}
        Which depth varies. [-]
    component : {"Fx", "Fy", "Fz"}
        Force component on the tool. [-]
    depth_range_mm : (float, float)
        Depths the table must cover, lo < hi; rows below lo are only the 0 row. [mm]
    angle_step_deg : float
        Angle grid spacing. [deg]
    disc_height_mm : float
        Target axial disc height of the force model (the disc grid spans 0..hi). [mm]
    radial_step_mm : float
        Row spacing for a radial table. [mm]
    """
    if depth_kind not in DEPTH_KINDS:
        raise InvalidParameterError(f"depth_kind must be one of {', '.join(DEPTH_KINDS)}, got {depth_kind!r}")
    if component not in COMPONENTS:
        raise InvalidParameterError(f"component must be one of {', '.join(COMPONENTS)}, got {component!r}")
    lo, hi = (float(v) for v in depth_range_mm)
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 <= lo < hi):
        raise InvalidParameterError(f"force table depth range must satisfy 0 <= lo < hi [mm], got {depth_range_mm!r}")
    for name, value in (("angle_step_deg", angle_step_deg), ("disc_height_mm", disc_height_mm),
                        ("radial_step_mm", radial_step_mm)):
        if not (math.isfinite(value) and value > 0):
            raise InvalidParameterError(f"force table {name} must be > 0, got {value!r}")
    tool = scenario.tool
    if depth_kind == "radial":
        hi = min(hi, tool.diameter_mm)
        lo = min(lo, hi - radial_step_mm)
    period = force_period_rad(tool)
    n_angles = max(_MIN_ANGLES, int(math.ceil(period / math.radians(angle_step_deg))))
    step = period / n_angles
    angles = np.arange(n_angles) * step
    if depth_kind == "axial":
        # rows on the disc boundaries of one disc grid over 0..hi: exact in depth (module docstring)
        n_discs = scenario.disc_count(disc_height_mm, axial_depth_mm=hi, minimum=1)
        h = hi / n_discs
        first = max(1, int(math.floor(lo / h)))
        rows = np.concatenate(([0.0], np.arange(first, n_discs + 1) * h))
    else:
        n_discs = scenario.disc_count(disc_height_mm)
        n_rows = max(2, int(math.ceil((hi - max(lo, 0.0)) / radial_step_mm)) + 1)
        rows = np.concatenate(([0.0], np.linspace(max(lo, radial_step_mm), hi, n_rows)))
        rows = np.unique(rows)
    values = np.array(scenario.force_N(angles[None, :], rows[:, None], depth_kind=depth_kind, component=component,
                                       n_discs=n_discs), dtype=float)
    values[0, :] = 0.0   # zero depth cuts nothing (exactly, whatever the edge terms)
    slopes = np.diff(values, axis=0) / np.diff(rows)[:, None]
    for arr in (rows, values, slopes):
        arr.flags.writeable = False
    return ForceTable(angle_step_rad=step, period_rad=period, depths_mm=rows, values_N=values,
                      depth_kind=depth_kind, component=component, n_discs=n_discs, _slopes=slopes)
