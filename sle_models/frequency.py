"""Frequency-domain model of paper D.2 §2.2 (thesis Eq 5.4-5.6).

The force on the wall, Fw(phi) = Fc(phi) - Fs (D.2 Eq 6, written here with
Fc > 0 pushing the wall away), is periodic with the tooth period. Its Fourier
series times the wall's FRF gives the steady vibration (Eq 7-8), read at the
instant t_m the flute generates the point (Eq 9)::

    SLE(x) = sum_k H_x(k w) F_k exp(i k w t_m)  -  Fs H_x(0)

H_x is the direct receptance of the wall at (x, y), normal to it, in mm/N;
F_k are the complex Fourier coefficients of the nominal-depth force
(no coupling with the deflection, as in D.2). The series is evaluated
exactly at t_m as a trigonometric polynomial; the sample grid starts at the
generation instant, so with a frequency-independent H = 1/k the model
returns the static model's (Fc(t_m) - Fs)/k to rounding.

Generating force: the whole periodic force history acts (that is the point
of the model); the surface is the displacement at t_m. ``cutting_force_N``
reports Fc(t_m), the force the static model would use.

With the support head given (``support``, a :class:`stiffness.contact.SupportCoupling`) the
harmonics k >= 1 go through the supported wall's receptance H / (1 + z H), z the contact in
series with the robot (issue 18); without it, as in D.2, the support force enters only the
zero-frequency term, through the FRF's
static limit H_x(0). D.2 identified that limit from tap tests, which is why
its frequency and hybrid models differ; with an FRF scaled so that H_x(0) =
1/k(x) (what :func:`sle_models.frfs.wall_frfs` builds from the FE models) the
frequency-domain and hybrid models coincide exactly.
"""

from __future__ import annotations

import math

import numpy as np

from sle_models._common import (check_steps, force_period_rad, nominal_force_samples, prepare_inputs,
                                resolve_discs)
from sle_models._registry import register_sle_model
from sle_models.frfs import frf_modes, frfs_per_position, receptance_matrix
from sle_models.prediction import SLECase, SLEPrediction
from thinwall_base.errors import InvalidParameterError
from thinwall_base.units import RPM_TO_RAD_PER_S

__all__ = ["frequency", "dynamic_cutting_deflection", "periodic_response_mm", "sle_at_speeds"]

_GENERATING = ("periodic cutting force through the wall's FRF, displacement read when the flute "
               "generates the point (D.2 Eq 7-9); cutting_force_N is Fc at that instant")


def periodic_response_mm(force_N: np.ndarray, receptance_mm_per_N: np.ndarray, times_s: np.ndarray,
                         period_s: float) -> np.ndarray:
    """Steady response to a periodic force sampled uniformly over one period.

    Parameters
    ----------
    force_N : ndarray, shape (S,)
        Force samples at t = n period / S, n = 0..S-1. [N]
    receptance_mm_per_N : ndarray, shape (P, S // 2 + 1)
        H at the harmonics f_k = k / period, k = 0..S//2, for P positions. [mm/N]
    times_s : ndarray, shape (T,)
        Instants at which to read the response. [s]
    period_s : float
        The period. [s]

    Returns
    -------
    ndarray, shape (P, T)
        Displacement in the direction of the force. [mm]
    """
    s = force_N.size
    spectrum = np.fft.rfft(force_N) / s
    weights = np.full(spectrum.size, 2.0)
    weights[0] = 1.0
    if s % 2 == 0:
        weights[-1] = 1.0  # the Nyquist term appears once
    k = np.arange(spectrum.size)
    phase = np.exp(2j * math.pi * k[None, :] * np.asarray(times_s, dtype=float)[:, None] / period_s)
    # sum over harmonics of w_k Re(H_k F_k e^{i k w t})
    terms = receptance_mm_per_N * (weights * spectrum)[None, :]
    return np.real(terms @ phase.T)


def dynamic_cutting_deflection(case: SLECase, *, n_discs, steps_per_tooth, support=None):
    """Displacement from the cutting force alone at the generation instant, per position.

    Parameters
    ----------
    case : SLECase
        Inputs, with ``frf`` set (one FRF for all positions or one per position). [-]
    n_discs, steps_per_tooth : int or None
        Force-model discretisation (validated here; None discs = 0.1 mm thick). [-]
    support : stiffness.contact.SupportCoupling or None
        The support head at the cutting point: the harmonics go through the coupled receptance
        H / (1 + z H), the mean force through z(0) (0 under force control). [-]

    Returns
    -------
    frfs : tuple of ModalFRF
        The FRF used at each position. [-]
    deflection_mm : ndarray, shape (P,)
        Deepest (smallest) displacement over the flutes' generation instants. [mm]
    force_at_generation_N : ndarray, shape (P,)
        Nominal-depth normal force at that instant. [N]
    peak_N : float
        Largest nominal-depth normal force over the period. [N]
    receptance : ndarray, shape (P, harmonics)
        H at the harmonics used, the support coupled in if given. [mm/N]
    frequencies_Hz : ndarray
        The harmonics. [Hz]
    """
    frfs = frfs_per_position(case.frf, case.x_mm.size)
    forces = nominal_force_samples(case, n_discs=resolve_discs(case, n_discs),
                                   steps_per_tooth=check_steps(steps_per_tooth))
    angles = forces.generation_rad
    omega = case.cut.rpm * RPM_TO_RAD_PER_S
    period_rad = force_period_rad(case.tool)
    period_s = period_rad / omega
    times = np.mod(angles - angles[0], period_rad) / omega
    freqs = np.arange(forces.period_rad.size // 2 + 1) / period_s
    H = receptance_matrix(frfs, freqs)
    if support is not None and support.present:
        H = support.couple(H, freqs[None, :])
    response = periodic_response_mm(forces.over_period_N, H, times, period_s)
    pick = np.argmin(response, axis=1)
    rows = np.arange(response.shape[0])
    return frfs, response[rows, pick], forces.at_generation_N[pick], float(np.max(forces.over_period_N)), H, freqs


@register_sle_model("frequency", requires=("frf",))
def frequency(case: SLECase, support_force_N=0.0, *, n_discs: int | None = None,
              steps_per_tooth: int = 360, support=None) -> SLEPrediction:
    """Frequency-domain model: the periodic force Fc - Fs through the FRF, read at t_m (D.2 Eq 6-9).

    The FRF (``case.frf``: the direct receptance normal to the wall, one for
    all positions or one per position) carries the support force by its static limit.
    With ``support`` (the head's contact, :class:`stiffness.contact.SupportCoupling`) the
    cutting force's harmonics go through the supported wall's receptance H / (1 + z H) and its
    mean through z(0): the support force Fs acts through the unsupported H(0) in both control
    modes (force control: Fs is the mean contact force; position control: the preload before the
    cut, and the head's spring then also carries part of the mean cutting force).

    Parameters
    ----------
    case : SLECase
        Tool, cut (peripheral down milling), coefficients, positions, line and the inputs the model requires.
    support_force_N : float or array_like
        Support force, constant or one value per position (>= 0). [N]
    n_discs : int, optional
        Axial discs (default 0.1 mm thick). [-]
    steps_per_tooth : int
        Samples per tooth period of the force history (harmonics up to half that). [-]
    support : stiffness.contact.SupportCoupling or None
        The support head coupled at each position (None: the support enters only as its force,
        as in D.2). [-]

    Returns
    -------
    SLEPrediction
        ``stiffness_N_per_mm`` = 1/H(0), ``support_deflection_mm`` = Fs H(0),
        ``info["frf_modes"]`` the modal parameters used at each position.
    """
    fs = prepare_inputs("frequency", case, support_force_N)
    frfs, cutting, force, peak, H, freqs = dynamic_cutting_deflection(case, n_discs=n_discs,
                                                                      steps_per_tooth=steps_per_tooth, support=support)
    # the support force acts through the unsupported wall's static compliance (module docstring)
    static_compliance = np.real(receptance_matrix(frfs, freqs[:1])[:, 0]) if support is not None else np.real(H[:, 0])
    if np.any(static_compliance <= 0):
        raise InvalidParameterError("frf: the static limit H(0) must be > 0 mm/N at every position")
    cut, tool = case.cut, case.tool
    return SLEPrediction.from_deflections(
        case, "frequency", fs, cutting_deflection_mm=cutting, support_deflection_mm=fs * static_compliance,
        cutting_force_N=force, peak_cutting_force_N=np.full(case.x_mm.size, peak),
        stiffness_N_per_mm=1.0 / static_compliance, generating_force=_GENERATING,
        info={"frf_modes": frf_modes(frfs), "harmonics_Hz_max": float(freqs[-1]),
              "support_coupling": None if support is None else support.as_dict(),
              "tooth_frequency_Hz": float(cut.rpm * RPM_TO_RAD_PER_S * tool.flutes / (2.0 * math.pi)),
              # displacement at t_m over the static one of the same force (nan where that force is 0)
              "dynamic_amplification": np.divide(cutting, force * static_compliance,
                                                 out=np.full(cutting.shape, np.nan),
                                                 where=force * static_compliance != 0).tolist()})


def sle_at_speeds(scenario, frf, rpm, *, depth_mm: float, x_mm: float, y_mm: float, support_force_N: float = 0.0,
                  radial_depth_mm: float | None = None, milling: str | None = None, support=None) -> np.ndarray:
    """The frequency-domain SLE at one point of the wall for each spindle speed: the SLE lobes. [mm]

    The same cut as ``scenario`` (tool, feed, coefficients) at axial depth ``depth_mm`` (and
    ``radial_depth_mm``/``milling`` if given), one prediction per speed. ``frf`` is the unsupported
    wall's direct receptance at (x_mm, y_mm). The support enters as its force through the static
    limit and, with ``support`` (:class:`stiffness.contact.SupportCoupling`), as the head's contact
    through the coupled FRF at the tooth-passing harmonics (:func:`frequency`).

    Returns
    -------
    ndarray, shape (len(rpm),)
        SLE at the point, workpiece frame (> 0: material left). [mm]
    """
    import dataclasses

    from forcecoef.model import Cut

    rpm = np.atleast_1d(np.asarray(rpm, dtype=float))
    base = scenario.cut
    radial = base.radial_depth_mm if radial_depth_mm is None else float(radial_depth_mm)
    out = np.empty(rpm.size)
    for i, speed in enumerate(rpm):  # the model takes one speed (about 1 ms each)
        cut = Cut(feed_mm_per_tooth=base.feed_mm_per_tooth, axial_depth_mm=float(depth_mm), radial_depth_mm=radial,
                  rpm=float(speed), milling=base.milling if milling is None else milling)
        case = SLECase(scenario=dataclasses.replace(scenario, cut=cut), x_mm=[float(x_mm)], frf=frf, y_mm=float(y_mm))
        out[i] = frequency(case, support_force_N, support=support).sle_mm[0]
    return out
