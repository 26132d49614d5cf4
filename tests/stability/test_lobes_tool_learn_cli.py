"""`thinwall lobes` with the tool, the spindle, the helix and the recommendation; `thinwall lobes learn`."""

from __future__ import annotations

import json

import numpy as np
import pytest

from stability import WallDynamics, process_from_scenario
from stability.tool import relative_dynamics
from stability.zoa import zoa_envelope
from thinwall.cli import main


def run(capsys, *argv):
    code = main(["lobes", *argv])
    out, err = capsys.readouterr()
    assert code == 0, err
    return out


def test_the_tool_adds_its_receptance(capsys):
    payload = json.loads(run(capsys, "--mode", "800,0.02,3000", "--tool-mode", "1500,0.03,8000", "--rpm",
                             "6000:9000:500", "--method", "zoa", "--radial-immersion", "0.5", "--json"))
    from forcecoef.scenario import load_scenario

    p = process_from_scenario(load_scenario("scenario_peripheral"), radial_immersion=0.5)
    both = relative_dynamics(WallDynamics.from_modes([800], [0.02], [3000]),
                             WallDynamics.from_modes([1500], [0.03], [8000]))
    expected = zoa_envelope(p, both, np.arange(6000, 9001, 500.0))
    np.testing.assert_allclose([r["depth_limit_mm"] for r in payload["results"]], expected["depth_limit_mm"])
    np.testing.assert_allclose([r["chatter_frequency_Hz"] for r in payload["results"]],
                               expected["chatter_frequency_Hz"])
    assert payload["inputs"]["tool"]["from"] == [{"fn_Hz": 1500.0, "zeta": 0.03, "k_N_per_mm": 8000.0}]


def test_spindle_operating_point_and_recommendation(capsys, tmp_path):
    png = tmp_path / "l.png"
    out = run(capsys, "--mode", "800,0.02,3000", "--rpm", "5000:20000:1000", "--depths", "20", "--steps", "20",
              "--spindle-power", "3", "--spindle-torque", "10", "--operating-point", "7000,1.5", "--recommend",
              "--png", str(png), "--json")
    payload = json.loads(out)
    assert png.stat().st_size > 0
    point, best = payload["operating_point"], payload["recommended"]
    assert point["nearest_rpm"] == 7000 and point["stable"] == (1.5 < point["depth_limit_mm"])
    assert point["chatter_frequency_Hz"] > 0
    rec = {r["rpm"]: r for r in payload["results"]}[best["rpm"]]
    spindle = {r["rpm"]: r["depth_limit_mm"] for r in payload["spindle_limit"]}
    limit = rec["depth_limit_mm"] if rec["depth_limit_mm"] is not None else payload["inputs"]["sdm"]["depth_max_mm"]
    assert best["depth_mm"] <= 0.9 * limit * (1 + 1e-9) or best["limited_by"] == "depth grid"
    assert best["depth_mm"] <= spindle[best["rpm"]] * (1 + 1e-9)
    assert payload["inputs"]["spindle"]["power_kW"] == 3.0


def test_axial_discs_resolve_the_scenarios_helix(capsys):
    payload = json.loads(run(capsys, "--mode", "875,0.02,20000", "--rpm", "11000:12000:500", "--depths", "30",
                             "--steps", "20", "--axial-discs", "10", "--depth-max", "40", "--json"))
    assert not any("helix" in w for w in payload["warnings"])
    assert payload["inputs"]["sdm"]["axial_discs"] == 10


def refused(capsys, *argv):
    code = main(["lobes", *argv])
    _, err = capsys.readouterr()
    assert code != 0
    return err


def test_tool_options_are_checked(capsys):
    assert "--tool-mode: expected 3 numbers" in refused(capsys, "--mode", "800,0.02,3000", "--tool-mode", "1500,0.03",
                                                        "--rpm", "6000:7000:500")
    assert "not both" in refused(capsys, "--mode", "800,0.02,3000", "--tool-mode", "1500,0.03,8000", "--tool-frf",
                                 "x.csv", "--rpm", "6000:7000:500")
    assert "--operating-point 7000,-1" in refused(capsys, "--mode", "800,0.02,3000", "--operating-point", "7000,-1",
                                                  "--rpm", "6000:7000:500", "--method", "zoa")


PART = ('name = "n"\n[wall]\nlength_mm = 100.0\nheight_mm = 50.0\nthickness_mm = 4.0\n'
        '[material]\nname = "Al 6082-T6"\n[measurements]\n'
        'modes = [ { x_mm = -50.0, y_mm = -6.0, fn_Hz = 900.0, damping_ratio = 0.02, stiffness_N_per_mm = 3000.0 } ]\n'
        '{cuts}[process]\nscenario = "scenario_peripheral"\n')


def test_lobes_learn_reports_the_posterior_and_flags_a_contradicted_cut(capsys, tmp_path):
    (tmp_path / "cuts.csv").write_text("rpm,axial_depth_mm,radial_depth_mm,result\n7000,10,2,stable\n")
    part = tmp_path / "p.toml"
    part.write_text(PART.replace("{cuts}", 'cuts = "cuts.csv"\n'))
    png = tmp_path / "learn.png"
    payload = json.loads(run(capsys, "learn", "--part", str(part), "--x", "-50", "--y", "-6", "--rpm",
                             "4000:12000:500", "--mcmc-steps", "60", "--png", str(png), "--json"))
    assert png.stat().st_size > 0
    assert {"results", "warnings", "inputs", "parameters", "cuts", "sdm_check"} <= set(payload)
    assert [p["name"] for p in payload["parameters"]] == ["fn_1_Hz", "zeta_1", "k_1_N_per_mm"]
    (cut,) = payload["cuts"]
    # one mode of 3000 N/mm at 2 % cannot carry 10 mm at 7000 rpm: the model contradicts the cut
    assert cut["model_limit_mm"] < 10 and cut["contradicts_model"] and cut["p_stable_prior"] < 0.1
    assert cut["damping_factor_required"] > 1
    assert cut["p_stable_posterior"] > cut["p_stable_prior"]
    assert any("contradicts" in w for w in payload["warnings"])
    zeta = payload["parameters"][1]
    assert zeta["posterior_median"] > zeta["prior_median"]  # the stable cut asks for more damping
    r = payload["results"][0]
    assert r["depth_limit_5_mm"] <= r["depth_limit_median_mm"] <= r["depth_limit_95_mm"]


def test_lobes_learn_needs_cuts(capsys, tmp_path):
    part = tmp_path / "p.toml"
    part.write_text(PART.replace("{cuts}", ""))
    assert "no [measurements] cuts and no --cuts" in refused(capsys, "learn", "--part", str(part), "--x", "-50",
                                                             "--y", "-6", "--rpm", "4000:12000:500")
    (tmp_path / "bad.csv").write_text("rpm,axial_depth_mm,result\n7000,10,stable\n")
    assert "bad.csv: missing column(s) radial_depth_mm" in refused(
        capsys, "learn", "--part", str(part), "--x", "-50", "--y", "-6", "--rpm", "4000:12000:500", "--cuts",
        str(tmp_path / "bad.csv"))
