"""Synthetic dynamometer recordings from the force model, with measurement effects.

Used to make the shipped example recordings (``scripts/make_example_recordings.py``)
and by the tests that simulate, then fit. Nothing here is measured.

A recording is a straight pass: air cutting, the entry into the workpiece,
steady cutting, the exit, air cutting. Entry and exit follow the tool
geometry, not an arbitrary ramp: with the tool centre at ``x_c`` on the feed
axis and the workpiece between ``x = 0`` and ``x = L``, a flute at immersion
angle phi (tool frame: position ``R sin(phi)`` ahead of the centre) cuts only
where ``0 < x_c + R sin(phi) < L``. Every engaged arc ``[a, b]`` inside
``[0, pi]`` is the difference of two up-milling arcs ``[0, b]`` and ``[0, a]``
(radial depth ``R (1 - cos(phi))``), so the whole pass is
:func:`forcecoef.model.cutting_forces` evaluated with time-varying radial
depths, with runout and helix handled by the model as usual.
"""

from __future__ import annotations

import math

import numpy as np

from forcecoef.axes import DEFAULT_DYNO_AXES, DynoAxes
from forcecoef.io import Recording
from forcecoef.model import Cut, CuttingCoefficients, Tool, cutting_forces, immersion_angles
from thinwall_base.errors import InvalidParameterError
from thinwall_base.units import RPM_TO_RAD_PER_S

__all__ = ["simulate_recording", "pass_duration_s"]


def _arc_sines(tool: Tool, cut: Cut):
    start, stop = (float(v) for v in immersion_angles(cut.radial_depth_mm, tool.diameter_mm,
                                                        cut.milling))
    sines = [math.sin(start), math.sin(stop)]
    if start < math.pi / 2 < stop:
        sines.append(1.0)
    return start, stop, max(sines), min(sines)


def pass_duration_s(tool: Tool, cut: Cut, *, steady_revolutions: float, air_s: float = 0.0,
                    transients: bool = True) -> float:
    """Length of a simulated pass: air, entry, steady revolutions, exit, air. [s]"""
    period = 60.0 / cut.rpm
    duration = steady_revolutions * period + 2 * air_s
    if transients:
        _, _, high, low = _arc_sines(tool, cut)
        duration += 2 * tool.radius_mm * (high - low) / cut.feed_speed_mm_per_s(tool)
    return duration


def simulate_recording(tool: Tool, cut: Cut, coefficients: CuttingCoefficients, *,
                       sample_rate_Hz: float, steady_revolutions: float, air_s: float = 0.0,
                       transients: bool = True, dyno_axes: DynoAxes = DEFAULT_DYNO_AXES,
                       noise_N: float = 0.0, offset_N=(0.0, 0.0, 0.0),
                       drift_N_per_s=(0.0, 0.0, 0.0), start_s: float = 0.0,
                       start_angle_deg: float = 0.0, decimals: int | None = None,
                       rng: np.random.Generator | None = None,
                       channels: tuple[str, str, str] = ("Fx", "Fy", "Fz"),
                       source: str = "<simulated>", n_discs: int | None = None) -> Recording:
    """Simulate what a table dynamometer records during one straight pass.

    Parameters
    ----------
    tool, cut, coefficients
        Model inputs (runout: ``tool.runout_mm``).
    sample_rate_Hz : float
        Sampling rate. [Hz]
    steady_revolutions : float
        Revolutions of steady cutting between entry and exit. [rev]
    air_s : float
        Air cutting before the entry and after the exit. [s]
    transients : bool
        Simulate the entry into and exit from the workpiece (else the
        recording is steady cutting, plus air at zero force).
    dyno_axes : DynoAxes
        How the dynamometer channels relate to the force on the tool
        (the channels are ``dyno_axes.to_dyno(F_tool)``). [-]
    noise_N : float
        Standard deviation of white sensor noise on each channel. [N]
    offset_N : sequence of 3 float
        Zero offset of each channel. [N]
    drift_N_per_s : sequence of 3 float
        Linear drift of each channel from ``start_s``. [N/s]
    start_s : float
        Absolute time of the first sample. [s]
    start_angle_deg : float
        Spindle angle at the first sample. [deg]
    decimals : int, optional
        Round the channels to this many decimals (as a file would). [-]
    rng : numpy.random.Generator, optional
        Source of the noise (needed when ``noise_N > 0``).
    channels, source
        Names of the channels and label of the recording.
    n_discs : int, optional
        Axial discs of the model.
    """
    cut.check_tool(tool)
    if not (math.isfinite(sample_rate_Hz) and sample_rate_Hz > 0):
        raise InvalidParameterError(f"sample_rate_Hz must be > 0 Hz, got {sample_rate_Hz!r}")
    if not (math.isfinite(steady_revolutions) and steady_revolutions >= 0):
        raise InvalidParameterError(f"steady_revolutions must be >= 0, got {steady_revolutions!r}")
    if not (math.isfinite(air_s) and air_s >= 0):
        raise InvalidParameterError(f"air_s must be >= 0 s, got {air_s!r}")
    if noise_N < 0 or (noise_N > 0 and rng is None):
        raise InvalidParameterError("noise_N must be >= 0 N and needs rng when > 0")
    duration = pass_duration_s(tool, cut, steady_revolutions=steady_revolutions, air_s=air_s,
                               transients=transients)
    n = int(math.floor(duration * sample_rate_Hz)) + 1
    elapsed = np.arange(n) / sample_rate_Hz
    omega = cut.rpm * RPM_TO_RAD_PER_S
    phi = math.radians(start_angle_deg) + omega * elapsed
    radius = tool.radius_mm
    start, stop, high, low = _arc_sines(tool, cut)
    speed = cut.feed_speed_mm_per_s(tool)
    if transients:
        steady_travel = steady_revolutions * (60.0 / cut.rpm) * speed
        length = steady_travel + radius * (high - low)          # workpiece length
        x_c = -radius * high + speed * (elapsed - air_s)          # tool centre
        phi_in = np.arcsin(np.clip(-x_c / radius, 0.0, 1.0))
        phi_out = np.arcsin(np.clip((length - x_c) / radius, 0.0, 1.0))
    else:
        inside = (elapsed >= air_s) & (elapsed <= duration - air_s)
        phi_in = np.where(inside, 0.0, math.pi / 2)
        phi_out = np.full(n, math.pi / 2)
    lo = np.maximum(start, phi_in)
    hi = np.minimum(stop, math.pi - phi_in)
    hi = np.maximum(hi, lo)
    # the exit splits the arc at [0, phi_out] and [pi - phi_out, pi]
    a_hi = np.clip(phi_out, lo, hi)
    b_lo = np.clip(np.maximum(math.pi - phi_out, a_hi), lo, hi)
    total = np.zeros((3, n))
    for arc_lo, arc_hi in ((lo, a_hi), (b_lo, hi)):
        for bound, sign in ((arc_hi, 1.0), (arc_lo, -1.0)):
            depth = radius * (1.0 - np.cos(bound))
            fx, fy, fz, _ = cutting_forces(
                phi, tool=tool, coefficients=coefficients, feed_mm_per_tooth=cut.feed_mm_per_tooth,
                axial_depth_mm=cut.axial_depth_mm, radial_depth_mm=depth, milling="up",
                n_discs=n_discs)
            total += sign * np.stack([fx, fy, fz])
    forces = dyno_axes.to_dyno(total.T)
    forces = forces + np.asarray(offset_N, dtype=float) + np.outer(elapsed, drift_N_per_s)
    if noise_N > 0:
        forces = forces + rng.normal(0.0, noise_N, size=forces.shape)
    if decimals is not None:
        forces = np.round(forces, decimals)
    return Recording(time_s=start_s + elapsed, forces_N=forces, channels=channels, source=source)
