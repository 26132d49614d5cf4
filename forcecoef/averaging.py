"""Steady-cut windows and whole-revolution average forces of dynamometer recordings.

Altintas' average-force identification (thesis §3.2.2.2) needs, for each
trial, the mean force in steady cutting. This module

1. removes the dynamometer's zero offset and linear drift when the recording
   has air cutting before and/or after the cut (:func:`estimate_baseline`);
2. finds the steady window automatically, excluding the entry and exit
   transients (:func:`detect_steady_window`), or takes the one given;
3. averages over a **whole number of spindle revolutions** inside it
   (:func:`revolution_average`): runout makes the flutes cut unequal chips,
   but their sum over one revolution is what an even-pitch tool without
   runout would cut, so whole revolutions cancel it (a tooth period would not)
   -- as long as every flute stays in the cut. Where the chip thins to zero
   (the ends of a slot's arc) a flute set back by runout loses contact, and
   the averages move by an amount that grows as runout squared (in the force
   model, 3 um at 0.05-0.2 mm/tooth moves the Krc identified at 1300 rpm by
   about 0.4 % and a Kae of -0.11 N/mm by about +0.01 N/mm).

All averages are exact integrals of the piecewise-linear interpolant of the
samples over the window (not sums of samples), so they do not depend on where
the samples fall, only on the signal.

Detection, in terms of the one-revolution moving mean ``M(t)`` of the three
channels (which removes the tooth-passing oscillation and runout):

* noise level ``sigma``: robust spread (90th percentile) of the second differences of
  successive one-revolution means -- a straight ramp or drift has none --
  taken where ``|M - baseline|`` is within ``max(5 %, 5 sigma_0)`` of its
  plateau ``P`` (not on the entry/exit ramps, whose curvature is not noise;
  ``sigma_0`` is the same measure over the cut, where ``|M| > P / 2``);
* air cutting at the start: the stretch from the first sample over which
  ``M`` stays within ``max(5 sigma_air, 0.2 % of max |M|)`` of its first
  value (``sigma_air``: noise of a one-revolution mean from the sample-to-
  sample scatter of the first revolution; a tight band because the exit
  fades out slowly, as the last thin-chip arcs leave the workpiece), and
  whose level is below 10 % of ``max |M|``; it ends one and a half
  revolutions before ``M`` leaves that band (half a revolution is the moving
  window, one a margin); likewise at the end;
* plateau: ``P`` = 99th percentile of ``|M - baseline|``; steady where
  ``|M - baseline| >= P - max(5 sigma, 0.2 % P)``; the longest such run
  (gaps under one revolution bridged), trimmed by ``margin_revolutions``
  (default 2) on each side, and centred whole revolutions inside it.

Limitation: a noise-free simulated force with steps (a straight flute entering
the cut with its edge force), sampled just off a whole number of samples per
revolution, gives one-revolution means that drift slowly by up to
``J dt / (2 T)`` (step J, sample interval dt, revolution T) as the samples slide
past the step; the noise estimate cannot see a slow drift, and when it exceeds
0.2 % of the plateau no window is found. Measured signals are band-limited and
noisy, so this only concerns synthetic ones: give them start_s/end_s.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from forcecoef.io import Recording
from forcecoef.model import Cut, Tool
from thinwall_base.errors import InputFileError, InvalidParameterError
from thinwall_base.units import RPM_TO_RAD_PER_S

__all__ = [
    "Baseline",
    "SteadyWindow",
    "TrialAverage",
    "revolution_period_s",
    "interval_means",
    "estimate_baseline",
    "detect_steady_window",
    "given_window",
    "revolution_average",
    "average_trial",
    "NOISE_FACTOR",
    "STEADY_RELATIVE_TOLERANCE",
    "PLATEAU_SEARCH_FRACTION",
    "AIR_BAND_FRACTION",
    "AIR_LEVEL_FRACTION",
    "MIN_SAMPLES_PER_TOOTH",
    "WARN_SAMPLES_PER_TOOTH",
    "check_sampling",
    "air_window_baseline",
]

#: Tolerances in units of the noise of one-revolution means.
NOISE_FACTOR = 5.0
#: Smallest tolerance of the plateau test, relative to the plateau level.
STEADY_RELATIVE_TOLERANCE = 0.002
#: Smallest band of the air-cutting test, relative to the largest one-revolution mean.
AIR_BAND_FRACTION = 0.002
#: A flat stretch at an end is air cutting only if its level is below this
#: fraction of the largest one-revolution mean (else it is steady cutting).
AIR_LEVEL_FRACTION = 0.10
#: First, generous pass of the plateau search (relative to the plateau level).
PLATEAU_SEARCH_FRACTION = 0.05
#: Fewest samples per tooth period accepted: below two the tooth-passing frequency
#: lies above the Nyquist frequency and aliases to a slow oscillation, which a whole
#: number of revolutions no longer cancels (the averages then depend on where the
#: samples fall, not on the force).
MIN_SAMPLES_PER_TOOTH = 2.0
#: Below this many samples per tooth period a warning: the tooth-passing harmonics up
#: to the fifth alias (a cutting force has many; a slot's is a train of pulses).
WARN_SAMPLES_PER_TOOTH = 10.0
#: Grid points per revolution of the moving mean.
_GRID_PER_REV = 16
_TWO_PI = 2.0 * np.pi


def revolution_period_s(rpm: float) -> float:
    """Time of one spindle revolution. [s]"""
    rpm = float(rpm)
    if not (np.isfinite(rpm) and rpm > 0):
        raise InvalidParameterError(f"rpm must be > 0 rev/min, got {rpm!r}")
    return _TWO_PI / (rpm * RPM_TO_RAD_PER_S)


# ----------------------------------------------------------------------------- exact interval means

def _cumulative(time, values):
    steps = np.diff(time)[:, None]
    area = 0.5 * (values[1:] + values[:-1]) * steps
    return np.vstack([np.zeros((1, values.shape[1])), np.cumsum(area, axis=0)])


def _integral_at(tau, time, values, cumulative):
    """Integral of the piecewise-linear interpolant from time[0] to each tau. [N s]"""
    i = np.clip(np.searchsorted(time, tau, side="right") - 1, 0, time.size - 2)
    h = (time[i + 1] - time[i])[:, None]
    u = (tau - time[i])[:, None]
    slope = (values[i + 1] - values[i]) / h
    return cumulative[i] + values[i] * u + 0.5 * slope * u * u


def interval_means(time_s, values, starts_s, ends_s) -> np.ndarray:
    """Mean of the piecewise-linear interpolant of ``values`` over each [start, end].

    Parameters
    ----------
    time_s : ndarray, shape (n,)
        Sample times, increasing. [s]
    values : ndarray, shape (n, k)
        Sampled signals. [any]
    starts_s, ends_s : ndarray, shape (m,)
        Interval bounds inside [time_s[0], time_s[-1]]. [s]

    Returns
    -------
    ndarray, shape (m, k)
        Interval means. [same as values]
    """
    time = np.asarray(time_s, dtype=float)
    values = np.asarray(values, dtype=float).reshape(time.size, -1)
    starts = np.atleast_1d(np.asarray(starts_s, dtype=float))
    ends = np.atleast_1d(np.asarray(ends_s, dtype=float))
    cumulative = _cumulative(time, values)
    upper = _integral_at(ends, time, values, cumulative)
    lower = _integral_at(starts, time, values, cumulative)
    return (upper - lower) / (ends - starts)[:, None]


# ----------------------------------------------------------------------------- results

@dataclass(frozen=True, slots=True, kw_only=True)
class Baseline:
    """Zero offset and linear drift of the dynamometer channels, from air cutting.

    ``value(t) = level_N + slope_N_per_s * (t - reference_s)`` per channel
    (dynamometer frame); zero when no air cutting was found.

    Parameters
    ----------
    kind : str
        ``"air before and after"``, ``"air before"``, ``"air after"`` (detected),
        ``"given air window"``, ``"given offsets"`` (trial table) or ``"none"``.
    level_N : ndarray, shape (3,)
        Offset at ``reference_s``. [N]
    slope_N_per_s : ndarray, shape (3,)
        Drift rate. [N/s]
    reference_s : float
        Reference time. [s]
    segments_s : tuple of (float, float)
        Air-cutting stretches used. [s]
    """

    kind: str = "none"
    level_N: np.ndarray = field(default_factory=lambda: np.zeros(3))
    slope_N_per_s: np.ndarray = field(default_factory=lambda: np.zeros(3))
    reference_s: float = 0.0
    segments_s: tuple[tuple[float, float], ...] = ()

    def __post_init__(self):
        for name in ("level_N", "slope_N_per_s"):
            value = np.array(getattr(self, name), dtype=float).reshape(3)
            value.flags.writeable = False
            object.__setattr__(self, name, value)

    def value(self, time_s) -> np.ndarray:
        """Baseline at ``time_s`` (shape (..., 3)). [N]"""
        t = np.asarray(time_s, dtype=float)[..., None]
        return self.level_N + self.slope_N_per_s * (t - self.reference_s)


@dataclass(frozen=True, slots=True, kw_only=True)
class SteadyWindow:
    """A window of whole revolutions of steady cutting.

    Parameters
    ----------
    start_s, end_s : float
        Bounds, absolute recording time; ``end - start = revolutions * period``. [s]
    revolutions : int
        Whole spindle revolutions in the window. [-]
    period_s : float
        One revolution. [s]
    method : {"auto", "given"}
        Detected, or from the trial table's start_s/end_s.
    """

    start_s: float
    end_s: float
    revolutions: int
    period_s: float
    method: str


@dataclass(frozen=True, slots=True, kw_only=True)
class TrialAverage:
    """Whole-revolution mean force of one trial, on the tool, in the tool frame.

    Parameters
    ----------
    file : str
        The recording.
    group : str
        Fit group.
    tool : Tool
    cut : Cut
    dyno_axes : str
        Mapping used, e.g. ``"+y,+x,+z"``.
    window : SteadyWindow
    baseline : Baseline
        Offset/drift removed (dynamometer frame).
    mean_force_N : ndarray, shape (3,)
        Mean Fx, Fy, Fz on the tool over the window. [N]
    revolution_means_N : ndarray, shape (revolutions, 3)
        Mean of each revolution, on the tool. [N]
    warnings : tuple of str
        Data-quality warnings of this recording (e.g. a low sampling rate).
    """

    file: str
    group: str
    tool: Tool
    cut: Cut
    dyno_axes: str
    window: SteadyWindow
    baseline: Baseline
    mean_force_N: np.ndarray
    revolution_means_N: np.ndarray
    warnings: tuple[str, ...] = ()

    def __post_init__(self):
        for name in ("mean_force_N", "revolution_means_N"):
            value = np.array(getattr(self, name), dtype=float)
            value.flags.writeable = False
            object.__setattr__(self, name, value)

    @property
    def revolution_std_N(self) -> np.ndarray:
        """Scatter (sample standard deviation) of the per-revolution means. [N]"""
        if self.revolution_means_N.shape[0] < 2:
            return np.full(3, np.nan)
        return np.std(self.revolution_means_N, axis=0, ddof=1)


# ----------------------------------------------------------------------------- detection

def _moving_mean(recording: Recording, period: float):
    """One-revolution centred moving mean on a grid of ``_GRID_PER_REV`` points per revolution."""
    t0, t1 = recording.time_s[0], recording.time_s[-1]
    step = period / _GRID_PER_REV
    count = int(np.floor((t1 - t0 - period) / step + 1e-9)) + 1
    grid = t0 + 0.5 * period + step * np.arange(count)
    cumulative = _cumulative(recording.time_s, recording.forces_N)
    upper = _integral_at(grid + 0.5 * period, recording.time_s, recording.forces_N, cumulative)
    lower = _integral_at(grid - 0.5 * period, recording.time_s, recording.forces_N, cumulative)
    return grid, (upper - lower) / period


def _noise(moving_mean: np.ndarray) -> float:
    """Noise of one-revolution means from the MAD of their second differences. [N]

    ``moving_mean`` is the one-revolution moving mean on the grid; second
    differences are taken one revolution apart from every grid point (so a
    short recording still gives many, if correlated, values).
    """
    lag = _GRID_PER_REV
    if moving_mean.shape[0] < 2 * lag + 5:
        return 0.0
    d2 = moving_mean[2 * lag:] - 2 * moving_mean[lag:-lag] + moving_mean[:-2 * lag]
    # 90th percentile of |d2| (1.645 sigma for Gaussian noise; var(d2) = 6 var(mean)):
    # robust to the few ramp points, but it sees sparse jitter (e.g. the sampling
    # of a short single-flute cut) that a median would miss
    spread = np.quantile(np.abs(d2 - np.median(d2, axis=0)), 0.9, axis=0)
    sigma = spread / 1.645 / np.sqrt(6.0)
    return float(np.sqrt(np.sum(sigma**2)))


def _check_length(recording: Recording, rpm: float, revolutions: float, what: str) -> float:
    period = revolution_period_s(rpm)
    if recording.duration_s < revolutions * period * (1 - 1e-9):
        raise InputFileError(
            f"{recording.source}: recording lasts {recording.duration_s:.6g} s, shorter than "
            f"{what} ({revolutions:g} x {period:.6g} s revolution at {rpm:g} rpm)")
    return period


def estimate_baseline(recording: Recording, *, rpm: float) -> Baseline:
    """Zero offset and drift from air cutting at the start and/or end (module docstring).

    Parameters
    ----------
    recording : Recording
    rpm : float
        Spindle speed. [rev/min]
    """
    period = _check_length(recording, rpm, 1.0, "one spindle revolution")
    if recording.duration_s < 3 * period:
        return Baseline()
    grid, mean = _moving_mean(recording, period)
    largest = float(np.linalg.norm(mean, axis=1).max())
    per_rev = max(2, int(round(period / recording.sample_interval_s)))
    segments = []
    for order in (slice(None), slice(None, None, -1)):       # start, then end (reversed)
        g, m = grid[order], mean[order]
        # noise of a one-revolution mean, from the raw samples of the first (last)
        # revolution: in air cutting they are offset + drift + white noise
        raw = recording.forces_N[order][:per_rev]
        step = np.diff(raw, axis=0)
        sigma_raw = 1.4826 * np.median(np.abs(step - np.median(step, axis=0)), axis=0) / np.sqrt(2)
        sigma = float(np.linalg.norm(sigma_raw)) / np.sqrt(per_rev)
        band = max(NOISE_FACTOR * sigma, AIR_BAND_FRACTION * largest)
        away = np.linalg.norm(m - m[0], axis=1) > band
        if not away.any() or np.linalg.norm(m[0]) >= AIR_LEVEL_FRACTION * largest:
            segments.append(None)
            continue
        edge = g[int(np.argmax(away))]
        if order.step is None:
            lo, hi = recording.time_s[0], edge - 1.5 * period
        else:
            lo, hi = edge + 1.5 * period, recording.time_s[-1]
        segments.append((lo, hi) if hi - lo >= period else None)
    found = [s for s in segments if s is not None]
    if not found:
        return Baseline()
    levels = interval_means(recording.time_s, recording.forces_N,
                            [s[0] for s in found], [s[1] for s in found])
    centres = [0.5 * (s[0] + s[1]) for s in found]
    if len(found) == 2:
        slope = (levels[1] - levels[0]) / (centres[1] - centres[0])
        kind = "air before and after"
    else:
        slope = np.zeros(3)
        kind = "air before" if segments[0] is not None else "air after"
    return Baseline(kind=kind, level_N=levels[0], slope_N_per_s=slope, reference_s=centres[0],
                    segments_s=tuple((float(a), float(b)) for a, b in found))


def detect_steady_window(recording: Recording, *, rpm: float, baseline: Baseline | None = None,
                         margin_revolutions: float = 2.0) -> SteadyWindow:
    """Steady-cut window of whole revolutions, excluding entry and exit transients.

    Parameters
    ----------
    recording : Recording
    rpm : float
        Spindle speed. [rev/min]
    baseline : Baseline, optional
        Offset/drift to remove first (default: :func:`estimate_baseline`).
    margin_revolutions : float
        Trimmed from each side of the detected plateau. [rev]

    Raises
    ------
    InputFileError
        The recording is shorter than 2 margins plus one revolution, or no
        steady stretch of at least one whole revolution is found.
    """
    if not (np.isfinite(margin_revolutions) and margin_revolutions >= 0):
        raise InvalidParameterError(f"margin_revolutions must be >= 0, got {margin_revolutions!r}")
    needed = 2 * margin_revolutions + 1
    period = _check_length(recording, rpm, needed,
                           "what automatic steady-window detection needs")
    if baseline is None:
        baseline = estimate_baseline(recording, rpm=rpm)
    grid, mean = _moving_mean(recording, period)
    corrected = mean - baseline.value(grid)
    level = np.linalg.norm(corrected, axis=1)
    plateau = float(np.quantile(level, 0.99))
    # the noise is measured where the force is near its plateau, not on the
    # entry/exit ramps (whose curvature is no noise): first over the cut (above
    # half the plateau), then within max(5 %, 5 sigma) of the plateau
    start, stop = _longest_run(level >= 0.5 * plateau, bridge=_GRID_PER_REV)
    sigma = _noise(corrected[start:stop + 1])
    band = max(PLATEAU_SEARCH_FRACTION * plateau, NOISE_FACTOR * sigma)
    start, stop = _longest_run(level >= plateau - band, bridge=_GRID_PER_REV)
    sigma = _noise(corrected[start:stop + 1])
    tolerance = max(NOISE_FACTOR * sigma, STEADY_RELATIVE_TOLERANCE * plateau)
    start, stop = _longest_run(level >= plateau - tolerance, bridge=_GRID_PER_REV)
    # grid points are centres of one-revolution windows: the steady data span
    # [g_start - T/2, g_stop + T/2]; trim the margin from both sides
    lo = grid[start] - 0.5 * period + margin_revolutions * period
    hi = grid[stop] + 0.5 * period - margin_revolutions * period
    revolutions = int(np.floor((hi - lo) / period + 1e-9))
    if revolutions < 1:
        raise InputFileError(
            f"{recording.source}: no steady cut of one whole revolution ({period:.6g} s at "
            f"{rpm:g} rpm) found after trimming {margin_revolutions:g} revolution(s) of "
            f"transient at each end; give start_s/end_s in the trial table")
    centre = 0.5 * (lo + hi)
    half = 0.5 * revolutions * period
    return SteadyWindow(start_s=float(centre - half), end_s=float(centre + half),
                        revolutions=revolutions, period_s=period, method="auto")


def _longest_run(mask: np.ndarray, *, bridge: int) -> tuple[int, int]:
    """First and last index of the longest run of True, bridging gaps shorter than ``bridge``."""
    idx = np.flatnonzero(mask)
    if idx.size == 0:
        return 0, -1
    breaks = np.flatnonzero(np.diff(idx) > bridge)
    starts = np.concatenate(([idx[0]], idx[breaks + 1]))
    stops = np.concatenate((idx[breaks], [idx[-1]]))
    k = int(np.argmax(stops - starts))
    return int(starts[k]), int(stops[k])


def given_window(recording: Recording, *, rpm: float, start_s: float | None,
                 end_s: float | None) -> SteadyWindow:
    """Whole revolutions from ``start_s`` inside a given window (None: recording start/end).

    Raises
    ------
    InputFileError
        The window reaches outside the recording, or is shorter than one revolution.
    """
    period = _check_length(recording, rpm, 1.0, "one spindle revolution")
    t0, t1 = float(recording.time_s[0]), float(recording.time_s[-1])
    start = t0 if start_s is None else float(start_s)
    end = t1 if end_s is None else float(end_s)
    slack = 0.5 * recording.sample_interval_s
    if start < t0 - slack or end > t1 + slack:
        raise InputFileError(
            f"{recording.source}: window {start:.6g}-{end:.6g} s reaches outside the recording "
            f"({t0:.6g}-{t1:.6g} s): the recording is shorter than its window")
    start, end = max(start, t0), min(end, t1)
    revolutions = int(np.floor((end - start) / period + 1e-9))
    if revolutions < 1:
        raise InputFileError(
            f"{recording.source}: window {start:.6g}-{end:.6g} s is shorter than one spindle "
            f"revolution ({period:.6g} s at {rpm:g} rpm)")
    return SteadyWindow(start_s=start, end_s=start + revolutions * period, revolutions=revolutions,
                        period_s=period, method="given")


def revolution_average(recording: Recording, window: SteadyWindow,
                       baseline: Baseline | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Mean of each revolution in ``window`` and their mean, baseline removed.

    Returns
    -------
    mean_N : ndarray, shape (3,)
        Mean of the dynamometer channels over the window. [N]
    per_revolution_N : ndarray, shape (revolutions, 3)
        Mean of each revolution. [N]
    """
    bounds = window.start_s + window.period_s * np.arange(window.revolutions + 1)
    bounds[-1] = min(bounds[-1], recording.time_s[-1])
    per_rev = interval_means(recording.time_s, recording.forces_N, bounds[:-1], bounds[1:])
    if baseline is not None:
        # the baseline is linear in time: its mean over a revolution is its mid value
        per_rev = per_rev - baseline.value(0.5 * (bounds[:-1] + bounds[1:]))
    return per_rev.mean(axis=0), per_rev


def check_sampling(recording: Recording, *, rpm: float, flutes: int) -> tuple[str, ...]:
    """Refuse a recording sampled too slowly for whole-revolution averages; warn near it.

    Returns
    -------
    tuple of str
        A warning when the rate gives fewer than :data:`WARN_SAMPLES_PER_TOOTH`
        samples per tooth period (empty otherwise).

    Raises
    ------
    InputFileError
        Fewer than :data:`MIN_SAMPLES_PER_TOOTH` samples per tooth period.
    """
    tooth_Hz = rpm / 60.0 * flutes
    per_tooth = recording.sample_rate_Hz / tooth_Hz
    where = (f"{recording.source}: {recording.sample_rate_Hz:.6g} Hz sampling gives "
             f"{per_tooth:.3g} samples per tooth period ({flutes} flutes at {rpm:g} rpm: "
             f"{tooth_Hz:.6g} Hz tooth passing)")
    if per_tooth < MIN_SAMPLES_PER_TOOTH:
        raise InputFileError(
            f"{where}; whole-revolution averages need at least {MIN_SAMPLES_PER_TOOTH:g} "
            f"(at least {MIN_SAMPLES_PER_TOOTH * tooth_Hz:.6g} Hz): below it the tooth-passing "
            f"force aliases to a slow oscillation that whole revolutions do not cancel")
    if per_tooth < WARN_SAMPLES_PER_TOOTH:
        return (f"{where}, fewer than {WARN_SAMPLES_PER_TOOTH:g}: the tooth-passing harmonics "
                f"alias and the mean may depend on where the samples fall; record at "
                f"{WARN_SAMPLES_PER_TOOTH * tooth_Hz:.6g} Hz or more",)
    return ()


def air_window_baseline(recording: Recording, *, start_s: float, end_s: float) -> Baseline:
    """Zero offset from a given stretch of air cutting (no drift). [N]

    Raises
    ------
    InputFileError
        The stretch reaches outside the recording or holds fewer than two samples.
    """
    t0, t1 = float(recording.time_s[0]), float(recording.time_s[-1])
    slack = 0.5 * recording.sample_interval_s
    if not (t0 - slack <= start_s < end_s <= t1 + slack) or \
            end_s - start_s < recording.sample_interval_s:
        raise InputFileError(
            f"{recording.source}: air window {start_s:.6g}-{end_s:.6g} s is not a stretch of "
            f"the recording ({t0:.6g}-{t1:.6g} s) of at least two samples")
    start, end = max(start_s, t0), min(end_s, t1)
    level = interval_means(recording.time_s, recording.forces_N, [start], [end])[0]
    return Baseline(kind="given air window", level_N=level, reference_s=0.5 * (start + end),
                    segments_s=((float(start), float(end)),))


def _baseline(trial, recording: Recording) -> Baseline:
    """The trial table's offsets or air window, else the air cutting detected."""
    if trial.offset_N is not None:
        return Baseline(kind="given offsets", level_N=trial.offset_N)
    if trial.air_s is not None:
        return air_window_baseline(recording, start_s=trial.air_s[0], end_s=trial.air_s[1])
    return estimate_baseline(recording, rpm=trial.cut.rpm)


def average_trial(trial, recording: Recording) -> TrialAverage:
    """Whole-revolution mean force on the tool (tool frame) of one trial.

    Parameters
    ----------
    trial : forcecoef.trials.Trial
        Tool, cut, window (or None for automatic), axis mapping, group, and
        optionally the zero offsets or an air window of the recording.
    recording : Recording
        The trial's recording.

    Raises
    ------
    InputFileError
        Too short, sampled too slowly (:func:`check_sampling`), no steady window.
    """
    rpm = trial.cut.rpm
    _check_length(recording, rpm, 1.0, "one spindle revolution")
    warnings = check_sampling(recording, rpm=rpm, flutes=trial.tool.flutes)
    baseline = _baseline(trial, recording)
    if trial.start_s is None and trial.end_s is None:
        window = detect_steady_window(recording, rpm=rpm, baseline=baseline)
    else:
        window = given_window(recording, rpm=rpm, start_s=trial.start_s, end_s=trial.end_s)
    _, per_rev = revolution_average(recording, window, baseline)
    per_rev_tool = trial.dyno_axes.to_tool(per_rev)
    return TrialAverage(file=str(trial.file), group=trial.group, tool=trial.tool, cut=trial.cut,
                        dyno_axes=str(trial.dyno_axes), window=window, baseline=baseline,
                        mean_force_N=per_rev_tool.mean(axis=0), revolution_means_N=per_rev_tool,
                        warnings=warnings)
