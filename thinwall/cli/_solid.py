"""``--model solid`` for ``thinwall stiffness``: 3-D points, load direction, patch, read face, mesh check."""

from __future__ import annotations

import sys

from thinwall.cli._common import emit, parse_float_list
from thinwall_base.errors import InvalidParameterError

__all__ = ["add_solid_options", "add_solid_model_options", "solid_options_from", "run_solid", "solid_map_for",
           "parse_points_3d", "REFINE_MAX_POINTS"]

#: Up to this many query points the mesh is refined at each (patch / 2); more use the thickness field alone. [-]
REFINE_MAX_POINTS = 100


def add_solid_options(group) -> None:
    group.add_argument("--patch-mm", type=float, default=4.0,
                       help="solid: side of the square load patch (1 N uniform pressure) [mm]")
    group.add_argument("--read", choices=("front", "back", "patch"), default="front",
                       help="solid: read the displacement at the patch centre on the loaded face (front), on the "
                       "opposite face (back), or as the patch mean (patch)")
    group.add_argument("--direction", metavar="DX,DY,DZ",
                       help="solid: load direction (default: into the surface, along its inward normal)")
    group.add_argument("--elements-through", type=int, default=2,
                       help="solid: quadratic tetrahedra through every thin section (the element size is the local "
                       "thickness over this)")
    group.add_argument("--calibrate", action="store_true",
                       help="solid: fit a modulus scale to the part's probe points (measurements.stiffness) first "
                       "and report the calibrated stiffness (chi^2 with 5 %% point uncertainty)")
    group.add_argument("--check-mesh", action="store_true",
                       help="solid: solve again on a mesh refined by 2 and print the change at each point")


def add_solid_model_options(group, *, mesh_size: bool = True) -> None:
    """The mesh and sampling options of ``--model solid`` in sle, control, lobes and report --part."""
    from thinwall.cli._common import positive_float, positive_int
    from thinwall.pipelines.solid import GRID_MM

    if mesh_size:
        group.add_argument("--mesh-size", type=positive_float("--mesh-size"),
                           help="solid: largest element (default 4 x the thinnest section) [mm]")
    group.add_argument("--elements-through", type=positive_int("--elements-through"), default=2,
                       help="solid: quadratic tetrahedra through every thin section")
    group.add_argument("--patch-mm", type=positive_float("--patch-mm"), default=4.0,
                       help="solid: side of the square 1 N load patch [mm]")
    group.add_argument("--solid-grid", type=positive_float("--solid-grid"), default=GRID_MM,
                       help="solid: spacing of the grid the solid is sampled on over the machined face (the "
                       "compliance is interpolated between) [mm]")


def solid_options_from(args, model: str | None):
    """The ``SolidOptions`` of the command line for ``--model solid`` (None for the plate)."""
    if model != "solid":
        return None
    from thinwall.pipelines.solid import SolidOptions
    return SolidOptions.from_args(args)


def parse_points_3d(text: str):
    """``"x,y[,z];..."`` -> (n, 3) array with NaN where z is not given. [mm]"""
    import numpy as np

    rows = [r for r in text.split(";") if r.strip()]
    if not rows:
        raise InvalidParameterError("--points: no points given")
    out = []
    for r in rows:
        n = len(r.split(","))
        if n not in (2, 3):
            raise InvalidParameterError(f"--points: expected X,Y or X,Y,Z [mm], got {r.strip()!r}")
        v = parse_float_list(r, option="--points", count=n)
        out.append(list(v) + ([float("nan")] if n == 2 else []))
    return np.array(out, dtype=float)


def solid_map_for(part, args, refine_points=None):
    """The part's SolidStiffnessMap with the command's patch and read face."""
    from stiffness.registry import build_map
    from thinwall.parts.solid_spec import machined_normal

    options = {}
    if refine_points is not None and len(refine_points) <= REFINE_MAX_POINTS:
        options = {"refine_points_mm": tuple(map(tuple, refine_points)),
                   "refine_size_mm": getattr(args, "patch_mm", 4.0) / 2}
    if getattr(args, "mesh_size", None) is not None:
        options["max_size_mm"] = args.mesh_size
    through = getattr(args, "elements_through", 2)
    if not (isinstance(through, int) and through >= 1):
        raise InvalidParameterError(f"--elements-through must be an integer >= 1, got {through!r}")
    options["elements_through"] = through
    if getattr(args, "patch_mm", 4.0) <= 0:
        raise InvalidParameterError(f"--patch-mm must be > 0 mm, got {args.patch_mm!r}")
    return build_map("solid", wall=part.wall(), solid=part.solid(**options), patch_mm=getattr(args, "patch_mm", 4.0),
                     read_face=getattr(args, "read", "front"), machined_normal=machined_normal(part))


def run_solid(args, part, inputs: dict) -> int:
    import numpy as np

    from structure import stiffness_at

    path = None
    if args.grid is not None or args.path is not None:
        if args.points is not None:
            raise InvalidParameterError("give exactly one of --points, --grid, --path")
        from thinwall.cli.stiffness import _query_points
        x, y, path = _query_points(args, part.wall())
        pts = np.column_stack([x, y, np.full(x.size, np.nan)])
    elif args.points is not None:
        pts = parse_points_3d(args.points)
    else:
        raise InvalidParameterError("give exactly one of --points, --grid, --path")
    direction = None
    if args.direction:
        direction = parse_float_list(args.direction, option="--direction", count=3)
    coarse = solid_map_for(part, args)          # lifts X,Y onto the machined face (no mesh needed)
    flat = np.isnan(pts[:, 2])
    if flat.any():
        pts[flat] = coarse.face_points(pts[flat, 0], pts[flat, 1])
    calibration = None
    if getattr(args, "calibrate", False):
        from stiffness.solid_calibration import calibrate_solid
        if "stiffness" not in part.measurements.tables:
            raise InvalidParameterError(f"--calibrate: {part.label}: measurements.stiffness is not given")
        calibration = calibrate_solid(coarse, *part.probe_point_arrays())
    smap = solid_map_for(part, args, refine_points=pts)
    if calibration is not None:
        smap.part = smap.part.with_modulus_scale(calibration.modulus_scale)
    k, info = stiffness_at(smap.part, pts, direction=direction, patch_mm=args.patch_mm, read=args.read)
    if calibration is not None and calibration.clamp_compliance_mm3_per_N > 0:
        if direction is not None:
            raise InvalidParameterError("--calibrate with an identified clamp compliance reads along the normal; "
                                        "leave out --direction")
        from stiffness.solid_calibration import SpringClampedSolid
        # s is already in smap.part's modulus: the springs alone on top
        k = 1.0 / SpringClampedSolid(smap, calibration.clamp_compliance_mm3_per_N).compliance_at(pts)
    desc = info["model"]
    warnings = list(part.warnings)
    check = None
    if args.check_mesh:
        fine = smap.part.with_mesh(smap.part.mesh.refined(0.5))
        k2, info2 = stiffness_at(fine, pts, direction=direction, patch_mm=args.patch_mm, read=args.read)
        check = {"dofs_refined": info2["model"]["dofs"], "change_pct": (100 * (k2 / k - 1)).tolist()}
        worst = float(np.max(np.abs(k2 / k - 1)))
        if worst > 0.02:
            warnings.append(f"--check-mesh: the refined mesh changes the stiffness by up to {100 * worst:.2g} % "
                            f"(more than 2 %); give a smaller --mesh-size")
    results = [{"x_mm": float(p[0]), "y_mm": float(p[1]), "z_mm": float(p[2]), "stiffness_N_per_mm": float(v),
                "read_face": args.read, "model": "solid"} for p, v in zip(pts, k)]
    if check is not None:
        for r, c in zip(results, check["change_pct"]):
            r["refined_change_pct"] = c
    if args.csv:
        from thinwall_base.outputs import atomic_write_text, check_writable
        check_writable(args.csv, force=args.force)
        lines = ["x_mm,y_mm,z_mm,stiffness_N_per_mm"] + [f"{p[0]:.6g},{p[1]:.6g},{p[2]:.6g},{v:.8g}"
                                                         for p, v in zip(pts, k)]
        atomic_write_text(args.csv, "\n".join(lines) + "\n", force=args.force)
    mesh = {key: desc.get(key) for key in ("nodes", "elements", "dofs", "solver", "thinnest_mm", "max_size_mm",
                                          "elements_through")}
    figures = [p for p in (args.png, getattr(args, "mesh_out", None), getattr(args, "glb", None),
                           getattr(args, "ply", None)) if p]
    if figures:
        from thinwall.cli._solid_figure import write_solid_figures
        warnings += write_solid_figures(args, part, coarse, pts, k, path, dofs=mesh["dofs"])
    if not args.json:
        for w in warnings:
            print(f"warning: {w}", file=sys.stderr)
    lines = [f"model: solid (3-D quadratic tetrahedra, {mesh['dofs']} DOFs, solver {mesh['solver'] or 'cached'}; "
             f"the model of record for 3-D parts, valid up to the clamps)",
             f"load: 1 N on a {args.patch_mm:g} x {args.patch_mm:g} mm patch, "
             f"{'along ' + args.direction if args.direction else 'into the surface'}; read: {args.read}",
             f"clamps: {'; '.join(c.describe() for c in smap.part.clamps)}"]
    if len(k) <= 50:
        head = f"{'x_mm':>10} {'y_mm':>10} {'z_mm':>8} {'stiffness_N_per_mm':>20}"
        lines.append(head + ("  refined_change_pct" if check else ""))
        for i, (p, v) in enumerate(zip(pts, k)):
            lines.append(f"{p[0]:10.3f} {p[1]:10.3f} {p[2]:8.3f} {v:20.6g}"
                         + (f"  {check['change_pct'][i]:18.2f}" if check else ""))
    finite = np.isfinite(k)
    lines.append((f"min {k[finite].min():.6g}  max {k[finite].max():.6g} N/mm" if finite.any() else "no finite point")
                 + (f"  ({(~finite).sum()} on a clamp: rigid, inf)" if (~finite).any() else ""))
    extra = {}
    if calibration is not None:
        extra["calibration"] = {**calibration.as_dict(), "E_MPa": smap.part.material.E_MPa}   # scaled already
        lines.append(calibration.text())
        warnings += [f"calibration: {w}" for w in calibration.warnings]
    lines += [f"wrote {p}" for p in ([args.csv] if args.csv else []) + figures]
    emit(args, results, "\n".join(lines), warnings=warnings, inputs=inputs, mesh=mesh, **extra)
    return 0
