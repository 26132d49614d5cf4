"""NI TDMS recordings (read with npTDMS, imported on first use)."""

from __future__ import annotations

import logging
import math
import sys

import numpy as np

from forcecoef.io._common import (_AXES, FORCE_UNITS, Recording, _check_rate, _check_rate_agrees,
                                  _find_channels, _metadata, _unit_factor, _validate,
                                  parse_channels)
from thinwall_base.errors import InputFileError

__all__ = ["read_tdms"]


class _Capture(logging.Handler):
    def __init__(self):
        super().__init__(level=logging.WARNING)
        self.messages = []

    def emit(self, record):
        self.messages.append(record.getMessage())


def read_tdms(path, *, channels=None, rate_Hz: float | None = None):
    """Read an NI TDMS file with npTDMS.

    Channels are looked up in every group by name (``"Fx"``) or as
    ``"group/channel"``; by default the channels named Fx, Fy, Fz. Each
    channel's time axis is ``wf_start_offset + i * wf_increment``, shifted by
    its ``wf_start_time`` relative to the earliest one, so channels that start
    at different times are aligned on absolute time (they must share one
    sample grid) and cut to the interval they all cover. Units come from
    ``unit_string`` (none: taken as N and noted). A file npTDMS can only read
    in part (truncated, corrupt) is refused.

    Parameters and returns as :func:`read_recording`; ``rate_Hz`` is used for
    channels without ``wf_increment``.
    """
    from nptdms import TdmsFile

    source = str(path)
    channels = parse_channels(channels)
    capture = _Capture()
    logger = logging.getLogger("nptdms")
    logger.addHandler(capture)
    # npTDMS also prints its warnings to stderr through its own console
    # handler; they are turned into the one-line error below, so mute it
    console = getattr(getattr(sys.modules.get("nptdms.log"), "log_manager", None),
                      "console_handler", None)
    console_level = console.level if console is not None else None
    if console is not None:
        console.setLevel(logging.CRITICAL + 1)
    try:
        tdms = TdmsFile.read(str(path))
        objects = [(g.name, c) for g in tdms.groups() for c in g.channels()]
        arrays = [np.asarray(c[:], dtype=float) for _, c in objects]
    except FileNotFoundError:
        raise InputFileError(f"{source}: file not found") from None
    except Exception as exc:  # npTDMS raises low-level errors on damaged files
        raise InputFileError(f"{source}: cannot read the TDMS file ({type(exc).__name__}: "
                             f"{' '.join(str(exc).split()) or 'no detail'}); it may be truncated "
                             f"or corrupt") from None
    finally:
        logger.removeHandler(capture)
        if console is not None:
            console.setLevel(console_level)
    if capture.messages:
        raise InputFileError(f"{source}: TDMS file looks truncated or corrupt (npTDMS: "
                             f"{' '.join(capture.messages[0].split())})")
    if not objects:
        raise InputFileError(f"{source}: TDMS file holds no channels")
    names = [f"{g}/{c.name}" for g, c in objects]
    short = [c.name for _, c in objects]
    if channels is not None and any("/" in want for want in channels):
        # "group/channel" names match the full path, plain names the channel name
        picked = []
        for axis, want in zip(_AXES, channels):
            pool = names if "/" in want else short
            hits = [i for i, name in enumerate(pool) if name.lower() == want.lower()]
            if len(hits) != 1:
                problem = "no" if not hits else "more than one"
                raise InputFileError(f"{source}: {problem} channel {want!r} for dynamometer {axis} "
                                     f"(channels: {', '.join(repr(n) for n in names)})")
            picked.append(hits[0])
        if len(set(picked)) != 3:
            raise InputFileError(f"{source}: the same channel is given for two dynamometer axes")
    else:
        picked = _find_channels(short, source, channels)
    notes, conversions, units, factors, series = [], [], {}, [], []
    for k in picked:
        group, channel = objects[k]
        data = arrays[k]
        if data.size < 2:
            raise InputFileError(f"{source}: channel {names[k]!r} holds {data.size} samples; the "
                                 f"file may be truncated")
        props = channel.properties
        unit = str(props.get("unit_string", "") or "")
        units[names[k]] = unit or None
        factors.append(_unit_factor(unit, FORCE_UNITS, "force", names[k], source, notes,
                                    conversions))
        increment = props.get("wf_increment")
        if increment is None:
            if rate_Hz is None:
                raise InputFileError(f"{source}: channel {names[k]!r} has no wf_increment; give the "
                                     f"sampling rate with --rate")
            increment = 1.0 / _check_rate(rate_Hz)
            notes.append(f"{names[k]}: no wf_increment, time from --rate {rate_Hz:g} Hz")
        increment = float(increment)
        if not (math.isfinite(increment) and increment > 0):
            raise InputFileError(f"{source}: channel {names[k]!r}: wf_increment {increment!r} is "
                                 f"not a positive time step")
        offset = float(props.get("wf_start_offset", 0.0) or 0.0)
        start_time = props.get("wf_start_time")
        series.append((data, increment, offset, start_time))
    time, forces = _align_tdms(series, [names[k] for k in picked], source)
    forces = forces * np.array(factors)
    _validate(time, forces, names=["time"] + [names[k] for k in picked], source=source)
    recording = Recording(time_s=time, forces_N=forces, channels=tuple(short[k] for k in picked),
                          source=source)
    _check_rate_agrees(recording, rate_Hz, source, has_time=True)
    header = {names[k]: {key: str(v) for key, v in objects[k][1].properties.items()}
              for k in picked}
    meta = _metadata("tdms", recording, names, picked, None, units, conversions, header, notes)
    return recording, meta


def _align_tdms(series, names, source):
    """Common time axis of channels that may start at different absolute times."""
    increments = np.array([s[1] for s in series])
    if np.any(np.abs(increments - increments[0]) > 1e-9 * increments[0]):
        raise InputFileError(f"{source}: channels {names} are sampled at different rates "
                             f"(wf_increment {', '.join(f'{v:g}' for v in increments)} s)")
    dt = float(increments[0])
    starts = np.array([s[2] for s in series], dtype=float)
    times = [s[3] for s in series]
    if all(t is not None for t in times):
        stamps = np.array([np.datetime64(t, "ns") for t in times])
        starts = starts + (stamps - stamps.min()).astype("timedelta64[ns]").astype(float) * 1e-9
    common = float(starts.max())
    shift = (common - starts) / dt
    first = np.rint(shift).astype(int)
    if np.any(np.abs(shift - first) > 1e-3):
        raise InputFileError(f"{source}: channels {names} do not share one sample grid (start "
                             f"times differ by a fraction of the {dt:g} s sample interval)")
    lengths = np.array([s[0].size for s in series]) - first
    n = int(lengths.min())
    if n < 2:
        raise InputFileError(f"{source}: channels {names} do not overlap in time")
    forces = np.column_stack([s[0][f:f + n] for s, f in zip(series, first)])
    return common + np.arange(n) * dt, forces
