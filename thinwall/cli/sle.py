"""``thinwall sle``: surface-location-error models, the support-force study and the benchmark.

Subcommands:

- ``models``: the registered models and the inputs each requires;
- ``predict``: one model, one support force, SLE along the wall (CSV with units);
- ``sweep``: the thesis's support-force study (Fig 4.4-4.5), the force nulling the
  mean SLE, the best constant force and a support-force profile within a limit;
- ``benchmark``: every model against the measured Table 6.3, in-sample and
  leave-one-support-force-out;
- ``reproduce``: the thesis's §4.2 simulation numbers beside ours.
"""

from __future__ import annotations

import argparse
import math

from calibration_data.geometry import PROBING_LINE_Y_MM
from thinwall.cli._common import (add_common_options, emit, nonnegative_float, parse_float_list, positive_float,
                                  positive_int, progress_steps, wrap)
from thinwall_base.errors import InvalidParameterError

__all__ = ["register"]


_PREDICT_COLUMNS = ("x_mm", "y_mm", "support_force_N", "sle_mm", "cutting_force_N", "peak_cutting_force_N",
                    "stiffness_N_per_mm", "cutting_deflection_mm", "support_deflection_mm", "effective_depth_mm")
#: Keys of every ``sle predict --json`` record, with or without --part (issue 20 §3: one shape);
#: sle_low_mm/sle_high_mm are null where the run gives no interval (the thesis run computes none).
PREDICT_RECORD_KEYS = ("model",) + _PREDICT_COLUMNS + ("sle_low_mm", "sle_high_mm")


def _add_inputs(parser, *, positions: bool = True, height: bool = True) -> None:
    group = parser.add_argument_group("inputs")
    group.add_argument("--scenario", default="scenario_peripheral", metavar="NAME|FILE.toml",
                       help="tool, cut and coefficients (default: thesis Table 3.4)")
    group.add_argument("--stiffness", default="measured", metavar="MAP",
                       help="static-stiffness map by name (stiffness.available_maps(); default: the "
                            "least-squares parabola through D.2 Table 1); with --part: plate (the calibrated "
                            "plate, the fast default) or solid (the part's 3-D solid, its modes also give the "
                            "FRFs where the part has no tap tests)")
    group.add_argument("--frf-source", default="plate", choices=("plate", "beam"),
                       help="FE model of the FRFs for the frequency-domain and hybrid models")
    group.add_argument("--frf-scaling", default="measured", choices=("measured", "fe"),
                       help="scale each FRF's static limit to the stiffness map, or keep the FE one")
    if height:
        group.add_argument("--y", type=float, default=PROBING_LINE_Y_MM, dest="y_mm",
                           help="height of the evaluated line, inside the cut [mm]")
    else:  # the benchmark compares with Table 6.3, probed at Yw = -6 mm only
        parser.set_defaults(y_mm=PROBING_LINE_Y_MM)
    group.add_argument("--discs", type=positive_int("--discs"),
                       help="axial discs of the force model (default 0.1 mm thick)")
    if positions:
        where = group.add_mutually_exclusive_group()
        where.add_argument("--x", metavar="X1,X2,...", help="positions along the wall, e.g. --x -10,-125 [mm] "
                           "(default: the 12 probing positions of Table 6.3)")
        where.add_argument("--step", type=positive_float("--step"),
                           help="every STEP mm from X = -250 to 0 instead of --x [mm]")


def _add_part(parser, *, stiffness_model: bool = True) -> None:
    parser.add_argument("--part", metavar="NAME|FILE",
                        help="run on a part (`thinwall part list` or a part file): its calibrated map, FRFs, "
                             "process, probe line and measured SLE; without it, the thesis's inputs below")
    if stiffness_model:
        from thinwall.cli._solid import add_solid_model_options

        group = parser.add_argument_group("stiffness model with --part (--stiffness plate|solid)")
        add_solid_model_options(group)


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "sle", help="predict and benchmark the surface location error (SLE) of a supported wall",
        description="Surface-location-error (form error) models of a thin wall supported by a robot in "
        "peripheral down milling: static, frequency, hybrid (paper D.2), epm, npm, npm-m (thesis). "
        "SLE > 0 is an undercut (material left).")
    sub = parser.add_subparsers(dest="sle_command", metavar="SUBCOMMAND")
    sub.required = True

    models = sub.add_parser("models", help="list the SLE models and what each requires")
    add_common_options(models, force=False)
    models.set_defaults(func=run_models)

    predict = sub.add_parser("predict", help="SLE along the wall for one model and support force",
                             formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    predict.add_argument("--model", required=True, help="model name (see 'thinwall sle models')")
    predict.add_argument("--support-force", type=nonnegative_float("--support-force"), default=0.0,
                         help="constant support force [N]")
    predict.add_argument("--generating-force", choices=("generation", "peak"),
                         help="static/epm only: force generating the surface (default: the model's)")
    predict.add_argument("--cutting-force", choices=("identification", "epm"),
                         help="npm/npm-m only: identification force or the EPM's simulated force")
    head = predict.add_argument_group("support head in the frequency and hybrid models (coupled FRF)")
    head.add_argument("--support-stiffness", type=nonnegative_float("--support-stiffness"),
                      help="contact stiffness of the head: the cutting force's harmonics go through the coupled "
                      "FRF (default none, or with --part its [support] head or contact_*) [N/mm]")
    head.add_argument("--support-damping", type=nonnegative_float("--support-damping"),
                      help="contact damping of the head [N*s/mm]")
    head.add_argument("--robot-stiffness", type=nonnegative_float("--robot-stiffness"),
                      help="the robot's stiffness in series with the contact (default rigid) [N/mm]")
    head.add_argument("--control", choices=("force", "position"),
                      help="force: at 0 Hz the head adds no stiffness (the mean contact force is --support-force); "
                      "position: the head is a spring (default force, or the part's support.control)")
    _add_inputs(predict)
    _add_part(predict)
    predict.add_argument("--csv", metavar="FILE", help="write one row per position, units in the header")
    add_common_options(predict)
    predict.set_defaults(func=run_predict)

    sweep = sub.add_parser("sweep", help="support-force study (thesis Fig 4.4-4.5) and optimal support",
                           formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    sweep.add_argument("--model", default="epm", help="model name")
    sweep.add_argument("--forces", default="0,60,120,200,280,450,600", metavar="F1,F2,...",
                       help="constant support forces [N]")
    sweep.add_argument("--force-limit", type=positive_float("--force-limit"),
                       help="largest support force for the optimum and the profile [N] "
                            "(default: the 350 N safe-mode limit of controller_gains)")
    _add_inputs(sweep)
    _add_part(sweep)
    sweep.set_defaults(step=5.0)
    sweep.add_argument("--csv", metavar="FILE", help="write the sweep, one row per (force, position)")
    add_common_options(sweep)
    sweep.set_defaults(func=run_sweep)

    bench = sub.add_parser("benchmark", help="score every model against the measured Table 6.3",
                           formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    bench.add_argument("--models", metavar="M1,M2,...", help="models to score (default: all)")
    _add_inputs(bench, positions=False, height=False)
    _add_part(bench)
    bench.add_argument("--csv", metavar="FILE", help="write the point-by-point errors")
    add_common_options(bench)
    bench.set_defaults(func=run_benchmark)

    repro = sub.add_parser("reproduce", help="the thesis's §4.2 simulation numbers beside ours",
                           formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    repro.add_argument("--step", type=positive_float("--step"), default=5.0, help="position spacing [mm]")
    _add_part(repro, stiffness_model=False)
    add_common_options(repro, force=False)
    repro.set_defaults(func=run_reproduce)


def _model_names(text: str | None) -> list[str] | None:
    from sle_models import sle_model_spec

    if text is None:
        return None
    names = [t.strip() for t in text.split(",") if t.strip()]
    if not names:
        raise InvalidParameterError("--models: no model names given")
    for name in names:
        sle_model_spec(name)  # UnknownModelError lists the known names
    return names


def _positions(args):
    import numpy as np

    from sle_models.thesis import probe_positions_mm, wall_positions_mm

    if getattr(args, "x", None) is not None:
        x = parse_float_list(args.x, option="--x")
        if not x:
            raise InvalidParameterError("--x: no positions given")
        return np.array(x)
    if getattr(args, "step", None):
        return wall_positions_mm(args.step)
    return probe_positions_mm()


def _case(args, x_mm, *, need_frf: bool):
    from thinwall.api import sle_case

    return sle_case(x_mm, stiffness=args.stiffness, scenario=args.scenario, frf_source=args.frf_source,
                    frf_scaling=args.frf_scaling, y_mm=args.y_mm, need_frf=need_frf)


def _needs_frf(models) -> bool:
    from sle_models import sle_model_spec

    return any("frf" in sle_model_spec(m).requires for m in models)


def _model_options(args, model: str) -> dict:
    from sle_models import sle_model_spec

    spec = sle_model_spec(model)
    options = {}
    if args.discs is not None and "n_discs" in spec.options:
        options["n_discs"] = args.discs
    for option in ("generating_force", "cutting_force"):
        value = getattr(args, option, None)
        if value is not None:
            if option not in spec.options:
                raise InvalidParameterError(f"--{option.replace('_', '-')} does not apply to model {model!r}")
            options[option] = value
    coupling = _support_coupling(args, model)
    if coupling is not None:
        options["support"] = coupling
    return options


def _support_coupling(args, model: str, part=None):
    """The head as ``stiffness.contact.SupportCoupling`` from --support-stiffness/... or the part's [support]."""
    import math

    from sle_models import sle_model_spec
    from stiffness.contact import SupportCoupling

    k, c = getattr(args, "support_stiffness", None), getattr(args, "support_damping", None)
    robot, control = getattr(args, "robot_stiffness", None), getattr(args, "control", None)
    given = any(v is not None for v in (k, c, robot, control))
    if part is not None and (k is None and c is None) and getattr(args, "support_force", 0.0) > 0:
        from thinwall.pipelines.stability import support_contact

        contact = support_contact(part, force_N=args.support_force, control=control)
        if contact.present:
            k, c = contact.stiffness_N_per_mm, contact.damping_Ns_per_mm
            robot = robot or (None if math.isinf(contact.robot_stiffness_N_per_mm) else contact.robot_stiffness_N_per_mm)
            control = contact.control
            given = True
    if not given:
        return None
    if "support" not in sle_model_spec(model).options:
        raise InvalidParameterError(f"--support-stiffness/--support-damping/--robot-stiffness/--control: model "
                                    f"{model!r} takes the support as its force only (the head enters the "
                                    "frequency and hybrid models)")
    if not (k or c):
        raise InvalidParameterError("--robot-stiffness/--control need the head's --support-stiffness or "
                                    "--support-damping")
    return SupportCoupling(float(k or 0.0), float(c or 0.0), float(robot) if robot else math.inf, control or "force")


def _frame_csv(frame) -> str:
    return frame.to_csv(index=False, float_format="%.10g")


def run_models(args) -> int:
    from sle_models import available_sle_models, sle_model_spec

    rows = [{"model": n, "requires": list(sle_model_spec(n).requires), "options": list(sle_model_spec(n).options),
             "summary": sle_model_spec(n).summary} for n in available_sle_models()]
    text = "\n".join(f"{r['model']:10} requires: {', '.join(r['requires']) or '-':22} {r['summary']}" for r in rows)
    emit(args, rows, text)
    return 0


#: Options that choose the thesis's inputs; with --part the part decides them.
_THESIS_INPUTS = {"scenario": "scenario_peripheral", "frf_source": "plate", "frf_scaling": "measured"}
#: --stiffness with --part: the stiffness models of a part (thinwall.pipelines.solid); "measured" = the default.
_PART_STIFFNESS = ("measured", "plate", "solid")


def _part_inputs(args):
    """The part of ``--part``, after refusing the options that would contradict it."""
    from thinwall.parts import resolve_part

    for dest, default in _THESIS_INPUTS.items():
        if getattr(args, dest, default) != default:
            raise InvalidParameterError(f"--{dest.replace('_', '-')}: not with --part (the part's "
                                        f"{'process' if dest == 'scenario' else 'map and FRFs'} are used)")
    if getattr(args, "stiffness", "measured") not in _PART_STIFFNESS:
        raise InvalidParameterError(f"--stiffness {args.stiffness}: not with --part (give plate, the calibrated "
                                    "plate and the default, or solid, the part's 3-D solid)")
    return resolve_part(args.part)


def _part_model(args):
    """``(model, solid_options)`` of --stiffness with --part (None: the plate, the fast default)."""
    from thinwall.cli._solid import solid_options_from

    model = None if getattr(args, "stiffness", "measured") == "measured" else args.stiffness
    return {"model_stiffness": model, "solid_options": solid_options_from(args, model)}


def _part_positions(args):
    """--x with --part; otherwise the part's own positions (its measured SLE points, else a grid on the wall)."""
    return _positions(args) if getattr(args, "x", None) is not None else None


def _interval_text(low, high) -> str:
    return "  no interval" if not (math.isfinite(low) and math.isfinite(high)) else f"[{low:8.4f},{high:8.4f}]"


def _emit_part(args, payload: dict, lines: list[str]) -> int:
    """Print a part document (``--json``) or its text with the warnings and the file written."""
    lines = lines + [f"WARNING: {w}" for w in payload["warnings"]]
    if args.csv:
        lines.append(f"wrote {args.csv}")
    emit(args, payload["results"], "\n".join(lines), warnings=payload["warnings"],
         inputs={"part_option": args.part, **payload["inputs"]})
    return 0


def _prediction_document(pred, support_force_N: float) -> tuple[list[dict], dict]:
    """The records (:data:`PREDICT_RECORD_KEYS`) and the keys beside them of ``sle predict --json``, one
    shape with and without --part: model, support_force_N, y_mm, generating_force, converged,
    iterations, max_residual_mm, summary and interval (its label; "not computed" without one)."""
    columns = {name: getattr(pred, name) for name in PREDICT_RECORD_KEYS[1:] if name != "y_mm"}
    records = [{"model": pred.model, "x_mm": float(columns["x_mm"][i]), "y_mm": float(pred.y_mm),
                **{name: float(values[i]) for name, values in columns.items() if name != "x_mm"}}
               for i in range(pred.x_mm.size)]
    records = [{key: record[key] for key in PREDICT_RECORD_KEYS} for record in records]
    extra = {"model": pred.model, "support_force_N": support_force_N, "y_mm": pred.y_mm,
             "generating_force": pred.generating_force, "converged": pred.converged,
             "iterations": pred.iterations, "max_residual_mm": pred.max_residual_mm, "summary": pred.summary(),
             "interval": pred.interval}
    return records, extra


def run_predict_part(args) -> int:
    """``thinwall sle predict --part P``: one model on the part's probe line, with its 95 % interval."""
    from sle_models import sle_model_spec
    from thinwall.pipelines.sle import predict_for_part, prediction_payload
    from thinwall_base.outputs import atomic_write_text, check_writable

    spec = sle_model_spec(args.model)
    part = _part_inputs(args)
    if args.csv:
        check_writable(args.csv, force=args.force)
    options = _model_options(args, spec.name)
    if "support" not in options and "support" in spec.options:
        coupling = _support_coupling(args, spec.name, part=part.part if hasattr(part, "part") else part)
        if coupling is not None:
            options["support"] = coupling
    pred, inputs = predict_for_part(part, spec.name, args.support_force, x_mm=_part_positions(args),
                                    options=options or None, **_part_model(args))
    payload = prediction_payload(pred, inputs)
    frame = pred.to_frame()
    if args.csv:
        atomic_write_text(args.csv, _frame_csv(frame), force=args.force)
    lines = [f"{pred.model} on part {part.name}: SLE at Yw = {pred.y_mm:g} mm, support force {args.support_force:g} N"]
    lines += [f"  used: {note}" for note in inputs.notes]
    lines.append(wrap(f"interval: {pred.interval}"))
    lines.append(f"{'x_mm':>8}{'sle_mm':>10}{'interval [mm]':>21}{'Fc_N':>9}{'k_N/mm':>10}")
    for x, v, lo, hi, fc, k in zip(pred.x_mm, pred.sle_mm, pred.sle_low_mm, pred.sle_high_mm,
                                    pred.cutting_force_N, pred.stiffness_N_per_mm):
        lines.append(f"{x:8.1f}{v:10.4f} {_interval_text(lo, hi):>20}{fc:9.1f}{k:10.0f}")
    records, extra = _prediction_document(pred, args.support_force)   # the thesis run's shape
    lines += [f"WARNING: {w}" for w in payload["warnings"]]
    if args.csv:
        lines.append(f"wrote {args.csv}")
    emit(args, records, "\n".join(lines), warnings=payload["warnings"],
         inputs={"part_option": args.part, **payload["inputs"]}, **extra)
    return 0


def run_sweep_part(args) -> int:
    """``thinwall sle sweep --part P``: constant support forces on the part, with intervals."""
    from sle_models import sle_model_spec
    from thinwall.pipelines.sle import sweep_for_part, sweep_payload
    from thinwall_base.outputs import atomic_write_text, check_writable

    spec = sle_model_spec(args.model)
    forces = parse_float_list(args.forces, option="--forces")
    if not forces or any(f < 0 for f in forces):
        raise InvalidParameterError(f"--forces: expected support forces >= 0 N, got {args.forces!r}")
    part = _part_inputs(args)
    if args.csv:
        check_writable(args.csv, force=args.force)
    frame, inputs = sweep_for_part(part, spec.name, forces, x_mm=_part_positions(args),
                                   options=_model_options(args, spec.name) or None, **_part_model(args))
    payload = sweep_payload(frame, inputs, spec.name)
    if args.csv:
        atomic_write_text(args.csv, _frame_csv(frame), force=args.force)
    lines = [f"{spec.name} on part {part.name}: support-force sweep over {frame.x_mm.nunique()} positions "
             f"at Yw = {inputs.case.y_mm:g} mm"]
    lines += [f"  used: {note}" for note in inputs.notes]
    lines.append(f"{'Fs_N':>7}{'SLE_mean':>10}{'SLE_min':>10}{'SLE_max':>10}{'band of the mean [mm]':>28}")
    for force, g in frame.groupby("support_force_N", sort=False):
        lo, hi = float(g.sle_low_mm.mean()), float(g.sle_high_mm.mean())
        lines.append(f"{force:7.0f}{g.sle_mm.mean():10.4f}{g.sle_mm.min():10.4f}{g.sle_mm.max():10.4f}"
                     f"{_interval_text(lo, hi):>28}")
    return _emit_part(args, payload, lines)


def run_benchmark_part(args) -> int:
    """``thinwall sle benchmark --part P``: every model against the part's measured SLE, with coverage."""
    from thinwall.pipelines.sle import benchmark_lines, benchmark_part, benchmark_payload
    from thinwall_base.outputs import atomic_write_text, check_writable

    part = _part_inputs(args)
    if args.csv:
        check_writable(args.csv, force=args.force)
    result, inputs = benchmark_part(part, models=_model_names(args.models), **_part_model(args))
    payload = benchmark_payload(result, inputs)
    if args.csv:
        atomic_write_text(args.csv, _frame_csv(result.points), force=args.force)
    lines = benchmark_lines(result, inputs)
    if args.csv:
        lines.append(f"wrote {args.csv}")
    results, warnings = payload.pop("results"), payload.pop("warnings")
    part_inputs = payload.pop("inputs")
    emit(args, results, "\n".join(lines), warnings=warnings, inputs={"part_option": args.part, **part_inputs},
         **payload)
    return 0


def _refuse_solid_as_sle_model(args) -> None:
    if getattr(args, "model", None) in ("solid", "plate"):
        raise InvalidParameterError(f"--model {args.model}: in thinwall sle --model names the SLE model (see 'thinwall "
                                    f"sle models'); the stiffness model is --stiffness {args.model} (with --part)")


def run_predict(args) -> int:
    from sle_models import sle_model_spec
    _refuse_solid_as_sle_model(args)
    if args.part is not None:
        return run_predict_part(args)
    from thinwall.api import predict_sle
    from thinwall_base.outputs import atomic_write_text, check_writable

    spec = sle_model_spec(args.model)
    options = _model_options(args, spec.name)
    if args.csv:
        check_writable(args.csv, force=args.force)
    result = predict_sle(spec.name, args.support_force, x_mm=_positions(args), stiffness=args.stiffness,
                         scenario=args.scenario, frf_source=args.frf_source, frf_scaling=args.frf_scaling,
                         y_mm=args.y_mm, options=options)
    pred = result.prediction
    frame = pred.to_frame()[list(_PREDICT_COLUMNS)]
    records, extra = _prediction_document(pred, args.support_force)
    if args.csv:
        atomic_write_text(args.csv, _frame_csv(frame), force=args.force)
    lines = [f"{pred.model}: SLE at Yw = {pred.y_mm:g} mm, support force {args.support_force:g} N",
             f"generating force: {pred.generating_force}",
             f"{'x_mm':>8}{'sle_mm':>10}{'Fc_N':>9}{'Fpeak_N':>9}{'k_N/mm':>10}{'push_mm':>9}"]
    for _, r in frame.iterrows():
        lines.append(f"{r.x_mm:8.1f}{r.sle_mm:10.4f}{r.cutting_force_N:9.1f}{r.peak_cutting_force_N:9.1f}"
                     f"{r.stiffness_N_per_mm:10.0f}{r.support_deflection_mm:9.4f}")
    lines += [f"WARNING: {w}" for w in result.warnings]
    if args.csv:
        lines.append(f"wrote {args.csv}")
    emit(args, records, "\n".join(lines), warnings=result.warnings, **extra)
    return 0


def _default_force_limit() -> float:
    import calibration_data

    params, _ = calibration_data.load_parameters("controller_gains")
    return float(params["safe_mode"]["force_limit_N"])


def run_sweep(args) -> int:
    from sle_models import sle_model_spec
    from sle_models.simulations import (optimal_constant_support_force, support_force_profile,
                                        support_sweep)
    from thinwall_base.outputs import atomic_write_text, check_writable

    _refuse_solid_as_sle_model(args)
    if args.part is not None:
        return run_sweep_part(args)
    spec = sle_model_spec(args.model)
    forces = parse_float_list(args.forces, option="--forces")
    if not forces or any(f < 0 for f in forces):
        raise InvalidParameterError(f"--forces: expected support forces >= 0 N, got {args.forces!r}")
    limit = args.force_limit if args.force_limit is not None else _default_force_limit()
    options = _model_options(args, spec.name)
    if args.csv:
        check_writable(args.csv, force=args.force)
    case = _case(args, _positions(args), need_frf="frf" in spec.requires)
    step, close = progress_steps(f"sle sweep {spec.name}", total=6)  # seconds for the simulated models
    sweep = support_sweep(spec.name, case, forces, options=options)
    step("sweep")
    summary = sweep.summary()
    optima = {}
    for c in ("mean", "rms", "max_abs"):
        optima[c] = optimal_constant_support_force(spec.name, case, criterion=c, force_limit_N=limit, options=options)
        step(f"best constant force ({c})")
    unlimited = support_force_profile(spec.name, case, options=options)
    step("zero-SLE profile")
    limited = support_force_profile(spec.name, case, force_limit_N=limit, options=options)
    step("zero-SLE profile within the limit")
    close()
    extra = {"model": spec.name, "force_limit_N": limit,
               "optimal_constant": {c: {"support_force_N": o.support_force_N, "limited": o.limited,
                                        "max_abs_sle_mm": float(abs(o.prediction.sle_mm).max()),
                                        "mean_sle_mm": float(o.prediction.sle_mm.mean())}
                                    for c, o in optima.items()},
               "profile": {"x_mm": unlimited.x_mm, "support_force_N": unlimited.support_force_N,
                           "sle_mm": unlimited.prediction.sle_mm},
               "profile_limited": {"x_mm": limited.x_mm, "support_force_N": limited.support_force_N,
                                   "sle_mm": limited.prediction.sle_mm, "limited": limited.limited}}
    if args.csv:
        atomic_write_text(args.csv, _frame_csv(sweep.frame()), force=args.force)
    lines = [f"{spec.name}: support-force sweep over {case.x_mm.size} positions",
             f"{'Fs_N':>7}{'push_min':>10}{'push_max':>10}{'Fc_max_N':>10}{'SLE_mean':>10}{'SLE_min':>10}"
             f"{'SLE_max':>10}{'decr_%':>8}"]
    for _, r in summary.iterrows():
        lines.append(f"{r.support_force_N:7.0f}{r.push_min_mm:10.4f}{r.push_max_mm:10.4f}"
                     f"{r.max_cutting_force_N:10.1f}{r.mean_sle_mm:10.4f}{r.min_sle_mm:10.4f}{r.max_sle_mm:10.4f}"
                     f"{r.mean_sle_decrease_pct:8.1f}")
    for c, o in optima.items():
        lines.append(f"best constant force ({c}): {o.support_force_N:.1f} N"
                     f"{' (at the limit)' if o.limited else ''}, max |SLE| {abs(o.prediction.sle_mm).max():.4f} mm")
    lines.append(f"zero-SLE profile: {unlimited.support_force_N.min():.1f} .. {unlimited.support_force_N.max():.1f} N; "
                 f"within {limit:g} N: {int(limited.limited.sum())} of {limited.x_mm.size} positions at the limit, "
                 f"max |SLE| {abs(limited.prediction.sle_mm).max():.4f} mm")
    if args.csv:
        lines.append(f"wrote {args.csv}")
    emit(args, summary.to_dict(orient="records"), "\n".join(lines), **extra)
    return 0


def run_benchmark(args) -> int:
    from sle_models import available_sle_models
    from sle_models.benchmark import compare_with_d2, run_benchmark as bench, thesis_claims
    from thinwall_base.outputs import atomic_write_text, check_writable

    if args.part is not None:
        return run_benchmark_part(args)
    models = _model_names(args.models) or available_sle_models()
    if args.csv:
        check_writable(args.csv, force=args.force)
    case = _case(args, None, need_frf=_needs_frf(models))
    options = {m: _model_options(args, m) for m in models}
    result = bench(case, models=models, options={m: o for m, o in options.items() if o}, intervals=True)
    payload = result.to_json_payload(coverage=True)   # {"validation", "forces_N", "results", "coverage", ...}
    if args.csv:
        atomic_write_text(args.csv, _frame_csv(result.points), force=args.force)
    overall = result.overall()
    lines = ["SLE models against Table 6.3 (error = predicted - measured; > 0 overestimates)",
             f"{'model':10}{'validation':>15}{'Fs_N':>7}{'max_abs':>9}{'max_signed':>11}{'mean':>9}{'rms':>9}"]
    for _, r in result.scores.iterrows():
        lines.append(f"{r.model:10}{r.validation:>15}{r.support_force_N:7.0f}{r.max_abs_mm:9.4f}"
                     f"{r.max_signed_mm:11.4f}{r.mean_mm:9.4f}{r.rms_mm:9.4f}")
    lines.append("overall (all forces):")
    for _, r in overall.iterrows():
        lines.append(f"{r.model:10}{r.validation:>15}  max_abs {r.max_abs_mm:.4f}  rms {r.rms_mm:.4f} mm")
    if "leave-one-out" in result.validations:
        lines.append(f"best out-of-sample (RMS): {result.best('leave-one-out')}")
    from thinwall.pipelines.sle import coverage_lines

    lines.append("intervals, coverage over all held-out points:")
    lines += coverage_lines(result)
    d2 = compare_with_d2(result).dropna()
    if not d2.empty:
        lines.append("D.2 Table 2 max error vs ours (in-sample):")
        for _, r in d2.iterrows():
            lines.append(f"  {r.model:10}{r.support_force_N:5.0f} N  D.2 {r.d2_max_error_mm:+.3f}  "
                         f"ours {r.max_signed_mm:+.4f} mm")
    for _, r in thesis_claims(result).iterrows():
        lines.append(wrap(f"[{r.validation}] {r.claim}: thesis {r.thesis}; ours {r.ours}", indent="  ",
                          subsequent="      "))
    if args.csv:
        lines.append(f"wrote {args.csv}")
    emit(args, payload.pop("results"), "\n".join(lines), **payload)
    return 0


def run_reproduce(args) -> int:
    from sle_models.reproduction import reproduce_peripheral_simulations

    if args.part is not None:
        from thinwall.parts import resolve_part

        part = resolve_part(args.part)
        if part.shipped != "thesis":
            raise InvalidParameterError(f"--part {args.part}: reproduce compares with the thesis's reported "
                                        f"numbers, which only the thesis part carries; use 'thinwall sle "
                                        "benchmark --part' to score the models against this part's measurements")
    numbers, details = reproduce_peripheral_simulations(step_mm=args.step)
    configs = [c for c in numbers.columns if c not in ("quantity", "unit", "thesis")]
    configurations = {c: details[c]["description"] for c in configs}
    lines = [f"{'quantity':44}{'unit':>5}{'thesis':>9}" + "".join(f"{c:>15}" for c in configs)]
    for _, r in numbers.iterrows():
        lines.append(f"{r.quantity:44}{r.unit:>5}{r.thesis:9.3f}" + "".join(f"{r[c]:15.4f}" for c in configs))
    for c in configs:
        lines.append(f"{c}: {details[c]['description']}")
    emit(args, numbers.to_dict(orient="records"), "\n".join(lines), configurations=configurations)
    return 0
