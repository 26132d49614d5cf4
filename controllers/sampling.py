"""Samples of a pass along a tool path, and reductions per control period and per tooth period.

The tool moves along the path at the feed speed c N n / 60 while the spindle
turns; a sample is taken every ``angle_step_deg`` of rotation. Every sample
carries its time, place, stiffness k(x, y), robot position error and the
control period it falls in.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from controllers.position_error import PositionErrorProfile
from controllers.process import Process
from thinwall_base.errors import InvalidParameterError

__all__ = ["PassSamples", "sample_pass", "period_reduce", "generating_samples", "MEASUREMENTS"]

#: Spacing along the path of the stiffness evaluations, interpolated (as compliance) to the samples:
#: an FE map costs one forward solve per point, and a pass has ~10^5 samples on ~10^3 such points. [mm]
STIFFNESS_GRID_MM = 0.1
#: Period measurement: the mean of the signal over the period's samples, or its value at the start.
MEASUREMENTS = ("mean", "instant")
#: A sample within this fraction of a period (or a tooth) of a boundary belongs to the later one:
#: t / T of a sample exactly on a boundary may round to just below the integer. [-]
_BOUNDARY_ROUNDING = 1e-9


@dataclass(frozen=True, slots=True)
class PassSamples:
    """Per-sample quantities of a pass and its control-period partition.

    Attributes
    ----------
    time_s, s_mm, x_mm, y_mm : ndarray
        Time [s], distance along the path and position [mm].
    k : ndarray
        Wall stiffness k(x, y). [N/mm]
    delta : ndarray
        Robot position error delta_pe. [mm]
    phi : ndarray
        Spindle rotation angle. [rad]
    period : ndarray
        Control period of each sample. [-]
    starts, counts : ndarray
        First sample and number of samples of each period. [-]
    """

    time_s: np.ndarray
    s_mm: np.ndarray
    x_mm: np.ndarray
    y_mm: np.ndarray
    k: np.ndarray
    delta: np.ndarray
    phi: np.ndarray
    period: np.ndarray
    starts: np.ndarray
    counts: np.ndarray

    @property
    def n_periods(self) -> int:
        return int(self.starts.size)


def sample_pass(process: Process, path, stiffness_map, position_error: PositionErrorProfile | None, *,
                angle_step_deg: float, period_s: float) -> PassSamples:
    """Sample a pass every ``angle_step_deg`` of spindle rotation, in control periods of ``period_s``.

    Raises
    ------
    InvalidParameterError
        The path is shorter than one sample step.
    """
    speed = process.feed_speed_mm_per_s
    omega = process.spindle_rad_per_s
    duration = path.length_mm / speed
    dt = math.radians(angle_step_deg) / omega
    n = int(math.floor(duration / dt + _BOUNDARY_ROUNDING)) + 1
    if n < 2:
        raise InvalidParameterError(f"path {path.name!r} is too short for one sample step")
    t = np.arange(n) * dt
    s = np.minimum(t * speed, path.length_mm)
    x = np.interp(s, path.s_mm, path.x_mm)
    y = np.interp(s, path.s_mm, path.y_mm)
    k = _stiffness_along(stiffness_map, path, s, x, y)
    delta = np.zeros(n) if position_error is None else position_error.at(s)
    period = np.floor(t / period_s + _BOUNDARY_ROUNDING).astype(np.intp)
    starts = np.flatnonzero(np.r_[True, np.diff(period) > 0])
    counts = np.diff(np.r_[starts, n])
    period = np.repeat(np.arange(starts.size), counts)   # renumber: periods without samples are impossible
    phi = omega * t
    phi.flags.writeable = False   # the same angles at every solve: the force table keeps their columns
    return PassSamples(t, s, x, y, k, delta, phi, period, starts, counts)


def _stiffness_along(stiffness_map, path, s, x, y) -> np.ndarray:
    """k at the samples: from a grid every STIFFNESS_GRID_MM along the path (and its vertices), compliance
    interpolated linearly in s, when the samples outnumber that grid; else at the samples themselves.

    Between grid points the samples lie on the path's straight segment, and 1/k of the maps (a
    polynomial, or the FE plate's smooth Hermite field) changes by O(h^2 k'') over h = 0.1 mm: below
    1e-6 relative on the thesis and part maps (tests/controllers/test_sampling_grid.py).
    """
    grid = np.union1d(np.linspace(0.0, path.length_mm, int(math.ceil(path.length_mm / STIFFNESS_GRID_MM)) + 1),
                      np.clip(path.s_mm, 0.0, path.length_mm))
    if grid.size >= s.size:
        return np.asarray(stiffness_map.stiffness_N_per_mm(x, y), dtype=float)
    kg = np.asarray(stiffness_map.stiffness_N_per_mm(np.interp(grid, path.s_mm, path.x_mm),
                                                     np.interp(grid, path.s_mm, path.y_mm)), dtype=float)
    with np.errstate(divide="ignore"):
        compliance = np.interp(s, grid, 1.0 / kg)
        return 1.0 / compliance


def period_reduce(values: np.ndarray, samples: PassSamples, how: str,
                  weights: np.ndarray | None = None) -> np.ndarray:
    """Per-period mean (or first, ``how="instant"``) of a per-sample quantity, over the samples with weight 1."""
    if weights is None:
        if how == "instant":
            return values[samples.starts]
        return np.add.reduceat(values, samples.starts) / samples.counts
    w = weights.astype(float)
    if how == "instant":   # first weighted sample of each period (the period start if none)
        index = np.arange(values.size)
        first = np.minimum.reduceat(np.where(weights, index, values.size), samples.starts)
        first = np.where(first < values.size, first, samples.starts)
        return values[first]
    total = np.add.reduceat(w, samples.starts)
    mean = np.add.reduceat(values * w, samples.starts) / np.where(total > 0, total, 1.0)
    return np.where(total > 0, mean, np.add.reduceat(values, samples.starts) / samples.counts)


def generating_samples(process: Process, samples: PassSamples, force: np.ndarray) -> np.ndarray:
    """Samples that generate the surface: all (face), the peak-force sample of each tooth period (peripheral)."""
    if process.operation == "face":
        return np.ones(force.shape, dtype=bool)
    tooth = np.floor(samples.phi / (2.0 * math.pi / process.tool.flutes) + _BOUNDARY_ROUNDING).astype(np.intp)
    starts = np.flatnonzero(np.r_[True, np.diff(tooth) > 0])
    counts = np.diff(np.r_[starts, force.size])
    peak = np.repeat(np.maximum.reduceat(force, starts), counts)
    candidates = np.flatnonzero(force >= peak)
    _, first = np.unique(tooth[candidates], return_index=True)
    mask = np.zeros(force.shape, dtype=bool)
    mask[candidates[first]] = True
    return mask
