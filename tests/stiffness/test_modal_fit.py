"""Modal fit of measured FRFs, single-mode FRFs, and interpolation between tapped points.

Noise model of the recovery tests (stiffness.frf_measured.synthetic_frf):
multiplicative complex Gaussian noise, H_noisy = H (1 + sigma (n1 + i n2)/sqrt(2))
with n1, n2 ~ N(0, 1) from numpy.random.default_rng(seed), seeds 0-4, so the
RMS of |noise|/|H| is sigma (1 % or 3 %) at every frequency. Tolerances are the issue's: natural frequency 0.5 %,
damping ratio 10 %.
"""

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stiffness.frf import ModalFRF
from stiffness.frf_measured import MeasuredFRF, read_frf, synthetic_frf, write_frf_csv
from stiffness.modal_fit import ModalFit, comparison_frame, fit_modal, peak_pick
from stiffness.modal_interp import interpolate_modal, static_limit_ratio
from thinwall_base.errors import FitError, InvalidParameterError, OutOfDomainError

THREE = ModalFRF(natural_frequency_Hz=[420.0, 980.0, 1650.0], damping_ratio=[0.02, 0.015, 0.03],
                 modal_compliance_mm_per_N=[2e-4, 6e-5, 3e-5], residual_mm_per_N=1e-5)
TWO = ModalFRF(natural_frequency_Hz=[610.0, 1420.0], damping_ratio=[0.01, 0.025],
               modal_compliance_mm_per_N=[1e-4, 4e-5], residual_mm_per_N=5e-6)
FREQ_HZ = np.arange(0.0, 2500.0, 1.0)


def noisy(true: ModalFRF, sigma: float, seed: int, freq_Hz=FREQ_HZ) -> MeasuredFRF:
    return synthetic_frf(true, freq_Hz, noise_rms=sigma, seed=seed, source=f"seed {seed}")


def relative_errors(fit: ModalFit, true: ModalFRF):
    m = fit.modes
    return ((m.natural_frequency_Hz - true.natural_frequency_Hz) / true.natural_frequency_Hz,
            (m.damping_ratio - true.damping_ratio) / true.damping_ratio,
            (m.modal_compliance_mm_per_N - true.modal_compliance_mm_per_N) / true.modal_compliance_mm_per_N)


def test_noise_free_fit_is_exact():
    fit = fit_modal(MeasuredFRF(freq_Hz=FREQ_HZ, receptance_mm_per_N=THREE.receptance_mm_per_N(FREQ_HZ)))
    assert fit.n_modes == 3 and fit.error < 1e-8
    for e in relative_errors(fit, THREE):
        assert np.max(np.abs(e)) < 1e-6
    assert np.isclose(fit.modes.residual_mm_per_N, THREE.residual_mm_per_N, rtol=1e-6)
    assert fit.warnings == ()


@pytest.mark.parametrize("true", [THREE, TWO], ids=["3 modes", "2 modes"])
@pytest.mark.parametrize("sigma", [0.01, 0.03])
@pytest.mark.parametrize("seed", range(5))
def test_fit_recovers_modes_with_noise(true, sigma, seed):
    fit = fit_modal(noisy(true, sigma, seed))  # mode count chosen automatically
    assert fit.n_modes == true.natural_frequency_Hz.size, fit.errors_by_count
    df, dz, da = relative_errors(fit, true)
    assert np.max(np.abs(df)) < 0.005
    assert np.max(np.abs(dz)) < 0.10
    # not an issue target; a 10 % check that the compliances and H(0) are right too
    assert np.max(np.abs(da)) < 0.10
    assert abs(fit.modes.static_compliance_mm_per_N / true.static_compliance_mm_per_N - 1) < 0.02
    # the error is the noise: relative RMS of the residual ~ sigma
    assert 0.8 * sigma < fit.error < 1.2 * sigma
    assert fit.warnings == ()


def test_given_mode_count_and_band():
    fit = fit_modal(noisy(THREE, 0.01, 0), n_modes=2, fmax_Hz=1300.0)
    assert fit.n_modes == 2 and fit.band_Hz == (0.0, 1300.0)
    assert np.allclose(fit.modes.natural_frequency_Hz, [420.0, 980.0], rtol=0.005)


def test_two_modes_in_one_peak_are_found_from_the_misfit():
    # 800 and 824 Hz at 1 % damping: one peak of |H|; the second mode comes from the misfit
    pair = ModalFRF(natural_frequency_Hz=[800.0, 824.0], damping_ratio=[0.01, 0.01],
                    modal_compliance_mm_per_N=[1e-4, 5e-5])
    frf = noisy(pair, 0.01, 3)
    assert len(peak_pick(frf.freq_Hz, frf.receptance_mm_per_N)) == 1
    fit = fit_modal(frf)
    assert fit.n_modes == 2, fit.errors_by_count
    df, dz, _ = relative_errors(fit, pair)
    assert np.max(np.abs(df)) < 0.005 and np.max(np.abs(dz)) < 0.10


def test_noise_spikes_are_not_modes():
    # additive noise at 1 % of max|H| makes spikes around the antiresonances: the resolved-peak rule drops
    # most, the rest are lower than the modes and adding them does not lower the error: not kept
    rng = np.random.default_rng(5)
    h = THREE.receptance_mm_per_N(FREQ_HZ)
    h = h + 0.01 * np.abs(h).max() * (rng.standard_normal(h.size) + 1j * rng.standard_normal(h.size)) / np.sqrt(2)
    frf = MeasuredFRF(freq_Hz=FREQ_HZ, receptance_mm_per_N=h)
    raw_peaks = np.sum((np.abs(h[1:-1]) > np.abs(h[:-2])) & (np.abs(h[1:-1]) > np.abs(h[2:])))
    starts = peak_pick(FREQ_HZ, h)
    assert raw_peaks > 50 and len(starts) < raw_peaks / 3
    np.testing.assert_allclose(sorted(f for f, _ in starts[:3]), [420, 980, 1650], rtol=0.005)  # highest first
    fit = fit_modal(frf)
    assert fit.n_modes == 3
    assert np.max(np.abs(relative_errors(fit, THREE)[0])) < 0.005


def test_lower_residual_stands_for_a_mode_below_the_band():
    # the band starts above the first mode: its tail -A f1^2/f^2 is the lower residual
    band = FREQ_HZ[FREQ_HZ >= 700]
    h = noisy(THREE, 0.01, 1, band)
    upper_only = fit_modal(h, n_modes=2)
    both = fit_modal(h, n_modes=2, residuals="both")
    assert both.error < 0.5 * upper_only.error
    assert np.allclose(both.modes.natural_frequency_Hz, [980.0, 1650.0], rtol=0.005)
    # R_l is a fitting term, not a unique physical value: the tail of mode 1 is -A f1^2/(f^2 - f1^2), which
    # -R_l/f^2 only approximates (R_l between A f1^2 = 35 and ~1.5x that over 700-2500 Hz); check its sign/size
    asymptote = THREE.modal_compliance_mm_per_N[0] * THREE.natural_frequency_Hz[0] ** 2  # [mm Hz^2/N]
    assert asymptote < both.lower_residual_mm_Hz2_per_N < 1.6 * asymptote
    f = np.array([800.0, 2000.0])
    np.testing.assert_allclose(both.receptance_mm_per_N(f), THREE.receptance_mm_per_N(f), rtol=0.03)


def test_fit_keeps_the_frfs_own_static_limit():
    # a tap-test FRF whose H(0) is twice the static compliance 1/k of a map (D.2)
    k = 2500.0
    tap = ModalFRF(natural_frequency_Hz=[800.0], damping_ratio=[0.03], modal_compliance_mm_per_N=[2.0 / k])
    fit = fit_modal(noisy(tap, 0.02, 4))
    assert static_limit_ratio(fit.modes, k) == pytest.approx(2.0, rel=0.02)


def test_negative_modal_compliance_is_flagged():
    # a transfer (non-collocated) FRF: the second mode enters with a negative sign
    transfer = ModalFRF(natural_frequency_Hz=[420.0, 980.0], damping_ratio=[0.02, 0.02],
                        modal_compliance_mm_per_N=[2e-4, -5e-5])
    fit = fit_modal(noisy(transfer, 0.01, 0))
    assert fit.n_modes == 2
    assert any("mode 2" in w and "<= 0" in w for w in fit.warnings)


def test_flat_frf_has_no_mode_to_fit():
    frf = MeasuredFRF(freq_Hz=FREQ_HZ, receptance_mm_per_N=np.full(FREQ_HZ.size, 1e-4 + 0j), source="flat")
    with pytest.raises(FitError, match="flat: no resolved resonance peak"):
        fit_modal(frf)


@pytest.mark.parametrize("kwargs", [{"n_modes": 0}, {"n_modes": 1.5}, {"max_modes": 0}, {"residuals": "lower"},
                                    {"tolerance": -1}])
def test_bad_fit_options(kwargs):
    with pytest.raises(InvalidParameterError):
        fit_modal(noisy(TWO, 0.01, 0), **kwargs)


def test_fit_through_a_mobility_csv(tmp_path):
    f = FREQ_HZ[1:]
    write_frf_csv(tmp_path / "tap.csv", noisy(TWO, 0.01, 2, f), unit="m_per_s_per_N")
    fit = fit_modal(read_frf(tmp_path / "tap.csv"))
    assert np.allclose(fit.modes.natural_frequency_Hz, TWO.natural_frequency_Hz, rtol=0.005)


def test_frame_record_and_repr():
    fit = fit_modal(noisy(TWO, 0.01, 0).at_point(-67.5, -6.0))
    frame = fit.to_frame()
    assert list(frame.columns) == ["mode", "natural_frequency_Hz", "damping_ratio", "modal_compliance_mm_per_N",
                                   "modal_stiffness_N_per_mm"]
    np.testing.assert_allclose(frame["modal_stiffness_N_per_mm"], 1 / frame["modal_compliance_mm_per_N"])
    record = fit.to_record()
    assert record["x_mm"] == -67.5 and record["n_modes"] == 2 and record["fit_error"] == fit.error
    assert "2 mode(s)" in repr(fit) and "610.0 Hz" in repr(fit)


def test_synthetic_noise_has_the_stated_rms():
    frf = synthetic_frf(TWO, np.arange(1.0, 20001.0), noise_rms=0.02, seed=9)
    rel = frf.receptance_mm_per_N / TWO.receptance_mm_per_N(frf.freq_Hz) - 1
    assert np.sqrt(np.mean(np.abs(rel) ** 2)) == pytest.approx(0.02, rel=0.03)  # 20 000 samples: ~0.5 % spread
    assert np.array_equal(synthetic_frf(TWO, FREQ_HZ, noise_rms=0.02, seed=9).receptance_mm_per_N,
                          synthetic_frf(TWO, FREQ_HZ, noise_rms=0.02, seed=9).receptance_mm_per_N)


def test_comparison_frame_for_plots():
    frf = noisy(TWO, 0.01, 0)
    fit = fit_modal(frf, fmin_Hz=100.0)
    frame = comparison_frame(frf, fit)
    assert frame.shape[0] == FREQ_HZ.size and frame["in_band"].sum() == np.sum(FREQ_HZ >= 100)
    np.testing.assert_allclose(frame["fitted_mag_mm_per_N"], np.abs(fit.receptance_mm_per_N(FREQ_HZ)))


def test_peak_pick_orders_by_height():
    starts = peak_pick(FREQ_HZ, THREE.receptance_mm_per_N(FREQ_HZ))
    # peaks of |H| sit near, not at, f_r (damping, neighbouring modes): the fit refines them
    np.testing.assert_allclose([f for f, _ in starts], [420, 980, 1650], rtol=0.005)
    assert starts[0][1] == pytest.approx(0.02, rel=0.1)  # half-power bandwidth


# --------------------------------------------------------------------------- single mode

@settings(max_examples=30, deadline=None)
@given(fn=st.floats(10.0, 1e4), zeta=st.floats(1e-3, 0.3), k=st.floats(10.0, 1e6))
def test_single_mode_static_limit_and_resonance(fn, zeta, k):
    m = ModalFRF.single_mode(fn, zeta, k)
    assert m.static_compliance_mm_per_N == pytest.approx(1 / k, rel=1e-12)
    assert m.receptance_mm_per_N(fn) == pytest.approx(-1j / (2 * zeta * k), rel=1e-12)  # 90 deg lag at fn


def test_single_mode_refuses_bad_stiffness():
    with pytest.raises(InvalidParameterError, match="stiffness_N_per_mm"):
        ModalFRF.single_mode(500.0, 0.02, 0.0)


# --------------------------------------------------------------------------- interpolation

def at(x, y, fn, zeta, a, residual=0.0):
    return ModalFRF(natural_frequency_Hz=fn, damping_ratio=zeta, modal_compliance_mm_per_N=a,
                    residual_mm_per_N=residual, x_mm=x, y_mm=y)


LINE = [at(-10, -6, [400, 900], [0.02, 0.01], [1e-3, 2e-4], 1e-5),
        at(-125, -6, [500, 1100], [0.03, 0.01], [2e-3, 2e-4], 3e-5),
        at(-240, -6, [420, 950], [0.02, 0.02], [1e-3, 1e-4], 1e-5)]


def test_interpolation_reproduces_the_tapped_points():
    for p in LINE:
        q = interpolate_modal(LINE, p.x_mm, p.y_mm)
        np.testing.assert_allclose(q.natural_frequency_Hz, p.natural_frequency_Hz)
        assert q.static_compliance_mm_per_N == pytest.approx(p.static_compliance_mm_per_N)


def test_interpolation_is_linear_along_the_wall():
    q = interpolate_modal(LINE, -67.5, -6)  # halfway between the first two points
    np.testing.assert_allclose(q.natural_frequency_Hz, [450, 1000])
    np.testing.assert_allclose(q.damping_ratio, [0.025, 0.01])
    assert q.static_compliance_mm_per_N == pytest.approx(
        0.5 * (LINE[0].static_compliance_mm_per_N + LINE[1].static_compliance_mm_per_N))
    assert (q.x_mm, q.y_mm) == (-67.5, -6)


def test_interpolation_over_an_area_is_barycentric():
    tri = [at(0, 0, [300], [0.01], [1e-3]), at(-100, 0, [600], [0.02], [2e-3]), at(0, -50, [900], [0.04], [4e-3])]
    q = interpolate_modal(tri, -25, -12.5)  # barycentric weights 0.5, 0.25, 0.25
    np.testing.assert_allclose(q.natural_frequency_Hz, [0.5 * 300 + 0.25 * 600 + 0.25 * 900])
    np.testing.assert_allclose(q.damping_ratio, [0.5 * 0.01 + 0.25 * 0.02 + 0.25 * 0.04])


@settings(max_examples=40, deadline=None)
@given(x=st.floats(-240, -10))
def test_interpolated_values_stay_between_the_points(x):
    q = interpolate_modal(LINE, x, -6)
    f = np.array([p.natural_frequency_Hz for p in LINE])
    assert np.all(q.natural_frequency_Hz >= f.min(axis=0) - 1e-9)
    assert np.all(q.natural_frequency_Hz <= f.max(axis=0) + 1e-9)


@pytest.mark.parametrize("x, y, why", [(-250, -6, "beyond the end"), (-100, -20, "off the line")])
def test_outside_the_tapped_span_is_refused_or_warned(x, y, why):
    with pytest.raises(OutOfDomainError, match=why):
        interpolate_modal(LINE, x, y)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        q = interpolate_modal(LINE, x, y, extrapolate=True)
    assert len(caught) == 1 and "outside the tapped points" in str(caught[0].message)
    np.testing.assert_allclose(q.natural_frequency_Hz, LINE[2 if x < -240 else 1].natural_frequency_Hz)


def test_static_limit_from_a_map():
    class ConstantMap:
        def stiffness_N_per_mm(self, x_mm, y_mm):
            return np.full(np.shape(x_mm), 4000.0)

    q = interpolate_modal(LINE, -67.5, -6, static_from="map", stiffness_map=ConstantMap())
    assert q.static_compliance_mm_per_N == pytest.approx(1 / 4000.0)
    np.testing.assert_allclose(q.natural_frequency_Hz, [450, 1000])


def test_fits_interpolate_directly():
    fits = [fit_modal(noisy(TWO, 0.01, s).at_point(x, -6.0), n_modes=2) for s, x in ((0, -10.0), (1, -240.0))]
    q = interpolate_modal(fits, -125, -6)
    np.testing.assert_allclose(q.natural_frequency_Hz, TWO.natural_frequency_Hz, rtol=0.005)


@pytest.mark.parametrize("items, kwargs, match", [
    (LINE[:1], {}, "at least two"),
    ([LINE[0], at(-50, -6, [400], [0.02], [1e-3])], {}, "mode counts differ"),
    ([LINE[0], LINE[0]], {}, "same point"),
    ([LINE[0], at(float("nan"), -6, [400, 900], [0.02, 0.01], [1e-3, 2e-4])], {}, "tapped point"),
    (LINE, {"static_from": "map"}, "needs stiffness_map"),
    (LINE, {"static_from": "beam"}, "static_from"),
])
def test_bad_interpolation_inputs(items, kwargs, match):
    with pytest.raises(InvalidParameterError, match=match):
        interpolate_modal(items, -50, -6, **kwargs)


def test_fit_recovers_the_plate_fe_modes_in_a_band(plate10):
    # the toolkit's own FE FRF (20 modes, 2 % modal damping) at D.2 point 2, fitted over 0-4000 Hz with 2 %
    # noise: four modes in the band (one with only 0.9 % of H(0)), the other 16 in the upper residual
    from stiffness.modal import point_frf

    fe = point_frf(plate10, -67.5, -6.0, n_modes=20, damping="modal", damping_ratio=0.02)
    in_band = fe.natural_frequency_Hz < 4000.0
    assert in_band.sum() == 4
    fit = fit_modal(noisy(fe, 0.02, 0, np.arange(0.0, 4000.0, 1.0)))
    assert fit.n_modes == 4
    np.testing.assert_allclose(fit.modes.natural_frequency_Hz, fe.natural_frequency_Hz[in_band], rtol=0.005)
    np.testing.assert_allclose(fit.modes.damping_ratio, 0.02, rtol=0.10)
    assert fit.modes.static_compliance_mm_per_N == pytest.approx(fe.static_compliance_mm_per_N, rel=0.02)


# ----------------------------------------------------------------------------- close modes (issue 20 §5)

CLOSE_PAIR = ModalFRF(natural_frequency_Hz=[1000.0, 1050.0], damping_ratio=[0.02, 0.02],
                      modal_compliance_mm_per_N=[1e-4, 6e-5], residual_mm_per_N=5e-6)


def _pair_under_a_noise_floor(seed, step_Hz=2.0):
    """Two modes 5 % apart (their half-power bands overlap: one peak of |H|) plus additive complex
    noise at 1 % of max|H| (a noise floor, which makes spurious peaks away from the modes)."""
    f = np.arange(0.0, 2500.0, step_Hz)
    rng = np.random.default_rng(seed)
    h = CLOSE_PAIR.receptance_mm_per_N(f)
    h = h + 0.01 * np.abs(h).max() * (rng.standard_normal(f.size) + 1j * rng.standard_normal(f.size)) / np.sqrt(2)
    return MeasuredFRF(freq_Hz=f, receptance_mm_per_N=h, source=f"seed {seed}")


def test_a_close_pair_under_a_noise_floor_is_recovered_with_a_given_count():
    """Before the multi-start the second pole collapsed onto the first (10 of 10 seeds); tolerance 2.3 %
    on the frequencies (the issue's), 10 % on the damping."""
    fit = fit_modal(_pair_under_a_noise_floor(0, step_Hz=5.0), n_modes=2)
    df, dz, _ = relative_errors(fit, CLOSE_PAIR)
    assert np.max(np.abs(df)) < 0.023 and np.max(np.abs(dz)) < 0.10
    assert fit.warnings == ()


@pytest.mark.slow  # about 30 s: ten seeds, mode count chosen automatically
@pytest.mark.parametrize("seed", range(10))
def test_a_close_pair_under_a_noise_floor_is_recovered_for_every_seed(seed):
    fit = fit_modal(_pair_under_a_noise_floor(seed))
    assert fit.n_modes == 2, fit.errors_by_count
    df, dz, _ = relative_errors(fit, CLOSE_PAIR)
    assert np.max(np.abs(df)) < 0.023 and np.max(np.abs(dz)) < 0.10


# ----------------------------------------------------------------------------- plausibility (issue 20 §3)

def test_an_implausible_damping_ratio_is_flagged():
    wide = ModalFRF(natural_frequency_Hz=[900.0], damping_ratio=[0.3], modal_compliance_mm_per_N=[1e-4])
    fit = fit_modal(noisy(wide, 0.01, 0, np.arange(0.0, 2500.0, 5.0)), n_modes=1)
    assert fit.modes.damping_ratio[0] == pytest.approx(0.3, rel=0.1)
    assert any("damping ratio" in w and "implausible" in w and "fmax" in w for w in fit.warnings)
    assert not any("implausible" in w for w in fit_modal(noisy(TWO, 0.01, 0)).warnings)


def test_a_static_limit_a_thousand_times_off_the_map_is_a_unit_slip():
    from stiffness.modal_interp import static_limit_warning

    tap = ModalFRF(natural_frequency_Hz=[800.0], damping_ratio=[0.03], modal_compliance_mm_per_N=[2.0 / 2500.0])
    assert static_limit_warning(tap, 2500.0, "tap1.csv") is None            # the tap test's usual factor 2
    in_metres = ModalFRF(natural_frequency_Hz=[800.0], damping_ratio=[0.03],
                         modal_compliance_mm_per_N=[1e-3 / 2500.0])          # m/N read as mm/N
    text = static_limit_warning(in_metres, 2500.0, "tap1.csv")
    assert text.startswith("tap1.csv: static limit H(0)*k = 0.001") and "m/N labelled mm/N" in text
    assert static_limit_warning(tap, 2500.0 * 3.5, "t") is not None          # beyond a factor 3 either way


def test_an_fe_first_mode_far_from_the_taps_is_flagged():
    from stiffness.modal_interp import first_mode_warning

    assert first_mode_warning(1183.0, [1187.0, 1926.0], "calibrated map") is None
    text = first_mode_warning(429.0, [640.0, 1500.0], "calibrated map")
    assert "first mode 429 Hz is 0.67 x the tap tests' lowest fitted mode 640 Hz" in text


def test_extrapolating_outside_the_taps_gives_the_distance_and_the_cli_option():
    taps = [ModalFRF(natural_frequency_Hz=[800.0], damping_ratio=[0.02], modal_compliance_mm_per_N=[1e-4],
                     x_mm=x, y_mm=-6.0) for x in (-150.0, -30.0)]
    with pytest.raises(OutOfDomainError, match="--extrapolate"):
        interpolate_modal(taps, -270.0, -6.0)
    with pytest.warns(UserWarning, match=r"\(-150, -6\) mm, 120.0 mm away"):
        interpolate_modal(taps, -270.0, -6.0, extrapolate=True)


def test_a_fit_is_remembered_by_its_data_and_options_only():
    """The in-process memo (the commands of a part refit the same taps) returns the fit of the same
    data and options, and fits anew when either changes."""
    import stiffness.modal_fit as mf

    frf = noisy(TWO, 0.01, seed=11)
    first = fit_modal(frf)
    assert fit_modal(frf) is first
    same_data = MeasuredFRF(freq_Hz=frf.freq_Hz.copy(), receptance_mm_per_N=frf.receptance_mm_per_N.copy(),
                            source=frf.source)
    assert fit_modal(same_data) is first
    assert fit_modal(frf, n_modes=1) is not first and fit_modal(frf, n_modes=1).n_modes == 1
    other = noisy(TWO, 0.01, seed=12)
    refit = fit_modal(other)
    assert refit is not first
    mf._FIT_MEMO.clear()
    fresh = fit_modal(frf)
    assert fresh is not first
    np.testing.assert_array_equal(fresh.modes.natural_frequency_Hz, first.modes.natural_frequency_Hz)
