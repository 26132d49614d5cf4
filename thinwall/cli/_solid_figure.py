"""Figures of a solid stiffness map: the map coloured on the part's 3-D surface (PNG), or as a coloured
mesh (GLB/PLY) to rotate in a viewer, with the clamps, probe points, tool path and support point.

Colouring: every triangle of a fine surface mesh of the part takes the inverse-distance mean of
log10(stiffness) of the (up to four) nearest query points that lie on a face of the same
orientation (normals within 60 degrees) and within 1.5 point spacings of it; other triangles are
light grey (not mapped), clamped ones dark grey. The points are the command's own query points,
so the colour shows what was computed, nothing interpolated beyond it.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["SolidMapScene", "solid_map_png", "solid_map_mesh_bytes", "write_solid_figures"]

#: Dark grey of clamped faces, light grey of faces without a query point nearby (RGBA 0..1).
CLAMP_RGBA = (0.25, 0.25, 0.25, 1.0)
UNMAPPED_RGBA = (0.85, 0.85, 0.85, 1.0)
#: Print resolution of the PNG. [dpi]
PNG_DPI = 300


class SolidMapScene:
    """What the figures draw: surface triangles, their log-stiffness (NaN = not mapped), clamped triangles."""

    def __init__(self, part, points_mm, stiffness_N_per_mm, *, surface=None):
        from structure import surface_of
        from structure.clamps import select_facets

        pts = np.asarray(points_mm, dtype=float).reshape(-1, 3)
        k = np.asarray(stiffness_N_per_mm, dtype=float).reshape(-1)
        if surface is None:
            probe = surface_of(part.geometry)
            surface = surface_of(part.geometry, size_mm=float(np.max(probe.extents)) / 120)
        self.surface = surface
        self.vertices = np.asarray(surface.vertices)
        self.faces = np.asarray(surface.faces)
        self.points = pts
        self.stiffness = k
        finite = np.isfinite(k) & (k > 0)            # a point on a clamp is rigid (inf): the clamp colour shows it
        self.log_k = self._colour(pts[finite], np.log10(k[finite])) if finite.any() else \
            np.full(len(self.faces), np.nan)
        clamped = np.zeros(len(self.faces), dtype=bool)
        for clamp in part.clamps:
            clamped[select_facets(clamp, self.vertices, self.faces)] = True
        self.clamped = clamped

    def _colour(self, pts, values):
        from scipy.spatial import cKDTree

        surf = self.surface
        _, _, tri = surf.nearest.on_surface(pts)
        point_normal = surf.face_normals[tri]
        if len(pts) > 1:
            spacing = float(np.median(cKDTree(pts).query(pts, k=2)[0][:, 1]))
        else:
            spacing = 4.0
        reach = 1.5 * max(spacing, 1e-6)
        centres, normals = surf.triangles_center, surf.face_normals
        nk = min(4, len(pts))
        dist, idx = cKDTree(pts).query(centres, k=nk)
        dist, idx = dist.reshape(len(centres), nk), idx.reshape(len(centres), nk)
        same_side = np.einsum("fkj,fj->fk", point_normal[idx], normals) > math.cos(math.radians(60.0))
        ok = same_side & (dist <= reach)
        w = np.where(ok, 1.0 / np.maximum(dist, 1e-3 * reach) ** 2, 0.0)
        total = w.sum(axis=1)
        out = np.full(len(centres), np.nan)
        has = total > 0
        out[has] = (w[has] * values[idx[has]]).sum(axis=1) / total[has]
        return out

    def rgba(self, cmap="viridis"):
        """Per-triangle RGBA (0..1) and the colour range of log10 k."""
        import matplotlib

        finite = self.log_k[np.isfinite(self.log_k)]
        lo, hi = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
        if hi - lo < 1e-9:
            lo, hi = lo - 0.05, hi + 0.05
        colours = matplotlib.colormaps[cmap]((self.log_k - lo) / (hi - lo))
        colours[~np.isfinite(self.log_k)] = UNMAPPED_RGBA
        colours[self.clamped] = CLAMP_RGBA
        return colours, (lo, hi)


def solid_map_png(scene: SolidMapScene, *, title: str, probes=None, path_mm=None, support_mm=None) -> bytes:
    """The map on the 3-D surface as PNG bytes (matplotlib 3-D, :data:`PNG_DPI`).

    probes: (points (n, 3) [mm], labels); path_mm: (n, 3) tool path on the face [mm];
    support_mm: (3,) support point on the back face [mm].
    """
    import matplotlib
    from matplotlib.colors import LogNorm
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    from reports.figures import render_png

    colours, (lo, hi) = scene.rgba()
    fig = Figure(figsize=(7.5, 4.8), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    ax.add_collection3d(Poly3DCollection(scene.vertices[scene.faces], facecolors=colours, edgecolors="none",
                                         linewidths=0.0))
    lo_b, hi_b = scene.vertices.min(axis=0), scene.vertices.max(axis=0)
    ax.set_xlim(lo_b[0], hi_b[0])
    ax.set_ylim(lo_b[1], hi_b[1])
    ax.set_zlim(lo_b[2], hi_b[2])
    ax.set_box_aspect(np.maximum(hi_b - lo_b, 0.04 * np.max(hi_b - lo_b)))
    ax.view_init(elev=38, azim=-62)
    ax.set_xlabel("$X_w$ [mm]")
    ax.set_ylabel("$Y_w$ [mm]")
    ax.set_zlabel("$Z_w$ [mm]")
    ax.set_zticks([lo_b[2], hi_b[2]])
    ax.set_title(title, fontsize=9)
    handles = [Patch(color=CLAMP_RGBA, label="clamped faces"), Patch(color=UNMAPPED_RGBA, label="not mapped")]
    lift = 0.01 * float(np.max(hi_b - lo_b))
    if path_mm is not None and len(path_mm):
        p = np.asarray(path_mm, float)
        ax.plot(p[:, 0], p[:, 1], p[:, 2] + lift, color="crimson", lw=1.6, zorder=10)
        handles.append(Line2D([], [], color="crimson", lw=1.6, label="tool path"))
    if support_mm is not None:
        s = np.asarray(support_mm, float)
        ax.scatter([s[0]], [s[1]], [s[2]], marker="s", s=40, color="orange", edgecolor="k", depthshade=False, zorder=11)
        handles.append(Line2D([], [], marker="s", ls="none", color="orange", markeredgecolor="k",
                              label="support point (back face)"))
    if probes is not None and len(probes[0]):
        q, labels = np.asarray(probes[0], float), list(probes[1])
        ax.scatter(q[:, 0], q[:, 1], q[:, 2] + lift, marker="^", s=30, color="white", edgecolor="k",
                   depthshade=False, zorder=12)
        for (x, y, z), label in zip(q, labels):
            ax.text(x, y, z + 3 * lift, str(label), fontsize=6, zorder=13)
        handles.append(Line2D([], [], marker="^", ls="none", color="white", markeredgecolor="k", label="probe points"))
    mappable = matplotlib.cm.ScalarMappable(norm=LogNorm(10**lo, 10**hi), cmap="viridis")
    fig.colorbar(mappable, ax=ax, shrink=0.6, pad=0.08, label="stiffness [N/mm]")
    ax.legend(handles=handles, loc="upper left", fontsize=7, frameon=False)
    return render_png(fig, dpi=PNG_DPI)


def solid_map_mesh_bytes(scene: SolidMapScene, file_type: str) -> bytes:
    """The coloured surface as GLB or PLY bytes (per-face colours; trimesh)."""
    import trimesh

    from stiffness.geometry import mesh_bytes

    colours, _ = scene.rgba()
    # viewers show vertex colours more reliably than face colours: unshare the corners, one colour each
    mesh = trimesh.Trimesh(vertices=scene.vertices[scene.faces].reshape(-1, 3),
                           faces=np.arange(3 * len(scene.faces)).reshape(-1, 3), process=False)
    mesh.visual.vertex_colors = np.repeat((255 * colours).round().astype(np.uint8), 3, axis=0)
    return mesh_bytes(mesh, file_type)


def _tool_path(part, smap, path):
    """The tool path on the machined face (the command's --path, else the part's first support path) and
    the support point behind its start on the back face; (None, None, warning) where it cannot be drawn."""
    from thinwall_base.errors import InputFileError, InvalidParameterError, OutOfDomainError

    try:
        if path is None:
            if not part.support.paths:
                return None, None, None
            from thinwall.pipelines.control import part_path
            path = part_path(part)
        on_face = smap.face_points(path.x_mm, path.y_mm)
    except (InvalidParameterError, InputFileError, OutOfDomainError) as exc:
        return None, None, f"figure: the tool path is not drawn ({exc})"
    start, inward = on_face[0], -smap.normal
    locs, _, _ = smap.surface.ray.intersects_location([start + 1e-6 * inward], [inward], multiple_hits=True)
    depth = (locs - start) @ inward
    support = locs[np.argmin(np.where(depth > 1e-5, depth, np.inf))] if np.any(depth > 1e-5) else None
    return on_face, support, None


def write_solid_figures(args, part, smap, points_mm, stiffness_N_per_mm, path, *, dofs) -> list:
    """Render --png / --glb / --ply / --mesh-out of the solid map, then write them atomically; returns warnings."""
    from pathlib import Path

    from thinwall_base.outputs import atomic_write_bytes

    warnings = []
    scene = SolidMapScene(smap.part, points_mm, stiffness_N_per_mm)
    data = {}
    if args.png:
        probes = None
        if "stiffness" in part.measurements.tables:
            table = part.probe_points()
            labels = table["point"] if "point" in table else [f"P{i + 1}" for i in range(len(table))]
            probes = (smap.face_points(table["x_mm"].to_numpy(), table["y_mm"].to_numpy()), list(labels))
        tool, support, note = _tool_path(part, smap, path)
        if note:
            warnings.append(note)
        title = (f"{part.name}" + (" (SYNTHETIC data)" if part.synthetic else "")
                 + f"\nsolid stiffness map: {len(scene.points)} points, {dofs} DOFs, "
                   f"{args.patch_mm:g} mm patch, read {args.read}")
        data[args.png] = solid_map_png(scene, title=title, probes=probes, path_mm=tool, support_mm=support)
    for target in (getattr(args, "mesh_out", None), getattr(args, "glb", None), getattr(args, "ply", None)):
        if target:
            data[target] = solid_map_mesh_bytes(scene, Path(target).suffix.lower().lstrip("."))
    for target, blob in data.items():
        atomic_write_bytes(target, blob, force=args.force)
    return warnings
