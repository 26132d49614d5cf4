"""Modal parameters fitted to a measured point receptance (tap test).

The model is the one :class:`~stiffness.frf.ModalFRF` evaluates (real modes,
viscous modal damping), plus residuals for the modes outside the band::

    H(f) = sum_r A_r / (1 - (f/f_r)^2 + 2 i zeta_r f/f_r) + R_u - R_l / f^2     [mm/N]

``A_r`` is the modal compliance (1/A_r the modal stiffness), ``R_u`` the upper
residual (modes above the band: a constant compliance) and ``R_l`` the lower
residual (modes below the band, mass-like) [mm Hz^2/N].

The fit separates the two kinds of parameter (variable projection): for given
poles (f_r, zeta_r) the A_r and residuals enter linearly and are solved by
linear least squares on the real and imaginary parts (an LSFD step); the
poles are refined by :func:`scipy.optimize.least_squares` from peak-picking
starts (peak of |H|, half-power bandwidth). The objective is the complex
residual over the band, so the reported fit error

    error = ||H_fit - H|| / ||H||        (2-norm over the band's points)

is what was minimised. Modes are added one at a time, each fit starting
from the previous one's poles: first at the resolved peaks of |H| (highest
first; a peak must stand ``prominence`` above its surroundings and its
half-power band span >= 3 frequency steps, so a noise spike is not a mode),
then, once the peaks are used up, where the smoothed misfit |H - H_fit| is
largest (two modes closer than their half-power bandwidth make one peak; the
misfit finds the second). With ``n_modes=None`` adding stops at ``max_modes``
or when one more mode lowers the error by less than ``tolerance`` (10 %), and
the count kept is the smallest whose error is within ``tolerance`` of the
best tried.

The fitted :attr:`ModalFit.modes` keeps the FRF's own static limit
H(0) = sum A_r + R_u; it is not forced to 1/k of a stiffness map (the lower
residual has no static limit and is left out of ``modes``, see
:attr:`ModalFit.lower_residual_mm_Hz2_per_N`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from stiffness._blas import blas_threads
from stiffness.frf import ModalFRF
from stiffness.frf_measured import MeasuredFRF
from thinwall_base.errors import FitError, InvalidParameterError

__all__ = ["ModalFit", "fit_modal", "peak_pick", "comparison_frame"]

_RESIDUALS = ("upper", "both", "none")
_ZETA_BOUNDS = (1e-5, 0.5)
#: A fitted damping ratio above this is not a clamped metal wall's (0.5-5 % typical): flagged. [-]
ZETA_PLAUSIBLE_MAX = 0.15
#: a relative fit error this small is exact (rounding): more modes cannot improve on it
_ERROR_FLOOR = 1e-6


@dataclass(frozen=True, slots=True)
class ModalFit:
    """Modal parameters fitted to one measured FRF.

    Attributes
    ----------
    modes : ModalFRF
        Fitted modes and upper residual at the tapped point (H(0) is the FRF's own). [Hz, -, mm/N]
    lower_residual_mm_Hz2_per_N : float
        R_l of the term -R_l/f^2 (0 unless fitted with ``residuals="both"``). [mm Hz^2/N]
    error : float
        Relative RMS of the complex residual over the band, ||H_fit - H|| / ||H||. [-]
    band_Hz : tuple of float
        Frequencies fitted (first, last). [Hz]
    n_points : int
        Points fitted.
    errors_by_count : dict
        Fit error for each mode count tried (automatic selection). [-]
    source : str
        The FRF's source.
    warnings : tuple of str
        Implausible results and their likely cause.
    """

    modes: ModalFRF
    lower_residual_mm_Hz2_per_N: float
    error: float
    band_Hz: tuple[float, float]
    n_points: int
    errors_by_count: dict = field(default_factory=dict)
    source: str = ""
    warnings: tuple[str, ...] = ()

    @property
    def n_modes(self) -> int:
        return int(self.modes.natural_frequency_Hz.size)

    @property
    def modal_stiffness_N_per_mm(self) -> np.ndarray:
        """1/A_r per mode (inf where A_r = 0). [N/mm]"""
        with np.errstate(divide="ignore"):
            return 1.0 / self.modes.modal_compliance_mm_per_N

    def receptance_mm_per_N(self, freq_Hz) -> np.ndarray:
        """The fitted H(f), lower residual included (f > 0 when it is nonzero). [mm/N]"""
        f = np.asarray(freq_Hz, dtype=float)
        h = self.modes.receptance_mm_per_N(f)
        if self.lower_residual_mm_Hz2_per_N != 0.0:
            h = h - self.lower_residual_mm_Hz2_per_N / (f * f)
        return h

    def to_frame(self):
        """One row per mode, units in the column names (pandas DataFrame)."""
        import pandas as pd

        m = self.modes
        return pd.DataFrame({
            "mode": np.arange(1, self.n_modes + 1),
            "natural_frequency_Hz": m.natural_frequency_Hz,
            "damping_ratio": m.damping_ratio,
            "modal_compliance_mm_per_N": m.modal_compliance_mm_per_N,
            "modal_stiffness_N_per_mm": self.modal_stiffness_N_per_mm,
        })

    def to_record(self) -> dict:
        """Summary for --json (units in the keys)."""
        return {"source": self.source, "n_modes": self.n_modes,
                "natural_frequency_Hz": self.modes.natural_frequency_Hz.tolist(),
                "damping_ratio": self.modes.damping_ratio.tolist(),
                "modal_compliance_mm_per_N": self.modes.modal_compliance_mm_per_N.tolist(),
                "upper_residual_mm_per_N": float(self.modes.residual_mm_per_N),
                "lower_residual_mm_Hz2_per_N": float(self.lower_residual_mm_Hz2_per_N),
                "static_compliance_mm_per_N": self.modes.static_compliance_mm_per_N,
                "fit_error": self.error, "band_Hz": list(self.band_Hz), "n_points": self.n_points,
                "x_mm": float(self.modes.x_mm), "y_mm": float(self.modes.y_mm)}

    def __repr__(self):
        m = self.modes
        modes = ", ".join(f"{f:.1f} Hz/{100 * z:.2f} %" for f, z in zip(m.natural_frequency_Hz, m.damping_ratio))
        return (f"ModalFit({self.n_modes} mode(s): {modes}; H(0) {m.static_compliance_mm_per_N:.3g} mm/N; "
                f"error {100 * self.error:.2f} % over {self.band_Hz[0]:g}-{self.band_Hz[1]:g} Hz)")


# --------------------------------------------------------------------------- starts

def _half_power_start(freq_Hz, mag, i, min_points):
    """(f_peak, zeta) from the half-power band around peak ``i``; None if it spans < ``min_points`` points."""
    level = mag[i] / np.sqrt(2.0)
    left = np.flatnonzero(mag[:i] < level)
    right = np.flatnonzero(mag[i:] < level)
    lo = left[-1] if left.size else None
    hi = i + right[0] if right.size else None
    if lo is None and hi is None:
        return None  # never falls 3 dB inside the band: not resolved
    lo = lo if lo is not None else max(0, 2 * i - hi)  # one side missing (band edge): mirror the other
    hi = hi if hi is not None else min(mag.size - 1, 2 * i - lo)
    if hi - lo < min_points:
        return None  # a spike of noise, or a mode the frequency resolution does not resolve
    zeta = (freq_Hz[hi] - freq_Hz[lo]) / (2.0 * freq_Hz[i])
    return float(freq_Hz[i]), float(np.clip(zeta, *_ZETA_BOUNDS))


def peak_pick(freq_Hz, receptance_mm_per_N, *, prominence: float = 1.5, min_points: int = 3):
    """Starting values from the resolved peaks of |H|.

    Parameters
    ----------
    freq_Hz, receptance_mm_per_N : ndarray
        The FRF. [Hz], [mm/N]
    prominence : float
        A peak must stand this factor above its surroundings in |H|. [-]
    min_points : int
        Its half-power band must span at least this many frequency steps
        (a narrower peak is noise or unresolved).

    Returns
    -------
    list of (natural_frequency_Hz, damping_ratio), highest |H| first
    """
    from scipy.signal import find_peaks  # scipy.signal takes ~1 s to import: only when fitting

    mag = np.abs(receptance_mm_per_N)
    peaks, _ = find_peaks(np.log(np.maximum(mag, np.finfo(float).tiny)), prominence=np.log(prominence))
    order = peaks[np.argsort(mag[peaks])[::-1]]  # strongest first: prominence only admits a peak
    starts = (_half_power_start(freq_Hz, mag, i, min_points) for i in order)
    return [st for st in starts if st is not None and st[0] > 0]


# --------------------------------------------------------------------------- fit

def _basis(freq_Hz, fn_Hz, zeta, residuals):
    """Columns of the linear part: one per mode, then the residual terms (complex)."""
    r = freq_Hz[:, None] / fn_Hz
    cols = [1.0 / (1.0 - r * r + 2j * zeta * r)]
    if residuals in ("upper", "both"):
        cols.append(np.ones((freq_Hz.size, 1), dtype=complex))
    if residuals == "both":
        cols.append((-1.0 / (freq_Hz * freq_Hz))[:, None].astype(complex))
    return np.hstack(cols)


def _linear_part(basis, h):
    """Real coefficients minimising |basis c - h| (real and imaginary parts stacked)."""
    a = np.vstack([basis.real, basis.imag])
    scale = np.linalg.norm(a, axis=0)
    scale[scale == 0] = 1.0
    c, *_ = np.linalg.lstsq(a / scale, np.r_[h.real, h.imag], rcond=None)
    return c / scale


def _fit_poles(freq_Hz, h, starts, residuals):
    """Refine (f_r, zeta_r) from ``starts``; return poles, linear coefficients, error, converged."""
    fn0 = np.array([s[0] for s in starts])
    z0 = np.array([s[1] for s in starts])
    norm = np.linalg.norm(h)
    lo_f, hi_f = 0.5 * freq_Hz[freq_Hz > 0][0], 1.5 * freq_Hz[-1]

    def unpack(p):
        n = fn0.size
        return np.exp(p[:n]), np.exp(p[n:])

    def residual(p):
        fn, z = unpack(p)
        b = _basis(freq_Hz, fn, z, residuals)
        d = b @ _linear_part(b, h) - h
        return np.r_[d.real, d.imag] / norm

    p0 = np.r_[np.log(np.clip(fn0, lo_f * 1.001, hi_f * 0.999)), np.log(np.clip(z0, *_ZETA_BOUNDS))]
    lower = np.r_[np.full(fn0.size, np.log(lo_f)), np.full(fn0.size, np.log(_ZETA_BOUNDS[0]))]
    upper = np.r_[np.full(fn0.size, np.log(hi_f)), np.full(fn0.size, np.log(_ZETA_BOUNDS[1]))]
    sol = least_squares(residual, np.clip(p0, lower, upper), bounds=(lower, upper), x_scale=1.0,
                        xtol=1e-10, ftol=1e-10, gtol=1e-10, max_nfev=100)
    fn, z = unpack(sol.x)
    coef = _linear_part(_basis(freq_Hz, fn, z, residuals), h)
    order = np.argsort(fn)
    n = fn.size
    lin = np.r_[coef[:n][order], coef[n:]]
    return fn[order], z[order], lin, float(np.linalg.norm(sol.fun)), bool(sol.status > 0)


def _residual_start(freq_Hz, h, fitted, residuals):
    """Start for one more mode: where the smoothed |H - H_fit| is largest (a mode the peaks missed)."""
    fn, z, lin = fitted[:3]
    misfit = np.abs(_basis(freq_Hz, fn, z, residuals) @ lin - h)
    smooth = np.convolve(misfit, np.ones(5) / 5.0, mode="same")  # a noise point is not a mode
    i = int(np.argmax(np.where(freq_Hz > 0, smooth, -np.inf)))
    return float(freq_Hz[i]), float(np.median(z))


#: Relative half-separations of the close pairs one fitted mode is split into (multi-start). [-]
_SPLITS = (0.015, 0.03)


def _extra_mode_starts(previous, misfit_start, peak_start=None):
    """Starts for one more mode: the next resolved peak, the misfit's maximum, the nearest fitted mode split.

    Two modes closer than their half-power bandwidth make one peak; a single
    start at the misfit maximum then often lands on that peak too and the two
    poles collapse (or one goes negative). Splitting the merged mode f into
    f (1 -+ d) with half its damping starts on either side of the truth.
    """
    candidates = ([previous + [peak_start]] if peak_start is not None else []) + [previous + [misfit_start]]
    if previous:
        r = int(np.argmin([abs(fr - misfit_start[0]) for fr, _ in previous]))
        fr, zr = previous[r]
        rest = previous[:r] + previous[r + 1:]
        for d in _SPLITS:
            candidates.append(rest + [(fr * (1 - d), max(zr / 2, _ZETA_BOUNDS[0])),
                                      (fr * (1 + d), max(zr / 2, _ZETA_BOUNDS[0]))])
    return candidates


def _best_start(freq_Hz, h, candidates, residuals):
    """The fit of lowest error among the starts (a transfer FRF's negative A_r is kept: it is data)."""
    return min((_fit_poles(freq_Hz, h, c, residuals) for c in candidates), key=lambda fit: fit[3])


#: Fits already made in this process, by the FRF's data and the options (the multi-start fit is
#: deterministic and the commands of a part refit the same taps: lobes, sle, report sections). [-]
_FIT_MEMO: dict = {}
_FIT_MEMO_SIZE = 64


def _memo_key(frf: MeasuredFRF, options: tuple):
    import hashlib

    digest = hashlib.sha1()
    for array in (frf.freq_Hz, frf.receptance_mm_per_N):
        a = np.ascontiguousarray(array)
        digest.update(str((a.dtype.str, a.shape)).encode())
        digest.update(a.tobytes())
    digest.update(repr((frf.source, frf.x_mm, frf.y_mm)).encode())   # the fit's texts name them
    return digest.hexdigest(), options


def fit_modal(frf: MeasuredFRF, *, n_modes: int | None = None, max_modes: int = 6,
              residuals: str = "upper", fmin_Hz: float | None = None, fmax_Hz: float | None = None,
              tolerance: float = 0.1, prominence: float = 1.5) -> ModalFit:
    """Fit natural frequencies, damping ratios, modal compliances and residuals to a measured FRF.

    Parameters
    ----------
    frf : MeasuredFRF
        Measured direct receptance. [mm/N]
    n_modes : int, optional
        Number of modes; None chooses it (see module docstring).
    max_modes : int
        Most modes tried by the automatic choice.
    residuals : {"upper", "both", "none"}
        Residual terms: upper (constant compliance; default), upper and lower (-R_l/f^2), or none.
    fmin_Hz, fmax_Hz : float, optional
        Band to fit (default: all the FRF's points). [Hz]
    tolerance : float
        Automatic choice: smallest mode count whose error <= (1 + tolerance) x the best;
        stop adding modes when one lowers the error by less than this. [-]
    prominence : float
        Factor a peak of |H| must stand above its surroundings to start a mode. [-]

    Returns
    -------
    ModalFit

    Raises
    ------
    FitError
        Too few points, or no peak to start from (automatic mode count).
    """
    options = (n_modes, max_modes, residuals, fmin_Hz, fmax_Hz, tolerance, prominence)
    try:
        key = _memo_key(frf, options)
    except (TypeError, AttributeError):       # not hashable data: fit, do not remember
        key = None
    if key is not None and key in _FIT_MEMO:
        return _FIT_MEMO[key]
    fit = _fit_modal(frf, n_modes=n_modes, max_modes=max_modes, residuals=residuals, fmin_Hz=fmin_Hz,
                     fmax_Hz=fmax_Hz, tolerance=tolerance, prominence=prominence)
    if key is not None:
        if len(_FIT_MEMO) >= _FIT_MEMO_SIZE:
            _FIT_MEMO.pop(next(iter(_FIT_MEMO)))
        _FIT_MEMO[key] = fit
    return fit


def _fit_modal(frf: MeasuredFRF, *, n_modes, max_modes, residuals, fmin_Hz, fmax_Hz, tolerance,
               prominence) -> ModalFit:
    if residuals not in _RESIDUALS:
        raise InvalidParameterError(f"residuals: expected one of {', '.join(_RESIDUALS)}, got {residuals!r}")
    if n_modes is not None and (int(n_modes) != n_modes or n_modes < 1):
        raise InvalidParameterError(f"n_modes must be a positive integer, got {n_modes!r}")
    if int(max_modes) != max_modes or max_modes < 1:
        raise InvalidParameterError(f"max_modes must be a positive integer, got {max_modes!r}")
    if not (np.isfinite(tolerance) and tolerance >= 0):
        raise InvalidParameterError(f"tolerance must be >= 0, got {tolerance!r}")
    f = frf.freq_Hz
    keep = np.ones(f.shape, dtype=bool)
    if fmin_Hz is not None:
        keep &= f >= fmin_Hz
    if fmax_Hz is not None:
        keep &= f <= fmax_Hz
    if residuals == "both":
        keep &= f > 0  # -R_l/f^2 is undefined at 0 Hz
    f, h = f[keep], frf.receptance_mm_per_N[keep]
    if f.size < 2 * (n_modes or 1) + 3:
        raise FitError(f"{frf.source}: {f.size} points are too few to fit {n_modes or 1} mode(s)")
    peaks = peak_pick(f, h, prominence=prominence)
    if not peaks and n_modes is None:
        raise FitError(f"{frf.source}: no resolved resonance peak in |H| over {f[0]:g}-{f[-1]:g} Hz "
                       f"(prominence {prominence:g}); give n_modes to fit anyway")
    if not peaks:
        i = int(np.argmax(np.where(f > 0, np.abs(h), -np.inf)))
        peaks = [(float(f[i]), 0.02)]
    target = int(n_modes) if n_modes is not None else int(max_modes)
    fits = {}
    for n in range(1, target + 1):
        previous = list(zip(*fits[n - 1][:2])) if n > 1 else []
        if n == 1:
            candidates = [[peaks[0]]]
        else:  # multi-start: the next peak, the misfit's maximum, or a fitted mode split into a close pair
            candidates = _extra_mode_starts(previous, _residual_start(f, h, fits[n - 1], residuals),
                                            peaks[n - 1] if n <= len(peaks) else None)
        with blas_threads(1):  # small products: BLAS threads only thrash on the shared machine
            fits[n] = _best_start(f, h, candidates, residuals)
        if n_modes is None and n > 1 and (fits[n - 1][3] <= _ERROR_FLOOR
                                          or fits[n][3] > (1.0 - tolerance) * fits[n - 1][3]):
            break  # one more mode no longer pays (or the fit is already exact): stop adding
    if n_modes is not None:
        chosen = int(n_modes)
    else:
        best = min(fit[3] for fit in fits.values())
        chosen = min(n for n, fit in fits.items() if fit[3] <= (1.0 + tolerance) * best + _ERROR_FLOOR)
    errors = {n: fit[3] for n, fit in fits.items()}
    fn, z, lin, err, converged = fits[chosen]
    return _build(frf, fn, z, lin, err, converged, residuals, (float(f[0]), float(f[-1])), int(f.size), errors)


def _build(frf, fn, z, lin, err, converged, residuals, band, n_points, errors):
    n = fn.size
    upper = float(lin[n]) if residuals in ("upper", "both") else 0.0
    lower = float(lin[n + 1]) if residuals == "both" else 0.0
    modes = ModalFRF(natural_frequency_Hz=fn, damping_ratio=z, modal_compliance_mm_per_N=lin[:n],
                     residual_mm_per_N=upper, x_mm=frf.x_mm, y_mm=frf.y_mm)
    notes = [] if converged else [f"{frf.source}: the pole refinement stopped at its evaluation limit before "
                                  "converging: the modes may be off (too many modes for the data?)"]
    for r in np.flatnonzero(lin[:n] <= 0):
        notes.append(f"{frf.source}: mode {r + 1} ({fn[r]:.1f} Hz) has modal compliance {lin[r]:.3g} mm/N <= 0, "
                     "impossible for a driving-point FRF: a spurious mode (noise, too many modes) "
                     "or not a direct (collocated) measurement")
    for r in np.flatnonzero((z <= _ZETA_BOUNDS[0] * 1.01) | (z >= _ZETA_BOUNDS[1] * 0.99)):
        notes.append(f"{frf.source}: mode {r + 1} ({fn[r]:.1f} Hz) damping {z[r]:.3g} hit its bound: "
                     "the mode is not resolved by the data (frequency resolution, band edge)")
    for r in np.flatnonzero((z > ZETA_PLAUSIBLE_MAX) & (z < _ZETA_BOUNDS[1] * 0.99)):
        notes.append(f"{frf.source}: mode {r + 1} ({fn[r]:.1f} Hz) damping ratio {z[r]:.3g} is implausible for a "
                     f"metal wall (0.005-0.05 typical, flagged above {ZETA_PLAUSIBLE_MAX:g}): a band edge, a noise "
                     "floor or several modes fitted as one; narrow the band (fmin_Hz/fmax_Hz, CLI --fmin-Hz/"
                     "--fmax-Hz) or set the mode count")
    if err > 0.2:
        notes.append(f"{frf.source}: fit error {100 * err:.0f} % of |H|: the modal model does not describe "
                     "this FRF (missing modes, noise, a non-collocated or nonlinear measurement)")
    if modes.static_compliance_mm_per_N <= 0:
        notes.append(f"{frf.source}: static limit H(0) = {modes.static_compliance_mm_per_N:.3g} mm/N <= 0: "
                     "the band does not constrain the static compliance (start the band lower)")
    return ModalFit(modes=modes, lower_residual_mm_Hz2_per_N=lower, error=err, band_Hz=band,
                    n_points=n_points, errors_by_count=errors, source=frf.source, warnings=tuple(notes))


def comparison_frame(frf: MeasuredFRF, fit: ModalFit):
    """Measured against fitted at the FRF's frequencies, for a plot (pandas DataFrame, units in the names)."""
    import pandas as pd

    f = frf.freq_Hz
    ok = f > 0 if fit.lower_residual_mm_Hz2_per_N != 0.0 else np.ones(f.shape, dtype=bool)
    measured, fitted = frf.receptance_mm_per_N[ok], fit.receptance_mm_per_N(f[ok])
    return pd.DataFrame({"freq_Hz": f[ok],
                         "measured_mag_mm_per_N": np.abs(measured), "fitted_mag_mm_per_N": np.abs(fitted),
                         "measured_phase_deg": np.rad2deg(np.angle(measured)),
                         "fitted_phase_deg": np.rad2deg(np.angle(fitted)),
                         "in_band": (f[ok] >= fit.band_Hz[0]) & (f[ok] <= fit.band_Hz[1])})
