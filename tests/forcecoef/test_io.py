"""Tests of the dynamometer readers (forcecoef.io), the axis mapping and the trial table."""

from __future__ import annotations

import os
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from forcecoef.axes import DEFAULT_DYNO_AXES, parse_dyno_axes
from forcecoef.io import (CLIP_MIN_RUN, Recording, detect_format, format_dynoware, read_dynoware,
                          read_recording, read_tdms)
from forcecoef.trials import read_trial_table
from thinwall_base.errors import InputFileError, InvalidParameterError

# the shared data sit beside the checkout (../shared), as in CI; THINWALL_SHARED names
# another place (a worktree of the checkout)
REAL = Path(os.environ.get("THINWALL_SHARED", Path(__file__).resolve().parents[3] / "shared")) \
    / "data" / "dynoware-slot-6000rpm"
REAL_FILES = {300: 8.0, 600: 5.0, 900: 3.0, 1200: 2.0, 1500: 2.0}   # feed speed -> start [s]
needs_real = pytest.mark.skipif(not REAL.is_dir(), reason="shared real DynoWare exports absent")


def signal(n=400, rate=1000.0, start=0.0, seed=0):
    """Noisy periodic forces (never flat at an extreme) on a uniform time axis."""
    rng = np.random.default_rng(seed)
    t = start + np.arange(n) / rate
    f = np.column_stack([100 * np.sin(2 * np.pi * 20 * t), 50 + 30 * np.cos(2 * np.pi * 20 * t),
                         -20 + 5 * np.sin(2 * np.pi * 40 * t)]) + rng.normal(0, 0.3, (n, 3))
    return t, f


def write_csv(path, header, rows, delimiter=",", decimals=6, preamble=""):
    lines = [delimiter.join(header)]
    for row in rows:
        lines.append(delimiter.join(f"{v:.{decimals}f}" if isinstance(v, float) else str(v)
                                    for v in row))
    path.write_text(preamble + "\n".join(lines) + "\n")
    return path


# ----------------------------------------------------------------------------- real DynoWare

@needs_real
@pytest.mark.parametrize("feed_speed, start", sorted(REAL_FILES.items()))
def test_reads_real_dynoware_exports_as_they_are(feed_speed, start):
    path = REAL / f"6-n6000f{feed_speed}ap3ae25.csv"
    recording, meta = read_recording(path)
    assert meta["format"] == "dynoware"
    assert recording.time_s[0] == pytest.approx(start, abs=1e-12)   # absolute window start kept
    assert recording.n_samples == 10001
    assert recording.sample_rate_Hz == pytest.approx(10000.0, rel=1e-9)
    assert recording.channels == ("Fx", "Fy", "Fz")
    assert meta["header"]["Samples per channel"] == "500001"        # whole recording, kept as is
    assert meta["header_sample_rate_Hz"] == 10000.0
    assert meta["units"] == {"Fx": "N", "Fy": "N", "Fz": "N", "Time": "s"}
    assert meta["conversions"] == [] and meta["notes"] == []
    # first data row of the file, straight from its text
    first = path.read_text().splitlines()[20].split(",")
    assert recording.forces_N[0] == pytest.approx([float(v) for v in first[1:]])


# ----------------------------------------------------------------------------- DynoWare traps

def dynoware_text(*, delimiter=",", decimal=".", names=("Time", "Fx", "Fy", "Fz"),
                  units=("s", "N", "N", "N"), cycles="1", date=" ", start=2.0, n=300, rate=1000.0,
                  measuring="50", extra=None):
    t, f = signal(n=n, rate=rate, start=start)
    cols = [t] + [f[:, k] for k in range(3)]
    if extra is not None:
        cols.insert(1, extra(t))
    header = [f"DynoWare{delimiter}Version 3.2.5.0"]
    fields = [("Path:", "C:\\data\\"), ("Filename:", "x.dwd"), ("Config ID:", "x.cfg"),
              ("Setup ID:", "0"), ("Manipulated:", "0"), ("Filename 1:", " "), ("Filename 2:", " "),
              ("Date:", date), ("Time:", " "), ("Sampling rate [Hz]:", f"{rate:g}"),
              ("Measuring time [s]:", measuring), ("Delay time [s]:", "0"),
              ("Cycle time [s]:", "0"), ("Cycles:", cycles), ("Samples per channel:", "50001"),
              ("Cycle interval:", "0"), ("Cycle No:", "1")]
    header += [f"{k}{delimiter}{v}" for k, v in fields]
    header += [delimiter.join(names), delimiter.join(units)]
    body = []
    for i in range(n):
        cells = [f"{c[i]:.4f}" for c in cols]
        if decimal == ",":
            cells = [c.replace(".", ",") for c in cells]
        body.append(delimiter.join(cells))
    return "\n".join(header + body) + "\n", t, f


def test_dynoware_date_with_commas_is_split_on_the_first_delimiter_only(tmp_path):
    text, t, f = dynoware_text(date="Tuesday, January 15, 2019")
    path = tmp_path / "a.csv"
    path.write_text(text)
    recording, meta = read_dynoware(path)
    assert meta["header"]["Date"] == "Tuesday, January 15, 2019"
    np.testing.assert_allclose(recording.time_s, np.round(t, 4), atol=1e-12)
    np.testing.assert_allclose(recording.forces_N, np.round(f, 4), atol=1e-9)


@pytest.mark.parametrize("delimiter", [";", "\t"])
def test_dynoware_decimal_comma_with_semicolon_or_tab(tmp_path, delimiter):
    text, t, f = dynoware_text(delimiter=delimiter, decimal=",", measuring="0,3")
    path = tmp_path / "b.txt"
    path.write_text(text)
    recording, meta = read_recording(path)
    assert meta["decimal"] == "," and meta["delimiter"] == delimiter
    np.testing.assert_allclose(recording.forces_N, np.round(f, 4), atol=1e-9)
    assert recording.time_s[0] == pytest.approx(2.0)


def test_dynoware_comma_delimiter_with_decimal_comma_header_is_refused(tmp_path):
    text, _, _ = dynoware_text(measuring="0,3")
    path = tmp_path / "c.csv"
    path.write_text(text)
    with pytest.raises(InputFileError, match=r"c\.csv: header 'Measuring time \[s\]:' .*ambiguous"):
        read_recording(path)


def test_dynoware_comma_delimiter_with_decimal_comma_data_is_refused(tmp_path):
    text, _, _ = dynoware_text(decimal=",")      # header values are integers: only data show it
    path = tmp_path / "d.csv"
    path.write_text(text.replace("0,3", "0"))
    with pytest.raises(InputFileError, match=r"d\.csv: line 21 has 8 fields, expected 4; decimal "
                                             r"commas with a comma delimiter are ambiguous"):
        read_recording(path)


def test_dynoware_multi_cycle_export_is_refused(tmp_path):
    text, _, _ = dynoware_text(cycles="3")
    path = tmp_path / "e.csv"
    path.write_text(text)
    with pytest.raises(InputFileError, match=r"e\.csv: multi-cycle DynoWare export \(Cycles: 3\)"):
        read_recording(path)


def test_dynoware_user_named_channels(tmp_path):
    text, t, f = dynoware_text(names=("Time", "kladivo", "AFx", "AFy", "AFz"),
                               units=("s", "g", "N", "N", "N"), extra=lambda t: 0 * t + 1.5)
    path = tmp_path / "hammer.csv"
    path.write_text(text)
    with pytest.raises(InputFileError, match=r"hammer\.csv: no channel 'Fx' for dynamometer X "
                                             r"\(channels: 'Time', 'kladivo', 'AFx', 'AFy', 'AFz'\); "
                                             r"name the force channels with --channels"):
        read_recording(path)
    recording, meta = read_recording(path, channels="AFx,AFy,AFz")
    assert recording.channels == ("AFx", "AFy", "AFz")
    assert meta["channels"] == {"X": "AFx", "Y": "AFy", "Z": "AFz"}
    np.testing.assert_allclose(recording.forces_N, np.round(f, 4), atol=1e-9)
    with pytest.raises(InputFileError, match=r"column 'kladivo' is in 'g', not a force unit"):
        read_recording(path, channels=("kladivo", "AFy", "AFz"))


def test_dynoware_kilonewton_channels_are_converted_and_recorded(tmp_path):
    text, _, f = dynoware_text(units=("s", "kN", "kN", "kN"))
    path = tmp_path / "kn.csv"
    path.write_text(text)
    recording, meta = read_recording(path)
    np.testing.assert_allclose(recording.forces_N, 1000 * np.round(f, 4), atol=1e-6)
    assert meta["conversions"] == ["Fx: kN -> N (x1000)", "Fy: kN -> N (x1000)",
                                   "Fz: kN -> N (x1000)"]


def test_format_dynoware_round_trip(tmp_path):
    t, f = signal(n=250, rate=2000.0, start=8.0)
    original = Recording(time_s=t, forces_N=f, channels=("Fx", "Fy", "Fz"), source="x")
    path = tmp_path / "round.txt"
    path.write_text(format_dynoware(original, header={"Date": "Monday, May 6, 2024"},
                                    time_decimals=4, force_decimals=3))
    recording, meta = read_recording(path)
    assert meta["format"] == "dynoware" and meta["header"]["Date"] == "Monday, May 6, 2024"
    np.testing.assert_allclose(recording.time_s, t, atol=5e-5)
    np.testing.assert_allclose(recording.forces_N, f, atol=5e-4)


# ----------------------------------------------------------------------------- plain CSV

@pytest.mark.parametrize("header, time_factor, force_factor", [
    (("time_s", "Fx", "Fy", "Fz"), 1.0, 1.0),
    (("Time", "Fx_N", "Fy_N", "Fz_N"), 1.0, 1.0),
    (("t [s]", "Fx [N]", "Fy [N]", "Fz [N]"), 1.0, 1.0),
    (("TIME", "FX", "fy", "Fz (N)"), 1.0, 1.0),
    (("time_ms", "Fx [kN]", "Fy [kN]", "Fz [kN]"), 1e-3, 1e3),
])
def test_csv_header_variants(tmp_path, header, time_factor, force_factor):
    t, f = signal(start=1.5)
    rows = np.column_stack([t / time_factor, f / force_factor])
    path = write_csv(tmp_path / "r.csv", header, [tuple(map(float, r)) for r in rows], decimals=9)
    recording, meta = read_recording(path)
    assert meta["format"] == "csv"
    np.testing.assert_allclose(recording.time_s, t, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(recording.forces_N, f, rtol=1e-6, atol=1e-6)
    assert recording.time_s[0] == pytest.approx(1.5)


def test_csv_semicolon_decimal_comma_comments_and_column_order(tmp_path):
    t, f = signal()
    lines = ["# exported by a test rig", "# operator: someone", "Fz [N];time_s;Fy [N];Fx [N]"]
    for i in range(t.size):
        lines.append(";".join(f"{v:.6f}".replace(".", ",") for v in (f[i, 2], t[i], f[i, 1], f[i, 0])))
    path = tmp_path / "eu.csv"
    path.write_text("\n".join(lines) + "\n")
    recording, meta = read_recording(path)
    np.testing.assert_allclose(recording.forces_N, f, atol=1e-6)
    assert meta["header"]["comments"] == ["exported by a test rig", "operator: someone"]
    assert meta["header"]["decimal"] == ","


def test_csv_without_time_column_needs_a_rate(tmp_path):
    _, f = signal()
    path = write_csv(tmp_path / "norate.csv", ("Fx", "Fy", "Fz"), [tuple(map(float, r)) for r in f])
    with pytest.raises(InputFileError, match=r"norate\.csv: no time column .* give the sampling "
                                             r"rate with --rate"):
        read_recording(path)
    recording, meta = read_recording(path, rate_Hz=2000.0)
    assert recording.sample_rate_Hz == pytest.approx(2000.0)
    assert recording.time_s[0] == 0.0 and any("--rate 2000 Hz" in n for n in meta["notes"])


def test_csv_rate_contradicting_the_time_column_is_refused(tmp_path):
    t, f = signal(rate=1000.0)
    path = write_csv(tmp_path / "r.csv", ("time_s", "Fx", "Fy", "Fz"),
                     [tuple(map(float, r)) for r in np.column_stack([t, f])])
    with pytest.raises(InputFileError, match=r"r\.csv: the time column gives 1000 Hz but --rate is "
                                             r"500 Hz"):
        read_recording(path, rate_Hz=500.0)


def test_detects_format_by_content_not_extension(tmp_path):
    text, _, _ = dynoware_text()
    (tmp_path / "dyno.dat").write_text(text)
    assert detect_format(tmp_path / "dyno.dat") == "dynoware"
    tdms = write_tdms(tmp_path / "looks_like.csv")
    assert detect_format(tdms) == "tdms"
    recording, meta = read_recording(tdms)
    assert meta["format"] == "tdms" and recording.n_samples == 500
    (tmp_path / "junk.csv").write_bytes(b"\x00\x01\x02binary")
    with pytest.raises(InputFileError, match=r"junk\.csv: binary file of unknown format"):
        read_recording(tmp_path / "junk.csv")
    with pytest.raises(InputFileError, match=r"missing\.csv: file not found"):
        read_recording(tmp_path / "missing.csv")


# ----------------------------------------------------------------------------- bad CSV content

BASE_HEADER = ("time_s", "Fx", "Fy", "Fz")


def base_rows(n=300):
    t, f = signal(n=n)
    return [[f"{t[i]:.4f}"] + [f"{v:.3f}" for v in f[i]] for i in range(n)]


def write_rows(path, rows, header=BASE_HEADER):
    path.write_text(",".join(header) + "\n" + "\n".join(",".join(r) for r in rows) + "\n")
    return path


@pytest.mark.parametrize("header, message", [
    (("time_s", "Fx", "Fy"), r"no channel 'Fz' for dynamometer Z \(channels: 'time_s', 'Fx', 'Fy'\)"),
    (("time_s", "Fx", "Fy", "Fz", "Fx_N"), r"channel 'Fx' for dynamometer X is ambiguous: columns "
                                           r"'Fx', 'Fx_N'"),
    (("time_s", "Fx", "Fy", "Fz", "fz"), r"duplicate column names \['Fz', 'fz'\]"),
    (("time_s", "t", "Fx", "Fy", "Fz"), r"more than one time column: 'time_s', 't'"),
    (("time_s", "Fx [V]", "Fy", "Fz"), r"column 'Fx \[V\]' is in 'V', not a force unit \(N, kN\)"),
    (("time [min]", "Fx", "Fy", "Fz"), r"column 'time \[min\]' is in 'min', not a time unit"),
])
def test_csv_channel_errors(tmp_path, header, message):
    rows = [r + ["1.0"] * (len(header) - 4) for r in base_rows()]
    rows = [r[:len(header)] for r in rows]
    path = write_rows(tmp_path / "bad.csv", rows, header)
    with pytest.raises(InputFileError, match=r"bad\.csv: " + message):
        read_recording(path)


@pytest.mark.parametrize("row, col, cell, message", [
    (5, 2, "abc", r"line 7, column 'Fy': 'abc' is not a number"),
    (9, 3, "", r"line 11, column 'Fz': empty cell"),
    (0, 1, "nan", r"line 2, column 'Fx': nan \(NaN/Inf not allowed\)"),
    (120, 3, "inf", r"line 122, column 'Fz': inf \(NaN/Inf not allowed\)"),
    (40, 0, "0.0390", r"line 42: time 0.039 s duplicated"),
    (40, 0, "0.0300", r"line 42: time not increasing \(0.03 s after 0.039 s\)"),
    (40, 0, "0.0405", r"line 42: non-uniform sampling"),
])
def test_csv_bad_cells_name_line_and_column(tmp_path, row, col, cell, message):
    rows = base_rows()
    rows[row][col] = cell
    path = write_rows(tmp_path / "cells.csv", rows)
    with pytest.raises(InputFileError, match=r"cells\.csv: " + message):
        read_recording(path)


def test_csv_dropped_sample_is_non_uniform_sampling(tmp_path):
    rows = base_rows()
    del rows[100]
    with pytest.raises(InputFileError, match=r"line 102: non-uniform sampling \(interval 0.002 s"):
        read_recording(write_rows(tmp_path / "gap.csv", rows))


def test_csv_ragged_and_empty_files(tmp_path):
    rows = base_rows()
    rows[3] = rows[3][:3]
    with pytest.raises(InputFileError, match=r"ragged\.csv: line 5 has 3 fields, expected 4"):
        read_recording(write_rows(tmp_path / "ragged.csv", rows))
    (tmp_path / "empty.csv").write_text("\n\n")
    with pytest.raises(InputFileError, match=r"empty\.csv: empty file"):
        read_recording(tmp_path / "empty.csv")
    (tmp_path / "header.csv").write_text("time_s,Fx,Fy,Fz\n")
    with pytest.raises(InputFileError, match=r"header\.csv: no data rows"):
        read_recording(tmp_path / "header.csv")
    (tmp_path / "nohead.csv").write_text("0,1,2,3\n0.1,1,2,3\n")
    with pytest.raises(InputFileError, match=r"nohead\.csv: line 1: column names expected"):
        read_recording(tmp_path / "nohead.csv")


@settings(deadline=None, max_examples=25)
@given(row=st.integers(0, 299), col=st.integers(0, 3),
       token=st.sampled_from(["x", "1.2.3", "--", "N/A", "1e", "12a"]))
def test_any_non_numeric_cell_is_located(tmp_path_factory, row, col, token):
    rows = base_rows()
    rows[row][col] = token
    path = write_rows(tmp_path_factory.mktemp("fuzz") / "f.csv", rows)
    with pytest.raises(InputFileError, match=rf"f\.csv: line {row + 2}, column "
                                             rf"'{BASE_HEADER[col]}': '{re.escape(token)}' is not a number"):
        read_recording(path)


# ----------------------------------------------------------------------------- clipping

def test_clipped_channel_is_refused(tmp_path):
    rows = base_rows()
    fy = np.array([float(r[2]) for r in rows])
    limit = np.quantile(fy, 0.9)
    for r in rows:
        if float(r[2]) > limit:
            r[2] = f"{limit:.3f}"   # an amplifier at the end of its range
    with pytest.raises(InputFileError, match=r"clip\.csv: column 'Fy' looks clipped \(saturated\): "
                                             r"its maximum [\d.]+ is held for \d+ consecutive "
                                             r"samples from line \d+"):
        read_recording(write_rows(tmp_path / "clip.csv", rows))


def test_clipping_criterion_boundaries(tmp_path):
    rows = base_rows()
    fz = np.array([float(r[3]) for r in rows])
    low = fz.min() - 5.0
    for r in rows[50:50 + CLIP_MIN_RUN - 1]:        # one sample short of the criterion
        r[3] = f"{low:.3f}"
    read_recording(write_rows(tmp_path / "short_run.csv", rows))
    rows[50 + CLIP_MIN_RUN - 1][3] = f"{low:.3f}"
    with pytest.raises(InputFileError, match=rf"column 'Fz' looks clipped .* minimum {low:g} is held "
                                             rf"for {CLIP_MIN_RUN} consecutive samples from line 52"):
        read_recording(write_rows(tmp_path / "run.csv", rows))
    # a noise-free simulated signal out of the cut sits at exactly 0: that is no sensor limit
    zero = base_rows()
    for r in zero[:100]:
        r[1], r[2], r[3] = "0", "0", "0"
    for r in zero[100:]:
        r[3] = str(abs(float(r[3])) + 1.0)
    read_recording(write_rows(tmp_path / "zeros.csv", zero))


# ----------------------------------------------------------------------------- TDMS

def write_tdms(path, *, starts_us=(0, 0, 0), n=500, unit="N", increment=1e-3, channels=None,
               offsets=(0.0, 0.0, 0.0), with_increment=True):
    from nptdms import ChannelObject, TdmsWriter

    _, f = signal(n=n, rate=1 / increment)
    t0 = np.datetime64("2024-03-01T10:00:00.000000")
    names = channels or ("Fx", "Fy", "Fz")
    objects = []
    for k, name in enumerate(names):
        props = {"wf_start_offset": offsets[k], "wf_start_time": t0 + np.timedelta64(starts_us[k], "us"),
                 "unit_string": unit}
        if with_increment:
            props["wf_increment"] = increment
        objects.append(ChannelObject("Forces", name, f[:, k], properties=props))
    objects.append(ChannelObject("Other", "Temperature", np.full(n, 21.5),
                                 properties={"wf_increment": increment, "unit_string": "degC"}))
    with TdmsWriter(str(path)) as writer:
        writer.write_segment(objects)
    return path


def test_tdms_reads_aligned_channels(tmp_path):
    path = write_tdms(tmp_path / "a.tdms")
    recording, meta = read_tdms(path)
    _, f = signal(n=500, rate=1000.0)
    np.testing.assert_allclose(recording.forces_N, f, rtol=1e-12)
    assert recording.sample_rate_Hz == pytest.approx(1000.0)
    assert meta["units"] == {"Forces/Fx": "N", "Forces/Fy": "N", "Forces/Fz": "N"}


def test_tdms_channels_starting_at_different_times_are_aligned(tmp_path):
    # Fy starts 2 samples, Fz 5 samples after Fx: the common interval starts with Fz
    path = write_tdms(tmp_path / "late.tdms", starts_us=(0, 2000, 5000))
    recording, meta = read_tdms(path)
    _, f = signal(n=500, rate=1000.0)
    assert recording.n_samples == 495
    assert recording.time_s[0] == pytest.approx(0.005)
    np.testing.assert_allclose(recording.forces_N[:, 0], f[5:500, 0])
    np.testing.assert_allclose(recording.forces_N[:, 1], f[3:498, 1])
    np.testing.assert_allclose(recording.forces_N[:, 2], f[0:495, 2])


def test_tdms_channels_off_the_common_grid_are_refused(tmp_path):
    path = write_tdms(tmp_path / "grid.tdms", starts_us=(0, 500, 0))
    with pytest.raises(InputFileError, match=r"grid\.tdms: channels .* do not share one sample grid"):
        read_tdms(path)


def test_tdms_units_names_and_rate(tmp_path):
    path = write_tdms(tmp_path / "kn.tdms", unit="kN", channels=("Force X", "Force Y", "Force Z"))
    with pytest.raises(InputFileError, match=r"kn\.tdms: no channel 'Fx' .*--channels"):
        read_tdms(path)
    recording, meta = read_recording(path, channels=("Forces/Force X", "Force Y", "Force Z"))
    _, f = signal(n=500, rate=1000.0)
    np.testing.assert_allclose(recording.forces_N, 1000 * f, rtol=1e-12)
    assert "Forces/Force X: kN -> N (x1000)" in meta["conversions"]
    with pytest.raises(InputFileError, match=r"column 'Other/Temperature' is in 'degC', not a force "
                                             r"unit"):
        read_recording(path, channels=("Temperature", "Force Y", "Force Z"))
    bare = write_tdms(tmp_path / "bare.tdms", with_increment=False)
    with pytest.raises(InputFileError, match=r"bare\.tdms: channel 'Forces/Fx' has no wf_increment; "
                                             r"give the sampling rate with --rate"):
        read_tdms(bare)
    recording, meta = read_tdms(bare, rate_Hz=1000.0)
    assert recording.sample_rate_Hz == pytest.approx(1000.0)


def test_tdms_truncated_or_corrupt_files_give_a_clear_message(tmp_path):
    data = write_tdms(tmp_path / "full.tdms").read_bytes()
    (tmp_path / "half.tdms").write_bytes(data[: len(data) // 2])
    with pytest.raises(InputFileError, match=r"half\.tdms: TDMS file looks truncated or corrupt"):
        read_recording(tmp_path / "half.tdms")
    (tmp_path / "head.tdms").write_bytes(data[:60])
    with pytest.raises(InputFileError, match=r"head\.tdms: (cannot read the TDMS file|TDMS file looks "
                                             r"truncated)"):
        read_recording(tmp_path / "head.tdms")
    (tmp_path / "junk.tdms").write_bytes(b"TDSm" + bytes(range(256)) * 4)
    with pytest.raises(InputFileError, match=r"junk\.tdms: (cannot read the TDMS file|TDMS file looks "
                                             r"truncated)"):
        read_recording(tmp_path / "junk.tdms")


# ----------------------------------------------------------------------------- Recording

def test_recording_is_frozen_and_read_only():
    t, f = signal(n=10)
    recording = Recording(time_s=t, forces_N=f)
    with pytest.raises(ValueError):
        recording.forces_N[0, 0] = 1.0
    with pytest.raises(AttributeError):
        recording.source = "x"
    with pytest.raises(InvalidParameterError, match=r"forces_N must have shape \(10, 3\)"):
        Recording(time_s=t, forces_N=f[:, :2])


# ----------------------------------------------------------------------------- axis mapping

@pytest.mark.parametrize("text, matrix", [
    ("-x,-y,-z", [[-1, 0, 0], [0, -1, 0], [0, 0, -1]]),
    ("+y,+x,+z", [[0, 1, 0], [1, 0, 0], [0, 0, 1]]),
    ("+y,+x,-z", [[0, 1, 0], [1, 0, 0], [0, 0, -1]]),   # a reflection: parsed, the fit warns
    ("+y -x -z", [[0, 1, 0], [-1, 0, 0], [0, 0, -1]]),
    ("Z;x;-Y", [[0, 0, 1], [1, 0, 0], [0, -1, 0]]),
])
def test_dyno_axes_parse(text, matrix):
    axes = parse_dyno_axes(text)
    np.testing.assert_array_equal(axes.matrix, matrix)
    assert parse_dyno_axes(str(axes)) == axes
    forces = np.array([[1.0, 2.0, 3.0], [-4.0, 5.0, 0.5]])
    np.testing.assert_allclose(axes.to_tool(forces), forces @ np.array(matrix).T)
    np.testing.assert_allclose(axes.to_dyno(axes.to_tool(forces)), forces)


def test_default_dyno_axes_is_force_on_the_workpiece_in_the_tool_frame():
    np.testing.assert_array_equal(DEFAULT_DYNO_AXES.to_tool([1.0, -2.0, 3.0]), [-1.0, 2.0, -3.0])


@pytest.mark.parametrize("text, message", [
    ("x,y", r"--dyno-axes: expected three signed axes"),
    ("x,x,z", r"--dyno-axes: each of x, y, z must appear exactly once"),
    ("+a,y,z", r"--dyno-axes: each entry must be x, y or z"),
])
def test_dyno_axes_errors(text, message):
    with pytest.raises(InvalidParameterError, match=message):
        parse_dyno_axes(text)


# ----------------------------------------------------------------------------- trial table

TRIAL_HEADER = ("file,rpm,feed_mm_per_tooth,axial_depth_mm,radial_depth_mm,milling,flutes,"
                "diameter_mm,helix_deg")


def trial_table(tmp_path, rows, header=TRIAL_HEADER, files=("a.csv", "b.csv")):
    for name in files:
        (tmp_path / name).write_text("time_s,Fx,Fy,Fz\n")
    path = tmp_path / "trials.csv"
    path.write_text(header + "\n" + "\n".join(rows) + "\n")
    return path


def test_trial_table_reads_rows_groups_and_axes(tmp_path):
    path = trial_table(tmp_path, [
        "a.csv,1300,0.05,2,12,down,3,12,35,,,,",
        "b.csv,1300,0.1,2,12,Down,3,12,-35,,,slow,\"+y,+x,+z\"",
    ], header=TRIAL_HEADER + ",start_s,end_s,group,dyno_axes")
    first, second = read_trial_table(path, dyno_axes="+y -x -z")
    assert first.file == tmp_path / "a.csv" and first.line == 2
    assert first.group == "1300" and str(first.dyno_axes) == "+y,-x,-z"   # default from the option
    assert second.group == "slow" and str(second.dyno_axes) == "+y,+x,+z"  # the row overrides it
    assert second.cut.milling == "down" and second.tool.helix_deg == -35
    assert first.start_s is None and first.end_s is None


@pytest.mark.parametrize("row, message", [
    ("a.csv,abc,0.05,2,12,down,3,12,35", r"line 2, column 'rpm': 'abc' is not a number"),
    ("a.csv,1300,,2,12,down,3,12,35", r"line 2, column 'feed_mm_per_tooth': empty"),
    ("a.csv,1300,-0.05,2,12,down,3,12,35", r"line 2: Cut.feed_mm_per_tooth must be > 0 mm"),
    ("a.csv,1300,0.05,0,12,down,3,12,35", r"line 2: Cut.axial_depth_mm must be > 0 mm"),
    ("a.csv,0,0.05,2,12,down,3,12,35", r"line 2: Cut.rpm must be > 0 rev/min"),
    ("a.csv,1300,0.05,2,13,down,3,12,35", r"line 2: Cut.radial_depth_mm \(13 mm\) exceeds the tool "
                                          r"diameter \(12 mm\)"),
    ("a.csv,1300,0.05,2,12,down,0,12,35", r"line 2: Tool.flutes must be an integer >= 1"),
    ("a.csv,1300,0.05,2,12,down,2.5,12,35", r"line 2, column 'flutes': '2.5' is not a whole number"),
    ("a.csv,1300,0.05,2,12,side,3,12,35", r"line 2: Cut.milling must be 'up' or 'down'"),
    ("a.csv,1300,0.05,2,12,down,3,-12,35", r"line 2: Tool.diameter_mm must be > 0 mm"),
    ("a.csv,1300,0.05,2,12,down,3,12,inf", r"line 2, column 'helix_deg': 'inf' is not finite"),
    ("nothere.csv,1300,0.05,2,12,down,3,12,35", r"line 2, column 'file': nothere.csv not found"),
    ("a.csv,1300,0.05,2,12,down,3,12", r"line 2 has 8 fields, expected 9"),
])
def test_trial_table_bad_rows(tmp_path, row, message):
    path = trial_table(tmp_path, [row])
    with pytest.raises(InputFileError, match=r"trials\.csv: " + message):
        read_trial_table(path)


@pytest.mark.parametrize("header, row, message", [
    (TRIAL_HEADER.replace(",helix_deg", ""), "a.csv,1300,0.05,2,12,down,3,12",
     r"line 1: missing columns \['helix_deg'\]"),
    (TRIAL_HEADER + ",rpm", "a.csv,1300,0.05,2,12,down,3,12,35,1", r"line 1: duplicate columns \['rpm'\]"),
    (TRIAL_HEADER + ",start_s,end_s", "a.csv,1300,0.05,2,12,down,3,12,35,2,1",
     r"line 2: end_s \(1 s\) must be after start_s \(2 s\)"),
    (TRIAL_HEADER + ",dyno_axes", "a.csv,1300,0.05,2,12,down,3,12,35,x y",
     r"line 2: column 'dyno_axes': expected three signed axes"),
])
def test_trial_table_bad_columns(tmp_path, header, row, message):
    path = trial_table(tmp_path, [row], header=header)
    with pytest.raises(InputFileError, match=r"trials\.csv: " + message):
        read_trial_table(path)


def test_trial_table_missing_or_empty(tmp_path):
    with pytest.raises(InputFileError, match=r"none\.csv: trial table not found"):
        read_trial_table(tmp_path / "none.csv")
    path = trial_table(tmp_path, [])
    path.write_text(TRIAL_HEADER + "\n")
    with pytest.raises(InputFileError, match=r"trials\.csv: the trial table has no trials"):
        read_trial_table(path)


def test_half_sample_jump_printed_with_an_extra_decimal_is_non_uniform(tmp_path):
    # 10 kHz printed to 4 decimals, then a 0.5-sample jump printed with 5: the
    # resolution must come from every cell, or the jump hides in the one-unit slack
    t = np.arange(400) / 10000.0
    t[200:] += 0.00005
    path = tmp_path / "jump.csv"
    path.write_text("time_s,Fx,Fy,Fz\n" + "".join(
        f"{v:.6g},{np.sin(k):.4f},{np.cos(k):.4f},{0.1 * np.sin(2 * k):.4f}\n"
        for k, v in enumerate(t)))
    with pytest.raises(InputFileError, match=r"jump\.csv: line 202: non-uniform sampling"):
        read_recording(path)
