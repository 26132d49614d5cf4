"""MATLAB ``.mat`` recordings (v4-v7, read with ``scipy.io.loadmat``, imported on first use).

The force channels are three numeric vectors named by ``channels`` (e.g.
``("AFx", "AFy", "AFz")``) or detected as the variables named Fx, Fy, Fz in
any usual spelling (``Fx``, ``Fx_N``, ``fx``); the time is a vector named
``t``, ``time`` or ``time_s`` (a ``time_ms`` one is converted), else
``rate_Hz`` gives it (first sample at 0 s). Forces are taken as newtons (a
``.mat`` file carries no units; noted in the metadata). MATLAB 7.3 files are
HDF5 and refused with that said.
"""

from __future__ import annotations

import numpy as np

from forcecoef.io._common import (TIME_UNITS, Recording, _check_rate, _check_rate_agrees,
                                  _find_channels, _find_time, _metadata, _split_unit, _validate,
                                  parse_channels)
from thinwall_base.errors import InputFileError

__all__ = ["read_mat"]


def _vectors(path, source):
    from scipy.io import loadmat

    try:
        data = loadmat(str(path), squeeze_me=True)
    except NotImplementedError:
        raise InputFileError(f"{source}: a MATLAB 7.3 (HDF5) file; save it with "
                             f"save(..., '-v7') or export CSV") from None
    except FileNotFoundError:
        raise InputFileError(f"{source}: file not found") from None
    except Exception as exc:   # scipy raises ValueError/TypeError on damaged files
        raise InputFileError(f"{source}: cannot read the .mat file ({type(exc).__name__}: "
                             f"{' '.join(str(exc).split())})") from None
    out = {}
    for name, value in data.items():
        if name.startswith("__"):
            continue
        array = np.asarray(value)
        if array.dtype.kind in "iuf" and array.ndim == 1 and array.size >= 2:
            out[name] = array.astype(float)
    if not out:
        raise InputFileError(f"{source}: no numeric vectors in the .mat file")
    return out


def read_mat(path, *, channels=None, rate_Hz: float | None = None):
    """Read a MATLAB recording (module docstring).

    Parameters and returns as :func:`forcecoef.io.read_recording`.
    """
    source = str(path)
    channels = parse_channels(channels)
    vectors = _vectors(path, source)
    names = list(vectors)
    force_cols = _find_channels(names, source, channels)
    time_col = _find_time(names, source)
    lengths = {vectors[names[c]].size for c in force_cols}
    if time_col is not None:
        lengths.add(vectors[names[time_col]].size)
    if len(lengths) != 1:
        raise InputFileError(f"{source}: the time and force vectors differ in length "
                             f"({sorted(lengths)} samples)")
    forces = np.column_stack([vectors[names[c]] for c in force_cols])
    notes = ["a .mat file gives no units: forces taken as N"]
    conversions = []
    units = {names[c]: None for c in force_cols}
    if time_col is None:
        if rate_Hz is None:
            raise InputFileError(f"{source}: no time vector (t, time, time_s) among "
                                 f"{', '.join(repr(n) for n in names)}; give the sampling rate "
                                 f"with --rate")
        time = np.arange(forces.shape[0]) / _check_rate(rate_Hz)
        notes.append(f"no time vector: time from --rate {rate_Hz:g} Hz, first sample at 0 s")
    else:
        unit = _split_unit(names[time_col])[1].lower() or "s"
        factor = TIME_UNITS.get(unit, 1.0)
        if factor != 1.0:
            conversions.append(f"{names[time_col]}: {unit} -> s (x{factor:g})")
        time = vectors[names[time_col]] * factor
    label = [names[time_col] if time_col is not None else "time"] + [names[c] for c in force_cols]
    _validate(time, forces, names=label, source=source)
    recording = Recording(time_s=time, forces_N=forces, channels=tuple(names[c] for c in force_cols),
                          source=source)
    _check_rate_agrees(recording, rate_Hz, source, time_col is not None)
    meta = _metadata("mat", recording, names, force_cols, time_col, units, conversions,
                     {"variables": names}, notes)
    return recording, meta
