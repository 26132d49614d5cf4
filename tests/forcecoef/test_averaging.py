"""Tests of steady windows, baselines and whole-revolution averages (forcecoef.averaging)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from forcecoef.averaging import (average_trial, detect_steady_window, estimate_baseline,
                                 given_window, interval_means, revolution_average,
                                 revolution_period_s)
from forcecoef.axes import parse_dyno_axes
from forcecoef.io import Recording, read_recording
from forcecoef.model import Cut, CuttingCoefficients, Tool, average_forces, cutting_forces
from forcecoef.synthetic import pass_duration_s, simulate_recording
from forcecoef.trials import Trial
from thinwall_base.errors import InputFileError

# the shared data sit beside the checkout (../shared), as in CI
# THINWALL_SHARED names another place of the shared data (a worktree of the checkout)
REAL = Path(os.environ.get("THINWALL_SHARED", Path(__file__).resolve().parents[3] / "shared")) \
    / "data" / "dynoware-slot-6000rpm"

# Thesis Table 3.3, 1300 rpm row, and the cut of its trials (3-flute D12, helix 35, 2 mm slot);
# hard-coded so these tests do not depend on calibration_data.
TABLE_3_3_1300 = CuttingCoefficients(ktc=834.00, krc=103.67, kac=136.24, kte=21.78, kre=29.80,
                                     kae=1.06)
TOOL = Tool(flutes=3, diameter_mm=12.0, helix_deg=35.0)


def slot(feed, rpm=1300.0):
    return Cut(feed_mm_per_tooth=feed, axial_depth_mm=2.0, radial_depth_mm=12.0, rpm=rpm)


# ----------------------------------------------------------------------------- interval means

def test_interval_means_are_exact_for_piecewise_linear_signals():
    t = np.linspace(3.0, 4.0, 37)
    values = np.column_stack([2.0 * t - 1.0, -t, np.ones_like(t)])
    starts = np.array([3.0, 3.013, 3.5, 3.9])
    ends = np.array([4.0, 3.2, 3.5001, 3.97])
    mid = 0.5 * (starts + ends)
    expected = np.column_stack([2.0 * mid - 1.0, -mid, np.ones_like(mid)])
    np.testing.assert_allclose(interval_means(t, values, starts, ends), expected, rtol=1e-12)


def test_interval_mean_of_a_sampled_sine_over_whole_periods_is_zero():
    t = np.arange(0, 1.0, 1 / 997.0)          # 997 Hz: not a multiple of the 7 Hz signal
    x = np.sin(2 * np.pi * 7.0 * t)[:, None] + 5.0
    # trapezoid of the interpolant: error O((omega dt)^2) relative to the amplitude
    assert interval_means(t, x, [0.1], [0.1 + 5 / 7.0])[0, 0] == pytest.approx(5.0, abs=1e-4)


# ----------------------------------------------------------------------------- runout and revolutions

def test_whole_revolutions_cancel_runout_a_tooth_period_does_not():
    # 1 um of runout at 0.2 mm/tooth: the flutes cut unequal chips (about 1 um/0.2 mm = 0.5 %
    # more or less each), but no flute leaves the cut except where the chip is thinner than
    # 1 um, so the revolution mean equals that of the same tool without runout, sampled at the
    # same angles, to a few 1e-4 (the model's lift-off; see make_example_recordings.RUNOUT_MM)
    tool = Tool(flutes=3, diameter_mm=12.0, helix_deg=35.0, runout_mm=0.001, runout_angle_deg=10.0)
    cut = slot(0.2)
    period = revolution_period_s(cut.rpm)

    def record(t):
        return simulate_recording(t, cut, TABLE_3_3_1300, sample_rate_Hz=1300 / 60 * 720,
                                  steady_revolutions=5, transients=False)

    recording = record(tool)
    window = given_window(recording, rpm=cut.rpm, start_s=0.0, end_s=5 * period)
    mean, _ = revolution_average(recording, window)
    plain, _ = revolution_average(record(TOOL), window)
    np.testing.assert_allclose(mean, plain, rtol=4e-4)
    # and both equal the closed form to within the sampling error of 720 samples/rev (< 1e-3)
    exact = -average_forces(TOOL, cut, TABLE_3_3_1300)     # default axes: force on the workpiece
    np.testing.assert_allclose(plain, exact, rtol=1e-3)
    teeth = interval_means(recording.time_s, recording.forces_N,
                           period * np.arange(3) / 3, period * np.arange(1, 4) / 3)
    spread = np.ptp(teeth[:, 1]) / abs(exact[1])
    assert spread > 2e-3                                     # tooth periods differ by runout


# ----------------------------------------------------------------------------- baseline

def test_baseline_recovers_offset_and_drift_from_air_cutting():
    rng = np.random.default_rng(5)
    offset, drift = np.array([2.0, -1.5, 0.7]), np.array([0.4, -0.3, 0.2])
    cut = slot(0.1, rpm=2300.0)
    recording = simulate_recording(TOOL, cut, TABLE_3_3_1300, sample_rate_Hz=4000.0,
                                   steady_revolutions=20, air_s=0.2, noise_N=0.3, rng=rng,
                                   offset_N=offset, drift_N_per_s=drift, start_s=1.25)
    baseline = estimate_baseline(recording, rpm=cut.rpm)
    assert baseline.kind == "air before and after"
    np.testing.assert_allclose(baseline.slope_N_per_s, drift, atol=0.05)
    # 5 sigma of the mean of ~200 samples of 0.3 N noise is 0.1 N
    t = np.array([1.3, 1.8, 2.3])
    np.testing.assert_allclose(baseline.value(t), offset + np.outer(t - 1.25, drift), atol=0.1)


def test_no_baseline_without_air_cutting():
    recording = simulate_recording(TOOL, slot(0.1), TABLE_3_3_1300, sample_rate_Hz=2000.0,
                                   steady_revolutions=20, transients=False, offset_N=(5, 5, 5))
    assert estimate_baseline(recording, rpm=1300.0).kind == "none"


# ----------------------------------------------------------------------------- steady windows

@pytest.mark.parametrize("feed, rpm", [(0.05, 1300.0), (0.2, 1300.0), (0.05, 4300.0), (0.15, 3300.0)])
def test_detected_window_excludes_entry_and_exit(feed, rpm):
    cut = slot(feed, rpm)
    rate = 5000.0
    recording = simulate_recording(TOOL, cut, TABLE_3_3_1300, sample_rate_Hz=rate,
                                   steady_revolutions=20, air_s=0.2, offset_N=(1.0, -2.0, 0.5),
                                   drift_N_per_s=(0.3, 0.2, -0.1), start_s=7.0)
    window = detect_steady_window(recording, rpm=rpm)
    period = revolution_period_s(rpm)
    assert window.method == "auto" and window.revolutions >= 16
    assert window.end_s - window.start_s == pytest.approx(window.revolutions * period)
    entry = 6.0 / cut.feed_speed_mm_per_s(TOOL)          # tool radius of feed travel
    # at most a few near-full revolutions: the 0.5 % band (STEADY_RELATIVE_TOLERANCE) admits
    # the last ~4 revolutions of the entry, 0.1-0.5 % below the plateau; the mean check below
    # bounds what they do to the average
    assert window.start_s > 7.0 + 0.2 + entry - 4 * period
    assert window.end_s < 7.0 + 0.2 + entry + 20 * period + 1e-9
    mean, _ = revolution_average(recording, window, estimate_baseline(recording, rpm=rpm))
    # noise-free: the only error is the tail of the entry ramp the 0.5 % band lets in: < 0.05 %
    # of Fx, Fy; < 0.12 % of the small axial Fz (0.10 % at 0.05 mm/tooth; the old 0.2 % band,
    # which grew with the noise, gave < 0.05 %)
    exact = -average_forces(TOOL, cut, TABLE_3_3_1300)
    np.testing.assert_allclose(mean[:2], exact[:2], rtol=5e-4)
    np.testing.assert_allclose(mean[2], exact[2], rtol=1.2e-3)


@pytest.mark.parametrize("rpm, spread", [(1300.0, 2), (4300.0, 5)])
def test_window_does_not_grow_with_3_N_of_noise(rpm, spread):
    """Issue 11: 3 N RMS noise at f = 0.03 mm/tooth grew the old sample-threshold window.

    Slot at 0.03 mm/tooth, 40 steady revolutions, 5 kHz, seeds 0-5 of 3 N noise. The old
    detector grew it by 7-14 revolutions on every seed (into the entry); the per-revolution
    detector's band is a fixed 0.5 % of the plateau, so the noise only jitters it: measured
    over seeds 0-11, the count differs from the noise-free one by -2..+2 at 1300 rpm (92
    samples per revolution) and -3..+5 at 4300 rpm (70 samples per revolution: more noise
    per revolution mean; the entry's tail crosses the band at 0.1 % per revolution, so the
    median's residual noise moves the crossing by a few). So the issue's +-1 revolution
    holds on average, not on every seed; the tolerances here are those measured ranges.
    """
    cut = slot(0.03, rpm)
    k = CuttingCoefficients(ktc=700, krc=200, kac=100, kte=20, kre=25, kae=3)

    def window(noise, seed=0):
        recording = simulate_recording(TOOL, cut, k, sample_rate_Hz=5000.0,
                                       steady_revolutions=40, air_s=0.2, noise_N=noise,
                                       rng=np.random.default_rng(seed), offset_N=(1.0, -2.0, 0.5),
                                       drift_N_per_s=(0.3, 0.2, -0.1))
        return detect_steady_window(recording, rpm=rpm)

    clean = window(0.0)
    noisy = [window(3.0, seed) for seed in range(6)]
    change = np.array([w.revolutions - clean.revolutions for w in noisy])
    moved = np.array([(w.start_s - clean.start_s) / clean.period_s for w in noisy])
    assert np.all(np.abs(change) <= spread) and np.all(np.abs(moved) <= spread + 0.01)
    assert abs(change.mean()) <= 1.5                       # no growth: the old one's was ~+10
    # the noise-free window holds the 40 steady revolutions and at most ~4 of the entry
    # tail (trimmed by the 2-revolution margins)
    assert 36 <= clean.revolutions <= 44


@pytest.mark.skipif(not REAL.is_dir(), reason="shared real DynoWare exports absent")
def test_real_exports_are_steady_over_the_whole_window():
    recording, _ = read_recording(REAL / "6-n6000f300ap3ae25.csv")
    window = detect_steady_window(recording, rpm=6000.0)
    # 1 s at 100 rev/s = 100 revolutions, 2 trimmed at each end
    assert window.revolutions == 96
    assert window.start_s == pytest.approx(8.02, abs=1e-9)
    assert estimate_baseline(recording, rpm=6000.0).kind == "none"


def test_given_window_takes_whole_revolutions_from_its_start():
    recording = simulate_recording(TOOL, slot(0.1), TABLE_3_3_1300, sample_rate_Hz=2000.0,
                                   steady_revolutions=10, transients=False, start_s=4.0)
    period = revolution_period_s(1300.0)
    window = given_window(recording, rpm=1300.0, start_s=4.1, end_s=4.1 + 3.7 * period)
    assert window.method == "given" and window.revolutions == 3
    assert (window.start_s, window.end_s) == pytest.approx((4.1, 4.1 + 3 * period))
    whole = given_window(recording, rpm=1300.0, start_s=None, end_s=None)
    assert whole.start_s == 4.0 and whole.revolutions == 9


@pytest.mark.parametrize("start, end, message", [
    (3.9, 4.2, r"window 3.9-4.2 s reaches outside the recording \(4-4.46\d* s\): the recording is "
               r"shorter than its window"),
    (4.1, 5.0, r"window 4.1-5 s reaches outside the recording"),
    (4.1, 4.13, r"window 4.1-4.13 s is shorter than one spindle revolution \(0.0461538 s at 1300 rpm\)"),
])
def test_given_window_errors(start, end, message):
    recording = simulate_recording(TOOL, slot(0.1), TABLE_3_3_1300, sample_rate_Hz=2000.0,
                                   steady_revolutions=10, transients=False, start_s=4.0)
    with pytest.raises(InputFileError, match=r"<simulated>: " + message):
        given_window(recording, rpm=1300.0, start_s=start, end_s=end)


def test_short_recordings_are_refused():
    recording = simulate_recording(TOOL, slot(0.1), TABLE_3_3_1300, sample_rate_Hz=2000.0,
                                   steady_revolutions=0.8, transients=False)
    trial = Trial(file=Path("short.csv"), line=2, tool=TOOL, cut=slot(0.1), group="1300")
    with pytest.raises(InputFileError, match=r"recording lasts 0.036\d* s, shorter than one spindle "
                                             r"revolution \(1 x 0.0461538 s revolution at 1300 rpm\)"):
        average_trial(trial, recording)
    four = simulate_recording(TOOL, slot(0.1), TABLE_3_3_1300, sample_rate_Hz=2000.0,
                              steady_revolutions=4, transients=False)
    with pytest.raises(InputFileError, match=r"shorter than what automatic steady-window detection "
                                             r"needs \(5 x"):
        detect_steady_window(four, rpm=1300.0)


def test_no_steady_cut_is_refused():
    t = np.arange(0, 0.5, 1e-4)
    ramp = np.column_stack([100 * t, 50 * t * t, 20 * np.sqrt(t)]) * (1 + 0.0 * t[:, None])
    recording = Recording(time_s=t, forces_N=ramp + 1.0, source="ramp.csv")
    with pytest.raises(InputFileError, match=r"ramp\.csv: no steady cut of one whole revolution"):
        detect_steady_window(recording, rpm=1300.0)


def test_average_trial_maps_to_the_tool_frame_and_removes_the_baseline():
    axes = parse_dyno_axes("+y,-x,-z")
    cut = slot(0.15, rpm=3300.0)
    recording = simulate_recording(TOOL, cut, TABLE_3_3_1300, sample_rate_Hz=5000.0,
                                   steady_revolutions=20, air_s=0.2, dyno_axes=axes,
                                   offset_N=(3.0, -2.0, 1.0), drift_N_per_s=(0.5, 0.5, -0.5))
    trial = Trial(file=Path("t.csv"), line=2, tool=TOOL, cut=cut, group="3300", dyno_axes=axes)
    average = average_trial(trial, recording)
    assert average.baseline.kind == "air before and after"
    np.testing.assert_allclose(average.mean_force_N, average_forces(TOOL, cut, TABLE_3_3_1300),
                               rtol=5e-4)
    assert average.revolution_means_N.shape == (average.window.revolutions, 3)


# ----------------------------------------------------------------------------- properties

tools = st.builds(Tool, flutes=st.integers(1, 6), diameter_mm=st.floats(4.0, 30.0),
                  helix_deg=st.floats(-50.0, 50.0))
coefficients = st.builds(CuttingCoefficients, ktc=st.floats(200, 2500), krc=st.floats(50, 1200),
                         kac=st.floats(-300, 300), kte=st.floats(0, 60), kre=st.floats(0, 60),
                         kae=st.floats(-20, 20))


@settings(deadline=None, max_examples=25)
@given(tool=tools, k=coefficients, immersion=st.floats(0.05, 1.0), milling=st.sampled_from(["up", "down"]),
       c1=st.floats(0.01, 0.3), c2=st.floats(0.01, 0.3), phase=st.floats(0, 2 * np.pi))
def test_tooth_period_averages_are_linear_in_feed(tool, k, immersion, milling, c1, c2, phase):
    # the engagement does not depend on the feed (no runout), so the mean over a tooth period,
    # sampled at the same angles, is exactly affine in the feed: F(mid) = (F(c1) + F(c2)) / 2
    steps = 512
    phi = phase + 2 * np.pi / tool.flutes * np.arange(steps + 1) / steps
    t = phi / (2 * np.pi)

    def mean(feed):
        f = np.column_stack(cutting_forces(phi, tool=tool, coefficients=k, feed_mm_per_tooth=feed,
                                           axial_depth_mm=2.0, radial_depth_mm=immersion * tool.diameter_mm,
                                           milling=milling)[:3])
        return interval_means(t, f, [t[0]], [t[-1]])[0]

    scale = np.abs(mean(c1)).max() + np.abs(mean(c2)).max() + 1.0
    np.testing.assert_allclose(mean(0.5 * (c1 + c2)), 0.5 * (mean(c1) + mean(c2)), atol=1e-9 * scale)


def test_pass_duration_matches_the_simulated_recording():
    cut = slot(0.1, rpm=2300.0)
    duration = pass_duration_s(TOOL, cut, steady_revolutions=20, air_s=0.2)
    recording = simulate_recording(TOOL, cut, TABLE_3_3_1300, sample_rate_Hz=4000.0,
                                   steady_revolutions=20, air_s=0.2)
    assert recording.duration_s == pytest.approx(duration, abs=1 / 4000.0)
    # air at both ends: exactly zero force before the first contact and after the exit
    assert np.all(recording.forces_N[: int(0.19 * 4000)] == 0.0)
    assert np.all(recording.forces_N[-int(0.19 * 4000):] == 0.0)
