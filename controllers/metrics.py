"""Step-response metrics of the support loops (thesis Fig 4.7, 4.10, 4.20).

The plant seen by each controller is static: within a control period the
wall settles to a' = a0 + (Fs - Fc(a'))/k + delta_pe at once, so around an
operating point the measured signal moves with the push dz by a constant
gain (slope S = dFc/da of the force model):

* FCM, support force:     dFs/ddz  = k
* FMM, total force:        dFw/ddz  = k^2 / (k + S)
* TCM, thickness error:    dSLE/ddz = -k / (k + S)

:func:`step_response` runs the very same period loop
(:func:`controllers.period_loop.run_periods`) as the closed-loop simulation on that gain for a unit setpoint step and
:func:`step_metrics` reads rise time (10-90 %) and 2 % settling time off the
simulated series with :func:`control.step_info` (python-control), the
definitions of §4.3.4.1. The loop output only changes at period boundaries,
so the times are multiples of the period. :func:`series_step_info` reads the
same metrics off any measured (t, y) series, e.g. a simulated pass.

The metrics are read with :func:`step_info`, the time-series branch of
python-control's ``control.step_info(y, T, yfinal=...)`` (version 0.10)
restated for one output: importing python-control (with scipy.signal) takes
about 1.5 s, most of a ``thinwall control`` run, for three array reductions.
``tests/controllers/test_pid.py`` checks it against ``control.step_info`` on
design and simulated-pass responses.

With the forward (Simulink) integrator and the Tustin structure of Eq 4.1/4.2
(Kp = Ki T/2), the closed-loop pole is (2 - g)/(2 + g) with g = G Ki T: inside
the unit circle for every g > 0, oscillating (but settling) for g > 2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from controllers.period_loop import run_periods
from controllers.pid import DiscretePID
from thinwall_base.errors import InvalidParameterError

__all__ = ["StepMetrics", "SeriesStepInfo", "step_response", "step_metrics", "step_info", "series_step_info",
           "plant_gain",
           "closed_loop_poles", "max_stable_plant_gain", "STEP_PERIODS"]


def plant_gain(signal: str, stiffness_N_per_mm: float, force_slope_N_per_mm: float) -> float:
    """Static gain d(signal)/d(push) of the linearised plant. [N/mm or mm/mm]

    Parameters
    ----------
    signal : {"support_force", "total_force", "thickness_error"}
        Measured signal. [-]
    stiffness_N_per_mm : float
        Local wall stiffness k. [N/mm]
    force_slope_N_per_mm : float
        dFc/d(depth) of the force model at the operating point. [N/mm]
    """
    k, s = float(stiffness_N_per_mm), float(force_slope_N_per_mm)
    if not (math.isfinite(k) and k > 0):
        raise InvalidParameterError(f"plant_gain: stiffness must be > 0 N/mm, got {stiffness_N_per_mm!r}")
    if signal == "support_force":
        return k
    if signal == "total_force":
        return k * k / (k + s)
    if signal == "thickness_error":
        return -k / (k + s)
    raise InvalidParameterError(f"plant_gain: unknown signal {signal!r}")


@dataclass(frozen=True, slots=True, kw_only=True)
class StepMetrics:
    """Step-response metrics of one closed loop.

    Parameters
    ----------
    rise_time_s : float
        10 % to 90 % of the final value (inf if the loop does not settle). [s]
    settling_time_s : float
        Time after which the error stays within 2 % of the final value. [s]
    overshoot_pct : float
        Peak above the final value. [%]
    plant_gain : float
        Static plant gain used. [N/mm or mm/mm]
    loop_gain : float
        g = plant gain x Ki x T x gain scale. [-]
    stable : bool
        Every closed-loop pole lies inside the unit circle (:func:`closed_loop_poles`);
        times are inf if the response has not settled within the simulated periods. [-]
    """

    rise_time_s: float
    settling_time_s: float
    overshoot_pct: float
    plant_gain: float
    loop_gain: float
    stable: bool

    def as_dict(self) -> dict:
        return {"rise_time_s": self.rise_time_s, "settling_time_s": self.settling_time_s,
                "overshoot_pct": self.overshoot_pct, "plant_gain": self.plant_gain,
                "loop_gain": self.loop_gain, "stable": self.stable}


#: Default length of the design step response: 2 s at the 10 ms period, far beyond the thesis's 0.1 s settling. [-]
STEP_PERIODS = 200
#: A unit step response whose measurement leaves +-1e6 has diverged (stop before it overflows). [-]
_DIVERGED = 1e6
#: A design response is settled when its last value is within this of the unit set-point. [-]
_SETTLED_TOL = 1e-3
#: Rise time from 10 % to 90 % and 2 % settling band: the definitions of thesis §4.3.4.1. [-]
RISE_TIME_LIMITS = (0.1, 0.9)
SETTLING_THRESHOLD = 0.02


def step_response(pid: DiscretePID, plant: float, *, n_periods: int = STEP_PERIODS, gain_scale: float = 1.0,
                  delay_periods: int = 0):
    """Closed-loop response to a unit setpoint step on a static plant.

    Parameters
    ----------
    pid : DiscretePID
        The controller (no output limits are applied). [-]
    plant : float
        Static plant gain G (y = G u). [signal unit / mm]
    n_periods : int
        Length of the response in periods. [-]
    gain_scale : float
        Gain-scheduling factor. [-]
    delay_periods : int
        0: the algebraic loop of the thesis's Simulink model; 1: the measurement
        is one period old. [-]

    Returns
    -------
    time_s, output : ndarray
        Period start times [s] and the measured signal per unit step [-].
    """
    if delay_periods not in (0, 1):
        raise InvalidParameterError(f"delay_periods must be 0 or 1, got {delay_periods!r}")
    ones = np.ones(n_periods)
    _push, _error, y = run_periods(pid, np.zeros(n_periods), plant * ones, setpoint=1.0, lower=-math.inf * ones,
                                   upper=math.inf * ones, feedforward=np.zeros(n_periods), gain_scale=gain_scale * ones,
                                   algebraic=delay_periods == 0, divergence_limit=_DIVERGED)
    return np.arange(n_periods) * pid.period_s, y


@dataclass(frozen=True, slots=True, kw_only=True)
class SeriesStepInfo:
    """Rise time, settling time and overshoot read off a measured (t, y) response.

    Parameters
    ----------
    rise_time_s : float
        10 % to 90 % of the step (inf if 90 % is never reached). [s]
    settling_time_s : float
        From the first sample to the time after which the response stays in the 2 % band
        (inf if it leaves the band at the last sample). [s]
    overshoot_pct : float
        Peak beyond the final value, of the step. [%]
    initial, final : float
        Value the step starts from and the value it goes to. [signal unit]
    """

    rise_time_s: float
    settling_time_s: float
    overshoot_pct: float
    initial: float
    final: float

    def as_dict(self) -> dict:
        return {"rise_time_s": self.rise_time_s, "settling_time_s": self.settling_time_s,
                "overshoot_pct": self.overshoot_pct, "initial": self.initial, "final": self.final}


def step_info(y, T, *, yfinal: float | None = None, settling_threshold: float = SETTLING_THRESHOLD,
              rise_time_limits: tuple[float, float] = RISE_TIME_LIMITS) -> dict:
    """Rise time, settling time and overshoot of a step response series, as ``control.step_info(y, T)``.

    Parameters
    ----------
    y : array_like
        Response of a step from 0. [signal unit]
    T : array_like
        Sample times. [s]
    yfinal : float or None
        Final value; None = the last sample (python-control's default for data). [signal unit]
    settling_threshold : float
        Half-width of the settling band, relative to ``yfinal``. [-]
    rise_time_limits : (float, float)
        Fractions of ``yfinal`` between which the rise time runs. [-]

    Returns
    -------
    dict
        ``RiseTime`` [s] (from the first sample at the lower fraction to the first at the upper; the
        series must reach it), ``SettlingTime`` [s] (the first sample after the last one outside the
        band; NaN if the last is outside) and ``Overshoot`` [%], with python-control's key names.
    """
    yout = np.asarray(y, dtype=float)
    T = np.asarray(T, dtype=float)
    inf_value = float(yout[-1]) if not yfinal else float(yfinal)
    sign = np.sign(inf_value)
    lower = np.nonzero(sign * (yout - rise_time_limits[0] * inf_value) >= 0)[0][0]
    upper = np.nonzero(sign * (yout - rise_time_limits[1] * inf_value) >= 0)[0][0]
    outside = np.nonzero(np.abs(yout / inf_value - 1) >= settling_threshold)[0]
    settled = 0 if outside.size == 0 else outside[-1] + 1
    dy_os = np.abs((sign * yout).max()) - np.abs(inf_value)
    return {"RiseTime": T[upper] - T[lower], "SettlingTime": T[settled] if settled < len(T) else np.nan,
            "Overshoot": np.abs(100. * dy_os / inf_value) if dy_os > 0 else 0}


def series_step_info(time_s, output, *, initial: float = 0.0, final: float | None = None) -> SeriesStepInfo:
    """Step metrics of a measured response (:func:`step_info`, as python-control's ``step_info``).

    Like ``control.step_info(y, T=t)``, but for a step that starts at ``initial``
    rather than 0: the response is normalised, (y - initial)/(final - initial),
    so that it goes from 0 to 1, and read off with the thesis's definitions
    (10-90 % rise, 2 % settling band).

    Parameters
    ----------
    time_s : array_like
        Sample times, increasing; the step is applied at ``time_s[0]``. [s]
    output : array_like
        The response. [signal unit]
    initial : float
        Value before the step. [signal unit]
    final : float or None
        Value the step asks for (the set-point); None = the last sample. [signal unit]

    Raises
    ------
    InvalidParameterError
        Series of unequal length, fewer than two samples, non-finite values or a zero step.
    """
    t = np.asarray(time_s, dtype=float).reshape(-1)
    y = np.asarray(output, dtype=float).reshape(-1)
    if t.size != y.size or t.size < 2:
        raise InvalidParameterError(f"step info: time and output need the same length >= 2, got {t.size}, {y.size}")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(y))):
        raise InvalidParameterError("step info: time and output must be finite")
    final = float(y[-1]) if final is None else float(final)
    step = final - float(initial)
    if step == 0.0:
        raise InvalidParameterError("step info: the step from initial to final value is zero")
    response = (y - float(initial)) / step
    t0 = t - t[0]
    if np.max(response) < RISE_TIME_LIMITS[1]:       # step_info indexes the first crossing: none here
        return SeriesStepInfo(rise_time_s=math.inf, settling_time_s=math.inf, overshoot_pct=0.0,
                              initial=float(initial), final=final)
    info = step_info(response, t0, yfinal=1.0)
    settling = float(info["SettlingTime"])
    return SeriesStepInfo(rise_time_s=float(info["RiseTime"]),
                          settling_time_s=settling if math.isfinite(settling) else math.inf,
                          overshoot_pct=float(info["Overshoot"]), initial=float(initial), final=final)


def step_metrics(pid: DiscretePID, plant: float, *, n_periods: int = STEP_PERIODS, gain_scale: float = 1.0,
                 delay_periods: int = 0) -> StepMetrics:
    """Rise and settling times of the linearised design loop (:func:`step_info`)."""
    t, y = step_response(pid, plant, n_periods=n_periods, gain_scale=gain_scale, delay_periods=delay_periods)
    g = plant * pid.gains.ki * pid.period_s * gain_scale
    stable = bool(np.all(np.abs(closed_loop_poles(pid, plant, gain_scale=gain_scale,
                                                   delay_periods=delay_periods)) < 1.0))
    settled = stable and bool(np.all(np.isfinite(y)) and abs(y[-1] - 1.0) < _SETTLED_TOL)
    if not settled:
        return StepMetrics(rise_time_s=math.inf, settling_time_s=math.inf, overshoot_pct=math.inf,
                           plant_gain=plant, loop_gain=g, stable=stable)
    info = step_info(y, t)
    return StepMetrics(rise_time_s=float(info["RiseTime"]), settling_time_s=float(info["SettlingTime"]),
                       overshoot_pct=float(info["Overshoot"]), plant_gain=plant, loop_gain=g, stable=True)


def closed_loop_poles(pid: DiscretePID, plant: float, *, gain_scale: float = 1.0, delay_periods: int = 0):
    """Poles of the discrete loop PID + static plant (+ optional one-period delay). [-]

    With w = 1/z the incremental PID is (1 - w) u = [Kp (1 - w) + Ki T (w | 1) + Kd/T (1 - w)^2] e
    (forward | backward integrator) and e = r - G w^d u, so the poles are the
    roots of z^n P(1/z) with P(w) = (1 - w) + G w^d [...], n = 2 + d.
    """
    P = np.polynomial.Polynomial
    w = P([0.0, 1.0])
    g = pid.gains
    T = pid.period_s
    kp, ki_t, kd_t = g.kp * gain_scale, g.ki * T * gain_scale, g.kd / T * gain_scale
    integral = ki_t * w if pid.integrator == "forward" else P([ki_t])
    poly = (1 - w) + plant * w ** delay_periods * (kp * (1 - w) + integral + kd_t * (1 - w) ** 2)
    coef = np.zeros(3 + delay_periods)
    coef[:poly.coef.size] = poly.coef
    coef = np.trim_zeros(coef, "b")      # ascending in w = descending in z
    return np.roots(coef) if coef.size > 1 else np.array([])


def max_stable_plant_gain(pid: DiscretePID, *, delay_periods: int = 1, limit: float = 1e9) -> float:
    """Largest |static plant gain| (sign of the controller's gains) for which every pole lies inside the unit circle.

    ``limit`` if stable up to it (the forward Tustin structure without delay is
    stable for any gain). [signal unit / mm]
    """
    sign = 1.0 if (pid.gains.ki if pid.gains.ki != 0 else pid.gains.kp) > 0 else -1.0

    def stable(gain):
        poles = closed_loop_poles(pid, sign * gain, delay_periods=delay_periods)
        return bool(np.all(np.abs(poles) < 1.0))

    lo = 1e-9
    if not stable(lo):
        return 0.0
    if stable(limit):
        return limit
    hi = limit
    while hi / lo > 1.0001:
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if stable(mid) else (lo, mid)
    return lo
