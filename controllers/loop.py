"""The closed loop along a tool path: support controller + deflecting wall + force model.

Plant (thesis §3.3, §3.4, Fig 3.16/3.18, DESIGN.md "Controllers")::

    d'  = d0 + (Fs - Fc(d'))/k(x) + delta_pe(s)     effective depth (axial face, radial peripheral)
    Fc  = Fz(d') face / Fy(d') peripheral            force model, on the tool
    Fs  = k(x) dz                                    support force from the robot push dz
    SLE = d0 - d' = (Fc - Fs)/k - delta_pe            > 0 undercut; delta_pe < 0 is an undercut

The tool moves along the path at the feed speed c N n / 60 while the spindle
turns; samples are taken every ``angle_step_deg`` of rotation
(:mod:`controllers.sampling`). The push dz
is held over each control period (zero-order hold) and d' is solved
self-consistently at every sample of the period by
:func:`sle_models.coupling.solve_deflected_depth`, vectorised over the samples.

The controller is sequential (period k needs period k-1), the plant is not
(given the push, every sample is independent), so the pass is solved by a
waveform relaxation:

1. linearise the force around the current depths, Fc ~ F + S (d - g),
   which makes every sample's measured signal affine in the period's push;
2. run the controller period by period on those affine measurements (a few
   scalar operations per period; the algebraic loop of the thesis's Simulink
   model - the measurement depends on the output it produces - is solved
   exactly);
3. solve the exact plant for the whole pass at once with the new pushes;
4. repeat from the new depths until pushes and depths stop changing.

At convergence the linearisation is exact at the solution, so the result is
the sequential closed loop's. S/k ~ 0.01 here, so two or three sweeps do.

The measurement of a period is the mean of the signal over the period's
samples (a sensor averaged over the PLC cycle); ``measurement="instant"``
takes the sample at the start of the period (Simulink's sampled input),
which aliases the tooth-passing ripple.

Which samples make the surface. In face milling the floor is cut all the
time by the end edges: every sample generates surface, and the SLE of the
pass is the mean over all samples. In peripheral milling the force comes in
one pulse per tooth and the wall is cut where the flute is deepest in it;
the thesis's unsupported numbers (Fig 4.3: 0.098 mm at X -125, 0.231 mm at
X 0 with a peak force of 447 N) are the SLE at the *peak* force of each
tooth period, so a peripheral pass's SLE is read at the peak-force sample of
every tooth period (``PassResult.generating``). The thickness a TCM laser
measures is that generated surface; a force sensor (FCM, FMM) averages
every sample.

Modules: :mod:`controllers.config` (what runs), :mod:`controllers.sampling`
(samples and per-period reductions), :mod:`controllers.forces` (the
deflecting force by table or directly), :mod:`controllers.period_loop` (the
controller period by period), :mod:`controllers.contact` (contact
monitoring), :mod:`controllers.result` (the record); this module solves the pass.
"""

from __future__ import annotations

import numpy as np

from controllers.config import (POSITION_ERROR_ESTIMATES, ControllerConfig, SimulationSettings,
                                thesis_tuning_stiffness)
from controllers.contact import monitor_contact
from controllers.forces import FORCE_EVALUATIONS, DeflectingForce, force_operating_point
from controllers.forcetable import ForceTable
from controllers.metrics import SeriesStepInfo, plant_gain, series_step_info, step_metrics
from controllers.period_loop import run_periods
from controllers.pid import DiscretePID, PIDGains, check_gain_signs
from controllers.position_error import PositionErrorProfile
from controllers.process import Process
from controllers.registry import SIGNALS, controller_spec, default_gains
from controllers.result import PassResult
from controllers.sampling import MEASUREMENTS, PassSamples, generating_samples, period_reduce, sample_pass
from sle_models.coupling import ChangedOnly, solve_deflected_depth
from thinwall_base.errors import InvalidParameterError, OutOfDomainError

__all__ = ["ControllerConfig", "SimulationSettings", "PassResult", "simulate_pass", "pass_step_info",
           "thesis_tuning_stiffness", "force_operating_point", "pass_forces", "design_force_slope",
           "POSITION_ERROR_ESTIMATES", "MEASUREMENTS", "FORCE_EVALUATIONS"]

#: The first force table spans the nominal depth -/+ a quarter of it beyond the position error's
#: extremes: the deflections of these walls stay well inside (it is widened if not). [-]
_INITIAL_RANGE_FRACTION = 0.25
#: A solve that leaves the force table widens it and solves again, at most this often
#: (each widening adds 20 % + 0.1 mm, so a handful covers any physical deflection). [-]
_MAX_TABLE_WIDENINGS = 8


# --- the pass ---------------------------------------------------------------------------------

def _resolve_gains(spec, config: ControllerConfig) -> PIDGains | None:
    if not spec.has_feedback:
        if config.gains is not None:
            raise InvalidParameterError(f"controller {spec.name!r} has no feedback loop; it takes no gains")
        return None
    gains = config.gains if config.gains is not None else default_gains(spec.name)
    check_gain_signs(gains, spec.plant_sign, controller=spec.name, plant=SIGNALS[spec.signal][2])
    return gains


def _fcm_target(config: ControllerConfig) -> float:
    if config.target_force_N is not None:
        return config.target_force_N
    import calibration_data

    params, _ = calibration_data.load_parameters("controller_gains")
    return float(params["fcm_peripheral"]["trial_target_force_N"])


def _estimate(samples: PassSamples, config: ControllerConfig) -> np.ndarray:
    kind = config.position_error_estimate
    if kind == "exact":
        return samples.delta
    if kind == "mean":
        return np.full(samples.delta.shape, float(np.mean(samples.delta)))
    return np.zeros(samples.delta.shape)


def _plan(samples: PassSamples, predicted_force_N: float, estimate: np.ndarray, lower: np.ndarray,
          upper: np.ndarray) -> np.ndarray:
    """Planner: per period, the push that nulls the period-mean SLE, within the limits. [mm]

    SLE = Fc/k - dz - delta_pe (first order); at SLE = 0 the depth is the
    nominal one, so Fc is the force model's force at the nominal depth: its
    mean (face milling) or its peak, which generates the surface (peripheral).
    """
    wanted = period_reduce(predicted_force_N / samples.k - estimate, samples, "mean")
    return np.minimum(np.maximum(wanted, lower), upper)


def _push_limits(samples: PassSamples, controller: ControllerConfig):
    """Lower and upper push per period [mm]; safe mode caps Fs = k dz at the limit at every sample."""
    k_max = np.maximum.reduceat(samples.k, samples.starts)
    upper = np.full(samples.n_periods, controller.max_push_mm)
    if controller.force_limit_N is not None:
        cap = controller.force_limit_N / k_max
        cap = np.where(k_max * cap > controller.force_limit_N, np.nextafter(cap, 0.0), cap)  # exactly
        upper = np.minimum(upper, cap)
    lower = np.minimum(np.full(samples.n_periods, controller.min_push_mm), upper)
    return lower, upper


class _Plant:
    """The exact plant of a pass: the deflected depth of every sample for pushes held per period."""

    def __init__(self, samples: PassSamples, forces: DeflectingForce, d0: float):
        self.samples, self.forces, self.d0 = samples, forces, d0

    def _solve(self, push_per_period):
        s = self.samples
        fs = s.k * push_per_period[s.period]
        for _ in range(_MAX_TABLE_WIDENINGS):
            # only the samples whose depth changed are looked up again (same values, a quarter faster)
            force = ChangedOnly(self.forces.force, s.phi)
            sol = solve_deflected_depth(force, self.d0, fs, s.k, s.delta)
            if self.forces.covers(sol.depth_mm):
                return sol
            self.forces.extend(sol.depth_mm)
        return sol

    def solve(self, push_per_period):
        try:
            return self._solve(push_per_period)
        except OutOfDomainError:   # the solve's bracket left the table: widen to the deepest possible
            self.forces.extend(np.array([self.d0 + float(np.max(push_per_period))
                                         + max(float(self.samples.delta.max()), 0.0)]))
            return self._solve(push_per_period)


#: Per measured signal (controllers.registry.SIGNALS), y = alpha + beta dz per sample from the
#: linearised plant d = p + q dz (see _affine_measurement): arguments k, f, s, guess, p, q, d0.
_MEASURED = {
    "support_force": lambda k, f, s, guess, p, q, d0: (np.zeros_like(k), k),              # Fs = k dz
    "total_force": lambda k, f, s, guess, p, q, d0: (-(f + s * (p - guess)), k - s * q),  # Fs - Fc(d)
    "thickness_error": lambda k, f, s, guess, p, q, d0: (d0 - p, -q),                     # SLE = d0 - d
}
#: Signals measured on the generated surface only (a thickness sensor); the others on every sample.
_SURFACE_SIGNALS = ("thickness_error",)


def _affine_measurement(signal: str, samples: PassSamples, d0: float, f, s, guess):
    """Per sample, y = alpha + beta dz of the measured signal, linearised around the depths ``guess``.

    With Fc ~ f + s (d - guess) the plant d = d0 + (k dz - Fc)/k + delta gives
    d = p + q dz, q = 1/(1 + s/k), p = q (d0 + delta - (f - s guess)/k).
    """
    k = samples.k
    q = 1.0 / (1.0 + s / k)
    p = q * (d0 + samples.delta - (f - s * guess) / k)
    return _MEASURED[signal](k, f, s, guess, p, q, d0)


def _relax(spec, pid, process, samples, plant: _Plant, settings: SimulationSettings, *, lower, upper, feedforward,
           gain_scale, setpoint):
    """Waveform relaxation (module docstring): controller on the linearised measurements, exact plant, repeat.

    Returns
    -------
    push, errors, measured : ndarray
        Per period: push [mm], controller error and measured signal [signal unit].
    unpushed : float
        The measured signal of the first period without push (A_0 of y = A + B dz). [signal unit]
    sol : DeflectedDepth
        The plant solved with ``push``.
    iterations : int
        Plant solves. [-]
    converged : bool
        Pushes and depths changed by at most the tolerance in the last sweep. [-]
    """
    push = np.zeros(samples.n_periods)
    sol = plant.solve(push)
    errors = measured = offset = np.zeros(samples.n_periods)
    iterations, converged = 1, False
    for _ in range(settings.max_iterations):
        guess = sol.depth_mm
        f, s = plant.forces.force_and_slope(samples.phi, guess)
        alpha, beta = _affine_measurement(spec.signal, samples, plant.d0, f, s, guess)
        # a thickness sensor sees the generated surface, a force sensor every sample
        weights = generating_samples(process, samples, f) if spec.signal in _SURFACE_SIGNALS else None
        offset = period_reduce(alpha, samples, settings.measurement, weights)
        new_push, errors, measured = run_periods(
            pid, offset, period_reduce(beta, samples, settings.measurement, weights), setpoint=setpoint,
            lower=lower, upper=upper, feedforward=feedforward, gain_scale=gain_scale,
            algebraic=settings.feedback_delay_periods == 0)
        sol = plant.solve(new_push)
        iterations += 1
        change = max(float(np.max(np.abs(new_push - push))), float(np.max(np.abs(sol.depth_mm - guess))))
        push = new_push
        if change <= settings.tolerance_mm:
            converged = True
            break
    return push, errors, measured, float(offset[0]), sol, iterations, converged


def pass_step_info(period_time_s, measured, *, unpushed: float, setpoint: float,
                   samples_per_period=None) -> SeriesStepInfo | None:
    """Rise and settling time of a simulated pass, read off the controller's measured signal.

    The controller is switched on at the start of the pass with no push: the
    measured signal starts from its value without push (``unpushed``: the
    support force 0 N for FCM, the total force or the SLE of the unsupported
    wall at the first period for FMM and TCM) and is asked to reach the
    set-point. The per-period measurement is that step response
    (:func:`controllers.metrics.series_step_info`: 10-90 % rise, 2 % band of
    the step, from the start of the first period). A last period cut short by
    the end of the path (fewer samples than every other, ``samples_per_period``)
    is left out: its mean covers only part of the tooth-passing ripple.
    None if the set-point equals the unpushed value (no step).
    """
    t = np.asarray(period_time_s, dtype=float)
    y = np.asarray(measured, dtype=float)
    if samples_per_period is not None and y.size > 2:
        counts = np.asarray(samples_per_period)
        if counts[-1] < counts[:-1].min():
            t, y = t[:-1], y[:-1]
    if setpoint == unpushed or not np.all(np.isfinite(y)):
        return None
    return series_step_info(t, y, initial=unpushed, final=setpoint)


def pass_forces(process: Process, position_error_mm, settings: SimulationSettings, *,
                force_table=None) -> DeflectingForce:
    """The force model a pass starts from: a table over d0 -/+ a quarter of d0 beyond the
    position error's extremes (``position_error_mm``: delta_pe along the pass [mm])."""
    d0 = process.nominal_depth_mm
    delta = np.asarray(position_error_mm, dtype=float)
    margin = _INITIAL_RANGE_FRACTION * d0
    return DeflectingForce(process, (max(0.0, d0 + min(float(delta.min()), 0.0) - margin),
                                     d0 + max(float(delta.max()), 0.0) + margin),
                           evaluation=settings.force_evaluation, table_angle_step_deg=settings.table_angle_step_deg,
                           disc_height_mm=settings.disc_height_mm, table=force_table)


def design_force_slope(forces: DeflectingForce, signal: str) -> float:
    """dFc/d(depth) at the nominal depth that the design step response of ``signal`` uses. [N/mm]

    The slope at the peak force of the period for the surface signal (SLE) in peripheral
    milling, where the surface is cut at the peak; the period mean otherwise.
    """
    at_peak = forces.process.operation == "peripheral" and signal in _SURFACE_SIGNALS
    return forces.operating_point(forces.process.nominal_depth_mm, at_peak=at_peak)[1]


def simulate_pass(process: Process, stiffness_map, path, *, position_error: PositionErrorProfile | None = None,
                  controller: ControllerConfig = ControllerConfig(),
                  settings: SimulationSettings = SimulationSettings(),
                  force_table: ForceTable | None = None) -> PassResult:
    """Simulate one pass of the support loop along ``path``.

    Parameters
    ----------
    process : Process
        Cut and coupling (face: axial depth and Fz; peripheral: radial depth and Fy). [-]
    stiffness_map : stiffness.maps.StiffnessMap
        k(x, y) of the wall. [N/mm]
    path : stiffness.paths.ToolPath
        Where the tool goes (workpiece frame), at the feed speed. [mm]
    position_error : PositionErrorProfile or None
        delta_pe along the distance travelled; None = 0. [mm]
    controller : ControllerConfig
        Controller, gains, limits. [-]
    settings : SimulationSettings
        Numerics. [-]
    force_table : ForceTable or None
        A table of this process to use (built by
        :func:`controllers.forcetable.build_force_table`); None = build or reuse one
        per ``settings``. It is replaced by a wider one if the depths leave its range. [-]

    Returns
    -------
    PassResult

    Raises
    ------
    InvalidParameterError
        Gains of the wrong sign for the plant, gains given to a controller without feedback, ...
    UnknownModelError
        Unknown controller.
    """
    spec = controller_spec(controller.controller)
    gains = _resolve_gains(spec, controller)
    pid = DiscretePID(gains=gains, period_s=settings.period_s, integrator=settings.integrator,
                      anti_windup=settings.anti_windup) if gains is not None else None
    samples = sample_pass(process, path, stiffness_map, position_error, angle_step_deg=settings.angle_step_deg,
                          period_s=settings.period_s)
    d0 = process.nominal_depth_mm
    k, delta = samples.k, samples.delta
    forces = pass_forces(process, delta, settings, force_table=force_table)
    plant = _Plant(samples, forces, d0)
    lower, upper = _push_limits(samples, controller)
    peripheral = process.operation == "peripheral"
    surface_force, surface_slope = forces.operating_point(d0, at_peak=peripheral)
    _, mean_slope = forces.operating_point(d0, at_peak=False)
    feedforward = (_plan(samples, surface_force, _estimate(samples, controller), lower, upper)
                   if spec.feedforward else np.zeros(samples.n_periods))
    k_ref = None
    gain_scale = np.ones(samples.n_periods)
    if spec.scheduled:
        k_ref = controller.reference_stiffness_N_per_mm or thesis_tuning_stiffness()
        gain_scale = k_ref / period_reduce(k, samples, "mean")
    setpoint = _fcm_target(controller) if spec.signal == "support_force" else 0.0

    step = pass_step = None
    measured = np.full(samples.n_periods, np.nan)
    errors = np.zeros(samples.n_periods)
    if spec.has_feedback:
        push, errors, measured, unpushed, sol, iterations, converged = _relax(
            spec, pid, process, samples, plant, settings, lower=lower, upper=upper, feedforward=feedforward,
            gain_scale=gain_scale, setpoint=setpoint)
        plant_slope = surface_slope if spec.signal in _SURFACE_SIGNALS else mean_slope
        step = step_metrics(pid, plant_gain(spec.signal, float(k[0]), plant_slope),
                            gain_scale=float(gain_scale[0]), delay_periods=settings.feedback_delay_periods)
        pass_step = pass_step_info(samples.time_s[samples.starts], measured, unpushed=unpushed, setpoint=setpoint,
                                   samples_per_period=samples.counts)
    else:
        push = feedforward.copy() if spec.feedforward else np.zeros(samples.n_periods)
        sol = plant.solve(np.zeros(samples.n_periods))
        iterations, converged = 1, True
        if spec.feedforward:
            sol = plant.solve(push)
            iterations += 1

    push_samples = push[samples.period]
    depth = np.asarray(sol.depth_mm, dtype=float)
    cutting = np.asarray(sol.cutting_force_N, dtype=float)
    contact = monitor_contact(supported=spec.supported, relies_on_cutting_force=spec.signal == "total_force",
                              process=process, samples=samples, push_mm=push_samples, cutting_force_N=cutting,
                              depth_mm=depth, fine_check=settings.fine_contact_check)
    notes = []
    if position_error is not None and position_error.reconstructed:
        notes.append(f"position error {position_error.label}: {position_error.source}")
    if k_ref is not None:
        notes.append(f"gains scheduled on k_ref / k(x), k_ref = {k_ref:.1f} N/mm")
    return PassResult(
        controller=spec.name, label=controller.label, path=path.name,
        stiffness_model=getattr(stiffness_map, "name", "map"),
        position_error="none" if position_error is None else position_error.label,
        time_s=samples.time_s, s_mm=samples.s_mm, x_mm=samples.x_mm, y_mm=samples.y_mm,
        stiffness_N_per_mm=k, position_error_mm=delta, push_mm=push_samples, support_force_N=k * push_samples,
        cutting_force_N=cutting, depth_mm=depth, sle_mm=np.asarray(d0 - depth, dtype=float),
        period_index=samples.period, generating=generating_samples(process, samples, cutting),
        period_time_s=samples.time_s[samples.starts], period_push_mm=push, period_feedforward_mm=feedforward,
        period_error=np.asarray(errors, dtype=float), period_upper_mm=upper, period_measured=measured,
        contact=contact, step=step, pass_step=pass_step,
        gains=gains, force_limit_N=controller.force_limit_N, iterations=iterations, converged=converged,
        solver_max_residual_mm=float(sol.max_residual_mm), notes=tuple(notes))
