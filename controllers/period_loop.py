"""The controller run period by period on affine measurements (one loop for the pass and the step tests).

Within a control period the measured signal is affine in the push applied
during it, ``y_k = A_k + B_k u_k`` (the plant linearised over the period, see
:mod:`controllers.loop`). :func:`run_periods` runs the PID of
:func:`controllers.pid.pid_output` on that sequence: the closed-loop pass
calls it once per waveform-relaxation sweep, the step-response metrics of
:mod:`controllers.metrics` call it on a constant plant (A = 0, B = G).
"""

from __future__ import annotations

import math

import numpy as np

from controllers.pid import DiscretePID, PIDState, pid_output

__all__ = ["run_periods"]


def run_periods(pid: DiscretePID, offset, slope, *, setpoint: float, lower, upper, feedforward, gain_scale,
                algebraic: bool, divergence_limit: float | None = None):
    """Run the controller over the periods of affine measurements y_k = A_k + B_k u_k.

    Parameters
    ----------
    pid : DiscretePID
        The controller. [-]
    offset, slope : ndarray, shape (n,)
        A_k [signal unit] and B_k [signal unit / mm] of each period.
    setpoint : float
        Target of the measured signal. [signal unit]
    lower, upper, feedforward, gain_scale : ndarray, shape (n,)
        Push limits [mm], feedforward [mm] and gain-scheduling factor [-] per period.
    algebraic : bool
        True: the period's error is that of its own output (the Simulink
        algebraic loop, solved exactly); False: the controller sees the
        previous period's measurement (period 0 sees the plant before any push, A_0). [-]
    divergence_limit : float or None
        Stop once |y_k| exceeds it (or is not finite) and fill the rest with NaN
        (an unstable loop would otherwise overflow). None = never stop. [signal unit]

    Returns
    -------
    push, error, measured : ndarray, shape (n,)
        Applied push u_k [mm], controller error e_k and measurement y_k = A_k + B_k u_k [signal unit].
    """
    n = len(offset)
    push, errors, measured = np.empty(n), np.empty(n), np.empty(n)
    state = PIDState()
    previous = float(offset[0])
    # Python floats: the loop is sequential and scalar; list indexing is cheaper than numpy scalars
    A_, B_ = np.asarray(offset, float).tolist(), np.asarray(slope, float).tolist()
    lo_, hi_ = np.asarray(lower, float).tolist(), np.asarray(upper, float).tolist()
    ff_, gs_ = np.asarray(feedforward, float).tolist(), np.asarray(gain_scale, float).tolist()
    for i in range(n):
        if algebraic:
            u, e, state = pid_output(pid, state, setpoint=setpoint, offset=A_[i], slope=B_[i], lower=lo_[i],
                                     upper=hi_[i], feedforward=ff_[i], gain_scale=gs_[i], algebraic=True)
        else:
            u, e, state = pid_output(pid, state, setpoint=setpoint, offset=previous, slope=0.0, lower=lo_[i],
                                     upper=hi_[i], feedforward=ff_[i], gain_scale=gs_[i], algebraic=False)
        y = A_[i] + B_[i] * u
        previous = y
        push[i], errors[i], measured[i] = u, e, y
        if divergence_limit is not None and not (math.isfinite(y) and abs(y) <= divergence_limit):
            push[i:], errors[i:], measured[i:] = np.nan, np.nan, np.nan
            break
    return push, errors, measured
