"""PI tuning for a settling-time target on the static support plant (thesis §4.3.2.1).

The thesis tuned both loops with Simulink's PID Tuner for a 100 ms settling
time. A PI controller has two gains and the spec one number, so a design
rule must fix the other. Eq 4.1 and 4.2 both satisfy Kp = Ki T/2 (the
Tustin-discretised pure integrator, :mod:`controllers.pid`), so the tuner
keeps the ratio ``kp_ratio = Kp/(Ki T)`` fixed (default 0.5, the thesis's)
and searches the integral gain. On a static plant the closed loop is then
first order; its settling time falls as |Ki| grows (up to the dead-beat gain
G Ki T = 2 for the default ratio), and because the output only changes every
period the settling time is a whole number of periods. Every |Ki| in a band
settles in exactly the target; :func:`tune_pi` returns the smallest (the
most conservative gain that meets the spec) and the band, and the thesis's
gains can be checked against it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from controllers.metrics import StepMetrics, step_metrics
from controllers.pid import DiscretePID, PIDGains
from thinwall_base.errors import FitError, InvalidParameterError

__all__ = ["TuningResult", "tune_pi"]


@dataclass(frozen=True, slots=True, kw_only=True)
class TuningResult:
    """A PI design for a settling-time target.

    Parameters
    ----------
    gains : PIDGains
        The tuned gains (smallest |Ki| meeting the target). [-]
    metrics : StepMetrics
        Their step-response metrics. [-]
    ki_band : tuple of float
        (smallest, largest) Ki whose settling time equals the target (same sign as the plant). [per s]
    plant_gain : float
        Static plant gain tuned on. [signal unit / mm]
    settling_target_s, period_s : float
        The spec. [s]
    kp_ratio : float
        Kp / (Ki T) held fixed. [-]
    integrator : str
        Discrete integrator. [-]
    """

    gains: PIDGains
    metrics: StepMetrics
    ki_band: tuple
    plant_gain: float
    settling_target_s: float
    period_s: float
    kp_ratio: float
    integrator: str

    def contains(self, gains: PIDGains, *, rel_tol: float = 1e-9) -> bool:
        """True if ``gains`` has this design's Kp/Ki ratio and a Ki inside the band."""
        lo, hi = sorted(abs(v) for v in self.ki_band)
        ratio_ok = math.isclose(gains.kp, self.kp_ratio * gains.ki * self.period_s, rel_tol=0.02)
        return ratio_ok and lo * (1 - rel_tol) <= abs(gains.ki) <= hi * (1 + rel_tol)


def tune_pi(plant_gain: float, *, settling_time_s: float = 0.1, period_s: float = 0.01, kp_ratio: float = 0.5,
            integrator: str = "forward", delay_periods: int = 0, input_unit: str = "-",
            output_unit: str = "mm") -> TuningResult:
    """Tune Ki (with Kp = kp_ratio Ki T) for a 2 % settling time on a static plant.

    Parameters
    ----------
    plant_gain : float
        d(measured signal)/d(push) at the tuning point (:func:`controllers.metrics.plant_gain`);
        its sign sets the sign of the gains. [signal unit / mm]
    settling_time_s : float
        Target 2 % settling time (thesis 0.1 s). [s]
    period_s : float
        Control period. [s]
    kp_ratio : float
        Kp / (Ki T), >= 0 (0.5 in Eq 4.1/4.2). [-]
    integrator : {"forward", "backward"}
        Discrete integrator. [-]
    delay_periods : int
        Measurement delay, 0 or 1. [-]
    input_unit, output_unit : str
        Units for the returned gains. [-]

    Raises
    ------
    FitError
        No gain in the searched range reaches the target (e.g. a target shorter than one period).
    """
    if not (math.isfinite(plant_gain) and plant_gain != 0):
        raise InvalidParameterError(f"tune_pi: plant gain must be finite and non-zero, got {plant_gain!r}")
    if not (math.isfinite(settling_time_s) and settling_time_s > 0):
        raise InvalidParameterError(f"tune_pi: settling_time_s must be > 0 s, got {settling_time_s!r}")
    if not (math.isfinite(kp_ratio) and kp_ratio >= 0):
        raise InvalidParameterError(f"tune_pi: kp_ratio must be >= 0, got {kp_ratio!r}")
    sign = 1.0 if plant_gain > 0 else -1.0
    tol = 1e-9

    def design(loop_gain):   # loop gain g = G Ki T > 0
        ki = sign * loop_gain / (abs(plant_gain) * period_s)
        gains = PIDGains(kp=kp_ratio * ki * period_s, ki=ki, input_unit=input_unit, output_unit=output_unit)
        pid = DiscretePID(gains=gains, period_s=period_s, integrator=integrator)
        return gains, step_metrics(pid, plant_gain, n_periods=max(200, int(20 * settling_time_s / period_s)),
                                   delay_periods=delay_periods)

    def meets(loop_gain):
        return design(loop_gain)[1].settling_time_s <= settling_time_s + tol

    # settling time falls with the loop gain below the fastest design; scan for a first success
    grid = [10 ** (e / 20.0) for e in range(-80, 21)]       # g from 1e-4 to 10
    first = next((g for g in grid if meets(g)), None)
    if first is None:
        raise FitError(f"tune_pi: no PI gain settles within {settling_time_s:g} s on this plant "
                       f"(period {period_s:g} s, integrator {integrator})")
    previous = grid[grid.index(first) - 1] if grid.index(first) > 0 else first / 10.0
    lo, hi = previous, first                                 # fails at lo, meets at hi
    for _ in range(30):
        mid = math.sqrt(lo * hi)
        lo, hi = (lo, mid) if meets(mid) else (mid, hi)
    tuned_g = hi
    tuned_gains, tuned_metrics = design(tuned_g)
    # largest gain with the same (quantised) settling time
    target_settle = tuned_metrics.settling_time_s
    hi2 = tuned_g
    while design(hi2 * 1.25)[1].settling_time_s >= target_settle - tol and hi2 < 1e3:
        hi2 *= 1.25
    top = hi2 * 1.25
    for _ in range(30):
        mid = math.sqrt(hi2 * top)
        if design(mid)[1].settling_time_s >= target_settle - tol:
            hi2 = mid
        else:
            top = mid
    to_ki = sign / (abs(plant_gain) * period_s)
    return TuningResult(gains=tuned_gains, metrics=tuned_metrics, ki_band=(tuned_g * to_ki, hi2 * to_ki),
                        plant_gain=plant_gain, settling_target_s=settling_time_s, period_s=period_s,
                        kp_ratio=kp_ratio, integrator=integrator)
