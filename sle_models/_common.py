"""Geometry of surface generation and force sampling shared by the peripheral SLE models.

Geometry (stated assumption, thesis Fig 3.6 and D.2 Fig 1, 4): peripheral
down milling of the wall's face; the tool axis is along Yw and the flute tip
is at the bottom of the cut, so an axial depth ``a`` covers Yw = 0 .. -a. A
point at height Yw = y is therefore cut by the disc at

    z_m = a + y        [mm above the tool tip]

(the probing line Yw = -6 mm of a 10 mm cut is 4 mm above the tip).

Surface generation (D.2 §2.1, Eq 3-4): in down milling the engagement arc is
[pi - arccos(1 - 2b/D), pi] and the finished surface is left where the edge is
normal to it, at the exit angle phi_j(z) = pi (chip thickness zero). With the
helix lag of the force model, phi_j(z) = phi + theta_j - 2 tan(beta) z / D,
flute j generates the point at the rotation angle

    phi_g,j = pi - theta_j + 2 tan(beta) z_m / D.

At that instant the discs above z_m are still in the cut (they lag), the
discs below have left it; the normal force on the tool is D.2's
F_y[phi(t_m)] (Eq 5), about 70 N for the D.2 cut at Yw = -6 mm.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from forcecoef.model import Cut, Tool
from forcecoef.scenario import force_period_rad
from sle_models._registry import check_required, sle_model_spec
from sle_models.prediction import SLECase
from thinwall_base.errors import InvalidParameterError, OutOfDomainError

__all__ = ["check_down_milling", "generation_height_mm", "generation_angles_rad", "force_period_rad",
           "period_angles_rad", "sample_angles", "NominalForces", "nominal_force_samples", "wall_normal_force_N",
           "support_force_per_position", "resolve_discs", "prepare_inputs", "GENERATING_FORCES",
           "check_generating_force", "check_steps"]

TWO_PI = 2.0 * math.pi

#: Choices of the force that generates the surface (static and EPM models).
GENERATING_FORCES = {
    "generation": "normal force on the tool when the flute generates the point (D.2 Eq 5: F_y[phi(t_m)])",
    "peak": "largest normal force on the tool over a tooth period (thesis Fig 4.2/4.3: envelope of the "
            "per-sample SLE = (Fc - Fs)/k of the Simulink model, App. B.3)",
}


def check_generating_force(value: str) -> str:
    if value not in GENERATING_FORCES:
        raise InvalidParameterError(
            f"generating_force must be one of {', '.join(repr(k) for k in GENERATING_FORCES)}, got {value!r}")
    return value


def check_steps(steps_per_tooth) -> int:
    if isinstance(steps_per_tooth, bool) or not isinstance(steps_per_tooth, (int, np.integer)) \
            or steps_per_tooth < 8:
        raise InvalidParameterError(f"steps_per_tooth must be an integer >= 8, got {steps_per_tooth!r}")
    return int(steps_per_tooth)


def check_down_milling(tool: Tool, cut: Cut) -> None:
    """The peripheral SLE models cover down milling (the thesis's and D.2's cuts)."""
    cut.check_tool(tool)
    if cut.milling != "down":
        raise InvalidParameterError(
            f"Cut.milling: the peripheral SLE models are implemented for down milling (the thesis and "
            f"D.2 cuts), got {cut.milling!r}")


def generation_height_mm(cut: Cut, y_mm: float) -> float:
    """Height above the tool tip of the disc that cuts the point at Yw = y_mm. [mm]

    Raises
    ------
    OutOfDomainError
        The point lies outside the axial engagement Yw in [-a, 0].
    """
    z = cut.axial_depth_mm + float(y_mm)
    if not -1e-9 <= z <= cut.axial_depth_mm + 1e-9:
        raise OutOfDomainError(
            f"y_mm = {y_mm:g} mm is outside the cut: an axial depth of {cut.axial_depth_mm:g} mm machines "
            f"Yw = 0 .. {-cut.axial_depth_mm:g} mm (tool tip at the bottom of the cut)")
    return min(max(z, 0.0), cut.axial_depth_mm)


def generation_angles_rad(tool: Tool, height_mm: float) -> np.ndarray:
    """Rotation angle at which each flute generates the point at ``height_mm``. [rad]"""
    lag = 2.0 * math.tan(math.radians(tool.helix_deg)) * height_mm / tool.diameter_mm
    return np.mod(math.pi - tool.flute_angles_rad() + lag, TWO_PI)


def period_angles_rad(tool: Tool, start_rad: float, steps_per_tooth: int) -> np.ndarray:
    """Rotation angles covering one force period, starting at ``start_rad``. [rad]"""
    period = force_period_rad(tool)
    n = int(steps_per_tooth) * int(round(period / (TWO_PI / tool.flutes)))
    return start_rad + np.arange(n) * (period / n)


def sample_angles(case: SLECase, steps_per_tooth: int):
    """The rotation samples every peripheral model evaluates.

    Returns
    -------
    height_mm : float
        Height above the tool tip of the disc that cuts the line ``case.y_mm``. [mm]
    generation_rad : ndarray, shape (flutes,)
        Rotation angle at which each flute generates that line. [rad]
    period_rad : ndarray
        One force period sampled from the first generation angle on. [rad]
    """
    height = generation_height_mm(case.cut, case.y_mm)
    angles = generation_angles_rad(case.tool, height)
    return height, angles, period_angles_rad(case.tool, angles[0], steps_per_tooth)


@dataclass(frozen=True, slots=True)
class NominalForces:
    """Normal force on the tool at the nominal radial depth (no wall deflection)."""

    height_mm: float             #: generating disc above the tool tip [mm]
    generation_rad: np.ndarray   #: generation angle of each flute [rad]
    period_rad: np.ndarray       #: one force period from generation_rad[0] on [rad]
    at_generation_N: np.ndarray  #: force when each flute generates the point [N]
    over_period_N: np.ndarray    #: force at period_rad [N]


def nominal_force_samples(case: SLECase, *, n_discs: int, steps_per_tooth: int) -> NominalForces:
    """Normal force at the nominal depth at the generation instants and over one period (one force-model call)."""
    height, angles, period = sample_angles(case, steps_per_tooth)
    forces = wall_normal_force_N(case, np.concatenate([angles, period]), case.cut.radial_depth_mm, n_discs=n_discs)
    return NominalForces(height_mm=height, generation_rad=angles, period_rad=period,
                         at_generation_N=forces[:angles.size], over_period_N=forces[angles.size:])


def prepare_inputs(model: str, case: SLECase, support_force_N):
    """Checks every peripheral model starts with, in one place.

    The inputs the registry says ``model`` requires must be in ``case``, the
    cut must be down milling, and the support force becomes one value per
    position.

    Returns
    -------
    support_force_N : ndarray
        One value per position. [N]
    """
    if not isinstance(case, SLECase):
        raise InvalidParameterError(f"model {model!r}: case must be a sle_models.SLECase, got {type(case).__name__}")
    check_required(model, **{need: getattr(case, need) for need in sle_model_spec(model).requires})
    check_down_milling(case.tool, case.cut)
    return support_force_per_position(support_force_N, case.x_mm.size)


def resolve_discs(case: SLECase, n_discs) -> int:
    """Axial discs of the force model: ``n_discs``, or 0.1 mm thick over the cut if None. [-]"""
    if n_discs is None:
        return case.scenario.disc_count()
    if isinstance(n_discs, bool) or not isinstance(n_discs, (int, np.integer)) or n_discs < 1:
        raise InvalidParameterError(f"n_discs must be an integer >= 1, got {n_discs!r}")
    return int(n_discs)


def wall_normal_force_N(case: SLECase, phi_rad, radial_depth_mm, *, n_discs: int) -> np.ndarray:
    """Normal cutting force on the tool, tool Y, at rotation angles ``phi_rad``. [N]

    In down milling the wall lies on the tool's -Y side, so Fy > 0 on the tool
    is the force pushing the wall away from it (thesis §3.2.3.1). The radial
    depth may be an array (time-varying depth of EPM), broadcast against ``phi_rad``.
    """
    return case.scenario.force_N(phi_rad, radial_depth_mm, depth_kind="radial", component="Fy", n_discs=n_discs)


def support_force_per_position(support_force_N, n_positions: int) -> np.ndarray:
    """A constant support force or a profile Fs(x), one value per position. [N]

    Raises
    ------
    InvalidParameterError
        Negative or non-finite values (the robot can only push), or a profile
        whose length is not the number of positions.
    """
    fs = np.array(support_force_N, dtype=float)
    if fs.ndim == 0:
        fs = np.full(n_positions, float(fs))
    fs = fs.reshape(-1)
    if fs.size != n_positions:
        raise InvalidParameterError(
            f"support_force_N: a profile needs one value per position ({n_positions}), got {fs.size}")
    if not np.all(np.isfinite(fs)):
        raise InvalidParameterError("support_force_N must be finite [N]")
    if np.any(fs < 0):
        raise InvalidParameterError(
            f"support_force_N must be >= 0 N (the robot pushes on the back face), got {fs[fs < 0][0]:g}")
    fs.flags.writeable = False
    return fs
