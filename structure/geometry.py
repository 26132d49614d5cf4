"""Geometry in: a parametric union of boxes minus cut boxes, a STEP/IGES file, or an STL/PLY/OBJ mesh.

Every geometry ends as one solid in the current gmsh model (OpenCASCADE for
boxes and CAD, a discrete volume built from the classified triangles for a
mesh file), placed in the workpiece frame by :class:`Placement`
(``x_work = R @ (scale * x_cad) + offset``). Mesh files are checked with
trimesh before gmsh sees them: one closed body of a plausible size (mm),
without holes; gmsh's 3-D mesher then finds a self-intersection and we name
its location.

Units: mm everywhere in the workpiece frame; ``scale`` turns file units into mm.
"""

from __future__ import annotations

import hashlib
import math
import os
import re
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from thinwall_base.errors import InputFileError, InvalidParameterError

__all__ = ["Box", "Placement", "Geometry", "CAD_SUFFIXES", "MESH_SUFFIXES", "check_surface_mesh",
           "load_surface_mesh", "MIN_PART_SIZE_MM", "MAX_PART_SIZE_MM"]

CAD_SUFFIXES = (".step", ".stp", ".iges", ".igs")
MESH_SUFFIXES = (".stl", ".ply", ".obj")
#: A part whose largest extent is below this after scaling was drawn in metres or inches. [mm]
MIN_PART_SIZE_MM = 20.0
#: A part larger than this after scaling was drawn in micrometres (or scaled twice). [mm]
MAX_PART_SIZE_MM = 5000.0


def _vec3(value, name: str) -> tuple[float, float, float]:
    try:
        v = tuple(float(c) for c in value)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"{name} must be three numbers [mm], got {value!r}") from None
    if len(v) != 3 or not all(math.isfinite(c) for c in v):
        raise InvalidParameterError(f"{name} must be three finite numbers [mm], got {value!r}")
    return v


@dataclass(frozen=True, slots=True)
class Box:
    """An axis-aligned box between two corners, workpiece frame. [mm]"""

    lo_mm: tuple[float, float, float]
    hi_mm: tuple[float, float, float]

    def __post_init__(self):
        lo, hi = _vec3(self.lo_mm, "box corner"), _vec3(self.hi_mm, "box corner")
        lo, hi = tuple(min(a, b) for a, b in zip(lo, hi)), tuple(max(a, b) for a, b in zip(lo, hi))
        if min(b - a for a, b in zip(lo, hi)) <= 0:
            raise InvalidParameterError(f"box {list(lo)} .. {list(hi)} mm has zero size along an axis")
        object.__setattr__(self, "lo_mm", lo)
        object.__setattr__(self, "hi_mm", hi)

    @classmethod
    def from_corners(cls, corners) -> "Box":
        """From ``[[x0, y0, z0], [x1, y1, z1]]`` (a part file's ``box_mm``). [mm]"""
        try:
            a, b = corners
        except (TypeError, ValueError):
            raise InvalidParameterError(f"a box is two corners [[x0, y0, z0], [x1, y1, z1]] mm, got {corners!r}") \
                from None
        return cls(_vec3(a, "box corner"), _vec3(b, "box corner"))

    @property
    def size_mm(self) -> np.ndarray:
        return np.subtract(self.hi_mm, self.lo_mm)


@dataclass(frozen=True, slots=True)
class Placement:
    """CAD frame -> workpiece frame: ``x_work = R(rotation) @ (scale * x_cad) + offset_mm``.

    Parameters
    ----------
    scale : float
        File units -> mm (1000 for a file in metres, 25.4 for inches). [-]
    offset_mm : 3 floats
        Translation after scaling and rotating. [mm]
    rotation_deg : 3 floats
        Rotations about the workpiece x, then y, then z axis (extrinsic). [degrees]
    """

    scale: float = 1.0
    offset_mm: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rotation_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self):
        if not (isinstance(self.scale, (int, float)) and math.isfinite(self.scale) and self.scale > 0):
            raise InvalidParameterError(f"geometry.scale must be > 0, got {self.scale!r}")
        object.__setattr__(self, "scale", float(self.scale))
        object.__setattr__(self, "offset_mm", _vec3(self.offset_mm, "geometry.offset_mm"))
        object.__setattr__(self, "rotation_deg", _vec3(self.rotation_deg, "geometry.rotation"))

    @property
    def matrix(self) -> np.ndarray:
        """The rotation matrix R. [-]"""
        R = np.eye(3)
        for axis, deg in enumerate(self.rotation_deg):
            a = math.radians(deg)
            c, s = math.cos(a), math.sin(a)
            i, j = [k for k in range(3) if k != axis]
            Q = np.eye(3)
            Q[i, i], Q[i, j], Q[j, i], Q[j, j] = c, -s, s, c
            R = Q @ R
        return R

    def apply(self, points: np.ndarray) -> np.ndarray:
        """Place points (n, 3) of the CAD frame in the workpiece frame. [mm]"""
        return (self.scale * np.asarray(points, dtype=float)) @ self.matrix.T + np.asarray(self.offset_mm)

    @property
    def is_identity(self) -> bool:
        return self.scale == 1.0 and not any(self.offset_mm) and not any(self.rotation_deg)


@dataclass(frozen=True, slots=True, kw_only=True)
class Geometry:
    """One solid part: boxes minus cuts (parametric), or a CAD or mesh file, placed.

    Parameters
    ----------
    boxes : tuple of Box
        Boxes whose union is the part (parametric). [mm]
    cuts : tuple of Box
        Boxes removed from the union (pockets, slots). [mm]
    file : str or None
        A STEP/IGES or STL/PLY/OBJ file instead of boxes. [-]
    placement : Placement
        CAD frame -> workpiece frame (also applied to boxes). [-]
    """

    boxes: tuple = ()
    cuts: tuple = ()
    file: str | None = None
    placement: Placement = field(default_factory=Placement)

    def __post_init__(self):
        object.__setattr__(self, "boxes", tuple(self.boxes))
        object.__setattr__(self, "cuts", tuple(self.cuts))
        if not all(isinstance(b, Box) for b in self.boxes + self.cuts):
            raise InvalidParameterError("Geometry.boxes and Geometry.cuts must be Box objects")
        if (self.file is None) == (not self.boxes):
            raise InvalidParameterError("a geometry is either a file or [[geometry.box]] entries (exactly one)")
        if self.file is not None:
            if self.cuts:
                raise InvalidParameterError("[[geometry.cut]] applies to boxes only; cut the pockets in the CAD file")
            suffix = Path(self.file).suffix.lower()
            if suffix not in CAD_SUFFIXES + MESH_SUFFIXES:
                raise InputFileError(f"{self.file}: unknown geometry format {suffix!r}; give one of "
                                     f"{', '.join(CAD_SUFFIXES + MESH_SUFFIXES)}")
            if not Path(self.file).is_file():
                raise InputFileError(f"{self.file}: geometry file not found")

    @classmethod
    def box_wall(cls, length_mm: float, height_mm: float, thickness_mm: float, *, cuts=()) -> "Geometry":
        """The thesis-frame flat wall: x in [-length, 0], y in [-height, 0], z in [0, thickness]. [mm]"""
        return cls(boxes=(Box((-length_mm, -height_mm, 0.0), (0.0, 0.0, thickness_mm)),), cuts=tuple(cuts))

    @property
    def kind(self) -> str:
        """"boxes", "cad" or "mesh". [-]"""
        if self.file is None:
            return "boxes"
        return "cad" if Path(self.file).suffix.lower() in CAD_SUFFIXES else "mesh"

    def cache_key(self) -> str:
        """A digest of everything that defines the solid (file contents, not its name). [-]"""
        h = hashlib.sha256()
        h.update(repr((self.boxes, self.cuts, self.placement)).encode())
        if self.file is not None:
            h.update(Path(self.file).suffix.lower().encode())
            h.update(Path(self.file).read_bytes())
        return h.hexdigest()[:20]

    def thin_sections_mm(self) -> float | None:
        """Thinnest dimension of the parametric part (boxes and the walls the cuts leave). [mm]

        None for a file: :mod:`structure.mesh` then measures the thickness on the surface.
        """
        if self.file is not None:
            return None
        sizes = [float(np.min(b.size_mm)) for b in self.boxes]
        for c in self.cuts:
            for b in self.boxes:
                for ax in range(3):
                    # material left between the cut and the box faces along each axis
                    for left in (c.lo_mm[ax] - b.lo_mm[ax], b.hi_mm[ax] - c.hi_mm[ax]):
                        overlap = all(c.lo_mm[o] < b.hi_mm[o] and c.hi_mm[o] > b.lo_mm[o] for o in range(3) if o != ax)
                        if overlap and left > 1e-9:
                            sizes.append(float(left))
        return self.placement.scale * min(sizes)

    # --- gmsh ---------------------------------------------------------------------------------------
    def add_to_gmsh(self) -> None:
        """Build the placed solid in the current (empty) gmsh model and synchronise it."""
        import gmsh

        if self.kind == "mesh":
            self._add_mesh_volume()
            return
        occ = gmsh.model.occ
        if self.kind == "cad":
            try:
                occ.importShapes(str(self.file))
            except Exception as exc:  # gmsh raises a bare Exception with its last error
                raise InputFileError(f"{self.file}: gmsh could not read the CAD file: {exc}") from None
            occ.synchronize()
            vols = gmsh.model.getEntities(3)
            if not vols:
                raise InputFileError(f"{self.file}: no solid in the file (surfaces only?); export a closed solid "
                                     f"(STEP AP203/214 solid body)")
            if len(vols) > 1:
                raise InputFileError(f"{self.file}: {len(vols)} bodies; a part is one solid: unite them "
                                     f"(boolean union) or export one body")
        else:
            tools = [(3, occ.addBox(*b.lo_mm, *b.size_mm)) for b in self.boxes]
            vol = tools[:1]
            if len(tools) > 1:
                vol, _ = occ.fuse(tools[:1], tools[1:])
            if self.cuts:
                cut_tools = [(3, occ.addBox(*c.lo_mm, *c.size_mm)) for c in self.cuts]
                vol, _ = occ.cut(vol, cut_tools)
            occ.synchronize()
            vols = gmsh.model.getEntities(3)
            if len(vols) != 1:
                raise InvalidParameterError(f"the boxes minus the cuts make {len(vols)} separate bodies; a part is "
                                            f"one solid: let the boxes overlap or touch, and keep material "
                                            f"between the cuts")
        if not self.placement.is_identity:
            p = self.placement
            dims = gmsh.model.getEntities(3)
            if p.scale != 1.0:
                occ.dilate(dims, 0, 0, 0, p.scale, p.scale, p.scale)
            for axis, deg in enumerate(p.rotation_deg):
                if deg:
                    occ.rotate(dims, 0, 0, 0, *np.eye(3)[axis], math.radians(deg))
            occ.translate(dims, *p.offset_mm)
        occ.synchronize()

    def _add_mesh_volume(self) -> None:
        """A mesh file -> checked, placed STL -> gmsh discrete surfaces (classified) -> volume."""
        import gmsh

        surface = load_surface_mesh(self.file, self.placement)
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "part.stl")
            surface.export(path)
            gmsh.merge(path)
        # split the triangles into smooth patches at sharp edges, so that gmsh can remesh them
        gmsh.model.mesh.classifySurfaces(math.radians(40.0), True, True, math.pi)
        gmsh.model.mesh.createGeometry()
        surfaces = [s[1] for s in gmsh.model.getEntities(2)]
        loop = gmsh.model.geo.addSurfaceLoop(surfaces)
        gmsh.model.geo.addVolume([loop])
        gmsh.model.geo.synchronize()

    def write(self, path: str) -> None:
        """Write the placed solid as STEP (.step/.stp) or STL (.stl, a surface mesh). [-]"""
        from structure._gmsh import gmsh_session

        suffix = Path(path).suffix.lower()
        if suffix not in (".step", ".stp", ".stl"):
            raise InvalidParameterError(f"{path}: the builder writes .step, .stp or .stl")
        if suffix != ".stl" and self.kind == "mesh":
            raise InvalidParameterError(f"{path}: a mesh file cannot be written as STEP (no CAD surfaces)")
        import gmsh

        with gmsh_session():
            self.add_to_gmsh()
            if suffix == ".stl":
                size = self.thin_sections_mm() or 5.0
                gmsh.option.setNumber("Mesh.MeshSizeMax", max(size, 1.0) * 4)
                gmsh.model.mesh.generate(2)
            gmsh.write(str(path))


def load_surface_mesh(path, placement: Placement | None = None):
    """Read an STL/PLY/OBJ surface with trimesh, place it and check it (:func:`check_surface_mesh`)."""
    import trimesh

    try:
        mesh = trimesh.load(str(path), force="mesh", process=True)
    except Exception as exc:  # trimesh raises many kinds on a bad file
        raise InputFileError(f"{path}: could not read the mesh: {exc}") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise InputFileError(f"{path}: no triangles in the file")
    if placement is not None and not placement.is_identity:
        mesh = trimesh.Trimesh(vertices=placement.apply(mesh.vertices), faces=mesh.faces, process=True)
    mesh.merge_vertices()
    check_surface_mesh(mesh, str(path))
    return mesh


def check_surface_mesh(mesh, name: str) -> None:
    """Refuse a surface that is not one closed body of a size in mm, naming the place and the fix."""
    import trimesh

    edges = mesh.edges_sorted
    groups = trimesh.grouping.group_rows(edges, require_count=1)
    if len(groups):
        open_edges = edges[groups]
        centre = mesh.vertices[np.unique(open_edges)].mean(axis=0)
        raise InputFileError(f"{name}: the mesh has a hole ({len(open_edges)} open edges) near "
                             f"({centre[0]:.4g}, {centre[1]:.4g}, {centre[2]:.4g}) mm; close it in the CAD "
                             f"program or export the part as a closed solid")
    bodies = mesh.split(only_watertight=False)
    if len(bodies) > 1:
        where = "; ".join(f"({b.bounds[0][0]:.4g}..{b.bounds[1][0]:.4g}, {b.bounds[0][1]:.4g}..{b.bounds[1][1]:.4g}, "
                          f"{b.bounds[0][2]:.4g}..{b.bounds[1][2]:.4g}) mm" for b in bodies[:3])
        raise InputFileError(f"{name}: {len(bodies)} separate bodies ({where}); a part is one solid: unite them "
                             f"(boolean union) or export one body")
    if not mesh.is_winding_consistent:
        raise InputFileError(f"{name}: the triangles' orientation is inconsistent (a flipped or "
                             f"self-intersecting surface); repair the mesh (e.g. re-export the solid)")
    crossing = _edge_piercing_a_face(mesh)
    if crossing is not None:
        raise InputFileError(f"{name}: the surface intersects itself near ({crossing[0]:.4g}, {crossing[1]:.4g}, "
                             f"{crossing[2]:.4g}) mm; repair the mesh (remove the overlapping faces, or re-export "
                             f"the solid from the CAD program)")
    size = float(np.max(mesh.extents))
    if size < MIN_PART_SIZE_MM:
        guess = "metres (scale = 1000)" if size < 1.0 else "inches (scale = 25.4)"
        raise InputFileError(f"{name}: the part is {size:.4g} units across after scaling: that says {guess}; "
                             f"set geometry.scale so that the part is in mm")
    if size > MAX_PART_SIZE_MM:
        raise InputFileError(f"{name}: the part is {size:.4g} mm across after scaling: that says micrometres or "
                             f"a scale applied twice; set geometry.scale so that the part is in mm")
    if mesh.volume <= 0:
        raise InputFileError(f"{name}: the surface encloses no volume (inside-out normals); flip the normals")


def _edge_piercing_a_face(mesh) -> np.ndarray | None:
    """A point where an edge of the surface passes through a triangle it does not belong to, or None.

    Two crossing triangles always have an edge of one piercing the other (coplanar overlaps
    aside), so casting each edge as a ray against the surface finds self-intersections.
    """
    v = mesh.vertices
    e = mesh.edges_unique
    d = v[e[:, 1]] - v[e[:, 0]]
    length = np.linalg.norm(d, axis=1)
    locs, ray, tri = mesh.ray.intersects_location(v[e[:, 0]], d / length[:, None], multiple_hits=True)
    if len(ray) == 0:
        return None
    t = np.linalg.norm(locs - v[e[ray, 0]], axis=1)
    tol = 1e-7 * float(np.max(mesh.extents))
    faces = mesh.faces[tri]
    own = np.any(faces == e[ray, 0][:, None], axis=1) | np.any(faces == e[ray, 1][:, None], axis=1)
    bad = (~own) & (t > tol) & (t < length[ray] - tol)
    return locs[np.flatnonzero(bad)[0]] if np.any(bad) else None


_INTERSECTION = re.compile(r"intersect\w*.*?\(\s*([-\d.eE+]+)\s*,\s*([-\d.eE+]+)\s*,\s*([-\d.eE+]+)\s*\)")


def self_intersection_error(name: str, message: str) -> InputFileError | None:
    """The error for gmsh's 3-D mesher finding crossing facets, with the location when gmsh gives it."""
    if "intersect" not in message.lower() and "overlapping" not in message.lower():
        return None
    m = _INTERSECTION.search(message)
    where = f" near ({float(m[1]):.4g}, {float(m[2]):.4g}, {float(m[3]):.4g}) mm" if m else ""
    return InputFileError(f"{name}: the surface intersects itself{where}; repair the mesh (remove the "
                          f"overlapping faces, or re-export the solid from the CAD program)")
