"""Discrete PID support controllers in the incremental form of thesis App. C.4.

Units and signs of the thesis gains
-----------------------------------
The thesis prints Eq 4.1 and 4.2 without units. They follow from the signals
each loop connects (§3.4.3, §3.4.4, Fig 3.16, 3.18):

* FMM (and FCM): error = 0 - Fw (or F_target - Fs) in N, output = push dz in
  mm, so Kp is mm/N, Ki mm/(N s), Kd mm s/N. The plant from dz to the
  measured force is dFw/ddz = k^2/(k + dFc/da) ~ k > 0: a positive gain
  gives negative feedback.
* TCM: error = 0 - SLE (the remaining-thickness error t_actual - t_target,
  Eq 3.17) in mm, output dz in mm, so Kp is mm/mm, Ki 1/s, Kd s. Pushing
  the wall toward the tool *removes* material (SLE = a0 - a', a' grows with
  dz), so the plant gain dSLE/ddz = -k/(k + dFc/da) ~ -1 is negative, and
  negative feedback needs negative gains: that is why Eq 4.2 is negative.

"Gains of the wrong sign for the plant" are gains whose product with the
plant gain is negative: the controller then pushes *more* when the error
grows, the loop is a positive-feedback loop and the push runs away (or, with
the output limits, sticks at a limit). :func:`check_gain_signs` rejects them.

Ki is per second (Simulink's PID Tuner, §4.3.2.1, parallel form). App. C.4
writes the per-sample gain Kp*T/Ti, which is Ki*T here: a per-sample
Ki = 1.97e-2 mm/N on a 2000-5000 N/mm wall would be an integral loop gain of
40-100 per step, violently unstable.

Which discretisation reproduces the thesis
------------------------------------------
In both sets Kp = Ki*T/2 to the printed digits (9.85e-5 vs 9.86e-5,
0.1915 vs 0.192): Eq 4.1/4.2 are a pure integral controller Ki/s
discretised with Tustin's rule, written in Simulink's Discrete PID
(forward-Euler integrator) parallel form, Kp + Ki*T/(z - 1). We implement
App. C.4's incremental (velocity) form with the integrator selectable::

    u[k] = u[k-1] + Kp (e[k] - e[k-1]) + Ki T e[k-1]            (forward, default)
    u[k] = u[k-1] + Kp (e[k] - e[k-1]) + Ki T e[k]              (backward, Eq 6.7 as printed)
                  + (Kd/T) (e[k] - 2 e[k-1] + e[k-2])

On the static plant (loop gain g = G Ki T) the forward form places the
closed-loop pole at (2 - g)/(2 + g): for TCM (g = 0.38) and for FMM at the
pass start (k = 2035 N/mm, g = 0.40) the step response rises in 0.06 s and
settles in 0.10 s, exactly Fig 4.7/4.10; the backward form gives 0.07 s and
0.13 s with the same gains. The forward Tustin structure is stable for
every static plant gain; see :mod:`controllers.metrics`.

Anti-windup: in the incremental form the stored previous output is the
*applied* (limited) output, so nothing integrates while the output sits at a
limit and the controller leaves the limit as soon as the error asks it to.
``anti_windup=False`` gives the positional form with an unlimited integrator
(classic wind-up), kept so the tests can show the difference.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from forcecoef.model import _finite  # one finiteness check for every input dataclass
from thinwall_base.errors import InvalidParameterError

__all__ = ["PIDGains", "DiscretePID", "PIDState", "pid_output", "check_gain_signs",
           "INTEGRATORS"]

#: Discrete integrators: "forward" (Simulink's default, reproduces Fig 4.7/4.10) and
#: "backward" (App. C.4 Eq 6.7 as printed).
INTEGRATORS = ("forward", "backward")


@dataclass(frozen=True, slots=True, kw_only=True)
class PIDGains:
    """Parallel-form PID gains u = Kp e + Ki integral(e dt) + Kd de/dt.

    Parameters
    ----------
    kp : float
        Proportional gain. [output unit / input unit]
    ki : float
        Integral gain, per second. [output unit / (input unit s)]
    kd : float
        Derivative gain. [output unit s / input unit]
    input_unit, output_unit : str
        Units of the error and of the output, for messages ("N", "mm").
    """

    kp: float
    ki: float
    kd: float = 0.0
    input_unit: str = "-"
    output_unit: str = "mm"

    def __post_init__(self):
        for name in ("kp", "ki", "kd"):
            object.__setattr__(self, name, _finite(f"PIDGains.{name}", getattr(self, name),
                                                   f"{self.output_unit}/{self.input_unit}"))
        if self.kp == 0.0 and self.ki == 0.0 and self.kd == 0.0:
            raise InvalidParameterError("PIDGains: Kp, Ki and Kd are all 0; the controller would do nothing")

    def scaled(self, factor: float) -> "PIDGains":
        """All three gains times ``factor`` (gain scheduling). [-]"""
        return replace(self, kp=self.kp * factor, ki=self.ki * factor, kd=self.kd * factor)

    def as_dict(self) -> dict:
        return {"kp": self.kp, "ki": self.ki, "kd": self.kd,
                "input_unit": self.input_unit, "output_unit": self.output_unit}


@dataclass(frozen=True, slots=True, kw_only=True)
class DiscretePID:
    """A discrete PID executed every ``period_s``.

    Parameters
    ----------
    gains : PIDGains
        Parallel-form gains (Ki per second). [-]
    period_s : float
        Control period T (thesis: 10 ms, the Beckhoff PLC loop time, §4.3.2.1). [s]
    integrator : {"forward", "backward"}
        Discrete integrator (module docstring). [-]
    anti_windup : bool
        Incremental form storing the applied output (True) or positional form
        with an unlimited integrator (False). [-]
    """

    gains: PIDGains
    period_s: float = 0.01
    integrator: str = "forward"
    anti_windup: bool = True

    def __post_init__(self):
        period = _finite("DiscretePID.period_s", self.period_s, "s")
        if period <= 0:
            raise InvalidParameterError(f"DiscretePID.period_s must be > 0 s, got {self.period_s!r}")
        if self.integrator not in INTEGRATORS:
            raise InvalidParameterError(
                f"DiscretePID.integrator must be one of {', '.join(INTEGRATORS)}, got {self.integrator!r}")


@dataclass(frozen=True, slots=True)
class PIDState:
    """Controller memory between periods.

    Attributes
    ----------
    feedback_output : float
        Feedback part of the last applied output (applied minus feedforward). [output unit]
    error_1, error_2 : float
        Errors of the last two periods, e[k-1] and e[k-2]. [input unit]
    integral : float
        Integrator of the positional form (anti_windup=False only). [output unit]
    """

    feedback_output: float = 0.0
    error_1: float = 0.0
    error_2: float = 0.0
    integral: float = 0.0


def pid_output(pid: DiscretePID, state: PIDState, *, setpoint: float, offset: float, slope: float,
               lower: float, upper: float, feedforward: float = 0.0, gain_scale: float = 1.0,
               algebraic: bool = True):
    """One controller period: the applied output and the new state.

    The measurement is affine in the output applied during the period,
    ``y = offset + slope * u`` (the plant linearised over the period, see
    :mod:`controllers.loop`). With ``algebraic=True`` the error of this period
    is the error of this period's output (the thesis's Simulink loop, where a
    static plant closes an algebraic loop through the PID's direct
    feed-through), solved exactly; with ``algebraic=False`` the measurement
    is the previous period's (``slope`` must then be 0 and ``offset`` the
    measured value): one period of delay, as a PLC reading a sensor would see.

    Parameters
    ----------
    pid : DiscretePID
        The controller. [-]
    state : PIDState
        Memory from the previous period. [-]
    setpoint : float
        Target of the measured signal r[k]. [input unit]
    offset, slope : float
        Measurement model y = offset + slope * u. [input unit], [input unit / output unit]
    lower, upper : float
        Limits on the applied output (upper = inf for none). [output unit]
    feedforward : float
        Feedforward added to the feedback output before the limits. [output unit]
    gain_scale : float
        Gain-scheduling factor multiplying Kp, Ki, Kd this period. [-]
    algebraic : bool
        Solve the algebraic loop (True) or use a delayed measurement (False). [-]

    Returns
    -------
    output : float
        Output applied during this period (within [lower, upper]). [output unit]
    error : float
        e[k] = setpoint - measurement with that output. [input unit]
    state : PIDState
        New memory. [-]
    """
    g = pid.gains
    T = pid.period_s
    kp, ki_t, kd_t = g.kp * gain_scale, g.ki * T * gain_scale, g.kd / T * gain_scale
    forward = pid.integrator == "forward"
    e1, e2 = state.error_1, state.error_2
    # u_unlimited = base + c_e * e[k]; both forms share this affine structure in e[k]
    c_e = kp + kd_t + (0.0 if forward else ki_t)
    if pid.anti_windup:
        base = feedforward + state.feedback_output - kp * e1 + kd_t * (e2 - 2.0 * e1) \
            + (ki_t * e1 if forward else 0.0)
    else:
        base = feedforward + state.integral + (ki_t * e1 if forward else 0.0) - kd_t * e1
    if algebraic:
        denominator = 1.0 + c_e * slope
        if denominator <= 0.0:
            raise InvalidParameterError(
                f"controller gains give 1 + (Kp + Kd/T{'' if forward else ' + Ki T'}) * plant gain = "
                f"{denominator:g} <= 0: the gains have the wrong sign for the plant (positive feedback)")
        unlimited = (base + c_e * (setpoint - offset)) / denominator
    else:
        unlimited = base + c_e * (setpoint - offset)
    output = min(max(unlimited, lower), upper)
    error = setpoint - (offset + slope * output) if algebraic else setpoint - offset
    if pid.anti_windup:
        new = PIDState(feedback_output=output - feedforward, error_1=error, error_2=e1)
    else:
        integral = state.integral + (ki_t * e1 if forward else ki_t * error)
        new = PIDState(error_1=error, error_2=e1, integral=integral)
    return output, error, new


def check_gain_signs(gains: PIDGains, plant_sign: float, *, controller: str, plant: str) -> None:
    """Raise if a gain has the wrong sign for the plant (positive feedback).

    Parameters
    ----------
    gains : PIDGains
        The gains. [-]
    plant_sign : float
        Sign of the static plant gain d(measurement)/d(push): +1 for FCM/FMM, -1 for TCM. [-]
    controller : str
        Controller name, for the message.
    plant : str
        One-line description of the plant's sign, for the message.
    """
    wrong = [f"{name} = {value:+g}" for name, value in (("Kp", gains.kp), ("Ki", gains.ki), ("Kd", gains.kd))
             if value * plant_sign < 0]
    if wrong:
        need = ">= 0" if plant_sign > 0 else "<= 0"
        raise InvalidParameterError(
            f"{controller}: {', '.join(wrong)} has the wrong sign for the plant: {plant}; with this sign the "
            f"controller moves the push in the direction that makes the error grow (positive feedback: the push "
            f"runs away or sticks at a limit), so {controller} gains must be {need}")
