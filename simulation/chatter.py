"""Chatter from the once-per-tooth sampled motion: non-synchronous energy, growth, frequency.

A stable cut settles on the forced, tooth-periodic vibration, so the wall's
displacement sampled once per tooth period is (nearly) constant: it drifts only
as slowly as the wall changes along the pass. Chatter is vibration at a
frequency that is not a tooth-passing harmonic, so the once-per-tooth samples
scatter (Schmitz & Smith, *Machining Dynamics*, ch. 4; Honeycutt & Schmitz's
periodic-sampling metric). The scatter is measured by the second difference of
the samples, which cancels a linear drift along the pass:

* ``non_synchronous_ratio``: RMS of the second differences over the last window,
  over the peak-to-peak vibration of that window (0 for a settled stable cut);
* ``growth_per_tooth``: the slope of log(RMS of the second differences) per tooth
  period, fitted over the windows of the second half of the run (< 0: the start-up
  transient decays; > 0: it grows, chatter);
* chatter = the ratio exceeds :data:`RATIO_THRESHOLD` (far above rounding, far below any
  visible mark) and the scatter does not decay (growth >= -:data:`GROWTH_TOLERANCE`), or it
  exceeds :data:`SATURATED_RATIO` (a limit cycle: grown until flutes left the cut).
  A period-doubling (flip) instability of a low-immersion down-milling cut can saturate at a
  small amplitude (the chip is thin at the exit, so the flutes leave the cut there at once),
  which is why the threshold is low and the trend decides.

The chatter frequency is the largest peak of the displacement's spectrum over the
last half of the run away from the tooth-passing harmonics (their +-2 bins, and at least
+-:data:`HARMONIC_BAND` of the tooth frequency, removed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["ChatterVerdict", "detect_chatter", "RATIO_THRESHOLD", "SATURATED_RATIO", "GROWTH_TOLERANCE",
           "displacement_spectrum", "HARMONIC_BAND"]

#: Non-synchronous scatter, relative to the vibration, below which a cut counts as settled. [-]
RATIO_THRESHOLD = 1e-5
#: Scatter that is chatter whatever its trend (a saturated limit cycle). [-]
SATURATED_RATIO = 0.05
#: A visible scatter that decays by less than this per tooth counts as sustained: a saturated limit
#: cycle's fitted trend scatters by a few 1e-4 around 0, while a cut 5 % inside the lobes decays by
#: 1e-2 or more per tooth (``tests/simulation/test_stability.py``). [1/tooth]
GROWTH_TOLERANCE = 2e-3
#: Half-width, as a fraction of the tooth frequency, of the band around each tooth harmonic that the
#: chatter frequency is not taken from (the forced vibration leaks there on a long, changing pass). [-]
HARMONIC_BAND = 0.03


@dataclass(frozen=True, slots=True)
class ChatterVerdict:
    """Chatter detection of one run (module docstring)."""

    chatter: bool
    non_synchronous_ratio: float
    growth_per_tooth: float
    frequency_Hz: float | None
    once_per_tooth_mm: np.ndarray

    def as_dict(self) -> dict:
        return {"chatter": self.chatter, "non_synchronous_ratio": self.non_synchronous_ratio,
                "growth_per_tooth": self.growth_per_tooth, "chatter_frequency_Hz": self.frequency_Hz}


def displacement_spectrum(signal, dt_s: float) -> tuple[np.ndarray, np.ndarray]:
    """One-sided amplitude spectrum of the last half of ``signal`` (Hann window, mean removed). [Hz], [mm]"""
    x = np.asarray(signal, dtype=float)
    x = x[x.size // 2:]
    x = x - np.mean(x)
    win = np.hanning(x.size)
    amp = 2.0 * np.abs(np.fft.rfft(x * win)) / max(np.sum(win), 1e-300)
    return np.fft.rfftfreq(x.size, dt_s), amp


def _chatter_frequency(signal, dt_s: float, tooth_period_s: float) -> float | None:
    f, amp = displacement_spectrum(signal, dt_s)
    if f.size < 8:
        return None
    df = f[1] - f[0]
    tooth = 1.0 / tooth_period_s
    # the forced harmonics leak beyond their bins on a pass along which the wall changes (their amplitude
    # drifts), so a band of HARMONIC_BAND of the tooth frequency around each is left out too
    harmonic = np.abs(f - tooth * np.round(f / tooth)) <= max(2.5 * df, HARMONIC_BAND * tooth)
    amp = np.where(harmonic, 0.0, amp)
    i = int(np.argmax(amp))
    return float(f[i]) if amp[i] > 0 else None


def detect_chatter(displacement_mm, dt_s: float, steps_per_tooth: int, tooth_period_s: float, *,
                   window_teeth: int | None = None) -> ChatterVerdict:
    """Verdict from the displacement history at the reference disc (module docstring)."""
    w = np.asarray(displacement_mm, dtype=float)
    samples = w[::steps_per_tooth]
    m = samples.size
    if m < 8 or not np.all(np.isfinite(w)):
        return ChatterVerdict(False, float("nan"), float("nan"), None, samples)
    d2 = np.diff(samples, 2)
    width = window_teeth or max(4, d2.size // 10)
    n_win = d2.size // width
    rms = np.sqrt(np.mean(d2[: n_win * width].reshape(n_win, width) ** 2, axis=1)) if n_win else np.array([0.0])
    last = w[-width * steps_per_tooth:]
    scale = max(float(np.ptp(last)), float(np.max(np.abs(last))), np.finfo(float).tiny)
    ratio = float(rms[-1] / scale)
    half = rms[n_win // 2:]
    growth = float("nan")
    if half.size >= 2:
        logs = np.log(np.maximum(half, np.finfo(float).tiny))
        centres = (np.arange(n_win // 2, n_win) + 0.5) * width
        growth = float(np.polyfit(centres, logs, 1)[0])
    grows = not (growth < -GROWTH_TOLERANCE) if math.isfinite(growth) else False
    chatter = bool((ratio > RATIO_THRESHOLD and grows) or ratio > SATURATED_RATIO)
    freq = _chatter_frequency(w, dt_s, tooth_period_s) if chatter else None
    return ChatterVerdict(chatter, ratio, growth, freq, samples)
