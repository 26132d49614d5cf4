"""SLE on a part (issue 10 §2): the part's map, FRFs, process and measured form errors.

:func:`sle_inputs_for_part` builds the :class:`sle_models.SLECase` every model
runs on, with the input uncertainty of its intervals and the options the
identified models need:

- static stiffness: the plate calibrated to the part's own probe points
  (``stiffness.calibrated_map``); without probe points, the nominal plate; with
  ``model="solid"`` the part's 3-D solid (``thinwall.pipelines.control.part_stiffness_map``),
  modulus fitted to the probe points where it has them (the plate is refused for a part with
  [geometry]);
- FRFs: the part's measured tap tests, each fitted (``stiffness.fit_modal``,
  one mode count for all points), interpolated between the tapped points
  along the probe line (``stiffness.interpolate_modal``, nearest tapped point
  outside their span), each keeping its *own* static limit H(0) (issue 9 §3);
  inline single modes likewise; without FRFs, the plate's FE modes with the
  part's modal damping ratio, scaled to the static map;
- scenario: the part's ``[process]`` (tool, cut, coefficients from the JSON of
  ``thinwall fit --out`` or inline) and the probe line ``probe_y_mm``;
- intervals: the coefficients' 95 % intervals where the coefficients JSON
  carries ``ci95``; the map's calibration uncertainty; +-10 % on every natural
  frequency;
- NPM/NPM-m: identification force F_id = the scenario's peak nominal normal
  force (the thesis used its measured maximum, 467 N; a part has no measured
  cutting force).

The thesis part keeps today's inputs exactly (:func:`sle_models.thesis_case`:
the parabola through D.2 Table 1 and the FE plate FRFs scaled to it, F_id =
467 N), so its numbers are those of ``thinwall sle``.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np

from thinwall_base.errors import InputFileError, InvalidParameterError

__all__ = ["PartSLEInputs", "sle_inputs_for_part", "predict_for_part", "sweep_for_part", "benchmark_part",
           "inputs_record", "prediction_payload", "sweep_payload", "benchmark_payload", "benchmark_lines",
           "coefficient_halfwidths", "part_frfs"]

#: Positions of a prediction when the part has no measured SLE: every this many mm along the wall. [mm]
DEFAULT_STEP_MM = 5.0


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class PartSLEInputs:
    """What every SLE model of a part runs on.

    Attributes
    ----------
    part : Part
    case : sle_models.SLECase
        Map, FRFs, scenario, probe line, measured SLE (if any), positions. [-]
    uncertainty : sle_models.intervals.InputUncertainty
        Input uncertainty of the physics models' intervals. [-]
    options : Mapping
        Model name -> options the part implies (F_id of NPM/NPM-m). [-]
    notes : tuple of str
        What was used for each input, one line each (for ``--json`` "inputs"). [-]
    warnings : tuple of str
        What is doubtful (extrapolated FRFs, a missing input). [-]
    """

    part: object
    case: object
    uncertainty: object
    options: Mapping[str, Mapping] = field(default_factory=dict)
    notes: tuple[str, ...] = ()
    warnings: tuple[str, ...] = ()
    stiffness_model: str = "plate"
    solid_options: object = None

    def model_options(self, model: str, extra: Mapping | None = None) -> dict:
        """The part's options for ``model`` updated with ``extra`` (the user's)."""
        return {**dict(self.options.get(model, {})), **dict(extra or {})}


def coefficient_halfwidths(part) -> tuple[dict, str]:
    """95 % half-widths of the part's cutting coefficients from its ``thinwall fit --out`` JSON.

    Returns
    -------
    halfwidth : dict
        CuttingCoefficients field name (ktc, ...) -> half-width [N/mm^2, N/mm];
        empty when the coefficients are inline or the JSON has no ``ci95``.
    text : str
    """
    path = part.process.coefficients
    if path is None:
        return {}, ("coefficients inline or from the scenario: no intervals" if part.process.inline_coefficients
                    else "coefficients from the scenario: no intervals")
    doc = json.loads(path.read_text(encoding="utf-8"))
    groups = doc["results"]   # thinwall fit --out: one record per group, "Ktc_ci95_N_per_mm2": [low, high]
    chosen = next(g for g in groups if part.process.group is None or str(g.get("group")) == part.process.group)
    out = {}
    for key, bounds in chosen.items():
        if "_ci95_" not in key or not isinstance(bounds, list):
            continue
        low, high = (float(b) if b is not None else float("nan") for b in bounds)
        if np.isfinite(low) and np.isfinite(high):
            out[key.split("_")[0].lower()] = 0.5 * (high - low)
    return out, (f"coefficient 95 % intervals from {path} group {chosen.get('group')}: {', '.join(sorted(out))}"
                 if out else f"{path}: no finite ci95 intervals")


def part_frfs(part, x_mm, y_mm: float, stiffness_map, wall) -> tuple[tuple, str, list[str]]:
    """The part's FRF at every position (module doc): measured, inline modes, else FE (the solid's
    own modes when ``stiffness_map`` is the solid, else the plate's).

    Returns
    -------
    frfs : tuple of ModalFRF
    text : str
        Where they come from.
    warnings : list of str
    """
    import stiffness
    from sle_models.frfs import fe_wall_frfs

    meas = part.measurements
    warnings_: list[str] = []
    if meas.frf is None and not meas.modes:
        solid = getattr(stiffness_map, "name", "") == "solid"
        fe = stiffness_map if solid else stiffness.build_map("plate", wall=wall, thickness=part.thickness_field())
        frfs = fe_wall_frfs(x_mm, y_mm, fe_model=fe, scale_to=stiffness_map)
        return frfs, (f"FE {'solid' if solid else 'plate'} modes with modal damping {wall.damping_ratio:g} "
                      "(material.damping_ratio), scaled to the static map (no measured FRFs)"), warnings_
    taps = part.frf_measurements()
    if meas.modes:
        modal = [t.frf for t in taps]
        text = f"{len(modal)} inline single mode(s) (measurements.modes), own H(0)"
    else:
        fits = [stiffness.fit_modal(t.frf) for t in taps]
        counts = {f.modes.natural_frequency_Hz.size for f in fits}
        if len(counts) > 1:  # interpolation pairs mode r with mode r: one count for every point
            fits = [stiffness.fit_modal(t.frf, n_modes=min(counts)) for t in taps]
        for t, f in zip(taps, fits):
            warnings_ += [f"{t.source}: {w}" for w in f.warnings]
        modal = [dataclasses.replace(f.modes, x_mm=t.x_mm, y_mm=t.y_mm) for t, f in zip(taps, fits)]
        text = (f"{len(modal)} measured FRF(s) fitted with {modal[0].natural_frequency_Hz.size} mode(s) "
                f"(errors {', '.join(f'{f.error:.3f}' for f in fits)}), interpolated along the line, own H(0)")
    if len(modal) == 1:
        one = dataclasses.replace(modal[0], x_mm=float("nan"), y_mm=float("nan"))
        warnings_.append(f"one FRF ({taps[0].source}) used at every position")
        return tuple(one for _ in np.asarray(x_mm)), text, warnings_
    from stiffness.modal_interp import static_limit_warning

    for t, m in zip(taps, modal):  # a unit slip in an FRF file shows as H(0) far off the map's 1/k
        w = static_limit_warning(m, float(stiffness_map.stiffness_N_per_mm(t.x_mm, t.y_mm)), t.source)
        if w:
            warnings_.append(w)
    taps_x = np.array([m.x_mm for m in modal])
    xq = np.asarray(x_mm, dtype=float)
    outside = (xq < taps_x.min()) | (xq > taps_x.max())
    if np.any(outside):
        gap = np.where(xq < taps_x.min(), taps_x.min() - xq, xq - taps_x.max())[outside]
        far = int(np.argmax(gap))
        xf = xq[outside][far]
        near = taps_x.min() if xf < taps_x.min() else taps_x.max()
        warnings_.append(f"FRFs at {int(outside.sum())} position(s) outside the tapped span "
                         f"{taps_x.min():g}..{taps_x.max():g} mm use the nearest tapped point's FRF, up to "
                         f"{gap.max():.0f} mm away (x = {xf:g} mm takes the FRF at {near:g} mm); tap closer "
                         "to the ends for the frequency-domain models there")
    import warnings as _w

    with _w.catch_warnings():
        _w.simplefilter("ignore")  # the extrapolation is reported once, above
        frfs = tuple(stiffness.interpolate_modal(modal, float(x), _tap_line_y(modal, y_mm), extrapolate=True)
                     for x in np.asarray(x_mm))
    return frfs, text, warnings_


def _tap_line_y(modal, y_mm: float) -> float:
    """Taps on one line are interpolated along it: query on that line (the probe line if they are on it)."""
    ys = np.array([m.y_mm for m in modal])
    return float(ys[0]) if np.ptp(ys) == 0 else float(y_mm)


def _part_map(part, wall, model=None, solid_options=None):
    import stiffness

    from thinwall.pipelines.solid import choose_model

    chosen, why = choose_model(part, model)   # refuses the plate for a part with [geometry]
    if chosen == "solid":
        from thinwall.pipelines.control import part_stiffness_map

        return part_stiffness_map(part, model="solid", solid_options=solid_options)
    if part.measurements.stiffness is None:
        return stiffness.build_map("plate", wall=wall, thickness=part.thickness_field()), \
            f"nominal plate (no probe points in the part); {why}"
    inputs = part.calibration_inputs()
    smap = stiffness.calibrated_map(wall, thickness=inputs["thickness"],
                                    points=(inputs["x_mm"], inputs["y_mm"], inputs["stiffness_N_per_mm"]))
    cal = smap.calibration
    return smap, (f"plate calibrated to {cal.x_mm.size} probe points ({', '.join(cal.free)}; "
                  f"chi2/dof = {cal.chi_square:.2f}/{cal.degrees_of_freedom}); {why}")


def _measured(part):
    from sle_models.prediction import MeasuredSLE

    if part.measurements.sle is None:
        return None
    frame = part.measured_sle()
    y = part.process.probe_y_mm
    if "y_mm" in frame.columns:
        lines = np.unique(frame["y_mm"].to_numpy(dtype=float))
        if lines.size > 1 or not np.isclose(lines[0], y):
            raise InvalidParameterError(
                f"{part.label}: measurements.sle: rows on y_mm = {', '.join(f'{v:g}' for v in lines)} mm; the "
                f"SLE models score one line, process.probe_y_mm = {y:g} mm (split the table or set probe_y_mm)")
    return MeasuredSLE.from_frame(frame, source=str(part.measurements.sle))


def sle_inputs_for_part(part, *, x_mm: Sequence[float] | None = None, need_frf: bool = True,
                        model: str | None = None, solid_options=None) -> PartSLEInputs:
    """The SLE inputs of a part (module doc).

    Parameters
    ----------
    part : Part or str
        A part (``thinwall.parts.resolve_part``) or its name/file. [-]
    x_mm : sequence of float, optional
        Positions; default the measured SLE positions, else every
        ``DEFAULT_STEP_MM`` along the wall. [mm]
    need_frf : bool
        Build the FRFs (frequency, hybrid); False skips the modal fits. [-]
    model : {None, "plate", "solid"}
        The stiffness model (``thinwall.pipelines.control.part_stiffness_map``): None or plate the
        calibrated plate (refused for a part with [geometry]), solid the part's 3-D solid, whose
        modes also give the FRFs where the part has no tap tests. [-]
    solid_options : thinwall.pipelines.solid.SolidOptions, optional

    Returns
    -------
    PartSLEInputs

    Raises
    ------
    InputFileError
        The part has no ``process.scenario``.
    InvalidParameterError
        Measured SLE on another line than ``process.probe_y_mm``.
    """
    from sle_models import SLECase
    from sle_models.intervals import InputUncertainty, map_relative_halfwidth
    from sle_models.static import static
    from thinwall.parts import resolve_part

    part = resolve_part(part) if isinstance(part, str) else part
    y = part.process.probe_y_mm
    if part.shipped == "thesis" and model != "solid":
        return _thesis_inputs(part, x_mm, need_frf)
    if part.process.scenario is None:
        raise InputFileError(f"{part.label}: process.scenario: needed for the SLE models (tool and cut)")
    measured = _measured(part)
    wall = part.wall()  # its material.damping_ratio and fe_damping: one damping setting per part for every command
    smap, map_text = _part_map(part, wall, model, solid_options)
    if x_mm is not None:
        x = np.asarray(x_mm, dtype=float).reshape(-1)
    elif measured is not None:
        x = np.unique(measured.x_mm)
    else:
        x = np.arange(-wall.length_mm + DEFAULT_STEP_MM, 0.0, DEFAULT_STEP_MM)
    warnings_ = list(part.warnings)
    cal = getattr(smap, "solid_calibration", None)   # the solid's fit to the probe points
    warnings_ += [f"solid calibration: {w}" for w in (cal.warnings if cal is not None else ())]
    notes = [f"part: {part.label}", f"stiffness: {map_text}", f"probe line: y = {y:g} mm"]
    frf = None
    if need_frf:
        frf, frf_text, frf_warn = part_frfs(part, x, y, smap, wall)
        notes.append(f"frf: {frf_text}")
        warnings_ += frf_warn
    scenario = part.scenario()
    notes.append(f"scenario: {scenario.source}")
    case = SLECase(scenario=scenario, x_mm=x, y_mm=y, stiffness=smap, frf=frf, measured_sle=measured, wall=wall)
    halfwidths, coef_text = coefficient_halfwidths(part)
    rel, rel_text = map_relative_halfwidth(smap, x, y)
    notes += [f"intervals: {coef_text}; stiffness {rel_text}; natural frequencies +-10 %"]
    f_id = float(np.max(static(case, 0.0, generating_force="peak").peak_cutting_force_N))
    notes.append(f"npm/npm-m: identification force {f_id:.1f} N = peak nominal normal force of the scenario")
    if measured is not None:
        notes.append(f"measured SLE: {measured.source} ({measured.x_mm.size} rows, forces "
                     f"{', '.join(f'{v:g}' for v in measured.forces_N)} N)")
    return PartSLEInputs(part=part, case=case,
                         uncertainty=InputUncertainty(coefficient_halfwidth=halfwidths, source=coef_text),
                         options={"npm": {"identification_force_N": f_id}, "npm-m": {"identification_force_N": f_id}},
                         notes=tuple(notes), warnings=tuple(warnings_), stiffness_model=smap.name
                         if smap.name == "solid" else "plate", solid_options=solid_options)


def _thesis_inputs(part, x_mm, need_frf) -> PartSLEInputs:
    """Today's thesis inputs (sle_models.thesis_case), so the thesis part gives today's numbers."""
    from sle_models.intervals import InputUncertainty
    from sle_models.thesis import thesis_case

    case = thesis_case(x_mm, frf_source="plate" if need_frf else None, y_mm=part.process.probe_y_mm)
    notes = (f"part: {part.label}", "stiffness: parabola through D.2 Table 1 (stiffness.measured_map), as the thesis",
             "frf: FE plate modes (Rayleigh damping of App. B.4) scaled to the map (thesis tap tests not tabulated)",
             "scenario: scenario_peripheral (Table 3.4, coefficients Table 3.2: no intervals)",
             "npm/npm-m: identification force 467 N (D.2 3.2, Table 6.5)",
             f"measured SLE: {case.measured_sle.source}")
    return PartSLEInputs(part=part, case=case, uncertainty=InputUncertainty(source="thesis: no coefficient intervals"),
                         notes=notes, warnings=tuple(part.warnings), stiffness_model="measured")


def _inputs(part, need_frf: bool, x_mm=None, model=None, solid_options=None) -> PartSLEInputs:
    if isinstance(part, PartSLEInputs):
        return part
    return sle_inputs_for_part(part, x_mm=x_mm, need_frf=need_frf, model=model, solid_options=solid_options)


def _needs_frf(models) -> bool:
    from sle_models import sle_model_spec

    return any("frf" in sle_model_spec(m).requires for m in models)


def predict_for_part(part, model: str, support_force_N=0.0, *, x_mm=None, options: Mapping | None = None,
                     intervals: bool = True, label=None, model_stiffness: str | None = None, solid_options=None):
    """One model's SLE along the part's probe line, with its interval (labelled by its coverage).

    Parameters
    ----------
    part : Part, str or PartSLEInputs
    model : str
        A registered SLE model. [-]
    support_force_N : float or array_like
        Constant or one per position. [N]
    x_mm : array_like, optional
        Positions (default as :func:`sle_inputs_for_part`). [mm]
    options : mapping, optional
        Model options (override the part's). [-]
    intervals : bool
        Compute the interval (``sle_low_mm``, ``sle_high_mm``). [-]
    label : tuple, optional
        :func:`interval_calibration_for_part` of this model, if already known. [-]
    model_stiffness, solid_options
        The stiffness model (:func:`sle_inputs_for_part` ``model``), when ``part`` is not inputs yet. [-]

    Returns
    -------
    prediction : SLEPrediction
        ``interval`` starts with the label (what the interval may be called).
    inputs : PartSLEInputs
    """
    from sle_models import predict_sle
    from sle_models.intervals import predict_with_interval

    inputs = _inputs(part, _needs_frf([model]), x_mm, model_stiffness, solid_options)
    opts = inputs.model_options(model, options)
    if not intervals:
        return predict_sle(model, inputs.case, support_force_N, options=opts), inputs
    label, residuals = interval_calibration_for_part(inputs, model, options) if label is None else label
    pred = predict_with_interval(model, inputs.case, support_force_N, options=opts, uncertainty=inputs.uncertainty,
                                 residuals_mm=residuals)
    if pred.has_interval:
        pred = dataclasses.replace(pred, interval=f"{label}; {pred.interval}")
    return pred, inputs


def interval_calibration_for_part(inputs, model: str, options: Mapping | None = None, *, result=None):
    """The label of ``model``'s interval on the part and a physics model's calibration residuals.

    The label comes from the model's leave-one-support-force-out coverage on
    the part's measured table (:func:`sle_models.intervals.interval_label`:
    "95 %" only when >= 90 %); the residuals (measured - predicted, all
    measured points) calibrate a physics model's discrepancy band whatever the
    positions asked for.

    ``result``: a :func:`benchmark_part` result (with intervals) that scored ``model`` already.

    Returns
    -------
    label : str
    residuals_mm : ndarray or None
        None for an identified model or without a measured table. [mm]
    """
    from sle_models import sle_model_spec
    from sle_models.benchmark import MIN_FORCES_LEAVE_ONE_OUT

    measured = inputs.case.measured_sle
    if measured is None:
        return "coverage not measured (no measured SLE table)", None
    identified = "measured_sle" in sle_model_spec(model).requires
    if not np.all(np.isin(measured.x_mm, inputs.case.x_mm)):
        inputs = _inputs(inputs.part, _needs_frf([model]), None, inputs.stiffness_model, inputs.solid_options)
    validations = ["in-sample"] + (["leave-one-out"] if measured.forces_N.size >= MIN_FORCES_LEAVE_ONE_OUT else [])
    if result is None or result.interval_points is None or "in-sample" not in result.validations:
        result, _ = benchmark_part(inputs, models=[model], options={model: dict(options or {})},
                                   validations=validations, intervals="leave-one-out" in validations)
    label = (result.interval_label(model) if result.interval_points is not None
             and "leave-one-out" in result.validations
             else "coverage not measured (fewer than three support forces)")
    points = result.points[(result.points.validation == "in-sample") & (result.points.model == model)]
    residuals = None if identified else -points.error_mm.to_numpy()
    return label, residuals


def sweep_for_part(part, model: str, forces_N: Sequence[float], *, x_mm=None, options: Mapping | None = None,
                   intervals: bool = True, model_stiffness: str | None = None, solid_options=None):
    """Predictions at several constant support forces (one table, long format).

    Returns
    -------
    frame : DataFrame
        support_force_N, x_mm, sle_mm, sle_low_mm, sle_high_mm (NaN if unknown),
        stiffness_N_per_mm, cutting_force_N. [N, mm, N/mm]
    inputs : PartSLEInputs
    """
    import pandas as pd

    forces = np.asarray(forces_N, dtype=float).reshape(-1)
    if forces.size == 0:
        raise InvalidParameterError("sweep_for_part: no support forces given")
    inputs = _inputs(part, _needs_frf([model]), x_mm, model_stiffness, solid_options)
    label = interval_calibration_for_part(inputs, model, options) if intervals else None
    frames = []
    for force in forces:  # one model call per force, each vectorised over positions
        pred, _ = predict_for_part(inputs, model, float(force), options=options, intervals=intervals, label=label)
        frames.append(pd.DataFrame({"support_force_N": float(force), "x_mm": pred.x_mm, "sle_mm": pred.sle_mm,
                                    "sle_low_mm": pred.sle_low_mm, "sle_high_mm": pred.sle_high_mm,
                                    "stiffness_N_per_mm": pred.stiffness_N_per_mm,
                                    "cutting_force_N": pred.cutting_force_N}))
    return pd.concat(frames, ignore_index=True), inputs


def benchmark_part(part, *, models: Sequence[str] | None = None, options: Mapping[str, Mapping] | None = None,
                   intervals: bool = True, validations: Sequence[str] | None = None,
                   model_stiffness: str | None = None, solid_options=None):
    """Score every model against the part's measured SLE, in-sample and leave-one-support-force-out.

    With fewer than three measured support forces only in-sample scores are
    given and ``result.warnings`` says why.

    Returns
    -------
    result : sle_models.benchmark.BenchmarkResult
        ``result.coverage()`` with ``intervals``.
    inputs : PartSLEInputs

    Raises
    ------
    InputFileError
        The part has no ``measurements.sle``.
    """
    from sle_models import available_sle_models
    from sle_models.benchmark import run_benchmark

    models = list(models) if models is not None else available_sle_models()
    inputs = _inputs(part, _needs_frf(models), None, model_stiffness, solid_options)
    if inputs.case.measured_sle is None:
        raise InputFileError(f"{inputs.part.label}: measurements.sle: not given; the benchmark scores the models "
                             "against it (x_mm,support_force_N,sle_mm)")
    opts = {m: inputs.model_options(m, (options or {}).get(m)) for m in models}
    extra = {} if validations is None else {"validations": validations}
    result = run_benchmark(inputs.case, models=models, options={m: o for m, o in opts.items() if o},
                           intervals=intervals, uncertainty=inputs.uncertainty, **extra)
    return result, inputs


# ----------------------------------------------------------------------------- documents for the CLI

def inputs_record(inputs: PartSLEInputs) -> dict:
    """The ``"inputs"`` object of a ``--json`` document: the part (path as given) and what was used."""
    part = inputs.part
    return {"part": part.name, "part_file": str(part.file), "synthetic": bool(part.synthetic),
            "y_mm": float(inputs.case.y_mm), "stiffness_model": inputs.stiffness_model, "used": list(inputs.notes)}


def prediction_payload(prediction, inputs: PartSLEInputs) -> dict:
    """``thinwall sle predict --part P --json``: one record per position with the interval."""
    frame = prediction.to_frame()
    if not prediction.has_interval:
        frame = frame.assign(sle_low_mm=prediction.sle_low_mm, sle_high_mm=prediction.sle_high_mm)
    return {"results": frame.to_dict(orient="records"), "warnings": list(inputs.warnings),
            "inputs": {**inputs_record(inputs), "model": prediction.model, "interval": prediction.interval,
                       "info": dict(prediction.info)}}


def sweep_payload(frame, inputs: PartSLEInputs, model: str) -> dict:
    """``thinwall sle sweep --part P --json``: the long table of :func:`sweep_for_part`."""
    return {"results": frame.to_dict(orient="records"), "warnings": list(inputs.warnings),
            "inputs": {**inputs_record(inputs), "model": model}}


def benchmark_payload(result, inputs: PartSLEInputs) -> dict:
    """``thinwall sle benchmark --part P --json``: scores, coverage (if computed), warnings, inputs.

    ``results`` are today's score records (model, validation, support_force_N,
    max_abs_mm, max_signed_mm, mean_mm, rms_mm); ``coverage`` one record per
    (model, validation) with the fraction of measurements inside their 95 %
    interval beside rms_mm and max_abs_mm.
    """
    payload = result.to_json_payload(coverage=result.interval_points is not None)
    payload["warnings"] = list(inputs.warnings) + list(result.warnings)
    payload["inputs"] = {**inputs_record(inputs), "measured": result.settings["measured"],
                         "options": result.settings["options"]}
    return payload


def coverage_lines(result) -> list[str]:
    """Errors, coverage over all scored points (n, points without an interval) and the interval's label.

    One table for ``sle benchmark`` with and without ``--part`` (issue 20 §2).
    """
    lines = [f"{'model':12}{'validation':>15}{'max_abs':>9}{'rms':>9}{'inside':>10}{'no int.':>8}"
             f"{'half-width':>11}  interval"]
    for r in result.coverage().itertuples(index=False):
        inside = "n/a" if not r.n_with_interval else f"{r.n_inside}/{r.n_points}"
        hw = "n/a" if not np.isfinite(r.mean_halfwidth_mm) else f"{r.mean_halfwidth_mm:.4f}"
        lines.append(f"{r.model:12}{r.validation:>15}{r.max_abs_mm:9.4f}{r.rms_mm:9.4f}{inside:>10}"
                     f"{r.n_points - r.n_with_interval:>8}{hw:>11}  {r.label if r.validation == 'leave-one-out' else ''}"
                     .rstrip())
    import textwrap

    lines += textwrap.wrap("intervals: identified models group jackknife+ (Barber et al. 2021) over the "
                           "training forces; physics models a discrepancy band calibrated on the training "
                           "forces' measured points; 'inside' counts every scored point, one without an "
                           "interval as outside; '95 %' only where the leave-one-out coverage is >= 90 %",
                           width=100, subsequent_indent="  ", break_on_hyphens=False)
    return lines


def benchmark_lines(result, inputs: PartSLEInputs) -> list[str]:
    """The text of ``thinwall sle benchmark --part P``: per model and validation, errors and coverage."""
    lines = [f"SLE models against {inputs.part.name}'s measured SLE ({result.settings['measured']}); "
             "error = predicted - measured [mm]"]
    lines += [f"  used: {note}" for note in inputs.notes]
    if result.interval_points is not None:
        lines += coverage_lines(result)
    else:
        for r in result.overall().itertuples(index=False):
            lines.append(f"{r.model:12}{r.validation:>15}{r.max_abs_mm:9.4f}{r.rms_mm:9.4f}")
    if "leave-one-out" in result.validations:
        lines.append(f"best out-of-sample (RMS): {result.best('leave-one-out')}")
    lines += [f"warning: {w}" for w in list(inputs.warnings) + list(result.warnings)]
    return lines
