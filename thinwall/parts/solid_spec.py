"""The part file's solid sections: [geometry], [[clamp]], [machined] -> a ``structure.SolidPart``.

A part without [geometry] is its [wall] as one box (x in [-length, 0], y in
[-height, 0], z in [0, thickness]) minus its pockets from the back face
(z = 0); without [[clamp]] its clamped edges become clamp planes (bottom:
y = -height, left: x = -length, right: x = 0). So every part file also runs
``--model solid``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from thinwall.parts._keys import Problem, check_keys, number, positive, table
from thinwall.parts.schema import SCHEMA
from thinwall_base.errors import ThinwallError

__all__ = ["SolidSpec", "read_solid_spec", "build_solid"]


@dataclass(frozen=True, slots=True, kw_only=True)
class SolidSpec:
    """The sections as read: geometry (a ``structure.Geometry`` or None), clamps, machined normal."""

    geometry: object
    clamps: tuple
    machined_normal: tuple[float, float, float]


def _known(section: str) -> dict[str, str]:
    return {k: unit for k, (unit, _, _) in SCHEMA[section].items()}


def _vector(value, key: str, problem: Problem) -> tuple[float, float, float]:
    if not (isinstance(value, list) and len(value) == 3):
        raise problem(key, f"must be three numbers [x, y, z], got {value!r}")
    return tuple(number(v, key, problem, "") for v in value)


def _corners(value, key: str, problem: Problem):
    from structure import Box

    if not (isinstance(value, list) and len(value) == 2):
        raise problem(key, f"must be two corners [[x0, y0, z0], [x1, y1, z1]] mm, got {value!r}")
    try:
        return Box(_vector(value[0], key, problem), _vector(value[1], key, problem))
    except ThinwallError as exc:
        raise problem(key, str(exc)) from None


def read_solid_spec(doc: dict, base: Path, problem: Problem) -> SolidSpec | None:
    """Check and read the solid sections; None when the file has none of them."""
    if not any(k in doc for k in ("geometry", "clamp", "machined")):
        return None
    from structure import Clamp, Geometry, Placement

    geometry = None
    if "geometry" in doc:
        g = table(doc["geometry"], "geometry", problem)
        check_keys(g, _known("geometry"), "geometry", problem)
        try:
            placement = Placement(scale=positive(g.get("scale", 1.0), "geometry.scale", problem, ""),
                                  offset_mm=_vector(g.get("offset_mm", [0.0, 0.0, 0.0]), "geometry.offset_mm", problem),
                                  rotation_deg=_vector(g.get("rotation_deg", [0.0, 0.0, 0.0]), "geometry.rotation_deg",
                                                       problem))
        except ThinwallError as exc:
            raise problem("geometry", str(exc)) from None
        boxes, cuts = [], []
        for name, out in (("box", boxes), ("cut", cuts)):
            entries = g.get(name, [])
            if not isinstance(entries, list):
                raise problem(f"geometry.{name}", "must be [[geometry.%s]] tables" % name)
            for i, entry in enumerate(entries):
                where = f"geometry.{name}[{i}]"
                entry = table(entry, where, problem)
                check_keys(entry, {"corners_mm": "mm"}, where, problem)
                if "corners_mm" not in entry:
                    raise problem(f"{where}.corners_mm", "missing")
                out.append(_corners(entry["corners_mm"], f"{where}.corners_mm", problem))
        file = None
        if "file" in g:
            if not isinstance(g["file"], str):
                raise problem("geometry.file", f"must be a file name, got {g['file']!r}")
            file = str((base / g["file"]).resolve())
        try:
            geometry = Geometry(boxes=tuple(boxes), cuts=tuple(cuts), file=file, placement=placement)
        except ThinwallError as exc:
            raise problem("geometry", str(exc)) from None
        if "write" in g:
            target = (base / str(g["write"])).resolve()
            if not target.exists():   # the builder's STEP/STL on request; never overwritten
                geometry.write(str(target))
    clamps = []
    entries = doc.get("clamp", [])
    if not isinstance(entries, list):
        raise problem("clamp", "must be [[clamp]] tables")
    for i, entry in enumerate(entries):
        where = f"clamp[{i}]"
        entry = table(entry, where, problem)
        check_keys(entry, _known("clamp"), where, problem)
        try:
            if "box_mm" in entry:
                if "plane" in entry or "at_mm" in entry:
                    raise problem(where, "give plane + at_mm or box_mm, not both")
                clamps.append(Clamp(box=_corners(entry["box_mm"], f"{where}.box_mm", problem)))
            else:
                if "plane" not in entry or "at_mm" not in entry:
                    raise problem(where, "give plane = \"x\"|\"y\"|\"z\" and at_mm, or box_mm")
                clamps.append(Clamp(plane=entry["plane"], at_mm=number(entry["at_mm"], f"{where}.at_mm", problem,
                                                                       "mm")))
        except ThinwallError as exc:
            if str(exc).startswith(problem.label):
                raise
            raise problem(where, str(exc)) from None
    normal = (0.0, 0.0, 1.0)
    if "machined" in doc:
        m = table(doc["machined"], "machined", problem)
        check_keys(m, _known("machined"), "machined", problem)
        if "normal" in m:
            normal = _vector(m["normal"], "machined.normal", problem)
            n = math.sqrt(sum(c * c for c in normal))
            if n == 0:
                raise problem("machined.normal", "must be a non-zero vector")
            normal = tuple(c / n for c in normal)
    return SolidSpec(geometry=geometry, clamps=tuple(clamps), machined_normal=normal)


def build_solid(part, **mesh_options):
    """The part's ``structure.SolidPart`` (see the module doc for the defaults)."""
    from structure import Box, Clamp, Geometry, Material, MeshOptions, SolidPart

    spec = part.solid_spec
    wall = part.wall()
    geometry = spec.geometry if spec is not None else None
    if geometry is None:
        t = wall.thickness_mm
        cuts = tuple(Box((p.x_mm[0], p.y_mm[0], -1.0), (p.x_mm[1], p.y_mm[1], t - p.floor_mm))
                     for p in part.wall_spec.pockets)
        geometry = Geometry.box_wall(wall.length_mm, wall.height_mm, t, cuts=cuts)
    clamps = spec.clamps if spec is not None and spec.clamps else tuple(
        Clamp(plane=axis, at_mm=at) for edge, axis, at in (("bottom", "y", -wall.height_mm),
                                                           ("left", "x", -wall.length_mm), ("right", "x", 0.0))
        if edge in wall.clamped)
    m = part.material
    return SolidPart(geometry=geometry, material=Material(m.E_MPa, m.poisson, m.density_t_per_mm3), clamps=clamps,
                     mesh=MeshOptions(**mesh_options))


def machined_normal(part) -> tuple[float, float, float]:
    """Outward normal of the machined face ([machined] normal, default +z). [-]"""
    return part.solid_spec.machined_normal if part.solid_spec is not None else (0.0, 0.0, 1.0)
