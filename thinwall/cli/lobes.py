"""``thinwall lobes``: chatter stability lobes of one point of the wall, with and without the support."""

from __future__ import annotations

import argparse
import math
from dataclasses import dataclass, field

from thinwall.cli._common import add_common_options, emit, nonnegative_float, parse_float_list, positive_float, \
    positive_int
from thinwall_base.errors import InvalidParameterError

__all__ = ["register", "run", "LobesInputs", "resolve_inputs", "parse_rpm_range", "sle_lobes", "speed_windows"]

#: Most spindle speeds one call evaluates. [-]
MAX_SPEEDS = 20_000
FE_MODELS = ("plate", "beam", "calibrated")
#: Without a wall height, depths beyond this many tool diameters (a long flute) are not cuttable. [-]
PLAUSIBLE_DEPTH_DIAMETERS = 4.0


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "lobes", help="chatter stability lobes (zero-order or discretization) of one point of the wall",
        description="Limiting axial depth against spindle speed for peripheral milling of the wall: the wall is "
        "flexible normal to itself (tool frame Y), the tool rigid, flutes straight (helix taken as 0). "
        "--method zoa: zero-order (Altintas-Budak) analytical solution, Hopf lobes only; --method sdm: "
        "discretization of the delay equation and its Floquet multipliers, which also finds the flip "
        "(period-doubling) lobes of low radial immersion. The wall's modes come from --mode (repeatable) "
        "or from the FE model of the thesis wall at --x/--y. A support (--support-stiffness, "
        "--support-damping) is coupled at the support point and the lobes are given with and without it.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument("--scenario", default="scenario_peripheral", metavar="NAME|FILE.toml",
                        help="tool, cut (radial depth, milling) and coefficients (Ktc, Krc), as thinwall forces reads")
    parser.add_argument("--radial-immersion", type=positive_float("--radial-immersion"),
                        help="radial depth over diameter b/D in (0, 1] (default: the scenario's)")
    parser.add_argument("--milling", choices=("up", "down"), help="up or down milling (default: the scenario's)")
    parser.add_argument("--rpm", required=True, metavar="START:STOP:STEP", help="spindle speeds [rpm]")
    parser.add_argument("--method", choices=("zoa", "sdm"), default="sdm", help="stability method")
    dyn = parser.add_argument_group("the wall's dynamics at the cutting point (one of)")
    dyn.add_argument("--mode", action="append", metavar="FN_HZ,ZETA,K_N_PER_MM",
                     help="a mode of the wall normal to it at the cutting point (repeatable)")
    dyn.add_argument("--x", type=float, help="cutting point Xw on the thesis wall, FE model [mm]")
    dyn.add_argument("--y", type=float, help="cutting point Yw on the thesis wall, FE model [mm]")
    dyn.add_argument("--model", choices=FE_MODELS, default="plate", help="FE model for --x/--y")
    dyn.add_argument("--modes", type=positive_int("--modes"), default=6,
                     help="lowest FE modes kept for --x/--y (sdm cost grows with their number; a warning says "
                     "when the ones left out hold more than 5 %% of the static compliance)")
    sup = parser.add_argument_group("support robot")
    sup.add_argument("--support-stiffness", type=nonnegative_float("--support-stiffness"), default=0.0,
                     help="contact stiffness of the support head [N/mm]")
    sup.add_argument("--support-damping", type=nonnegative_float("--support-damping"), default=0.0,
                     help="contact damping of the support head [N*s/mm]")
    sup.add_argument("--support-point", metavar="X,Y",
                     help="support contact point, FE model only (default: opposite the cutting point) [mm]")
    sdm_group = parser.add_argument_group("sdm resolution")
    sdm_group.add_argument("--depth-max", type=positive_float("--depth-max"),
                           help="top of the depth grid (default 10 x the lowest zero-order limit) [mm]")
    sdm_group.add_argument("--depths", type=positive_int("--depths"), default=200, help="depths in the grid")
    sdm_group.add_argument("--steps", type=positive_int("--steps"), default=30,
                           help="discretization steps across the cut (>= 2)")
    sle = parser.add_argument_group("form error on the same chart (frequency-domain SLE model, D.2 Eq 6-9)")
    sle.add_argument("--sle-depth", type=positive_float("--sle-depth"),
                     help="axial depth at which to predict the SLE at every speed (stable speeds only) [mm]")
    sle.add_argument("--sle-height", type=float, default=-6.0,
                     help="Yw of the line where the SLE is read, inside the cut [mm]")
    sle.add_argument("--support-force", type=nonnegative_float("--support-force"), default=0.0,
                     help="support force in the SLE model (its static term, through H(0)) [N]")
    sle.add_argument("--tolerance-mm", type=positive_float("--tolerance-mm"),
                     help="list the speed windows that are stable with |SLE| <= this [mm]")
    out = parser.add_argument_group("output")
    out.add_argument("--csv", metavar="FILE", help="write rpm,depth_limit_mm,kind (+ unsupported columns)")
    out.add_argument("--png", metavar="FILE", help="draw the lobes")
    add_common_options(out)
    parser.set_defaults(func=run)


def parse_rpm_range(text: str) -> "numpy.ndarray":  # noqa: F821
    """``START:STOP:STEP`` -> speeds START, START+STEP, ... <= STOP (inclusive). [rpm]"""
    import numpy as np

    parts = text.split(":")
    if len(parts) != 3:
        raise InvalidParameterError(f"--rpm: expected START:STOP:STEP, got {text!r}")
    try:
        start, stop, step = (float(p) for p in parts)
    except ValueError:
        raise InvalidParameterError(f"--rpm: expected numbers START:STOP:STEP, got {text!r}") from None
    if not all(math.isfinite(v) for v in (start, stop, step)) or not (0 < start <= stop) or step <= 0:
        raise InvalidParameterError(f"--rpm: need 0 < START <= STOP and STEP > 0, got {text!r}")
    count = int(math.floor((stop - start) / step + 1e-9)) + 1
    if count > MAX_SPEEDS:
        raise InvalidParameterError(f"--rpm {text} gives {count} speeds; at most {MAX_SPEEDS}")
    return start + step * np.arange(count)


@dataclass
class LobesInputs:
    """What the lobes are computed from: the process, the dynamics without and with the support."""

    process: object
    unsupported: object
    supported: object | None
    inputs: dict
    warnings: list = field(default_factory=list)
    plausible_depth_mm: float = math.inf
    plausible_reason: str = ""
    scenario: object = None
    frf: object = None  # the unsupported wall's ModalFRF at the point, for the SLE model
    x_mm: float = -125.0


def _dynamics_from_modes(texts):
    from stability import WallDynamics

    rows = [parse_float_list(t, option="--mode", count=3) for t in texts]
    for fn, zeta, k in rows:
        if fn <= 0 or zeta < 0 or k <= 0:
            raise InvalidParameterError(f"--mode {fn:g},{zeta:g},{k:g}: need FN_HZ > 0, ZETA >= 0, K_N_PER_MM > 0")
    f, z, k = zip(*rows)
    from stiffness.frf import ModalFRF

    frf = ModalFRF(natural_frequency_Hz=f, damping_ratio=z, modal_compliance_mm_per_N=[1.0 / v for v in k])
    return WallDynamics.from_modes(f, z, k), frf, {"modes": [{"fn_Hz": a, "zeta": b, "k_N_per_mm": c}
                                                            for a, b, c in rows]}


def _fe_dynamics(args, support_point):
    from stability.support import wall_dynamics_from_fe
    from stiffness.maps import Wall
    from thinwall.cli.stiffness import build_map_from_args

    wall = Wall()
    wall.check_points(args.x, args.y)
    if support_point is not None:
        wall.check_points(*support_point)
    smap = build_map_from_args(argparse.Namespace(model=args.model), wall)
    if math.isinf(float(smap.stiffness_N_per_mm(args.x, args.y))):
        raise InvalidParameterError(f"--x {args.x:g} --y {args.y:g} lies on the clamped edge: the wall does not "
                                    "move there")
    from stiffness.modal import modal_analysis

    basis = modal_analysis(smap, args.modes)
    from stiffness.modal import point_frf

    frf = point_frf(smap, args.x, args.y, modes=basis)

    def at(k_s, c_s):
        return wall_dynamics_from_fe(smap, args.x, args.y, support_xy_mm=support_point, modes=basis,
                                     support_stiffness_N_per_mm=k_s, support_damping_Ns_per_mm=c_s)
    return at, frf, {"fe_model": smap.name, "point": {"x_mm": args.x, "y_mm": args.y}, "fe_modes": int(args.modes)}


def resolve_inputs(args, *, scenario=None, dynamics_at=None, frf=None) -> LobesInputs:
    """The process and dynamics the options describe.

    ``scenario`` (tool, cut, coefficients), ``dynamics_at`` (a function (k_s, c_s) -> (WallDynamics,
    warnings)) and ``frf`` (the unsupported wall's ``stiffness.frf.ModalFRF`` at the point, for the SLE)
    replace --scenario and --mode/--x/--y when a caller has them from elsewhere, e.g. a part file's
    process and measured FRFs.
    """
    from forcecoef.scenario import load_scenario
    from stability import process_from_scenario

    inputs = {}
    if scenario is None:
        scenario = load_scenario(args.scenario)
        inputs["scenario"] = args.scenario
    if args.radial_immersion is not None and args.radial_immersion > 1:
        raise InvalidParameterError(f"--radial-immersion must lie in (0, 1], got {args.radial_immersion:g}")
    process = process_from_scenario(scenario, radial_immersion=args.radial_immersion, milling=args.milling)
    support_point = None
    if args.support_point:
        support_point = tuple(parse_float_list(args.support_point, option="--support-point", count=2))
    has_support = args.support_stiffness > 0 or args.support_damping > 0
    if dynamics_at is None:
        fe = args.x is not None or args.y is not None
        if bool(args.mode) == fe:
            raise InvalidParameterError("give the wall's dynamics either as --mode (repeatable) or as --x and --y")
        if fe:
            if args.x is None or args.y is None:
                raise InvalidParameterError("--x and --y go together")
            dynamics_at, frf, described = _fe_dynamics(args, support_point)
        else:
            if support_point is not None:
                raise InvalidParameterError("--support-point needs the FE model (--x/--y); with --mode the "
                                            "support acts at the cutting point")
            base, frf, described = _dynamics_from_modes(args.mode)

            def dynamics_at(k_s, c_s, base=base):
                return (base.with_support(k_s, c_s) if k_s > 0 or c_s > 0 else base), []
        inputs |= described
    unsupported, warnings = dynamics_at(0.0, 0.0)
    supported = None
    if has_support:
        supported, more = dynamics_at(args.support_stiffness, args.support_damping)
        warnings = warnings + [w for w in more if w not in warnings]
        inputs["support"] = {"stiffness_N_per_mm": args.support_stiffness,
                             "damping_Ns_per_mm": args.support_damping,
                             "point": ({"x_mm": support_point[0], "y_mm": support_point[1]} if support_point
                                       else "the cutting point")}
    inputs["process"] = process.as_dict()
    got = LobesInputs(process, unsupported, supported, inputs, list(warnings), scenario=scenario, frf=frf,
                      x_mm=args.x if args.x is not None else -125.0)
    if "fe_model" in inputs:
        from stiffness.maps import Wall

        got.plausible_depth_mm, got.plausible_reason = float(Wall().height_mm), "the wall height"
    else:
        got.plausible_depth_mm = PLAUSIBLE_DEPTH_DIAMETERS * float(scenario.tool.diameter_mm)
        got.plausible_reason = f"{PLAUSIBLE_DEPTH_DIAMETERS:g} tool diameters"
    return got


def sle_lobes(got, rpm, depth_mm: float, *, height_mm: float, support_force_N: float):
    """Frequency-domain SLE at each speed for one axial depth (the unsupported wall's FRF). [mm]

    The SLE model (``sle_models.frequency``, D.2 Eq 6-9) takes the support as its force, through
    the FRF's static limit; the support's stiffness and damping are not in it.
    """
    import dataclasses

    import numpy as np

    from forcecoef.model import Cut
    from sle_models.frequency import frequency
    from sle_models.prediction import SLECase

    if got.frf is None:
        raise InvalidParameterError("--sle-depth needs the wall's FRF (--mode or --x/--y)")
    sc = got.scenario
    radial = got.process.radial_immersion * sc.tool.diameter_mm
    out = np.empty(rpm.size)
    for i, r in enumerate(rpm):  # one SLE prediction per speed (about 1 ms each)
        cut = Cut(feed_mm_per_tooth=sc.cut.feed_mm_per_tooth, axial_depth_mm=depth_mm, radial_depth_mm=radial,
                  rpm=float(r), milling=got.process.milling)
        case = SLECase(scenario=dataclasses.replace(sc, cut=cut), x_mm=[got.x_mm], frf=got.frf, y_mm=height_mm)
        out[i] = frequency(case, support_force_N).sle_mm[0]
    return out


def speed_windows(rpm, ok) -> list[dict]:
    """Runs of consecutive speeds where ``ok`` holds, as {rpm_start, rpm_stop}. [rpm]"""
    import numpy as np

    edges = np.diff(np.concatenate([[0], ok.astype(int), [0]]))
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    return [{"rpm_start": float(rpm[a]), "rpm_stop": float(rpm[b])} for a, b in zip(starts, stops)]


def _csv(rpm, main, other, sle=None) -> str:
    head = "rpm,depth_limit_mm,kind" + (",depth_limit_unsupported_mm,kind_unsupported" if other else "")
    head += ",sle_mm" if sle is not None else ""
    rows = [head]
    for i, r in enumerate(rpm):
        cells = [f"{r:.6g}", f"{main.depth_limit_mm[i]:.6g}", str(main.kind[i])]
        if other:
            cells += [f"{other.depth_limit_mm[i]:.6g}", str(other.kind[i])]
        if sle is not None:
            cells.append(f"{sle[i]:.6g}")
        rows.append(",".join(cells))
    return "\n".join(rows) + "\n"


def run(args, *, scenario=None, dynamics_at=None, frf=None) -> int:
    import os

    import numpy as np

    from stability.lobes import stability_lobes
    from thinwall_base.outputs import atomic_write_bytes, atomic_write_text, check_writable

    outputs = [p for p in (args.csv, args.png) if p]
    if len({os.path.realpath(p) for p in outputs}) < len(outputs):
        raise InvalidParameterError("--csv and --png must name different files")
    for path in outputs:
        check_writable(path, force=args.force)
    if args.steps < 2:
        raise InvalidParameterError(f"--steps must be >= 2, got {args.steps}")
    rpm = parse_rpm_range(args.rpm)
    got = resolve_inputs(args, scenario=scenario, dynamics_at=dynamics_at, frf=frf)
    kw = dict(method=args.method, depth_max_mm=args.depth_max, n_depths=args.depths, steps=args.steps)
    bare = stability_lobes(got.process, got.unsupported, rpm, **kw)
    main, other = bare, None
    if got.supported is not None:
        # each gets its own depth grid by default (10 x its lowest zero-order limit): the supported
        # wall's limits are far higher
        main = stability_lobes(got.process, got.supported, rpm, **kw)
        other = bare
    warnings = got.warnings + [w for w in main.warnings if w not in got.warnings]
    if other is not None:
        warnings += [f"unsupported: {w}" for w in other.warnings if w not in main.warnings]
    for label, res in (("", main), ("unsupported: ", other)):
        if res is None:
            continue
        deep = np.isfinite(res.depth_limit_mm) & (res.depth_limit_mm > got.plausible_depth_mm)
        if np.any(deep):
            warnings.append(f"{label}{int(deep.sum())} speed(s) have limits above {got.plausible_depth_mm:g} mm "
                            f"({got.plausible_reason}): no depth that can be cut chatters through this point's "
                            "dynamics there; the tool's flexibility (rigid here) would limit it first")
    records = main.records()
    if other is not None:
        for rec, o in zip(records, other.records()):
            rec["depth_limit_unsupported_mm"] = o["depth_limit_mm"]
            rec["kind_unsupported"] = o["kind"]
    sle = None
    extra = {}
    if args.tolerance_mm is not None and args.sle_depth is None:
        raise InvalidParameterError("--tolerance-mm needs --sle-depth")
    if args.sle_depth is not None:
        sle = sle_lobes(got, rpm, args.sle_depth, height_mm=args.sle_height, support_force_N=args.support_force)
        stable = np.isinf(main.depth_limit_mm) | (main.depth_limit_mm > args.sle_depth)
        sle = np.where(stable, sle, np.nan)  # the SLE of a chattering cut means nothing
        for rec, value in zip(records, sle):
            rec["sle_mm"] = float(value) if np.isfinite(value) else None
        if args.tolerance_mm is not None:
            extra["windows"] = speed_windows(rpm, np.isfinite(sle) & (np.abs(sle) <= args.tolerance_mm))
    inputs = got.inputs | {"rpm": args.rpm, "method": args.method}
    if args.method == "sdm":
        inputs["sdm"] = {"depth_max_mm": main.depth_max_mm, "depths": args.depths, "steps": args.steps}
    if args.sle_depth is not None:
        inputs["sle"] = {"model": "frequency", "depth_mm": args.sle_depth, "height_mm": args.sle_height,
                         "support_force_N": args.support_force, "x_mm": got.x_mm, "tolerance_mm": args.tolerance_mm}
    payload = {"results": records, "warnings": warnings, "inputs": inputs} | extra
    if args.csv:
        atomic_write_text(args.csv, _csv(rpm, main, other, sle), force=args.force)
    if args.png:
        from reports.figures_stability import lobes_png

        series = [{"label": "with support" if other is not None else "wall", "rpm": rpm,
                   "depth_limit_mm": main.depth_limit_mm, "kind": main.kind}]
        if other is not None:
            series.append({"label": "without support", "rpm": rpm, "depth_limit_mm": other.depth_limit_mm,
                           "kind": other.kind})
        sle_panel = None if sle is None else {"rpm": rpm, "sle_mm": sle, "depth_mm": args.sle_depth,
                                              "tolerance_mm": args.tolerance_mm}
        atomic_write_bytes(args.png, lobes_png(series, title=f"stability lobes ({args.method})", sle=sle_panel),
                           force=args.force)
    finite = np.isfinite(main.depth_limit_mm)
    lines = [f"{args.method} lobes, {rpm.size} speeds {rpm[0]:g}-{rpm[-1]:g} rpm, {got.process.flutes} flutes, "
             f"b/D = {got.process.radial_immersion:.3g} {got.process.milling} milling"]
    if np.any(finite):
        i = int(np.nanargmin(np.where(finite, main.depth_limit_mm, np.nan)))
        lines.append(f"lowest limiting depth {main.depth_limit_mm[i]:.4g} mm at {rpm[i]:g} rpm ({main.kind[i]})"
                     + (" with the support" if other is not None else ""))
        j = int(np.nanargmax(np.where(finite, main.depth_limit_mm, np.nan)))
        lines.append(f"highest limiting depth {main.depth_limit_mm[j]:.4g} mm at {rpm[j]:g} rpm ({main.kind[j]})")
    if other is not None and np.any(np.isfinite(other.depth_limit_mm)):
        lowest = np.nanmin(np.where(np.isfinite(other.depth_limit_mm), other.depth_limit_mm, np.nan))
        lines.append(f"without the support: lowest limiting depth {lowest:.4g} mm")
    n_flip = int(np.sum(main.kind == "flip"))
    if n_flip:
        lines.append(f"{n_flip} speed(s) limited by flip (period-doubling) lobes")
    if sle is not None:
        ok = np.isfinite(sle)
        if np.any(ok):
            lines.append(f"SLE at {args.sle_depth:g} mm depth (stable speeds): {np.nanmin(sle):.4g} .. "
                         f"{np.nanmax(sle):.4g} mm")
        else:
            lines.append(f"no speed is stable at {args.sle_depth:g} mm depth: no SLE")
        if "windows" in extra:
            spans = ", ".join(f"{w['rpm_start']:g}-{w['rpm_stop']:g}" for w in extra["windows"]) or "none"
            lines.append(f"stable with |SLE| <= {args.tolerance_mm:g} mm: {spans} rpm")
    lines += [f"warning: {w}" for w in warnings]
    lines += [f"wrote {p}" for p in outputs]
    emit(args, payload, "\n".join(lines))
    return 0
