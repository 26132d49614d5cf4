"""Stability lobes of one point of the wall by either method, as records.

``stability_lobes(process, dynamics, rpm, method="zoa"|"sdm")`` returns the
limiting axial depth over all lobes at each spindle speed, the kind of
instability where the method knows it, and warnings that name what makes a
result doubtful.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from stability import zoa
from thinwall_base.errors import InvalidParameterError

__all__ = ["METHODS", "StabilityLobes", "stability_lobes"]

METHODS = ("zoa", "sdm")
#: Default top of the sdm depth grid, as a multiple of the lowest zero-order limit. [-]
DEPTH_MAX_FACTOR = 10.0


@dataclass(frozen=True, slots=True)
class StabilityLobes:
    """Limiting depth against spindle speed.

    Attributes: ``rpm`` [rpm], ``depth_limit_mm`` [mm] (inf: stable up to ``depth_max_mm``; nan: no
    lobe), ``kind`` ('hopf', 'flip', 'fold', 'none'), ``method``, ``warnings``, ``curves`` (zoa: the
    lobes as (rpm, depth) arrays), ``depth_max_mm`` (sdm grid top), ``steps`` (sdm).
    """

    rpm: np.ndarray
    depth_limit_mm: np.ndarray
    kind: np.ndarray
    method: str
    warnings: list = field(default_factory=list)
    curves: list = field(default_factory=list)
    depth_max_mm: float = math.inf
    steps: int = 0
    #: chatter frequency at the limit (zoa: its own; sdm: from the critical multiplier, the member of its
    #: family nearest the zero-order one), nan where unknown. [Hz]
    chatter_frequency_Hz: np.ndarray | None = None
    steps_used: np.ndarray | None = None
    islands_found: int = 0
    unconverged_rpm: np.ndarray | None = None

    def stable_at(self, depth_mm: float) -> np.ndarray:
        """True at each speed where ``depth_mm`` lies below the limit. [-]

        An infinite limit means stable up to the top of the sdm depth grid only: a depth above that
        top was not tested and counts as not stable (unknown is not stable).
        """
        d = self.depth_limit_mm
        return (np.isinf(d) & (depth_mm <= self.depth_max_mm)) | (np.isfinite(d) & (d > depth_mm))

    def records(self) -> list[dict]:
        """One record per speed: rpm, depth_limit_mm (None where unbounded or undefined), kind."""
        freq = self.chatter_frequency_Hz if self.chatter_frequency_Hz is not None else np.full(self.rpm.shape, np.nan)
        return [{"rpm": float(r), "depth_limit_mm": float(d) if np.isfinite(d) else None, "kind": str(k),
                 "chatter_frequency_Hz": float(f) if np.isfinite(f) and np.isfinite(d) else None}
                for r, d, k, f in zip(self.rpm, self.depth_limit_mm, self.kind, freq)]


def _check_rpm(rpm) -> np.ndarray:
    rpm = np.atleast_1d(np.asarray(rpm, dtype=float))
    if rpm.ndim != 1 or rpm.size == 0 or np.any(~np.isfinite(rpm)) or np.any(rpm <= 0):
        raise InvalidParameterError("spindle speeds must be a non-empty list of finite numbers > 0 rpm")
    return rpm


def stability_lobes(process, dynamics, rpm, *, method: str = "sdm", depth_max_mm: float | None = None,
                    n_depths: int = 200, steps: int | None = None, bisections: int = 12,
                    client=None, speeds_per_chunk: int | None = None,
                    axial_discs: int | None = None, refine: bool = True) -> StabilityLobes:
    """Limiting axial depth at each spindle speed.

    Parameters
    ----------
    process : CuttingProcess
        Flutes, engagement, Ktc, Krc. [-]
    dynamics : WallDynamics
        Modes at the cutting point, support included. [-]
    rpm : array_like
        Spindle speeds. [rpm]
    method : {"zoa", "sdm"}
        Zero-order analytical (Altintas–Budak) or discretization (Floquet) solution. [-]
    depth_max_mm : float or None
        sdm: top of the depth grid (default ``DEPTH_MAX_FACTOR`` x the lowest zero-order limit). [mm]
    n_depths, steps, bisections : int
        sdm: depth grid size, steps across the cut (None: :func:`stability.convergence.auto_steps`, from
        the highest significant mode and the time in the cut), bisections of the bracketing cell. [-]
    client : distributed.Client or None
        sdm: run the speeds in chunks on this Dask client (:func:`stability.sweep.sweep_envelope`);
        the result is identical to the serial one. [-]
    speeds_per_chunk : int or None
        sdm with ``client``: speeds per task (default ``stability.sweep.DEFAULT_SPEEDS_PER_CHUNK``). [-]
    axial_discs : int or None
        sdm: resolve the helix with this many axial discs (``stability.sdm_helix.HelixDiscs``; serial,
        ``client`` unused, the same grid, islands and step checks as straight flutes); None takes the
        helix as zero, with a warning. [-]
    refine : bool
        sdm: look for islands the depth grid stepped over and check every limit with twice the
        steps (:func:`stability.convergence.refine_envelope`); a limit that does not settle is warned. [-]

    Returns
    -------
    StabilityLobes
    """
    if method not in METHODS:
        raise InvalidParameterError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    rpm = _check_rpm(rpm)
    warnings = []
    helix = axial_discs is not None and process.helix_deg != 0 and method == "sdm"
    if process.helix_deg != 0 and not helix:
        # the wording of the default runs is kept (README transcripts); sdm resolves the helix with axial_discs
        warnings.append(f"helix {process.helix_deg:g} deg taken as 0 (straight flutes), as both methods assume")
    h0 = process.ktc_N_per_mm2 * process.directional_factor
    if h0 <= 0:
        warnings.append(f"the mean specific force is {h0:.3g} N/mm^2 (<= 0) for this immersion: the zero-order "
                        "solution then needs the wall's FRF above resonance and is a poor guide")
    zero = zoa.zoa_envelope(process, dynamics, rpm)
    if method == "zoa":
        depth = zero["depth_limit_mm"]
        kind = np.where(np.isfinite(depth), "hopf", "none")
        return StabilityLobes(rpm, depth, kind, method, warnings, zero["curves"],
                              chatter_frequency_Hz=zero["chatter_frequency_Hz"])
    if depth_max_mm is None:
        lowest = np.nanmin(zero["depth_limit_mm"]) if np.any(np.isfinite(zero["depth_limit_mm"])) else math.nan
        if not math.isfinite(lowest):
            raise InvalidParameterError("no zero-order lobe to scale the depth grid by; give depth_max_mm")
        depth_max_mm = DEPTH_MAX_FACTOR * float(lowest)
    from stability.convergence import auto_steps_per_speed, envelope_per_speed_steps, period_maps, refine_envelope

    per_speed = None
    if steps is None:
        # the helix's steps span the arc plus kappa a_max: more of them for the same time step
        per_speed = auto_steps_per_speed(process, dynamics, rpm, helix_depth_mm=depth_max_mm if helix else None)
        steps = int(per_speed.max())
    discs = int(axial_discs) if helix else None
    maps = period_maps(process, dynamics, axial_discs=discs, depth_max_mm=depth_max_mm)
    if client is not None and not helix:
        from stability.sweep import DEFAULT_SPEEDS_PER_CHUNK, sweep_envelope

        limit, kind, mu = sweep_envelope(process, dynamics, rpm, depth_max_mm, client=client, n_depths=n_depths,
                                         steps=steps, bisections=bisections,
                                         speeds_per_chunk=speeds_per_chunk or DEFAULT_SPEEDS_PER_CHUNK,
                                         return_multiplier=True)
        env = {"depth_limit_mm": limit, "kind": kind, "multiplier": mu}
        per_speed = None  # the chunks ran at the largest step count
    else:  # one grid, bisection and refinement for straight flutes and the helix (stability.sdm.envelope)
        per_speed = per_speed if per_speed is not None else np.full(rpm.size, steps)
        env = envelope_per_speed_steps(process, dynamics, rpm, depth_max_mm, per_speed, n_depths=n_depths,
                                       bisections=bisections, maps=maps)
    extra = {}
    if refine:
        got = refine_envelope(process, dynamics, rpm, env, steps=per_speed if per_speed is not None else steps,
                              depth_max_mm=depth_max_mm, n_depths=n_depths, bisections=bisections,
                              maps=maps)
        env = got
        warnings += got["warnings"]
        extra = {"steps_used": got["steps_used"], "islands_found": got["islands_found"],
                 "unconverged_rpm": rpm[got["unconverged"]]}
    open_top = int(np.sum(~np.isfinite(env["depth_limit_mm"])))
    if open_top:
        warnings.append(f"{open_top} speed(s) stable up to the top of the depth grid ({depth_max_mm:.4g} mm): "
                        "their limit is above it (raise depth_max_mm)")
    first_cell = env["depth_limit_mm"] < depth_max_mm / n_depths
    if np.any(first_cell):
        warnings.append(f"{int(first_cell.sum())} speed(s) unstable already in the first depth cell "
                        f"({depth_max_mm / n_depths:.3g} mm): refine the depth grid")
    freq = np.full(rpm.shape, np.nan)
    if "multiplier" in env:
        from stability.spindle import chatter_frequency_Hz

        reference = np.where(np.isfinite(zero["chatter_frequency_Hz"]), zero["chatter_frequency_Hz"],
                             dynamics.natural_frequency_Hz[np.argmax(dynamics.shape_at_cut**2
                                                                     / dynamics.natural_frequency_Hz**2)])
        freq = chatter_frequency_Hz(process, rpm, env["multiplier"], reference)
    return StabilityLobes(rpm, env["depth_limit_mm"], env["kind"], method, warnings,
                          depth_max_mm=float(depth_max_mm), steps=int(steps), chatter_frequency_Hz=freq, **extra)
