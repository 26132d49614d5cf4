"""``thinwall simulate``: virtual machining of one peripheral pass in the time domain."""

from __future__ import annotations

import argparse
import math

from thinwall.cli._common import add_common_options, emit, nonnegative_float, positive_float, positive_int
from thinwall.cli._options import add_dask_options, add_mode_option, add_support_contact_options, \
    add_tool_tip_options
from thinwall_base.errors import InvalidParameterError

__all__ = ["register", "run", "run_sweep", "parse_x_range"]

#: Most passes one sweep simulates. [-]
MAX_SWEEP_PASSES = 10_000
LOOP_CONTROLLERS = ("fcm", "fmm", "tcm")  # thinwall.pipelines.simulate.LOOP_CONTROLLERS (kept import-free here)


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "simulate", help="virtual machining: time-domain simulation of a (supported) peripheral pass",
        description="Simulate one peripheral down-milling pass in the time domain: the wall's modes at every "
        "axial disc of the cut and at the support head, the regenerative chip of every disc of every flute "
        "(helix, runout, corner radius; a flute whose chip would be negative leaves the cut), the support "
        "head's unilateral contact (it can lose contact) and, with --controller, the robot's force controller "
        "in the loop. Prints the machined surface (SLE over x and height), the forces, contact loss and the "
        "chatter verdict (once-per-tooth sampling: non-synchronous energy and growth; the chatter frequency). "
        "The wall comes from --part (the FE plate of the part's wall) or from --mode values at the cutting point.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    src = parser.add_argument_group("the wall and the cut")
    src.add_argument("--part", metavar="NAME|FILE", help="a shipped part or part file: its scenario, the FE plate of "
                     "its wall (--modes modes) and its [support] contact")
    src.add_argument("--scenario", metavar="NAME|FILE.toml",
                     help="tool, cut and coefficients (default scenario_peripheral; not with --part)")
    add_mode_option(src, extra="; with --scenario")
    src.add_argument("--modes", type=positive_int("--modes"), default=6, help="FE modes kept with --part")
    add_tool_tip_options(src)
    src.add_argument("--rpm", type=positive_float("--rpm"), help="spindle speed (default the scenario's) [rpm]")
    src.add_argument("--depth", type=nonnegative_float("--depth"),
                     help="axial depth of cut (default the scenario's) [mm]")
    src.add_argument("--radial-depth", type=positive_float("--radial-depth"),
                     help="radial depth of cut (default the scenario's) [mm]")
    src.add_argument("--x", default=None, metavar="START:STOP",
                     help="the pass along Xw (default 0:-250, the thesis wall's length; with --part its length) [mm]")
    src.add_argument("--y", type=float, help="probing line Yw inside the cut (default: with --part its "
                     "process.probe_y_mm, else -6 or the middle of a shallower cut) [mm]")
    sup = parser.add_argument_group("support head")
    sup.add_argument("--support-force", type=nonnegative_float("--support-force"), default=0.0,
                     help="push of the head on the wall at rest, the preload (0 with no stiffness: unsupported) [N]")
    add_support_contact_options(sup, stiffness_default="the part's support.contact_stiffness_N_per_mm, else the "
                                "anchored ball caster of stability.support")
    sup.add_argument("--support-fixed-x", type=float, metavar="X",
                     help="a fixed head (a pad) at Xw = X instead of one moving with the tool [mm]")
    sup.add_argument("--bilateral", action="store_true", help="let the head pull (a check: no contact loss)")
    sup.add_argument("--controller", choices=LOOP_CONTROLLERS,
                     help="support controller in the loop (thesis gains, 10 ms period); fcm holds the preload")
    num = parser.add_argument_group("numerics")
    num.add_argument("--steps-per-tooth", type=positive_int("--steps-per-tooth"),
                     help="time steps per tooth period (default: 100, or more where the highest mode, with the head "
                     "on, needs 20 per its period)")
    num.add_argument("--disc-height", type=positive_float("--disc-height"), default=0.1, help="axial disc height [mm]")
    num.add_argument("--x-step", type=positive_float("--x-step"), default=1.0,
                     help="bin width of the machined surface along X [mm]")
    num.add_argument("--height-step", type=positive_float("--height-step"), default=1.0,
                     help="spacing of the heights listed in --json [mm]")
    num.add_argument("--max-steps", type=positive_int("--max-steps"), default=5_000_000,
                     help="refuse longer passes (the message says how long they would take)")
    num.add_argument("--engine", choices=("numba", "numpy"), default="numba",
                     help="compiled kernel or the NumPy step loop (same results, about 100x slower)")
    num.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    swp = parser.add_argument_group("sweeps of passes (one pass per speed x depth x start; no --png)")
    swp.add_argument("--sweep-rpm", metavar="START:STOP:STEP", help="spindle speeds of the sweep [rpm]")
    swp.add_argument("--sweep-depth", metavar="START:STOP:STEP", help="axial depths of the sweep [mm]")
    swp.add_argument("--sweep-x", metavar="START:STOP:STEP",
                     help="where the passes start along Xw, each --pass-length long toward --x's STOP [mm]")
    swp.add_argument("--pass-length", type=positive_float("--pass-length"), default=20.0,
                     help="length of each pass of a sweep [mm]")
    add_dask_options(parser, what="the passes")
    out = parser.add_argument_group("output")
    out.add_argument("--png", metavar="FILE", help="figures: surface image, probing line vs static/frequency/EPM, "
                     "forces, spectrum")
    add_common_options(out)
    parser.set_defaults(func=run)


def parse_x_range(text: str) -> tuple[float, float]:
    parts = text.split(":")
    try:
        start, stop = (float(p) for p in parts)
    except ValueError:
        raise InvalidParameterError(f"--x: expected START:STOP in mm, got {text!r}") from None
    if not (math.isfinite(start) and math.isfinite(stop)) or start == stop:
        raise InvalidParameterError(f"--x: START and STOP must be finite and differ, got {text!r}")
    return start, stop


def _inputs(args):
    """(scenario, wall, head, probing line, shortcut inputs, inputs dict, warnings)."""
    from forcecoef.scenario import load_scenario
    from thinwall.pipelines.simulate import scenario_at, support_head, wall_from_modes, wall_from_part

    warnings, inputs = [], {}
    if args.part is not None:
        if args.scenario or args.mode:
            raise InvalidParameterError("--part takes its scenario and its wall from the part file: drop "
                                        "--scenario/--mode")
        from thinwall.parts import resolve_part
        from thinwall.pipelines.stability import support_contact

        part = resolve_part(args.part)
        scenario = part.scenario()
        wall, dyn = wall_from_part(part, args.modes)
        # the part's head law at the push given (stiffness.contact, issue 18), not at its reference force
        contact = support_contact(part, stiffness_N_per_mm=args.support_stiffness,
                                  damping_Ns_per_mm=args.support_damping, force_N=args.support_force or None)
        k_s, c_s, source = contact.stiffness_N_per_mm, contact.damping_Ns_per_mm, contact.source
        length = float(part.wall_spec.length_mm)
        x_default = (0.0, -length)
        probe = float(part.process.probe_y_mm)
        from stiffness.modal import point_frf

        shortcut = {"stiffness_map": dyn.map,
                    "frf_at": lambda x: point_frf(dyn.map, x, probe, modes=dyn.basis, damping="modal",
                                                  damping_ratio=dyn.damping_ratio)}
        inputs |= {"part": args.part, "wall": wall.source}
        warnings += [f"{part.label}: {w}" for w in part.warnings]
    else:
        if not args.mode:
            raise InvalidParameterError("give the wall as --part P, or as --mode FN,ZETA,K (repeatable) with "
                                        "--scenario")
        scenario = load_scenario(args.scenario or "scenario_peripheral")
        wall, frf = wall_from_modes(args.mode)
        k_s, c_s, source = args.support_stiffness, args.support_damping, "--support-stiffness"
        x_default, probe = (0.0, -250.0), None
        shortcut = {"frf_at": lambda x: frf}
        inputs |= {"scenario": args.scenario or "scenario_peripheral", "wall": wall.source}
    tool_frf = args.tool_frf or (part.measurements.tool_frf if args.part is not None else None)
    if args.tool_mode or tool_frf:
        from thinwall.pipelines.simulate import with_tool_tip

        wall, frf_at, described, more = with_tool_tip(wall, shortcut.get("frf_at"), tool_modes=args.tool_mode,
                                                      tool_frf=None if args.tool_mode else tool_frf)
        shortcut = {**shortcut, "frf_at": frf_at}
        inputs["tool_tip"] = described
        warnings += more
    scenario = scenario_at(scenario, rpm=args.rpm, radial_depth_mm=args.radial_depth)
    depth = scenario.cut.axial_depth_mm if args.depth is None else args.depth
    if depth > 0:
        scenario = scenario_at(scenario, depth_mm=depth)
    x_range = parse_x_range(args.x) if args.x else x_default
    if args.y is not None:
        probe = args.y
    elif probe is None:
        probe = -6.0
    if depth > 0 and not -depth <= probe <= 0:
        if args.y is not None:
            raise InvalidParameterError(f"--y {probe:g}: outside the cut, which machines Yw = 0 .. {-depth:g} mm")
        probe = -depth / 2
    if not args.support_force and args.support_stiffness is None:
        k_s = 0.0  # a part's [support] contact law alone does not put a head on the wall: --support-force does
    head = support_head(stiffness_N_per_mm=k_s, damping_Ns_per_mm=c_s, preload_N=args.support_force,
                        fixed_x_mm=args.support_fixed_x, bilateral=args.bilateral, height_mm=probe, source=source)
    if args.controller and head is None:
        raise InvalidParameterError("--controller needs a support head: give --support-force (and "
                                    "--support-stiffness)")
    return scenario, wall, head, depth, x_range, probe, shortcut, inputs, warnings


def _records(result, height_step: float):
    import numpy as np

    y = result.surface_y_mm
    picks = sorted({int(np.argmin(np.abs(y - level))) for level in
                    np.arange(y.max(), y.min() - 1e-9, -height_step)} | {0, y.size - 1})
    rows = []
    for i, xv in enumerate(result.surface_x_mm):
        for d in picks:
            value = result.surface_sle_mm[i, d]
            rows.append({"x_mm": float(xv), "y_mm": float(y[d]),
                         "sle_mm": float(value) if np.isfinite(value) else None})
    return rows


def run(args) -> int:
    import numpy as np

    from simulation import simulate_pass
    from thinwall_base.outputs import atomic_write_bytes, check_writable

    if args.sweep_rpm or args.sweep_depth or args.sweep_x:
        return run_sweep(args)
    if args.workers is not None or args.scheduler is not None:
        raise InvalidParameterError("--workers/--scheduler run the passes of a sweep: give --sweep-rpm, "
                                    "--sweep-depth or --sweep-x")
    if args.png:
        check_writable(args.png, force=args.force)
    scenario, wall, head, depth, (x0, x1), probe, shortcut, inputs, warnings = _inputs(args)
    steps = _steps(args, scenario, wall, head, (x0, 0.5 * (x0 + x1), x1), probe)
    controller = None
    if args.controller:
        from thinwall.pipelines.simulate import PIDSupportController

        g_ss = wall.head_compliance_mm_per_N(x0 if head.fixed_x_mm is None else head.fixed_x_mm, probe)
        controller = PIDSupportController(args.controller, initial_push_mm=head.initial_push_mm(g_ss),
                                          target_force_N=head.preload_N)
    step, close = (lambda label: None), (lambda: None)
    if not args.no_progress and not args.json:
        from thinwall.cli._common import progress_steps

        step, close = progress_steps("simulate", total=100, unit="%", log_every=10)
    done = [0]

    def progress(fraction):
        while done[0] < int(100 * fraction):
            done[0] += 1
            step(f"{done[0]} %")

    try:
        result = simulate_pass(scenario, wall, axial_depth_mm=depth, x_start_mm=x0, x_stop_mm=x1, head=head,
                               controller=controller, steps_per_tooth=steps,
                               disc_height_mm=args.disc_height, x_step_mm=args.x_step, reference_y_mm=probe,
                               max_steps=args.max_steps, engine=args.engine, progress=progress)
    finally:
        close()
    warnings += result.warnings
    summary = {"kind": "summary", **result.summary()}
    summary["chatter_frequency_Hz"] = result.chatter.frequency_Hz if result.chatter.chatter else None
    shortcuts = {}
    if depth > 0 and not result.diverged:
        xs, line = result.sle_along(probe)
        probe = float(result.surface_y_mm[int(np.argmin(np.abs(result.surface_y_mm - probe)))])  # the disc's line
        try:
            shortcuts = _shortcuts(scenario, xs, probe, head, shortcut)
        except Exception as exc:  # the comparison is a side output: say why it is missing, keep the simulation
            warnings.append(f"shortcut models not evaluated: {exc}")
        summary["probe_y_mm"] = probe
        summary["probe_max_sle_mm"] = float(np.nanmax(np.abs(line))) if np.any(np.isfinite(line)) else None
        for name, values in shortcuts.items():
            summary[f"{name}_max_sle_mm"] = float(np.max(np.abs(values)))
    if args.png:
        from reports.figures_simulation import simulation_png

        title = (f"{scenario.cut.rpm:g} rpm, a = {depth:g} mm, b = {scenario.cut.radial_depth_mm:g} mm"
                 + (f", head {head.preload_N:g} N" if head else ", unsupported"))
        atomic_write_bytes(args.png, simulation_png(result, probe_y_mm=probe, shortcuts=shortcuts, title=title),
                           force=args.force)
    records = [{"kind": "surface", **r} for r in _records(result, args.height_step)] + [summary]
    emit(args, records, _text(result, summary, shortcuts, probe, args.png), warnings=warnings,
         inputs={**inputs, **result.inputs})
    return 0


def _steps(args, scenario, wall, head, x_mm, y_mm) -> int:
    """--steps-per-tooth, or 100 and more where the highest mode (head on) needs 20 steps per its period."""
    from simulation import minimum_steps_per_tooth

    if args.steps_per_tooth is not None:
        return args.steps_per_tooth
    tooth_period = 60.0 / (scenario.tool.flutes * scenario.cut.rpm)
    return minimum_steps_per_tooth(wall, tooth_period, head=head, x_mm=x_mm, y_mm=y_mm, least=100)


def run_sweep(args) -> int:
    """``thinwall simulate --sweep-rpm/--sweep-depth/--sweep-x``: one summary per pass (serial or on Dask)."""
    import time

    from simulation.sweep import sweep_cases, sweep_passes
    from thinwall.cli._common import format_table
    from thinwall.cli.lobes import dask_client, parse_range

    if args.png or args.controller:
        raise InvalidParameterError("a sweep writes no --png and runs no --controller: drop them, or simulate "
                                    "one pass")
    if args.workers is not None and args.scheduler is not None:
        raise InvalidParameterError("give --workers N (a local cluster) or --scheduler ADDRESS, not both")
    scenario, wall, head, depth, (x0, x1), probe, _, inputs, warnings = _inputs(args)
    rpm = parse_range(args.sweep_rpm, "--sweep-rpm", positive=True, most=1000) if args.sweep_rpm else [
        scenario.cut.rpm]
    depths = parse_range(args.sweep_depth, "--sweep-depth", positive=True, most=1000) if args.sweep_depth else [
        depth]
    direction = -1.0 if x1 < x0 else 1.0
    starts = parse_range(args.sweep_x, "--sweep-x", positive=False, most=1000) if args.sweep_x else [x0]
    cases = sweep_cases(rpm, depths, starts, args.pass_length, direction=direction)
    if len(cases) > MAX_SWEEP_PASSES:
        raise InvalidParameterError(f"the sweep has {len(cases):,} passes, over the limit of {MAX_SWEEP_PASSES:,}: "
                                    "take coarser steps")
    begun = time.perf_counter()
    with dask_client(args) as client:
        records = sweep_passes(scenario, wall, cases, probe_y_mm=probe, head=head,
                               steps_per_tooth=args.steps_per_tooth, client=client,
                               disc_height_mm=args.disc_height, max_steps=args.max_steps, engine=args.engine)
    seconds = time.perf_counter() - begun
    for r in records:
        warnings += [f"pass {r['rpm']:g} rpm, a = {r['axial_depth_mm']:g} mm, x = {r['x_start_mm']:g}: {w}"
                     for w in ([r["error"]] if "error" in r else r.get("warnings", []))]
    rows = [{"kind": "pass", **{k: v for k, v in r.items() if k != "warnings"}} for r in records]
    n_chatter = sum(1 for r in rows if r.get("chatter"))
    where = ("serially" if args.workers is None and args.scheduler is None else
             f"on {args.workers} local Dask workers" if args.workers else f"on {args.scheduler}")
    shown = [{"rpm": r["rpm"], "depth_mm": r["axial_depth_mm"], "x_start_mm": r["x_start_mm"],
              "verdict": "error" if "error" in r else "CHATTER" if r["chatter"] else "stable",
              "chatter_Hz": r.get("chatter_frequency_Hz"), "probe_max_sle_mm": r.get("probe_max_sle_mm"),
              "contact_lost": (len(r["contact_lost_mm"]) if head is not None and "error" not in r else None)}
             for r in rows]
    text = "\n".join([f"{len(rows)} passes of {args.pass_length:g} mm simulated {where} in {seconds:.1f} s: "
                      f"{n_chatter} chatter, {len(rows) - n_chatter} stable or refused", format_table(shown)])
    emit(args, rows, text, warnings=warnings,
         inputs={**inputs, "sweep": {"rpm": [float(v) for v in rpm], "axial_depth_mm": [float(v) for v in depths],
                                     "x_start_mm": [float(v) for v in starts], "pass_length_mm": args.pass_length,
                                     "workers": args.workers, "scheduler": args.scheduler,
                                     "seconds": round(seconds, 3)}})
    return 0


def _shortcuts(scenario, xs, probe, head, shortcut):
    from thinwall.pipelines.simulate import shortcut_sle

    fs = head.preload_N if head is not None else 0.0
    return shortcut_sle(scenario, xs, probe, fs, **shortcut)


def _text(result, summary, shortcuts, probe, png) -> str:
    import numpy as np

    from thinwall.cli._common import format_table

    lines = [f"simulated {abs(result.x_mm[-1] - result.x_mm[0]):.4g} mm of pass: {result.time_s.size:,} steps "
             f"({result.steps_per_tooth} per tooth, dt = {result.dt_s * 1e6:.3g} us), {result.n_discs} discs, "
             f"engine {result.engine}"]
    verdict = "CHATTER" if summary["chatter"] else "stable"
    if summary["chatter"]:
        verdict += f" at {summary['chatter_frequency_Hz']:.1f} Hz" if summary["chatter_frequency_Hz"] else ""
    lines.append(f"verdict: {verdict} (non-synchronous ratio {result.chatter.non_synchronous_ratio:.2e}, growth "
                 f"{result.chatter.growth_per_tooth:+.2e} per tooth)" + ("; DIVERGED" if result.diverged else ""))
    lines.append(f"max |SLE| over the surface: {summary['max_sle_mm']:.4g} mm; max cutting force "
                 f"{summary['max_force_y_N']:.4g} N")
    if result.supported:
        stretches = result.contact_lost_mm
        if not stretches:
            lost = "never"
        elif len(stretches) <= 4:
            lost = ", ".join(f"{a:.4g}..{b:.4g}" for a, b in stretches)
        else:
            lost = (f"{len(stretches)} stretches from {stretches[0][0]:.4g} to {stretches[-1][1]:.4g} "
                    f"({100 * float(np.mean(~result.in_contact)):.0f} % of the time; --json lists them)")
        lines.append(f"support force {summary['min_support_force_N']:.4g} .. {summary['max_support_force_N']:.4g} N; "
                     f"head lost contact at x [mm]: {lost}")
    xs, line = result.sle_along(probe)
    picks = np.unique(np.linspace(0, xs.size - 1, min(xs.size, 6)).round().astype(int))
    rows = [{"x_mm": float(xs[i]), "simulation_sle_mm": float(line[i]),
             **{f"{k}_sle_mm": float(v[i]) for k, v in shortcuts.items()}} for i in picks]
    lines.append(f"SLE along Yw = {summary.get('probe_y_mm', probe):g} mm:")
    lines.append(format_table(rows))
    if png:
        lines.append(f"wrote {png}")
    return "\n".join(lines)
