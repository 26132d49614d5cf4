"""One controller run as the command line and the studies ask for it.

:func:`run_controller` builds the process, stiffness map, path and
position-error profile from names, runs the controller and the unsupported
baseline on the same pass, and returns a :class:`ControlRun` whose
``payload()`` holds the keys of ``thinwall control --json``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

from controllers.loop import ControllerConfig, PassResult, SimulationSettings, simulate_pass
from controllers.pid import PIDGains
from controllers.position_error import check_case, position_error_case
from controllers.process import Process, face_process, peripheral_process
from controllers.registry import controller_spec
from thinwall_base.errors import InvalidParameterError, UnknownModelError

__all__ = ["RunSpec", "ControlRun", "run_controller", "stiffness_for", "default_stiffness_model",
           "improvement_pct", "JSON_KEYS", "RECORD_KEYS", "STEP_METRICS", "pass_record", "pass_details"]

#: Keys ``thinwall control --json`` always prints (issue 5), in order.
#: Where the two sets of step metrics of a run come from (said in the --json record).
STEP_METRICS = {
    "rise_time_s, settling_time_s, step": "design: unit set-point step of the linearised static plant at the "
                                          "start of the pass (k there, dFc/dd at the nominal depth)",
    "pass_rise_time_s, pass_settling_time_s, pass_overshoot_pct": (
        "simulated pass: the controller's measured signal per control period, read as a step from its value "
        "without push in the first period to the set-point (10-90 % rise, 2 % band of the step; "
        "null without feedback)"),
}

JSON_KEYS = ("controller", "case", "mean_sle_mm", "improvement_pct", "mean_support_force_N",
             "max_support_force_N", "mean_push_mm", "contact_lost", "rise_time_s", "settling_time_s")

#: Every key of a controller-run record, thesis or part (``thinwall control [--part] --json``,
#: ``control sweep --part``; issue 20 §3: one shape for both), in order; all scalars (a gain is
#: ``kp``/``ki_per_s``/``kd_s`` in ``gain_output_unit`` per ``gain_input_unit``; ``contact_events``
#: lists the kinds of :class:`controllers.contact.ContactEvent`). A value that does not exist
#: for a run is null (no feedback: no gains, no design step; a part has no thesis ``case``).
RECORD_KEYS = JSON_KEYS + (
    "operation", "path", "path_length_mm", "stiffness_model", "stiffness_multiple", "min_stiffness_N_per_mm",
    "max_stiffness_N_per_mm", "mean_stiffness_N_per_mm", "force_limit_N", "contact_force_needed_N",
    "radial_immersion_pct", "position_error", "position_error_reconstructed", "position_error_estimate",
    "unsupported_mean_sle_mm", "rms_sle_mm", "max_abs_sle_mm", "mean_cutting_force_N", "pass_rise_time_s",
    "pass_settling_time_s", "pass_overshoot_pct", "step_overshoot_pct", "step_plant_gain", "step_loop_gain",
    "step_stable", "kp", "ki_per_s", "kd_s", "gain_input_unit", "gain_output_unit", "gains_source",
    "contact_events", "duration_s", "periods", "converged", "notes")


def pass_record(result: PassResult, unsupported: PassResult, *, case: int | None, operation: str,
                path_length_mm: float, stiffness_multiple: float, radial_immersion_pct: float,
                position_error_estimate: str, force_limit_N: float | None, contact_force_needed_N: float,
                gains_source: str | None, stiffness_model: str | None = None) -> dict:
    """The one ``--json`` record of a controller run and its unsupported baseline (:data:`RECORD_KEYS`).

    Built the same way for a thesis run (:class:`ControlRun`) and a part run
    (``thinwall.pipelines.control.PartControlRun``); ``stiffness_model`` describes the map
    (default: its name). [mm, N, s, N/mm, %]
    """
    s = result.summary()
    k = result.stiffness_N_per_mm
    step, gains = result.step, result.gains
    record = {
        "controller": result.controller, "case": case, "mean_sle_mm": s["mean_sle_mm"],
        "improvement_pct": improvement_pct(s["mean_sle_mm"], float(unsupported.surface_sle_mm.mean())),
        "mean_support_force_N": s["mean_support_force_N"], "max_support_force_N": s["max_support_force_N"],
        "mean_push_mm": s["mean_push_mm"], "contact_lost": s["contact_lost"], "rise_time_s": s["rise_time_s"],
        "settling_time_s": s["settling_time_s"],
        "operation": operation, "path": result.path, "path_length_mm": float(path_length_mm),
        "stiffness_model": stiffness_model or result.stiffness_model, "stiffness_multiple": float(stiffness_multiple),
        "min_stiffness_N_per_mm": float(k.min()), "max_stiffness_N_per_mm": float(k.max()),
        "mean_stiffness_N_per_mm": s["mean_stiffness_N_per_mm"], "force_limit_N": force_limit_N,
        "contact_force_needed_N": float(contact_force_needed_N), "radial_immersion_pct": float(radial_immersion_pct),
        "position_error": result.position_error,
        "position_error_reconstructed": "RECONSTRUCTED" in result.position_error,
        "position_error_estimate": position_error_estimate,
        "unsupported_mean_sle_mm": float(unsupported.surface_sle_mm.mean()),
        "rms_sle_mm": s["rms_sle_mm"], "max_abs_sle_mm": s["max_abs_sle_mm"],
        "mean_cutting_force_N": s["mean_cutting_force_N"], "pass_rise_time_s": s["pass_rise_time_s"],
        "pass_settling_time_s": s["pass_settling_time_s"], "pass_overshoot_pct": s["pass_overshoot_pct"],
        "step_overshoot_pct": step.overshoot_pct if step else None,
        "step_plant_gain": step.plant_gain if step else None, "step_loop_gain": step.loop_gain if step else None,
        "step_stable": step.stable if step else None,
        "kp": gains.kp if gains else None, "ki_per_s": gains.ki if gains else None,
        "kd_s": gains.kd if gains else None, "gain_input_unit": gains.input_unit if gains else None,
        "gain_output_unit": gains.output_unit if gains else None,
        "gains_source": gains_source if gains else None,
        "contact_events": [e.kind for e in result.contact.events],
        "duration_s": s["duration_s"], "periods": s["periods"], "converged": s["converged"],
        "notes": list(result.notes),
    }
    assert tuple(record) == RECORD_KEYS   # the documented order (README, "JSON output")
    return record


def pass_details(result: PassResult) -> dict:
    """The document keys beside the record of one run: ``gains``, ``contact`` (with its events),
    ``step`` (the design step) and ``step_metrics`` (what the two sets of step times are)."""
    return {"gains": result.gains.as_dict() if result.gains else None, "contact": result.contact.as_dict(),
            "step": result.step.as_dict() if result.step else None, "step_metrics": dict(STEP_METRICS)}


def default_stiffness_model(path: str) -> str:
    """The thesis's map for a path: the measured parabola for straight passes, the separable map otherwise."""
    return "measured" if path == "straight" else "separable"


@lru_cache(maxsize=8)
def _base_map(name: str):
    from stiffness import build_map

    return build_map(name)


def stiffness_for(model: str, multiple: float = 1.0):
    """A stiffness map by model name, times a stiffness multiple (thesis Eq 4.4). [N/mm]"""
    base = _base_map(model)
    return base if multiple == 1.0 else base.scaled(multiple)


def improvement_pct(sle_mm: float, unsupported_sle_mm: float) -> float:
    """Improvement over the unsupported mean SLE, as the thesis's tables count it (signed). [%]"""
    if unsupported_sle_mm == 0:
        return math.nan
    return 100.0 * (1.0 - sle_mm / unsupported_sle_mm)


@dataclass(frozen=True, slots=True, kw_only=True)
class RunSpec:
    """What to run.

    Parameters
    ----------
    controller : str
        Registry name. [-]
    case : int
        Position-error case 0, 1 or 2 (§4.3.3; Case 2 RECONSTRUCTED). [-]
    path : str
        "straight", "rectangle" or "circle". [-]
    stiffness_model : str or None
        A :func:`stiffness.build_map` name; None = the thesis's map for the path. [-]
    stiffness_multiple : float
        Multiple of the map (Eq 4.4). [-]
    force_limit_N : float or None
        Safe-mode support-force limit; None = normal mode. [N]
    radial_immersion_pct : float
        b/D for face milling, in (0, 100]. [%]
    target_force_N : float or None
        FCM set-point. [N]
    gains : PIDGains or None
        None = the thesis's gains. [-]
    position_error_estimate : str
        What the planner knows: "exact", "mean" or "none". [-]
    operation : str
        "face" (Table 4.2) or "peripheral" (Table 4.1). [-]
    """

    controller: str = "none"
    case: int = 0
    path: str = "straight"
    stiffness_model: str | None = None
    stiffness_multiple: float = 1.0
    force_limit_N: float | None = None
    radial_immersion_pct: float = 100.0
    target_force_N: float | None = None
    gains: PIDGains | None = None
    position_error_estimate: str = "mean"
    operation: str = "face"

    def __post_init__(self):
        controller_spec(self.controller)
        from stiffness.paths import available_paths

        if self.path not in available_paths():
            raise UnknownModelError(f"unknown path {self.path!r}; known paths: {', '.join(available_paths())}")
        check_case(self.case)
        if not (math.isfinite(self.stiffness_multiple) and self.stiffness_multiple > 0):
            raise InvalidParameterError(f"stiffness multiple must be > 0, got {self.stiffness_multiple!r}")
        if self.force_limit_N is not None and not (math.isfinite(self.force_limit_N) and self.force_limit_N > 0):
            raise InvalidParameterError(f"force limit must be > 0 N, got {self.force_limit_N!r}")
        if not (math.isfinite(self.radial_immersion_pct) and 0 < self.radial_immersion_pct <= 100):
            raise InvalidParameterError(
                f"radial immersion must lie in (0, 100] %, got {self.radial_immersion_pct!r}")
        if self.operation not in ("face", "peripheral"):
            raise UnknownModelError(f"unknown operation {self.operation!r}; known: face, peripheral")

    @property
    def stiffness(self) -> str:
        return self.stiffness_model or default_stiffness_model(self.path)

    def config(self, controller: str | None = None) -> ControllerConfig:
        name = controller or self.controller
        spec = controller_spec(name)
        return ControllerConfig(controller=name, gains=self.gains if spec.has_feedback else None,
                                target_force_N=self.target_force_N, force_limit_N=self.force_limit_N,
                                position_error_estimate=self.position_error_estimate)


@lru_cache(maxsize=32)
def _process(operation: str, immersion: float) -> Process:
    if operation == "peripheral":
        return peripheral_process()
    return face_process(immersion)


@dataclass(frozen=True, slots=True, kw_only=True)
class ControlRun:
    """A run and its unsupported baseline on the same pass."""

    spec: RunSpec
    result: PassResult
    unsupported: PassResult
    path_length_mm: float = math.nan
    settings: SimulationSettings = SimulationSettings()

    @property
    def improvement_pct(self) -> float:
        return improvement_pct(float(self.result.surface_sle_mm.mean()), float(self.unsupported.surface_sle_mm.mean()))

    def record(self) -> dict:
        """The ``--json`` record (:func:`pass_record`, :data:`RECORD_KEYS`). [mm, N, s]"""
        from controllers.contact import contact_force_needed_N

        process = _process(self.spec.operation, float(self.spec.radial_immersion_pct))
        return pass_record(self.result, self.unsupported, case=self.spec.case, operation=self.spec.operation,
                           path_length_mm=self.path_length_mm, stiffness_multiple=self.spec.stiffness_multiple,
                           radial_immersion_pct=self.spec.radial_immersion_pct,
                           position_error_estimate=self.spec.position_error_estimate,
                           force_limit_N=self.spec.force_limit_N,
                           contact_force_needed_N=contact_force_needed_N(
                               process, self.result.stiffness_N_per_mm, disc_height_mm=self.settings.disc_height_mm),
                           gains_source="given" if self.spec.gains is not None else "thesis Eq 4.1/4.2")

    def payload(self) -> dict:
        """The record (:meth:`record`) and the details beside it (:func:`pass_details`)."""
        return {**self.record(), **pass_details(self.result)}


def _inputs(spec: RunSpec):
    from stiffness.paths import path_by_name

    process = _process(spec.operation, float(spec.radial_immersion_pct))
    stiffness = stiffness_for(spec.stiffness, spec.stiffness_multiple)
    return process, stiffness, path_by_name(spec.path), position_error_case(spec.case)


def run_controller(spec: RunSpec, settings: SimulationSettings = SimulationSettings(), *,
                   path=None) -> ControlRun:
    """Run ``spec`` and the unsupported baseline on the same pass.

    Parameters
    ----------
    spec : RunSpec
        What to run. [-]
    settings : SimulationSettings
        Numerics (period, integrator, ...). [-]
    path : stiffness.paths.ToolPath or None
        Overrides ``spec.path`` with an explicit path (e.g. the first 5 mm of the pass). [-]
    """
    process, stiffness, named_path, error = _inputs(spec)
    path = named_path if path is None else path
    result = simulate_pass(process, stiffness, path, position_error=error, controller=spec.config(),
                           settings=settings)
    if spec.controller == "none":
        baseline = result
    else:
        baseline = simulate_pass(process, stiffness, path, position_error=error,
                                 controller=ControllerConfig(controller="none"), settings=settings)
    return ControlRun(spec=spec, result=result, unsupported=baseline, path_length_mm=path.length_mm,
                      settings=settings)
