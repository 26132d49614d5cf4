"""``thinwall stiffness``: static stiffness of the wall at points, on a grid or along a path."""

from __future__ import annotations

import argparse
import math
import os
import re
import sys

from thinwall.cli._common import (add_common_options, emit, parse_float_list, parse_points, positive_float,
                                  positive_int)
from thinwall.parts import add_part_option
from thinwall_base.errors import InputFileError, InvalidParameterError

MODELS = ("beam", "calibrated", "measured", "plate", "separable", "solid")  # checked against the registry in run()
PATHS = ("straight", "rectangle", "circle")
#: Most query points one call evaluates (a guard against --grid or --path-spacing typos exhausting memory). [-]
MAX_QUERY_POINTS = 1_000_000


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "stiffness", help="static stiffness k(x, y) of the wall from a beam, plate or measured-point model",
        description="Static stiffness normal to the wall [N/mm] at points of the wall of --part (default the "
        "thesis wall; workpiece frame: Xw 0..-length along the length, Yw 0 (free top edge) .. -height). The "
        "part gives the size, material, thickness (uniform, pockets, mesh), clamped edges and, for calibrated, "
        "measured and separable, the probe points; points closer than 5 thicknesses to a clamp get a warning "
        "(the plate overstates the stiffness there). Thesis models: "
        "beam (Euler-Bernoulli cantilever on the dynamometer spring, App. B.4), plate (Kirchhoff plate FE, "
        "clamped bottom edge, point force), measured (parabola through D.2 Table 1, constant over the "
        "height), separable (measured k(x) times the beam's height ratio, §4.3.4.1), calibrated (plate with "
        "an effective modulus fitted to D.2 Table 1). The §4.3.4.2 rectangle is printed with the corner "
        "(-90, 0) twice; we use (-160,0) -> (-160,-5) -> (-90,-5) -> (-90,0) -> (-160,0). JSON: "
        '{"results": [{"x_mm", "y_mm", "stiffness_N_per_mm"}, ...], "warnings": [...], "inputs": {...}}; a point on a rigid '
        "clamp has infinite stiffness, written as null.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument("--model", required=True, choices=MODELS, help="stiffness model")
    add_part_option(parser)
    where = parser.add_argument_group("where (exactly one)")
    where.add_argument("--points", metavar="X1,Y1;X2,Y2;...",
                       help="query points, workpiece frame [mm], e.g. --points '-10,-6;-125,-6' (quote the ';' "
                       "for the shell); --model solid also takes X,Y,Z (a point on any face; X,Y alone is on the "
                       "machined face)")
    where.add_argument("--grid", metavar="NX,NY", help="NX x NY grid over the whole wall, edges included")
    where.add_argument("--path", choices=PATHS, help="a §4.3.4.2 tool path (straight = Yw -6 mm, X-250 to X0)")
    where.add_argument("--path-spacing", type=positive_float("--path-spacing"), default=0.5,
                       help="sample spacing along --path [mm]")
    model = parser.add_argument_group("model options")
    model.add_argument("--elements", type=positive_int("--elements"),
                       help="beam elements along the height (beam, separable; default 21)")
    model.add_argument("--mesh-size", type=positive_float("--mesh-size"),
                       help="plate element size (plate, calibrated; default 5) [mm]")
    model.add_argument("--base-stiffness", type=positive_float("--base-stiffness"),
                       help="beam base spring (beam, separable; default 2e6 = the dynamometer) [N/mm]")
    model.add_argument("--rigid-base", action="store_true", help="clamp the beam base rigidly")
    model.add_argument("--degree", type=positive_int("--degree"),
                       help="degree of the fit through the measured points (measured, separable; default 2)")
    model.add_argument("--geometry", metavar="FILE.stl",
                       help="watertight mesh of the part (workpiece frame, mm): its thickness field over the "
                       "wall, by ray casting, replaces the uniform thickness (plate, calibrated, beam)")
    model.add_argument("--thickness-grid", type=positive_float("--thickness-grid"), default=2.0,
                       help="spacing of the ray-casting grid for --geometry [mm]")
    from thinwall.cli._solid import add_solid_options
    add_solid_options(model)
    out = parser.add_argument_group("output")
    out.add_argument("--csv", metavar="FILE", help="write x_mm,y_mm,stiffness_N_per_mm")
    out.add_argument("--png", metavar="FILE", help="contour plot of the map with the measured points (--model "
                     "solid: the map coloured on the 3-D part, with clamps, probe points, tool path and support point)")
    out.add_argument("--mesh-out", metavar="FILE.ply|FILE.glb", help="wall face coloured by log stiffness")
    out.add_argument("--glb", metavar="FILE.glb", help="the map as a coloured mesh in glTF binary (to rotate in a "
                     "viewer; --model solid: the part's 3-D surface with its clamps)")
    out.add_argument("--ply", metavar="FILE.ply", help="the same coloured mesh as PLY (vertex colours)")
    add_common_options(out)
    parser.set_defaults(func=run)


def _query_points(args, wall):
    import numpy as np

    from stiffness.paths import path_by_name

    given = [name for name in ("points", "grid", "path") if getattr(args, name) is not None]
    if len(given) != 1:
        raise InvalidParameterError("give exactly one of --points, --grid, --path"
                                    + (f" (got {', '.join('--' + g for g in given)})" if given else ""))
    if args.points is not None:
        pts = parse_points(args.points)
        _check_count(len(pts), "--points")
        return pts[:, 0], pts[:, 1], None
    if args.grid is not None:
        nx, ny = parse_float_list(args.grid, option="--grid", count=2)
        if nx != int(nx) or ny != int(ny) or nx < 1 or ny < 1:
            raise InvalidParameterError(f"--grid: expected two positive integers NX,NY, got {args.grid!r}")
        _check_count(nx * ny, "--grid")
        X, Y = np.meshgrid(np.linspace(-wall.length_mm, 0.0, int(nx)) if nx > 1 else np.array([-wall.length_mm / 2]),
                           np.linspace(-wall.height_mm, 0.0, int(ny)) if ny > 1 else np.array([-wall.height_mm / 2]))
        return X.reshape(-1), Y.reshape(-1), None
    # the path's length from a coarse sampling, so a tiny --path-spacing fails before it allocates
    _check_count(path_by_name(args.path, 1.0).length_mm / args.path_spacing, "--path-spacing")
    path = path_by_name(args.path, args.path_spacing)
    return np.asarray(path.x_mm), np.asarray(path.y_mm), path


def _check_count(n_points: float, option: str) -> None:
    if n_points > MAX_QUERY_POINTS:
        raise InvalidParameterError(f"{option}: {n_points:.4g} query points, more than the {MAX_QUERY_POINTS} "
                                    f"one call evaluates")


#: Models that are made from the part's own probe points (measurements.stiffness).
POINT_MODELS = ("calibrated", "measured", "separable")


def part_points(part):
    """The part's probe points for ``build_map(points=)``; None where they are D.2 Table 1.

    The thesis part's points are D.2 Table 1, which ``stiffness`` calibrates with their
    known rounding (0.1 um/N) and all three parameters: None keeps that fit and today's
    output. Any other part's points are its own (5 % standard uncertainty, see
    ``stiffness.calibrate_plate``).
    """
    import numpy as np

    from stiffness import measured_points

    x, y, k = part.probe_point_arrays()
    tx, ty, tk = measured_points()
    if x.shape == tx.shape and np.allclose(x, tx) and np.allclose(y, ty) and np.allclose(k, tk):
        return None
    return x, y, k


def part_thickness(part):
    """The part's thickness field, or None for a uniform wall (the models' own default)."""
    spec = part.wall_spec
    if spec.geometry is None and not spec.pockets:
        return None
    return part.thickness_field()


def build_map_from_args(args, wall, part=None):
    """The StiffnessMap the options describe (shared with ``thinwall frf``).

    ``part`` gives the thickness field (pockets, mesh) and, for the point models
    (calibrated, measured, separable), the probe points. [-]
    """
    from stiffness.registry import available_maps, build_map, map_options

    if args.model not in available_maps(include_heavy=True):  # the choices list above must follow the registry
        raise InvalidParameterError(f"--model {args.model!r} is not registered; known: "
                                    f"{', '.join(available_maps(include_heavy=True))}")
    if args.model == "solid" and part is not None:   # the part's own geometry, clamps and machined face
        from thinwall.cli._solid import solid_map_for
        return solid_map_for(part, args)
    base = getattr(args, "base_stiffness", None)
    if getattr(args, "rigid_base", False):
        if base is not None:
            raise InvalidParameterError("give --base-stiffness or --rigid-base, not both")
        base = math.inf
    thickness = part_thickness(part) if part is not None else None
    points = None
    if part is not None and args.model in POINT_MODELS:
        if "stiffness" not in part.measurements.tables:
            raise InputFileError(f"{part.label}: measurements.stiffness: not given in this part file; "
                                 f"--model {args.model} is made from the part's probe points")
        points = part_points(part)
    if getattr(args, "geometry", None):
        from stiffness.geometry import load_mesh, thickness_field_from_mesh
        thickness = thickness_field_from_mesh(load_mesh(args.geometry), wall, spacing_mm=args.thickness_grid,
                                              name=args.geometry)
    options = {"n_elements": getattr(args, "elements", None), "base_stiffness_N_per_mm": base,
               "degree": getattr(args, "degree", None), "mesh_size_mm": getattr(args, "mesh_size", None),
               "thickness": thickness if "thickness" in map_options(args.model) else None,
               "points": points}
    try:
        return build_map(args.model, wall=wall, **options)
    except InvalidParameterError as exc:
        # name the command-line options rather than the Python ones ("PlateModel.mesh_size_mm=0.1 mm"
        # becomes "--mesh-size=0.1 mm")
        message = str(exc)
        for py, cli in (("n_elements", "--elements"), ("base_stiffness_N_per_mm", "--base-stiffness/--rigid-base"),
                        ("mesh_size_mm", "--mesh-size"), ("thickness", "--geometry"), ("degree", "--degree"),
                        ("reference_y_mm", "reference height")):
            message = re.sub(rf"\b(?:BeamModel\.|PlateModel\.)?{py}\b", cli, message)
        raise InvalidParameterError(message) from None


def run(args) -> int:
    from thinwall.parts import resolve_part
    from thinwall_base.outputs import atomic_write_bytes, atomic_write_text, check_writable

    part = resolve_part(args.part)
    wall = part.wall()
    outputs = [p for p in (args.csv, args.png, args.mesh_out, args.glb, args.ply) if p]
    if len({os.path.realpath(p) for p in outputs}) < len(outputs):
        raise InvalidParameterError(f"--csv, --png, --mesh-out, --glb and --ply must name different files, got "
                                    f"{', '.join(outputs)}")
    for option, value, suffixes in (("--png", args.png, (".png",)), ("--mesh-out", args.mesh_out, (".ply", ".glb")),
                                    ("--glb", args.glb, (".glb",)), ("--ply", args.ply, (".ply",))):
        if value and not value.lower().endswith(suffixes):
            raise InvalidParameterError(f"{option}: {value}: file name must end in {' or '.join(suffixes)}")
    for path in outputs:
        check_writable(path, force=args.force)
    if args.model == "solid":
        from thinwall.cli._solid import run_solid
        return run_solid(args, part, part_inputs(part))
    x, y, path = _query_points(args, wall)
    wall.check_points(x, y)
    smap = build_map_from_args(args, wall, part)
    k = smap.stiffness_N_per_mm(x, y)
    calibration = getattr(smap, "calibration", None)
    warnings = list(part.warnings) + smap.warnings_for(x, y)
    if calibration is not None:
        warnings += list(calibration.warnings)
        # probe points in the near-clamp band pull the fit: the plate is too stiff there, so a real
        # part's modulus would come out low (the synthetic rib's points were made by the plate itself)
        warnings += [f"calibration: probe {w}" for w in smap.warnings_for(calibration.x_mm, calibration.y_mm)]
    # compute every output before writing the first one
    csv_text = png_data = None
    if args.csv:
        lines = ["x_mm,y_mm,stiffness_N_per_mm"] + [f"{a:.6g},{b:.6g},{c:.8g}" for a, b, c in zip(x, y, k)]
        csv_text = "\n".join(lines) + "\n"
    mesh_data = {}
    for target in (args.mesh_out, args.glb, args.ply):
        if target:
            from stiffness.geometry import map_mesh_bytes
            mesh_data[target] = map_mesh_bytes(smap, target)
    if args.png:
        png_data = _png(smap, part, calibration, path, (x, y))
    if csv_text is not None:
        atomic_write_text(args.csv, csv_text, force=args.force)
    for target, data in mesh_data.items():
        atomic_write_bytes(target, data, force=args.force)
    if png_data is not None:
        atomic_write_bytes(args.png, png_data, force=args.force)
    results = [{"x_mm": float(a), "y_mm": float(b), "stiffness_N_per_mm": float(c)} for a, b, c in zip(x, y, k)]
    extra = {}
    if calibration is not None:
        extra["calibration"] = calibration_record(calibration)
    if path is not None:
        from stiffness.separable import path_mean_stiffness

        extra["path"] = {"name": path.name, "length_mm": path.length_mm,
                         "mean_stiffness_N_per_mm": path_mean_stiffness(smap, path)}
    if not args.json:
        for w in warnings:
            print(f"warning: {w}", file=sys.stderr)
    text = _text(smap, x, y, k, path, [])
    if calibration is not None:
        text += "\n" + calibration_text(calibration, wall)
    text += "".join(f"\nwrote {p}" for p in outputs)
    emit(args, results, text, warnings=warnings, inputs=part_inputs(part), **extra)
    return 0


def _png(smap, part, calibration, path, query) -> bytes:
    """The map figure of this part (outline, pockets, clamps, its own probe points)."""
    import numpy as np

    from reports.figures import render_png
    from reports.figures_part import PART_DPI, part_stiffness_map_figure

    probes = residual = None
    if "stiffness" in part.measurements.tables:
        table = part.probe_points()
        labels = table["point"] if "point" in table else [f"P{i + 1}" for i in range(len(table))]
        probes = (table["x_mm"].to_numpy(), table["y_mm"].to_numpy(), list(labels))
        if calibration is not None and np.allclose(calibration.x_mm, probes[0]):
            residual = 100.0 * calibration.relative_residuals
    pockets = [(p.x_mm, p.y_mm, p.floor_mm) for p in part.wall_spec.pockets]
    title = f"{part.name}: model {smap.name}" + (" (SYNTHETIC data)" if part.synthetic and
                                                  "synthetic" not in part.name.lower() else "")
    fig = part_stiffness_map_figure(smap, title=title, pockets=pockets, probes=probes, residual_pct=residual,
                                    path=path, query=None if path is not None else query)
    return render_png(fig, dpi=PART_DPI)


def part_inputs(part) -> dict:
    """What the part contributed, for the JSON ``inputs``."""
    return {"part_file": str(part.file), "part_name": part.name, "part_synthetic": part.synthetic}


def calibration_record(result) -> dict:
    """The calibration for --json: fitted parameters, sigma, chi^2, residual per point."""
    return {"free": list(result.free), "at_bound": list(result.at_bound),
            "parameters": {n: result.parameters[n] for n in result.free},
            "standard_deviation": {n: result.standard_deviation[n] for n in result.free},
            "upper_limit_95": {n: result.upper_limit_95[n] for n in result.at_bound if n in result.upper_limit_95},
            "chi_square": result.chi_square, "degrees_of_freedom": result.degrees_of_freedom,
            "uncertainty": result.uncertainty, "warnings": list(result.warnings),
            "points": [{"x_mm": float(a), "y_mm": float(b), "measured_N_per_mm": float(m),
                        "calibrated_N_per_mm": float(c), "residual_N_per_mm": float(c - m),
                        "relative_residual": float(c / m - 1.0)}
                       for a, b, m, c in zip(result.x_mm, result.y_mm, result.measured_N_per_mm,
                                             result.predicted_N_per_mm)]}


def calibration_text(result, wall) -> str:
    """The calibration for the text output: parameters +- sigma, chi^2/dof, residual per point."""
    lines = [f"calibration: {len(result.measured_N_per_mm)} probe points, uncertainty {result.uncertainty}"]
    for name in result.free:
        value, sigma = result.parameters[name], result.standard_deviation[name]
        if name in result.at_bound:
            limit = result.upper_limit_95.get(name)
            spread = "at its bound" + (f" (< {limit:.2g}, one-sided 95 %)" if limit is not None else "")
        else:
            spread = f"+- {sigma:.3g}"
        note = (f"  (E = {value * wall.youngs_modulus_MPa:.5g} MPa)" if name == "modulus_scale"
                else "  (rotational, in units of the plate's H/D)")
        # a value a thousandth of its sigma is zero within round-off (a rigid clamp): its digits
        # are the optimiser's, not the data's
        shown = "0" if name in result.at_bound or abs(value) < 1e-3 * sigma else f"{value:.4g}"
        lines.append(f"  {name} = {shown} {spread}{note}")
    dof = result.degrees_of_freedom
    lines.append(f"  chi^2/dof = {result.chi_square:.3g}/{dof} = {result.chi_square / dof:.3g}" if dof > 0 else
                 f"  chi^2 = {result.chi_square:.3g} with 0 degrees of freedom (as many points as parameters)")
    lines.append(f"{'x_mm':>10} {'y_mm':>10} {'measured_N_per_mm':>18} {'calibrated_N_per_mm':>20} "
                 f"{'residual_pct':>13}")
    lines += [f"{a:10.3f} {b:10.3f} {m:18.6g} {c:20.6g} {100 * (c / m - 1):13.2f}"
              for a, b, m, c in zip(result.x_mm, result.y_mm, result.measured_N_per_mm, result.predicted_N_per_mm)]
    return "\n".join(lines)


def _text(smap, x, y, k, path, outputs) -> str:
    import numpy as np

    lines = [f"model: {smap.name}  ({len(k)} point{'s' if len(k) != 1 else ''})"]
    if len(k) <= 50:
        lines.append(f"{'x_mm':>10} {'y_mm':>10} {'stiffness_N_per_mm':>20}")
        lines += [f"{a:10.3f} {b:10.3f} {c:20.6g}" for a, b, c in zip(x, y, k)]
    finite = np.isfinite(k)
    if finite.any():
        lines.append(f"min {k[finite].min():.6g}  max {k[finite].max():.6g} N/mm"
                     + (f"  ({(~finite).sum()} on a rigid clamp: inf)" if (~finite).any() else ""))
    if path is not None:
        from stiffness.separable import path_mean_stiffness
        lines.append(f"path {path.name}: length {path.length_mm:.1f} mm, arc-length mean stiffness "
                     f"{path_mean_stiffness(smap, path):.6g} N/mm")
    lines += [f"wrote {p}" for p in outputs]
    return "\n".join(lines)
