"""Stiffness of the pocket part at any floor or side-wall point, with and without the support pad.

The solid is :mod:`structure.hex_grid` on the L-profile of
:mod:`pocket_milling.layout`. The pad is a square rubber patch on the back
face (z = 0) of the floor being cut, centred under it (D.1: "fixed throughout
the machining of each pocket"), modelled as a spring bed of stiffness per unit
area ``k_a`` [N/mm^3] in the solid's stiffness matrix (and a damping per unit
area ``c_a`` [N s/mm^3] for the FRF); it is pressed with the support force as
a uniform pressure over the same patch.

Pad values are NOT in the seed (CHOSEN, :class:`Pad` defaults): a 40 x 40 mm
pad of 10 mm rubber of about 4 MPa Young's modulus (Shore A ~60); bonded and
compressed, its shape factor S = 40^2 / (4 * 40 * 10) = 1 raises the
compression modulus to about E (1 + 2 * 0.6 S^2) = 8.8 MPa, so
k_a = 8.8 / 10 = 0.88 N/mm^3 (1400 N/mm over the pad). ``c_a`` gives a loss
factor of 0.15 at 1 kHz: 0.15 k_a / (2 pi 1000 Hz). A user's tap tests with
and without support would identify both; the seed has none, so they are
options and the README shows how the answers move with them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from structure.hex_grid import FacePatch, build_grid_solid, factorize, patch_vector, spring_bed_matrix
from pocket_milling.layout import WALLS, PocketProfile, default_profile
from thinwall_base.errors import InvalidParameterError

__all__ = ["Pad", "PocketPartModel", "PocketSolver", "AL7075_E_MPA", "AL7075_NU"]

#: Al 7075-T6 Young's modulus and Poisson's ratio (ASM / MatWeb handbook values; the thesis's
#: Table 3.1 lists Al 6082-T6, not 7075). [MPa], [-]
AL7075_E_MPA = 71_700.0
AL7075_NU = 0.33


@dataclass(frozen=True, slots=True, kw_only=True)
class Pad:
    """The rubber support pad (module docstring for the chosen defaults)."""

    size_mm: float = 40.0                      #: side of the square pad. [mm]
    stiffness_N_per_mm3: float = 0.88          #: bed stiffness per unit area k_a. [N/mm^3]
    damping_N_s_per_mm3: float = 0.15 * 0.88 / (2 * math.pi * 1000.0)  #: c_a. [N s/mm^3]
    force_N: float = 60.0                      #: support force (D.1: 60 N). [N]

    def __post_init__(self):
        for name in ("size_mm", "stiffness_N_per_mm3", "damping_N_s_per_mm3", "force_N"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise InvalidParameterError(f"Pad.{name} must be a finite number >= 0, got {v!r}")
        if self.size_mm <= 0:
            raise InvalidParameterError(f"Pad.size_mm must be > 0 mm, got {self.size_mm!r}")


@dataclass(frozen=True, slots=True, kw_only=True)
class PocketPartModel:
    """The solid model's inputs: profile, material, mesh, clamps, load patch."""

    profile: PocketProfile = field(default_factory=default_profile)
    youngs_modulus_MPa: float = AL7075_E_MPA
    poisson_ratio: float = AL7075_NU
    element_mm: float = 12.0      #: in-plane element edge (the README's convergence check). [mm]
    patch_mm: float = 4.0         #: side of the square load patch (DESIGN: 4 x 4 mm). [mm]
    #: Clamps, CHOSEN (Fig 5.17 does not show them): the standing leg held in an angle-plate vice
    #: on its outer face (y = width) and its underside (z = 0 under the leg). [mm]
    clamps: tuple = ()

    def clamp_boxes(self):
        if self.clamps:
            return self.clamps
        p = self.profile
        # boxes 1 mm thick about the clamped faces (a box selects the boundary faces inside it)
        return (((0.0, p.width_mm - 0.5, 0.0), (p.length_mm, p.width_mm + 0.5, p.height_mm)),
                ((0.0, p.pocketed_width_mm, -0.5), (p.length_mm, p.width_mm, 0.5)))


class PocketSolver:
    """One meshed part; factorisations per support state, reused for every load point."""

    def __init__(self, model: PocketPartModel | None = None):
        self.model = model or PocketPartModel()
        p = self.model.profile
        walls = [p.floor_mm + f * p.pocket_depth_mm for f in (1 / 3, 2 / 3)]
        self.solid = build_grid_solid(p.boxes(), p.cuts(), youngs_modulus_MPa=self.model.youngs_modulus_MPa,
                                      poisson_ratio=self.model.poisson_ratio, element_mm=self.model.element_mm,
                                      z_lines=walls + [0.5 * (p.plate_thickness_mm + p.height_mm)],
                                      clamps=self.model.clamp_boxes())
        self._factors = {}

    # -- patches ------------------------------------------------------------------------------
    def floor_patch(self, pocket: int, u_mm: float, v_mm: float, size_mm: float | None = None) -> FacePatch:
        """Patch on the floor's back face (z = 0) under floor point (u, v) of a pocket."""
        x, y, _ = self.model.profile.pocket(pocket).floor_point(u_mm, v_mm)
        return FacePatch(axis=2, at_mm=0.0, side=1, center_mm=(float(x), float(y)),
                         size_mm=self.model.patch_mm if size_mm is None else size_mm)

    def wall_patch(self, pocket: int, wall: str, s_mm: float, h_mm: float) -> FacePatch:
        """Patch on the pocket-side face of a side wall; its load points into the wall (away from the tool)."""
        point, normal = self.model.profile.pocket(pocket).wall_point(wall, s_mm, h_mm)
        axis = int(np.flatnonzero(normal)[0])
        half = self.model.patch_mm / 2
        p = self.model.profile
        centre = [float(point[a]) for a in range(3) if a != axis]
        # keep the patch on the wall face: inside the floor top / wall top band
        centre[1] = float(np.clip(centre[1], p.floor_mm + half, p.plate_thickness_mm - half))
        return FacePatch(axis=axis, at_mm=float(point[axis]), side=-int(normal[axis]), center_mm=tuple(centre),
                         size_mm=self.model.patch_mm)

    # -- solves --------------------------------------------------------------------------------
    def _unsupported(self):
        if None not in self._factors:
            self._factors[None] = factorize(self.solid)
        return self._factors[None]

    def bed_matrix(self, pad_patch: FacePatch, pad: Pad):
        return spring_bed_matrix(self.solid, pad_patch, pad.stiffness_N_per_mm3)

    def bed_update(self, beds=()):
        """The Woodbury terms of spring beds added to K: (dofs, K^-1 E, factor of I + B K^-1 E, B_pp), or None."""
        fac = self._unsupported()
        B = None
        for bed in beds:
            B = bed if B is None else B + bed
        if B is None or B.nnz == 0:
            return None
        Bf = B[fac.free][:, fac.free].tocsr()
        dofs = np.unique(Bf.nonzero()[0])
        full = np.zeros((self.solid.n_dofs, dofs.size))
        full[fac.free[dofs], np.arange(dofs.size)] = 1.0
        X = fac.solve(full)                      # K^-1 E, (n_free, m)
        Bpp = Bf[dofs][:, dofs].toarray()
        return dofs, X, scipy.linalg.lu_factor(np.eye(dofs.size) + Bpp @ X[dofs]), Bpp

    def solve(self, F: np.ndarray, *, beds=(), update=None) -> np.ndarray:
        """Free-DOF displacements under loads F (full-length columns), with spring beds added to K.

        One factorisation of the unsupported K serves every support state: a bed touches only
        the m DOFs under its patch, so (K + B)^-1 follows from K^-1 by the Woodbury identity
        with m extra solves, exactly (tests compare it with factorising K + B). Pass ``update``
        (:meth:`bed_update`) to reuse those m solves across calls.
        """
        U0 = self._unsupported().solve(F)
        if update is None:
            update = self.bed_update(beds)
        if update is None:
            return U0
        dofs, X, small, Bpp = update
        return U0 - X @ scipy.linalg.lu_solve(small, Bpp @ U0[dofs])

    def compliance(self, patches, *, pad_pocket: int | None = None, pad: Pad | None = None,
                   extra_beds=()) -> np.ndarray:
        """Compliance matrix between patches (1 N each, pushing into the material). [mm/N]"""
        F = np.column_stack([patch_vector(self.solid, q) for q in patches])
        beds = list(extra_beds)
        if pad_pocket is not None and pad is not None and pad.stiffness_N_per_mm3 > 0:
            beds.append(self.bed_matrix(self.pad_patch(pad_pocket, pad), pad))
        U = self.solve(F, beds=beds)
        return F[self._unsupported().free].T @ U

    def stiffness(self, patches, *, pad_pocket: int | None = None, pad: Pad | None = None) -> np.ndarray:
        """Direct stiffness at each patch, force over its patch-averaged displacement. [N/mm]"""
        return 1.0 / np.diag(self.compliance(patches, pad_pocket=pad_pocket, pad=pad))

    def pad_patch(self, pocket: int, pad: Pad) -> FacePatch:
        q = self.model.profile.pocket(pocket)
        return self.floor_patch(pocket, q.length_mm / 2, q.width_mm / 2, size_mm=pad.size_mm)

    @property
    def dofs(self) -> int:
        return int(self.solid.free.size)


def check_wall(wall: str) -> str:
    if wall not in WALLS:
        raise InvalidParameterError(f"wall must be one of {', '.join(WALLS)}, got {wall!r}")
    return wall
