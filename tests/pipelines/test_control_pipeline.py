"""Controllers on a part (issue 10 §3): steady states by hand on the pocketed_rib example, refusals,
tuning over the part's stiffness range, and the thesis part giving today's numbers."""

import math

import numpy as np
import pytest

from thinwall.parts import resolve_part
from thinwall.pipelines.control import (contact_force_needed_N, part_path, prepare_pass, run_controller_for_part,
                                        tune_for_part)
from thinwall_base.errors import FitError, InvalidParameterError

#: A 20 mm segment of the probe line, mid-wall: the calibrated map varies < 2 % along it
#: (1210..1230 N/mm, under the pocket), so the hand calculations take k as its mean there.
SEGMENT = [(-75.0, -6.0), (-55.0, -6.0)]
DELTA_MM = -0.05   # constant undercut error over the whole wall


@pytest.fixture(scope="module")
def rib():
    return resolve_part("pocketed_rib")


@pytest.fixture(scope="module")
def csvs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("rib")
    seg = folder / "segment.csv"
    seg.write_text("x_mm,y_mm\n" + "\n".join(f"{x},{y}" for x, y in SEGMENT) + "\n")
    err = folder / "error.csv"
    err.write_text(f"x_mm,error_mm\n-180,{DELTA_MM}\n0,{DELTA_MM}\n")
    return {"segment": seg, "error": err, "folder": folder}


def _peak_force(process, depth_mm=None):
    """Peak, mean and least deflecting force (Fy) over one tooth period at a constant radial depth
    (default the nominal one), direct force model. [N]"""
    tool = process.tool
    phi = np.linspace(0.0, 2 * math.pi / tool.flutes, 3600, endpoint=False)
    depth = process.nominal_depth_mm if depth_mm is None else depth_mm
    f = process.scenario.force_N(phi, depth, depth_kind="radial", component="Fy", n_discs=400)
    return float(f.max()), float(f.mean()), float(f.min())


def _second_half(run, values):
    """Samples of the second half of the pass (the loop has settled: 0.1 s design settling, 0.8 s pass)."""
    half = run.result.time_s >= 0.5 * run.result.time_s[-1]
    return values[half]


def test_rib_runs_peripheral_on_its_own_map(rib, csvs):
    prep = prepare_pass(rib, path=csvs["segment"], position_error=csvs["error"])
    assert prep.operation == "peripheral"              # scenario_peripheral: a = 10 mm > b = 2 mm
    assert prep.stiffness_model.startswith("calibrated (8 probe points")
    lo, hi = prep.stiffness_range_N_per_mm
    assert 1200 < lo < hi < 1240 and hi / lo < 1.02   # the 'uniform segment' of the hand calculations
    np.testing.assert_allclose(prep.position_error.at(prep.path.s_mm), DELTA_MM)


def test_unsupported_sle_is_force_over_stiffness_minus_error(rib, csvs):
    run = run_controller_for_part(rib, "none", path=csvs["segment"], position_error=csvs["error"])
    r = run.result
    # the plant's identity at every sample: SLE = Fc(d')/k - delta_pe, to 1e-6 mm (the depth
    # solver's tolerance; the force is the tabulated model between table nodes)
    np.testing.assert_allclose(r.sle_mm, r.cutting_force_N / r.stiffness_N_per_mm - r.position_error_mm,
                               rtol=0, atol=1e-6)
    # by hand: the scalar fixed point SLE = F_peak(d0 - SLE)/k - delta at the surface, with the
    # direct force model at a constant depth. Within 3 %: the loop solves the depth per angle, so its
    # surface sample is the peak of F(phi, d'(phi)), not of F at one constant depth (2.2 % lower here);
    # k varies 1.7 % along the segment; the loop samples the peak every 3 deg
    from scipy.optimize import brentq

    process = run.prepared.process
    d0 = process.nominal_depth_mm
    k = float(np.mean(r.stiffness_N_per_mm))
    hand = brentq(lambda sle: _peak_force(process, d0 - sle)[0] / k - DELTA_MM - sle, 0.0, d0)
    assert float(r.surface_sle_mm.mean()) == pytest.approx(hand, rel=0.03)


def test_tcm_steady_state_cancels_sle(rib, csvs):
    # without the part's 350 N limit (applied by default since issue 20): the push TCM needs exceeds it
    run = run_controller_for_part(rib, "tcm", path=csvs["segment"], position_error=csvs["error"], safe=False)
    r = run.result
    unsupported = float(run.unsupported.surface_sle_mm.mean())
    surface = _second_half(run, np.where(r.generating, r.sle_mm, np.nan))
    # TCM drives the mean surface SLE to 0: < 1 % of the unsupported SLE once settled
    assert abs(np.nanmean(surface)) < 0.01 * unsupported
    # ... so Fs = mean surface Fc - k delta_pe, within 0.5 % (k varies 1.7 % along the segment)
    k = float(np.mean(r.stiffness_N_per_mm))
    support = float(np.mean(_second_half(run, r.support_force_N)))
    surface_force = float(np.nanmean(_second_half(run, np.where(r.generating, r.cutting_force_N, np.nan))))
    assert support == pytest.approx(surface_force - k * DELTA_MM, rel=0.005)
    # and by hand with d' = d0: Fs = F_peak(d0) - k delta_pe, within 4 % (the per-angle depth moves
    # the surface sample off the constant-depth peak: 2.6 % here, as in the unsupported test)
    peak, _, _ = _peak_force(run.prepared.process)
    assert support == pytest.approx(peak - k * DELTA_MM, rel=0.04)


def test_fcm_holds_the_target_force(rib, csvs):
    run = run_controller_for_part(rib, "fcm", path=csvs["segment"], position_error=csvs["error"],
                                  target_force_N=150.0)
    support = _second_half(run, run.result.support_force_N)
    # the measured signal is the period mean of k(x) dz: held at the set-point within 0.5 %
    assert float(np.mean(support)) == pytest.approx(150.0, rel=0.005)


def test_refuses_a_path_off_the_wall(rib, csvs):
    bad = csvs["folder"] / "off.csv"
    bad.write_text("x_mm,y_mm\n-20,-6\n10,-6\n")
    with pytest.raises(InvalidParameterError, match=r"leaves the wall at point \d+ \(x=[0-9.e-]+, y=-6\).*"
                                                    r"x in \[-180, 0\], y in \[-60, 0\]"):
        prepare_pass(rib, path=bad)


def test_refuses_a_path_on_a_clamped_edge(rib, csvs):
    bad = csvs["folder"] / "clamp.csv"
    bad.write_text("x_mm,y_mm\n-180,-6\n-150,-6\n")      # the rib is clamped on its left edge
    with pytest.raises(InvalidParameterError, match="touches a clamped edge"):
        prepare_pass(rib, path=bad)


def test_refuses_an_error_profile_short_of_the_path(rib, csvs):
    short = csvs["folder"] / "short.csv"
    short.write_text("x_mm,error_mm\n-60,-0.1\n0,-0.1\n")
    with pytest.raises(InvalidParameterError, match=r"covers x in \[-60, 0\] mm.*x in \[-75, -55\] mm"):
        prepare_pass(rib, path=csvs["segment"], position_error=short)


def test_refuses_a_force_limit_below_contact(rib, csvs):
    prep = prepare_pass(rib, path=csvs["segment"])
    _, mean, low = _peak_force(prep.process)
    needed = mean - low            # the caster held over a period: contact force swings with Fc (rigid contact)
    assert prep.contact_force_needed_N == pytest.approx(needed, rel=0.01)
    assert needed > 50             # peripheral: the force is 0 between the teeth
    with pytest.raises(InvalidParameterError, match=rf"below the {prep.contact_force_needed_N:.1f} N"):
        prepare_pass(rib, path=csvs["segment"], force_limit_N=50.0)
    assert prepare_pass(rib, path=csvs["segment"], safe=True).force_limit_N == 350.0


def test_the_parts_force_limit_applies_by_default(rib, csvs):
    """issue 20 §3: support.force_limit_N applies without --safe; --no-limit (safe=False) lifts it."""
    from thinwall.cli import main

    assert prepare_pass(rib, path=csvs["segment"]).force_limit_N == 350.0
    assert prepare_pass(rib, path=csvs["segment"], safe=False).force_limit_N is None
    assert main(["control", "--controller", "tcm", "--no-limit"]) == 2  # refused without --part


def test_contact_force_with_contact_stiffness():
    from controllers.process import peripheral_process

    process = peripheral_process()
    rigid = contact_force_needed_N(process, [1000.0, 3000.0])
    soft = contact_force_needed_N(process, [1000.0, 3000.0], contact_stiffness_N_per_mm=1000.0)
    assert soft == pytest.approx(rigid * 0.5)          # kc / (k + kc) at the softest point, k = kc


def test_straight_follows_the_part(rib):
    path = part_path(rib, "straight")
    # probe line y = -6; from 5 thicknesses (25 mm) off the clamped left edge to the free right edge
    assert np.all(path.y_mm == -6.0)
    assert path.x_mm[0] == pytest.approx(-155.0) and path.x_mm[-1] == pytest.approx(0.0)


def test_tcm_tuning_meets_the_spec_over_the_range(rib):
    from controllers.metrics import plant_gain, step_info, step_response
    from controllers.pid import DiscretePID

    tuned = tune_for_part(rib, "tcm", settling_s=0.1)
    lo, hi = tuned.stiffness_range_N_per_mm
    path = part_path(rib, "straight")
    from thinwall.pipelines.control import part_stiffness_map

    smap, _ = part_stiffness_map(rib)
    k = smap.stiffness_N_per_mm(path.x_mm, path.y_mm)
    assert (lo, hi) == pytest.approx((k.min(), k.max()))
    pid = DiscretePID(gains=tuned.gains, period_s=0.01)
    for stiffness in (lo, hi):
        t, y = step_response(pid, plant_gain("thickness_error", stiffness, tuned.force_slope_N_per_mm),
                             n_periods=100)
        info = step_info(y, t, yfinal=1.0)
        assert info["SettlingTime"] <= 0.1 + 1e-9
    assert tuned.worst_settling_time_s <= 0.1 + 1e-9


def test_force_loops_tuned_over_the_range(rib):
    # FMM's plant gain k^2/(k+S) spans 12x along the straight pass; tuned at the soft end, the PI
    # (Kp = Ki T/2) still settles within 0.1 s at the stiff end (faster, with overshoot there)
    for name in ("fmm", "fcm", "fmm-gs"):
        tuned = tune_for_part(rib, name, settling_s=0.1)
        assert tuned.worst_settling_time_s <= 0.1 + 1e-9
        assert all(c["stable"] for c in tuned.checks)


def test_tuning_refuses_an_impossible_target(rib):
    with pytest.raises(FitError, match="settles within 0.005 s"):
        tune_for_part(rib, "tcm", settling_s=0.005)     # shorter than one 10 ms control period
    with pytest.raises(InvalidParameterError, match="no feedback"):
        tune_for_part(rib, "planner")


def test_thesis_part_gives_todays_numbers():
    from controllers.runs import RunSpec, run_controller

    today = run_controller(RunSpec(controller="tcm", case=1)).payload()
    # the thesis runs have no limit unless --safe; the part's limit applies by default: lift it (--no-limit)
    part = run_controller_for_part(resolve_part("thesis"), "tcm", position_error="case1", safe=False).record()
    for key in ("mean_sle_mm", "mean_support_force_N", "max_support_force_N", "settling_time_s", "improvement_pct"):
        assert part[key] == today[key]
    assert part["operation"] == "face" and part["stiffness_model"] == "measured"
    # safe mode on the circle, Case 2 (the baseline's `control --controller tcm --path circle --case 2 --safe`)
    today = run_controller(RunSpec(controller="tcm", case=2, path="circle", force_limit_N=350.0)).payload()
    part = run_controller_for_part(resolve_part("thesis"), "tcm", path="circle", position_error=2, safe=True).record()
    for key in ("mean_sle_mm", "mean_support_force_N", "max_support_force_N", "improvement_pct"):
        assert part[key] == today[key]


def test_sweep_controllers_by_paths(rib, csvs):
    from thinwall.pipelines.control import sweep_for_part

    other = csvs["folder"] / "other.csv"
    other.write_text("x_mm,y_mm\n-50,-10\n-35,-20\n")
    seen = []
    sweep = sweep_for_part(rib, ("none", "fcm", "tcm"), [csvs["segment"], other], position_error=csvs["error"],
                           progress=seen.append)
    records = sweep.records()
    assert [(r["controller"], r["path"]) for r in records] == [
        (c, p) for p in ("segment", "other") for c in ("none", "fcm", "tcm")]
    assert len(seen) == 6
    # one baseline per path: every run on a path reports the same unsupported SLE, that of "none"
    for path in ("segment", "other"):
        rows = [r for r in records if r["path"] == path]
        assert {r["unsupported_mean_sle_mm"] for r in rows} == {rows[0]["mean_sle_mm"]}
    payload = sweep.payload()
    assert set(payload) == {"results", "warnings", "inputs", "step_metrics"}
    assert payload["inputs"]["paths"] == ["segment", "other"]
    text = sweep.to_text()
    assert "segment" in text and "other" in text
    # a refusal on any path comes before any run
    with pytest.raises(InvalidParameterError, match="leaves the wall"):
        sweep_for_part(rib, ("none",), [csvs["segment"], "circle"])


def test_run_text_and_json_convention(rib, csvs):
    run = run_controller_for_part(rib, "fmm", path=csvs["segment"], position_error=csvs["error"], safe=True)
    payload = run.payload()
    # the thesis run's document (issue 20 §3): gains, contact, step and step_metrics beside the record
    assert set(payload) == {"results", "warnings", "inputs", "gains", "contact", "step", "step_metrics"}
    record = payload["results"][0]
    assert record["force_limit_N"] == 350.0 and record["contact_lost"] is True
    # FMM balances the cutting force, which is 0 between the teeth in peripheral milling (thesis §4.3.4.3)
    assert any("cutting_force_zero" in w for w in payload["warnings"])
    assert payload["inputs"]["position_error_given"] == str(csvs["error"])
    assert "contact needs >=" in run.to_text()


def test_tuned_gains_run_on_the_part(rib, csvs):
    run = run_controller_for_part(rib, "tcm", path=csvs["segment"], position_error=csvs["error"], gains="tuned")
    record = run.record()
    assert record["gains_source"] == "tuned"
    assert record["ki_per_s"] == pytest.approx(run.tuning.gains.ki)
    assert record["settling_time_s"] <= 0.1 + 1e-9
    with pytest.raises(InvalidParameterError, match="'tuned'"):
        run_controller_for_part(rib, "tcm", path=csvs["segment"], gains="fast")


def test_bad_csv_inputs_name_the_file(rib, csvs):
    from thinwall_base.errors import InputFileError

    cols = csvs["folder"] / "cols.csv"
    cols.write_text("x,y\n-20,-6\n-10,-6\n")
    with pytest.raises(InputFileError, match=r"cols.csv: missing column\(s\) x_mm, y_mm"):
        prepare_pass(rib, path=cols)
    text = csvs["folder"] / "text.csv"
    text.write_text("x_mm,error_mm\n-70,abc\n-50,-0.1\n")
    with pytest.raises(InputFileError, match=r"text.csv: row 1: x_mm,error_mm must be finite numbers"):
        prepare_pass(rib, path=csvs["segment"], position_error=text)
    with pytest.raises(InputFileError, match="no such file"):
        prepare_pass(rib, path=csvs["folder"] / "absent.csv")
