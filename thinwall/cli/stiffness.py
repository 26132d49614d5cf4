"""``thinwall stiffness``: static stiffness of the wall at points, on a grid or along a path."""

from __future__ import annotations

import argparse
import math
import os
import re

from thinwall.cli._common import (add_common_options, emit, parse_float_list, parse_points, positive_float,
                                  positive_int)
from thinwall_base.errors import InvalidParameterError

MODELS = ("beam", "calibrated", "measured", "plate", "separable")  # checked against the registry in run()
PATHS = ("straight", "rectangle", "circle")
#: Most query points one call evaluates (a guard against --grid or --path-spacing typos exhausting memory). [-]
MAX_QUERY_POINTS = 1_000_000


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "stiffness", help="static stiffness k(x, y) of the wall from a beam, plate or measured-point model",
        description="Static stiffness normal to the wall [N/mm] at points of the wall (workpiece frame: "
        "Xw 0..-250 mm along the length, Yw 0 (free top edge) .. -101.6 mm (clamped bottom)). Models: "
        "beam (Euler-Bernoulli cantilever on the dynamometer spring, App. B.4), plate (Kirchhoff plate FE, "
        "clamped bottom edge, point force), measured (parabola through D.2 Table 1, constant over the "
        "height), separable (measured k(x) times the beam's height ratio, §4.3.4.1), calibrated (plate with "
        "an effective modulus fitted to D.2 Table 1). The §4.3.4.2 rectangle is printed with the corner "
        "(-90, 0) twice; we use (-160,0) -> (-160,-5) -> (-90,-5) -> (-90,0) -> (-160,0). JSON: "
        '{"results": [{"x_mm", "y_mm", "stiffness_N_per_mm"}, ...], "warnings": [...], "inputs": {...}}; a point on a rigid '
        "clamp has infinite stiffness, written as null.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument("--model", required=True, choices=MODELS, help="stiffness model")
    where = parser.add_argument_group("where (exactly one)")
    where.add_argument("--points", metavar="X1,Y1;X2,Y2;...",
                       help="query points, workpiece frame [mm], e.g. --points '-10,-6;-125,-6' (quote the ';' "
                       "for the shell)")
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
    out = parser.add_argument_group("output")
    out.add_argument("--csv", metavar="FILE", help="write x_mm,y_mm,stiffness_N_per_mm")
    out.add_argument("--png", metavar="FILE", help="contour plot of the map with the measured points")
    out.add_argument("--mesh-out", metavar="FILE.ply|FILE.glb", help="wall face coloured by log stiffness")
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


def build_map_from_args(args, wall):
    """The StiffnessMap the options describe (shared with ``thinwall frf``)."""
    from stiffness.registry import available_maps, build_map

    if args.model not in available_maps():  # the choices list above must follow the registry
        raise InvalidParameterError(f"--model {args.model!r} is not registered; known: {', '.join(available_maps())}")
    base = getattr(args, "base_stiffness", None)
    if getattr(args, "rigid_base", False):
        if base is not None:
            raise InvalidParameterError("give --base-stiffness or --rigid-base, not both")
        base = math.inf
    thickness = None
    if getattr(args, "geometry", None):
        from stiffness.geometry import load_mesh, thickness_field_from_mesh
        thickness = thickness_field_from_mesh(load_mesh(args.geometry), wall, spacing_mm=args.thickness_grid,
                                              name=args.geometry)
    options = {"n_elements": getattr(args, "elements", None), "base_stiffness_N_per_mm": base,
               "degree": getattr(args, "degree", None), "mesh_size_mm": getattr(args, "mesh_size", None),
               "thickness": thickness}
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
    from stiffness.maps import Wall
    from thinwall_base.outputs import atomic_write_bytes, atomic_write_text, check_writable

    wall = Wall()
    outputs = [p for p in (args.csv, args.png, args.mesh_out) if p]
    if len({os.path.realpath(p) for p in outputs}) < len(outputs):
        raise InvalidParameterError(f"--csv, --png and --mesh-out must name different files, got {', '.join(outputs)}")
    for path in outputs:
        check_writable(path, force=args.force)
    if args.png and not args.png.lower().endswith(".png"):
        raise InvalidParameterError(f"--png: {args.png}: file name must end in .png")
    if args.mesh_out and not args.mesh_out.lower().endswith((".ply", ".glb")):
        raise InvalidParameterError(f"--mesh-out: {args.mesh_out}: file name must end in .ply or .glb")
    x, y, path = _query_points(args, wall)
    wall.check_points(x, y)
    smap = build_map_from_args(args, wall)
    k = smap.stiffness_N_per_mm(x, y)
    # compute every output before writing the first one
    csv_text = png_data = mesh_data = None
    if args.csv:
        lines = ["x_mm,y_mm,stiffness_N_per_mm"] + [f"{a:.6g},{b:.6g},{c:.8g}" for a, b, c in zip(x, y, k)]
        csv_text = "\n".join(lines) + "\n"
    if args.mesh_out:
        from stiffness.geometry import map_mesh_bytes
        mesh_data = map_mesh_bytes(smap, args.mesh_out)
    if args.png:
        from reports.figures import render_png
        from reports.sections.stiffness import stiffness_map_figure

        png_data = render_png(stiffness_map_figure(smap, path=path, query=(x, y)), dpi=120)
    if csv_text is not None:
        atomic_write_text(args.csv, csv_text, force=args.force)
    if mesh_data is not None:
        atomic_write_bytes(args.mesh_out, mesh_data, force=args.force)
    if png_data is not None:
        atomic_write_bytes(args.png, png_data, force=args.force)
    results = [{"x_mm": float(a), "y_mm": float(b), "stiffness_N_per_mm": float(c)} for a, b, c in zip(x, y, k)]
    extra = {}
    if path is not None:
        from stiffness.separable import path_mean_stiffness

        extra["path"] = {"name": path.name, "length_mm": path.length_mm,
                         "mean_stiffness_N_per_mm": path_mean_stiffness(smap, path)}
    emit(args, results, _text(smap, x, y, k, path, outputs), **extra)
    return 0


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
