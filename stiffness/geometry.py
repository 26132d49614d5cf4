"""Geometry: the T-profile mesh, stepped/pocketed walls, thickness fields by ray casting, map meshes.

Mesh frame = workpiece frame [mm]: Xw along the length (0 .. -250), Yw down
the height (0 = free top edge, -101.6 = top of the flange), Zw through the
thickness. The generated wall occupies 0 <= Zw <= thickness; the T-profile's
flange (below Yw = -height) is centred on the wall's mid-plane.

T-profile flange. The thesis gives only the wall (250 x 101.6 x 9.5 mm, a
T-profile of Al 6082-T6, Fig 3.4). 101.6 mm and 9.5 mm are 4 in and 3/8 in,
the sizes of a standard 4 x 4 x 3/8 in tee, so we use a flange 101.6 mm wide
(along Zw) and 9.5 mm thick, *below* the 101.6 mm wall (the models take the
whole 101.6 mm as the free wall, as the thesis does; in a real 4 x 4 tee the
101.6 mm would be the overall depth — see ``stiffness.calibrated``).

Thickness by ray casting. For each point of a grid over the wall face we cast
a ray along +Zw and sum sign(n_z)·z over every crossing of the mesh surface
(n the outward face normal): entering the solid through a face with n_z < 0
and leaving through n_z > 0, the sum is the length of material on the ray,
so walls with pockets and steps are measured correctly. A ray that enters
and leaves more than once (two ribs, a hollow) is refused with the place
where it happens: the plate model is one plate, and summing the material of
two ribs would make a wall about four times too stiff. The wall must be flat
(its front or back face within a tolerance of a plane normal to Zw). The
mesh must be watertight, consistently wound and outward oriented (positive
volume); anything else is rejected with a message saying which. Grid points
are offset by a few 1e-7 of the cell size so that rays do not run exactly
along mesh edges.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from stiffness.maps import StiffnessMap, Wall
from stiffness.thickness import ThicknessField
from thinwall_base.errors import InputFileError, InvalidParameterError

__all__ = ["tprofile_mesh", "stepped_wall_mesh", "load_mesh", "validate_solid_mesh",
           "thickness_field_from_mesh", "map_surface_mesh", "map_mesh_bytes", "mesh_bytes",
           "FLANGE_WIDTH_MM", "FLANGE_THICKNESS_MM", "MESH_FORMATS"]

#: Flange of the T-profile (standard 4 x 4 x 3/8 in tee; see the module docstring). [mm]
FLANGE_WIDTH_MM = 101.6
FLANGE_THICKNESS_MM = 9.5
#: File formats for meshes and map meshes.
MESH_FORMATS = ("stl", "ply", "glb", "obj", "off")
#: Default spacing of the ray-casting grid. [mm]
THICKNESS_GRID_MM = 2.0
#: Most cells of a ray-casting grid (0.11 mm spacing over the default wall). [-]
MAX_THICKNESS_CELLS = 2_000_000
#: Ray-triangle candidates tested per vectorised block (bounds the memory, ~1 kB each). [-]
_RAY_BLOCK = 250_000


def _trimesh():
    import trimesh  # heavy import, only when geometry is used
    return trimesh


def _orient(vertices: np.ndarray, faces: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Flip the triangles whose winding disagrees with the intended outward normals."""
    v = vertices[faces]
    n = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    flip = np.einsum("ij,ij->i", n, normals) < 0
    faces = faces.copy()
    faces[flip] = faces[flip][:, ::-1]
    return faces


def tprofile_mesh(wall: Wall = Wall(), *, flange_width_mm: float = FLANGE_WIDTH_MM,
                  flange_thickness_mm: float = FLANGE_THICKNESS_MM):
    """Watertight mesh of the T-profile: the wall plus its flange below it.

    Parameters
    ----------
    wall : Wall
        Wall dimensions. [mm]
    flange_width_mm, flange_thickness_mm : float
        Flange width (along Zw, centred on the wall) and thickness (along Yw). [mm]

    Returns
    -------
    trimesh.Trimesh
    """
    for name, value in (("flange_width_mm", flange_width_mm), ("flange_thickness_mm", flange_thickness_mm)):
        if not (math.isfinite(value) and value > 0):
            raise InvalidParameterError(f"T-profile {name} must be > 0 mm, got {value!r}")
    if flange_width_mm <= wall.thickness_mm:
        raise InvalidParameterError(f"T-profile flange_width_mm must exceed the wall thickness "
                                    f"{wall.thickness_mm:g} mm, got {flange_width_mm!r}")
    L, H, t = wall.length_mm, wall.height_mm, wall.thickness_mm
    z0, z1 = t / 2 - flange_width_mm / 2, t / 2 + flange_width_mm / 2
    yb = -H - flange_thickness_mm
    # cross-section polygon in (z, y)
    poly = np.array([(0, 0), (0, -H), (z0, -H), (z0, yb), (z1, yb), (z1, -H), (t, -H), (t, 0)], dtype=float)
    caps = np.array([(0, 1, 6), (0, 6, 7), (2, 3, 1), (1, 3, 4), (1, 4, 6), (6, 4, 5)])
    m = len(poly)
    verts = np.concatenate([np.column_stack([np.full(m, x), poly[:, 1], poly[:, 0]]) for x in (-L, 0.0)])
    faces = [caps, caps + m]
    normals = [np.tile([-1.0, 0, 0], (len(caps), 1)), np.tile([1.0, 0, 0], (len(caps), 1))]
    z, y = poly[:, 0], poly[:, 1]
    ccw = 0.5 * np.sum(z * np.roll(y, -1) - np.roll(z, -1) * y) > 0
    for a in range(m):
        b = (a + 1) % m
        faces.append(np.array([(a, b, b + m), (a, b + m, a + m)]))
        dz, dy = poly[b] - poly[a]
        n_zy = np.array([dy, -dz]) if ccw else np.array([-dy, dz])   # outward normal of the edge
        normals.append(np.tile([0.0, n_zy[1], n_zy[0]], (2, 1)))
    faces = np.concatenate(faces)
    normals = np.concatenate(normals)
    faces = _orient(verts, faces, normals)
    mesh = _trimesh().Trimesh(vertices=verts, faces=faces, process=False)
    return _outward(mesh)


def _outward(mesh):
    if mesh.volume < 0:
        mesh.invert()
    return mesh


def stepped_wall_mesh(x_edges_mm, y_edges_mm, thickness_mm):
    """Watertight mesh of a wall whose thickness is constant on each cell of a grid.

    The back face is the plane Zw = 0, the front face of cell (j, i) is at
    Zw = thickness_mm[j, i]: a wall with rectangular pockets or steps.

    Parameters
    ----------
    x_edges_mm : array_like, shape (nx+1,)
        Increasing cell edges along the length. [mm]
    y_edges_mm : array_like, shape (ny+1,)
        Increasing cell edges along the height. [mm]
    thickness_mm : array_like, shape (ny, nx)
        Cell thickness, > 0. [mm]

    Returns
    -------
    trimesh.Trimesh
    """
    xe, ye = np.asarray(x_edges_mm, dtype=float), np.asarray(y_edges_mm, dtype=float)
    t = np.asarray(thickness_mm, dtype=float)
    nx, ny = xe.size - 1, ye.size - 1
    if nx < 1 or ny < 1 or t.shape != (ny, nx) or np.any(np.diff(xe) <= 0) or np.any(np.diff(ye) <= 0):
        raise InvalidParameterError("stepped wall: edges must increase and thickness must have shape (ny, nx)")
    if not (np.all(np.isfinite(t)) and np.all(t > 0)):
        raise InvalidParameterError("stepped wall: every cell thickness must be > 0 mm")
    padded = np.zeros((ny + 2, nx + 2))                      # thickness 0 = outside
    padded[1:-1, 1:-1] = t
    # z levels at each node (i, j): 0 and the thickness of the (up to 4) cells around it
    around = np.stack([padded[:-1, :-1], padded[:-1, 1:], padded[1:, :-1], padded[1:, 1:]])  # (4, ny+1, nx+1)
    index = {}
    verts = []

    def vid(i, j, z):
        key = (i, j, float(z))
        if key not in index:
            index[key] = len(verts)
            verts.append((xe[i], ye[j], z))
        return index[key]

    def levels(i, j, lo, hi):
        zs = np.unique(np.concatenate(([0.0], around[:, j, i])))
        return [z for z in zs if lo <= z <= hi]

    faces, normals = [], []

    def quad(a, b, c, d, n):
        faces.extend([(a, b, c), (a, c, d)])
        normals.extend([n, n])

    for j in range(ny):
        for i in range(nx):
            z = t[j, i]
            quad(vid(i, j, z), vid(i + 1, j, z), vid(i + 1, j + 1, z), vid(i, j + 1, z), (0, 0, 1))
            quad(vid(i, j, 0), vid(i, j + 1, 0), vid(i + 1, j + 1, 0), vid(i + 1, j, 0), (0, 0, -1))

    def strip(p, q, lo, hi, n):
        """Vertical face between nodes p and q from lo to hi, split at every level (no T-junctions)."""
        left = [vid(*p, z) for z in levels(*p, lo, hi)]
        right = [vid(*q, z) for z in levels(*q, lo, hi)]
        zl, zr = levels(*p, lo, hi), levels(*q, lo, hi)
        a = b = 0
        while a < len(left) - 1 or b < len(right) - 1:
            if b == len(right) - 1 or (a < len(left) - 1 and zl[a + 1] <= zr[b + 1]):
                faces.append((left[a], right[b], left[a + 1]))
                a += 1
            else:
                faces.append((left[a], right[b], right[b + 1]))
                b += 1
            normals.append(n)

    # faces normal to x between columns of cells (node line x = xe[i])
    for j in range(ny):
        for i in range(nx + 1):
            tl, tr = padded[j + 1, i], padded[j + 1, i + 1]
            if tl != tr:
                strip((i, j), (i, j + 1), min(tl, tr), max(tl, tr), (1 if tl > tr else -1, 0, 0))
    for j in range(ny + 1):
        for i in range(nx):
            tb, tt = padded[j, i + 1], padded[j + 1, i + 1]
            if tb != tt:
                strip((i, j), (i + 1, j), min(tb, tt), max(tb, tt), (0, 1 if tb > tt else -1, 0))
    verts = np.asarray(verts, dtype=float)
    faces = _orient(verts, np.asarray(faces, dtype=int), np.asarray(normals, dtype=float))
    mesh = _trimesh().Trimesh(vertices=verts, faces=faces, process=False)
    if not mesh.is_watertight:
        raise InvalidParameterError("stepped wall: this thickness pattern gives a non-manifold mesh "
                                    "(four different thicknesses meeting at a node); refine the cells")
    return _outward(mesh)


def load_mesh(path):
    """Read a mesh file (STL, PLY, OBJ, OFF, GLB) as one triangle mesh; errors name the file."""
    path = Path(path)
    if not path.is_file():
        raise InputFileError(f"{path}: mesh file not found")
    trimesh = _trimesh()
    try:
        mesh = trimesh.load(str(path), force="mesh", process=True)
    except Exception as exc:  # trimesh raises many types for unreadable files
        raise InputFileError(f"{path}: cannot read as a mesh ({type(exc).__name__}: {exc})") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise InputFileError(f"{path}: contains no triangles")
    return mesh


def validate_solid_mesh(mesh, name: str = "mesh") -> None:
    """Raise unless ``mesh`` is a closed, consistently wound, outward oriented solid."""
    if len(mesh.faces) == 0 or not np.all(np.isfinite(mesh.vertices)):
        raise InputFileError(f"{name}: mesh is empty or has non-finite vertices")
    if np.any(mesh.area_faces <= 1e-12 * max(1.0, float(mesh.area))):
        raise InputFileError(f"{name}: mesh has degenerate (zero-area) triangles")
    if not mesh.is_watertight:
        raise InputFileError(f"{name}: mesh is not watertight (open edges or holes); cannot measure thickness")
    if not mesh.is_winding_consistent:
        raise InputFileError(f"{name}: mesh triangles are not consistently wound (mis-oriented faces)")
    if not mesh.volume > 0:
        raise InputFileError(f"{name}: mesh is mis-oriented (normals point inward, volume {mesh.volume:g} mm^3)")


def thickness_field_from_mesh(mesh, wall: Wall = Wall(), *, scale: float = 1.0, offset_mm=(0.0, 0.0, 0.0),
                              spacing_mm: float = THICKNESS_GRID_MM, flatness_tolerance_mm: float | None = None,
                              name: str = "mesh") -> ThicknessField:
    """Wall thickness on a grid over the wall face, by ray casting along Zw.

    The mesh is placed in the workpiece frame as ``vertices * scale + offset_mm``. Every ray
    must cross the solid exactly once (enter and leave once): a ray through two ribs or a
    hollow is refused, never summed. The wall must be flat: the front or the back face must
    lie within ``flatness_tolerance_mm`` of a plane normal to Zw.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        Watertight solid (any units; see ``scale``). [-]
    wall : Wall
        The wall whose face is sampled (x in [-length, 0], y in [-height, 0]). [-]
    scale : float
        Factor from the mesh's units to mm (1000 for a mesh in metres, 25.4 for inches). [mm/unit]
    offset_mm : (float, float, float)
        Translation applied after scaling. [mm]
    spacing_mm : float
        Grid spacing; samples sit at cell centres. [mm]
    flatness_tolerance_mm : float or None
        Largest deviation of the flatter face from a plane normal to Zw; None = 10 % of the
        median thickness. [mm]
    name : str
        Name for messages (the file). [-]

    Returns
    -------
    ThicknessField

    Raises
    ------
    InputFileError
        Mesh not a valid solid, or a ray crosses the part more than once (ribs, a hollow).
    InvalidParameterError
        The placed mesh does not cover the wall (the message gives its bounds and a
        scale/offset that would place it), the wall region has holes, or it is not flat.
    """
    validate_solid_mesh(mesh, name)
    if not (math.isfinite(spacing_mm) and spacing_mm > 0):
        raise InvalidParameterError(f"thickness grid spacing must be > 0 mm, got {spacing_mm!r}")
    if not (isinstance(scale, (int, float)) and math.isfinite(scale) and scale > 0):
        raise InvalidParameterError(f"{name}: mesh scale must be > 0, got {scale!r}")
    offset = np.asarray(offset_mm, dtype=float).reshape(-1)
    if offset.size != 3 or not np.all(np.isfinite(offset)):
        raise InvalidParameterError(f"{name}: offset_mm must be three finite numbers [mm], got {offset_mm!r}")
    vertices = np.asarray(mesh.vertices, dtype=float) * scale + offset
    _check_coverage(np.asarray(mesh.vertices, dtype=float), vertices, wall, scale, offset, name)
    nx = max(1, math.ceil(wall.length_mm / spacing_mm))
    ny = max(1, math.ceil(wall.height_mm / spacing_mm))
    if nx * ny > MAX_THICKNESS_CELLS:
        raise InvalidParameterError(f"thickness grid spacing {spacing_mm:g} mm gives {nx * ny} cells over the wall, "
                                    f"more than {MAX_THICKNESS_CELLS}; use a coarser spacing")
    dx, dy = wall.length_mm / nx, wall.height_mm / ny
    # sample at cell centres, nudged off any mesh edge that lies on grid lines
    xs = -wall.length_mm + (np.arange(nx) + 0.5) * dx + math.sqrt(2) * 1e-7 * dx
    ys = -wall.height_mm + (np.arange(ny) + 0.5) * dy + math.sqrt(3) * 1e-7 * dy
    thick = np.zeros((ny, nx))
    hits = np.zeros((ny, nx), dtype=int)
    z_back = np.full((ny, nx), np.inf)
    z_front = np.full((ny, nx), -np.inf)
    tri = vertices[np.asarray(mesh.faces)]                   # (nt, 3, 3)
    nz = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])[:, 2]
    nz = nz / np.maximum(np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1), 1e-300)
    keep = np.abs(nz) > 1e-12                                 # faces parallel to the rays are never crossed
    tri, nz = tri[keep], nz[keep]
    lo, hi = tri[:, :, :2].min(axis=1), tri[:, :, :2].max(axis=1)
    i0 = np.clip(np.ceil((lo[:, 0] - xs[0]) / dx), 0, nx).astype(int)
    i1 = np.clip(np.floor((hi[:, 0] - xs[0]) / dx), -1, nx - 1).astype(int)
    j0 = np.clip(np.ceil((lo[:, 1] - ys[0]) / dy), 0, ny).astype(int)
    j1 = np.clip(np.floor((hi[:, 1] - ys[0]) / dy), -1, ny - 1).astype(int)
    ni, nj = np.maximum(i1 - i0 + 1, 0), np.maximum(j1 - j0 + 1, 0)
    count = ni * nj
    end = np.cumsum(count)
    # every (triangle, grid cell under its bounding box) pair, in blocks of _RAY_BLOCK pairs
    for s0 in range(0, int(end[-1]) if end.size else 0, _RAY_BLOCK):
        pair = np.arange(s0, min(s0 + _RAY_BLOCK, int(end[-1])))
        f = np.searchsorted(end, pair, side="right")
        k = pair - (end[f] - count[f])
        ii = i0[f] + k % ni[f]
        jj = j0[f] + k // ni[f]
        a, b, c = tri[f, 0], tri[f, 1], tri[f, 2]
        px, py = xs[ii], ys[jj]
        # barycentric coordinates in the xy projection
        det = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1])
        l1 = ((px - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (py - a[:, 1])) / det
        l2 = ((b[:, 0] - a[:, 0]) * (py - a[:, 1]) - (px - a[:, 0]) * (b[:, 1] - a[:, 1])) / det
        inside = (l1 >= 0) & (l2 >= 0) & (l1 + l2 <= 1)
        z = a[:, 2] + l1 * (b[:, 2] - a[:, 2]) + l2 * (c[:, 2] - a[:, 2])
        cell = (jj[inside], ii[inside])
        np.add.at(thick, cell, np.sign(nz[f[inside]]) * z[inside])
        np.add.at(hits, cell, 1)
        np.minimum.at(z_back, cell, z[inside])
        np.maximum.at(z_front, cell, z[inside])
    if np.any(hits % 2):
        raise InputFileError(f"{name}: some rays cross the surface an odd number of times; the mesh is not a "
                             f"closed solid over the wall")
    empty = hits == 0
    if np.any(empty):
        j, i = np.argwhere(empty)[0]
        raise InvalidParameterError(
            f"{name}: no material at (x={xs[i]:.3g}, y={ys[j]:.3g}) mm of the wall (the wall has a hole there, "
            f"or the mesh does not cover {wall.extent})")
    multiple = hits > 2
    if np.any(multiple):
        j, i = np.argwhere(multiple)[0]
        raise InputFileError(
            f"{name}: the ray through (x={xs[i]:.4g}, y={ys[j]:.4g}) mm crosses the part {hits[j, i] // 2} times "
            f"(material {thick[j, i]:.4g} mm spread over {z_front[j, i] - z_back[j, i]:.4g} mm: ribs or a hollow) "
            f"at {int(multiple.sum())} of {multiple.size} grid points; a single plate cannot represent it and the "
            f"thicknesses are not summed - model one rib at a time")
    _check_flat(xs, ys, z_back, z_front, thick, flatness_tolerance_mm, name)
    return ThicknessField(x_mm=xs, y_mm=ys, thickness_mm=thick, source=name)


#: Unit factors to mm the placement hint snaps to (m, inch, cm, mm, and the inverse of m). [mm/unit]
_UNIT_SCALES = (1000.0, 25.4, 10.0, 1.0, 0.001)


def _check_coverage(raw: np.ndarray, placed: np.ndarray, wall: Wall, scale: float, offset: np.ndarray,
                    name: str) -> None:
    """Raise when the placed mesh's bounds do not cover the wall, with its bounds and a placement hint."""
    lo, hi = placed.min(axis=0), placed.max(axis=0)
    tol = 1e-6 * max(wall.length_mm, wall.height_mm)
    if lo[0] <= -wall.length_mm + tol and hi[0] >= -tol and lo[1] <= -wall.height_mm + tol and hi[1] >= -tol:
        return
    rlo, rhi = raw.min(axis=0), raw.max(axis=0)
    extent = rhi - rlo
    hints = []
    thin = int(np.argmin(extent))
    if thin != 2:
        hints.append(f"its thinnest extent is along {'XYZ'[thin]}, not Z: rotate it so the thickness is along Zw")
    ratio = wall.length_mm / extent[0] if extent[0] > 0 else 1.0
    near = [u for u in _UNIT_SCALES if abs(ratio / u - 1.0) < 0.05]
    s = near[0] if near else ratio
    off = np.array([-s * rhi[0], -s * rhi[1], -s * rlo[2]]) + 0.0   # + 0.0: no "-0" in the hint
    hints.append(f"to put its right end at Xw = 0, its top at Yw = 0 and its back face at Zw = 0: "
                 f"scale = {s:.6g}, offset_mm = [{off[0]:.6g}, {off[1]:.6g}, {off[2]:.6g}]"
                 + ("" if near else f" (mesh length {extent[0]:.6g} units vs wall length {wall.length_mm:g} mm)"))
    raise InvalidParameterError(
        f"{name}: the mesh does not cover the wall: placed with scale = {scale:g}, offset_mm = "
        f"[{offset[0]:g}, {offset[1]:g}, {offset[2]:g}] its bounds are x [{lo[0]:.6g}, {hi[0]:.6g}], "
        f"y [{lo[1]:.6g}, {hi[1]:.6g}], z [{lo[2]:.6g}, {hi[2]:.6g}] mm, the wall needs {wall.extent}; "
        + "; ".join(hints))


def _plane_deviation(xs: np.ndarray, ys: np.ndarray, z: np.ndarray):
    """Least-squares plane z = a + b x + c y over the grid: (max |residual| [mm], where, slopes (b, c))."""
    X, Y = np.meshgrid(xs, ys)
    A = np.column_stack([np.ones(X.size), X.reshape(-1), Y.reshape(-1)])
    coef, *_ = np.linalg.lstsq(A, z.reshape(-1), rcond=None)
    r = np.abs(z.reshape(-1) - A @ coef)
    k = int(np.argmax(r))
    return float(r[k]), (float(X.reshape(-1)[k]), float(Y.reshape(-1)[k])), coef[1:]


#: Largest tilt of the flat face against the wall plane (Xw, Yw) before the mesh is refused. [rad]
_MAX_TILT_RAD = math.radians(1.0)


def _check_flat(xs, ys, z_back, z_front, thick, tolerance_mm, name) -> None:
    """Refuse a curved or tilted wall: neither face within the tolerance of a plane normal to Zw."""
    tol = 0.1 * float(np.median(thick)) if tolerance_mm is None else float(tolerance_mm)
    if not (math.isfinite(tol) and tol >= 0):
        raise InvalidParameterError(f"{name}: flatness tolerance must be >= 0 mm, got {tolerance_mm!r}")
    faces = {"back": _plane_deviation(xs, ys, z_back), "front": _plane_deviation(xs, ys, z_front)}
    face, (dev, (x, y), slope) = min(faces.items(), key=lambda kv: kv[1][0])
    if dev > tol:
        other = faces["front" if face == "back" else "back"]
        raise InvalidParameterError(
            f"{name}: the wall is not flat: its flatter ({face}) face deviates from a plane by {dev:.3g} mm at "
            f"(x={x:.4g}, y={y:.4g}) mm (the other by {other[0]:.3g} mm), more than the tolerance {tol:.3g} mm; "
            f"the flat-plate model cannot represent a curved wall")
    tilt = math.atan(float(np.hypot(*slope)))
    if tilt > _MAX_TILT_RAD:
        raise InvalidParameterError(
            f"{name}: the wall's {face} face is tilted by {math.degrees(tilt):.3g} deg against the Xw-Yw plane; "
            f"place the mesh with the wall normal along Zw (thickness is measured along Zw)")


# Viridis at 9 stops (matplotlib's colormap data), so colouring a mesh needs no matplotlib.
_VIRIDIS = np.array([[68, 1, 84], [71, 44, 122], [59, 81, 139], [44, 113, 142], [33, 144, 141],
                     [39, 173, 129], [92, 200, 99], [170, 220, 50], [253, 231, 37]], dtype=float)


def _colours(values: np.ndarray) -> np.ndarray:
    """RGBA colours of log10(values) on viridis (min -> purple, max -> yellow)."""
    v = np.log10(values)
    finite = np.isfinite(v)
    lo, hi = (v[finite].min(), v[finite].max()) if finite.any() else (0.0, 1.0)
    v = np.where(finite, v, hi)
    s = np.zeros_like(v) if hi == lo else (v - lo) / (hi - lo)
    pos = s * (len(_VIRIDIS) - 1)
    k = np.clip(pos.astype(int), 0, len(_VIRIDIS) - 2)
    w = (pos - k)[:, None]
    rgb = (1 - w) * _VIRIDIS[k] + w * _VIRIDIS[k + 1]
    return np.column_stack([np.round(rgb), np.full(len(v), 255)]).astype(np.uint8)


def map_surface_mesh(stiffness_map: StiffnessMap, nx: int = 101, ny: int = 41):
    """Triangulated wall face coloured by log stiffness (vertex colours); Zw = 0 plane.

    Parameters
    ----------
    stiffness_map : StiffnessMap
        The map. [-]
    nx, ny : int
        Grid points along the length and height. [-]

    Returns
    -------
    trimesh.Trimesh, ndarray
        The coloured mesh and the stiffness at its vertices. [-], [N/mm]
    """
    if nx < 2 or ny < 2:
        raise InvalidParameterError(f"map mesh needs at least 2 x 2 grid points, got {nx} x {ny}")
    wall = stiffness_map.wall
    x = np.linspace(-wall.length_mm, 0.0, nx)
    y = np.linspace(-wall.height_mm, 0.0, ny)
    X, Y = np.meshgrid(x, y)
    k = stiffness_map.stiffness_N_per_mm(X, Y).reshape(-1)
    verts = np.column_stack([X.reshape(-1), Y.reshape(-1), np.zeros(X.size)])
    idx = np.arange(nx * ny).reshape(ny, nx)
    a, b, c, d = idx[:-1, :-1], idx[:-1, 1:], idx[1:, 1:], idx[1:, :-1]
    faces = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    mesh = _trimesh().Trimesh(vertices=verts, faces=faces, vertex_colors=_colours(k), process=False)
    return mesh, k


def mesh_bytes(mesh, file_type: str) -> bytes:
    """Serialise a mesh in ``file_type`` (one of :data:`MESH_FORMATS`)."""
    if file_type not in MESH_FORMATS:
        raise InvalidParameterError(f"mesh format must be one of {', '.join(MESH_FORMATS)}, got {file_type!r}")
    data = mesh.export(file_type=file_type)
    return data if isinstance(data, bytes) else data.encode("utf-8")


def map_mesh_bytes(stiffness_map: StiffnessMap, path, nx: int = 101, ny: int = 41) -> bytes:
    """Coloured map mesh serialised for ``path``'s suffix (.ply or .glb)."""
    suffix = Path(path).suffix.lower().lstrip(".")
    if suffix not in ("ply", "glb"):
        raise InvalidParameterError(f"{path}: a map mesh must be .ply or .glb, got {Path(path).suffix!r}")
    mesh, _ = map_surface_mesh(stiffness_map, nx, ny)
    return mesh_bytes(mesh, suffix)

