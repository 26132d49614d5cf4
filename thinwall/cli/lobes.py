"""``thinwall lobes``: chatter stability lobes of one point of the wall, with and without the support."""

from __future__ import annotations

import argparse
import dataclasses
import math
from dataclasses import dataclass, field

from thinwall.cli._common import add_common_options, emit, nonnegative_float, parse_float_list, positive_float, \
    positive_int
from thinwall.cli._options import add_dask_options, add_mode_option, add_support_contact_options, add_tool_tip_options
from thinwall.pipelines.stability import FRF_SOURCES
from thinwall_base.errors import InvalidParameterError

__all__ = ["register", "run", "run_map", "LobesInputs", "resolve_inputs", "part_inputs", "parse_range",
           "parse_rpm_range", "sle_lobes", "speed_windows", "dask_client"]

#: Most spindle speeds one call evaluates. [-]
MAX_SPEEDS = 20_000
FE_MODELS = ("plate", "beam", "calibrated")
#: Without a wall height, depths beyond this many tool diameters (a long flute) are not cuttable. [-]
PLAUSIBLE_DEPTH_DIAMETERS = 4.0


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "lobes", help="chatter stability lobes (zero-order or discretization) of one point of the wall",
        description="Limiting axial depth against spindle speed for peripheral milling of the wall: the wall is "
        "flexible normal to itself (tool frame Y); the tool rigid unless --tool-mode/--tool-frf gives its tip FRF "
        "(then the relative tool-wall FRF); flutes straight (helix taken as 0) unless --axial-discs N resolves the "
        "helix (sdm). "
        "--method zoa: zero-order (Altintas-Budak) analytical solution, Hopf lobes only; --method sdm: "
        "discretization of the delay equation and its Floquet multipliers, which also finds the flip "
        "(period-doubling) lobes of low radial immersion. The wall's modes come from --mode (repeatable) "
        "or from the FE model of the thesis wall at --x/--y. A support (--support-stiffness, "
        "--support-damping) is coupled at the support point and the lobes are given with and without it. "
        "--part P takes the process, the FRF and the support from a part file; `thinwall lobes map --part P "
        "--x=START:STOP:STEP` maps the limiting depth over (position along the wall, speed); `thinwall lobes learn "
        "--part P --x X --y Y` updates the lobes from the cuts made ([measurements] cuts) to a posterior with a "
        "credible band. --spindle-power/--spindle-torque draw the spindle's limit, --operating-point is judged "
        "(with the chatter frequency at the limit) and --recommend gives the deepest stable cut within the spindle "
        "and the tolerance.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument("action", nargs="?", choices=("map", "learn"),
                        help="map: the limiting depth over (position --x=START:STOP:STEP, speed) on a part, the "
                        "support following the cutting point; learn: the lobes updated by the part's cuts "
                        "([measurements] cuts, or --cuts) to a posterior (emcee), with a credible band and "
                        "P(stable) over speed x depth")
    parser.add_argument("--part", metavar="NAME|FILE",
                        help="a shipped part (`thinwall part list`) or part file: its process, its wall's FRF at "
                        "--x/--y (measured or FE, see --frf) and its [support] contact stiffness")
    parser.add_argument("--scenario", metavar="NAME|FILE.toml",
                        help="tool, cut (radial depth, milling) and coefficients (Ktc, Krc), as thinwall forces "
                        "reads (default scenario_peripheral; not with --part)")
    parser.add_argument("--radial-immersion", type=positive_float("--radial-immersion"),
                        help="radial depth over diameter b/D in (0, 1] (default: the scenario's)")
    parser.add_argument("--milling", choices=("up", "down"), help="up or down milling (default: the scenario's)")
    parser.add_argument("--rpm", required=True, metavar="START:STOP:STEP", help="spindle speeds [rpm]")
    parser.add_argument("--method", choices=("zoa", "sdm"), default="sdm", help="stability method")
    dyn = parser.add_argument_group("the wall's dynamics at the cutting point (one of)")
    add_mode_option(dyn)
    dyn.add_argument("--x", metavar="X|START:STOP:STEP",
                     help="cutting point Xw (lobes map: positions, written --x=START:STOP:STEP) [mm]")
    dyn.add_argument("--y", type=float,
                     help="cutting point Yw (lobes map: default the part's process.probe_y_mm) [mm]")
    dyn.add_argument("--model", choices=FE_MODELS + ("solid",),
                     help="FE model of the thesis wall for --x/--y (default plate); with --part: plate (the fast "
                     "default, refused for a part with [geometry]) or solid (the part's 3-D solid and its modes)")
    dyn.add_argument("--frf", choices=FRF_SOURCES, default="auto",
                     help="with --part: the wall's FRF from its measured FRFs (fitted, interpolated between the "
                     "tapped points) or from the FE plate of the part's wall; auto = measured if the part has "
                     "FRFs, else FE")
    dyn.add_argument("--modes", type=positive_int("--modes"), default=6,
                     help="lowest FE modes kept for --x/--y (sdm cost grows with their number; a warning says "
                     "when the ones left out hold more than 5 %% of the static compliance)")
    from thinwall.cli._solid import add_solid_model_options

    add_solid_model_options(parser.add_argument_group("--model solid (with --part)"))
    sup = parser.add_argument_group("support robot")
    add_support_contact_options(sup, stiffness_default="0, or with --part its support.contact_stiffness_N_per_mm",
                                damping_default="0, or with --part its support.contact_damping_Ns_per_mm")
    sup.add_argument("--robot-stiffness", type=positive_float("--robot-stiffness"),
                     help="the robot's own stiffness in series with the contact, for the coupled SLE (default "
                     "rigid, or with --part its support.robot_stiffness_N_per_mm) [N/mm]")
    sup.add_argument("--control", choices=("force", "position"),
                     help="what the robot holds, for the coupled SLE: force (at 0 Hz the head adds no stiffness, "
                     "the mean contact force is --support-force) or position (the head is a spring; "
                     "--support-force is the preload); default force, or with --part its support.control")
    sup.add_argument("--support-point", metavar="X,Y",
                     help="support contact point, FE model only (default: opposite the cutting point) [mm]")
    sdm_group = parser.add_argument_group("sdm resolution")
    sdm_group.add_argument("--depth-max", type=positive_float("--depth-max"),
                           help="top of the depth grid (default 10 x the lowest zero-order limit) [mm]")
    sdm_group.add_argument("--depths", type=positive_int("--depths"), default=200, help="depths in the grid")
    sdm_group.add_argument("--steps", type=positive_int("--steps"),
                           help="discretization steps across the cut (>= 2; default: chosen from the highest "
                           "significant mode and the time in the cut, every limit then checked with twice the "
                           "steps and re-solved where it moves)")
    sdm_group.add_argument("--axial-discs", type=positive_int("--axial-discs"),
                           help="sdm: resolve the tool's helix with this many axial discs (stability.sdm_helix; "
                           "100 is converged to < 0.1 %%); default: the helix taken as 0, with a warning")
    tool = parser.add_argument_group("the tool, the spindle and the recommended cut")
    add_tool_tip_options(tool)
    tool.add_argument("--spindle-power", type=positive_float("--spindle-power"),
                      help="spindle power, drawn as a depth limit over speed (with --part, default: its "
                      "process.spindle_power_kW) [kW]")
    tool.add_argument("--spindle-torque", type=positive_float("--spindle-torque"),
                      help="spindle torque (with --part, default: its process.spindle_torque_Nm) [N m]")
    tool.add_argument("--operating-point", metavar="RPM,DEPTH_MM",
                      help="the cut to judge, drawn on the chart (default with --recommend: the scenario's rpm and "
                      "axial depth)")
    tool.add_argument("--recommend", action="store_true",
                      help="print the operating point's margin and the recommended speed and depth: the deepest "
                      "cut below the lobes (less --margin), within the spindle and, with --tolerance-mm, the "
                      "form tolerance")
    tool.add_argument("--margin", type=nonnegative_float("--margin"), default=0.1,
                      help="fraction kept below the stability limit in the recommendation")
    sle = parser.add_argument_group("form error on the same chart (frequency-domain SLE model, D.2 Eq 6-9)")
    sle.add_argument("--sle-depth", type=positive_float("--sle-depth"),
                     help="axial depth at which to predict the SLE at every speed (stable speeds only) [mm]")
    sle.add_argument("--sle-height", type=float, default=-6.0,
                     help="Yw of the line where the SLE is read, inside the cut [mm]")
    sle.add_argument("--support-force", type=nonnegative_float("--support-force"), default=0.0,
                     help="support force in the SLE model: the mean contact force (force control) or the "
                     "preload (position control), through H(0); with a support stiffness/damping the "
                     "harmonics also go through the coupled FRF, giving sle_supported_mm [N]")
    sle.add_argument("--tolerance-mm", type=positive_float("--tolerance-mm"),
                     help="list the speed windows that are stable with |SLE| <= this (with --part, default: "
                     "its process.tolerance_mm) [mm]")
    learn = parser.add_argument_group("lobes learn (Bayesian update from cuts made)")
    learn.add_argument("--cuts", metavar="FILE.csv",
                       help="cuts made: rpm,axial_depth_mm,radial_depth_mm,result[,chatter_frequency_Hz,x_mm,y_mm,"
                       "note] (default: the part's measurements.cuts)")
    learn.add_argument("--mcmc-steps", type=positive_int("--mcmc-steps"), default=1500,
                       help="emcee steps per walker (a third is burn-in)")
    learn.add_argument("--boundary-width", type=positive_float("--boundary-width"), default=0.1,
                       help="width of the stability boundary in the likelihood, a fraction of the limiting depth")
    learn.add_argument("--prior-damping-sigma", type=positive_float("--prior-damping-sigma"), default=0.7,
                       help="log-normal sigma of the damping ratios' prior (0.7: a factor 2 either side at 1 sigma)")
    learn.add_argument("--seed", type=int, default=0, help="random seed of the sampler")
    learn.add_argument("--supported-cuts", action="store_true",
                       help="the cuts were made with the support head in contact: learn the supported wall (contact "
                       "k and c among the parameters); default: unsupported cuts, as the thesis's Table 3.4 cut")
    learn.add_argument("--refine", type=int, default=1, choices=range(0, 4), metavar="0..3",
                       help="times the sdm correction is taken again at the posterior's median and the posterior "
                       "sampled again")
    learn.add_argument("--no-sdm-correction", action="store_true",
                       help="use the plain zero-order limits in the likelihood (default: corrected to sdm at the "
                       "prior's centre, speed by speed; the zero-order solution is poor at low immersion)")
    par = add_dask_options(parser, what="the sdm chunks")
    par.add_argument("--speeds-per-chunk", type=positive_int("--speeds-per-chunk"),
                     help="plain lobes: speeds per Dask task (default 25); lobes map: one position per task")
    out = parser.add_argument_group("output")
    out.add_argument("--csv", metavar="FILE", help="write rpm,depth_limit_mm,kind (+ unsupported columns; "
                     "lobes map: x_mm,y_mm,rpm,depth_limit_mm,kind)")
    out.add_argument("--png", metavar="FILE", help="draw the lobes")
    add_common_options(out)
    parser.set_defaults(func=run)


def parse_range(text: str, option: str, *, positive: bool, most: int) -> "numpy.ndarray":  # noqa: F821
    """``START:STOP:STEP`` -> START, START+STEP, ... <= STOP (inclusive); the error names ``option``."""
    import numpy as np

    parts = text.split(":")
    if len(parts) != 3:
        raise InvalidParameterError(f"{option}: expected START:STOP:STEP, got {text!r}")
    try:
        start, stop, step = (float(p) for p in parts)
    except ValueError:
        raise InvalidParameterError(f"{option}: expected numbers START:STOP:STEP, got {text!r}") from None
    if not all(math.isfinite(v) for v in (start, stop, step)) or not (start <= stop) or step <= 0 \
            or (positive and start <= 0):
        need = "0 < START <= STOP" if positive else "START <= STOP"
        raise InvalidParameterError(f"{option}: need {need} and STEP > 0, got {text!r}")
    count = int(math.floor((stop - start) / step + 1e-9)) + 1
    if count > most:
        raise InvalidParameterError(f"{option} {text} gives {count} values; at most {most}")
    return start + step * np.arange(count)


def parse_rpm_range(text: str) -> "numpy.ndarray":  # noqa: F821
    """``START:STOP:STEP`` -> speeds START, START+STEP, ... <= STOP (inclusive). [rpm]"""
    return parse_range(text, "--rpm", positive=True, most=MAX_SPEEDS)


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
    tool_frf: object = None  # a part's measurements.tool_frf (path)
    spindle_power_kW: float | None = None
    spindle_torque_Nm: float | None = None
    coupling: object = None  # stiffness.contact.SupportCoupling of the head, for the coupled SLE


def _dynamics_from_modes(texts, option: str = "--mode"):
    from stability import WallDynamics

    rows = [parse_float_list(t, option=option, count=3) for t in texts]
    for fn, zeta, k in rows:
        if fn <= 0 or zeta < 0 or k <= 0:
            raise InvalidParameterError(f"{option} {fn:g},{zeta:g},{k:g}: need FN_HZ > 0, ZETA >= 0, K_N_PER_MM > 0")
    f, z, k = zip(*rows)
    from stiffness.frf import ModalFRF

    frf = ModalFRF(natural_frequency_Hz=f, damping_ratio=z, modal_compliance_mm_per_N=[1.0 / v for v in k])
    return WallDynamics.from_modes(f, z, k), frf, {"modes": [{"fn_Hz": a, "zeta": b, "k_N_per_mm": c}
                                                            for a, b, c in rows]}


def _fe_dynamics(args, support_point):
    from stability.support import wall_dynamics_from_fe
    from stiffness.maps import Wall
    from thinwall.cli.stiffness import build_map_from_args

    if args.model == "solid":
        raise InvalidParameterError("--model solid: needs --part (the thesis wall is --part thesis)")
    wall = Wall()
    wall.check_points(args.x, args.y)
    if support_point is not None:
        wall.check_points(*support_point)
    smap = build_map_from_args(argparse.Namespace(model=args.model or "plate"), wall)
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
        scenario = load_scenario(args.scenario or "scenario_peripheral")
        inputs["scenario"] = args.scenario or "scenario_peripheral"
    if args.radial_immersion is not None and args.radial_immersion > 1:
        raise InvalidParameterError(f"--radial-immersion must lie in (0, 1], got {args.radial_immersion:g}")
    process = process_from_scenario(scenario, radial_immersion=args.radial_immersion, milling=args.milling)
    support_point = None
    if args.support_point:
        support_point = tuple(parse_float_list(args.support_point, option="--support-point", count=2))
    if args.support_stiffness is None:
        args.support_stiffness = 0.0
    if args.support_damping is None:
        args.support_damping = 0.0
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
        from stiffness.contact import SupportCoupling

        coupling = SupportCoupling(args.support_stiffness, args.support_damping,
                                   getattr(args, "robot_stiffness", None) or math.inf,
                                   getattr(args, "control", None) or "force")
        inputs["support"] = {"stiffness_N_per_mm": args.support_stiffness,
                             "damping_Ns_per_mm": args.support_damping,
                             "robot_stiffness_N_per_mm": coupling.as_dict()["robot_stiffness_N_per_mm"],
                             "control": coupling.control,
                             "point": ({"x_mm": support_point[0], "y_mm": support_point[1]} if support_point
                                       else "the cutting point")}
    inputs["process"] = process.as_dict()
    got = LobesInputs(process, unsupported, supported, inputs, list(warnings), scenario=scenario, frf=frf,
                      x_mm=args.x if args.x is not None else -125.0, coupling=coupling if has_support else None)
    if has_support and not math.isinf(got.coupling.robot_stiffness_N_per_mm):
        got.warnings.append("the robot's stiffness is in the coupled SLE only: the stability lobes take the "
                            "contact to a rigid robot")
    if "fe_model" in inputs:
        from stiffness.maps import Wall

        got.plausible_depth_mm, got.plausible_reason = float(Wall().height_mm), "the wall height"
    else:
        got.plausible_depth_mm = PLAUSIBLE_DEPTH_DIAMETERS * float(scenario.tool.diameter_mm)
        got.plausible_reason = f"{PLAUSIBLE_DEPTH_DIAMETERS:g} tool diameters"
    return got


def check_sle_arguments(args, got) -> None:
    """Refuse --sle-depth/--sle-height/--tolerance-mm that cannot work, naming the options (issue 20 §3)."""
    if args.tolerance_mm is not None and args.sle_depth is None:
        raise InvalidParameterError("--tolerance-mm needs --sle-depth")
    if args.sle_depth is None:
        return
    if got.frf is None:
        raise InvalidParameterError("--sle-depth needs the wall's FRF (--mode or --x/--y)")
    if not -args.sle_depth <= args.sle_height <= 0:
        raise InvalidParameterError(f"--sle-height {args.sle_height:g} mm must lie inside the cut of --sle-depth "
                                    f"{args.sle_depth:g} mm: between {-args.sle_depth:g} and 0 mm (Yw, the top "
                                    "edge at 0)")


def sle_lobes(got, rpm, depth_mm: float, *, height_mm: float, support_force_N: float, support=None):
    """Frequency-domain SLE at each speed for one axial depth (the unsupported wall's FRF). [mm]

    The SLE model (``sle_models.frequency``, D.2 Eq 6-9) takes the support force through the FRF's
    static limit and, with ``support`` (``stiffness.contact.SupportCoupling``), the head through the
    coupled FRF at the tooth-passing harmonics.
    """
    from sle_models.frequency import sle_at_speeds

    if got.frf is None:
        raise InvalidParameterError("--sle-depth needs the wall's FRF (--mode or --x/--y)")
    return sle_at_speeds(got.scenario, got.frf, rpm, depth_mm=depth_mm, x_mm=got.x_mm, y_mm=height_mm,
                         support_force_N=support_force_N, support=support,
                         radial_depth_mm=got.process.radial_immersion * got.scenario.tool.diameter_mm,
                         milling=got.process.milling)


def speed_windows(rpm, ok) -> list[dict]:
    """Runs of consecutive speeds where ``ok`` holds, as {rpm_start, rpm_stop}. [rpm]"""
    import numpy as np

    edges = np.diff(np.concatenate([[0], ok.astype(int), [0]]))
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    return [{"rpm_start": float(rpm[a]), "rpm_stop": float(rpm[b])} for a, b in zip(starts, stops)]


def _csv(rpm, main, other, sle=None, sle_bare=None) -> str:
    head = "rpm,depth_limit_mm,kind" + (",depth_limit_unsupported_mm,kind_unsupported" if other else "")
    head += ("" if sle is None else ",sle_mm" if sle_bare is None else ",sle_mm,sle_supported_mm")
    rows = [head]
    for i, r in enumerate(rpm):
        cells = [f"{r:.6g}", f"{main.depth_limit_mm[i]:.6g}", str(main.kind[i])]
        if other:
            cells += [f"{other.depth_limit_mm[i]:.6g}", str(other.kind[i])]
        if sle_bare is not None:
            cells.append(f"{sle_bare[i]:.6g}")
        if sle is not None:
            cells.append(f"{sle[i]:.6g}")
        rows.append(",".join(cells))
    return "\n".join(rows) + "\n"


def _point(text, option: str):
    """A single coordinate given as text (--x is a range in ``lobes map``). [mm]"""
    if text is None:
        return None
    try:
        value = float(text)
    except ValueError:
        raise InvalidParameterError(f"{option}: expected a number [mm], got {text!r} (a range START:STOP:STEP "
                                    "is for `thinwall lobes map`)") from None
    if not math.isfinite(value):
        raise InvalidParameterError(f"{option}: must be finite, got {text!r}")
    return value


def _check_outputs(args):
    import os

    from thinwall_base.outputs import check_writable

    outputs = [p for p in (args.csv, args.png) if p]
    if len({os.path.realpath(p) for p in outputs}) < len(outputs):
        raise InvalidParameterError("--csv and --png must name different files")
    for path in outputs:
        check_writable(path, force=args.force)
    if args.steps is not None and args.steps < 2:
        raise InvalidParameterError(f"--steps must be >= 2, got {args.steps}")
    return outputs


def run(args, *, scenario=None, dynamics_at=None, frf=None) -> int:
    if getattr(args, "action", None) == "map":
        return run_map(args)
    if getattr(args, "action", None) == "learn":
        from thinwall.cli.lobes_learn import run_learn

        return run_learn(args)
    _check_dask_options(args)
    args.x = _point(args.x, "--x")
    if getattr(args, "part", None) is not None:
        if scenario is not None or dynamics_at is not None:
            raise InvalidParameterError("--part: the part gives the scenario and the dynamics")
        _check_part_options(args)
        if args.x is None or args.y is None:
            raise InvalidParameterError("--part needs the cutting point --x X --y Y [mm]")
        part_got = part_inputs(args)
        with dask_client(args) as client:
            return _run_point(args, part_got, client)
    with dask_client(args) as client:
        return _run_point(args, None, client, scenario=scenario, dynamics_at=dynamics_at, frf=frf)


def _run_point(args, part_got, client, *, scenario=None, dynamics_at=None, frf=None) -> int:
    import numpy as np

    from stability.lobes import stability_lobes
    from thinwall_base.outputs import atomic_write_bytes, atomic_write_text

    outputs = _check_outputs(args)
    rpm = parse_rpm_range(args.rpm)
    got = part_got if part_got is not None else resolve_inputs(args, scenario=scenario, dynamics_at=dynamics_at,
                                                              frf=frf)
    check_sle_arguments(args, got)  # before the lobes: a bad --sle-* fails at once, not after the sweep
    tool_inputs = _apply_tool(args, got)
    kw = dict(method=args.method, depth_max_mm=args.depth_max, n_depths=args.depths, steps=args.steps,
              client=client, speeds_per_chunk=args.speeds_per_chunk, axial_discs=args.axial_discs)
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
    sle_bare = None
    if args.sle_depth is not None:
        sle_kw = dict(height_mm=args.sle_height)
        if got.coupling is None:
            sle = sle_lobes(got, rpm, args.sle_depth, support_force_N=args.support_force, **sle_kw)
            if args.support_force > 0:
                warnings.append("--support-force without a support stiffness or damping: the head enters the SLE "
                                "as its force only (static term)")
        else:
            # unsupported: no head, no force; supported: the head through the coupled FRF and Fs
            sle_bare = sle_lobes(got, rpm, args.sle_depth, support_force_N=0.0, **sle_kw)
            sle_bare = np.where(other.stable_at(args.sle_depth), sle_bare, np.nan)
            sle = sle_lobes(got, rpm, args.sle_depth, support_force_N=args.support_force, support=got.coupling,
                            **sle_kw)
        sle = np.where(main.stable_at(args.sle_depth), sle, np.nan)  # the SLE of a chattering cut means nothing
        for rec, i in zip(records, range(rpm.size)):
            if sle_bare is None:
                rec["sle_mm"] = float(sle[i]) if np.isfinite(sle[i]) else None
            else:
                rec["sle_mm"] = float(sle_bare[i]) if np.isfinite(sle_bare[i]) else None
                rec["sle_supported_mm"] = float(sle[i]) if np.isfinite(sle[i]) else None
        if args.tolerance_mm is not None:
            extra["windows"] = speed_windows(rpm, np.isfinite(sle) & (np.abs(sle) <= args.tolerance_mm))
    inputs = got.inputs | {"rpm": args.rpm, "method": args.method} | tool_inputs
    if args.method == "sdm":
        inputs["sdm"] = {"depth_max_mm": main.depth_max_mm, "depths": args.depths, "steps": main.steps,
                         "steps_chosen": "auto" if args.steps is None else "--steps",
                         "steps_max_used": int(np.max(main.steps_used)) if main.steps_used is not None else main.steps,
                         "islands_found": main.islands_found,
                         "axial_discs": args.axial_discs}
    overlays, advice_lines = _advice(args, got, rpm, main, sle, extra, inputs, warnings)
    if args.sle_depth is not None:
        inputs["sle"] = {"model": "frequency", "depth_mm": args.sle_depth, "height_mm": args.sle_height,
                         "support_force_N": args.support_force, "x_mm": got.x_mm, "tolerance_mm": args.tolerance_mm,
                         "support": ("static force only" if got.coupling is None else
                                     "coupled FRF (sle_supported_mm); sle_mm unsupported, no force") }
    payload = {"results": records, "warnings": warnings, "inputs": inputs} | extra
    if args.csv:
        atomic_write_text(args.csv, _csv(rpm, main, other, sle, sle_bare), force=args.force)
    if args.png:
        from reports.figures_stability import lobes_png

        series = [{"label": "with support" if other is not None else "wall", "rpm": rpm,
                   "depth_limit_mm": main.depth_limit_mm, "kind": main.kind}]
        if other is not None:
            series.append({"label": "without support", "rpm": rpm, "depth_limit_mm": other.depth_limit_mm,
                           "kind": other.kind})
        sle_panel = None if sle is None else {"rpm": rpm, "sle_mm": sle, "depth_mm": args.sle_depth,
                                              "tolerance_mm": args.tolerance_mm}
        atomic_write_bytes(args.png, lobes_png(series, title=f"stability lobes ({args.method})", sle=sle_panel,
                                               overlays=overlays), force=args.force)
    finite = np.isfinite(main.depth_limit_mm)
    lines = [f"{args.method} lobes, {rpm.size} speeds {rpm[0]:g}-{rpm[-1]:g} rpm, {got.process.flutes} flutes, "
             f"b/D = {got.process.radial_immersion:.3g} {got.process.milling} milling"]
    lines += _model_lines(got.inputs)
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
        label = "" if sle_bare is None else " with the support (coupled FRF)"
        if sle_bare is not None and np.any(np.isfinite(sle_bare)):
            lines.append(f"SLE at {args.sle_depth:g} mm depth unsupported (stable speeds): {np.nanmin(sle_bare):.4g} .. "
                         f"{np.nanmax(sle_bare):.4g} mm")
        if np.any(ok):
            lines.append(f"SLE at {args.sle_depth:g} mm depth{label} (stable speeds): {np.nanmin(sle):.4g} .. "
                         f"{np.nanmax(sle):.4g} mm")
        else:
            lines.append(f"no speed is stable at {args.sle_depth:g} mm depth: no SLE")
        if "windows" in extra:
            spans = ", ".join(f"{w['rpm_start']:g}-{w['rpm_stop']:g}" for w in extra["windows"]) or "none"
            lines.append(f"stable with |SLE| <= {args.tolerance_mm:g} mm: {spans} rpm")
    lines += advice_lines
    lines += [f"warning: {w}" for w in warnings]
    lines += [f"wrote {p}" for p in outputs]
    emit(args, payload, "\n".join(lines))
    return 0


# ----------------------------------------------------------------------------- tool, spindle, advice

def _tool_only(args, part):
    """The tool's dynamics alone (lobes map: the same tool at every position)."""
    from stability.tool import tool_dynamics_from_file

    if args.tool_mode:
        return _dynamics_from_modes(args.tool_mode, option="--tool-mode")[0]
    return tool_dynamics_from_file(args.tool_frf or part.measurements.tool_frf)[0]


def _apply_tool(args, got) -> dict:
    """Adds the tool's modes (--tool-mode, --tool-frf, the part's measurements.tool_frf) to the dynamics."""
    from stability.tool import relative_dynamics, tool_dynamics_from_file

    part_tool = getattr(got, "tool_frf", None)
    if args.tool_mode and args.tool_frf:
        raise InvalidParameterError("give the tool as --tool-mode (repeatable) or as --tool-frf FILE, not both")
    if args.tool_mode:
        tool, _, described = _dynamics_from_modes(args.tool_mode, option="--tool-mode")
        source = {"tool": described["modes"]}
    elif args.tool_frf or part_tool:
        path = args.tool_frf or part_tool
        tool, frf, warned = tool_dynamics_from_file(path)
        got.warnings += warned
        source = {"tool": {"frf_file": str(path), "fitted_modes": [
            {"fn_Hz": float(f), "zeta": float(z), "k_N_per_mm": float(1 / a)} for f, z, a in
            zip(frf.natural_frequency_Hz, frf.damping_ratio, frf.modal_compliance_mm_per_N)]}}
    else:
        return {}
    got.unsupported = relative_dynamics(got.unsupported, tool)
    if got.supported is not None:
        got.supported = relative_dynamics(got.supported, tool)
    source["tool"] = {"relative_frf": "wall + tool receptances (the SLE keeps the wall's FRF: tool rigid there)",
                      "from": source["tool"]}
    return source


def _operating_point(args, got):
    if args.operating_point:
        rpm, depth = parse_float_list(args.operating_point, option="--operating-point", count=2)
        if not (rpm > 0 and depth > 0):
            raise InvalidParameterError(f"--operating-point {args.operating_point}: need RPM > 0 and DEPTH_MM > 0")
        return float(rpm), float(depth)
    cut = getattr(got.scenario, "cut", None)
    if cut is None or not getattr(cut, "rpm", None):
        return None
    return float(cut.rpm), float(cut.axial_depth_mm)


def _advice(args, got, rpm, main, sle, extra, inputs, warnings):
    """Spindle limit, operating point and recommended cut: (overlays for the chart, text lines)."""
    import numpy as np

    from stability.spindle import recommend_cut, spindle_depth_limit_mm, torque_per_depth_Nm_per_mm

    power = args.spindle_power if args.spindle_power is not None else getattr(got, "spindle_power_kW", None)
    torque = args.spindle_torque if args.spindle_torque is not None else getattr(got, "spindle_torque_Nm", None)
    wanted = args.recommend or args.operating_point or power is not None or torque is not None
    if not wanted:
        return {}, []
    overlays, lines = {"curves": [], "points": []}, []
    spindle = None
    if power is not None or torque is not None:
        scenario = got.scenario
        per_mm = torque_per_depth_Nm_per_mm(got.process, float(scenario.cut.feed_mm_per_tooth),
                                            float(scenario.coefficients.kte))
        spindle = spindle_depth_limit_mm(rpm, per_mm, power_kW=power, torque_Nm=torque)
        label = "spindle " + ", ".join(t for t in (f"{power:g} kW" if power else "", f"{torque:g} N m" if torque
                                                   else "") if t)
        overlays["curves"].append({"label": label, "rpm": rpm, "depth_mm": spindle})
        inputs["spindle"] = {"power_kW": power, "torque_Nm": torque, "torque_per_depth_Nm_per_mm": per_mm,
                             "feed_mm_per_tooth": float(scenario.cut.feed_mm_per_tooth)}
        extra["spindle_limit"] = [{"rpm": float(r), "depth_limit_mm": float(d) if np.isfinite(d) else None}
                                  for r, d in zip(rpm, spindle)]
        lines.append(f"{label}: deepest cut it drives {np.min(spindle):.4g} mm (at {rpm[np.argmin(spindle)]:g} rpm) "
                     f".. {np.max(spindle):.4g} mm; {per_mm * 1e3:.3g} N mm of torque per mm of depth")
    point = _operating_point(args, got)
    if point is not None:
        p_rpm, p_depth = point
        if not rpm[0] <= p_rpm <= rpm[-1]:
            warnings.append(f"operating point {p_rpm:g} rpm lies outside --rpm {args.rpm}: not judged")
        else:
            i = int(np.argmin(np.abs(rpm - p_rpm)))
            limit = float(main.depth_limit_mm[i])
            stable = bool(main.stable_at(p_depth)[i])
            freq = main.chatter_frequency_Hz[i] if main.chatter_frequency_Hz is not None else math.nan
            record = {"rpm": p_rpm, "depth_mm": p_depth, "nearest_rpm": float(rpm[i]),
                      "depth_limit_mm": limit if math.isfinite(limit) else None, "stable": stable,
                      "chatter_frequency_Hz": float(freq) if math.isfinite(freq) and math.isfinite(limit) else None}
            if spindle is not None:
                record["within_spindle"] = bool(p_depth <= spindle[i])
            extra["operating_point"] = record
            overlays["points"].append({"label": f"operating point {p_rpm:g} rpm, {p_depth:g} mm", "rpm": p_rpm,
                                       "depth_mm": p_depth, "marker": "o"})
            verdict = "stable" if stable else "CHATTERS"
            text = (f"operating point {p_rpm:g} rpm, {p_depth:g} mm: {verdict} (limit {limit:.4g} mm at "
                    f"{rpm[i]:g} rpm" if math.isfinite(limit) else
                    f"operating point {p_rpm:g} rpm, {p_depth:g} mm: {verdict} (no limit up to {main.depth_max_mm:.4g} mm")
            if math.isfinite(freq) and math.isfinite(limit):
                text += f", chatter at {freq:.4g} Hz ({main.kind[i]})"
            lines.append(text + ")")
    sle_ok = None
    if args.tolerance_mm is not None and args.sle_depth is not None:
        def sle_ok(depths):  # one SLE evaluation per distinct depth, at every speed
            out = np.zeros(depths.shape, dtype=bool)
            for d in np.unique(depths[depths > 0]):
                at = depths == d
                value = sle_lobes(got, rpm[at], float(d), height_mm=args.sle_height,
                                  support_force_N=args.support_force)
                out[at] = np.abs(value) <= args.tolerance_mm
            return out
    best = recommend_cut(rpm, main.depth_limit_mm, spindle_limit_mm=spindle, plausible_depth_mm=got.plausible_depth_mm,
                         margin=args.margin, sle_ok=sle_ok, depth_top_mm=main.depth_max_mm) if args.recommend else None
    if args.recommend:
        extra["recommended"] = best
        if best is None:
            lines.append("recommended cut: none (no speed allows a cut)")
        else:
            overlays["points"].append({"label": f"recommended {best['rpm']:g} rpm, {best['depth_mm']:.3g} mm",
                                       "rpm": best["rpm"], "depth_mm": best["depth_mm"], "marker": "*",
                                       "face": "gold"})
            lines.append(f"recommended cut: {best['rpm']:g} rpm, {best['depth_mm']:.4g} mm deep (limited by "
                         f"{best['limited_by']}; {100 * args.margin:g} % below the lobes"
                         + (f", |SLE| <= {args.tolerance_mm:g} mm" if sle_ok else "") + ")")
    return overlays, lines


# ----------------------------------------------------------------------------- Dask

def _check_dask_options(args) -> None:
    if args.workers is not None and args.scheduler is not None:
        raise InvalidParameterError("give --workers N (a local cluster) or --scheduler ADDRESS, not both")
    if args.method == "zoa" and (args.workers is not None or args.scheduler is not None):
        raise InvalidParameterError("--workers/--scheduler: only the sdm method runs on Dask (zoa is closed form)")


class dask_client:  # noqa: N801 - a context manager used like a function
    """``with dask_client(args) as client``: None, a local cluster (--workers) or a connection (--scheduler)."""

    def __init__(self, args):
        self.args = args
        self.client = self.cluster = self._cluster_context = None

    def __enter__(self):
        workers, address = getattr(self.args, "workers", None), getattr(self.args, "scheduler", None)
        if workers is None and address is None:
            return None
        try:
            from distributed import Client
        except ImportError:
            option = "--workers" if workers is not None else "--scheduler"
            raise InvalidParameterError(f"{option} needs Dask, which is not installed: "
                                        "pip install 'thinwall[sweep]'") from None
        if workers is not None:
            from stability.sweep import local_cluster

            self._cluster_context = local_cluster(workers)
            self.cluster = self._cluster_context.__enter__()
            self.client = Client(self.cluster)
        else:
            try:
                timeout = getattr(self.args, "scheduler_timeout", 10.0)
                self.client = Client(address, timeout=f"{timeout}s")
            except (OSError, TimeoutError, ValueError) as exc:
                raise InvalidParameterError(f"--scheduler {address}: cannot connect ({exc})") from None
        return self.client

    def __exit__(self, *exc):
        if self.client is not None:
            self.client.close()
        if self._cluster_context is not None:
            self._cluster_context.__exit__(None, None, None)
        return False


# ----------------------------------------------------------------------------- --part

def _check_part_options(args) -> None:
    if args.model not in (None, "plate", "solid"):
        raise InvalidParameterError(f"--model {args.model}: with --part give plate (the default) or solid")
    for option, value in (("--scenario", args.scenario), ("--mode", args.mode),
                          ("--support-point", args.support_point)):
        if value:
            raise InvalidParameterError(f"{option}: not with --part (the part gives the process and the wall; "
                                        "the support acts at the cutting point)")


def _model_lines(inputs: dict) -> list[str]:
    """Which model gave a part's wall dynamics, and why (text output; --json has the same keys)."""
    if inputs.get("model") in ("plate", "solid"):
        if inputs["model"] == "solid":   # fe_model says which solid and why
            return [f"wall model: {inputs.get('fe_model', '')}"]
        return [f"wall model: {inputs.get('fe_model', '')}; {inputs.get('model_reason', '')}"]
    if inputs.get("frf") == "measured":
        return [f"wall model: the part's measured FRFs ({inputs.get('frf_fit', '')})"]
    return []


def _part_model(args) -> dict:
    """``--model`` and the solid's options for :class:`thinwall.pipelines.stability.PartDynamics`."""
    from thinwall.cli._solid import solid_options_from

    return {"model": args.model, "solid_options": solid_options_from(args, args.model)}


def _part_contact(args, part):
    """The support head of ``--part``: --support-stiffness/--support-damping, else the part's [support]."""
    from thinwall.pipelines.stability import support_contact

    force = getattr(args, "support_force", None) or None
    contact = support_contact(part, stiffness_N_per_mm=args.support_stiffness, damping_Ns_per_mm=args.support_damping,
                              force_N=force, control=getattr(args, "control", None))
    args.support_stiffness, args.support_damping = contact.stiffness_N_per_mm, contact.damping_Ns_per_mm
    if getattr(args, "robot_stiffness", None) is None and not math.isinf(contact.robot_stiffness_N_per_mm):
        args.robot_stiffness = contact.robot_stiffness_N_per_mm
    if getattr(args, "control", None) is None:
        args.control = contact.control
    return contact


def part_inputs(args) -> LobesInputs:
    """``--part``: the part's scenario, its wall's FRF at --x/--y and its support, as :class:`LobesInputs`."""
    from thinwall.parts import resolve_part
    from thinwall.pipelines.stability import PartDynamics

    part = resolve_part(args.part)
    wall = PartDynamics(part, args.frf, args.modes, **_part_model(args))
    identified = None
    if part.measurements.frf_supported and args.support_stiffness is None and args.support_damping is None \
            and part.support.contact_stiffness_N_per_mm is None:
        from thinwall.pipelines.stability import identify_contact

        fit, at = identify_contact(part, wall)
        force = args.support_force or max(fit.forces_N)
        c = fit.coupling(force)
        args.support_stiffness, args.support_damping = c.stiffness_N_per_mm, c.damping_Ns_per_mm
        identified = {"fit": fit, "at_mm": at, "force_N": force}
    contact = _part_contact(args, part)
    if identified is not None:
        contact = dataclasses.replace(contact, source=f"identified from measurements.frf_supported at "
                                      f"({identified['at_mm'][0]:g}, {identified['at_mm'][1]:g}) mm, "
                                      f"{identified['force_N']:g} N")
    x, y = float(args.x), float(args.y)
    wall.check(x, y)
    frf = wall.frf(x, y)

    def dynamics_at(k, c):
        return wall.at(x, y, dataclasses.replace(contact, stiffness_N_per_mm=k, damping_Ns_per_mm=c))
    got = resolve_inputs(args, scenario=part.scenario(), dynamics_at=dynamics_at, frf=frf)
    got.inputs = {"part": args.part, "point": {"x_mm": x, "y_mm": y}, **wall.describe(),
                  "scenario": str(part.process.scenario), **got.inputs}
    if "support" in got.inputs:
        got.inputs["support"]["stiffness_from"] = contact.source
    if identified is not None:
        from thinwall.pipelines.stability import contact_interval_lobes

        fit = identified["fit"]
        rpm = parse_rpm_range(args.rpm)
        got.inputs["support"]["identified"] = fit.as_dict()
        got.inputs["support"]["identified"]["lobes"] = contact_interval_lobes(
            got.process, wall, x, y, fit, identified["force_N"], rpm, depth_max_mm=args.depth_max, n_depths=args.depths,
            steps=args.steps)
        got.warnings.append(
            f"contact identified from {len(fit.forces_N)} supported tap test(s): k = {fit.stiffness_N_per_mm:.4g} N/mm "
            f"[{fit.intervals['stiffness_N_per_mm'][0]:.4g}, {fit.intervals['stiffness_N_per_mm'][1]:.4g}], c = "
            f"{fit.damping_Ns_per_mm:.3g} N s/mm [{fit.intervals['damping_Ns_per_mm'][0]:.3g}, "
            f"{fit.intervals['damping_Ns_per_mm'][1]:.3g}] (95 %); lowest limit at the interval ends in "
            "inputs.support.identified.lobes")
    got.x_mm = x
    if args.tolerance_mm is None and args.sle_depth is not None:
        args.tolerance_mm = part.process.tolerance_mm
    got.plausible_depth_mm, got.plausible_reason = float(part.wall_spec.height_mm), "the wall height"
    got.tool_frf = part.measurements.tool_frf
    got.spindle_power_kW, got.spindle_torque_Nm = part.process.spindle_power_kW, part.process.spindle_torque_Nm
    got.warnings += [f"{part.label}: {w}" for w in part.warnings]
    cal = getattr(getattr(wall, "map", None), "solid_calibration", None)   # the solid's fit to the probe points
    got.warnings += [f"solid calibration: {w}" for w in (cal.warnings if cal is not None else ())]
    if part.synthetic:
        got.warnings.append(f"{args.part}: the part's measurements are SYNTHETIC (made from the models plus noise)")
    return got


# ----------------------------------------------------------------------------- lobes map

#: Most positions one map evaluates. [-]
MAX_POSITIONS = 2000


def _map_csv(x, y, rpm, depth, kind) -> str:
    rows = ["x_mm,y_mm,rpm,depth_limit_mm,kind"]
    for i, xi in enumerate(x):
        rows += [f"{xi:.6g},{y:.6g},{r:.6g},{depth[i, j]:.6g},{kind[i, j]}" for j, r in enumerate(rpm)]
    return "\n".join(rows) + "\n"


def run_map(args) -> int:
    """``thinwall lobes map --part P --rpm A:B:S --x=A:B:S [--y Y]``: limiting depth over (position, speed)."""
    from pathlib import Path

    import numpy as np

    from stability import process_from_scenario
    from stability.sweep import sweep_positions
    from thinwall.parts import resolve_part
    from thinwall_base.outputs import atomic_write_bytes, atomic_write_text

    if args.part is None:
        raise InvalidParameterError("lobes map needs --part P (the wall whose FRF changes along the path)")
    _check_part_options(args)
    _check_dask_options(args)
    for option, value in (("--sle-depth", args.sle_depth), ("--tolerance-mm", args.tolerance_mm),
                          ("--speeds-per-chunk", args.speeds_per_chunk), ("--recommend", args.recommend or None),
                          ("--operating-point", args.operating_point), ("--spindle-power", args.spindle_power),
                          ("--spindle-torque", args.spindle_torque)):
        if value is not None:
            raise InvalidParameterError(f"{option}: not with lobes map")
    if args.x is None:
        raise InvalidParameterError("lobes map needs the positions --x=START:STOP:STEP [mm]")
    outputs = _check_outputs(args)
    rpm = parse_rpm_range(args.rpm)
    xs = parse_range(args.x, "--x", positive=False, most=MAX_POSITIONS)
    part = resolve_part(args.part)
    y = float(args.y) if args.y is not None else float(part.process.probe_y_mm)
    if args.radial_immersion is not None and args.radial_immersion > 1:
        raise InvalidParameterError(f"--radial-immersion must lie in (0, 1], got {args.radial_immersion:g}")
    process = process_from_scenario(part.scenario(), radial_immersion=args.radial_immersion, milling=args.milling)
    from thinwall.pipelines.stability import PartDynamics

    contact = _part_contact(args, part)
    k_s, c_s, k_source = contact.stiffness_N_per_mm, contact.damping_Ns_per_mm, contact.source
    wall = PartDynamics(part, args.frf, args.modes, **_part_model(args))
    wall.check(xs, np.full(xs.size, y), option="--x")
    warnings, dynamics = [], []
    for x in xs:  # one interpolation or modal projection per position: cheap next to the sdm map
        dyn, warned = wall.at(float(x), y, contact)
        dynamics.append(dyn)
        warnings += [f"x = {x:g} mm: {w}" for w in warned]
    described = wall.describe()
    if args.tool_mode or args.tool_frf or part.measurements.tool_frf:
        from stability.tool import relative_dynamics

        if args.tool_mode and args.tool_frf:
            raise InvalidParameterError("give the tool as --tool-mode (repeatable) or as --tool-frf FILE, not both")
        tool = _tool_only(args, part)
        dynamics = [relative_dynamics(d, tool) for d in dynamics]
        described["tool"] = {"relative_frf": "wall + tool receptances at every position",
                             "from": args.tool_mode or str(args.tool_frf or part.measurements.tool_frf)}
    with dask_client(args) as client:
        lobes = sweep_positions(process, dynamics, rpm, client=client, method=args.method,
                                depth_max_mm=args.depth_max, n_depths=args.depths, steps=args.steps,
                                axial_discs=args.axial_discs)
    depth = np.array([lb.depth_limit_mm for lb in lobes])
    kind = np.array([lb.kind for lb in lobes])
    for x, lb in zip(xs, lobes):
        warnings += [f"x = {x:g} mm: {w}" for w in lb.warnings if not w.startswith("helix")]
    if process.helix_deg != 0 and not (args.axial_discs and args.method == "sdm"):
        warnings.insert(0, f"helix {process.helix_deg:g} deg taken as 0 (straight flutes), as both methods assume")
    deep = np.isfinite(depth) & (depth > part.wall_spec.height_mm)
    if np.any(deep):
        warnings.append(f"{int(deep.sum())} (position, speed) cell(s) have limits above the wall height "
                        f"({part.wall_spec.height_mm:g} mm): no depth that can be cut chatters there")
    if part.synthetic:
        warnings.append(f"{args.part}: the part's measurements are SYNTHETIC (made from the models plus noise)")
    records = [{"x_mm": float(x), "y_mm": y, "rpm": float(r),
                "depth_limit_mm": float(depth[i, j]) if np.isfinite(depth[i, j]) else None, "kind": str(kind[i, j])}
               for i, x in enumerate(xs) for j, r in enumerate(rpm)]
    support = {"stiffness_N_per_mm": k_s, "damping_Ns_per_mm": c_s, "stiffness_from": k_source,
               "point": "follows the cutting point"} if k_s > 0 or c_s > 0 else None
    inputs = {"part": args.part, "x": args.x, "y_mm": y, "rpm": args.rpm, "method": args.method, **described,
              "scenario": str(part.process.scenario), "process": process.as_dict(), "support": support}
    if args.method == "sdm":
        inputs["sdm"] = {"depth_max_mm": [lb.depth_max_mm for lb in lobes] if args.depth_max is None
                         else args.depth_max, "depths": args.depths,
                         "steps": sorted({int(lb.steps) for lb in lobes}) if args.steps is None else args.steps,
                         "axial_discs": args.axial_discs}
    if args.workers or args.scheduler:
        inputs["dask"] = {"workers": args.workers, "scheduler": args.scheduler, "positions_per_task": 1}
    finite = np.isfinite(depth)
    if args.csv:
        atomic_write_text(args.csv, _map_csv(xs, y, rpm, depth, kind), force=args.force)
    if args.png:
        from reports.figures_stability import lobes_map_png

        title = (f"{args.method} lobes, {Path(str(args.part)).stem}, y = {y:g} mm, "
                 + (f"support {k_s:g} N/mm" if support else "unsupported"))
        # the colour scale stops at the wall height: deeper limits cannot be cut anyway
        top = min(float(np.nanmax(np.where(finite, depth, np.nan))) if np.any(finite) else 1.0,
                  float(part.wall_spec.height_mm))
        atomic_write_bytes(args.png, lobes_map_png(xs, rpm, depth, kind, title=title, depth_top_mm=top),
                           force=args.force)
    lines = [f"{args.method} lobes map, {xs.size} positions x {xs[0]:g}..{xs[-1]:g} mm at y = {y:g} mm, "
             f"{rpm.size} speeds {rpm[0]:g}-{rpm[-1]:g} rpm, "
             + ("support " + f"{k_s:g} N/mm, {c_s:g} N*s/mm following the cut" if support else "unsupported")]
    lines += _model_lines(inputs)
    if np.any(finite):
        i, j = np.unravel_index(int(np.nanargmin(np.where(finite, depth, np.nan))), depth.shape)
        lines.append(f"lowest limiting depth {depth[i, j]:.4g} mm at x = {xs[i]:g} mm, {rpm[j]:g} rpm ({kind[i, j]})")
        per_x = np.nanmin(np.where(finite, depth, np.nan), axis=1)
        k = int(np.nanargmax(per_x))
        lines.append(f"best position: x = {xs[k]:g} mm, lowest limit over the speeds {per_x[k]:.4g} mm")
    n_flip = int(np.sum(kind == "flip"))
    if n_flip:
        lines.append(f"{n_flip} of {kind.size} cells limited by flip (period-doubling) lobes")
    lines += [f"warning: {w}" for w in warnings]
    lines += [f"wrote {p}" for p in outputs]
    emit(args, {"results": records, "warnings": warnings, "inputs": inputs}, "\n".join(lines))
    return 0
