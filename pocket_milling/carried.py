"""Roughing's error carried into finishing: the stock the finishing pass really meets, and the error it leaves.

The finishing-only models of :mod:`pocket_milling.form_error` give AU = CU
(both sets finish at 0.075 mm/tooth). What differs is the roughing feed, and
roughing deflects the floor and walls too: it leaves the nominal stock
(0.5 mm floor, 0.2 mm walls) plus its own error e_r. The finishing pass then
cuts that real stock, with a force that grows with it. Where the force
pushes the surface away from the tool, the depth really cut is the
self-consistent one of thesis Eq 3.9-3.12, d' = d0 - Fc(d') g + offset
(:func:`sle_models.coupling.solve_deflected_depth`), and the error is what
is left, e = d0 - d'::

    floor roughing:   e_r = Fz_r g - push                       (helix pulls the floor up: e_r < 0)
    floor finishing:  d0 = 0.5 + e_r,   e = d0 - d'(Fz_f, offset = push)
    wall roughing:    d0 = 2 mm radial, e_r = 2 - d'(|Fy_r(h)|)  (the 0.2 mm stock rides on it)
    wall finishing:   d0 = 0.2 + e_r,   e = d0 - d'(|Fy_f(h)|)

Where roughing overcut the floor past the final surface (d0 <= 0) the
finishing pass cuts nothing and the floor keeps that overcut, e = d0. The
floor roughing is linear: the helix's axial force changes by ~6 N per mm of
axial depth against a floor stiffness of hundreds of N/mm, so its depth
feedback is below 2 %.

g is the point's compliance (unsupported for AU and CU; for AS the pad is in
place during both passes: the unsupported g under ideal force control, or the
pad-bed compliance when the pad is held, both with the 60 N push). Fz_r of the
29.5 mm roughing cut is the helix's axial force: it pulls the floor towards
the tool (Fz < 0 on the tool: an overcut), the finishing's corner-radius Fz
pushes it away (an undercut).

Limits, said in every output: the compliance is the finished part's (the
roughed part has 2.5 mm floors and 2.2 mm walls, and uncut stock stiffens a
floor until the last roughing passes), so |e_r| is an upper bound; the
roughing force is its mean (floor) or the generating force at the wall's
height (walls), as for finishing; the machining order of the pockets is not
modelled (every pocket is roughed and finished on the finished part).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from forcecoef.model import average_forces
from pocket_milling.form_error import PARTS, FloorErrors, WallErrors, wall_generation_force_N
from pocket_milling.process import load_process, pocket_cuts
from sle_models.coupling import solve_deflected_depth

__all__ = ["Carried", "carried_floor", "carried_wall", "SUPPORT_MODES"]

#: How the pad carries the cutting force's change for AS (:mod:`pocket_milling.form_error`).
SUPPORT_MODES = ("force-controlled", "held")


@dataclass(frozen=True, slots=True)
class Carried:
    """Per point: the roughing error, the stock finishing meets, its force and the final error. [mm], [N]"""

    part: str
    support: str
    roughing_mm: np.ndarray
    stock_mm: np.ndarray
    finishing_force_N: np.ndarray
    final_mm: np.ndarray


def _compliance(errors, part: str, support: str) -> tuple[np.ndarray, bool]:
    _, supported = PARTS[part]
    if support not in SUPPORT_MODES:
        raise ValueError(f"support must be one of {SUPPORT_MODES}, got {support!r}")
    held = supported and support == "held"
    k = errors.stiffness_pad_N_per_mm if held else errors.stiffness_unsupported_N_per_mm
    return 1.0 / np.asarray(k, dtype=float), supported


def _tabulated(force_of_depth, max_depth_mm: float, n: int = 25):
    """A vectorised F(d) on [0, max_depth] from a scalar force model (piecewise linear, F(0) = 0). [N]"""
    grid = np.linspace(0.0, max(float(max_depth_mm), 1e-6), n)
    values = np.array([0.0] + [float(force_of_depth(d)) for d in grid[1:]])
    return lambda d: np.interp(d, grid, values)


def carried_floor(f: FloorErrors, tool, coefficients, part: str, support: str = "force-controlled") -> Carried:
    """Floor probe points of one pocket for one D.1 part (AU, AS or CU), roughing carried into finishing."""
    g, supported = _compliance(f, part, support)
    push = (f.unsupported_mm - f.pad_force_controlled_mm) if supported else np.zeros_like(g)
    process = load_process(PARTS[part][0])
    cuts = pocket_cuts(process)
    fz_r = float(average_forces(tool, cuts["roughing"], coefficients)[2])
    e_r = fz_r * g - push
    stock = process.floor_stock_mm + e_r
    finish = cuts["floor_finishing"]
    fz = _tabulated(lambda a: average_forces(tool, replace(finish, axial_depth_mm=a), coefficients)[2],
                    float(np.max(stock + push)))
    cut = solve_deflected_depth(fz, np.clip(stock, 0, None), 0.0, 1.0 / g, push)
    final = np.where(stock > 0, stock - cut.depth_mm, stock)
    return Carried(part=part, support=support, roughing_mm=e_r, stock_mm=stock,
                   finishing_force_N=np.where(stock > 0, cut.cutting_force_N, 0.0), final_mm=final)


def _wall_pass(tool, cut, coefficients, heights_mm, nominal_mm, g):
    """Self-consistent radial depth of one wall pass at each point: (depth [mm], force [N])."""
    out_d, out_f = np.empty_like(g), np.empty_like(g)
    for z in np.unique(heights_mm):          # one table per height (the points share one or two)
        at = heights_mm == z
        fy = _tabulated(lambda b: wall_generation_force_N(tool, replace(cut, radial_depth_mm=b), coefficients, [z])[0],
                        float(np.max(nominal_mm[at])))
        sol = solve_deflected_depth(fy, nominal_mm[at], 0.0, 1.0 / g[at])
        out_d[at], out_f[at] = sol.depth_mm, sol.cutting_force_N
    return out_d, out_f


def carried_wall(w: WallErrors, tool, coefficients, part: str, support: str = "force-controlled") -> Carried:
    """Side-wall points of one pocket for one D.1 part, roughing carried into finishing (the pad does not push walls)."""
    g, _ = _compliance(w, part, support)
    process = load_process(PARTS[part][0])
    cuts = pocket_cuts(process)
    h = np.array([p[2] for p in w.points], dtype=float)
    # the roughing tool's tip runs the floor stock above the floor's top face
    b_r = np.full_like(g, cuts["roughing"].radial_depth_mm)
    d_r, _ = _wall_pass(tool, cuts["roughing"], coefficients, np.clip(h - process.floor_stock_mm, 0, None), b_r, g)
    e_r = b_r - d_r
    stock = process.wall_stock_mm + e_r
    d_f, f_f = _wall_pass(tool, cuts["wall_finishing"], coefficients, h, stock, g)
    return Carried(part=part, support=support, roughing_mm=e_r, stock_mm=stock, finishing_force_N=f_f,
                   final_mm=stock - d_f)
