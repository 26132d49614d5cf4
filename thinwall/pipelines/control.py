"""The support controllers on a part (issue 10 §3): its map, process, position error, paths and limit.

:func:`run_controller_for_part` runs one controller on one path of a
:class:`thinwall.parts.Part`, :func:`sweep_for_part` controllers x paths,
:func:`tune_for_part` tunes a PI loop to a settling time over the part's own
stiffness range. Everything the closed loop needs comes from the part:

* the map: the plate calibrated to the part's own probe points
  (``stiffness.build_map("calibrated", points=...)``), or with ``model="solid"`` the part's 3-D
  solid (:mod:`thinwall.pipelines.solid`); :func:`part_stiffness_map` is the one step every
  pipeline of a part takes its map from;
* the process: the part's scenario with its coefficients; face or peripheral
  milling from the cut (:func:`part_operation`);
* the position error: a CSV ``x_mm,error_mm`` interpolated at the path's x, or a
  thesis case by name (a function of the distance travelled, as today);
* the paths: named, or CSV polylines ``x_mm,y_mm`` resampled every
  :data:`PATH_SPACING_MM`; the named ``straight`` runs along the part's probe line
  over its length (stopping a trust band short of a clamped side edge, where the
  plate map is infinite at the edge and overstated near it);
* the force limit of ``[support]`` in safe mode.

The thesis part is today's ``thinwall control``: face milling (Table 4.2, the
cut of the thesis's controller studies §4.3; the part's ``[process]`` is the
peripheral cut of its SLE measurements, Table 6.3) on the thesis's maps (the
measured parabola for the straight pass, the separable map otherwise), so it
gives the numbers of ``thinwall control`` unchanged.

What the loop cannot do is refused before it runs (:class:`InvalidParameterError`
naming the part and the reason): a path off the wall or on a clamped edge, a
position-error profile that does not cover the path, a force limit below the
support force needed to keep contact (:func:`contact_force_needed_N`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from controllers.contact import contact_force_needed_N   # re-exported here (it is the loop's, in controllers)
from thinwall_base.errors import FitError, InputFileError, InvalidParameterError

__all__ = ["PATH_SPACING_MM", "DEFAULT_SWEEP_CONTROLLERS", "PartPass", "PartControlRun", "PartSweep", "PartTuning",
           "part_operation", "part_stiffness_map", "part_path", "part_position_error", "contact_force_needed_N",
           "prepare_pass", "run_controller_for_part", "sweep_for_part", "tune_for_part"]

#: Spacing of the path polylines (that of stiffness.paths' named paths); the loop interpolates between. [mm]
PATH_SPACING_MM = 0.1
#: Controllers of ``sweep_for_part`` by default: the thesis's four. [-]
DEFAULT_SWEEP_CONTROLLERS = ("none", "fcm", "fmm", "tcm")
#: Stiffness points of the range check of :func:`tune_for_part` (geometric between min and max). [-]
_RANGE_CHECK_POINTS = 9
_THESIS = "thesis"


def _is_thesis(part) -> bool:
    return getattr(part, "shipped", None) == _THESIS


# ----------------------------------------------------------------------------- process and map

def part_operation(part, operation: str | None = None) -> str:
    """Face or peripheral milling for the part: ``operation`` if given, else from the cut.

    The thesis part runs face milling (its controller studies, §4.3). Otherwise a cut
    whose radial depth exceeds its axial depth (the tool's end on the wall: a slot or a
    face pass, Table 4.2) is face milling, one with the axial depth larger (the flank on
    the wall, Table 3.4) peripheral. [-]
    """
    if operation is not None:
        if operation not in ("face", "peripheral"):
            raise InvalidParameterError(f"operation must be 'face' or 'peripheral', got {operation!r}")
        return operation
    if _is_thesis(part):
        return "face"
    cut = part.scenario().cut
    return "face" if cut.radial_depth_mm > cut.axial_depth_mm else "peripheral"


def _process(part, operation: str):
    from controllers.process import Process, face_process, peripheral_process

    if _is_thesis(part):
        return face_process() if operation == "face" else peripheral_process()
    return Process(scenario=part.scenario(), operation=operation)


#: calibrated maps by (part file, modification time): a sweep or a re-resolved part reuses the fit
_MAPS: dict = {}


def _calibrated(file: str, mtime_ns: int, part):
    from stiffness import build_map

    key = (file, mtime_ns)
    if key not in _MAPS:
        inputs = part.calibration_inputs()
        if len(_MAPS) >= 4:
            _MAPS.pop(next(iter(_MAPS)))
        _MAPS[key] = build_map("calibrated", wall=inputs["wall"], thickness=inputs["thickness"],
                               points=(inputs["x_mm"], inputs["y_mm"], inputs["stiffness_N_per_mm"]))
    return _MAPS[key]


def part_stiffness_map(part, path_name: str = "straight", model: str | None = None, solid_options=None):
    """The map every pipeline of the part runs on (``sle``, ``control``, ``lobes``, ``report --part``).

    ``model`` None or ``"plate"``: the fast default, the part's calibrated plate (the thesis's map for
    the thesis part); refused for a part with [geometry] (:func:`thinwall.pipelines.solid.choose_model`).
    ``"solid"``: the part's 3-D solid (``solid_options``: a
    :class:`thinwall.pipelines.solid.SolidOptions`), calibrated to its probe points where it has them.

    Returns
    -------
    (StiffnessMap, str)
        The map and its description for the record: which model answered and why. [-]
    """
    from thinwall.pipelines.solid import choose_model

    chosen, why = choose_model(part, model)
    file = Path(part.file)
    if chosen == "solid":
        key = ("solid", str(file.resolve()), file.stat().st_mtime_ns, solid_options)
        if key not in _MAPS:
            from thinwall.pipelines.solid import solid_part_map

            if len(_MAPS) >= 4:
                _MAPS.pop(next(iter(_MAPS)))
            smap, _, text = solid_part_map(part, solid_options)
            _MAPS[key] = (smap, f"{text}; {why}")
        return _MAPS[key]
    if _is_thesis(part):
        from controllers.runs import default_stiffness_model, stiffness_for

        name = default_stiffness_model(path_name)
        return stiffness_for(name), name
    if "stiffness" not in part.measurements.tables:
        raise InputFileError(f"{part.label}: measurements.stiffness: not given; the plate is calibrated to the "
                             "part's probe points (or use --model solid, which runs without them)")
    smap = _calibrated(str(file.resolve()), file.stat().st_mtime_ns, part)
    return smap, f"calibrated ({len(part.probe_points())} probe points of {file.name}); {why}"


# ----------------------------------------------------------------------------- path

def _read_csv(file, columns: tuple[str, ...], what: str):
    import pandas as pd

    file = Path(file)
    if not file.is_file():
        raise InputFileError(f"{what} {file}: no such file")
    try:
        frame = pd.read_csv(file, comment="#")
    except (ValueError, OSError) as exc:
        raise InputFileError(f"{what} {file}: not a readable CSV ({exc})") from None
    missing = [c for c in columns if c not in frame.columns]
    if missing:
        raise InputFileError(f"{what} {file}: missing column(s) {', '.join(missing)} (needs {','.join(columns)})")
    values = frame[list(columns)].apply(pd.to_numeric, errors="coerce")
    bad = ~np.isfinite(values.to_numpy(dtype=float)).all(axis=1)     # text -> NaN, and inf
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        raise InputFileError(f"{what} {file}: row {row + 1}: {','.join(columns)} must be finite numbers")
    return values


def _straight(part, spacing_mm: float):
    from stiffness.maps import TRUST_BAND_THICKNESSES
    from stiffness.paths import straight_path

    wall = part.wall_spec
    band = TRUST_BAND_THICKNESSES * (wall.thickness_mm or part.wall().thickness_mm)
    start = -wall.length_mm + (band if "left" in wall.clamped else 0.0)
    end = -band if "right" in wall.clamped else 0.0
    return straight_path(spacing_mm, y_mm=part.process.probe_y_mm, x_start_mm=start, x_end_mm=end)


def part_path(part, entry=None, *, spacing_mm: float = PATH_SPACING_MM):
    """A tool path on the part: a name, a CSV polyline (x_mm,y_mm) or a ``ToolPath``.

    Parameters
    ----------
    part : Part
        The part. [-]
    entry : str, pathlib.Path, ToolPath or None
        None = the first of ``support.paths``. ``"straight"`` runs along the probe line
        ``process.probe_y_mm`` over the part's length; ``"rectangle"``/``"circle"`` are the
        thesis's (§4.3.4.2). [-]
    spacing_mm : float
        Resampling spacing of a polyline. [mm]
    """
    from stiffness.paths import ToolPath, available_paths, path_by_name, polyline_path

    if entry is None:
        entry = part.support.paths[0]
    if isinstance(entry, ToolPath):
        return entry
    if isinstance(entry, str) and entry in available_paths():
        return _straight(part, spacing_mm) if entry == "straight" else path_by_name(entry, spacing_mm)
    if str(entry).lower().endswith(".csv"):
        frame = _read_csv(entry, ("x_mm", "y_mm"), "path")
        if len(frame) < 2:
            raise InputFileError(f"path {entry}: a path needs at least two points")
        return polyline_path(Path(entry).stem, frame.to_numpy(), spacing_mm)
    raise InvalidParameterError(f"path {entry!r}: neither a named path ({', '.join(available_paths())}) "
                                "nor a CSV polyline x_mm,y_mm")


def _check_on_wall(part, path, stiffness_N_per_mm=None) -> None:
    wall = part.wall_spec
    tol = 1e-9
    off = ((path.x_mm > tol) | (path.x_mm < -wall.length_mm - tol)
           | (path.y_mm > tol) | (path.y_mm < -wall.height_mm - tol))
    if off.any():
        i = int(np.flatnonzero(off)[0])
        raise InvalidParameterError(
            f"{part.label}: path {path.name!r} leaves the wall at point {i + 1} (x={path.x_mm[i]:g}, "
            f"y={path.y_mm[i]:g}) mm, s = {path.s_mm[i]:.1f} mm along it; the wall is x in "
            f"[{-wall.length_mm:g}, 0], y in [{-wall.height_mm:g}, 0] mm (workpiece frame)")
    if stiffness_N_per_mm is not None:
        bad = ~(np.isfinite(stiffness_N_per_mm) & (stiffness_N_per_mm > 0))
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise InvalidParameterError(
                f"{part.label}: path {path.name!r} touches a clamped edge ({', '.join(wall.clamped)}) at "
                f"(x={path.x_mm[i]:g}, y={path.y_mm[i]:g}) mm, where the map's stiffness is "
                f"{stiffness_N_per_mm[i]:g} N/mm: the loop cannot run there; keep the path off clamped edges")


# ----------------------------------------------------------------------------- position error

def part_position_error(part, entry, path):
    """The position-error profile along ``path``: a thesis case, a CSV, or none.

    Parameters
    ----------
    part : Part
        The part. [-]
    entry : None, int, str, pathlib.Path or pandas.DataFrame
        None = the first of ``measurements.position_error`` (no error if the part has
        none); 0/1/2 or ``"case0"``.. = the thesis's case (a function of the distance
        travelled, §4.3.3); a CSV ``x_mm,error_mm`` (or its frame) = interpolated at
        the path's x. [-]
    path : stiffness.paths.ToolPath
        The path. [-]

    Returns
    -------
    controllers.PositionErrorProfile or None

    Raises
    ------
    InvalidParameterError
        The CSV's x range does not cover the path's.
    """
    import pandas as pd

    from controllers.position_error import PositionErrorProfile, available_cases, position_error_case

    if entry is None:
        if not part.measurements.position_error:
            return None
        entry = part.measurements.position_error[0]
    if isinstance(entry, (int, np.integer)) and not isinstance(entry, bool):
        return position_error_case(int(entry))
    cases = {f"case{c}": c for c in available_cases()}
    if isinstance(entry, str) and entry in cases:
        return position_error_case(cases[entry])
    if isinstance(entry, pd.DataFrame):
        frame, name, source = entry, "position_error", "position-error table"
    elif str(entry).lower().endswith(".csv"):
        if isinstance(entry, Path) and f"position_error:{entry}" in part.measurements.tables:
            frame = part.position_error(entry)
        else:
            frame = _read_csv(entry, ("x_mm", "error_mm"), "position error")
        name, source = Path(entry).stem, str(entry)
    else:
        raise InvalidParameterError(f"position error {entry!r}: neither a thesis case "
                                    f"({', '.join(cases)}) nor a CSV x_mm,error_mm")
    x = np.asarray(frame["x_mm"], dtype=float)
    e = np.asarray(frame["error_mm"], dtype=float)
    order = np.argsort(x)
    x, e = x[order], e[order]
    lo, hi = float(path.x_mm.min()), float(path.x_mm.max())
    tol = 1e-9
    if x.size < 1 or lo < x[0] - tol or hi > x[-1] + tol:
        covered = f"x in [{x[0]:g}, {x[-1]:g}] mm" if x.size else "nothing"
        raise InvalidParameterError(
            f"{part.label}: position error {source} covers {covered}, the path {path.name!r} runs over "
            f"x in [{lo:g}, {hi:g}] mm: give the error over the whole path (no extrapolation)")
    along = np.interp(path.x_mm, x, e) if x.size > 1 else np.full(path.x_mm.shape, e[0])
    return PositionErrorProfile(name=name, s_mm=np.asarray(path.s_mm), error_mm=along, reconstructed=False,
                                source=f"{source}, interpolated at the path's x")


# ----------------------------------------------------------------------------- one prepared pass

@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class PartPass:
    """Everything one pass on a part needs, checked: process, map, path, error, limit."""

    part: object
    operation: str
    process: object
    stiffness_map: object
    stiffness_model: str
    path: object
    position_error: object
    stiffness_N_per_mm: np.ndarray
    force_limit_N: float | None
    contact_force_needed_N: float
    inputs: dict = field(default_factory=dict)

    @property
    def stiffness_range_N_per_mm(self) -> tuple[float, float]:
        return float(self.stiffness_N_per_mm.min()), float(self.stiffness_N_per_mm.max())


def prepare_pass(part, *, path=None, position_error=None, safe: bool = True, force_limit_N: float | None = None,
                 operation: str | None = None, settings=None, model: str | None = None,
                 solid_options=None) -> PartPass:
    """Build and check the inputs of a pass on ``part`` (module docstring); refuse what cannot run.

    ``safe`` (default, issue 20 §3) uses ``support.force_limit_N``; ``force_limit_N`` [N] overrides it
    (and implies safe mode); ``safe=False`` lifts the limit (CLI ``--no-limit``). ``model`` and
    ``solid_options``: the stiffness model (:func:`part_stiffness_map`).
    """
    from controllers.config import SimulationSettings

    settings = SimulationSettings() if settings is None else settings
    operation = part_operation(part, operation)
    tool_path = part_path(part, path)
    _check_on_wall(part, tool_path)
    smap, model = part_stiffness_map(part, tool_path.name if isinstance(path, str) or path is None else "csv",
                                     model, solid_options)
    k = np.asarray(smap.stiffness_N_per_mm(tool_path.x_mm, tool_path.y_mm), dtype=float)
    _check_on_wall(part, tool_path, k)
    error = part_position_error(part, position_error, tool_path)
    process = _process(part, operation)
    limit = force_limit_N if force_limit_N is not None else (part.support.force_limit_N if safe else None)
    if limit is not None and not (math.isfinite(limit) and limit > 0):
        raise InvalidParameterError(f"{part.label}: force limit must be > 0 N, got {limit!r}")
    needed = contact_force_needed_N(process, k, contact_stiffness_N_per_mm=part.support.contact_stiffness_N_per_mm,
                                    disc_height_mm=settings.disc_height_mm)
    if limit is not None and limit < needed:
        raise InvalidParameterError(
            f"{part.label}: force limit {limit:g} N is below the {needed:.1f} N the support needs to keep contact "
            f"over the pass (the {operation} cut's force falls {needed:.1f} N below its mean within a tooth "
            f"period; support.force_limit_N / --force-limit must be at least that)")
    inputs = {"part": part.label, "part_file": str(part.file), "operation": operation, "path": tool_path.name,
              "path_given": None if path is None else str(path), "path_length_mm": tool_path.length_mm,
              "model": "solid" if smap.name == "solid" else "plate", "stiffness_model": model,
              "position_error": "none" if error is None else error.label,
              "position_error_given": None if position_error is None else str(position_error),
              "force_limit_N": limit, "scenario": process.source}
    return PartPass(part=part, operation=operation, process=process, stiffness_map=smap, stiffness_model=model,
                    path=tool_path, position_error=error, stiffness_N_per_mm=k, force_limit_N=limit,
                    contact_force_needed_N=needed, inputs=inputs)


# ----------------------------------------------------------------------------- runs

@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class PartControlRun:
    """A controller run on a part and its unsupported baseline on the same pass."""

    prepared: PartPass
    result: object
    unsupported: object
    tuning: "PartTuning | None" = None
    gains_origin: str | None = None   #: "part file", "given"; None: tuned or the thesis's
    estimate: str = "mean"            #: what the planner knows of the position error

    @property
    def improvement_pct(self) -> float:
        from controllers.runs import improvement_pct

        return improvement_pct(float(self.result.surface_sle_mm.mean()),
                               float(self.unsupported.surface_sle_mm.mean()))

    def record(self) -> dict:
        """One ``--json`` record: the thesis run's shape (:func:`controllers.runs.pass_record`). [mm, N, s]"""
        from controllers.runs import pass_record

        p = self.prepared
        cut, tool = p.process.scenario.cut, p.process.tool
        return pass_record(self.result, self.unsupported, case=None, operation=p.operation,
                           path_length_mm=p.path.length_mm, stiffness_multiple=1.0,
                           radial_immersion_pct=100.0 * cut.radial_depth_mm / tool.diameter_mm,
                           position_error_estimate=self.estimate, force_limit_N=p.force_limit_N,
                           contact_force_needed_N=p.contact_force_needed_N,
                           gains_source=("tuned" if self.tuning is not None else self.gains_origin
                                         or "thesis Eq 4.1/4.2"), stiffness_model=p.stiffness_model)

    def payload(self) -> dict:
        """``{"results": [record], "warnings", "inputs", "gains", "contact", "step", "step_metrics"}``: the
        document of the thesis run (``thinwall control --json``)."""
        from controllers.runs import pass_details

        return {"results": [self.record()], "warnings": _warnings([self]), "inputs": dict(self.prepared.inputs),
                **pass_details(self.result)}

    def to_text(self) -> str:
        """What ``thinwall control --part`` prints."""
        r = self.record()
        p = self.prepared
        limit = f", force limit {r['force_limit_N']:g} N" if r["force_limit_N"] else ""
        settle = (f"rise {r['rise_time_s']:.3g} s, settling {r['settling_time_s']:.3g} s"
                  if math.isfinite(r["settling_time_s"]) else "no feedback")
        lines = [f"part {p.inputs['part']}: controller {r['controller']} ({r['operation']} milling), path "
                 f"{r['path']} ({r['path_length_mm']:.1f} mm), position error {r['position_error']}{limit}",
                 f"  stiffness           {r['stiffness_model']}: {r['min_stiffness_N_per_mm']:.0f}.."
                 f"{r['max_stiffness_N_per_mm']:.0f} N/mm along the path",
                 f"  mean SLE            {r['mean_sle_mm']:.4e} mm (unsupported {r['unsupported_mean_sle_mm']:.4e} mm, "
                 f"improvement {r['improvement_pct']:.1f} %)",
                 f"  RMS / max |SLE|     {r['rms_sle_mm']:.4e} / {r['max_abs_sle_mm']:.4e} mm",
                 f"  support force       mean {r['mean_support_force_N']:.1f} N, max {r['max_support_force_N']:.1f} N "
                 f"(contact needs >= {r['contact_force_needed_N']:.1f} N)",
                 f"  step response       {settle}" + (f" (gains {r['gains_source']})" if r["gains_source"] else ""),
                 f"  contact lost        {r['contact_lost']}"]
        lines += [f"  warning: {w}" for w in _warnings([self])]
        lines += [f"  note: {n}" for n in r["notes"]]
        return "\n".join(lines)


def _warnings(runs) -> list[str]:
    out = []
    for run in runs:
        cal = getattr(run.prepared.stiffness_map, "solid_calibration", None)   # the solid's fit to the probes
        out += [f"solid calibration: {w}" for w in (cal.warnings if cal is not None else ())
                if f"solid calibration: {w}" not in out]
        # what ends the contact this controller relies on (the contact report's rule: the peripheral
        # force is 0 between teeth for every controller, but only FMM depends on it), and the tool
        # leaving the cut
        contact = run.result.contact
        counted = {"support_force_zero", "tool_out_of_cut"} | (
            {"cutting_force_zero"} if contact.relies_on_cutting_force else set())
        for event in (e for e in contact.events if contact.supported and e.kind in counted):
            line = (f"{run.result.controller} on {run.prepared.path.name}: {event.kind} first at "
                    f"x = {event.first_x_mm:.1f} mm, y = {event.first_y_mm:.1f} mm ({event.description})")
            if line not in out:
                out.append(line)
        if not run.result.converged:
            out.append(f"{run.result.controller} on {run.prepared.path.name}: the loop did not converge")
    return out


def _config(controller: str, prepared: PartPass, *, gains=None, target_force_N=None, estimate="mean",
            reference_stiffness_N_per_mm=None):
    from controllers.config import ControllerConfig
    from controllers.registry import controller_spec

    spec = controller_spec(controller)
    if spec.scheduled and reference_stiffness_N_per_mm is None and not _is_thesis(prepared.part):
        # the thesis's k_ref is the thesis wall's; on a part: its stiffness at the path start
        reference_stiffness_N_per_mm = float(prepared.stiffness_N_per_mm[0])
    return ControllerConfig(controller=controller, gains=gains if spec.has_feedback else None,
                            target_force_N=target_force_N, force_limit_N=prepared.force_limit_N,
                            position_error_estimate=estimate,
                            reference_stiffness_N_per_mm=reference_stiffness_N_per_mm if spec.scheduled else None)


def _simulate(prepared: PartPass, config, settings):
    from controllers.loop import simulate_pass

    return simulate_pass(prepared.process, prepared.stiffness_map, prepared.path,
                         position_error=prepared.position_error, controller=config, settings=settings)


def part_gains(part, controller: str):
    """The part file's ``[support] gains`` for ``controller`` as ``PIDGains`` (None: not given there).

    Checked like ``thinwall control --kp/--ki/--kd``: the signs must suit the controller's plant.
    """
    from controllers.pid import PIDGains, check_gain_signs
    from controllers.registry import SIGNALS, controller_spec

    entry = next((g for g in part.support.gains if g[0] == controller), None)
    if entry is None:
        return None
    _, kp, ki, kd = entry
    unit, plant_sign, plant = SIGNALS[controller_spec(controller).signal]
    gains = PIDGains(kp=kp, ki=ki, kd=kd, input_unit=unit)
    try:
        check_gain_signs(gains, plant_sign, controller=controller, plant=plant)
    except InvalidParameterError as exc:
        raise InvalidParameterError(f"{part.label}: support.gains.{controller}: {exc}") from None
    return gains


def _run(prepared: PartPass, controller: str, settings, *, gains=None, target_force_N=None, estimate="mean",
         baseline=None) -> PartControlRun:
    from controllers.config import ControllerConfig

    tuning = None
    reference = None
    origin = None if gains is None or isinstance(gains, str) else "given"
    if gains is None:
        gains = part_gains(prepared.part, controller)
        origin = "part file support.gains" if gains is not None else None
    if isinstance(gains, str):
        if gains != "tuned":
            raise InvalidParameterError(f"gains must be PIDGains, None (thesis) or 'tuned', got {gains!r}")
        tuning = _tune(prepared, controller, 0.1, settings)
        gains, reference = tuning.gains, tuning.reference_stiffness_N_per_mm
    config = _config(controller, prepared, gains=gains, target_force_N=target_force_N, estimate=estimate,
                     reference_stiffness_N_per_mm=reference)
    result = _simulate(prepared, config, settings)
    if baseline is None:
        baseline = result if controller == "none" else _simulate(prepared, ControllerConfig(controller="none"),
                                                                 settings)
    return PartControlRun(prepared=prepared, result=result, unsupported=baseline, tuning=tuning,
                          gains_origin=origin, estimate=estimate)


def run_controller_for_part(part, controller: str = "none", *, path=None, position_error=None, safe: bool = True,
                            force_limit_N: float | None = None, gains=None, target_force_N: float | None = None,
                            operation: str | None = None, position_error_estimate: str = "mean",
                            settings=None, model: str | None = None, solid_options=None) -> PartControlRun:
    """Run one controller on one path of ``part`` and the unsupported baseline on the same pass.

    Parameters
    ----------
    part : Part
        From :func:`thinwall.parts.resolve_part`. [-]
    controller : str
        A name of :func:`controllers.available_controllers`. [-]
    path, position_error
        See :func:`part_path` and :func:`part_position_error` (None: the part's first). [-]
    safe : bool
        Limit the support force to ``support.force_limit_N`` (default; False lifts it). [-]
    force_limit_N : float or None
        Another limit (implies safe mode). [N]
    gains : PIDGains, "tuned" or None
        None = the thesis's Eq 4.1/4.2; "tuned" = :func:`tune_for_part` for a 0.1 s settling time. [-]
    target_force_N : float or None
        FCM set-point (None = 120 N). [N]
    operation : {"face", "peripheral"} or None
        None = :func:`part_operation`. [-]
    position_error_estimate : {"exact", "mean", "none"}
        What the planner knows of the error. [-]
    settings : controllers.SimulationSettings or None
        Numerics. [-]
    model, solid_options
        The stiffness model (:func:`part_stiffness_map`; None = the plate, the fast default). [-]
    """
    from controllers.config import SimulationSettings

    settings = SimulationSettings() if settings is None else settings
    prepared = prepare_pass(part, path=path, position_error=position_error, safe=safe, force_limit_N=force_limit_N,
                            operation=operation, settings=settings, model=model, solid_options=solid_options)
    return _run(prepared, controller, settings, gains=gains, target_force_N=target_force_N,
                estimate=position_error_estimate)


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class PartSweep:
    """Controllers x paths on a part: the runs, their records and a text table."""

    runs: tuple
    inputs: dict

    def records(self) -> list[dict]:
        return [run.record() for run in self.runs]

    def payload(self) -> dict:
        from controllers.runs import STEP_METRICS

        return {"results": self.records(), "warnings": _warnings(self.runs), "inputs": dict(self.inputs),
                "step_metrics": dict(STEP_METRICS)}

    def to_text(self) -> str:
        # fits a 100-column terminal; "-" where a value does not exist (no feedback: no settling time)
        head = (f"{'controller':<10} {'path':<12} {'SLE [mm]':>10} {'unsup.[mm]':>10} {'impr.[%]':>8} "
                f"{'Fs mean[N]':>10} {'Fs max[N]':>9} {'settle[s]':>9} {'contact':>8}")
        lines = [head, "-" * len(head)]
        for r in self.records():
            settle = "-" if not math.isfinite(r["settling_time_s"]) else f"{r['settling_time_s']:.3g}"
            lines.append(f"{r['controller']:<10} {r['path'][:12]:<12} {r['mean_sle_mm']:>10.3e} "
                         f"{r['unsupported_mean_sle_mm']:>10.3e} {r['improvement_pct']:>8.1f} "
                         f"{r['mean_support_force_N']:>10.1f} {r['max_support_force_N']:>9.1f} {settle:>9} "
                         f"{'lost' if r['contact_lost'] else 'kept':>8}")
        return "\n".join(lines)


def sweep_for_part(part, controllers=DEFAULT_SWEEP_CONTROLLERS, paths=None, *, position_error=None,
                   safe: bool = True, force_limit_N: float | None = None, gains=None, operation: str | None = None,
                   settings=None, progress=None, model: str | None = None, solid_options=None) -> PartSweep:
    """Every controller on every path of ``part`` (default: ``support.paths``), one baseline per path.

    ``progress`` (callable taking a label) is called after each run. Other parameters as
    :func:`run_controller_for_part`.
    """
    from controllers.config import SimulationSettings
    from controllers.registry import controller_spec

    settings = SimulationSettings() if settings is None else settings
    for name in controllers:
        controller_spec(name)
    paths = list(part.support.paths) if paths is None else list(paths)
    prepared = [prepare_pass(part, path=p, position_error=position_error, safe=safe, force_limit_N=force_limit_N,
                             operation=operation, settings=settings, model=model, solid_options=solid_options)
                for p in paths]   # refuse before any run
    runs = []
    for prep in prepared:
        baseline = None
        for name in controllers:
            run = _run(prep, name, settings, gains=None if controller_spec(name).signal is None else gains,
                       baseline=baseline)
            baseline = run.unsupported
            runs.append(run)
            if progress is not None:
                progress(f"{name} on {prep.path.name}")
    inputs = {**prepared[0].inputs, "paths": [p.path.name for p in prepared], "controllers": list(controllers)}
    inputs.pop("path", None)
    inputs.pop("path_length_mm", None)
    return PartSweep(runs=tuple(runs), inputs=inputs)


# ----------------------------------------------------------------------------- tuning

@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class PartTuning:
    """A PI design meeting a settling time over the part's stiffness range along a path.

    ``checks`` holds, for stiffnesses spanning the range, the design step metrics with the
    tuned gains: records of stiffness_N_per_mm, plant_gain, rise_time_s, settling_time_s,
    overshoot_pct, stable.
    """

    controller: str
    gains: object
    tuning: object
    settling_target_s: float
    stiffness_range_N_per_mm: tuple[float, float]
    force_slope_N_per_mm: float
    reference_stiffness_N_per_mm: float | None
    checks: tuple
    inputs: dict

    @property
    def worst_settling_time_s(self) -> float:
        return max(c["settling_time_s"] for c in self.checks)

    def record(self) -> dict:
        lo, hi = self.stiffness_range_N_per_mm
        return {"controller": self.controller, "kp": self.gains.kp, "ki_per_s": self.gains.ki, "kd_s": self.gains.kd,
                "gain_input_unit": self.gains.input_unit, "gain_output_unit": self.gains.output_unit,
                "settling_target_s": self.settling_target_s, "worst_settling_time_s": self.worst_settling_time_s,
                "min_stiffness_N_per_mm": lo, "max_stiffness_N_per_mm": hi,
                "force_slope_N_per_mm": self.force_slope_N_per_mm,
                "reference_stiffness_N_per_mm": self.reference_stiffness_N_per_mm,
                "ki_band_at_min_stiffness_per_s": list(self.tuning.ki_band), "checks": list(self.checks)}

    def payload(self) -> dict:
        return {"results": [self.record()], "warnings": [], "inputs": dict(self.inputs)}

    def to_text(self) -> str:
        """What ``thinwall control tune --part`` prints."""
        lo, hi = self.stiffness_range_N_per_mm
        g = self.gains
        lines = [f"part {self.inputs['part']}: {self.controller} PI for a {self.settling_target_s:g} s settling time "
                 f"over k = {lo:.0f}..{hi:.0f} N/mm along path {self.inputs['path']}",
                 f"  gains               Kp = {g.kp:.6g} {g.output_unit}/{g.input_unit}, Ki = {g.ki:.6g} "
                 f"{g.output_unit}/({g.input_unit} s), Kd = {g.kd:g}"
                 + (f", k_ref = {self.reference_stiffness_N_per_mm:.0f} N/mm" if self.reference_stiffness_N_per_mm
                    else ""),
                 f"  {'k [N/mm]':>10} {'plant gain':>12} {'rise [s]':>9} {'settling [s]':>12} {'overshoot [%]':>13}"]
        for c in self.checks:
            lines.append(f"  {c['stiffness_N_per_mm']:>10.0f} {c['plant_gain']:>12.5g} {c['rise_time_s']:>9.3g} "
                         f"{c['settling_time_s']:>12.3g} {c['overshoot_pct']:>13.1f}")
        return "\n".join(lines)


def _plant_gains(spec, k: np.ndarray, slope: float, reference: float | None) -> np.ndarray:
    from controllers.metrics import plant_gain

    g = np.array([plant_gain(spec.signal, float(ki), slope) for ki in k])
    return g * (reference / k) if spec.scheduled else g


def _tune(prepared: PartPass, controller: str, settling_s: float, settings) -> PartTuning:
    from controllers.loop import design_force_slope, pass_forces
    from controllers.metrics import step_metrics
    from controllers.pid import DiscretePID, PIDGains
    from controllers.registry import SIGNALS, controller_spec
    from controllers.tuning import tune_pi

    spec = controller_spec(controller)
    if not spec.has_feedback:
        raise InvalidParameterError(f"tune: controller {controller!r} has no feedback loop to tune")
    k_lo, k_hi = prepared.stiffness_range_N_per_mm
    # the loop's own linearisation (its force table over this pass's position error, the peak-force
    # slope for the SLE in peripheral milling): the design the run reports is the one tuned here
    error = prepared.position_error
    delta = np.zeros(1) if error is None else error.at(prepared.path.s_mm)
    slope = design_force_slope(pass_forces(prepared.process, delta, settings), spec.signal)
    reference = k_lo if spec.scheduled else None
    k = np.geomspace(k_lo, k_hi, _RANGE_CHECK_POINTS) if k_hi > k_lo else np.array([k_lo])
    gains_at = _plant_gains(spec, k, slope, reference)
    slowest = gains_at[int(np.argmin(np.abs(gains_at)))]   # settling falls with |loop gain|: tune the slowest
    unit = SIGNALS[spec.signal][0]
    tuned = tune_pi(float(slowest), settling_time_s=settling_s, period_s=settings.period_s,
                    integrator=settings.integrator, delay_periods=settings.feedback_delay_periods, input_unit=unit)
    # the middle of the band of gains that settle in the target at the slow end, not its lower edge:
    # at the edge a change of the force slope in the 6th digit (another force-table range) flips the
    # quantised settling time by a period
    lo_band, hi_band = sorted(abs(v) for v in tuned.ki_band)
    ki = math.copysign(math.sqrt(lo_band * hi_band), tuned.gains.ki)
    gains = PIDGains(kp=tuned.kp_ratio * ki * settings.period_s, ki=ki, input_unit=unit, output_unit="mm")
    pid = DiscretePID(gains=gains, period_s=settings.period_s, integrator=settings.integrator)
    checks = []
    for ki, gi in zip(k, gains_at):
        m = step_metrics(pid, float(gi), delay_periods=settings.feedback_delay_periods)
        checks.append({"stiffness_N_per_mm": float(ki), "plant_gain": float(gi), "rise_time_s": m.rise_time_s,
                       "settling_time_s": m.settling_time_s, "overshoot_pct": m.overshoot_pct, "stable": m.stable})
    failed = [c for c in checks if not (c["stable"] and c["settling_time_s"] <= settling_s + 1e-9)]
    if failed:
        c = failed[0]
        what = "is unstable" if not c["stable"] else f"settles in {c['settling_time_s']:.3g} s"
        hint = ("; a gain-scheduled loop (fmm-gs) keeps the loop gain constant" if spec.signal != "thickness_error"
                and not spec.scheduled else "")
        raise FitError(
            f"{prepared.part.label}: no fixed {controller} PI gain settles within {settling_s:g} s over the "
            f"stiffness {k_lo:.0f}..{k_hi:.0f} N/mm along path {prepared.path.name!r} (plant gain "
            f"{abs(gains_at).min():.4g}..{abs(gains_at).max():.4g}): the gain tuned at the slowest end "
            f"(Ki = {gains.ki:.4g}) {what} at k = {c['stiffness_N_per_mm']:.0f} N/mm{hint}")
    inputs = {**prepared.inputs, "settling_target_s": settling_s, "period_s": settings.period_s,
              "integrator": settings.integrator, "kp_ratio": tuned.kp_ratio}
    return PartTuning(controller=controller, gains=gains, tuning=tuned, settling_target_s=settling_s,
                      stiffness_range_N_per_mm=(k_lo, k_hi), force_slope_N_per_mm=float(slope),
                      reference_stiffness_N_per_mm=reference, checks=tuple(checks), inputs=inputs)


def tune_for_part(part, controller: str, settling_s: float = 0.1, *, path=None, position_error=None,
                  operation: str | None = None, settings=None, model: str | None = None,
                  solid_options=None) -> PartTuning:
    """Tune a PI loop for a 2 % settling time over the part's stiffness range along a path.

    Reuses :func:`controllers.tuning.tune_pi` (Kp = Ki T / 2, the design rule of Eq 4.1/4.2):
    tunes at the end of the range where the loop is slowest (smallest |plant gain|), takes the
    geometric middle of the band of Ki that settle in the target there, then checks the design
    step response at stiffnesses spanning min..max of the map along the path. For a
    gain-scheduled controller the reference stiffness is the range's minimum.
    ``path``, ``position_error``, ``operation`` as :func:`run_controller_for_part` (the error
    sets the force table the loop linearises on).

    Raises
    ------
    FitError
        No fixed gain meets the target over the whole range (the message says where it fails).
    InvalidParameterError
        A controller without feedback.
    """
    from controllers.config import SimulationSettings

    settings = SimulationSettings() if settings is None else settings
    if not (isinstance(settling_s, (int, float)) and math.isfinite(settling_s) and settling_s > 0):
        raise InvalidParameterError(f"settling time must be > 0 s, got {settling_s!r}")
    prepared = prepare_pass(part, path=path, position_error=position_error, operation=operation, settings=settings,
                            model=model, solid_options=solid_options)
    return _tune(prepared, controller, float(settling_s), settings)
