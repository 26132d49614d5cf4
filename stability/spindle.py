"""The spindle's power and torque limits on the lobe chart, the chatter frequency, and the recommended cut.

Mean cutting torque of the linear edge-force model (thesis Eq 3.1-3.6): each
engaged flute carries the tangential force a (Ktc c sin(phi) + Kte) per unit
depth; over a tooth period the flutes' mean sum is (N / 2 pi) times its
integral over the engagement arc, so::

    T / a = (D / 2) (N / 2 pi) [Ktc c (cos phi_st - cos phi_ex) + Kte (phi_ex - phi_st)]     [N m / mm]
    P / a = (T / a) omega                                                                   [W / mm]

(the helix shifts the discs' arcs but not their mean). The spindle allows the
depth ``min(T_max / (T/a), P_max / (P/a))`` at each speed: a torque plateau
at low speed, a hyperbola in the speed above the corner speed P_max / T_max.
"""

from __future__ import annotations

import math

import numpy as np

from thinwall_base.errors import InvalidParameterError

__all__ = ["torque_per_depth_Nm_per_mm", "spindle_depth_limit_mm", "chatter_frequency_Hz", "recommend_cut"]


def torque_per_depth_Nm_per_mm(process, feed_mm_per_tooth: float, kte_N_per_mm: float) -> float:
    """Mean cutting torque per mm of axial depth. [N m / mm]"""
    if process.diameter_mm is None:
        raise InvalidParameterError("the cutting torque needs the tool diameter (CuttingProcess.diameter_mm)")
    if not (feed_mm_per_tooth > 0 and kte_N_per_mm >= 0):
        raise InvalidParameterError(f"the cutting torque needs a feed > 0 mm/tooth and Kte >= 0 N/mm, got "
                                    f"{feed_mm_per_tooth!r}, {kte_N_per_mm!r}")
    start, exit_ = process.engagement_rad
    per_tooth = (process.ktc_N_per_mm2 * feed_mm_per_tooth * (math.cos(start) - math.cos(exit_))
                 + kte_N_per_mm * (exit_ - start))  # [N/mm] summed over one flute's arc, per rad
    force = process.flutes * per_tooth / (2.0 * math.pi)  # mean tangential force per mm depth [N/mm]
    return force * 0.5 * float(process.diameter_mm) * 1e-3


def spindle_depth_limit_mm(rpm, torque_per_depth: float, *, power_kW: float | None = None,
                           torque_Nm: float | None = None) -> np.ndarray:
    """Deepest cut the spindle drives at each speed (inf where neither limit is given). [mm]"""
    rpm = np.asarray(rpm, dtype=float)
    limit = np.full(rpm.shape, np.inf)
    for name, value in (("spindle power", power_kW), ("spindle torque", torque_Nm)):
        if value is not None and not (math.isfinite(value) and value > 0):
            raise InvalidParameterError(f"{name} must be finite and > 0, got {value!r}")
    if torque_per_depth <= 0:
        return limit
    if torque_Nm is not None:
        limit = np.minimum(limit, torque_Nm / torque_per_depth)
    if power_kW is not None:
        omega = 2.0 * math.pi * rpm / 60.0
        limit = np.minimum(limit, 1e3 * power_kW / (torque_per_depth * omega))
    return limit


def chatter_frequency_Hz(process, rpm, multiplier, reference_Hz) -> np.ndarray:
    """Chatter frequency at the limit from the critical Floquet multiplier. [Hz]

    A multiplier mu = |mu| e^{i theta} stands for the frequencies f_tooth (k +- theta / 2 pi), k
    integer; the one nearest ``reference_Hz`` (the zero-order chatter frequency, or the dominant
    mode) is taken. nan where the multiplier is unknown.
    """
    rpm = np.asarray(rpm, dtype=float)
    mu = np.asarray(multiplier, dtype=complex)
    ref = np.broadcast_to(np.asarray(reference_Hz, dtype=float), rpm.shape)
    tooth = process.flutes * rpm / 60.0
    theta = np.abs(np.angle(mu)) / (2.0 * math.pi)  # in [0, 1/2]
    k = np.floor(ref / tooth)[..., None] + np.array([-1, 0, 1, 2])
    cand = np.concatenate([(k + theta[..., None]) * tooth[..., None], (k - theta[..., None]) * tooth[..., None]],
                          axis=-1)
    cand = np.where(cand > 0, cand, np.inf)
    best = np.take_along_axis(cand, np.argmin(np.abs(cand - ref[..., None]), axis=-1)[..., None], axis=-1)[..., 0]
    return np.where(np.isfinite(mu) & np.isfinite(ref), best, np.nan)


def recommend_cut(rpm, depth_limit_mm, *, spindle_limit_mm=None, plausible_depth_mm: float = math.inf,
                  margin: float = 0.1, sle_ok=None, depth_top_mm: float = math.inf) -> dict | None:
    """The deepest cut that is stable (with ``margin``), within the spindle and within the tolerance.

    Parameters
    ----------
    rpm, depth_limit_mm : array_like (S,)
        Speeds and limiting depths (inf: no limit found up to the depth grid's top ``depth_top_mm``;
        deeper was not tested, so such speeds are bounded by that top, "depth grid"). [rpm], [mm]
    spindle_limit_mm : array_like (S,) or None
        The spindle's depth limit. [mm]
    plausible_depth_mm : float
        Deepest cut the part allows (its wall height). [mm]
    margin : float
        Fraction kept below the stability limit. [-]
    sle_ok : callable or None
        ``sle_ok(depth_mm (S,)) -> (S,) bool``: the form error at those depths is within tolerance;
        the recommended depth is then lowered, in 5 % steps of itself, until it holds. [-]

    Returns
    -------
    dict or None
        ``rpm``, ``depth_mm``, ``limited_by`` ("stability", "spindle", "part", "depth grid" (raise the
        grid's top), "tolerance"); None if no speed allows a cut.
    """
    if not 0 <= margin < 1:
        raise InvalidParameterError(f"stability margin must lie in [0, 1), got {margin!r}")
    rpm = np.asarray(rpm, dtype=float)
    limit = np.asarray(depth_limit_mm, dtype=float)
    stab = np.where(np.isfinite(limit), (1.0 - margin) * limit, np.where(np.isinf(limit), np.inf, 0.0))
    spindle = np.full(rpm.shape, np.inf) if spindle_limit_mm is None else np.asarray(spindle_limit_mm, dtype=float)
    part = np.full(rpm.shape, float(plausible_depth_mm))
    grid = np.where(np.isinf(limit), float(depth_top_mm), np.inf)
    bounds = np.stack([stab, spindle, part, grid])
    names = np.array(["stability", "spindle", "part", "depth grid"])
    depth = bounds.min(axis=0)
    why = names[np.argmin(bounds, axis=0)]
    if sle_ok is not None:
        for _ in range(60):  # 0.95^60 = 5 %: below that the speed offers nothing
            bad = (depth > 0) & np.isfinite(depth) & ~np.asarray(sle_ok(np.where(np.isfinite(depth), depth, 0.0)))
            if not np.any(bad):
                break
            depth = np.where(bad, 0.95 * depth, depth)
            why = np.where(bad, "tolerance", why)
        else:
            depth = np.where(bad, 0.0, depth)
    depth = np.where(np.isfinite(depth), depth, 0.0)
    if not np.any(depth > 0):
        return None
    best = depth.max()
    i = int(np.flatnonzero(depth >= best * (1 - 1e-9))[-1])  # ties: the fastest speed removes most
    return {"rpm": float(rpm[i]), "depth_mm": float(depth[i]), "limited_by": str(why[i])}
