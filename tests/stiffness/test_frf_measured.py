"""Measured FRFs: UFF 58 and CSV readers/writers, unit conversion, trimming, one-line errors."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stiffness.frf import ModalFRF
from stiffness.frf_measured import (CSV_UNITS, MeasuredFRF, from_receptance_mm_per_N, read_frf, read_frf_points,
                                    to_receptance_mm_per_N, write_frf_csv, write_frf_uff)
from thinwall_base.errors import InputFileError, InvalidParameterError, OutputExistsError

TWO_MODES = ModalFRF(natural_frequency_Hz=[420.0, 1650.0], damping_ratio=[0.02, 0.03],
                     modal_compliance_mm_per_N=[2e-4, 3e-5], residual_mm_per_N=1e-5)


def synthetic(freq_Hz, coherence=None):
    return MeasuredFRF(freq_Hz=freq_Hz, receptance_mm_per_N=TWO_MODES.receptance_mm_per_N(freq_Hz),
                       coherence=coherence, source="synthetic")


def assert_one_line_naming(exc_info, *names):
    text = str(exc_info.value)
    assert "\n" not in text
    for name in names:
        assert name in text, f"{name!r} not in {text!r}"


# --------------------------------------------------------------------------- round trips

@pytest.mark.parametrize("unit", ["m_per_N", "m_per_s_per_N", "m_per_s2_per_N"])
def test_uff_round_trip_on_a_regular_grid(tmp_path, unit):
    # 0.5 Hz steps are exact in E13.5, so only the E20.12 data precision remains: rtol 1e-10
    f = np.arange(0.5, 2500.0, 0.5)
    coherence = np.linspace(0.81, 1.0, f.size)
    frf = synthetic(f, coherence)
    path = write_frf_uff(tmp_path / "tap.uff", frf, unit=unit)
    back = read_frf(path, coherence_min=None)
    np.testing.assert_array_equal(back.freq_Hz, f)
    np.testing.assert_allclose(back.receptance_mm_per_N, frf.receptance_mm_per_N, rtol=1e-10)
    np.testing.assert_allclose(back.coherence, coherence, rtol=1e-10)


def test_uff_round_trip_on_an_uneven_grid_keeps_six_digits_of_frequency(tmp_path):
    # pyuff writes an uneven abscissa as E13.5: 6 significant digits, relative error <= 5e-6
    f = np.geomspace(10.0, 2500.0, 600)
    frf = synthetic(f)
    back = read_frf(write_frf_uff(tmp_path / "tap.unv", frf), coherence_min=None)
    assert not np.array_equal(back.freq_Hz, f)  # rounded, so the tolerance below is the format's
    np.testing.assert_allclose(back.freq_Hz, f, rtol=5e-6)
    np.testing.assert_allclose(back.receptance_mm_per_N, frf.receptance_mm_per_N, rtol=1e-10)


def test_uff_writer_refuses_frequencies_the_format_would_merge(tmp_path):
    frf = synthetic(np.array([1000.0, 1000.001, 1001.0]))
    with pytest.raises(InvalidParameterError, match="6 significant digits"):
        write_frf_uff(tmp_path / "tap.uff", frf)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("unit", sorted(CSV_UNITS))
@pytest.mark.parametrize("form", ["re_im", "mag_phase"])
def test_csv_round_trip(tmp_path, unit, form):
    f = np.linspace(1.0, 2000.0, 500)
    frf = synthetic(f, np.full(f.size, 0.9))
    back = read_frf(write_frf_csv(tmp_path / "tap.csv", frf, unit=unit, form=form))
    np.testing.assert_allclose(back.freq_Hz, f, rtol=1e-15)
    np.testing.assert_allclose(back.receptance_mm_per_N, frf.receptance_mm_per_N, rtol=1e-12)
    header = (tmp_path / "tap.csv").read_text().splitlines()[1]
    assert header.startswith(f"freq_Hz,{'re' if form == 're_im' else 'mag'}_{unit},") and header.endswith("coherence")


# --------------------------------------------------------------------------- conversions

@settings(max_examples=60, deadline=None)
@given(f=st.floats(0.01, 1e5), re=st.floats(-1e3, 1e3), im=st.floats(-1e3, 1e3),
       kind=st.sampled_from(["displacement", "velocity", "acceleration"]), to_mm=st.sampled_from([1.0, 1e3]))
def test_mobility_and_accelerance_conversions_round_trip(f, re, im, kind, to_mm):
    h = complex(re, im)
    there = from_receptance_mm_per_N(f, h, kind, to_mm)
    back = to_receptance_mm_per_N(f, there, kind, to_mm)
    assert abs(back - h) <= 1e-12 * max(abs(h), 1e-300)


@settings(max_examples=40, deadline=None)
@given(f=st.floats(0.1, 1e4), h=st.complex_numbers(min_magnitude=1e-9, max_magnitude=1e3, allow_nan=False,
                                                      allow_infinity=False))
def test_derivatives_are_j_omega_and_minus_omega_squared(f, h):
    w = 2 * math.pi * f
    assert np.isclose(from_receptance_mm_per_N(f, h, "velocity"), 1j * w * h, rtol=1e-12)
    assert np.isclose(from_receptance_mm_per_N(f, h, "acceleration"), -w * w * h, rtol=1e-12)


def test_mass_line_accelerance_is_one_over_mass():
    # a free mass m [t]: H_x = -1/(m w^2) [mm/N]; H_a = 1/m [mm/s^2/N] = 1e-3/m [m/s^2/N]
    m_t = 2e-3
    f = np.array([10.0, 100.0, 1000.0])
    hx = -1.0 / (m_t * (2 * np.pi * f) ** 2)
    np.testing.assert_allclose(from_receptance_mm_per_N(f, hx, "acceleration", 1e3), 1e-3 / m_t, rtol=1e-12)


def test_uff_unit_labels_mm_and_g(tmp_path):
    import pyuff

    f = np.arange(1.0, 1000.0, 1.0)
    hx = TWO_MODES.receptance_mm_per_N(f)
    g = 9.80665
    for name, data, label, code in [("mm.uff", hx, "mm/N", 8),
                                    ("g.uff", -(2 * np.pi * f) ** 2 * hx / 1e3 / g, "g", 12)]:
        ds = pyuff.prepare_58(func_type=4, rsp_node=1, rsp_dir=3, ref_node=1, ref_dir=3, data=data, x=f,
                              ordinate_spec_data_type=code, ordinate_axis_units_lab=label,
                              orddenom_spec_data_type=13, orddenom_axis_units_lab="N")
        pyuff.UFF(str(tmp_path / name)).write_sets([ds], mode="add")
        np.testing.assert_allclose(read_frf(tmp_path / name).receptance_mm_per_N, hx, rtol=1e-10)


# --------------------------------------------------------------------------- trimming

def test_trimming_by_coherence_and_fmin_is_reported(tmp_path):
    f = np.arange(0.0, 1000.0, 1.0)
    coherence = np.where((f >= 300) & (f < 310), 0.5, 0.95)  # 10 points of bad coherence
    path = write_frf_csv(tmp_path / "tap.csv", synthetic(f, coherence))
    frf = read_frf(path, fmin_Hz=20.0, coherence_min=0.8)
    assert frf.freq_Hz[0] == 20.0 and frf.freq_Hz.size == 1000 - 20 - 10
    assert not np.any((frf.freq_Hz >= 300) & (frf.freq_Hz < 310))
    notes = " | ".join(frf.notes)
    assert "dropped 20 point(s) below fmin_Hz = 20 Hz (0-19 Hz)" in notes
    assert "dropped 10 point(s) with coherence < 0.8 (300-309 Hz)" in notes
    untrimmed = read_frf(path, coherence_min=None)
    assert untrimmed.freq_Hz.size == 1000 and not any("dropped" in n for n in untrimmed.notes)


def test_zero_frequency_is_dropped_for_mobility_only(tmp_path):
    f = np.arange(0.0, 500.0, 1.0)
    text = "freq_Hz,re_m_per_s_per_N,im_m_per_s_per_N\n" + "\n".join(f"{x},0.0,{1e-3 * x}" for x in f)
    (tmp_path / "v.csv").write_text(text)
    frf = read_frf(tmp_path / "v.csv")
    assert frf.freq_Hz[0] == 1.0 and any("f = 0 Hz" in n for n in frf.notes)
    # H_v = j w c  ->  H_x = c [m/N] = 1e3 c [mm/N] with c = 1e-3 / (2 pi)
    np.testing.assert_allclose(frf.receptance_mm_per_N, 1.0 / (2 * np.pi), rtol=1e-12)
    write_frf_csv(tmp_path / "x.csv", synthetic(f))
    assert read_frf(tmp_path / "x.csv").freq_Hz[0] == 0.0


def test_coherence_trim_from_uff(tmp_path):
    f = np.arange(1.0, 1000.0, 1.0)
    coherence = np.where(f < 50, 0.3, 0.99)
    frf = read_frf(write_frf_uff(tmp_path / "tap.uff", synthetic(f, coherence)), coherence_min=0.8)
    assert frf.freq_Hz[0] == 50.0
    assert any("dropped 49 point(s) with coherence < 0.8 (1-49 Hz)" in n for n in frf.notes)


def test_everything_trimmed_is_an_error(tmp_path):
    f = np.arange(1.0, 100.0, 1.0)
    path = write_frf_csv(tmp_path / "tap.csv", synthetic(f, np.full(f.size, 0.2)))
    with pytest.raises(InputFileError) as exc:
        read_frf(path)
    assert_one_line_naming(exc, "tap.csv", "no usable points")


# --------------------------------------------------------------------------- bad files

BAD_CSV = {
    "no freq column": ("f,re_mm_per_N,im_mm_per_N\n1,1,1\n", "'freq_Hz'"),
    "unknown unit": ("freq_Hz,re_in_per_lbf,im_in_per_lbf\n1,1,1\n", "re_in_per_lbf"),
    "re without im": ("freq_Hz,re_mm_per_N\n1,1\n", "im_mm_per_N"),
    "mag without phase": ("freq_Hz,mag_m_per_N\n1,1\n", "phase_deg"),
    "no value columns": ("freq_Hz,value\n1,1\n", "re_<unit>"),
    "text in a cell": ("freq_Hz,re_mm_per_N,im_mm_per_N\n1,1,1\n2,abc,1\n", "column 're_mm_per_N' row 3"),
    "frequency decreasing": ("freq_Hz,re_mm_per_N,im_mm_per_N\n2,1,1\n1,1,1\n", "not strictly increasing"),
    "negative magnitude": ("freq_Hz,mag_mm_per_N,phase_deg\n1,-1,0\n", "column 'mag_mm_per_N' row 2"),
    "coherence above one": ("freq_Hz,re_mm_per_N,im_mm_per_N,coherence\n1,1,1,1.5\n", "column 'coherence' row 2"),
    "empty": ("", "not a readable CSV"),
}


@pytest.mark.parametrize("case", sorted(BAD_CSV))
def test_bad_csv_gives_one_line_naming_file_and_column(tmp_path, case):
    text, expected = BAD_CSV[case]
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(InputFileError) as exc:
        read_frf(path)
    assert_one_line_naming(exc, str(path), expected)


def _uff(tmp_path, name, **fields):
    import pyuff

    f = np.arange(1.0, 100.0, 1.0)
    ds = dict(func_type=4, rsp_node=1, rsp_dir=3, ref_node=1, ref_dir=3, x=f,
              data=TWO_MODES.receptance_mm_per_N(f) / 1e3, ordinate_spec_data_type=8,
              ordinate_axis_units_lab="m", orddenom_spec_data_type=13, orddenom_axis_units_lab="N")
    ds.update(fields)
    pyuff.UFF(str(tmp_path / name)).write_sets([pyuff.prepare_58(**ds)], mode="add")
    return tmp_path / name


@pytest.mark.parametrize("fields, expected", [
    ({"ordinate_spec_data_type": 9}, "'ordinate_spec_data_type' = 9"),
    ({"ordinate_axis_units_lab": "in"}, "'ordinate_axis_units_lab'"),
    ({"ordinate_axis_units_lab": "m/s"}, "'ordinate_axis_units_lab'"),  # a velocity unit on displacement
    ({"orddenom_spec_data_type": 8}, "'orddenom_spec_data_type' = 8"),
    ({"orddenom_axis_units_lab": "lbf"}, "'orddenom_axis_units_lab'"),
    ({"func_type": 1}, "'func_type'"),
])
def test_bad_uff_gives_one_line_naming_file_and_field(tmp_path, fields, expected):
    path = _uff(tmp_path, "bad.uff", **fields)
    with pytest.raises(InputFileError) as exc:
        read_frf(path)
    assert_one_line_naming(exc, str(path), expected)


def test_uff_with_two_frfs_needs_an_index(tmp_path):
    import pyuff

    path = _uff(tmp_path, "two.uff")
    f = np.arange(1.0, 100.0, 1.0)
    pyuff.UFF(str(path)).write_sets([pyuff.prepare_58(
        func_type=4, rsp_node=2, rsp_dir=3, ref_node=1, ref_dir=3, x=f, data=2 * TWO_MODES.receptance_mm_per_N(f) / 1e3,
        ordinate_spec_data_type=8, ordinate_axis_units_lab="m", orddenom_spec_data_type=13,
        orddenom_axis_units_lab="N")], mode="add")
    with pytest.raises(InputFileError) as exc:
        read_frf(path)
    assert_one_line_naming(exc, str(path), "index=")
    np.testing.assert_allclose(read_frf(path, index=1).receptance_mm_per_N,
                               2 * TWO_MODES.receptance_mm_per_N(f), rtol=1e-10)


@pytest.mark.parametrize("name, text, expected", [
    ("garbage.uff", "this is not a universal file\n", "no UFF datasets"),
    ("tap.xlsx", "x", "unknown FRF format"),
])
def test_unreadable_files(tmp_path, name, text, expected):
    (tmp_path / name).write_text(text)
    with pytest.raises(InputFileError) as exc:
        read_frf(tmp_path / name)
    assert_one_line_naming(exc, expected)


def test_missing_file(tmp_path):
    for name in ("none.csv", "none.uff"):
        with pytest.raises(InputFileError) as exc:
            read_frf(tmp_path / name)
        assert_one_line_naming(exc, name, "not found")


# --------------------------------------------------------------------------- writers

def test_writers_do_not_overwrite_without_force(tmp_path):
    frf = synthetic(np.arange(1.0, 50.0))
    for write, name in ((write_frf_csv, "a.csv"), (write_frf_uff, "a.uff")):
        write(tmp_path / name, frf)
        before = (tmp_path / name).read_bytes()
        with pytest.raises(OutputExistsError):
            write(tmp_path / name, frf)
        assert (tmp_path / name).read_bytes() == before
        write(tmp_path / name, frf, force=True)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv", "a.uff"]  # no temporary files left


def test_mobility_written_from_zero_frequency_reads_back_without_it(tmp_path):
    frf = synthetic(np.arange(0.0, 50.0))
    for write, unit, name in ((write_frf_csv, "m_per_s_per_N", "v.csv"), (write_frf_uff, "m_per_s2_per_N", "a.uff")):
        back = read_frf(write(tmp_path / name, frf, unit=unit))
        assert back.freq_Hz[0] == 1.0 and any("f = 0 Hz" in n for n in back.notes)
        np.testing.assert_allclose(back.receptance_mm_per_N, frf.receptance_mm_per_N[1:], rtol=1e-10)


def test_measured_frf_validates_its_arrays():
    with pytest.raises(InvalidParameterError):
        MeasuredFRF(freq_Hz=[1.0, 1.0], receptance_mm_per_N=[1, 2])
    with pytest.raises(InvalidParameterError):
        MeasuredFRF(freq_Hz=[1.0, 2.0], receptance_mm_per_N=[1])
    frf = MeasuredFRF(freq_Hz=[1.0, 2.0], receptance_mm_per_N=[1, 2j], source="s").at_point(-10, -5)
    assert (frf.x_mm, frf.y_mm) == (-10.0, -5.0) and "2 points" in repr(frf)


def test_table_of_tapped_points(tmp_path):
    f = np.arange(1.0, 200.0)
    (tmp_path / "taps").mkdir()
    write_frf_csv(tmp_path / "taps" / "p1.csv", synthetic(f))
    write_frf_uff(tmp_path / "taps" / "p2.uff", synthetic(f))
    (tmp_path / "taptests.csv").write_text("x_mm,y_mm,file\n-10,-6,taps/p1.csv\n-67.5,-6,taps/p2.uff\n")
    frfs = read_frf_points(tmp_path / "taptests.csv")
    assert [(p.x_mm, p.y_mm) for p in frfs] == [(-10.0, -6.0), (-67.5, -6.0)]
    assert frfs[1].source.endswith("p2.uff")


@pytest.mark.parametrize("text, expected", [
    ("x_mm,file\n-10,a.csv\n", "missing column 'y_mm'"),
    ("x_mm,y_mm,file\n-10,-6,missing.csv\n", "column 'file' row 2"),
    ("x_mm,y_mm,file\nabc,-6,a.csv\n", "column 'x_mm' row 2"),
])
def test_bad_table_of_tapped_points(tmp_path, text, expected):
    (tmp_path / "taptests.csv").write_text(text)
    with pytest.raises(InputFileError) as exc:
        read_frf_points(tmp_path / "taptests.csv")
    assert_one_line_naming(exc, "taptests.csv", expected)
