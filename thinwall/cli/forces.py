"""``thinwall forces``: cutting-force histories of one cut (thesis Eq 3.1-3.8)."""

from __future__ import annotations

import argparse

from thinwall.cli._common import add_common_options, emit, parse_float_list, positive_float, positive_int
from thinwall_base.errors import InvalidParameterError

_TOOL_OPTIONS = {  # option dest -> Tool field
    "flutes": "flutes", "diameter": "diameter_mm", "helix": "helix_deg",
    "corner_radius": "corner_radius_mm", "runout": "runout_mm", "runout_angle": "runout_angle_deg",
}
_CUT_OPTIONS = {"feed": "feed_mm_per_tooth", "rpm": "rpm", "axial_depth": "axial_depth_mm",
                "radial_depth": "radial_depth_mm", "milling": "milling"}
_COEFF_OPTIONS = ("ktc", "krc", "kac", "kte", "kre", "kae")


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "forces", help="simulate cutting-force histories of one cut",
        description="Simulate the forces on the tool (tool frame: X feed, Y normal to the wall, "
        "Z tool axis) with the mechanistic model of thesis Eq 3.1-3.8. Start from a scenario "
        "(--scenario scenario_peripheral | scenario_face | scenario_face_positive_helix | FILE.toml) "
        "and override any value, or give every value as options.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument("--scenario", metavar="NAME|FILE.toml",
                        help="shipped scenario name or a TOML file with [tool], [cut], [coefficients]")
    parser.add_argument("--part", metavar="NAME|FILE",
                        help="start from a part's process (its scenario and coefficients) instead of --scenario")
    parser.add_argument("--coefficients", metavar="FILE.json",
                        help="coefficients from `thinwall fit --out` (coefficients.json); --group picks one")
    parser.add_argument("--group", help="with --coefficients: the fit group (e.g. 4300)")
    tool = parser.add_argument_group("tool")
    tool.add_argument("--flutes", type=positive_int("--flutes"), help="number of flutes N [-]")
    tool.add_argument("--diameter", type=positive_float("--diameter"), help="tool diameter D [mm]")
    tool.add_argument("--helix", type=float, help="helix angle; its sign multiplies Kac [deg]")
    tool.add_argument("--pitch", metavar="P1,P2,...", help="uneven pitch: angles between flutes, sum 360 [deg]")
    tool.add_argument("--corner-radius", type=float, help="corner (bull-nose) radius [mm]")
    tool.add_argument("--runout", type=float, help="radial runout (axis offset) [mm]")
    tool.add_argument("--runout-angle", type=float, help="angle of the runout offset from flute 1 [deg]")
    cut = parser.add_argument_group("cut")
    cut.add_argument("--feed", type=positive_float("--feed"), help="feed per tooth c [mm]")
    cut.add_argument("--rpm", type=positive_float("--rpm"), help="spindle speed [rev/min]")
    cut.add_argument("--axial-depth", type=positive_float("--axial-depth"), help="axial depth a [mm]")
    cut.add_argument("--radial-depth", type=positive_float("--radial-depth"), help="radial depth b [mm]")
    cut.add_argument("--milling", choices=("up", "down"), help="up (conventional) or down (climb)")
    coeff = parser.add_argument_group("coefficients (Kc in N/mm^2, Ke in N/mm)")
    for name in _COEFF_OPTIONS:
        coeff.add_argument(f"--{name}", type=float, help=f"{name[0].upper()}{name[1:]}")
    res = parser.add_argument_group("resolution and output")
    res.add_argument("--steps-per-rev", type=positive_int("--steps-per-rev"), default=360,
                     help="angular samples per revolution")
    res.add_argument("--revolutions", type=positive_float("--revolutions"), default=1.0,
                     help="length of the history in spindle revolutions")
    res.add_argument("--discs", type=positive_int("--discs"),
                     help="axial discs (default: 0.1 mm thick, at least 10)")
    res.add_argument("--csv", metavar="FILE",
                     help="write angle_deg,time_s,Fx_N,Fy_N,Fz_N (plus torque_Nmm,power_W)")
    add_common_options(res)
    parser.set_defaults(func=run)


def build_inputs(args):
    """Tool, Cut, CuttingCoefficients from --scenario plus overriding options."""
    from forcecoef.model import Cut, CuttingCoefficients, Tool
    from forcecoef.scenario import load_scenario

    tool_kw, cut_kw, coeff_kw = {}, {}, {}
    if args.scenario and args.part:
        raise InvalidParameterError("--scenario: not with --part (the part names its scenario)")
    if args.group is not None and args.coefficients is None:
        raise InvalidParameterError("--group: needs --coefficients FILE.json")
    base = None
    if args.part:
        from thinwall.parts import resolve_part

        base = resolve_part(args.part).scenario()
    elif args.scenario:
        base = load_scenario(args.scenario)
    if base is not None:
        tool_kw = {f: getattr(base.tool, f) for f in _TOOL_OPTIONS.values()} | {"pitch_deg": base.tool.pitch_deg}
        cut_kw = {f: getattr(base.cut, f) for f in _CUT_OPTIONS.values()}
        coeff_kw = {n: getattr(base.coefficients, n) for n in _COEFF_OPTIONS}
    for option, field in _TOOL_OPTIONS.items():
        if getattr(args, option) is not None:
            tool_kw[field] = getattr(args, option)
    if args.pitch is not None:
        tool_kw["pitch_deg"] = tuple(parse_float_list(args.pitch, option="--pitch"))
    for option, field in _CUT_OPTIONS.items():
        if getattr(args, option) is not None:
            cut_kw[field] = getattr(args, option)
    if args.coefficients is not None:
        from thinwall.parts.load import read_fit_coefficients

        _, fitted = read_fit_coefficients(args.coefficients, args.group)
        coeff_kw = {n: getattr(fitted, n) for n in _COEFF_OPTIONS}
    for name in _COEFF_OPTIONS:
        if getattr(args, name) is not None:
            coeff_kw[name] = getattr(args, name)
    missing = [f"--{o.replace('_', '-')}" for o, f in {"flutes": "flutes", "diameter": "diameter_mm"}.items()
               if f not in tool_kw]
    missing += [f"--{o.replace('_', '-')}" for o, f in _CUT_OPTIONS.items() if f not in cut_kw and o != "milling"]
    missing += [f"--{n}" for n in ("ktc", "krc") if n not in coeff_kw]
    if missing:
        raise InvalidParameterError(f"missing {', '.join(missing)} (or give --scenario)")
    tool = Tool(**tool_kw)
    cut = Cut(**cut_kw)
    cut.check_tool(tool)
    return tool, cut, CuttingCoefficients(**coeff_kw)


def _history_csv(history) -> str:
    import io

    import numpy as np

    buffer = io.StringIO()
    columns = ("angle_deg", "time_s", "Fx_N", "Fy_N", "Fz_N", "torque_Nmm", "power_W")
    data = np.column_stack([getattr(history, c) for c in columns])
    np.savetxt(buffer, data, delimiter=",", header=",".join(columns), comments="", fmt="%.10g")
    return buffer.getvalue()


def run(args) -> int:
    from forcecoef.model import average_forces, simulate_forces
    from forcecoef.plausibility import dimension_warnings
    from thinwall_base.outputs import atomic_write_text, check_writable

    tool, cut, coefficients = build_inputs(args)
    if args.csv:
        check_writable(args.csv, force=args.force)
    history = simulate_forces(tool, cut, coefficients, steps_per_rev=args.steps_per_rev,
                              revolutions=args.revolutions, n_discs=args.discs)
    summary = history.summary()
    closed = average_forces(tool, cut, coefficients)
    # one record per force component; torque and power are one number each (top-level "totals")
    results = [{"component": name[:2], "mean_N": summary[name]["mean"], "min_N": summary[name]["min"],
                "max_N": summary[name]["max"], "closed_form_mean_N": float(closed[i])}
               for i, name in enumerate(("Fx_N", "Fy_N", "Fz_N"))]
    totals = {"torque_mean_Nmm": float(history.torque_Nmm.mean()), "torque_max_Nmm": float(history.torque_Nmm.max()),
              "power_mean_W": float(history.power_W.mean()), "power_max_W": float(history.power_W.max()),
              "samples": int(history.time_s.size), "discs": history.n_discs}
    if args.csv:
        atomic_write_text(args.csv, _history_csv(history), force=args.force)
    lines = [f"Forces on the tool (tool frame), {totals['samples']} samples, {history.n_discs} discs, "
             f"{args.revolutions:g} rev at {cut.rpm:g} rpm",
             f"{'':8}{'mean':>10}{'min':>10}{'max':>10}{'closed-form mean':>18}"]
    for i, name in enumerate(("Fx_N", "Fy_N", "Fz_N")):
        s = summary[name]
        lines.append(f"{name:8}{s['mean']:10.2f}{s['min']:10.2f}{s['max']:10.2f}{closed[i]:18.2f}")
    lines.append(f"torque mean {totals['torque_mean_Nmm']:.1f} N*mm, power mean "
                 f"{totals['power_mean_W']:.1f} W")
    if args.csv:
        lines.append(f"wrote {args.csv}")
    # a diameter of 0.02 "mm" is a 20 mm tool given in metres: say so (issue 11)
    warnings = dimension_warnings(diameter_mm=tool.diameter_mm, axial_depth_mm=cut.axial_depth_mm,
                                  radial_depth_mm=cut.radial_depth_mm,
                                  feed_mm_per_tooth=cut.feed_mm_per_tooth)
    lines += [f"warning: {w}" for w in warnings]
    emit(args, results, "\n".join(lines), warnings=warnings, totals=totals,
         frame="force on the tool, tool frame (X feed, Y normal, Z axis)")
    return 0


__all__ = ["register", "run", "build_inputs"]
