"""`thinwall lobes` end to end through thinwall.cli.main."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from stability import CuttingProcess, WallDynamics
from stability.zoa import zoa_envelope
from thinwall.cli import main


def run(capsys, *argv):
    code = main(["lobes", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_json_follows_the_convention_and_matches_the_library(capsys):
    code, out, err = run(capsys, "--mode", "800,0.02,3000", "--rpm", "6000:9000:500", "--method", "zoa",
                         "--radial-immersion", "0.5", "--json")
    assert code == 0, err
    payload = json.loads(out)
    assert set(payload) == {"results", "warnings", "inputs"}
    assert [r["rpm"] for r in payload["results"]] == [6000, 6500, 7000, 7500, 8000, 8500, 9000]
    assert all(set(r) == {"rpm", "depth_limit_mm", "kind", "chatter_frequency_Hz"} for r in payload["results"])
    # scenario_peripheral: 2 flutes, Ktc 1168, Krc 632, down milling, helix 25 deg (taken as 0, said so)
    p = CuttingProcess(flutes=2, ktc_N_per_mm2=1168, krc_N_per_mm2=632, radial_immersion=0.5)
    expected = zoa_envelope(p, WallDynamics.from_modes([800], [0.02], [3000]), np.arange(6000, 9001, 500.0))
    np.testing.assert_allclose([r["depth_limit_mm"] for r in payload["results"]], expected["depth_limit_mm"])
    assert any("helix 25" in w for w in payload["warnings"])
    assert payload["inputs"]["scenario"] == "scenario_peripheral"
    assert payload["inputs"]["modes"] == [{"fn_Hz": 800.0, "zeta": 0.02, "k_N_per_mm": 3000.0}]


def test_support_raises_the_limits_and_both_are_reported(capsys, tmp_path):
    csv, png = tmp_path / "l.csv", tmp_path / "l.png"
    code, out, err = run(capsys, "--mode", "800,0.02,3000", "--rpm", "8000:12000:1000", "--depths", "40",
                         "--support-stiffness", "3000", "--support-damping", "0.2", "--json",
                         "--csv", str(csv), "--png", str(png))
    assert code == 0, err
    rows = json.loads(out)["results"]
    assert all(r["depth_limit_mm"] > 2 * r["depth_limit_unsupported_mm"] for r in rows)
    assert csv.read_text().splitlines()[0] == "rpm,depth_limit_mm,kind,depth_limit_unsupported_mm,kind_unsupported"
    assert png.read_bytes()[:4] == b"\x89PNG"
    # no overwrite without --force, and nothing written
    code, _, err = run(capsys, "--mode", "800,0.02,3000", "--rpm", "8000:9000:1000", "--csv", str(csv))
    assert code == 2 and ("--force" in err or "exists" in err), err


@pytest.mark.parametrize("argv,match", [
    (["--rpm", "1000:500:10", "--mode", "800,0.02,3000"], "--rpm"),
    (["--rpm", "1000:2000", "--mode", "800,0.02,3000"], "START:STOP:STEP"),
    (["--rpm", "1000:2000:100"], "--mode"),
    (["--rpm", "1000:2000:100", "--mode", "800,0.02"], "--mode"),
    (["--rpm", "1000:2000:100", "--mode", "800,0.02,3000", "--x", "-10", "--y", "-6"], "either"),
    (["--rpm", "1000:2000:100", "--mode", "800,0.02,3000", "--scenario", "nope.toml"], "nope.toml"),
    (["--rpm", "1000:2000:100", "--mode", "800,0.02,3000", "--radial-immersion", "1.5"], "radial-immersion"),
    # issue 20 §3: checked before the lobes are computed, naming the option (it was y_mm after 30 s)
    (["--rpm", "1000:200000:10", "--mode", "800,0.02,3000", "--sle-depth", "1"], "--sle-height -6 mm must lie"),
    (["--rpm", "1000:200000:10", "--mode", "800,0.02,3000", "--tolerance-mm", "0.01"], "needs --sle-depth"),
])
def test_bad_options_are_one_line_errors(capsys, argv, match, tmp_path):
    code, out, err = run(capsys, *argv, "--csv", str(tmp_path / "x.csv"))
    assert code == 2
    assert match in err and err.count("\n") == 1
    assert not (tmp_path / "x.csv").exists()


def test_fe_point_of_the_thesis_wall_with_a_support(capsys):
    code, out, err = run(capsys, "--x", "-10", "--y", "-6", "--modes", "8", "--rpm", "9000:10000:500",
                         "--method", "zoa", "--support-stiffness", "1e4", "--support-damping", "0.3", "--json")
    assert code == 0, err
    payload = json.loads(out)
    assert payload["inputs"]["fe_model"] and payload["inputs"]["point"] == {"x_mm": -10.0, "y_mm": -6.0}
    assert all(r["depth_limit_mm"] > 10 * r["depth_limit_unsupported_mm"] for r in payload["results"])
    # the supported limits exceed the wall height: said, not hidden
    assert any("wall height" in w for w in payload["warnings"])


def test_sle_lobes_on_stable_speeds_and_windows_within_tolerance(capsys):
    from forcecoef.model import Cut
    from forcecoef.scenario import load_scenario
    from sle_models.frequency import frequency
    from sle_models.prediction import SLECase
    from stiffness.frf import ModalFRF

    code, out, err = run(capsys, "--mode", "800,0.02,3000", "--rpm", "5000:20000:500", "--depths", "40",
                         "--sle-depth", "0.8", "--sle-height", "-0.4", "--tolerance-mm", "0.008", "--json")
    assert code == 0, err
    payload = json.loads(out)
    rows = payload["results"]
    sc = load_scenario("scenario_peripheral")
    frf = ModalFRF(natural_frequency_Hz=[800.0], damping_ratio=[0.02], modal_compliance_mm_per_N=[1 / 3000.0])
    unstable = 0
    for r in rows:
        if r["depth_limit_mm"] is not None and r["depth_limit_mm"] <= 0.8:
            assert r["sle_mm"] is None  # the SLE of a chattering cut is not given
            unstable += 1
            continue
        cut = Cut(feed_mm_per_tooth=sc.cut.feed_mm_per_tooth, axial_depth_mm=0.8, radial_depth_mm=2.0,
                  rpm=r["rpm"], milling="down")
        case = SLECase(scenario=dataclasses.replace(sc, cut=cut), x_mm=[-125.0], frf=frf, y_mm=-0.4)
        expected = frequency(case).sle_mm[0]
        assert r["sle_mm"] == pytest.approx(expected, rel=1e-12)
    assert 0 < unstable < len(rows)  # 0.8 mm crosses the lobes here: both kinds of speed are present
    ok = {r["rpm"] for r in rows if r["sle_mm"] is not None and abs(r["sle_mm"]) <= 0.008}
    listed = {r["rpm"] for r in rows if any(w["rpm_start"] <= r["rpm"] <= w["rpm_stop"] for w in payload["windows"])}
    assert ok == listed and ok
