"""Step-response metrics of the support loops (thesis Fig 4.7, 4.10, 4.20).

The plant seen by each controller is static: within a control period the
wall settles to a' = a0 + (Fs - Fc(a'))/k + delta_pe at once, so around an
operating point the measured signal moves with the push dz by a constant
gain (slope S = dFc/da of the force model):

* FCM, support force:     dFs/ddz  = k
* FMM, total force:        dFw/ddz  = k^2 / (k + S)
* TCM, thickness error:    dSLE/ddz = -k / (k + S)

:func:`step_response` runs the very same :func:`controllers.pid.pid_output`
as the closed-loop simulation on that gain for a unit setpoint step and
:func:`step_metrics` reads rise time (10-90 %) and 2 % settling time off the
simulated series with :func:`control.step_info` (python-control), the
definitions of §4.3.4.1. The loop output only changes at period boundaries,
so the times are multiples of the period.

With the forward (Simulink) integrator and the Tustin structure of Eq 4.1/4.2
(Kp = Ki T/2), the closed-loop pole is (2 - g)/(2 + g) with g = G Ki T: inside
the unit circle for every g > 0, oscillating (but settling) for g > 2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from controllers.pid import DiscretePID, PIDState, pid_output
from thinwall_base.errors import InvalidParameterError

__all__ = ["StepMetrics", "step_response", "step_metrics", "plant_gain", "closed_loop_poles", "max_stable_plant_gain"]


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


def step_response(pid: DiscretePID, plant: float, *, n_periods: int = 200, gain_scale: float = 1.0,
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
    state = PIDState()
    y = np.empty(n_periods)
    previous = 0.0
    for k in range(n_periods):
        if delay_periods == 0:
            u, _e, state = pid_output(pid, state, setpoint=1.0, offset=0.0, slope=plant, lower=-math.inf,
                                      upper=math.inf, gain_scale=gain_scale, algebraic=True)
        else:
            u, _e, state = pid_output(pid, state, setpoint=1.0, offset=previous, slope=0.0, lower=-math.inf,
                                      upper=math.inf, gain_scale=gain_scale, algebraic=False)
        y[k] = plant * u
        previous = y[k]
        if not math.isfinite(y[k]) or abs(y[k]) > 1e6:
            y[k:] = np.nan
            break
    return np.arange(n_periods) * pid.period_s, y


def step_metrics(pid: DiscretePID, plant: float, *, n_periods: int = 200, gain_scale: float = 1.0,
                 delay_periods: int = 0) -> StepMetrics:
    """Rise and settling times of the closed loop via :func:`control.step_info`."""
    import control

    t, y = step_response(pid, plant, n_periods=n_periods, gain_scale=gain_scale, delay_periods=delay_periods)
    g = plant * pid.gains.ki * pid.period_s * gain_scale
    stable = bool(np.all(np.abs(closed_loop_poles(pid, plant, gain_scale=gain_scale,
                                                   delay_periods=delay_periods)) < 1.0))
    settled = stable and bool(np.all(np.isfinite(y)) and abs(y[-1] - 1.0) < 1e-3)
    if not settled:
        return StepMetrics(rise_time_s=math.inf, settling_time_s=math.inf, overshoot_pct=math.inf,
                           plant_gain=plant, loop_gain=g, stable=stable)
    info = control.step_info(y, t, SettlingTimeThreshold=0.02, RiseTimeLimits=(0.1, 0.9))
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
