"""A recording of any supported format, detected from the file's first bytes."""

from __future__ import annotations

from pathlib import Path

from forcecoef.io.csv import read_csv_recording
from forcecoef.io.dynoware import read_dynoware
from forcecoef.io.mat import read_mat
from forcecoef.io.tdms import read_tdms
from thinwall_base.errors import InputFileError

__all__ = ["detect_format", "read_recording"]


def detect_format(path) -> str:
    """``"tdms"``, ``"mat"``, ``"dynoware"`` or ``"csv"`` from the file's first bytes (not its name)."""
    path = Path(path)
    try:
        with open(path, "rb") as handle:
            head = handle.read(64)
    except FileNotFoundError:
        raise InputFileError(f"{path}: file not found") from None
    except OSError as exc:
        raise InputFileError(f"{path}: cannot read ({exc.strerror})") from None
    if head.startswith(b"TDSm"):
        return "tdms"
    if head.startswith(b"TDSh"):
        raise InputFileError(f"{path}: a TDMS index file (.tdms_index); read the .tdms file")
    if head.startswith(b"MATLAB") and b"MAT-file" in head:
        return "mat"
    text = head.lstrip(b"\xef\xbb\xbf").lstrip()
    if text[:8].lower() == b"dynoware":
        return "dynoware"
    if b"\x00" in head:
        raise InputFileError(f"{path}: binary file of unknown format (not TDMS, DynoWare or CSV)")
    return "csv"


def read_recording(path, *, channels=None, rate_Hz: float | None = None):
    """Read a dynamometer recording, its format detected from its content.

    Parameters
    ----------
    path : str or Path
        CSV, DynoWare ASCII export, TDMS or MATLAB .mat file.
    channels : sequence of 3 str, optional
        File names of the channels that hold dynamometer X, Y, Z (e.g.
        ``("AFx", "AFy", "AFz")``); default: the channels named Fx, Fy, Fz
        (case-insensitive, with or without a unit such as ``Fx_N``, ``Fx [N]``).
    rate_Hz : float, optional
        Sampling rate for files without a time axis; checked against the time
        axis when there is one. [Hz]

    Returns
    -------
    (Recording, dict)
        The recording and its metadata (see the module docstring).
    """
    fmt = detect_format(path)
    if fmt == "tdms":
        return read_tdms(path, channels=channels, rate_Hz=rate_Hz)
    if fmt == "dynoware":
        return read_dynoware(path, channels=channels, rate_Hz=rate_Hz)
    if fmt == "mat":
        return read_mat(path, channels=channels, rate_Hz=rate_Hz)
    return read_csv_recording(path, channels=channels, rate_Hz=rate_Hz)
