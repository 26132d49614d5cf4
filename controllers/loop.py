"""The closed loop along a tool path: support controller + deflecting wall + force model.

Plant (thesis §3.3, §3.4, Fig 3.16/3.18, DESIGN.md "Controllers")::

    d'  = d0 + (Fs - Fc(d'))/k(x) + delta_pe(s)     effective depth (axial face, radial peripheral)
    Fc  = Fz(d') face / Fy(d') peripheral            force model, on the tool
    Fs  = k(x) dz                                    support force from the robot push dz
    SLE = d0 - d' = (Fc - Fs)/k - delta_pe            > 0 undercut; delta_pe < 0 is an undercut

The tool moves along the path at the feed speed c N n / 60 while the spindle
turns; samples are taken every ``angle_step_deg`` of rotation. The push dz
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
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from controllers.contact import ContactEvent, ContactReport, min_force_over_period
from controllers.forcetable import ForceTable, build_force_table, force_period_rad
from controllers.metrics import StepMetrics, plant_gain, step_metrics
from controllers.pid import DiscretePID, PIDGains, PIDState, check_gain_signs, pid_output
from controllers.position_error import PositionErrorProfile
from controllers.process import Process
from controllers.registry import SIGNALS, controller_spec, default_gains
from sle_models.coupling import solve_deflected_depth
from thinwall_base.errors import InvalidParameterError, OutOfDomainError

__all__ = ["ControllerConfig", "SimulationSettings", "PassResult", "simulate_pass", "thesis_tuning_stiffness",
           "force_operating_point",
           "POSITION_ERROR_ESTIMATES", "MEASUREMENTS", "FORCE_EVALUATIONS"]

#: What the planner knows about the robot's position error: all of it, its mean, nothing.
POSITION_ERROR_ESTIMATES = ("exact", "mean", "none")
MEASUREMENTS = ("mean", "instant")
FORCE_EVALUATIONS = ("table", "direct")


@lru_cache(maxsize=1)
def thesis_tuning_stiffness() -> float:
    """Stiffness at the start of the straight pass on the measured map (X -250, Y -6). [N/mm]

    Where Eq 4.1 gives the design response (rise 0.06 s, settling 0.10 s),
    hence the default reference of the gain-scheduled FMM.
    """
    from stiffness.measured import measured_map
    from stiffness.paths import STRAIGHT_Y_MM

    return float(measured_map().stiffness_N_per_mm(-250.0, STRAIGHT_Y_MM))


def _positive_or_none(owner, name, value, unit):
    if value is None:
        return None
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise InvalidParameterError(f"{owner}.{name} must be > 0 {unit}, got {value!r}")
    return float(value)


@dataclass(frozen=True, slots=True, kw_only=True)
class ControllerConfig:
    """Which controller runs, with which gains and limits.

    Parameters
    ----------
    controller : str
        A name of :func:`controllers.registry.available_controllers`. [-]
    gains : PIDGains or None
        None = the thesis defaults (Eq 4.1 for fcm/fmm/fmm-gs, Eq 4.2 for tcm/tcm-ff). [-]
    target_force_N : float or None
        FCM set-point; None = the 120 N of the thesis's trials (controller_gains). [N]
    force_limit_N : float or None
        Safe mode: the support force never exceeds it (thesis 350 N); None = no limit. [N]
    min_push_mm, max_push_mm : float
        Limits on the push (the caster cannot pull: min 0). [mm]
    position_error_estimate : {"exact", "mean", "none"}
        What the planner (planner, tcm-ff) knows of delta_pe. [-]
    reference_stiffness_N_per_mm : float or None
        k_ref of the gain-scheduled FMM; None = :func:`thesis_tuning_stiffness`. [N/mm]
    """

    controller: str = "none"
    gains: PIDGains | None = None
    target_force_N: float | None = None
    force_limit_N: float | None = None
    min_push_mm: float = 0.0
    max_push_mm: float = math.inf
    position_error_estimate: str = "mean"
    reference_stiffness_N_per_mm: float | None = None

    def __post_init__(self):
        controller_spec(self.controller)
        _positive_or_none("ControllerConfig", "force_limit_N", self.force_limit_N, "N")
        _positive_or_none("ControllerConfig", "reference_stiffness_N_per_mm", self.reference_stiffness_N_per_mm,
                          "N/mm")
        if self.target_force_N is not None and not (math.isfinite(self.target_force_N) and self.target_force_N >= 0):
            raise InvalidParameterError(
                f"ControllerConfig.target_force_N must be >= 0 N, got {self.target_force_N!r}")
        if not (math.isfinite(self.min_push_mm) and self.min_push_mm >= 0):
            raise InvalidParameterError(
                f"ControllerConfig.min_push_mm must be >= 0 mm (a caster cannot pull), got {self.min_push_mm!r}")
        if not self.max_push_mm > self.min_push_mm:
            raise InvalidParameterError(
                f"ControllerConfig.max_push_mm must exceed min_push_mm, got {self.max_push_mm!r}")
        if self.position_error_estimate not in POSITION_ERROR_ESTIMATES:
            raise InvalidParameterError(
                f"ControllerConfig.position_error_estimate must be one of {', '.join(POSITION_ERROR_ESTIMATES)}, "
                f"got {self.position_error_estimate!r}")

    @property
    def label(self) -> str:
        return f"{self.controller}_safe" if self.force_limit_N is not None else self.controller


@dataclass(frozen=True, slots=True, kw_only=True)
class SimulationSettings:
    """Numerics of the closed loop.

    Parameters
    ----------
    period_s : float
        Control period (thesis 10 ms). [s]
    integrator : {"forward", "backward"}
        Discrete integrator (:mod:`controllers.pid`). [-]
    anti_windup : bool
        Incremental form (True) or positional form with wind-up. [-]
    feedback_delay_periods : int
        0: algebraic loop as in the thesis's Simulink model; 1: one period delay. [-]
    measurement : {"mean", "instant"}
        Period mean of the signal or its value at the period start. [-]
    angle_step_deg : float
        Spindle rotation between samples. [deg]
    force_evaluation : {"table", "direct"}
        :class:`controllers.forcetable.ForceTable` or ``cutting_forces`` at every call. [-]
    table_angle_step_deg, disc_height_mm : float
        Force-table angle spacing [deg] and axial disc height [mm].
    max_iterations : int
        Waveform-relaxation sweeps at most. [-]
    tolerance_mm : float
        Convergence of pushes and depths between sweeps. [mm]
    fine_contact_check : bool
        Also look for zero-force gaps narrower than the sampling (direct force model). [-]
    """

    period_s: float = 0.01
    integrator: str = "forward"
    anti_windup: bool = True
    feedback_delay_periods: int = 0
    measurement: str = "mean"
    angle_step_deg: float = 3.0
    force_evaluation: str = "table"
    table_angle_step_deg: float = 0.5
    disc_height_mm: float = 0.025
    max_iterations: int = 30
    tolerance_mm: float = 1e-9
    fine_contact_check: bool = True

    def __post_init__(self):
        for name, unit in (("period_s", "s"), ("angle_step_deg", "deg"), ("table_angle_step_deg", "deg"),
                           ("disc_height_mm", "mm"), ("tolerance_mm", "mm")):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise InvalidParameterError(f"SimulationSettings.{name} must be > 0 {unit}, got {value!r}")
        if self.feedback_delay_periods not in (0, 1):
            raise InvalidParameterError(
                f"SimulationSettings.feedback_delay_periods must be 0 or 1, got {self.feedback_delay_periods!r}")
        if self.measurement not in MEASUREMENTS:
            raise InvalidParameterError(f"SimulationSettings.measurement must be one of {', '.join(MEASUREMENTS)}")
        if self.force_evaluation not in FORCE_EVALUATIONS:
            raise InvalidParameterError(
                f"SimulationSettings.force_evaluation must be one of {', '.join(FORCE_EVALUATIONS)}")
        if not (isinstance(self.max_iterations, int) and self.max_iterations >= 1):
            raise InvalidParameterError(f"SimulationSettings.max_iterations must be >= 1, got {self.max_iterations!r}")
        DiscretePID(gains=PIDGains(kp=1.0, ki=0.0), period_s=self.period_s, integrator=self.integrator)


@dataclass(frozen=True, slots=True)
class PassResult:
    """One simulated pass. Per-sample arrays share one index; per-period arrays another.

    Attributes (per sample)
    -----------------------
    time_s, s_mm, x_mm, y_mm : ndarray
        Time from the start [s], distance along the path and position [mm].
    stiffness_N_per_mm, position_error_mm : ndarray
        k(x, y) [N/mm] and delta_pe [mm].
    push_mm, support_force_N, cutting_force_N, depth_mm, sle_mm : ndarray
        dz [mm], Fs [N], Fc on the tool [N], effective depth d' [mm], SLE [mm].
    period_index : ndarray
        Control period of each sample. [-]
    generating : ndarray of bool
        Samples at which the surface is generated (all in face milling, the
        peak-force sample of every tooth period in peripheral milling); the
        SLE statistics are taken over them. [-]

    Attributes (per period)
    -----------------------
    period_time_s, period_push_mm, period_feedforward_mm, period_error, period_upper_mm : ndarray
        Start time [s], applied push [mm], feedforward [mm], controller error [signal unit],
        upper push limit [mm].
    """

    controller: str
    label: str
    path: str
    stiffness_model: str
    position_error: str
    time_s: np.ndarray
    s_mm: np.ndarray
    x_mm: np.ndarray
    y_mm: np.ndarray
    stiffness_N_per_mm: np.ndarray
    position_error_mm: np.ndarray
    push_mm: np.ndarray
    support_force_N: np.ndarray
    cutting_force_N: np.ndarray
    depth_mm: np.ndarray
    sle_mm: np.ndarray
    period_index: np.ndarray
    generating: np.ndarray
    period_time_s: np.ndarray
    period_push_mm: np.ndarray
    period_feedforward_mm: np.ndarray
    period_error: np.ndarray
    period_upper_mm: np.ndarray
    contact: ContactReport
    step: StepMetrics | None
    gains: PIDGains | None
    force_limit_N: float | None
    iterations: int
    converged: bool
    solver_max_residual_mm: float
    notes: tuple = field(default=())

    def __post_init__(self):
        for name in ("time_s", "s_mm", "x_mm", "y_mm", "stiffness_N_per_mm", "position_error_mm", "push_mm",
                     "support_force_N", "cutting_force_N", "depth_mm", "sle_mm", "period_index",
                     "generating", "period_time_s", "period_push_mm", "period_feedforward_mm", "period_error",
                     "period_upper_mm"):
            getattr(self, name).flags.writeable = False

    def summary(self) -> dict:
        """Scalar results (means are time means over the pass). [mm, N]"""
        sle = self.surface_sle_mm
        step = self.step
        return {
            "controller": self.controller, "label": self.label, "path": self.path,
            "stiffness_model": self.stiffness_model, "position_error": self.position_error,
            "mean_sle_mm": float(np.mean(sle)), "rms_sle_mm": float(np.sqrt(np.mean(sle ** 2))),
            "max_abs_sle_mm": float(np.max(np.abs(sle))), "sle_range_mm": float(np.ptp(sle)),
            "mean_support_force_N": float(np.mean(self.support_force_N)),
            "max_support_force_N": float(np.max(self.support_force_N)),
            "mean_push_mm": float(np.mean(self.push_mm)), "max_push_mm": float(np.max(self.push_mm)),
            "mean_cutting_force_N": float(np.mean(self.cutting_force_N)),
            "mean_total_force_N": float(np.mean(self.support_force_N - self.cutting_force_N)),
            "mean_stiffness_N_per_mm": float(np.mean(self.stiffness_N_per_mm)),
            "mean_position_error_mm": float(np.mean(self.position_error_mm)),
            "force_limit_N": self.force_limit_N,
            "contact_lost": self.contact.contact_lost,
            "rise_time_s": step.rise_time_s if step else math.nan,
            "settling_time_s": step.settling_time_s if step else math.nan,
            "duration_s": float(self.time_s[-1]), "samples": int(self.time_s.size),
            "periods": int(self.period_time_s.size), "iterations": self.iterations, "converged": self.converged,
        }

    @property
    def surface_sle_mm(self) -> np.ndarray:
        """SLE at the surface-generating samples. [mm]"""
        return self.sle_mm[self.generating]

    def mean_over(self, start_mm: float, end_mm: float, name: str = "sle_mm") -> float:
        """Mean of a per-sample quantity over a stretch [start, end] of the path (SLE: generating samples)."""
        mask = (self.s_mm >= start_mm) & (self.s_mm <= end_mm)
        if name == "sle_mm":
            mask &= self.generating
        if not np.any(mask):
            raise InvalidParameterError(f"no samples between s = {start_mm:g} and {end_mm:g} mm")
        return float(np.mean(getattr(self, name)[mask]))

    def frame(self):
        """Per-sample results as a tidy DataFrame (units in the column names)."""
        import pandas as pd

        return pd.DataFrame({name: getattr(self, name) for name in (
            "time_s", "s_mm", "x_mm", "y_mm", "stiffness_N_per_mm", "position_error_mm", "push_mm",
            "support_force_N", "cutting_force_N", "depth_mm", "sle_mm")})


# --- force evaluation -------------------------------------------------------------------------

@lru_cache(maxsize=16)
def _cached_table(process: Process, lo: float, hi: float, angle_step_deg: float, disc_height_mm: float):
    return build_force_table(process.tool, process.cut, process.coefficients, depth_kind=process.depth_kind,
                             component=process.component, depth_range_mm=(lo, hi),
                             angle_step_deg=angle_step_deg, disc_height_mm=disc_height_mm)


class _Forces:
    """Deflecting force F(angle, depth) of a process, by table (auto-extended) or directly."""

    def __init__(self, process: Process, settings: SimulationSettings, lo: float, hi: float,
                 table: ForceTable | None = None):
        self.process = process
        self.settings = settings
        self.table: ForceTable | None = None
        self._range = (lo, hi)
        if table is not None:
            if (table.depth_kind, table.component) != (process.depth_kind, process.component):
                raise InvalidParameterError(
                    f"force table holds {table.component}({table.depth_kind} depth); this process needs "
                    f"{process.component}({process.depth_kind} depth)")
            self.table = table
            self._range = (table.min_table_depth_mm, table.max_depth_mm)
        elif settings.force_evaluation == "table":
            self._build(lo, hi)

    def _build(self, lo, hi):
        step = 0.05  # round the range so that nearby runs share a cached table [mm]
        lo = max(0.0, math.floor(lo / step) * step)
        hi = math.ceil(hi / step) * step
        self._range = (lo, hi)
        self.table = _cached_table(self.process, lo, hi, self.settings.table_angle_step_deg,
                                   self.settings.disc_height_mm)

    def covers(self, depth: np.ndarray) -> bool:
        if self.table is None:
            return True
        inside = (depth == 0) | ((depth >= self.table.min_table_depth_mm) & (depth <= self.table.max_depth_mm))
        return bool(np.all(inside))

    def extend(self, depth: np.ndarray) -> None:
        positive = depth[depth > 0]
        lo = min(self._range[0], float(positive.min()) - 0.1) if positive.size else self._range[0]
        hi = max(self._range[1], float(depth.max()) * 1.2 + 0.1)
        self._build(max(lo, 0.0), hi)

    def _direct(self, phi, depth):
        from forcecoef.model import cutting_forces

        p = self.process
        n_discs = max(10, int(math.ceil(self._range[1] / self.settings.disc_height_mm)))
        axial = depth if p.depth_kind == "axial" else p.cut.axial_depth_mm
        radial = depth if p.depth_kind == "radial" else p.cut.radial_depth_mm
        out = cutting_forces(phi, tool=p.tool, coefficients=p.coefficients, feed_mm_per_tooth=p.cut.feed_mm_per_tooth,
                             axial_depth_mm=axial, radial_depth_mm=radial, milling=p.cut.milling, n_discs=n_discs)
        return out[{"Fx": 0, "Fy": 1, "Fz": 2}[p.component]]

    def force(self, phi, depth):
        if self.table is not None:
            return self.table.force_N(phi, depth)
        return self._direct(phi, np.clip(depth, 0.0, None))

    def force_and_slope(self, phi, depth):
        if self.table is not None:
            return self.table.force_and_slope(phi, depth)
        h = 1e-4
        f = self._direct(phi, np.clip(depth, 0.0, None))
        up = self._direct(phi, depth + h)
        down = self._direct(phi, np.clip(depth - h, 0.0, None))
        width = (depth + h) - np.clip(depth - h, 0.0, None)
        return f, (up - down) / width

    def operating_point(self, depth: float, *, at_peak: bool) -> tuple[float, float]:
        """Force [N] and slope dF/d(depth) [N/mm] at a constant depth: mean over one
        force period, or at the peak force of the period (surface generation, peripheral)."""
        period = force_period_rad(self.process.tool)
        phi = np.linspace(0.0, period, 1440, endpoint=False)
        f, s = self.force_and_slope(phi, np.full(phi.shape, depth))
        if at_peak:
            i = int(np.argmax(f))
            return float(f[i]), float(s[i])
        return float(np.mean(f)), float(np.mean(s))


def force_operating_point(process: Process, depth_mm: float, *, at_peak: bool = False,
                          settings: SimulationSettings = SimulationSettings()) -> tuple[float, float]:
    """Deflecting force [N] and its slope dF/d(depth) [N/mm] at a constant depth.

    The mean over one force period, or (``at_peak``) the values at the peak
    force, from the same force evaluation the closed loop uses.
    """
    forces = _Forces(process, settings, max(0.0, 0.5 * depth_mm), 1.5 * depth_mm)
    return forces.operating_point(depth_mm, at_peak=at_peak)


# --- the pass ---------------------------------------------------------------------------------

@dataclass(frozen=True, slots=True)
class _Samples:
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


def _sample_pass(process: Process, path, stiffness_map, position_error: PositionErrorProfile | None,
                 settings: SimulationSettings) -> _Samples:
    speed = process.feed_speed_mm_per_s
    omega = process.spindle_rad_per_s
    duration = path.length_mm / speed
    dt = math.radians(settings.angle_step_deg) / omega
    n = int(math.floor(duration / dt + 1e-9)) + 1
    if n < 2:
        raise InvalidParameterError(f"path {path.name!r} is too short for one sample step")
    t = np.arange(n) * dt
    s = np.minimum(t * speed, path.length_mm)
    x = np.interp(s, path.s_mm, path.x_mm)
    y = np.interp(s, path.s_mm, path.y_mm)
    k = np.asarray(stiffness_map.stiffness_N_per_mm(x, y), dtype=float)
    delta = np.zeros(n) if position_error is None else position_error.at(s)
    period = np.floor(t / settings.period_s + 1e-9).astype(np.intp)
    starts = np.flatnonzero(np.r_[True, np.diff(period) > 0])
    counts = np.diff(np.r_[starts, n])
    period = np.repeat(np.arange(starts.size), counts)   # renumber: periods without samples are impossible
    return _Samples(t, s, x, y, k, delta, omega * t, period, starts, counts)


def _period_reduce(values: np.ndarray, samples: _Samples, how: str, weights: np.ndarray | None = None) -> np.ndarray:
    """Per-period mean (or first) of a per-sample quantity, over the samples with weight 1."""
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


def _generating_samples(process: Process, samples: _Samples, force: np.ndarray) -> np.ndarray:
    """Samples that generate the surface: all (face), peak force per tooth period (peripheral)."""
    if process.operation == "face":
        return np.ones(force.shape, dtype=bool)
    tooth = np.floor(samples.phi / (2.0 * math.pi / process.tool.flutes) + 1e-9).astype(np.intp)
    starts = np.flatnonzero(np.r_[True, np.diff(tooth) > 0])
    counts = np.diff(np.r_[starts, force.size])
    peak = np.repeat(np.maximum.reduceat(force, starts), counts)
    candidates = np.flatnonzero(force >= peak)
    _, first = np.unique(tooth[candidates], return_index=True)
    mask = np.zeros(force.shape, dtype=bool)
    mask[candidates[first]] = True
    return mask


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


def _estimate(samples: _Samples, config: ControllerConfig) -> np.ndarray:
    kind = config.position_error_estimate
    if kind == "exact":
        return samples.delta
    if kind == "mean":
        return np.full(samples.delta.shape, float(np.mean(samples.delta)))
    return np.zeros(samples.delta.shape)


def _plan(samples: _Samples, predicted_force_N: float, estimate: np.ndarray, lower: np.ndarray,
          upper: np.ndarray) -> np.ndarray:
    """Planner: per period, the push that nulls the period-mean SLE, within the limits. [mm]

    SLE = Fc/k - dz - delta_pe (first order); at SLE = 0 the depth is the
    nominal one, so Fc is the force model's force at the nominal depth: its
    mean (face milling) or its peak, which generates the surface (peripheral).
    """
    wanted = _period_reduce(predicted_force_N / samples.k - estimate, samples, "mean")
    return np.minimum(np.maximum(wanted, lower), upper)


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
        A table of this process to use (built from ``cutting_forces`` by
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
    samples = _sample_pass(process, path, stiffness_map, position_error, settings)
    d0 = process.nominal_depth_mm
    k, delta, phi = samples.k, samples.delta, samples.phi
    n_periods = samples.starts.size
    forces = _Forces(process, settings, max(0.0, d0 + min(float(delta.min()), 0.0) - 0.25 * d0),
                     d0 + max(float(delta.max()), 0.0) + 0.25 * d0, table=force_table)

    k_max = np.maximum.reduceat(k, samples.starts)
    upper = np.full(n_periods, controller.max_push_mm)
    if controller.force_limit_N is not None:
        cap = controller.force_limit_N / k_max          # Fs = k dz <= limit at every sample of the period,
        cap = np.where(k_max * cap > controller.force_limit_N, np.nextafter(cap, 0.0), cap)  # exactly
        upper = np.minimum(upper, cap)
    lower = np.minimum(np.full(n_periods, controller.min_push_mm), upper)
    peripheral = process.operation == "peripheral"
    surface_force, _ = forces.operating_point(d0, at_peak=peripheral)
    _, mean_slope = forces.operating_point(d0, at_peak=False)
    _, surface_slope = forces.operating_point(d0, at_peak=peripheral)
    feedforward = (_plan(samples, surface_force, _estimate(samples, controller), lower, upper)
                   if spec.feedforward else np.zeros(n_periods))
    k_ref = None
    if spec.scheduled:
        k_ref = controller.reference_stiffness_N_per_mm or thesis_tuning_stiffness()
        gain_scale = k_ref / _period_reduce(k, samples, "mean")
    else:
        gain_scale = np.ones(n_periods)
    setpoint = _fcm_target(controller) if spec.signal == "support_force" else 0.0

    def solve(push_per_period):
        fs = k * push_per_period[samples.period]
        for _ in range(8):   # widen the force table until it covers the solved depths
            sol = solve_deflected_depth(lambda d: forces.force(phi, d), d0, fs, k, delta)
            if forces.covers(sol.depth_mm):
                return sol
            forces.extend(sol.depth_mm)
        return sol

    def guarded_solve(push_per_period):
        try:
            return solve(push_per_period)
        except OutOfDomainError:
            forces.extend(np.array([d0 + float(np.max(push_per_period)) + max(float(delta.max()), 0.0)]))
            return solve(push_per_period)

    push = np.zeros(n_periods)
    errors = np.zeros(n_periods)
    sol = guarded_solve(push)
    iterations, converged = 1, not spec.has_feedback
    if not spec.has_feedback:
        push = feedforward.copy() if spec.feedforward else push
        sol = guarded_solve(push) if spec.feedforward else sol
        iterations += int(spec.feedforward)
    else:
        for _ in range(settings.max_iterations):
            guess = sol.depth_mm
            f, s = forces.force_and_slope(phi, guess)
            q = 1.0 / (1.0 + s / k)
            p = q * (d0 + delta - (f - s * guess) / k)
            if spec.signal == "support_force":
                alpha, beta = np.zeros_like(k), k
            elif spec.signal == "total_force":
                alpha, beta = -(f + s * (p - guess)), k - s * q
            else:
                alpha, beta = d0 - p, -q
            # a thickness sensor sees the generated surface, a force sensor every sample
            weights = _generating_samples(process, samples, f) if spec.signal == "thickness_error" else None
            A = _period_reduce(alpha, samples, settings.measurement, weights)
            B = _period_reduce(beta, samples, settings.measurement, weights)
            new_push, errors = _run_controller(pid, A, B, lower, upper, feedforward, gain_scale, setpoint,
                                               settings.feedback_delay_periods == 0)
            sol = guarded_solve(new_push)
            iterations += 1
            change = max(float(np.max(np.abs(new_push - push))), float(np.max(np.abs(sol.depth_mm - guess))))
            push = new_push
            if change <= settings.tolerance_mm:
                converged = True
                break

    push_samples = push[samples.period]
    support = k * push_samples
    depth = sol.depth_mm
    sle = d0 - depth
    generating = _generating_samples(process, samples, np.asarray(sol.cutting_force_N, dtype=float))
    step = None
    if pid is not None:
        plant = plant_gain(spec.signal, float(k[0]),
                           surface_slope if spec.signal == "thickness_error" else mean_slope)
        step = step_metrics(pid, plant, gain_scale=float(gain_scale[0]),
                            delay_periods=settings.feedback_delay_periods)
    contact = _monitor_contact(spec, process, samples, push_samples, sol.cutting_force_N, depth, forces, settings)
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
        stiffness_N_per_mm=k, position_error_mm=delta, push_mm=push_samples, support_force_N=support,
        cutting_force_N=np.asarray(sol.cutting_force_N, dtype=float), depth_mm=np.asarray(depth, dtype=float),
        sle_mm=np.asarray(sle, dtype=float), period_index=samples.period, generating=generating,
        period_time_s=samples.time_s[samples.starts], period_push_mm=push, period_feedforward_mm=feedforward,
        period_error=np.asarray(errors, dtype=float), period_upper_mm=upper, contact=contact, step=step,
        gains=gains, force_limit_N=controller.force_limit_N, iterations=iterations, converged=converged,
        solver_max_residual_mm=float(sol.max_residual_mm), notes=tuple(notes))


def _run_controller(pid: DiscretePID, A, B, lower, upper, feedforward, gain_scale, setpoint, algebraic):
    """Period-by-period controller on the affine measurements y_k = A_k + B_k u_k."""
    n = A.size
    push = np.empty(n)
    errors = np.empty(n)
    state = PIDState()
    previous = float(A[0])          # with a delay, period 0 sees the plant before any push
    A_, B_ = A.tolist(), B.tolist()
    lo_, hi_, ff_, gs_ = lower.tolist(), upper.tolist(), feedforward.tolist(), gain_scale.tolist()
    for i in range(n):
        if algebraic:
            u, e, state = pid_output(pid, state, setpoint=setpoint, offset=A_[i], slope=B_[i], lower=lo_[i],
                                     upper=hi_[i], feedforward=ff_[i], gain_scale=gs_[i], algebraic=True)
        else:
            u, e, state = pid_output(pid, state, setpoint=setpoint, offset=previous, slope=0.0, lower=lo_[i],
                                     upper=hi_[i], feedforward=ff_[i], gain_scale=gs_[i], algebraic=False)
            previous = A_[i] + B_[i] * u
        push[i] = u
        errors[i] = e
    return push, errors


def _first_event(kind: str, mask: np.ndarray, samples: _Samples, detected_by: str = "samples") -> ContactEvent:
    i = int(np.flatnonzero(mask)[0])
    return ContactEvent(kind=kind, first_time_s=float(samples.time_s[i]), first_s_mm=float(samples.s_mm[i]),
                        first_x_mm=float(samples.x_mm[i]), first_y_mm=float(samples.y_mm[i]),
                        samples=int(np.count_nonzero(mask)) if detected_by == "samples" else 0,
                        fraction=float(np.mean(mask)) if detected_by == "samples" else 0.0,
                        detected_by=detected_by)


def _monitor_contact(spec, process, samples, push, cutting_force, depth, forces, settings) -> ContactReport:
    events = []
    supported = spec.supported
    if supported:
        no_push = push <= 0.0
        if np.any(no_push):
            events.append(_first_event("support_force_zero", no_push, samples))
    zero_force = (cutting_force <= 0.0) & (depth > 0)
    if np.any(zero_force):
        events.append(_first_event("cutting_force_zero", zero_force, samples))
    elif settings.fine_contact_check and np.any(depth > 0):
        # gaps narrower than the sampling: the smallest depth has the shortest helix lag, the widest gap
        positive = depth[depth > 0]
        if min_force_over_period(process, float(positive.min())) <= 0.0:
            period_min = np.minimum.reduceat(np.where(depth > 0, depth, np.inf), samples.starts)
            candidates = np.unique(period_min[np.isfinite(period_min)])
            lo, hi = 0, candidates.size - 1        # largest depth with a gap, by bisection (gap <=> depth small)
            while lo < hi:
                mid = (lo + hi + 1) // 2
                if min_force_over_period(process, float(candidates[mid])) <= 0.0:
                    lo = mid
                else:
                    hi = mid - 1
            gap_periods = period_min <= candidates[lo]
            mask = gap_periods[samples.period]
            event = _first_event("cutting_force_zero", mask, samples, detected_by="fine angle check")
            events.append(event)
    out_of_cut = depth <= 0
    if np.any(out_of_cut):
        events.append(_first_event("tool_out_of_cut", out_of_cut, samples))
    return ContactReport(events=tuple(events), supported=supported,
                         relies_on_cutting_force=spec.signal == "total_force")
