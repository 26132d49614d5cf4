"""Measured point FRFs (tap tests): read, convert to receptance, trim, write.

A :class:`MeasuredFRF` is a direct receptance H(f) [mm/N] on a frequency grid,
whatever the file held. Two formats are read and written:

* **UFF/UNV dataset 58** (via ``pyuff``). The response type comes from the
  ordinate specific data type (8 displacement, 11 velocity, 12 acceleration)
  and the denominator must be a force (13) or unknown (0). Units come from
  the axis-units labels (``m``, ``mm``, ``m/s``, ``mm/s``, ``m/s^2``,
  ``mm/s^2``, ``g``; a trailing ``/N`` is allowed), else from a dataset 164
  in the file, else SI is assumed (and said in the notes). A coherence
  (function type 6) on the same frequencies is used where present.
* **CSV** with the unit in the header: ``freq_Hz`` then either
  ``re_<unit>``, ``im_<unit>`` or ``mag_<unit>``, ``phase_deg``, and an
  optional ``coherence``; ``<unit>`` is one of :data:`CSV_UNITS`.

Mobility and accelerance become receptance by H_x = H_v/(j omega) and
H_x = -H_a/omega^2 (omega = 2 pi f). Points that cannot be used are trimmed
and the trimming is stated in :attr:`MeasuredFRF.notes`: coherence below
``coherence_min``, frequencies below ``fmin_Hz``, and f = 0 for mobility and
accelerance (no receptance there). Every bad file raises
:class:`~thinwall_base.errors.InputFileError` with one line naming the file
and the column or field.
"""

from __future__ import annotations

import math
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from thinwall_base.errors import InputFileError, InvalidParameterError
from thinwall_base.outputs import atomic_write_bytes, atomic_write_text, check_writable
from thinwall_base.units import MM_PER_M

__all__ = ["MeasuredFRF", "synthetic_frf", "read_frf", "read_frf_points", "read_frf_csv", "read_frf_uff", "write_frf_csv", "write_frf_uff",
           "to_receptance_mm_per_N", "from_receptance_mm_per_N", "trim_frf", "CSV_UNITS"]

#: CSV unit tag -> (response kind, factor to mm of the length unit)
CSV_UNITS = {"m_per_N": ("displacement", MM_PER_M), "mm_per_N": ("displacement", 1.0),
             "m_per_s_per_N": ("velocity", MM_PER_M), "m_per_s2_per_N": ("acceleration", MM_PER_M)}

#: number of time derivatives of each response kind (receptance 0, mobility 1, accelerance 2)
_DERIVATIVES = {"displacement": 0, "velocity": 1, "acceleration": 2}
_FORM_NAME = {"displacement": "receptance", "velocity": "mobility", "acceleration": "accelerance"}
#: UFF58 ordinate specific data type -> response kind
_UFF_ORDINATE = {8: "displacement", 11: "velocity", 12: "acceleration"}
_UFF_KIND_CODE = {v: k for k, v in _UFF_ORDINATE.items()}
_STANDARD_GRAVITY_M_PER_S2 = 9.80665
#: UFF axis-unit labels (lower case, no spaces) -> (kind, factor to mm)
_UFF_LABELS = {"m": ("displacement", MM_PER_M), "mm": ("displacement", 1.0),
               "m/s": ("velocity", MM_PER_M), "mm/s": ("velocity", 1.0),
               "m/s^2": ("acceleration", MM_PER_M), "m/s2": ("acceleration", MM_PER_M),
               "m/s**2": ("acceleration", MM_PER_M), "mm/s^2": ("acceleration", 1.0),
               "mm/s2": ("acceleration", 1.0), "g": ("acceleration", _STANDARD_GRAVITY_M_PER_S2 * MM_PER_M)}
_NO_LABEL = {"", "none"}


@dataclass(frozen=True, slots=True, kw_only=True)
class MeasuredFRF:
    """A measured direct receptance at one point of the wall.

    Parameters
    ----------
    freq_Hz : ndarray
        Frequencies, strictly increasing, > 0 where the file held mobility or accelerance. [Hz]
    receptance_mm_per_N : ndarray of complex
        H(f), displacement per force. [mm/N]
    coherence : ndarray or None
        Coherence at each frequency (None: the file had none). [-]
    source : str
        The file it came from (as given) or a description.
    notes : tuple of str
        What was converted, assumed or trimmed on reading.
    x_mm, y_mm : float
        The tapped point, workpiece frame (NaN: unknown). [mm]
    """

    freq_Hz: np.ndarray
    receptance_mm_per_N: np.ndarray
    coherence: np.ndarray | None = None
    source: str = ""
    notes: tuple[str, ...] = field(default_factory=tuple)
    x_mm: float = float("nan")
    y_mm: float = float("nan")

    def __post_init__(self):
        f = np.asarray(self.freq_Hz, dtype=float).reshape(-1)
        h = np.asarray(self.receptance_mm_per_N, dtype=complex).reshape(-1)
        if h.shape != f.shape:
            raise InvalidParameterError("MeasuredFRF: one receptance value per frequency expected")
        if f.size == 0:
            raise InvalidParameterError("MeasuredFRF: no frequencies")
        if not (np.all(np.isfinite(f)) and np.all(np.isfinite(h))):
            raise InvalidParameterError("MeasuredFRF: frequencies and receptance must be finite")
        if np.any(f < 0) or np.any(np.diff(f) <= 0):
            raise InvalidParameterError("MeasuredFRF.freq_Hz must be >= 0 Hz and strictly increasing")
        arrays = [("freq_Hz", f), ("receptance_mm_per_N", h)]
        if self.coherence is not None:
            c = np.asarray(self.coherence, dtype=float).reshape(-1)
            if c.shape != f.shape:
                raise InvalidParameterError("MeasuredFRF: one coherence value per frequency expected")
            arrays.append(("coherence", c))
        for name, value in arrays:
            value.flags.writeable = False
            object.__setattr__(self, name, value)
        object.__setattr__(self, "notes", tuple(self.notes))

    def __repr__(self):
        return (f"MeasuredFRF({self.freq_Hz.size} points, {self.freq_Hz[0]:g}..{self.freq_Hz[-1]:g} Hz, "
                f"|H|max {np.max(np.abs(self.receptance_mm_per_N)):.3g} mm/N, source={self.source!r})")

    def at_point(self, x_mm: float, y_mm: float) -> "MeasuredFRF":
        """The same FRF labelled with the tapped point. [mm]"""
        return MeasuredFRF(freq_Hz=self.freq_Hz, receptance_mm_per_N=self.receptance_mm_per_N,
                           coherence=self.coherence, source=self.source, notes=self.notes,
                           x_mm=float(x_mm), y_mm=float(y_mm))


def synthetic_frf(modal, freq_Hz, *, noise_rms: float = 0.0, seed: int | None = 0,
                  coherence=None, source: str = "synthetic") -> MeasuredFRF:
    """A measured-looking FRF from modal parameters, for examples and tests.

    Noise model: multiplicative complex Gaussian, H (1 + noise_rms (n1 + i n2)/sqrt(2))
    with n1, n2 ~ N(0, 1) from ``numpy.random.default_rng(seed)``, so the RMS of
    |noise|/|H| is ``noise_rms`` at every frequency.

    Parameters
    ----------
    modal : ModalFRF
        The true modes (its point labels the result). [Hz, -, mm/N]
    freq_Hz : array_like
        Frequencies. [Hz]
    noise_rms : float
        Relative noise level (0.02 = 2 %). [-]
    seed : int or None
        Seed of the noise.
    coherence : array_like, optional
        Coherence to attach. [-]
    source : str
        Label stored in ``source`` (say that it is synthetic).
    """
    if not (np.isfinite(noise_rms) and noise_rms >= 0):
        raise InvalidParameterError(f"noise_rms must be >= 0, got {noise_rms!r}")
    f = np.asarray(freq_Hz, dtype=float)
    h = modal.receptance_mm_per_N(f)
    if noise_rms > 0:
        rng = np.random.default_rng(seed)
        h = h * (1.0 + noise_rms * (rng.standard_normal(h.shape) + 1j * rng.standard_normal(h.shape)) / math.sqrt(2))
    notes = (f"synthetic: {modal.natural_frequency_Hz.size} mode(s), multiplicative noise {noise_rms:g} RMS, "
             f"seed {seed}",)
    return MeasuredFRF(freq_Hz=f, receptance_mm_per_N=h, coherence=coherence, source=source, notes=notes,
                       x_mm=modal.x_mm, y_mm=modal.y_mm)


# --------------------------------------------------------------------------- conversions

def _jomega(freq_Hz):
    return 2j * math.pi * np.asarray(freq_Hz, dtype=float)


def to_receptance_mm_per_N(freq_Hz, values, kind: str, length_to_mm: float = 1.0) -> np.ndarray:
    """Receptance from a displacement, velocity or acceleration FRF.

    Parameters
    ----------
    freq_Hz : array_like
        Frequencies (> 0 for velocity and acceleration). [Hz]
    values : array_like of complex
        The FRF in (length unit)/N, (length unit/s)/N or (length unit/s^2)/N.
    kind : {"displacement", "velocity", "acceleration"}
        What the response was.
    length_to_mm : float
        Millimetres per length unit of ``values`` (1000 for metres). [mm]

    Returns
    -------
    ndarray of complex
        H_x = H_v/(j omega) or -H_a/omega^2 = H_a/(j omega)^2. [mm/N]
    """
    n = _DERIVATIVES[kind]
    h = np.asarray(values, dtype=complex) * length_to_mm
    return h if n == 0 else h / _jomega(freq_Hz) ** n


def from_receptance_mm_per_N(freq_Hz, receptance_mm_per_N, kind: str, length_to_mm: float = 1.0) -> np.ndarray:
    """The inverse of :func:`to_receptance_mm_per_N`: H_v = j omega H_x, H_a = -omega^2 H_x."""
    n = _DERIVATIVES[kind]
    h = np.asarray(receptance_mm_per_N, dtype=complex) / length_to_mm
    return h if n == 0 else h * _jomega(freq_Hz) ** n


def _bands(freq_Hz, mask) -> str:
    """Contiguous runs of ``mask`` as 'a-b Hz' text (at most 4 runs shown)."""
    idx = np.flatnonzero(mask)
    if idx.size == 0:
        return ""
    breaks = np.flatnonzero(np.diff(idx) > 1)
    starts = np.r_[idx[0], idx[breaks + 1]]
    ends = np.r_[idx[breaks], idx[-1]]
    runs = [f"{freq_Hz[a]:g}-{freq_Hz[b]:g} Hz" if a != b else f"{freq_Hz[a]:g} Hz" for a, b in zip(starts, ends)]
    more = f" and {len(runs) - 4} more band(s)" if len(runs) > 4 else ""
    return ", ".join(runs[:4]) + more


def trim_frf(freq_Hz, values, coherence, *, kind: str, fmin_Hz=None, coherence_min=None,
             source: str = "FRF"):
    """Drop the points that cannot be used; return the kept arrays and notes saying what went.

    Parameters
    ----------
    freq_Hz, values, coherence : ndarray
        Frequencies [Hz], FRF values, coherence [-] (or None).
    kind : str
        Response kind; f = 0 is dropped for velocity and acceleration.
    fmin_Hz : float or None
        Points below this frequency are dropped. [Hz]
    coherence_min : float or None
        Points with coherence below this are dropped (ignored without coherence). [-]
    source : str
        Name used in the error when nothing is left.

    Returns
    -------
    freq_Hz, values, coherence, notes
    """
    keep = np.ones(freq_Hz.shape, dtype=bool)
    notes = []
    if _DERIVATIVES[kind] > 0:
        zero = freq_Hz <= 0
        if zero.any():
            notes.append(f"dropped f = 0 Hz: {_FORM_NAME[kind]} gives no receptance there")
        keep &= ~zero
    if fmin_Hz is not None:
        low = freq_Hz < fmin_Hz
        if (low & keep).any():
            notes.append(f"dropped {int(np.sum(low & keep))} point(s) below fmin_Hz = {fmin_Hz:g} Hz "
                         f"({_bands(freq_Hz, low & keep)})")
        keep &= ~low
    if coherence is not None and coherence_min is not None:
        bad = coherence < coherence_min
        if (bad & keep).any():
            notes.append(f"dropped {int(np.sum(bad & keep))} point(s) with coherence < {coherence_min:g} "
                         f"({_bands(freq_Hz, bad & keep)})")
        keep &= ~bad
    if not keep.any():
        raise InputFileError(f"{source}: no usable points left after trimming ({'; '.join(notes)})")
    return freq_Hz[keep], values[keep], None if coherence is None else coherence[keep], notes


def _check_limits(fmin_Hz, coherence_min):
    if fmin_Hz is not None and not (np.isfinite(fmin_Hz) and fmin_Hz >= 0):
        raise InvalidParameterError(f"fmin_Hz must be finite and >= 0 Hz, got {fmin_Hz!r}")
    if coherence_min is not None and not (0.0 <= coherence_min <= 1.0):
        raise InvalidParameterError(f"coherence_min must lie in [0, 1], got {coherence_min!r}")


def _finish(path, freq, values, coherence, *, kind, length_to_mm, fmin_Hz, coherence_min, notes):
    """Common tail of both readers: check the grid, trim, convert, build."""
    source = str(path)
    if freq.size == 0:
        raise InputFileError(f"{source}: no data rows")
    if not np.all(np.isfinite(freq)) or np.any(freq < 0):
        raise InputFileError(f"{source}: frequency must be finite and >= 0 Hz")
    if np.any(np.diff(freq) <= 0):
        i = int(np.flatnonzero(np.diff(freq) <= 0)[0])
        raise InputFileError(f"{source}: frequency not strictly increasing at {freq[i + 1]:g} Hz (point {i + 2})")
    if not np.all(np.isfinite(values)):
        raise InputFileError(f"{source}: FRF values must be finite (point {int(np.flatnonzero(~np.isfinite(values))[0]) + 1})")
    if coherence is not None and (not np.all(np.isfinite(coherence)) or np.any(coherence < 0) or np.any(coherence > 1)):
        raise InputFileError(f"{source}: coherence must lie in [0, 1]")
    freq, values, coherence, trimmed = trim_frf(freq, values, coherence, kind=kind, fmin_Hz=fmin_Hz,
                                                coherence_min=coherence_min, source=source)
    h = to_receptance_mm_per_N(freq, values, kind, length_to_mm)
    if kind != "displacement":
        notes.append(f"converted {_FORM_NAME[kind]} to receptance")
    return MeasuredFRF(freq_Hz=freq, receptance_mm_per_N=h, coherence=coherence, source=source,
                       notes=tuple(notes + trimmed))


# --------------------------------------------------------------------------- CSV

def _csv_unit(columns, path):
    """(form, unit tag) from the CSV header."""
    for prefix, form in (("re_", "re_im"), ("mag_", "mag_phase")):
        tags = [c[len(prefix):] for c in columns if c.startswith(prefix)]
        if len(tags) > 1:
            raise InputFileError(f"{path}: more than one '{prefix}<unit>' column ({', '.join(prefix + t for t in tags)})")
        if tags:
            tag = tags[0]
            if tag not in CSV_UNITS:
                raise InputFileError(f"{path}: column '{prefix}{tag}': unknown unit '{tag}' "
                                     f"(known: {', '.join(CSV_UNITS)})")
            other = f"im_{tag}" if form == "re_im" else "phase_deg"
            if other not in columns:
                raise InputFileError(f"{path}: column '{prefix}{tag}' needs column '{other}'")
            return form, tag
    raise InputFileError(f"{path}: no 're_<unit>'/'im_<unit>' or 'mag_<unit>'/'phase_deg' columns "
                         f"(units: {', '.join(CSV_UNITS)}); header is {', '.join(columns)}")


def _numeric_column(frame, name, path):
    import pandas as pd

    values = pd.to_numeric(frame[name], errors="coerce").to_numpy(dtype=float)
    bad = np.flatnonzero(~np.isfinite(values))
    if bad.size:
        raise InputFileError(f"{path}: column '{name}' row {int(bad[0]) + 2}: "
                             f"not a finite number ({frame[name].iloc[bad[0]]!r})")
    return values


def read_frf_csv(path, *, fmin_Hz=None, coherence_min: float | None = 0.8) -> MeasuredFRF:
    """Read a CSV FRF (team convention, see module docstring) as receptance [mm/N].

    Parameters
    ----------
    path : str or Path
        The CSV file. Lines starting with ``#`` are comments.
    fmin_Hz : float, optional
        Drop points below this frequency. [Hz]
    coherence_min : float or None
        Drop points whose coherence is below this (where a ``coherence`` column exists). [-]

    Returns
    -------
    MeasuredFRF
    """
    import pandas as pd

    _check_limits(fmin_Hz, coherence_min)
    path_s = str(path)
    try:
        frame = pd.read_csv(path, comment="#", skipinitialspace=True)
    except FileNotFoundError:
        raise InputFileError(f"{path_s}: file not found") from None
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise InputFileError(f"{path_s}: not a readable CSV ({str(exc).splitlines()[0]})") from None
    frame.columns = [str(c).strip() for c in frame.columns]
    columns = list(frame.columns)
    if "freq_Hz" not in columns:
        raise InputFileError(f"{path_s}: missing column 'freq_Hz' (header is {', '.join(columns)})")
    form, tag = _csv_unit(columns, path_s)
    freq = _numeric_column(frame, "freq_Hz", path_s)
    if form == "re_im":
        values = _numeric_column(frame, f"re_{tag}", path_s) + 1j * _numeric_column(frame, f"im_{tag}", path_s)
    else:
        mag = _numeric_column(frame, f"mag_{tag}", path_s)
        if np.any(mag < 0):
            raise InputFileError(f"{path_s}: column 'mag_{tag}' row {int(np.flatnonzero(mag < 0)[0]) + 2}: "
                                 "a magnitude must be >= 0")
        values = mag * np.exp(1j * np.deg2rad(_numeric_column(frame, "phase_deg", path_s)))
    coherence = _numeric_column(frame, "coherence", path_s) if "coherence" in columns else None
    if coherence is not None and (np.any(coherence < 0) or np.any(coherence > 1)):
        raise InputFileError(f"{path_s}: column 'coherence' row "
                             f"{int(np.flatnonzero((coherence < 0) | (coherence > 1))[0]) + 2}: must lie in [0, 1]")
    kind, to_mm = CSV_UNITS[tag]
    return _finish(path_s, freq, values, coherence, kind=kind, length_to_mm=to_mm, fmin_Hz=fmin_Hz,
                   coherence_min=coherence_min, notes=[f"read {form.replace('_', '/')} in {tag}"])


def write_frf_csv(path, frf: MeasuredFRF, *, unit: str = "mm_per_N", form: str = "re_im",
                  force: bool = False) -> Path:
    """Write ``frf`` as a CSV in the team convention, atomically.

    Parameters
    ----------
    path : str or Path
        Target file (refused if it exists, unless ``force``).
    frf : MeasuredFRF
    unit : str
        One of :data:`CSV_UNITS` (mobility and accelerance are 0 at 0 Hz; the readers drop that point).
    form : {"re_im", "mag_phase"}
    force : bool
        Overwrite an existing file.
    """
    if unit not in CSV_UNITS:
        raise InvalidParameterError(f"unit: unknown '{unit}' (known: {', '.join(CSV_UNITS)})")
    if form not in ("re_im", "mag_phase"):
        raise InvalidParameterError(f"form: expected 're_im' or 'mag_phase', got {form!r}")
    kind, to_mm = CSV_UNITS[unit]
    check_writable(path, force=force)
    h = from_receptance_mm_per_N(frf.freq_Hz, frf.receptance_mm_per_N, kind, to_mm)
    if form == "re_im":
        header, cols = ["freq_Hz", f"re_{unit}", f"im_{unit}"], [frf.freq_Hz, h.real, h.imag]
    else:
        header, cols = ["freq_Hz", f"mag_{unit}", "phase_deg"], [frf.freq_Hz, np.abs(h), np.rad2deg(np.angle(h))]
    if frf.coherence is not None:
        header.append("coherence")
        cols.append(frf.coherence)
    rows = "\n".join(",".join(f"{v:.17g}" for v in row) for row in np.column_stack(cols))
    lines = [f"# {n}" for n in (f"source: {frf.source}",) if frf.source]
    return atomic_write_text(path, "\n".join(lines + [",".join(header), rows]) + "\n", force=force)


# --------------------------------------------------------------------------- UFF 58

def _label(value) -> str:
    return str(value or "").strip().lower().replace(" ", "")


def _uff_kind_and_units(ds, units164, path, notes):
    """Response kind and the factor to mm, from the ordinate fields of one dataset 58."""
    code = int(ds.get("ordinate_spec_data_type", 0) or 0)
    label = _label(ds.get("ordinate_axis_units_lab"))
    if label.endswith("/n"):
        label = label[:-2]
    if code not in _UFF_ORDINATE and code != 0:
        raise InputFileError(f"{path}: field 'ordinate_spec_data_type' = {code}: not a displacement (8), "
                             "velocity (11) or acceleration (12) response")
    from_label = _UFF_LABELS.get(label)
    if label not in _NO_LABEL and from_label is None:
        raise InputFileError(f"{path}: field 'ordinate_axis_units_lab' = {ds.get('ordinate_axis_units_lab')!r}: "
                             f"unknown unit (known: {', '.join(_UFF_LABELS)}, with or without '/N')")
    kind = _UFF_ORDINATE.get(code) or (from_label[0] if from_label else None)
    if kind is None:
        raise InputFileError(f"{path}: fields 'ordinate_spec_data_type' = 0 and 'ordinate_axis_units_lab' empty: "
                             "cannot tell displacement, velocity or acceleration")
    if from_label is not None:
        if from_label[0] != kind:
            raise InputFileError(f"{path}: field 'ordinate_axis_units_lab' = {ds.get('ordinate_axis_units_lab')!r} "
                                 f"is not a {kind} unit (ordinate_spec_data_type {code})")
        to_mm = from_label[1]
    elif units164 is not None:
        # UFF 164: SI value = file value / factor; H = length/force so H_SI = H_file * f_force / f_length
        to_mm = MM_PER_M * float(units164["force"]) / float(units164["length"])
        notes.append(f"units from dataset 164 (units code {units164.get('units_code')})")
    else:
        to_mm = MM_PER_M
        notes.append("no ordinate unit label and no dataset 164: SI (m, N) assumed")
    den_code = int(ds.get("orddenom_spec_data_type", 0) or 0)
    den_label = _label(ds.get("orddenom_axis_units_lab"))
    if den_code not in (0, 13):
        raise InputFileError(f"{path}: field 'orddenom_spec_data_type' = {den_code}: the FRF is not per force (13)")
    if den_label not in _NO_LABEL | {"n"}:
        raise InputFileError(f"{path}: field 'orddenom_axis_units_lab' = {ds.get('orddenom_axis_units_lab')!r}: "
                             "only N is supported")
    return kind, to_mm


def read_frf_uff(path, *, fmin_Hz=None, coherence_min: float | None = 0.8, index: int | None = None) -> MeasuredFRF:
    """Read an FRF from a UFF/UNV file (dataset 58) as receptance [mm/N].

    Parameters
    ----------
    path : str or Path
    fmin_Hz : float, optional
        Drop points below this frequency. [Hz]
    coherence_min : float or None
        Drop points with coherence below this, where the file holds a coherence (function type 6). [-]
    index : int, optional
        Which FRF (function type 4) to read when the file holds several (0-based).

    Returns
    -------
    MeasuredFRF
    """
    import pyuff

    _check_limits(fmin_Hz, coherence_min)
    path_s = str(path)
    if not Path(path).is_file():
        raise InputFileError(f"{path_s}: file not found")
    try:
        sets = pyuff.UFF(path_s).read_sets()
    except Exception as exc:  # pyuff raises bare Exception/ValueError/IndexError on malformed files
        raise InputFileError(f"{path_s}: not a readable UFF file ({type(exc).__name__}: {exc})") from None
    sets = [sets] if isinstance(sets, dict) else list(sets)
    if not sets:
        raise InputFileError(f"{path_s}: no UFF datasets found (not a universal file?)")
    frfs = [s for s in sets if s.get("type") == 58 and int(s.get("func_type", 0)) == 4]
    coherences = [s for s in sets if s.get("type") == 58 and int(s.get("func_type", 0)) == 6]
    units = next((s for s in sets if s.get("type") == 164), None)
    if not frfs:
        raise InputFileError(f"{path_s}: field 'func_type': no dataset 58 with function type 4 (FRF)")
    if index is None and len(frfs) > 1:
        raise InputFileError(f"{path_s}: {len(frfs)} FRFs (dataset 58, func_type 4); give index= 0..{len(frfs) - 1}")
    i = 0 if index is None else int(index)
    if not 0 <= i < len(frfs):
        raise InputFileError(f"{path_s}: index {i} out of range (file holds {len(frfs)} FRF(s))")
    ds = frfs[i]
    if int(ds.get("abscissa_spec_data_type", 18) or 18) not in (0, 18):
        raise InputFileError(f"{path_s}: field 'abscissa_spec_data_type' = {ds['abscissa_spec_data_type']}: "
                             "abscissa is not frequency (18)")
    if _label(ds.get("abscissa_axis_units_lab")) not in _NO_LABEL | {"hz"}:
        raise InputFileError(f"{path_s}: field 'abscissa_axis_units_lab' = {ds['abscissa_axis_units_lab']!r}: "
                             "expected Hz")
    notes = [f"read UFF dataset 58 #{i} ({str(ds.get('id1', '')).strip()})"]
    kind, to_mm = _uff_kind_and_units(ds, units, path_s, notes)
    freq = np.asarray(ds["x"], dtype=float)
    values = np.asarray(ds["data"])
    if not np.iscomplexobj(values):
        raise InputFileError(f"{path_s}: field 'ord_data_type' = {ds.get('ord_data_type')}: FRF data are real, "
                             "complex values expected")
    coherence = None
    match = [c for c in coherences if np.asarray(c["x"]).shape == freq.shape and np.allclose(c["x"], freq)]
    if match:
        coherence = np.real(np.asarray(match[0]["data"])).astype(float)
        notes.append("coherence from the dataset 58 with function type 6")
    return _finish(path_s, freq, values.astype(complex), coherence, kind=kind, length_to_mm=to_mm,
                   fmin_Hz=fmin_Hz, coherence_min=coherence_min, notes=notes)


def write_frf_uff(path, frf: MeasuredFRF, *, unit: str = "m_per_N", node: int = 1, direction: int = 3,
                  force: bool = False) -> Path:
    """Write ``frf`` (and its coherence) as UFF dataset 58, ASCII, complex double, atomically.

    Parameters
    ----------
    path : str or Path
        Target file (refused if it exists, unless ``force``).
    frf : MeasuredFRF
    unit : str
        ``m_per_N`` (receptance), ``m_per_s_per_N`` (mobility) or ``m_per_s2_per_N`` (accelerance), SI.
    node, direction : int
        Response and reference node and direction (driving point; 3 = +Z).
    force : bool
        Overwrite an existing file.

    Notes
    -----
    pyuff writes the data as E20.12 (relative precision ~1e-12) and an uneven
    abscissa as E13.5, so frequencies keep 6 significant digits (relative 5e-6).
    """
    import pyuff

    si = {"m_per_N": "m", "m_per_s_per_N": "m/s", "m_per_s2_per_N": "m/s^2"}
    if unit not in si:
        raise InvalidParameterError(f"unit: UFF is written in SI, one of {', '.join(si)}; got {unit!r}")
    kind, to_mm = CSV_UNITS[unit]
    written = np.array([float(f"{v:.5e}") for v in frf.freq_Hz])  # what E13.5 keeps
    if np.any(np.diff(written) <= 0):
        i = int(np.flatnonzero(np.diff(written) <= 0)[0])
        raise InvalidParameterError(f"UFF 58 keeps 6 significant digits of an uneven frequency axis: "
                                    f"{frf.freq_Hz[i]!r} and {frf.freq_Hz[i + 1]!r} Hz would become one; "
                                    "write CSV instead")
    check_writable(path, force=force)
    h = from_receptance_mm_per_N(frf.freq_Hz, frf.receptance_mm_per_N, kind, to_mm)
    common = dict(rsp_node=node, rsp_dir=direction, ref_node=node, ref_dir=direction, x=frf.freq_Hz,
                  abscissa_spec_data_type=18, abscissa_axis_units_lab="Hz", id2=str(frf.source)[:80] or "NONE")
    sets = [pyuff.prepare_58(func_type=4, data=h, id1="thinwall FRF", ordinate_spec_data_type=_UFF_KIND_CODE[kind],
                             ordinate_axis_units_lab=si[unit], orddenom_spec_data_type=13,
                             orddenom_axis_units_lab="N", **common)]
    if frf.coherence is not None:
        sets.append(pyuff.prepare_58(func_type=6, data=np.asarray(frf.coherence, dtype=float), id1="coherence",
                                     ordinate_spec_data_type=0, orddenom_spec_data_type=0, **common))
    # pyuff writes to a file name only: write in a private temp folder, then publish atomically
    with tempfile.TemporaryDirectory(dir=Path(path).parent) as tmp:
        tmp_file = os.path.join(tmp, "frf.uff")
        pyuff.UFF(tmp_file).write_sets(sets, mode="add")
        data = Path(tmp_file).read_bytes()
    return atomic_write_bytes(path, data, force=force)


# --------------------------------------------------------------------------- dispatch

def read_frf(path, *, fmin_Hz=None, coherence_min: float | None = 0.8, **kwargs) -> MeasuredFRF:
    """Read a measured FRF as receptance [mm/N]; the format comes from the suffix.

    ``.uff``/``.unv`` are UFF dataset 58 (:func:`read_frf_uff`, accepts ``index``),
    ``.csv``/``.txt`` are the team CSV (:func:`read_frf_csv`). See those for
    ``fmin_Hz`` [Hz] and ``coherence_min`` [-] (default 0.8; None keeps every point).
    """
    suffix = Path(path).suffix.lower()
    if suffix in (".uff", ".unv"):
        return read_frf_uff(path, fmin_Hz=fmin_Hz, coherence_min=coherence_min, **kwargs)
    if suffix in (".csv", ".txt"):
        if kwargs:
            raise InvalidParameterError(f"{path}: option(s) {', '.join(kwargs)} only apply to UFF files")
        return read_frf_csv(path, fmin_Hz=fmin_Hz, coherence_min=coherence_min)
    raise InputFileError(f"{path}: unknown FRF format '{suffix}' (expected .uff, .unv or .csv)")


def read_frf_points(path, *, fmin_Hz=None, coherence_min: float | None = 0.8) -> tuple[MeasuredFRF, ...]:
    """Read a table of tapped points ``x_mm,y_mm,file`` and every FRF it names.

    Parameters
    ----------
    path : str or Path
        CSV with columns ``x_mm``, ``y_mm`` [mm] and ``file`` (UFF or CSV, relative to the table's folder).
    fmin_Hz, coherence_min
        Passed to :func:`read_frf` for every file. [Hz], [-]

    Returns
    -------
    tuple of MeasuredFRF
        One per row, labelled with its point.
    """
    import pandas as pd

    path_s = str(path)
    try:
        table = pd.read_csv(path, comment="#", skipinitialspace=True, dtype={"file": str})
    except FileNotFoundError:
        raise InputFileError(f"{path_s}: file not found") from None
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise InputFileError(f"{path_s}: not a readable CSV ({str(exc).splitlines()[0]})") from None
    table.columns = [str(c).strip() for c in table.columns]
    for column in ("x_mm", "y_mm", "file"):
        if column not in table.columns:
            raise InputFileError(f"{path_s}: missing column '{column}' (expected x_mm,y_mm,file)")
    if table.empty:
        raise InputFileError(f"{path_s}: no tapped points")
    x = _numeric_column(table, "x_mm", path_s)
    y = _numeric_column(table, "y_mm", path_s)
    folder = Path(path).parent
    out = []
    for row, (xi, yi, name) in enumerate(zip(x, y, table["file"]), start=2):
        if not isinstance(name, str) or not name.strip():
            raise InputFileError(f"{path_s}: column 'file' row {row}: empty")
        target = folder / name.strip()
        if not target.is_file():
            raise InputFileError(f"{path_s}: column 'file' row {row}: {target} not found")
        out.append(read_frf(target, fmin_Hz=fmin_Hz, coherence_min=coherence_min).at_point(xi, yi))
    return tuple(out)
