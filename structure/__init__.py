"""3-D structure: solid parts from boxes, CAD or meshes; quadratic-tetrahedron elasticity; modes; a disk cache.

Public API (what :mod:`stiffness` and later packages use)::

    from structure import Box, Geometry, Placement, Clamp, Material, MeshOptions, SolidPart
    part = SolidPart(geometry=Geometry(boxes=(Box((-200, -80, 0), (0, 0, 3)),), cuts=()),
                     material=Material(E_MPa=70e3, poisson=0.33, density_t_per_mm3=2.7e-9),
                     clamps=(Clamp(plane="y", at_mm=-80.0),))
    k, info = stiffness_at(part, [[-100, -10, 3]], patch_mm=4.0, read="front")   # [N/mm]
    modes = modes_of(part, 20)                                                     # Hz, shapes
    model = solid_model(part)      # SolidModel: surface, faces, solve, mode_shapes_at, load_cases

Units: mm, N, s, MPa, t/mm^3. Imports only :mod:`thinwall_base` (and third-party libraries).
"""

from structure.cache import cache_dir, modes_of, solid_model, stiffness_at
from structure.clamps import Clamp, FlatFace, flat_faces
from structure.fem import Material, available_solvers, factorise
from structure.geometry import Box, Geometry, Placement
from structure.mesh import MeshOptions, TetMesh, mesh_geometry, surface_of
from structure.solid import DEFAULT_PATCH_MM, READ_FACES, Modes, SolidModel, SolidPart

__all__ = ["Box", "Geometry", "Placement", "Clamp", "FlatFace", "flat_faces", "Material", "MeshOptions", "TetMesh",
           "mesh_geometry", "surface_of", "SolidPart", "SolidModel", "Modes", "READ_FACES", "DEFAULT_PATCH_MM",
           "stiffness_at", "modes_of", "solid_model", "cache_dir", "available_solvers", "factorise"]
