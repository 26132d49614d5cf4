"""The public API a script needs: stiffness, SLE, a controller run, the report.

Each function is the pipeline the matching ``thinwall`` subcommand runs (the
CLI only parses options and formats the result), and each returns a small
result object with a short ``repr``, ``to_frame()`` (a :class:`pandas.DataFrame`,
units in the column names) and ``to_json()`` (the ``--json`` document of the
command: ``{"results", "warnings", "inputs", ...}``).

>>> import thinwall                                            # doctest: +SKIP
>>> thinwall.stiffness_at("plate", [-10, -125], [-6, -6]).to_frame()   # doctest: +SKIP
>>> thinwall.predict_sle("epm", 120.0).to_frame()              # doctest: +SKIP
>>> thinwall.run_controller("tcm", case=1)                     # doctest: +SKIP
>>> rib = thinwall.load_part("my_part.toml")                   # doctest: +SKIP
>>> thinwall.run_controller("tcm", part=rib)                   # doctest: +SKIP

The numerical packages are imported inside the functions, so ``import
thinwall`` stays cheap.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

__all__ = ["Result", "StiffnessResult", "SLEResult", "ControllerResult", "load_part", "stiffness_at", "sle_case",
           "predict_sle", "run_controller"]

#: Probing height of Table 6.3 (sle_models.MEASUREMENT_HEIGHT_MM; not imported here to keep imports cheap). [mm]
MEASUREMENT_HEIGHT_MM = -6.0


@dataclass(frozen=True, eq=False)
class Result:
    """Records (units in the key names), warnings and the inputs that produced them.

    Attributes
    ----------
    results : list of dict
        One record per point / position / run. [-]
    warnings : list of str
        What the matching CLI command warns about. [-]
    inputs : dict
        What was used (names, options). [-]
    """

    results: list = field(default_factory=list)
    warnings: list = field(default_factory=list)
    inputs: dict = field(default_factory=dict)

    def to_frame(self):
        """The records as a :class:`pandas.DataFrame` (one row per record). [-]"""
        import pandas as pd

        return pd.DataFrame.from_records(self.results)

    def to_json(self) -> dict:
        """The ``--json`` document: ``{"results", "warnings", "inputs"}`` (plain JSON types). [-]"""
        from thinwall_base.jsonable import to_jsonable

        return to_jsonable({"results": self.results, "warnings": self.warnings, "inputs": self.inputs})

    def _describe(self) -> str:
        return f"{len(self.results)} record{'s' if len(self.results) != 1 else ''}"

    def __repr__(self) -> str:
        warned = f", {len(self.warnings)} warning{'s' if len(self.warnings) != 1 else ''}" if self.warnings else ""
        return f"{type(self).__name__}({self._describe()}{warned})"


@dataclass(frozen=True, eq=False, repr=False)
class StiffnessResult(Result):
    """Static stiffness at points (:func:`stiffness_at`); ``stiffness_map`` is the map evaluated."""

    stiffness_map: object = None

    def _describe(self) -> str:
        k = [r["stiffness_N_per_mm"] for r in self.results if math.isfinite(r["stiffness_N_per_mm"])]
        span = f", {min(k):.6g}..{max(k):.6g} N/mm" if k else ""
        return f"model {self.inputs.get('model')!r}, {len(self.results)} points{span}"


@dataclass(frozen=True, eq=False, repr=False)
class SLEResult(Result):
    """SLE along the wall (:func:`predict_sle`); ``prediction`` is the :class:`sle_models.SLEPrediction`."""

    prediction: object = None

    def to_frame(self):
        """One row per position: x_mm, y_mm, support_force_N, sle_mm, forces, stiffness, deflections. [-]"""
        return self.prediction.to_frame()

    def _describe(self) -> str:
        p = self.prediction
        return (f"model {p.model!r}, {p.x_mm.size} positions at Yw = {p.y_mm:g} mm, mean SLE "
                f"{float(p.sle_mm.mean()):.4g} mm")


@dataclass(frozen=True, eq=False, repr=False)
class ControllerResult(Result):
    """One closed-loop pass and its unsupported baseline (:func:`run_controller`).

    ``results`` holds one record of scalars (the ``thinwall control --json``
    record); ``run`` is the :class:`controllers.runs.ControlRun`; ``to_frame()``
    gives the per-sample series of the supported pass.
    """

    run: object = None
    details: dict = field(default_factory=dict)

    def to_frame(self):
        """Per-sample series: time_s, s_mm, x_mm, y_mm, stiffness, position error, push, forces, depth, SLE. [-]"""
        return self.run.result.frame()

    def to_json(self) -> dict:
        from thinwall_base.jsonable import to_jsonable

        return {**super().to_json(), **to_jsonable(self.details)}

    def _describe(self) -> str:
        r = self.results[0]
        case = f"case {r['case']}" if r["case"] is not None else f"position error {r['position_error']!r}"
        return (f"controller {r['controller']!r}, {case}, path {r['path']!r}: mean SLE "
                f"{r['mean_sle_mm']:.4g} mm, improvement {r['improvement_pct']:.1f} %")


def load_part(path_or_name):
    """Read and check a part file (``thinwall part check``), for the ``part=`` of the other functions.

    Parameters
    ----------
    path_or_name : str or pathlib.Path
        A part file (TOML; a folder holding ``part.toml``), or the name of a shipped part
        (``thinwall part list``: pocketed_rib, thesis, ...). [-]

    Returns
    -------
    thinwall.parts.Part
        The checked part: ``wall()``, ``probe_points()``, ``measured_sle()``, ``scenario()``, ...;
        pass it as ``part=`` to :func:`predict_sle` and :func:`run_controller` (a path or a name
        works there too; a loaded part is read once). [-]

    Raises
    ------
    thinwall_base.errors.InputFileError
        The file is missing or wrong (one line: file, key, what is wrong).
    thinwall_base.errors.UnknownModelError
        Neither a file nor a shipped part's name (the message lists the shipped parts).
    """
    from thinwall.parts import resolve_part

    return resolve_part(str(path_or_name))


def stiffness_at(model, x_mm, y_mm, **options) -> StiffnessResult:
    """Static stiffness normal to the wall at points.

    Parameters
    ----------
    model : str or stiffness.StiffnessMap
        A map name of :func:`stiffness.available_maps` (beam, calibrated, measured, plate,
        separable), built with :func:`stiffness.build_map` and ``options``, or a map. [-]
    x_mm, y_mm : array_like
        Points in the workpiece frame (Xw 0..-250, Yw 0 (top edge)..-101.6). [mm]
    **options
        Options of :func:`stiffness.build_map` (``mesh_size_mm``, ``n_elements``, ...). [-]

    Returns
    -------
    StiffnessResult
        Records ``x_mm, y_mm, stiffness_N_per_mm`` (inf on a rigid clamp). [mm, N/mm]
    """
    import numpy as np

    from stiffness import build_map

    smap = build_map(model, **options) if isinstance(model, str) else model
    x = np.asarray(x_mm, dtype=float).reshape(-1)
    y = np.broadcast_to(np.asarray(y_mm, dtype=float).reshape(-1), x.shape)
    smap.wall.check_points(x, y)
    k = smap.stiffness_N_per_mm(x, y)
    records = [{"x_mm": float(a), "y_mm": float(b), "stiffness_N_per_mm": float(c)} for a, b, c in zip(x, y, k)]
    return StiffnessResult(results=records, inputs={"model": smap.name, **options}, stiffness_map=smap)


def sle_case(x_mm=None, *, stiffness="measured", scenario="scenario_peripheral", frf_source="plate",
             frf_scaling="measured", y_mm: float = MEASUREMENT_HEIGHT_MM, need_frf: bool = True):
    """The inputs of an SLE prediction: the thesis's case with named scenario and stiffness map.

    Parameters
    ----------
    x_mm : array_like or None
        Positions along the wall; None = the 12 probing positions of Table 6.3. [mm]
    stiffness : str
        Stiffness map name (:func:`stiffness.build_map`). [-]
    scenario : str
        Shipped scenario name or TOML file (tool, cut, coefficients). [-]
    frf_source : {"plate", "beam"}
        FE model of the FRFs (frequency-domain and hybrid models). [-]
    frf_scaling : {"measured", "fe"}
        Scale each FRF's static limit to the stiffness map, or keep the FE one. [-]
    y_mm : float
        Height of the evaluated line. [mm]
    need_frf : bool
        Build the FRFs (only the frequency-domain and hybrid models need them). [-]

    Returns
    -------
    sle_models.SLECase
    """
    from forcecoef.scenario import load_scenario
    from sle_models.thesis import thesis_case
    from stiffness import build_map

    return thesis_case(x_mm, stiffness=build_map(stiffness), frf_source=frf_source if need_frf else None,
                       frf_scaling=frf_scaling, y_mm=y_mm, scenario=load_scenario(scenario))


def predict_sle(model: str, support_force_N: float = 0.0, *, x_mm=None, stiffness: str = "measured",
                scenario: str = "scenario_peripheral", frf_source: str = "plate", frf_scaling: str = "measured",
                y_mm: float = MEASUREMENT_HEIGHT_MM, options: dict | None = None, part=None) -> SLEResult:
    """SLE (form error, > 0 undercut) along the wall for one model and a constant support force.

    Parameters
    ----------
    model : str
        A model of :func:`sle_models.available_sle_models` (static, frequency, hybrid, epm, npm, npm-m). [-]
    support_force_N : float
        Constant support force. [N]
    x_mm, stiffness, scenario, frf_source, frf_scaling, y_mm
        The inputs, as :func:`sle_case`. [mm, -]
    options : dict or None
        Model options (``n_discs``, ``generating_force``, ``cutting_force``). [-]
    part : str, path or thinwall.parts.Part, optional
        Run on a part instead (``thinwall sle predict --part``): its map, FRFs, process, probe line
        and measured SLE; the records carry the interval (sle_low_mm, sle_high_mm), ``inputs``
        its label. ``stiffness``, ``scenario``, ``frf_*`` and ``y_mm`` must then keep their defaults.

    Returns
    -------
    SLEResult
        One record per position (x_mm, sle_mm, cutting_force_N, stiffness_N_per_mm, ...). [mm, N, N/mm]
    """
    from sle_models import predict_sle as predict
    from sle_models import sle_model_spec

    spec = sle_model_spec(model)
    if part is not None:
        return _predict_sle_on_part(part, spec.name, support_force_N, x_mm=x_mm, options=options,
                                    thesis_inputs=(stiffness, scenario, frf_source, frf_scaling, y_mm))
    case = sle_case(x_mm, stiffness=stiffness, scenario=scenario, frf_source=frf_source, frf_scaling=frf_scaling,
                    y_mm=y_mm, need_frf="frf" in spec.requires)
    prediction = predict(spec.name, case, support_force_N, options=options or {})
    warnings = [] if prediction.converged else ["the self-consistent depth did not converge everywhere"]
    inputs = {"model": spec.name, "support_force_N": support_force_N, "stiffness": stiffness, "scenario": scenario,
              "frf_source": frf_source, "frf_scaling": frf_scaling, "y_mm": y_mm, "options": dict(options or {})}
    return SLEResult(results=prediction.to_frame().to_dict(orient="records"), warnings=warnings, inputs=inputs,
                     prediction=prediction)


def _resolve(part):
    return load_part(part) if not hasattr(part, "wall_spec") else part


def _predict_sle_on_part(part, model, support_force_N, *, x_mm, options, thesis_inputs) -> SLEResult:
    from thinwall.pipelines.sle import predict_for_part, prediction_payload
    from thinwall_base.errors import InvalidParameterError

    if thesis_inputs != ("measured", "scenario_peripheral", "plate", "measured", MEASUREMENT_HEIGHT_MM):
        raise InvalidParameterError("predict_sle(part=...): stiffness, scenario, frf_source, frf_scaling and y_mm "
                                    "come from the part file; leave them at their defaults")
    prediction, inputs = predict_for_part(_resolve(part), model, support_force_N, x_mm=x_mm, options=options)
    payload = prediction_payload(prediction, inputs)
    return SLEResult(results=payload["results"], warnings=payload["warnings"], inputs=payload["inputs"],
                     prediction=prediction)


def run_controller(controller: str = "none", case: int = 0, *, settings=None, part=None,
                   **spec) -> ControllerResult:
    """One closed-loop face-milling pass of a support controller, and its unsupported baseline.

    Parameters
    ----------
    controller : str
        none, fcm, fmm, tcm, fmm-gs, tcm-ff or planner (:func:`controllers.available_controllers`). [-]
    case : int
        Robot position-error case of §4.3.3 (2 is a RECONSTRUCTED profile). [-]
    settings : controllers.SimulationSettings or None
        Loop numerics (period, integrator, delay, angle step); None = the thesis's. [-]
    part : str, path or thinwall.parts.Part, optional
        Run on a part instead (``thinwall control --part``): its calibrated map, cut, paths and
        force limit; ``case`` must stay 0 and ``spec`` takes the keywords of
        :func:`thinwall.pipelines.control.run_controller_for_part` (``path``, ``position_error``,
        ``safe``, ``force_limit_N``, ``gains``, ``target_force_N``, ``position_error_estimate``). [-]
    **spec
        Further fields of :class:`controllers.runs.RunSpec`: ``path``, ``stiffness_model``,
        ``stiffness_multiple``, ``force_limit_N``, ``radial_immersion_pct``, ``target_force_N``,
        ``gains``, ``position_error_estimate``, ``operation``. [-]

    Returns
    -------
    ControllerResult
        One record (mean SLE [mm], improvement [%], support force [N], push [mm], step times [s], ...).
    """
    from controllers.loop import SimulationSettings
    from controllers.runs import RunSpec, pass_details
    from controllers.runs import run_controller as run

    if part is not None:
        from thinwall.pipelines.control import run_controller_for_part
        from thinwall_base.errors import InvalidParameterError

        if case != 0:
            raise InvalidParameterError("run_controller(part=...): give position_error=, not case= (the part's "
                                        "own error profile or a thesis case name 'case1')")
        part_run = run_controller_for_part(_resolve(part), controller, settings=settings, **spec)
        payload = part_run.payload()
        return ControllerResult(results=payload["results"], warnings=payload["warnings"],
                                inputs=payload.get("inputs", {}), run=part_run,
                                details={k: v for k, v in payload.items() if k not in ("results", "warnings", "inputs")})
    run_spec = RunSpec(controller=controller, case=case, **spec)
    control_run = run(run_spec, settings if settings is not None else SimulationSettings())
    inputs = {"controller": controller, "case": case, **spec}
    # the run's notes (a RECONSTRUCTED input, ...) are its warnings, as in ``thinwall control --json``
    return ControllerResult(results=[control_run.record()], warnings=list(control_run.result.notes), inputs=inputs,
                            run=control_run, details=pass_details(control_run.result))
