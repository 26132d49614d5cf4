"""What a closed-loop pass runs: the controller configuration and the numerics.

:class:`ControllerConfig` says which controller runs with which gains and
limits, :class:`SimulationSettings` how the pass is sampled and solved
(:func:`controllers.loop.simulate_pass`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

from controllers.forces import FORCE_EVALUATIONS
from controllers.pid import DiscretePID, PIDGains
from controllers.registry import controller_spec
from controllers.sampling import MEASUREMENTS
from thinwall_base.errors import InvalidParameterError

__all__ = ["ControllerConfig", "SimulationSettings", "thesis_tuning_stiffness", "POSITION_ERROR_ESTIMATES",
           "MEASUREMENTS", "FORCE_EVALUATIONS"]

#: What the planner knows about the robot's position error: all of it, its mean, nothing.
POSITION_ERROR_ESTIMATES = ("exact", "mean", "none")


@lru_cache(maxsize=1)
def thesis_tuning_stiffness() -> float:
    """Stiffness at the start of the straight pass on the measured map (X -250, Y -6). [N/mm]

    Where Eq 4.1 gives the design response (rise 0.06 s, settling 0.10 s),
    hence the default reference of the gain-scheduled FMM.
    """
    from stiffness.measured import measured_map
    from calibration_data.geometry import PROBING_LINE_Y_MM

    return float(measured_map().stiffness_N_per_mm(-250.0, PROBING_LINE_Y_MM))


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
