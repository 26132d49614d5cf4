"""``thinwall control``: support-robot controllers in closed loop (thesis §3.4, §4.2-4.3).

``thinwall control --controller NAME --case N ...`` runs one pass and its
unsupported baseline; ``thinwall control sweep NAME`` regenerates a study's
table with the thesis's numbers beside ours.
"""

from __future__ import annotations

import argparse
import math

from thinwall.cli._common import (MISSING, _finite_float, add_common_options, emit, format_table, nonnegative_float,
                                  positive_float, progress_steps, wrap)

_STUDY_HELP = ("cases (Table 4.3), stiffness (Fig 4.20/4.21), paths (Table 4.4), immersion (Table 4.5), "
               "peripheral (§4.2.2), tuning (Eq 4.1/4.2)")


def _immersion(text: str) -> float:
    """argparse type: a radial immersion b/D in (0, 100] [%]."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(value) and 0 < value <= 100):
        raise argparse.ArgumentTypeError(f"radial immersion must lie in (0, 100] %, got {text!r}")
    return value


def _gain(option: str):
    """argparse type: a finite gain of either sign (the sign the plant needs is checked with the controller)."""
    return _finite_float(option, lambda value: True, "(either sign)")


def _add_model(parser) -> None:
    """``--model plate|solid`` with --part (thinwall.pipelines.control.part_stiffness_map) and its mesh options."""
    from thinwall.cli._solid import add_solid_model_options
    from thinwall.pipelines.solid import STIFFNESS_MODELS

    group = parser.add_argument_group("stiffness model with --part")
    group.add_argument("--model", choices=STIFFNESS_MODELS, default=None,
                       help="with --part: plate (the calibrated plate, the fast default; refused for a part with "
                       "[geometry]) or solid (the part's 3-D solid, valid up to the clamps)")
    add_solid_model_options(group)


def _part_model(args) -> dict:
    from thinwall.cli._solid import solid_options_from
    from thinwall_base.errors import InvalidParameterError

    if getattr(args, "part", None) is None and getattr(args, "model", None) is not None:
        raise InvalidParameterError("--model: needs --part (without it, --stiffness names the thesis's map)")
    return {"model": args.model, "solid_options": solid_options_from(args, args.model)}


def _add_numerics(parser) -> None:
    group = parser.add_argument_group("loop numerics")
    group.add_argument("--period", type=positive_float("--period"), default=0.01,
                       help="control period T (thesis: 10 ms, the Beckhoff PLC cycle) [s]")
    group.add_argument("--integrator", choices=("forward", "backward"), default="forward",
                       help="discrete integrator: forward (Simulink, reproduces Fig 4.7/4.10) or backward "
                            "(App. C.4 Eq 6.7 as printed)")
    group.add_argument("--delay", type=int, choices=(0, 1), default=0,
                       help="measurement delay in periods: 0 = the thesis's algebraic loop, 1 = a real PLC")
    group.add_argument("--angle-step", type=positive_float("--angle-step"), default=3.0,
                       help="spindle rotation between samples [deg]")


#: The controller names offered by --controller; checked against ``controllers.available_controllers()``
#: in tests/cli (not imported here: registering the subcommand must not load the controllers).
CONTROLLERS = ("none", "fcm", "fmm", "tcm", "fmm-gs", "tcm-ff", "planner")
#: The position-error cases offered by --case; checked against ``controllers.available_cases()`` in tests/cli.
CASES = (0, 1, 2)


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "control", help="simulate support-robot controllers (FCM, FMM, TCM, ...) in closed loop",
        description="Closed loop of a support controller along a tool path: the wall deflects under the support "
        "and cutting forces, the depth of cut follows (a' = a0 + (Fs - Fc)/k + delta_pe), the controller "
        "pushes every period. Prints mean SLE (> 0 undercut), improvement over the unsupported pass, support "
        "force, push and step-response times. 'thinwall control sweep NAME' regenerates a thesis study: "
        + _STUDY_HELP + ".",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument("--controller", choices=CONTROLLERS, default="none",
                        help="none, fcm (target force), fmm (Eq 4.1), tcm (Eq 4.2), fmm-gs (gain-scheduled), "
                             "tcm-ff (TCM + feedforward), planner (feedforward only)")
    parser.add_argument("--part", metavar="NAME|FILE",
                        help="run on a part (`thinwall part list` or a part file): its calibrated map, cut, "
                             "paths, position error and force limit; without it, the thesis studies' setup")
    parser.add_argument("--case", type=int, choices=CASES, default=None,
                        help="robot position-error case of §4.3.3 (2 is a RECONSTRUCTED profile); default 0")
    parser.add_argument("--position-error", metavar="CSV|CASE",
                        help="with --part: a CSV x_mm,error_mm or a thesis case (case0, case1, case2); "
                             "default the part's first")
    parser.add_argument("--path", default=None,
                        help="straight, rectangle or circle (§4.3.4.2); with --part also a CSV polyline "
                             "x_mm,y_mm; default straight (with --part: the part's first)")
    parser.add_argument("--gains", choices=("thesis", "tuned"), default="thesis",
                        help="with --part: the thesis's Eq 4.1/4.2 gains, or PI gains tuned for a 0.1 s settling "
                             "time on the part's stiffness range")
    parser.add_argument("--stiffness", metavar="MODEL",
                        help="stiffness map (thinwall stiffness models); default measured for straight, "
                             "separable for rectangle/circle")
    parser.add_argument("--stiffness-multiple", type=positive_float("--stiffness-multiple"), default=1.0,
                        help="multiple of the stiffness map (Eq 4.4)")
    parser.add_argument("--force-limit", type=positive_float("--force-limit"),
                        help="safe mode: cap the support force [N]")
    parser.add_argument("--safe", action="store_true", help="safe mode at the thesis's 350 N limit (with --part "
                        "the part's support.force_limit_N applies anyway)")
    parser.add_argument("--no-limit", action="store_true",
                        help="with --part: lift the part's support.force_limit_N (applied by default)")
    parser.add_argument("--radial-immersion", type=_immersion, default=100.0,
                        help="radial immersion b/D of the face cut, in (0, 100] [%%]")
    parser.add_argument("--target-force", type=nonnegative_float("--target-force"), help="FCM set-point (default 120 N) [N]")
    parser.add_argument("--operation", choices=("face", "peripheral"), default="face",
                        help="face milling (Table 4.2) or peripheral milling (Table 4.1)")
    parser.add_argument("--estimate", choices=("exact", "mean", "none"), default="mean",
                        help="position error known to planner/tcm-ff")
    gains = parser.add_argument_group("gains (default Eq 4.1 for fcm/fmm, Eq 4.2 for tcm; all three if any)")
    gains.add_argument("--kp", type=_gain("--kp"), help="proportional gain [mm/N for force loops, mm/mm for TCM]")
    gains.add_argument("--ki", type=_gain("--ki"), help="integral gain, per second [mm/(N s) or 1/s]")
    gains.add_argument("--kd", type=_gain("--kd"), default=None, help="derivative gain [mm s/N or s]")
    _add_numerics(parser)
    _add_model(parser)
    parser.add_argument("--csv", metavar="FILE", help="write the per-sample series of the run")
    add_common_options(parser)
    parser.set_defaults(func=run)

    actions = parser.add_subparsers(dest="action", metavar="[sweep NAME | sweep --part P | tune --part P]")
    sweep = actions.add_parser("sweep", help="regenerate a thesis study's table, or controllers x paths on a part",
                               description="Regenerate a study: " + _STUDY_HELP + ". Prints our numbers with "
                               "the thesis's beside them; --json gives the rows. With --part (and no NAME): "
                               "every controller on every path of the part.",
                               formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    sweep.add_argument("name", metavar="NAME", nargs="?",
                       help="cases, stiffness, paths, immersion, peripheral or tuning (not with --part)")
    sweep.add_argument("--part", metavar="NAME|FILE", help="controllers x paths on this part")
    sweep.add_argument("--controllers", default="none,fcm,fmm,tcm",
                       help="with --part: comma-separated controller names")
    sweep.add_argument("--paths", help="with --part: comma-separated paths (names or CSV); default the part's")
    sweep.add_argument("--position-error", metavar="CSV|CASE", help="with --part: as for thinwall control")
    sweep.add_argument("--safe", action="store_true", help="with --part: the part's limit (the default anyway)")
    sweep.add_argument("--no-limit", action="store_true",
                       help="with --part: lift the part's support.force_limit_N (applied by default)")
    _add_numerics(sweep)
    _add_model(sweep)
    sweep.add_argument("--csv", metavar="FILE", help="write the study's table")
    add_common_options(sweep)
    sweep.set_defaults(func=run_sweep)

    tune = actions.add_parser("tune", help="tune a PI loop for a settling time on a part's stiffness range",
                              description="PI gains (Kp = Ki T / 2, the design rule of Eq 4.1/4.2) that settle "
                              "within --settling at the slowest end of the part's stiffness range along the path, "
                              "checked at 9 stiffnesses from its minimum to its maximum.",
                              formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    tune.add_argument("--part", metavar="NAME|FILE", required=True, help="the part (`thinwall part list` or a file)")
    tune.add_argument("--controller", choices=[c for c in CONTROLLERS if c not in ("none", "planner")],
                      default="tcm", help="the feedback controller to tune")
    tune.add_argument("--settling", type=positive_float("--settling"), default=0.1,
                      help="2 %% settling-time target (thesis design: 0.1 s) [s]")
    tune.add_argument("--path", help="a named path or a CSV polyline; default the part's first")
    tune.add_argument("--position-error", metavar="CSV|CASE", help="as for thinwall control")
    _add_numerics(tune)
    _add_model(tune)
    add_common_options(tune, force=False)
    tune.set_defaults(func=run_tune)


def _settings(args):
    from controllers.loop import SimulationSettings

    return SimulationSettings(period_s=args.period, integrator=args.integrator,
                              feedback_delay_periods=args.delay, angle_step_deg=args.angle_step)


def _gains(args, controller: str):
    from controllers.pid import PIDGains, check_gain_signs
    from controllers.registry import SIGNALS, controller_spec, default_gains
    from thinwall_base.errors import InvalidParameterError

    if args.kp is None and args.ki is None and args.kd is None:
        return None
    spec = controller_spec(controller)
    if not spec.has_feedback:
        raise InvalidParameterError(f"--kp/--ki/--kd: controller {controller!r} has no feedback loop")
    base = default_gains(controller)
    unit, plant_sign, plant = SIGNALS[spec.signal]
    try:
        gains = PIDGains(kp=base.kp if args.kp is None else args.kp, ki=base.ki if args.ki is None else args.ki,
                         kd=base.kd if args.kd is None else args.kd, input_unit=unit)
        check_gain_signs(gains, plant_sign, controller=controller, plant=plant)
    except InvalidParameterError as exc:  # name the options, as every other bad value does
        raise InvalidParameterError(f"--kp/--ki/--kd: {exc}") from None
    return gains


def _check_names(args) -> None:
    """--path and --stiffness name known things (checked before any work; the error names the option)."""
    from stiffness.paths import available_paths
    from stiffness.registry import available_maps
    from thinwall_base.errors import UnknownModelError

    if args.path not in available_paths():
        raise UnknownModelError(f"--path: unknown path {args.path!r}; known paths: {', '.join(available_paths())}")
    if args.stiffness is not None and args.stiffness not in available_maps():
        raise UnknownModelError(f"--stiffness: unknown stiffness model {args.stiffness!r}; known models: "
                                f"{', '.join(available_maps())}")


def _text(payload: dict) -> str:
    lines = [f"controller {payload['controller']} ({payload['operation']} milling), case {payload['case']} "
             f"[{payload['position_error']}], path {payload['path']}, stiffness {payload['stiffness_model']} "
             f"x{payload['stiffness_multiple']:g}" + (f", force limit {payload['force_limit_N']:g} N"
                                                       if payload["force_limit_N"] else ""),
             f"  mean SLE            {payload['mean_sle_mm']:.4e} mm (unsupported {payload['unsupported_mean_sle_mm']:.4e} mm, "
             f"improvement {payload['improvement_pct']:.1f} %)",
             f"  RMS / max |SLE|     {payload['rms_sle_mm']:.4e} / {payload['max_abs_sle_mm']:.4e} mm",
             f"  support force       mean {payload['mean_support_force_N']:.1f} N, max {payload['max_support_force_N']:.1f} N",
             f"  push                mean {payload['mean_push_mm'] * 1e3:.2f} um",
             _step_line(payload),
             f"  contact lost        {payload['contact_lost']}"]
    for event in payload["contact"]["events"]:
        lines.append(f"    {event['kind']}: first at t = {event['first_time_s']:.4f} s, X = {event['first_x_mm']:.2f} mm, "
                     f"Y = {event['first_y_mm']:.2f} mm ({event['detected_by']}; {event['description']})")
    lines += [wrap(n, indent="  note: ", subsequent="        ") for n in payload["notes"]]
    return "\n".join(lines)


def _step_line(payload: dict) -> str:
    """The step-response line; a pass without a feedback loop has no step response."""
    rise, settling = payload["rise_time_s"], payload["settling_time_s"]
    if math.isnan(rise) and math.isnan(settling):
        return f"  step response       {MISSING} (controller {payload['controller']} has no feedback loop)"
    return f"  step response       rise {rise:.3g} s, settling {settling:.3g} s"


#: A study's row labels are among its first this many columns. [-]
_LABEL_COLUMNS = 3


def _study_text(table) -> str:
    """A study's table in blocks of columns that fit 100 characters (the row labels repeated), notes below."""
    rows = table.rows()
    # the row labels: the first columns up to the last text column among them (case, path, controller)
    columns = list(rows[0]) if rows else []
    text = [i for i, c in enumerate(columns[:_LABEL_COLUMNS]) if all(isinstance(r[c], str) for r in rows)]
    keys = text[-1] + 1 if text else 0
    notes = [wrap(n, indent="  - ", subsequent="    ") for n in table.notes]
    return f"{table.title}\n{format_table(rows, keys=keys)}\n" + ("notes:\n" + "\n".join(notes) + "\n" if notes else "")


def _position_error(text):
    """--position-error: a thesis case name or number stays a case; anything else is a CSV path."""
    if text is None:
        return None
    if text.isdigit():
        return int(text)
    return text


def run_part(args) -> int:
    """``thinwall control --part P``: one controller on the part (thinwall.pipelines.control)."""
    from thinwall.parts import resolve_part
    from thinwall.pipelines.control import run_controller_for_part
    from thinwall_base.errors import InvalidParameterError
    from thinwall_base.outputs import atomic_write_text, check_writable

    for option, value in (("--case", args.case), ("--stiffness", args.stiffness)):
        if value is not None:
            raise InvalidParameterError(f"{option}: not with --part (use --position-error; the part's "
                                        "calibrated map is used, or its solid with --model solid)")
    if args.stiffness_multiple != 1.0 or args.radial_immersion != 100.0 or args.operation != "face":
        raise InvalidParameterError("--stiffness-multiple/--radial-immersion/--operation: not with --part "
                                    "(the part's map and cut are used)")
    if args.no_limit and (args.safe or args.force_limit is not None):
        raise InvalidParameterError("--no-limit: not with --safe or --force-limit")
    if args.csv:
        check_writable(args.csv, force=args.force)
    part = resolve_part(args.part)
    run = run_controller_for_part(part, args.controller, path=args.path,
                                  position_error=_position_error(args.position_error),
                                  safe=not args.no_limit, force_limit_N=args.force_limit,
                                  gains="tuned" if args.gains == "tuned" else _gains(args, args.controller),
                                  target_force_N=args.target_force, position_error_estimate=args.estimate,
                                  settings=_settings(args), **_part_model(args))
    if args.csv:
        atomic_write_text(args.csv, run.result.frame().to_csv(index=False, float_format="%.9g"), force=args.force)
    payload = run.payload()
    # the thesis run's document: the record, and gains/contact/step/step_metrics beside it (issue 20 §3)
    details = {k: v for k, v in payload.items() if k not in ("results", "warnings", "inputs")}
    emit(args, payload["results"], run.to_text(), warnings=payload["warnings"],
         inputs={"part": args.part, **payload.get("inputs", {})}, **details)
    return 0


def run(args) -> int:
    from thinwall.api import run_controller
    from thinwall_base.outputs import atomic_write_text, check_writable

    if args.part is not None:
        return run_part(args)
    _part_model(args)   # refuses --model without --part
    if args.gains != "thesis":
        from thinwall_base.errors import InvalidParameterError

        raise InvalidParameterError("--gains tuned: needs --part (tuning runs on a part's stiffness range)")
    if args.position_error is not None:
        from thinwall_base.errors import InvalidParameterError

        raise InvalidParameterError("--position-error: needs --part (without it, use --case)")
    if args.no_limit:
        from thinwall_base.errors import InvalidParameterError

        raise InvalidParameterError("--no-limit: needs --part (without it no limit applies unless --safe)")
    args.case = 0 if args.case is None else args.case
    args.path = "straight" if args.path is None else args.path
    _check_names(args)
    if args.csv:
        check_writable(args.csv, force=args.force)
    force_limit = args.force_limit
    if args.safe and force_limit is None:
        import calibration_data

        params, _ = calibration_data.load_parameters("controller_gains")
        force_limit = float(params["safe_mode"]["force_limit_N"])
    result = run_controller(args.controller, args.case, settings=_settings(args), path=args.path,
                            stiffness_model=args.stiffness, stiffness_multiple=args.stiffness_multiple,
                            force_limit_N=force_limit, radial_immersion_pct=args.radial_immersion,
                            target_force_N=args.target_force, gains=_gains(args, args.controller),
                            position_error_estimate=args.estimate, operation=args.operation)
    if args.csv:
        atomic_write_text(args.csv, result.to_frame().to_csv(index=False, float_format="%.9g"), force=args.force)
    # one record of scalars (controllers.runs.JSON_KEYS first), the nested details beside it; the run's
    # notes (a RECONSTRUCTED input, ...) are its warnings
    text = _text({**result.results[0], **result.details, "notes": result.warnings})
    emit(args, result.results, text, warnings=result.warnings, **result.details)
    return 0


def run_sweep_part(args) -> int:
    """``thinwall control sweep --part P``: controllers x paths on the part."""
    from thinwall.parts import resolve_part
    from thinwall.pipelines.control import sweep_for_part
    from thinwall_base.errors import InvalidParameterError
    from thinwall_base.outputs import atomic_write_text, check_writable

    if args.name is not None:
        raise InvalidParameterError(f"control sweep: give a study NAME or --part, not both (got {args.name!r})")
    if args.no_limit and args.safe:
        raise InvalidParameterError("--no-limit: not with --safe")
    if args.csv:
        check_writable(args.csv, force=args.force)
    part = resolve_part(args.part)
    controllers = [c.strip() for c in args.controllers.split(",") if c.strip()]
    unknown = [c for c in controllers if c not in CONTROLLERS]
    if unknown:
        raise InvalidParameterError(f"--controllers: unknown controller(s) {', '.join(unknown)}; known: "
                                    f"{', '.join(CONTROLLERS)}")
    paths = None if args.paths is None else [p.strip() for p in args.paths.split(",") if p.strip()]
    progress, close = progress_steps(f"control sweep --part {args.part}", unit="run")
    try:
        sweep = sweep_for_part(part, controllers, paths, position_error=_position_error(args.position_error),
                               safe=not args.no_limit, settings=_settings(args), progress=progress,
                               **_part_model(args))
    finally:
        close()
    payload = sweep.payload()
    if args.csv:
        import pandas as pd

        atomic_write_text(args.csv, pd.DataFrame(payload["results"]).to_csv(index=False, float_format="%.9g"),
                          force=args.force)
    emit(args, payload["results"], sweep.to_text(), warnings=payload["warnings"],
         inputs={"part": args.part, **payload.get("inputs", {})}, step_metrics=payload["step_metrics"])
    return 0


def run_tune(args) -> int:
    """``thinwall control tune --part P``: PI gains for a settling time on the part's stiffness range."""
    from thinwall.parts import resolve_part
    from thinwall.pipelines.control import tune_for_part

    part = resolve_part(args.part)
    tuning = tune_for_part(part, args.controller, settling_s=args.settling, path=args.path,
                           position_error=_position_error(args.position_error), settings=_settings(args),
                           **_part_model(args))
    payload = tuning.payload()
    emit(args, payload["results"], tuning.to_text(), warnings=payload["warnings"],
         inputs={"part": args.part, **payload.get("inputs", {})})
    return 0


def run_sweep(args) -> int:
    from controllers.studies import run_study
    from thinwall_base.errors import InvalidParameterError
    from thinwall_base.outputs import atomic_write_text, check_writable

    if args.part is not None:
        return run_sweep_part(args)
    _part_model(args)
    if args.name is None:
        raise InvalidParameterError("control sweep: give a study NAME (" + _STUDY_HELP + ") or --part")
    if args.csv:
        check_writable(args.csv, force=args.force)
    progress, close = progress_steps(f"control sweep {args.name}", unit="run")
    try:
        table = run_study(args.name, _settings(args), progress=progress)
    finally:
        close()
    if args.csv:
        atomic_write_text(args.csv, table.frame.to_csv(index=False, float_format="%.9g"), force=args.force)
    emit(args, table.rows(), _study_text(table), study=table.name, title=table.title, notes=list(table.notes))
    return 0
