"""``thinwall simulate``: records, summary, refusals, the controller in the loop, the figure."""

from __future__ import annotations

import dataclasses
import json

import pytest

from thinwall.cli import main

BASE = ["simulate", "--mode", "800,0.03,2500", "--depth", "1", "--x", "0:-5", "--no-progress"]


def run_json(capsys, argv):
    code = main([*argv, "--json"])
    out, err = capsys.readouterr()
    return code, (json.loads(out) if out.strip() else None), err


def test_json_holds_the_surface_and_one_summary(capsys):
    code, doc, err = run_json(capsys, BASE)
    assert code == 0, err
    surface = [r for r in doc["results"] if r["kind"] == "surface"]
    (summary,) = [r for r in doc["results"] if r["kind"] == "summary"]
    assert {"x_mm", "y_mm", "sle_mm"} <= set(surface[0])
    assert {"chatter", "chatter_frequency_Hz", "max_sle_mm", "contact_lost_mm"} <= set(summary)
    assert summary["chatter"] is False and summary["chatter_frequency_Hz"] is None
    assert summary["contact_lost_mm"] == []
    assert {r["x_mm"] for r in surface} == {-0.5, -1.5, -2.5, -3.5, -4.5}
    # the frequency-domain model on the same line, for comparison
    assert abs(summary["frequency_max_sle_mm"] - summary["probe_max_sle_mm"]) < 1e-3


@pytest.mark.slow
def test_a_chattering_supported_cut_reports_frequency_and_contact_loss(capsys, tmp_path):
    png = tmp_path / "sim.png"
    code, doc, err = run_json(capsys, ["simulate", "--mode", "800,0.02,2500", "--depth", "6", "--x", "0:-10",
                                       "--support-force", "60", "--support-stiffness", "2000",
                                       "--support-damping", "0.05", "--png", str(png), "--no-progress"])
    assert code == 0, err
    summary = doc["results"][-1]
    assert summary["chatter"] is True and 800 < summary["chatter_frequency_Hz"] < 1200
    assert summary["contact_lost_mm"] and summary["min_support_force_N"] == 0.0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_fcm_in_the_loop_holds_the_mean_support_force():
    # a position-held head is a spring: the mean cutting force compresses it beyond the preload; FCM (the
    # thesis's PID, controllers.pid, in the loop every 10 ms) brings the mean contact force back to it
    import numpy as np

    from forcecoef.scenario import load_scenario
    from simulation import ModalWall, SupportHead, simulate_pass
    from thinwall.pipelines.simulate import PIDSupportController

    scenario = load_scenario("scenario_peripheral")
    wall = ModalWall.from_modes([800.0], [0.03], [2500.0])
    head = SupportHead(stiffness_N_per_mm=3000.0, damping_Ns_per_mm=0.1, preload_N=120.0)
    kwargs = dict(axial_depth_mm=1.0, x_start_mm=0.0, x_stop_mm=-100.0, head=head, steps_per_tooth=110)
    held = simulate_pass(scenario, wall, **kwargs)
    fcm = PIDSupportController("fcm", initial_push_mm=head.initial_push_mm(1 / 2500.0), target_force_N=120.0)
    controlled = simulate_pass(scenario, wall, controller=fcm, **kwargs)
    from forcecoef.model import average_forces

    cut = dataclasses.replace(scenario.cut, axial_depth_mm=1.0)
    mean_cut = average_forces(scenario.tool, cut, scenario.coefficients)[1]
    tail = slice(-150 * 110, None)                                  # the last 150 tooth periods
    # spring in parallel with the wall: the head takes k_s / (k + k_s) of the mean cutting force
    assert np.mean(held.support_force_N[tail]) == pytest.approx(120.0 + 3000 / 5500 * mean_cut, abs=0.3)
    assert np.mean(controlled.support_force_N[tail]) == pytest.approx(120.0, abs=0.5)
    assert len(fcm.history) >= 50 and np.ptp(controlled.push_mm) > 0


@pytest.mark.parametrize("argv, fragment", [
    (["simulate", "--mode", "800,0.03,2500", "--mode", "3000,0.02,9000", "--x", "0:-5", "--steps-per-tooth", "100"],
     "mode 2 (3000.0 Hz)"),
    (["simulate", "--mode", "800,0.03,2500", "--max-steps", "1000"], "would take about"),
    (["simulate", "--x", "0:-5"], "--mode"),
    (["simulate", "--mode", "800,0.03,2500", "--controller", "fcm", "--x", "0:-5"], "support head"),
    (["simulate", "--mode", "800,0.03,2500", "--x", "0:0"], "--x"),
])
def test_bad_input_is_one_line_naming_the_problem(capsys, argv, fragment):
    code, doc, err = run_json(capsys, argv)
    assert code == 2 and fragment in err and len(err.strip().splitlines()) == 1


def test_the_default_steps_per_tooth_resolve_the_highest_mode(capsys):
    # without --steps-per-tooth: 100, or 20 steps per period of the highest mode (3 kHz at 7000 rpm: 257.1; +1 % margin)
    code, doc, err = run_json(capsys, ["simulate", "--mode", "800,0.03,2500", "--mode", "3000,0.02,9000", "--depth", "1",
                                       "--x", "0:-3"])
    assert code == 0, err
    (summary,) = [r for r in doc["results"] if r["kind"] == "summary"]
    assert summary["steps_per_tooth"] == 260
