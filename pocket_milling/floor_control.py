"""The floor-finishing pass under the thesis's force controller (FCM, 60 N), by :mod:`controllers`.

The support controllers' plant is the thesis's: a support collocated with the tool on the back
face, Fs = k dz, SLE = (Fc - Fs) / k - delta_pe (:mod:`controllers.loop`), face milling (the
floor's deflection changes the axial depth; the deflecting force is Fz). Here it runs on one
pocket floor: k(x, y) is the pocket solid's unsupported floor stiffness
(:class:`FloorStiffnessMap`, patch compliances on a grid over the floor, interpolated), the cut
is Table 5.1's floor finishing (0.5 mm on the corner radius, 0.075 mm/tooth, 4000 rpm), the path
one pass along the pocket's length at ``v``, and FCM holds the support force at 60 N with the
thesis's gains (Eq 4.1), PLC period and limits (:class:`controllers.config.ControllerConfig`).

What it answers: what a support head *following the tool* under FCM at 60 N would leave on this
floor, next to no support. D.1's pad is *stationary* under the floor centre, which this plant
cannot express (its push reaches the cut point through the transfer compliance G(p, pad), not
1/k); the stationary pad is :mod:`pocket_milling.form_error`'s (force-controlled and held limits).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import RegularGridInterpolator

from controllers.config import ControllerConfig
from controllers.loop import simulate_pass
from controllers.process import Process
from forcecoef.scenario import Scenario
from pocket_milling.process import load_process, pocket_cuts
from stiffness.paths import polyline_path

__all__ = ["FloorStiffnessMap", "floor_pass", "FloorPass"]


class FloorStiffnessMap:
    """k(x, y) of one pocket floor (part coordinates): the solid's patch stiffness on a u, v grid. [N/mm]

    Compliance is interpolated bilinearly (it is the smooth field); ``n_u`` x ``n_v`` points
    with the load patch inside the floor. The ``stiffness_N_per_mm(x, y)`` method is what
    :func:`controllers.loop.simulate_pass` asks of a stiffness map.
    """

    def __init__(self, solver, pocket: int, *, n_u: int = 9, n_v: int = 7):
        q = solver.model.profile.pocket(pocket)
        half = solver.model.patch_mm / 2
        self.u = np.linspace(half, q.length_mm - half, n_u)
        self.v = np.linspace(half, q.width_mm - half, n_v)
        U, V = np.meshgrid(self.u, self.v, indexing="ij")
        patches = [solver.floor_patch(pocket, a, b) for a, b in zip(U.ravel(), V.ravel())]
        self.compliance_mm_per_N = np.diag(solver.compliance(patches)).reshape(U.shape)
        self.origin = (q.x_mm[0], q.y_mm[0])
        self.description = f"pocket {pocket} floor, {n_u} x {n_v} solid patch stiffnesses"
        self._g = RegularGridInterpolator((self.u, self.v), self.compliance_mm_per_N, bounds_error=False,
                                          fill_value=None)

    def stiffness_N_per_mm(self, x_mm, y_mm) -> np.ndarray:
        x, y = np.broadcast_arrays(np.asarray(x_mm, float), np.asarray(y_mm, float))
        pts = np.column_stack([x.ravel() - self.origin[0], y.ravel() - self.origin[1]])
        return (1.0 / self._g(pts)).reshape(x.shape)


@dataclass(frozen=True, slots=True)
class FloorPass:
    """One floor pass without support and under FCM: the controllers' PassResult of each. [-]"""

    pocket: int
    v_mm: float
    unsupported: object
    fcm: object
    target_force_N: float


def floor_pass(solver, pocket: int, tool, coefficients, *, v_mm: float | None = None, target_force_N: float = 60.0,
               force_limit_N: float | None = None, spacing_mm: float = 1.0) -> FloorPass:
    """The floor-finishing pass along u at ``v`` (default: the floor's centre line), unsupported and under FCM."""
    q = solver.model.profile.pocket(pocket)
    v = q.width_mm / 2 if v_mm is None else float(v_mm)
    smap = FloorStiffnessMap(solver, pocket)
    r = tool.diameter_mm / 2
    path = polyline_path(f"pocket {pocket} floor at v = {v:g} mm",
                         [(q.x_mm[0] + r, q.y_mm[0] + v), (q.x_mm[1] - r, q.y_mm[0] + v)], spacing_mm)
    cut = pocket_cuts(load_process("aggressive"))["floor_finishing"]
    process = Process(scenario=Scenario(tool=tool, cut=cut, coefficients=coefficients,
                                        source="Table 5.1 floor finishing"), operation="face")
    none = simulate_pass(process, smap, path, controller=ControllerConfig(controller="none"))
    fcm = simulate_pass(process, smap, path, controller=ControllerConfig(controller="fcm", target_force_N=target_force_N,
                                                                         force_limit_N=force_limit_N))
    return FloorPass(pocket=pocket, v_mm=v, unsupported=none, fcm=fcm, target_force_N=target_force_N)
