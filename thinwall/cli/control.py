"""``thinwall control``: support-robot controllers in closed loop (thesis §3.4, §4.2-4.3).

``thinwall control --controller NAME --case N ...`` runs one pass and its
unsupported baseline; ``thinwall control sweep NAME`` regenerates a study's
table with the thesis's numbers beside ours.
"""

from __future__ import annotations

import argparse
import math
import sys

from thinwall.cli._common import (MISSING, _finite_float, add_common_options, emit, format_table, nonnegative_float,
                                  positive_float, wrap)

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
    parser.add_argument("--case", type=int, choices=CASES, default=0,
                        help="robot position-error case of §4.3.3 (2 is a RECONSTRUCTED profile)")
    parser.add_argument("--path", default="straight", help="straight, rectangle or circle (§4.3.4.2)")
    parser.add_argument("--stiffness", metavar="MODEL",
                        help="stiffness map (thinwall stiffness models); default measured for straight, "
                             "separable for rectangle/circle")
    parser.add_argument("--stiffness-multiple", type=positive_float("--stiffness-multiple"), default=1.0,
                        help="multiple of the stiffness map (Eq 4.4)")
    parser.add_argument("--force-limit", type=positive_float("--force-limit"),
                        help="safe mode: cap the support force [N]")
    parser.add_argument("--safe", action="store_true", help="safe mode at the thesis's 350 N limit")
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
    parser.add_argument("--csv", metavar="FILE", help="write the per-sample series of the run")
    add_common_options(parser)
    parser.set_defaults(func=run)

    actions = parser.add_subparsers(dest="action", metavar="[sweep NAME]")
    sweep = actions.add_parser("sweep", help="regenerate a thesis study's table",
                               description="Regenerate a study: " + _STUDY_HELP + ". Prints our numbers with "
                               "the thesis's beside them; --json gives the rows.",
                               formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    sweep.add_argument("name", metavar="NAME", help="cases, stiffness, paths, immersion, peripheral or tuning")
    _add_numerics(sweep)
    sweep.add_argument("--csv", metavar="FILE", help="write the study's table")
    add_common_options(sweep)
    sweep.set_defaults(func=run_sweep)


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


def run(args) -> int:
    from thinwall.api import run_controller
    from thinwall_base.outputs import atomic_write_text, check_writable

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


def run_sweep(args) -> int:
    from controllers.studies import run_study
    from thinwall_base.outputs import atomic_write_text, check_writable

    if args.csv:
        check_writable(args.csv, force=args.force)
    progress = None
    bar = None
    try:
        from tqdm import tqdm

        bar = tqdm(desc=f"control sweep {args.name}", unit="run", file=sys.stderr, disable=not sys.stderr.isatty())

        def progress(label):
            bar.set_postfix_str(label)
            bar.update(1)
    except ImportError:  # pragma: no cover - tqdm is a dependency
        bar = None
    try:
        table = run_study(args.name, _settings(args), progress=progress)
    finally:
        if bar is not None:
            bar.close()
    if args.csv:
        atomic_write_text(args.csv, table.frame.to_csv(index=False, float_format="%.9g"), force=args.force)
    emit(args, table.rows(), _study_text(table), study=table.name, title=table.title, notes=list(table.notes))
    return 0
