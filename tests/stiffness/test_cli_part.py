"""CLI end to end on part files: thinwall stiffness / frf / geometry --part (issue 9).

The example part ``pocketed_rib`` is SYNTHETIC: scripts/make_example_part.py made its
measurements from the plate model with the part's own material (E = 70 GPa, modulus
scale 1, rigid clamps) plus noise (probe points 3 %, FRFs 2 % of the peak), seed 4711.
So the fits must give back what the generator used, within their stated uncertainty.
"""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

from thinwall.cli import main
from thinwall.parts import resolve_part

ROOT = Path(__file__).resolve().parents[2]
RIB = "pocketed_rib"


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def _generator():
    spec = importlib.util.spec_from_file_location("make_example_part", ROOT / "scripts" / "make_example_part.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _bottom_clamped_part(tmp_path):
    """A 200 x 80 x 6 mm wall clamped on its bottom only, probed along Yw = -6 mm."""
    (tmp_path / "probe.csv").write_text("x_mm,y_mm,stiffness_N_per_mm\n-20,-6,900\n-60,-6,1300\n-100,-6,1450\n"
                                        "-140,-6,1300\n-180,-6,900\n")
    path = tmp_path / "part.toml"
    path.write_text('name = "plain"\n[wall]\nlength_mm = 200.0\nheight_mm = 80.0\nthickness_mm = 6.0\n'
                    '[material]\nname = "Al 6082-T6"\n[measurements]\nstiffness = "probe.csv"\n')
    return str(path)


@pytest.mark.parametrize("model", ["plate", "beam", "calibrated", "measured", "separable"])
def test_stiffness_every_model_on_a_part_text_and_json(capsys, tmp_path, model):
    points = "-90,-6;-30,-30"
    part = _bottom_clamped_part(tmp_path)
    code, text, _ = run(capsys, "stiffness", "--part", part, "--model", model, "--points", points)
    assert code == 0 and text.startswith(f"model: {model}  (2 points)")
    code, out, _ = run(capsys, "stiffness", "--part", part, "--model", model, "--points", points, "--json")
    assert code == 0
    data = json.loads(out)
    assert {"results", "warnings", "inputs"} <= set(data) and data["inputs"]["part"] == part
    assert [set(r) for r in data["results"]] == [{"x_mm", "y_mm", "stiffness_N_per_mm"}] * 2
    assert all(r["stiffness_N_per_mm"] > 0 for r in data["results"])
    assert ("calibration" in data) == (model == "calibrated")


@pytest.mark.parametrize("model, message", [
    ("beam", "can only clamp the bottom edge"),
    # the 1-D fit along Xw through points up to 23 000 N/mm next to the left clamp dips below 0
    ("measured", "not positive over the wall length"),
    # the separable map's height ratio comes from the beam, which a side clamp rules out
    ("separable", "can only clamp the bottom edge")])
def test_models_that_cannot_represent_the_rib_refuse_it(capsys, model, message):
    code, out, err = run(capsys, "stiffness", "--part", RIB, "--model", model, "--points=-90,-6")
    assert code == 2 and message in err and out == ""


@pytest.mark.parametrize("model", ["plate", "calibrated"])
def test_stiffness_on_the_pocketed_rib_text_and_json(capsys, model):
    points = "-90,-6;-30,-30"
    code, text, _ = run(capsys, "stiffness", "--part", RIB, "--model", model, "--points", points)
    assert code == 0 and text.startswith(f"model: {model}  (2 points)")
    code, out, _ = run(capsys, "stiffness", "--part", RIB, "--model", model, "--points", points, "--json")
    assert code == 0
    data = json.loads(out)
    assert {"results", "warnings", "inputs"} <= set(data)
    assert data["inputs"]["part"] == RIB and data["inputs"]["part_synthetic"] is True
    assert [set(r) for r in data["results"]] == [{"x_mm", "y_mm", "stiffness_N_per_mm"}] * 2
    k = [r["stiffness_N_per_mm"] for r in data["results"]]
    assert all(np.isfinite(k)) and all(v > 0 for v in k)
    assert ("calibration" in data) == (model == "calibrated")


def test_the_part_map_is_the_part_wall_not_the_thesis(capsys):
    """A point inside the rib but outside the thesis wall's... and vice versa: the extent is the part's."""
    code, _, err = run(capsys, "stiffness", "--part", RIB, "--model", "plate", "--points=-200,-6")
    assert code == 2 and "outside the wall" in err and "-180" in err
    code, out, _ = run(capsys, "stiffness", "--part", RIB, "--model", "plate", "--points=-90,-30", "--json")
    in_pocket = json.loads(out)["results"][0]["stiffness_N_per_mm"]
    code, out, _ = run(capsys, "stiffness", "--part", "thesis", "--model", "plate", "--points=-90,-30", "--json")
    # 9.5 mm thesis wall against the rib's 2 mm pocket floor (the rib's second clamp and smaller
    # height stiffen it; the thesis is still more than twice as stiff there)
    assert json.loads(out)["results"][0]["stiffness_N_per_mm"] > 2 * in_pocket


def test_calibrated_fit_recovers_the_generators_modulus(capsys):
    """The generator used the nominal E (modulus scale 1) and a rigid clamp.

    Tolerance: the fit's own standard deviation (1 sigma; with 3 % noise on 8 points and the
    5 % assumed uncertainty the fit states sigma ~ 1.8 %). Measured: 0.9937 +- 0.0176, the same with
    OPENBLAS_CORETYPE unset, Haswell and Prescott and 1 or 2 threads (issue 20 item 1: the compliance
    is held at its bound by the one-sided gradient, not by where the optimiser's last step fell).
    """
    code, out, _ = run(capsys, "stiffness", "--part", RIB, "--model", "calibrated", "--points=-90,-6", "--json")
    assert code == 0
    data = json.loads(out)
    cal = data["calibration"]
    # S6 (-165, -6) is 15 mm = 3 t from the left clamp: said, since it would bias a real part's fit
    assert any(w.startswith("calibration: probe 1 of 8 point(s)") for w in data["warnings"])
    scale, sigma = cal["parameters"]["modulus_scale"], cal["standard_deviation"]["modulus_scale"]
    assert 0 < sigma < 0.05 and abs(scale - 1.0) < sigma
    # 8 points, 2 free parameters; chi^2 well below dof because the stated 5 % exceeds the 3 % noise
    assert cal["degrees_of_freedom"] == 6 and 0 < cal["chi_square"] < 3 * cal["degrees_of_freedom"]
    assert len(cal["points"]) == 8
    assert max(abs(p["relative_residual"]) for p in cal["points"]) < 3 * 0.03   # 3 sigma of the noise
    # rigid clamp in the generator: the compliance is at its bound 0, with no two-sided sigma and a
    # one-sided 95 % upper limit (linearised: 0.037 H/D)
    assert cal["at_bound"] == ["clamp_compliance"]
    assert cal["parameters"]["clamp_compliance"] == 0.0 and cal["standard_deviation"]["clamp_compliance"] is None
    assert 0 < cal["upper_limit_95"]["clamp_compliance"] < 0.1


def test_calibrated_text_prints_parameters_chi2_and_residuals(capsys):
    code, text, err = run(capsys, "stiffness", "--part", RIB, "--model", "calibrated", "--points=-165,-50")
    assert code == 0
    assert "modulus_scale = " in text and "+- " in text and "chi^2/dof = " in text
    assert "5 % of each measured value" in text
    assert "residual_pct" in text and text.count("-6.000") >= 6    # one row per probe point
    # (-165, -50) is 10 mm from the bottom clamp of a 5 mm wall: inside the near-clamp band
    assert "closer than 5 thicknesses (25 mm)" in err


def test_near_clamp_warning_goes_into_the_json(capsys):
    code, out, err = run(capsys, "stiffness", "--part", RIB, "--model", "plate", "--points=-90,-58", "--json")
    data = json.loads(out)
    assert code == 0 and err == "" and any("clamped edge" in w for w in data["warnings"])


def test_part_png_is_150_dpi_and_written(capsys, tmp_path):
    png = tmp_path / "rib.png"
    code, text, _ = run(capsys, "stiffness", "--part", RIB, "--model", "calibrated", "--grid", "5,3",
                        "--png", str(png))
    assert code == 0 and f"wrote {png}" in text
    from PIL import Image

    with Image.open(png) as image:
        assert image.size[0] == 1050                       # 7 inch at 150 dpi
        assert round(image.info["dpi"][0]) == 150


def test_fe_frf_uses_the_parts_modal_damping(capsys):
    code, out, _ = run(capsys, "frf", "--part", RIB, "--model", "plate", "--point", "-90,-6", "--fmax", "3000",
                       "--n-freq", "11", "--json")
    data = json.loads(out)
    assert code == 0 and data["damping"] == "modal" and len(data["results"]) == 11
    assert {m["damping_ratio"] for m in data["modes"]} == {0.02}
    code, out, _ = run(capsys, "frf", "--model", "plate", "--point", "-125,-6", "--fmax", "3000", "--n-freq", "3",
                       "--json")
    data = json.loads(out)
    assert data["damping"] == "rayleigh" and data["modes"][0]["damping_ratio"] == pytest.approx(0.0502, abs=1e-4)


def test_measured_frf_fit_recovers_the_generators_modes(capsys):
    """Each tap test against the 2-mode model the generator wrote it from.

    Tolerances (issue 9 §4): natural frequency 0.5 %, damping ratio 10 %.
    """
    from stiffness import plate_map

    gen = _generator()
    part = resolve_part(RIB)
    plate = plate_map(part.wall(), thickness=part.thickness_field())
    code, out, _ = run(capsys, "frf", "--part", RIB, "--measured", "--json")
    assert code == 0
    data = json.loads(out)
    assert {"results", "warnings", "inputs"} <= set(data) and len(data["results"]) == 3
    for rec in data["results"]:
        truth = gen.two_mode_model(plate, rec["x_mm"], rec["y_mm"], part.material.damping_ratio)
        modes = [m for m in data["modes"] if (m["x_mm"], m["y_mm"], m["source"]) == (rec["x_mm"], rec["y_mm"],
                                                                                    rec["source"])]
        fn = [m["natural_frequency_Hz"] for m in modes]
        zeta = [m["damping_ratio"] for m in modes]
        assert rec["n_modes"] == 2
        np.testing.assert_allclose(fn, truth.natural_frequency_Hz, rtol=0.005)
        np.testing.assert_allclose(zeta, truth.damping_ratio, rtol=0.10)
        assert 0 < rec["fit_error"] < 0.2
        # the generator's H(0) is the plate's 1/k; the calibrated map is within its few % of the plate
        assert rec["static_ratio"] == pytest.approx(1.0, abs=0.05)
    assert any("coherence" in n for rec in data["results"] for n in rec["notes"])


def test_measured_frf_text_interpolation_and_png(capsys, tmp_path):
    png = tmp_path / "frf.png"
    code, text, _ = run(capsys, "frf", "--part", RIB, "--measured", "--point", "-60,-6", "--png", str(png))
    assert code == 0 and png.stat().st_size > 10_000
    assert text.count("fit error") == 3 and "interpolated at (-60, -6) mm" in text and "H(0)*k" in text
    assert all(len(line) <= 100 for line in text.splitlines())
    code, out, _ = run(capsys, "frf", "--part", RIB, "--measured", "--point", "-60,-6", "--static-from", "map",
                       "--json")
    data = json.loads(out)
    interp = data["interpolated"]
    assert interp["static_compliance_mm_per_N"] == pytest.approx(interp["map_compliance_mm_per_N"], rel=1e-9)
    fn = [m["natural_frequency_Hz"] for m in data["modes"] if m["source"] == "interpolated"]
    assert 1180 < fn[0] < 1195 and 1915 < fn[1] < 1940


def test_inline_single_mode_part(capsys, tmp_path):
    path = tmp_path / "part.toml"
    path.write_text('name = "one mode"\n[wall]\nlength_mm = 200.0\nheight_mm = 80.0\nthickness_mm = 6.0\n'
                    '[material]\nname = "Al 6082-T6"\n[measurements]\n'
                    'modes = [ { x_mm = -150.0, y_mm = -6.0, fn_Hz = 900.0, damping_ratio = 0.03, '
                    'stiffness_N_per_mm = 2000.0 },\n'
                    '          { x_mm = -50.0, y_mm = -6.0, fn_Hz = 1000.0, damping_ratio = 0.02, '
                    'stiffness_N_per_mm = 3000.0 } ]\n')
    code, out, _ = run(capsys, "frf", "--part", str(path), "--measured", "--point", "-100,-6", "--json")
    assert code == 0
    data = json.loads(out)
    assert [r["fit_error"] for r in data["results"]] == [None, None]
    mode = next(m for m in data["modes"] if m["source"] == "interpolated")
    assert mode["natural_frequency_Hz"] == pytest.approx(950.0) and mode["damping_ratio"] == pytest.approx(0.025)


def test_geometry_from_the_part(capsys, tmp_path):
    out_stl = tmp_path / "rib.stl"
    code, out, _ = run(capsys, "geometry", "pocket", "--part", RIB, "--out", str(out_stl), "--json")
    rec = json.loads(out)["results"][0]
    assert code == 0 and rec["watertight"] and rec["bounds_mm"][0][:2] == [-180.0, -60.0]
    # 180 x 60 x 5 mm less the 60 x 30 mm pocket down to a 2 mm floor
    assert rec["volume_mm3"] == pytest.approx(180 * 60 * 5 - 60 * 30 * 3)
    code, out, _ = run(capsys, "geometry", "thickness", str(out_stl), "--part", RIB, "--json")
    field = json.loads(out)["results"][0]
    assert code == 0 and field["thickness_mm_min"] == pytest.approx(2.0) and field["thickness_mm_max"] == pytest.approx(5.0)


def test_ribbed_stl_is_refused_with_the_place(capsys, tmp_path):
    import trimesh

    ribs = [trimesh.creation.box(extents=[180, 60, 2]) for _ in range(2)]
    ribs[0].apply_translation([-90, -30, 1])
    ribs[1].apply_translation([-90, -30, 6])
    trimesh.util.concatenate(ribs).export(tmp_path / "ribs.stl")
    code, _, err = run(capsys, "geometry", "thickness", str(tmp_path / "ribs.stl"), "--part", RIB)
    assert code == 2 and "crosses the part 2 times" in err and "(x=" in err and len(err.splitlines()) == 1


@pytest.mark.parametrize("command", [
    ["stiffness", "--model", "plate", "--points=-10,-6", "--csv", "OUT"],
    ["frf", "--measured", "--png", "OUT"],
    ["geometry", "tprofile", "--out", "OUT"],
])
@pytest.mark.parametrize("part_text, message", [
    (None, "part file does not exist"),
    ('name = "x"\n[wall]\nlength_mm = 100.0\nheight_mm = 50.0\nthickness_mm = 4.0\nlenght_mm = 3.0\n'
     '[material]\nname = "Al 6082-T6"\n', "wall.lenght_mm: unknown key"),
])
def test_bad_part_is_one_line_exit_2_nothing_written(capsys, tmp_path, command, part_text, message):
    part = tmp_path / "part.toml"
    if part_text is not None:
        part.write_text(part_text)
    target = tmp_path / ("out.png" if "--png" in command else "out.stl" if "--out" in command else "out.csv")
    argv = [str(target) if a == "OUT" else a for a in command] + ["--part", str(part)]
    code, out, err = run(capsys, *argv)
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1
    assert not target.exists()


def test_point_models_need_the_parts_probe_points(capsys, tmp_path):
    path = tmp_path / "part.toml"
    path.write_text('name = "bare"\n[wall]\nlength_mm = 100.0\nheight_mm = 50.0\nthickness_mm = 4.0\n'
                    '[material]\nname = "Al 6082-T6"\n')
    code, _, err = run(capsys, "stiffness", "--part", str(path), "--model", "calibrated", "--points=-50,-6")
    assert code == 2 and "measurements.stiffness: not given" in err
