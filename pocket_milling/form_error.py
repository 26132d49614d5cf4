"""Static form error of the pocket floors and side walls for the three D.1 parts (AU, AS, CU).

Floors (finishing pass, 0.5 mm on the corner radius): the floor-normal force
is the tool's mean axial force Fz (closed-form average of the corner-radius
model; the floor is generated all round the revolution, so the mean is the
generating force). The floor point under the tool deflects away from the tool
by (SLE > 0 = undercut, the thesis's sign)::

    unsupported (AU, CU):        e = Fz G0(p, p)
    pad held in place (AS):      e = Fz Gs(p, p) - Fs G0(p, pad)
    pad force-controlled (AS'):  e = Fz G0(p, p) - Fs G0(p, pad)

G0 is the unsupported compliance, Gs with the pad's spring bed. The pad is
pressed with Fs before the pass, which pushes the floor towards the tool by
Fs G0(p, pad) (an overcut where it is large). While cutting, the cutting
force's change is carried either by the pad as a spring (the robot holds its
position: "held") or, under an ideal force controller that keeps Fs at 60 N
whatever the floor does, by the part alone ("force-controlled"): an ideal
force control adds no static stiffness, only the push. The truth lies
between; D.1's 4 ms loop over Modbus is slow against the tooth passing but
fast against the pass, so for the static error the force-controlled limit is
the closer one. Both are reported.

Walls (finishing pass, 0.2 mm over the full 30 mm): the wall-normal force Fy
at the instant the flute generates each height (down milling: the flute at
the exit angle at that height, D.2 Eq 3-5, as ``sle_models.static`` does for
the peripheral wall), e = Fy G(p, p); the pad (on the floor) enters only
through Gs.

Aggressive and conservative parts finish with the same feed (0.075 mm/tooth,
Table 5.1), so these static models give AU = CU exactly: whatever made the
measured AU and CU differ (the roughing feed) is not in a model of the
finishing pass. Said so in every output.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from forcecoef.model import Cut, CuttingCoefficients, Tool, average_forces, cutting_forces
from pocket_milling.layout import WALLS
from pocket_milling.model import Pad, PocketSolver
from pocket_milling.process import load_process, pocket_cuts

__all__ = ["FloorErrors", "WallErrors", "floor_errors", "wall_errors", "wall_generation_force_N",
           "PARTS", "wall_points"]

#: The three D.1 parts: (condition, supported).
PARTS = {"AU": ("aggressive", False), "AS": ("aggressive", True), "CU": ("conservative", False)}


@dataclass(frozen=True, slots=True)
class FloorErrors:
    """Floor errors of one pocket at its probe points. [mm]; points u, v [mm]."""

    pocket: int
    uv_mm: np.ndarray
    unsupported_mm: np.ndarray
    pad_held_mm: np.ndarray
    pad_force_controlled_mm: np.ndarray
    stiffness_unsupported_N_per_mm: np.ndarray
    stiffness_pad_N_per_mm: np.ndarray
    floor_force_N: float
    support_force_N: float


@dataclass(frozen=True, slots=True)
class WallErrors:
    """Side-wall errors of one pocket: rows of (wall, s, h). [mm]"""

    pocket: int
    points: tuple
    unsupported_mm: np.ndarray
    pad_mm: np.ndarray
    stiffness_unsupported_N_per_mm: np.ndarray
    stiffness_pad_N_per_mm: np.ndarray
    force_N: np.ndarray


def floor_errors(solver: PocketSolver, pocket: int, tool: Tool, coefficients: CuttingCoefficients,
                 pad: Pad, *, uv_mm=None) -> FloorErrors:
    """Floor errors at the probe points (or given u, v) of one pocket, with and without the pad (module docstring)."""
    q = solver.model.profile.pocket(pocket)
    uv = q.probe_points_uv() if uv_mm is None else np.atleast_2d(np.asarray(uv_mm, dtype=float))
    # the finishing pass is the same in both condition sets (Table 5.1)
    cut = pocket_cuts(load_process("aggressive"))["floor_finishing"]
    fz = float(average_forces(tool, cut, coefficients)[2])
    patches = [solver.floor_patch(pocket, u, v) for u, v in uv] + [solver.pad_patch(pocket, pad)]
    G0 = solver.compliance(patches)
    Gs = solver.compliance(patches[:-1], pad_pocket=pocket, pad=pad)
    g0 = np.diag(G0)[:-1]
    gs = np.diag(Gs)
    push = G0[:-1, -1] * pad.force_N
    return FloorErrors(pocket=pocket, uv_mm=uv, unsupported_mm=fz * g0, pad_held_mm=fz * gs - push,
                       pad_force_controlled_mm=fz * g0 - push, stiffness_unsupported_N_per_mm=1 / g0,
                       stiffness_pad_N_per_mm=1 / gs, floor_force_N=fz, support_force_N=pad.force_N)


def wall_generation_force_N(tool: Tool, cut: Cut, coefficients: CuttingCoefficients, heights_mm) -> np.ndarray:
    """|Fy| when a flute generates the wall at each height above the tool tip (down milling, exit angle). [N]"""
    z = np.asarray(heights_mm, dtype=float)
    # flute 1 at height z reaches phi_ex = pi when phi = pi + 2 tan(beta) z / D (Eq 3.3)
    phi = np.pi + 2.0 * np.tan(np.deg2rad(tool.helix_deg)) * z / tool.diameter_mm
    _, fy, _, _ = cutting_forces(phi, tool=tool, coefficients=coefficients, feed_mm_per_tooth=cut.feed_mm_per_tooth,
                                 axial_depth_mm=cut.axial_depth_mm, radial_depth_mm=cut.radial_depth_mm,
                                 milling=cut.milling)
    return np.abs(fy)


def wall_points(solver: PocketSolver, pocket: int, *, fractions=(0.25, 0.5, 0.75), h_mm: float | None = None):
    """(wall, s, h) points along every existing side wall of a pocket, near the wall top by default. [mm]"""
    q = solver.model.profile.pocket(pocket)
    h = (q.top_mm - q.floor_mm - solver.model.patch_mm / 2) if h_mm is None else h_mm
    out = []
    for wall in WALLS:
        if wall == q.open_side:
            continue
        span = q.length_mm if wall in ("y0", "y1") else q.width_mm
        out += [(wall, f * span, h) for f in fractions]
    return tuple(out)


def wall_errors(solver: PocketSolver, pocket: int, tool: Tool, coefficients: CuttingCoefficients, pad: Pad,
                *, points=None) -> WallErrors:
    """Side-wall errors of one pocket with and without the pad on its floor (module docstring)."""
    points = wall_points(solver, pocket) if points is None else tuple(points)
    cut = pocket_cuts(load_process("aggressive"))["wall_finishing"]
    force = wall_generation_force_N(tool, cut, coefficients, [p[2] for p in points])
    patches = [solver.wall_patch(pocket, w, s, h) for w, s, h in points]
    g0 = np.diag(solver.compliance(patches))
    gs = np.diag(solver.compliance(patches, pad_pocket=pocket, pad=pad))
    return WallErrors(pocket=pocket, points=points, unsupported_mm=force * g0, pad_mm=force * gs,
                      stiffness_unsupported_N_per_mm=1 / g0, stiffness_pad_N_per_mm=1 / gs, force_N=force)
