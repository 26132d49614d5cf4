"""Readers of dynamometer recordings: plain CSV, Kistler DynoWare ASCII, NI TDMS.

Every reader returns ``(Recording, metadata)`` (the pvlib ``iotools``
pattern): the :class:`Recording` holds the absolute sample times and the three
force channels exactly as the dynamometer recorded them (its own X, Y, Z, the
force on the workpiece; :mod:`forcecoef.axes` maps them to the tool frame),
converted to newtons and seconds; the metadata dict keeps what the file said
(header fields, units, the conversions applied, the sample rate).

The readers refuse, with a one-line message naming the file and where it
applies the line and column: missing or ambiguous channels, non-numeric cells,
NaN/Inf, time not increasing or duplicated, non-uniform sampling, unknown
units, clipped (saturated) channels, multi-cycle or ambiguous DynoWare exports,
truncated TDMS files. See ``shared/FORMATS.md`` for the layouts.

Metadata keys
-------------
format : {"csv", "dynoware", "tdms", "mat"}
source : str -- the file
sample_rate_Hz, sample_interval_s : float -- from the time axis
n_samples : int; start_s, end_s : float -- absolute times of the first/last sample
channels : dict -- file name of the channel read as dynamometer X, Y, Z
time_column : str or None
units : dict -- unit of each channel read, as the file gives it
conversions : list of str -- every unit conversion applied
header : dict -- header fields (DynoWare), comment lines (CSV), properties (TDMS)
notes : list of str -- assumptions made (e.g. a missing unit taken as N)

Modules (one per format, as pvlib's ``iotools``): :mod:`forcecoef.io.csv`,
:mod:`forcecoef.io.dynoware`, :mod:`forcecoef.io.tdms`, :mod:`forcecoef.io.mat`, the writer
:mod:`forcecoef.io.writer`, the format detection :mod:`forcecoef.io.detect`
and the shared pieces :mod:`forcecoef.io._common`.
"""

from forcecoef.io._common import (CLIP_MIN_RUN, UNIFORM_SAMPLING_TOLERANCE, Recording,
                                  parse_channels)
from forcecoef.io.csv import read_csv_recording
from forcecoef.io.detect import detect_format, read_recording
from forcecoef.io.dynoware import read_dynoware
from forcecoef.io.mat import read_mat
from forcecoef.io.tdms import read_tdms
from forcecoef.io.writer import format_dynoware

__all__ = [
    "Recording",
    "read_recording",
    "read_csv_recording",
    "read_dynoware",
    "read_tdms",
    "read_mat",
    "detect_format",
    "parse_channels",
    "format_dynoware",
    "CLIP_MIN_RUN",
    "UNIFORM_SAMPLING_TOLERANCE",
]
