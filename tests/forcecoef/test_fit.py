"""Tests of the coefficient fit (forcecoef.fit) and of the shipped example recordings."""

from __future__ import annotations

import importlib.util
import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import calibration_data
from forcecoef.averaging import SteadyWindow, TrialAverage, average_trial, revolution_period_s
from forcecoef.axes import parse_dyno_axes
from forcecoef.fit import COEFFICIENT_NAMES, R2_WARNING, fit, fit_group
from forcecoef.io import read_recording
from forcecoef.model import Cut, CuttingCoefficients, Tool, average_force_matrices, average_forces
from forcecoef.synthetic import simulate_recording
from forcecoef.trials import Trial, read_trial_table
from thinwall_base.errors import FitError

ROOT = Path(__file__).resolve().parents[2]
FEEDS = (0.05, 0.10, 0.15, 0.20)


def as_vector(c: CuttingCoefficients) -> np.ndarray:
    return np.array([c.ktc, c.krc, c.kac, c.kte, c.kre, c.kae])


def scaled_error(estimate, truth):
    """|error| relative to the scale of the force term each coefficient belongs to.

    Cutting coefficients: the largest |Kc|. Edge coefficients: the largest |Ke| or the
    cutting force per unit width at 0.1 mm of chip (0.1 mm x largest |Kc|), whichever is
    larger -- the intercepts are read off forces of that size, so their numerical error is
    a fraction of it, not of a Ke that may be 300 times smaller.
    """
    e, t = as_vector(estimate), as_vector(truth)
    cutting = np.abs(t[:3]).max()
    edge = max(np.abs(t[3:]).max(), 0.1 * cutting)
    return np.abs(e - t) / np.r_[np.full(3, cutting), np.full(3, edge)]


def table_3_3():
    frame, _ = calibration_data.load_table("coefficients_face")
    return {int(r.rpm): CuttingCoefficients(ktc=r.Ktc_N_per_mm2, krc=r.Krc_N_per_mm2,
                                            kac=r.Kac_N_per_mm2, kte=r.Kte_N_per_mm,
                                            kre=r.Kre_N_per_mm, kae=r.Kae_N_per_mm)
            for r in frame.itertuples(index=False)}


def averages_of(tool, cuts, coefficients, *, samples_per_rev=720.0, revolutions=10, shift_s=0.0,
                noise_N=0.0, seed=0, runout_tool=None, window_revs=None, group="g", n_discs=8):
    """Simulate steady recordings (no transients) of ``cuts`` and average them.

    8 axial discs: the revolution averages do not depend on the disc count (each disc's
    mean is the closed form's share), so few discs keep the property tests fast.
    """
    rng = np.random.default_rng(seed)
    out = []
    for cut in cuts:
        recording = simulate_recording(
            runout_tool or tool, cut, coefficients, sample_rate_Hz=samples_per_rev * cut.rpm / 60,
            steady_revolutions=revolutions, transients=False, start_s=shift_s, noise_N=noise_N,
            rng=rng, start_angle_deg=float(rng.uniform(0, 360)), n_discs=n_discs)
        start = end = None
        if window_revs is not None:
            start = shift_s + 0.5 * revolution_period_s(cut.rpm)
            end = start + window_revs * revolution_period_s(cut.rpm)
        trial = Trial(file=Path(f"{group}_{cut.feed_mm_per_tooth}.csv"), line=2, tool=tool, cut=cut,
                      group=group, start_s=start, end_s=end)
        out.append(average_trial(trial, recording))
    return out


# ----------------------------------------------------------------------------- shipped example

def example_averages():
    folder = calibration_data.recordings_path()
    trials = read_trial_table(folder / "trials.csv")
    return [average_trial(t, read_recording(t.file)[0]) for t in trials]


@pytest.fixture(scope="module")
def example_fit():
    return fit(example_averages())


def test_example_recovers_table_3_3_cutting_and_edge_coefficients(example_fit):
    truth = table_3_3()
    assert [r.group for r in example_fit] == ["1300", "2300", "3300", "4300"]
    for result in example_fit:
        c, d = result
        t = truth[int(result.group)]
        error = as_vector(c) / as_vector(t) - 1.0
        # the target: Kc within 1 %
        np.testing.assert_array_less(np.abs(error[:3]), 0.01, err_msg=f"Kc at {result.group} rpm")
        # Kte, Kre (22-61 N/mm) within 5 %
        np.testing.assert_array_less(np.abs(error[3:5]), 0.05, err_msg=f"Kte/Kre at {result.group}")
        assert d.warnings == () and np.all(d.r2 > 0.9999)
        for name, value in c.as_dict().items():
            low, high = d.ci95[name]
            assert low < value < high


def test_example_kae_and_why_it_misses_five_percent(example_fit):
    # Kae of Table 3.3 is 1.06, -0.58, -0.11, -0.11 N/mm: in this cut (B_zz = -N a / 2 = -3 mm)
    # a mean axial edge force of only 3.2, 1.7, 0.33, 0.33 N. At 3300/4300 rpm 5 % of Kae is
    # 0.017 N of mean force; the 3 um runout of the example alone (noise-free) moves Kae by
    # +0.01 N/mm there (the model's flutes lose contact where the slot's chip thins to zero),
    # so the recovered Kae is off by 6-10 % (see the next test: without runout it is within 2 %).
    # What is tested: within 5 % where |Kae| >= 0.5 N/mm, else within 0.02 N/mm (0.06 N).
    truth = table_3_3()
    for result in example_fit:
        kae, true = result.coefficients.kae, truth[int(result.group)].kae
        if abs(true) >= 0.5:
            assert abs(kae / true - 1) < 0.05, result.group
        else:
            assert abs(kae - true) < 0.02, result.group


def noise_free_example(runout_mm):
    """The example's cut, transients, air, rotated dynamometer and sampling, without noise,
    offsets or drift, simulated here (not read from the files)."""
    axes = parse_dyno_axes("+y,-x,-z")
    tool = Tool(flutes=3, diameter_mm=12.0, helix_deg=35.0, runout_mm=runout_mm,
                runout_angle_deg=40.0)
    rates = {1300: 2000.0, 2300: 4000.0, 3300: 5000.0, 4300: 5000.0}
    averages = []
    for rpm, k in table_3_3().items():
        for feed in FEEDS:
            cut = Cut(feed_mm_per_tooth=feed, axial_depth_mm=2.0, radial_depth_mm=12.0, rpm=rpm)
            recording = simulate_recording(tool, cut, k, sample_rate_Hz=rates[rpm],
                                           steady_revolutions=20, air_s=0.2, dyno_axes=axes)
            trial = Trial(file=Path(f"{rpm}_{feed}.csv"), line=2, tool=tool, cut=cut,
                          group=str(rpm), dyno_axes=axes)
            averages.append(average_trial(trial, recording))
    return {int(r.group): as_vector(r.coefficients) for r in fit(averages)}


def test_runout_is_what_moves_the_small_kae_of_the_example():
    truth = {rpm: as_vector(k) for rpm, k in table_3_3().items()}
    plain = noise_free_example(0.0)
    with_runout = noise_free_example(0.003)
    for rpm in truth:
        error = plain[rpm] / truth[rpm] - 1
        # detection, transients and sampling alone: every coefficient within 0.7 % (the
        # per-revolution detector's 0.5 % band lets in the entry's tail: the small Kae of
        # 1300 rpm, 1.06 N/mm, moves by 0.63 %, all others by < 0.1 %)
        np.testing.assert_array_less(np.abs(error), 0.007, err_msg=f"{rpm} rpm without runout")
    for rpm in (3300, 4300):
        # 3 um of runout alone: Kae (-0.11 N/mm) moves by about +0.01 N/mm, i.e. ~9 %
        shift = with_runout[rpm][5] - truth[rpm][5]
        assert 0.005 < shift < 0.015, rpm


def test_shipped_recordings_are_what_the_script_generates():
    spec = importlib.util.spec_from_file_location("make_example_recordings",
                                                  ROOT / "scripts" / "make_example_recordings.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    built = module.build()
    folder = calibration_data.recordings_path()
    shipped = {p.name: p.read_bytes() for p in folder.iterdir() if p.is_file()}
    assert set(built) == set(shipped)
    for name, data in built.items():
        assert data == shipped[name], f"{name} differs: rerun scripts/make_example_recordings.py"
    assert sum(len(v) for v in shipped.values()) < 5_000_000
    readme = json.loads(shipped["README.json"])
    assert readme["synthetic"] is True and readme["seed"] == module.SEED
    for rpm, k in table_3_3().items():
        assert readme["true_coefficients"][str(rpm)] == pytest.approx(k.as_dict())


def test_example_trial_table_matches_the_catalog():
    frame, meta = calibration_data.load_table("example_recordings")
    assert meta["synthetic"] is True and len(frame) == 16
    assert set(frame["dyno_axes"]) == {"+y,-x,-z"}


# ----------------------------------------------------------------------------- real data

# (the real_fit fixture: tests/forcecoef/conftest.py)

def test_real_dynoware_fit_reports_its_poor_linearity(real_fit):
    ((c, d),) = fit(real_fit)
    # source: the averages of dynamometer Y and Z (tool X and Z here) are not linear in feed
    assert d.r2[0] < R2_WARNING and d.r2[2] < R2_WARNING and d.r2[1] > 0.99
    assert any(w.startswith("group 6000: Fx: R^2 = 0.8") for w in d.warnings)
    assert any(w.startswith("group 6000: Fz: R^2 = 0.7") for w in d.warnings)
    # +y,+x,+z: dynamometer X is the normal (tool Y) force, Y the feed force, Z the axis (a
    # valid, determinant -1 mapping; issue 11); it gives positive Ktc and Krc
    # (tangential force opposing the rotation, radial force pushing the tool out), which
    # the default -x,-y,-z would make negative
    assert 850 < c.ktc < 1070 and c.krc > 0 and c.kte > 0 and c.kre > 0
    assert all(r.window.revolutions == 96 for r in real_fit)


# ----------------------------------------------------------------------------- properties

tools = st.builds(Tool, flutes=st.integers(1, 6), diameter_mm=st.floats(4.0, 30.0),
                  helix_deg=st.floats(-50.0, 50.0))
coefficient_sets = st.builds(CuttingCoefficients, ktc=st.floats(300, 2500), krc=st.floats(50, 1200),
                             kac=st.floats(-300, 300), kte=st.floats(1, 60), kre=st.floats(1, 60),
                             kae=st.floats(-20, 20))
conditions = st.fixed_dictionaries({
    "immersion": st.floats(0.1, 1.0), "milling": st.sampled_from(["up", "down"]),
    "depth": st.floats(0.5, 5.0), "rpm": st.floats(500.0, 20000.0)})


def step_error_bound(tool, cond, samples_per_rev):
    """Bound on the relative sampling error of a revolution mean of a force with steps.

    A step J between two samples moves the trapezoid integral by up to J dt / 2; a flute
    entering and leaving the cut gives two steps of about its force, whose mean over the turn
    is that force times the engaged fraction f of the revolution, so the relative error of a
    revolution mean is at most 1 / (samples_per_rev * f). The regression spreads such errors
    over slopes and intercepts (an edge-force step error that differs between two feeds
    becomes a slope error), so the tests allow twice this.
    """
    from forcecoef.model import immersion_angles

    start, stop = immersion_angles(cond["immersion"] * tool.diameter_mm, tool.diameter_mm,
                                   cond["milling"])
    fraction = float(stop - start) / (2 * np.pi)
    return 1.0 / (samples_per_rev * fraction)


def cuts_for(tool, cond, feeds=(0.03, 0.08, 0.15)):
    return [Cut(feed_mm_per_tooth=f, axial_depth_mm=cond["depth"],
                radial_depth_mm=cond["immersion"] * tool.diameter_mm, rpm=cond["rpm"],
                milling=cond["milling"]) for f in feeds]


@settings(deadline=None, max_examples=20)
@given(tool=tools, k=coefficient_sets, cond=conditions)
def test_simulate_then_fit_recovers_the_coefficients(tool, k, cond):
    coefficients, diagnostics = fit_group(averages_of(tool, cuts_for(tool, cond), k,
                                                      samples_per_rev=2000.37))
    # noise-free: the only error is the sampling of forces that step where flutes enter and
    # leave the cut (step_error_bound: 0.5 % for a single flute engaged 10 % of the turn at
    # 2000 samples/rev, 0.1 % in a slot; the test allows twice that); the helix spreads the
    # steps, the sliding sample phase averages part of them out
    bound = 2 * step_error_bound(tool, cond, 2000.37)
    np.testing.assert_array_less(scaled_error(coefficients, k), max(bound, 1e-3))
    assert np.all(diagnostics.r2[np.isfinite(diagnostics.r2)] <= 1.0)


@settings(deadline=None, max_examples=6)
@given(tool=tools, k=coefficient_sets, cond=conditions, corner=st.floats(0.05, 1.0))
def test_simulate_then_fit_recovers_the_coefficients_of_a_bull_nose_tool(tool, k, cond, corner):
    # the same with a corner radius (within the cut or deeper than it): the recordings come from
    # 8 discs, A and B of the fit from closed-form integrals over the torus; they agree because
    # each disc integrates its kappa factors exactly (with mid-height weights 8 discs put the
    # edge terms several % off); same sampling bound as above
    tool = replace(tool, corner_radius_mm=min(corner * cond["depth"] * 1.5, tool.radius_mm))
    coefficients, _ = fit_group(averages_of(tool, cuts_for(tool, cond), k, samples_per_rev=2000.37))
    bound = 2 * step_error_bound(tool, cond, 2000.37)
    np.testing.assert_array_less(scaled_error(coefficients, k), max(bound, 1e-3))


@settings(deadline=None, max_examples=15)
@given(tool=tools, k=coefficient_sets, cond=conditions, shift=st.floats(0.5, 500.0))
def test_fit_is_unchanged_by_a_time_shift(tool, k, cond, shift):
    cuts = cuts_for(tool, cond)
    a, _ = fit_group(averages_of(tool, cuts, k, noise_N=0.5, seed=3))
    b, _ = fit_group(averages_of(tool, cuts, k, noise_N=0.5, seed=3, shift_s=shift))
    # same samples, times shifted: only floating-point rounding of the larger times differs
    np.testing.assert_array_less(scaled_error(b, a), 1e-7)


@settings(deadline=None, max_examples=15)
@given(tool=tools, k=coefficient_sets, cond=conditions, rates=st.tuples(st.floats(720, 1000),
                                                                       st.floats(1800, 2500)))
def test_fit_is_unchanged_by_the_sampling_rate(tool, k, cond, rates):
    cuts = cuts_for(tool, cond)
    # sampling asynchronous with the spindle (a fractional number of samples per revolution,
    # as with a real dynamometer), given windows of 8 revolutions: a noise-free force with
    # steps makes the one-revolution means drift by a fraction of J dt / T, which automatic
    # detection must not be asked to tell from a ramp (see forcecoef.averaging)
    a, _ = fit_group(averages_of(tool, cuts, k, samples_per_rev=rates[0] + 0.37, window_revs=8))
    b, _ = fit_group(averages_of(tool, cuts, k, samples_per_rev=rates[1] + 0.37, window_revs=8))
    # each is within the sampling error of forces with steps (step_error_bound) of the true
    # averages, so they differ by at most the sum of the two bounds
    bound = 2 * (step_error_bound(tool, cond, rates[0]) + step_error_bound(tool, cond, rates[1]))
    np.testing.assert_array_less(scaled_error(b, a), max(bound, 1e-3))


@settings(deadline=None, max_examples=15)
@given(tool=tools, k=coefficient_sets, cond=conditions, revs=st.tuples(st.integers(1, 4),
                                                                      st.integers(5, 9)),
       runout_um=st.floats(0.0, 10.0))
def test_fit_is_unchanged_by_the_number_of_revolutions(tool, k, cond, revs, runout_um):
    cuts = cuts_for(tool, cond)
    runout = replace(tool, runout_mm=runout_um / 1000.0, runout_angle_deg=30.0)
    # 720 samples per revolution exactly: every revolution is sampled at the same angles, so
    # with or without runout every whole revolution has the same mean, to rounding
    a, _ = fit_group(averages_of(tool, cuts, k, runout_tool=runout, window_revs=revs[0]))
    b, _ = fit_group(averages_of(tool, cuts, k, runout_tool=runout, window_revs=revs[1]))
    np.testing.assert_array_less(scaled_error(b, a), 1e-9)


@settings(deadline=None, max_examples=20)
@given(data=st.data())
def test_fit_does_not_depend_on_the_order_of_trials(data):
    tool = Tool(flutes=3, diameter_mm=12.0, helix_deg=35.0)
    k = table_3_3()[2300]
    groups = []
    for rpm in (1300.0, 2300.0):
        cuts = [Cut(feed_mm_per_tooth=f, axial_depth_mm=2.0, radial_depth_mm=12.0, rpm=rpm)
                for f in FEEDS]
        groups += averages_of(tool, cuts, k, noise_N=1.0, seed=int(rpm), samples_per_rev=90,
                              group=f"{rpm:g}")
    shuffled = data.draw(st.permutations(groups))
    for x, y in zip(fit(groups), fit(shuffled)):
        assert x.group == y.group
        np.testing.assert_array_equal(as_vector(x.coefficients), as_vector(y.coefficients))
        np.testing.assert_array_equal(x.diagnostics.residuals_N, y.diagnostics.residuals_N)


def test_helix_sign_of_the_trial_flips_only_kac():
    k = table_3_3()[1300]
    right = Tool(flutes=3, diameter_mm=12.0, helix_deg=35.0)
    cuts = [Cut(feed_mm_per_tooth=f, axial_depth_mm=2.0, radial_depth_mm=12.0, rpm=1300.0)
            for f in FEEDS]
    measured = averages_of(right, cuts, k)
    relabelled = [replace(a, tool=replace(a.tool, helix_deg=-35.0)) for a in measured]
    a, _ = fit_group(measured)
    b, _ = fit_group(relabelled)
    np.testing.assert_allclose(as_vector(b), as_vector(a) * [1, 1, -1, 1, 1, 1], rtol=1e-12)


# ----------------------------------------------------------------------------- statistics

def fabricated(forces, feeds=FEEDS, tool=None, cut=None, group="g"):
    """TrialAverages with given mean forces (on the tool), for testing the regression alone."""
    tool = tool or Tool(flutes=3, diameter_mm=12.0, helix_deg=35.0)
    base = cut or Cut(feed_mm_per_tooth=0.1, axial_depth_mm=2.0, radial_depth_mm=12.0, rpm=1300.0)
    window = SteadyWindow(start_s=0.0, end_s=0.46, revolutions=10, period_s=0.046, method="given")
    from forcecoef.averaging import Baseline

    return [TrialAverage(file=f"{group}_{i}.csv", group=group, tool=tool,
                         cut=replace(base, feed_mm_per_tooth=f), dyno_axes="-x,-y,-z", window=window,
                         baseline=Baseline(), mean_force_N=np.asarray(F),
                         revolution_means_N=np.tile(F, (10, 1)))
            for i, (f, F) in enumerate(zip(feeds, forces))]


def test_confidence_interval_propagates_through_a_inverse():
    # full slot: Fy = N a c Ktc / 4 + N a Kte / pi, so Ktc = 4 slope_y / (N a) and its 95 %
    # half-width is t(0.975, n-2) * se(slope_y) * 4 / (N a), computed here by hand
    k = table_3_3()[1300]
    tool = Tool(flutes=3, diameter_mm=12.0, helix_deg=35.0)
    rng = np.random.default_rng(2)
    feeds = (0.04, 0.08, 0.12, 0.16, 0.2, 0.24)
    forces = [average_forces(tool, Cut(feed_mm_per_tooth=f, axial_depth_mm=2.0, radial_depth_mm=12.0,
                                       rpm=1300.0), k) + rng.normal(0, 1.0, 3) for f in feeds]
    c, d = fit_group(fabricated(forces, feeds))
    x = np.asarray(feeds)
    y = np.asarray(forces)[:, 1]
    slope, intercept = np.polyfit(x, y, 1)
    residual = y - (slope * x + intercept)
    se = np.sqrt(residual @ residual / (x.size - 2) / np.sum((x - x.mean()) ** 2))
    half = 2.7764451 * se * 4 / (3 * 2.0)   # t(0.975, 4 dof) = 2.7764451
    low, high = d.ci95["Ktc"]
    assert c.ktc == pytest.approx(4 * slope / 6.0, rel=1e-10)
    assert 0.5 * (high - low) == pytest.approx(half, rel=1e-5)
    assert d.dof == 4


def test_curved_averages_are_flagged_not_hidden():
    feeds = (0.025, 0.05, 0.075, 0.1, 0.125)
    curved = [[-400 * f + 2000 * f * f - 20, 1500 * f + 30, -40 - 300 * f + 1500 * f * f] for f in feeds]
    c, d = fit_group(fabricated(curved, feeds))
    assert d.r2[1] == pytest.approx(1.0)
    assert any("Fz: curved in feed" in w for w in d.warnings)
    assert any(w.startswith("group g: Fx: R^2") for w in d.warnings)
    assert not any(": Fy:" in w for w in d.warnings)


def test_two_feeds_fit_but_warn_and_give_no_interval():
    k = table_3_3()[1300]
    tool = Tool(flutes=3, diameter_mm=12.0, helix_deg=35.0)
    forces = [average_forces(tool, Cut(feed_mm_per_tooth=f, axial_depth_mm=2.0, radial_depth_mm=12.0,
                                       rpm=1300.0), k) for f in (0.05, 0.2)]
    c, d = fit_group(fabricated(forces, (0.05, 0.2)))
    np.testing.assert_allclose(as_vector(c), as_vector(k), rtol=1e-9)
    assert np.isnan(d.ci95["Ktc"][0]) and d.dof == 0
    assert d.warnings[0] == ("group g: only 2 distinct feeds: linearity in feed cannot be checked "
                             "and no confidence interval exists: 2 trials fix the two parameters of each "
                             "axis's line exactly (zero residual degrees of freedom, so R^2 = 1 by "
                             "construction and says nothing)")


def test_an_exactly_determined_joint_fit_says_it_has_no_residual_dof():
    """issue 20 §3: two trials of different depths give 6 equations for 6 coefficients."""
    k = table_3_3()[1300]
    tool = Tool(flutes=3, diameter_mm=12.0, helix_deg=35.0)
    cuts = [Cut(feed_mm_per_tooth=f, axial_depth_mm=a, radial_depth_mm=r, rpm=1300.0)
            for f, a, r in ((0.05, 2.0, 12.0), (0.2, 3.0, 4.0))]
    averages = [replace(t, cut=c) for t, c in zip(fabricated([average_forces(tool, c, k) for c in cuts],
                                                             (0.05, 0.2)), cuts)]
    c, d = fit_group(averages)
    assert d.dof == 0
    assert any("exactly determined" in w and "zero residual degrees of freedom" in w for w in d.warnings)


def test_a_depth_series_at_one_feed_with_a_corner_radius_says_what_separates_kc_and_ke():
    k = table_3_3()[1300]
    tool = Tool(flutes=3, diameter_mm=12.0, helix_deg=35.0, corner_radius_mm=1.0)
    cuts = [Cut(feed_mm_per_tooth=0.1, axial_depth_mm=a, radial_depth_mm=12.0, rpm=1300.0) for a in (0.5, 1.0, 2.0, 3.0)]
    averages = [replace(t, cut=c) for t, c in zip(fabricated([average_forces(tool, c, k) for c in cuts],
                                                             (0.1,) * 4, tool=tool), cuts)]
    c, d = fit_group(averages)
    assert any("separated only by the corner radius's geometry" in w and "condition number" in w
               for w in d.warnings)


def test_edge_coefficients_per_helical_length_give_the_same_force():
    """Ke db = Ke' ds with ds = db / cos(beta): Ke' = Ke cos(beta); Kc unchanged."""
    from forcecoef.model import edge_coefficients_per_helical_length

    k = table_3_3()[1300]
    other = edge_coefficients_per_helical_length(k, 35.0)
    assert other.kte == pytest.approx(k.kte * np.cos(np.radians(35.0))) and other.ktc == k.ktc
    assert other.kae / other.kre == pytest.approx(k.kae / k.kre)


def test_fewer_than_two_feeds_is_refused():
    forces = [[1.0, 2.0, 3.0], [1.1, 2.1, 3.1]]
    with pytest.raises(FitError, match=r"group 'g': fewer than two distinct feeds \(0.1 mm/tooth in "
                                       r"2 trial\(s\)\); a slope needs at least two"):
        fit_group(fabricated(forces, (0.1, 0.1)))
    with pytest.raises(FitError, match=r"no trials to fit"):
        fit([])


def joint_trials(k, designs, feeds, noise_N=0.0, seed=0):
    """Closed-form mean forces (plus noise) of every (axial depth, radial depth) x feed, one group."""
    rng = np.random.default_rng(seed)
    tool = Tool(flutes=3, diameter_mm=12.0, helix_deg=35.0)
    out = []
    for j, (depth, width) in enumerate(designs):
        cut = Cut(feed_mm_per_tooth=0.1, axial_depth_mm=depth, radial_depth_mm=width, rpm=1300.0)
        forces = [average_forces(tool, replace(cut, feed_mm_per_tooth=f), k) + rng.normal(0, noise_N, 3)
                  for f in feeds]
        out += [replace(t, file=f"d{j}_{t.file}") for t in fabricated(forces, feeds, tool, cut)]
    return out


def test_a_group_over_depths_and_immersions_is_one_joint_fit():
    k = table_3_3()[1300]
    trials = joint_trials(k, [(2.0, 12.0), (3.0, 12.0), (2.0, 4.0)], (0.05, 0.1, 0.15))
    ((c, d),) = fit(trials)
    # noise-free closed-form averages: the shared coefficients come back to rounding
    for name, value in k.as_dict().items():
        assert c.as_dict()[name] == pytest.approx(value, rel=1e-9, abs=1e-9)
    assert d.warnings[0].startswith("group g: joint fit of 9 trials over 3 depth/immersion designs")
    assert np.all(np.isnan(d.slope_N_per_mm)) and d.dof == 27 - 6
    noisy = joint_trials(k, [(2.0, 12.0), (3.0, 12.0), (2.0, 4.0)], (0.05, 0.1, 0.15), noise_N=0.5,
                         seed=1)
    ((c, d),) = fit(noisy)
    for name, value in k.as_dict().items():
        low, high = d.ci95[name]
        assert low < c.as_dict()[name] < high
    assert c.ktc == pytest.approx(k.ktc, rel=0.01)


def test_a_depth_series_at_one_feed_is_refused_with_the_reason():
    k = table_3_3()[1300]
    trials = joint_trials(k, [(1.0, 12.0), (2.0, 12.0), (3.0, 12.0)], (0.1,))
    with pytest.raises(FitError, match=r"group 'g': its trials differ in depth or immersion but fix "
                                       r"only 3 of the 6 coefficients: at one feed a depth series "
                                       r"gives only the combination a \(Kc c \+ Ke\)"):
        fit(trials)


def test_results_are_frozen_and_unpack():
    result = fit(fabricated([[1, 2, 3], [2, 3, 4], [3, 4, 5.5]], (0.05, 0.1, 0.15)))[0]
    coefficients, diagnostics = result
    assert coefficients is result.coefficients and diagnostics.group == "g"
    assert set(diagnostics.ci95) == set(COEFFICIENT_NAMES)
    with pytest.raises(ValueError):
        diagnostics.residuals_N[0, 0] = 0.0
    with pytest.raises(AttributeError):
        diagnostics.group = "h"
    A, B = average_force_matrices(Tool(flutes=3, diameter_mm=12.0, helix_deg=35.0),
                                  Cut(feed_mm_per_tooth=0.1, axial_depth_mm=2.0, radial_depth_mm=12.0,
                                      rpm=1300.0))
    np.testing.assert_allclose(diagnostics.A, A)
