"""``thinwall geometry``: part meshes (the thesis's T-profile, pocketed walls) and their thickness fields."""

from __future__ import annotations

import argparse

from thinwall.cli._common import add_common_options, emit, parse_float_list, positive_float
from thinwall.parts import add_part_option
from thinwall_base.errors import InputFileError, InvalidParameterError


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "geometry", help="write the T-profile mesh or a pocketed wall; measure a mesh's wall thickness",
        description="Watertight part meshes in the workpiece frame [mm] (Xw 0..-length, Yw 0 top .. -height "
        "top of the flange, wall between Zw = 0 and Zw = thickness).")
    sub = parser.add_subparsers(dest="geometry_command", metavar="WHAT")
    sub.required = True
    t = sub.add_parser("tprofile", help="the thesis's T-profile (wall plus flange) as a watertight mesh",
                       description="T-profile of Fig 3.4: 250 x 101.6 x 9.5 mm wall on a flange (default "
                       "101.6 mm wide, 9.5 mm thick, below the wall, centred on it: a standard 4 x 4 x 3/8 in tee).",
                       formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    _wall_options(t)
    t.add_argument("--flange-width", type=positive_float("--flange-width"), default=101.6, help="[mm]")
    t.add_argument("--flange-thickness", type=positive_float("--flange-thickness"), default=9.5, help="[mm]")
    t.add_argument("--out", required=True, metavar="FILE.stl", help="mesh file (.stl, .ply, .obj, .off, .glb)")
    add_common_options(t)
    t.set_defaults(func=run_tprofile)
    p = sub.add_parser("pocket", help="a wall with rectangular pockets (--pocket, or the part's wall.pockets)",
                       formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    _wall_options(p)
    p.add_argument("--pocket", metavar="X0,X1,Y0,Y1,DEPTH",
                   help="pocket x range, y range and depth [mm], e.g. --pocket -150,-100,-40,-10,4 "
                        "(default: the part's wall.pockets)")
    p.add_argument("--out", required=True, metavar="FILE.stl", help="mesh file")
    add_common_options(p)
    p.set_defaults(func=run_pocket)
    th = sub.add_parser("thickness", help="thickness field of a watertight mesh over the wall (ray casting)",
                        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    _wall_options(th)
    th.add_argument("mesh", metavar="FILE", nargs="?",
                    help="watertight mesh in the workpiece frame [mm] (default: the part's wall.geometry, "
                         "placed with its scale and offset_mm)")
    th.add_argument("--spacing", type=positive_float("--spacing"), default=2.0, help="grid spacing [mm]")
    th.add_argument("--csv", metavar="FILE", help="write x_mm,y_mm,thickness_mm")
    add_common_options(th)
    th.set_defaults(func=run_thickness)


def _wall_options(parser) -> None:
    add_part_option(parser)
    parser.add_argument("--length", type=positive_float("--length"), help="wall length (default: the part's) [mm]")
    parser.add_argument("--height", type=positive_float("--height"), help="wall height (default: the part's) [mm]")
    parser.add_argument("--thickness", type=positive_float("--thickness"),
                        help="wall thickness (default: the part's) [mm]")


def _part(args):
    from thinwall.parts import resolve_part
    return resolve_part(args.part)


def _wall(args, part=None):
    """The part's wall, with --length/--height/--thickness where given."""
    import dataclasses

    wall = (part or _part(args)).wall()
    given = {name: value for name, value in (("length_mm", args.length), ("height_mm", args.height),
                                              ("thickness_mm", args.thickness)) if value is not None}
    return dataclasses.replace(wall, **given)


def _write_mesh(args, mesh, extra: dict) -> int:
    from pathlib import Path

    from stiffness.geometry import MESH_FORMATS, mesh_bytes
    from thinwall_base.outputs import atomic_write_bytes

    fmt = Path(args.out).suffix.lower().lstrip(".")
    if fmt not in MESH_FORMATS:
        raise InvalidParameterError(f"--out: {args.out}: format must be one of {', '.join(MESH_FORMATS)}")
    data = mesh_bytes(mesh, fmt)
    atomic_write_bytes(args.out, data, force=args.force)
    record = {"file": args.out, "watertight": bool(mesh.is_watertight), "volume_mm3": float(mesh.volume),
              "faces": int(len(mesh.faces)), "bounds_mm": mesh.bounds.tolist(), **extra}
    emit(args, [record], f"wrote {args.out}: {len(mesh.faces)} triangles, watertight {mesh.is_watertight}, "
                        f"volume {mesh.volume:.6g} mm^3")
    return 0


def run_tprofile(args) -> int:
    from stiffness.geometry import tprofile_mesh
    from thinwall_base.outputs import check_writable

    check_writable(args.out, force=args.force)
    mesh = tprofile_mesh(_wall(args), flange_width_mm=args.flange_width, flange_thickness_mm=args.flange_thickness)
    return _write_mesh(args, mesh, {"flange_width_mm": args.flange_width,
                                    "flange_thickness_mm": args.flange_thickness})


def run_pocket(args) -> int:
    import numpy as np

    from stiffness.geometry import stepped_wall_mesh
    from thinwall_base.outputs import check_writable

    check_writable(args.out, force=args.force)
    part = _part(args)
    wall = _wall(args, part)
    if args.pocket is not None:
        x0, x1, y0, y1, depth = parse_float_list(args.pocket, option="--pocket", count=5)
        (x0, x1), (y0, y1) = sorted((x0, x1)), sorted((y0, y1))
        if not (-wall.length_mm < x0 < x1 < 0 and -wall.height_mm < y0 < y1 < 0):
            raise InvalidParameterError(f"--pocket: the pocket must lie strictly inside the wall "
                                        f"(x in (-{wall.length_mm:g}, 0), y in (-{wall.height_mm:g}, 0) mm)")
        if not 0 < depth < wall.thickness_mm:
            raise InvalidParameterError(f"--pocket: depth must lie in (0, {wall.thickness_mm:g}) mm, got {depth:g}")
        pockets = [((x0, x1), (y0, y1), wall.thickness_mm - depth)]
    elif part.wall_spec.pockets:
        pockets = [(p.x_mm, p.y_mm, p.floor_mm) for p in part.wall_spec.pockets]
    else:
        raise InvalidParameterError(f"--pocket: not given, and {part.label} has no wall.pockets")
    xe = np.unique(np.clip([-wall.length_mm, 0.0, *(v for p in pockets for v in p[0])], -wall.length_mm, 0.0))
    ye = np.unique(np.clip([-wall.height_mm, 0.0, *(v for p in pockets for v in p[1])], -wall.height_mm, 0.0))
    xc, yc = (xe[:-1] + xe[1:]) / 2, (ye[:-1] + ye[1:]) / 2
    t = np.full((yc.size, xc.size), wall.thickness_mm)
    for (px0, px1), (py0, py1), floor in pockets:   # overlapping pockets: the thinner floor wins
        inside = (yc[:, None] > py0) & (yc[:, None] < py1) & (xc[None, :] > px0) & (xc[None, :] < px1)
        t = np.where(inside, np.minimum(t, floor), t)
    mesh = stepped_wall_mesh(xe, ye, t)
    return _write_mesh(args, mesh, {"pockets_mm": [[*p[0], *p[1], p[2]] for p in pockets],
                                    "part": args.part})


def run_thickness(args) -> int:
    import numpy as np

    from stiffness.geometry import load_mesh, thickness_field_from_mesh
    from thinwall_base.outputs import atomic_write_text, check_writable

    if args.csv:
        check_writable(args.csv, force=args.force)
    part = _part(args)
    spec = part.wall_spec
    if args.mesh is not None:
        mesh_file, placement = args.mesh, {}
    elif spec.geometry is not None:
        mesh_file, placement = str(spec.geometry), {"scale": spec.scale, "offset_mm": spec.offset_mm}
    else:
        raise InputFileError(f"geometry thickness: no mesh given, and {part.label} has no wall.geometry")
    field = thickness_field_from_mesh(load_mesh(mesh_file), _wall(args, part), spacing_mm=args.spacing,
                                      name=mesh_file, **placement)
    if args.csv:
        X, Y = np.meshgrid(field.x_mm, field.y_mm)
        rows = ["x_mm,y_mm,thickness_mm"] + [f"{a:.6g},{b:.6g},{c:.6g}" for a, b, c in
                                              zip(X.reshape(-1), Y.reshape(-1), field.thickness_mm.reshape(-1))]
        atomic_write_text(args.csv, "\n".join(rows) + "\n", force=args.force)
    emit(args, [field.describe()], f"{mesh_file}: thickness {field.min_mm:.4g} .. {field.max_mm:.4g} mm on a "
                                 f"{field.x_mm.size} x {field.y_mm.size} grid" + (f"; wrote {args.csv}" if args.csv else ""))
    return 0
