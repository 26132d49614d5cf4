"""The record of one simulated pass (per-sample and per-period arrays, contact, step metrics)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from controllers.contact import ContactReport
from controllers.metrics import SeriesStepInfo, StepMetrics
from controllers.pid import PIDGains
from thinwall_base.errors import InvalidParameterError

__all__ = ["PassResult"]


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
    period_measured : ndarray
        The signal the controller measured in each period (NaN without feedback). [signal unit]

    Step metrics
    ------------
    step : StepMetrics or None
        Of the linearised design plant at the start of the pass (:func:`controllers.metrics.step_metrics`);
        None without feedback.
    pass_step : SeriesStepInfo or None
        Read off the simulated pass (:func:`pass_step_info`): the controller's measured signal per
        period, as a step from its value without push at the first period to the set-point; None
        without feedback.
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
    period_measured: np.ndarray
    contact: ContactReport
    step: StepMetrics | None
    pass_step: SeriesStepInfo | None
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
                     "period_upper_mm", "period_measured"):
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
            "pass_rise_time_s": self.pass_step.rise_time_s if self.pass_step else None,
            "pass_settling_time_s": self.pass_step.settling_time_s if self.pass_step else None,
            "pass_overshoot_pct": self.pass_step.overshoot_pct if self.pass_step else None,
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
