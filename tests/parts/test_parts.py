"""Shipped parts, the template, the CLI, describe() and the adapters."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import calibration_data
from stiffness import ModalFRF, Wall
from thinwall.cli import main
from thinwall.parts import TEMPLATE, load_part, resolve_part, shipped_parts
from thinwall.parts.adapters import build_frfs
from thinwall_base.errors import InputFileError, OutputExistsError, UnknownModelError

ROOT = Path(__file__).resolve().parents[2]


def test_shipped_parts_include_thesis_and_an_example():
    assert {"thesis", "pocketed_rib"} <= set(shipped_parts())


def test_thesis_part_is_todays_wall_and_data():
    part = resolve_part("thesis")
    assert part.wall() == Wall()          # the thesis wall every model uses today
    assert part.wall_spec.clamped == ("bottom",)
    assert not part.synthetic
    probe, _ = calibration_data.load_table("stiffness_measured")
    pd.testing.assert_frame_equal(part.probe_points(), probe.astype({"x_mm": float, "y_mm": float,
                                                                      "stiffness_N_per_mm": float}))
    sle, _ = calibration_data.load_table("sle_measured")
    got = part.measured_sle()
    assert (got["y_mm"] == -6.0).all()
    pd.testing.assert_frame_equal(got.drop(columns="y_mm"), sle.astype(float))
    assert part.measurements.position_error == ("case0", "case1", "case2")
    assert part.support.paths == ("straight", "rectangle", "circle")
    scenario = part.scenario()
    assert scenario.coefficients.ktc == 1168.0 and scenario.cut.rpm == 7000.0
    assert part.thickness_field().is_uniform() and part.thickness_field().min_mm == 9.5


def test_default_part_is_thesis():
    assert resolve_part(None).shipped == "thesis"


def test_example_part_is_labelled_synthetic_and_its_csvs_too():
    part = resolve_part("pocketed_rib")
    assert part.synthetic and "SYNTHETIC" in part.note
    folder = part.file.parent
    for csv in folder.glob("*.csv"):
        assert csv.read_text().startswith("# SYNTHETIC"), csv
    assert part.wall_spec.clamped == ("bottom", "left") and len(part.wall_spec.pockets) == 1


def test_part_walls_carry_clamps_material_and_fe_damping():
    rib = resolve_part("pocketed_rib").wall()
    assert rib.clamped == ("bottom", "left") and rib.fe_damping == "modal" and rib.damping_ratio == 0.02
    assert (rib.length_mm, rib.height_mm, rib.thickness_mm) == (180.0, 60.0, 5.0)
    # the thesis part is today's default wall, Rayleigh FE damping included (outputs unchanged)
    assert resolve_part("thesis").wall() == Wall()


def test_unknown_part_name_lists_the_shipped_ones():
    with pytest.raises(UnknownModelError, match="shipped parts: .*thesis"):
        resolve_part("thesys")
    with pytest.raises(InputFileError, match="part file does not exist"):
        resolve_part("nowhere/part.toml")


def test_template_passes_check(tmp_path, capsys):
    path = tmp_path / "new.toml"
    assert main(["part", "new", str(path)]) == 0
    assert path.read_text() == TEMPLATE
    assert main(["part", "check", str(path)]) == 0
    out = capsys.readouterr().out
    assert "OK" in out and "wall.length_mm" in out


def test_part_new_does_not_overwrite_without_force(tmp_path, capsys):
    path = tmp_path / "new.toml"
    path.write_text("keep")
    assert main(["part", "new", str(path)]) == 2
    assert path.read_text() == "keep"
    assert main(["part", "new", str(path), "--force"]) == 0
    assert path.read_text() == TEMPLATE
    with pytest.raises(OutputExistsError):
        from thinwall_base.outputs import atomic_write_text
        atomic_write_text(path, "x")


def test_check_json_follows_the_convention(capsys):
    assert main(["part", "check", "thesis", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert set(doc) >= {"results", "warnings", "inputs"}
    assert doc["inputs"]["part"] == "thesis"
    keys = {r["key"]: r for r in doc["results"]}
    assert keys["wall.length_mm"] == {"key": "wall.length_mm", "value": 250.0, "unit": "mm",
                                      "source": "file", "used_by": "stiffness, frf, geometry", "note": ""}
    assert all(r["source"] in ("file", "default") for r in doc["results"])
    assert "control" in keys["support.force_limit_N"]["used_by"]


def test_defaults_are_marked(tmp_path):
    path = tmp_path / "p.toml"
    path.write_text('name = "n"\n[wall]\nlength_mm = 100.0\nheight_mm = 50.0\nthickness_mm = 4.0\n'
                    '[material]\nname = "Ti 6Al-4V"\n')
    part = load_part(path)
    records = {r["key"]: r for r in part.describe()["records"]}
    assert records["material.damping_ratio"]["source"] == "default"
    assert records["material.damping_ratio"]["value"] == 0.02
    assert records["wall.clamped"]["source"] == "default"
    assert records["support.force_limit_N"]["source"] == "default"
    assert records["wall.length_mm"]["source"] == "file"
    assert records["material.E_MPa"]["value"] == pytest.approx(113_800.0)
    assert "Table 3.1" in records["material.E_MPa"]["note"]


@pytest.mark.parametrize("name, full", [("Al 6082-T6", "Aluminium 6082-T6"),
                                        ("aluminum 6082-t6", "Aluminium 6082-T6"),
                                        ("6082-T6", "Aluminium 6082-T6"),
                                        ("Ti 6Al-4V", "Titanium Ti 6Al-4V"),
                                        ("Stainless steel 304", "Stainless steel 304"),
                                        ("AISI 304", "Stainless steel 304")])
def test_material_names_map_to_the_table(tmp_path, name, full):
    table, _ = calibration_data.load_table("material_properties")
    row = table.set_index("material").loc[full]
    path = tmp_path / "p.toml"
    path.write_text(f'name = "n"\n[wall]\nlength_mm = 100.0\nheight_mm = 50.0\nthickness_mm = 4.0\n'
                    f'[material]\nname = "{name}"\nposson = 0.3\n'.replace("posson = 0.3\n", ""))
    m = load_part(path).material
    assert m.name == full
    assert m.E_MPa == pytest.approx(row.youngs_modulus_GPa * 1000)
    assert m.density_t_per_mm3 == pytest.approx(row.density_g_per_cm3 * 1e-9)


def test_explicit_values_override_the_material_table(tmp_path):
    path = tmp_path / "p.toml"
    path.write_text('name = "n"\n[wall]\nlength_mm = 100.0\nheight_mm = 50.0\nthickness_mm = 4.0\n'
                    '[material]\nname = "Al 6082-T6"\nE_MPa = 69000.0\n')
    part = load_part(path)
    records = {r["key"]: r for r in part.describe()["records"]}
    assert part.material.E_MPa == 69000.0 and records["material.E_MPa"]["note"] == ""
    assert "Table 3.1" in records["material.poisson"]["note"]


def test_force_and_displacement_give_the_slope_through_the_origin(tmp_path):
    # loads 25..200 N on two points; k = sum(F d)/sum(d^2), computed here independently
    F = np.array([25.0, 50.0, 100.0, 200.0])
    d1 = F / 2000.0 + np.array([1e-4, -1e-4, 2e-4, 0.0])
    d2 = F / 3000.0
    rows = [(-10, -6, f, d) for f, d in zip(F, d1)] + [(-90, -6, f, d) for f, d in zip(F, d2)]
    (tmp_path / "probe.csv").write_text("x_mm,y_mm,force_N,displacement_mm\n"
                                        + "".join(f"{x},{y},{float(f)!r},{float(d)!r}\n" for x, y, f, d in rows))
    path = tmp_path / "p.toml"
    path.write_text('name = "n"\n[wall]\nlength_mm = 100.0\nheight_mm = 50.0\nthickness_mm = 4.0\n'
                    '[material]\nname = "Al 6082-T6"\n[measurements]\nstiffness = "probe.csv"\n')
    points = load_part(path).probe_points()
    assert list(points["point"]) == ["P1", "P2"]
    assert points["stiffness_N_per_mm"].iloc[0] == pytest.approx(np.sum(F * d1) / np.sum(d1 ** 2), rel=1e-12)
    assert points["stiffness_N_per_mm"].iloc[1] == pytest.approx(3000.0, rel=1e-12)


def test_inline_modes_become_single_mode_frfs(tmp_path):
    path = tmp_path / "p.toml"
    path.write_text('name = "n"\n[wall]\nlength_mm = 100.0\nheight_mm = 50.0\nthickness_mm = 4.0\n'
                    '[material]\nname = "Al 6082-T6"\n[measurements]\n'
                    'modes = [ { x_mm = -50.0, y_mm = -6.0, fn_Hz = 900.0, damping_ratio = 0.03, '
                    'stiffness_N_per_mm = 2000.0 } ]\n')
    (frf,) = build_frfs(load_part(path))
    assert isinstance(frf.frf, ModalFRF)
    assert frf.frf.static_compliance_mm_per_N == pytest.approx(1 / 2000.0)
    # at resonance a single mode's receptance is -i/(2 zeta k)
    assert frf.frf.receptance_mm_per_N(900.0) == pytest.approx(-1j / (2 * 0.03 * 2000.0))


def test_inline_coefficients_replace_the_scenarios(tmp_path):
    path = tmp_path / "p.toml"
    path.write_text('name = "n"\n[wall]\nlength_mm = 100.0\nheight_mm = 50.0\nthickness_mm = 4.0\n'
                    '[material]\nname = "Al 6082-T6"\n[process]\nscenario = "scenario_face"\n'
                    'Ktc_N_per_mm2 = 900.0\nKrc_N_per_mm2 = 400.0\nKte_N_per_mm = 12.0\n')
    c = load_part(path).scenario().coefficients
    assert (c.ktc, c.krc, c.kac, c.kte, c.kre, c.kae) == (900.0, 400.0, 0.0, 12.0, 0.0, 0.0)


def test_show_and_list(capsys):
    assert main(["part", "show", "thesis"]) == 0
    out = capsys.readouterr().out
    assert "[wall]" in out and "length_mm = 250.0" in out
    assert main(["part", "list", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    names = {r["name"]: r for r in doc["results"]}
    assert names["pocketed_rib"]["synthetic"] and not names["thesis"]["synthetic"]


def test_sle_in_micrometres_gets_a_warning(tmp_path):
    """Above 1 mm but within the wall's thickness: a warning (above the thickness it is refused,
    tests/parts/test_part_errors.py)."""
    (tmp_path / "sle.csv").write_text("x_mm,support_force_N,sle_mm\n-10,0,3\n-50,0,2\n")
    path = tmp_path / "p.toml"
    path.write_text('name = "n"\n[wall]\nlength_mm = 100.0\nheight_mm = 50.0\nthickness_mm = 4.0\n'
                    '[material]\nname = "Al 6082-T6"\n[measurements]\nsle = "sle.csv"\n')
    warnings = load_part(path).warnings
    assert any("are they in um" in w for w in warnings)
    assert any("leave-one-force-out" in w for w in warnings)


def _script():
    spec = importlib.util.spec_from_file_location("make_example_part", ROOT / "scripts" / "make_example_part.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("column", ["re_mm_per_N", "re_m_per_N", "mag_m_per_s2_per_N"])
def test_script_frf_csv_round_trips_to_receptance(tmp_path, column):
    """The example script's FRF CSV passes the part check and converts back to the receptance."""
    from thinwall.parts._keys import Problem
    from thinwall.parts._tables import check_frf_csv

    model = ModalFRF(natural_frequency_Hz=[800.0, 2100.0], damping_ratio=[0.02, 0.03],
                     modal_compliance_mm_per_N=[4e-4, 1e-4])
    freq = np.linspace(10.0, 3000.0, 300)
    h = model.receptance_mm_per_N(freq)
    path = tmp_path / "tap.csv"
    path.write_text(_script().frf_csv(freq, h, np.ones(freq.size), column))
    check_frf_csv(path, "measurements.frf row 1", Problem("p.toml"))
    frame = pd.read_csv(path)
    omega = 2 * np.pi * frame["freq_Hz"].to_numpy()
    if column.startswith("re_"):
        scale = 1e-3 if column == "re_m_per_N" else 1.0
        back = (frame.iloc[:, 1] + 1j * frame.iloc[:, 2]).to_numpy() / scale
    else:
        accel = frame["mag_m_per_s2_per_N"].to_numpy() * np.exp(1j * np.radians(frame["phase_deg"].to_numpy()))
        back = -accel / omega ** 2 * 1e3
    # 6 significant digits in the file
    np.testing.assert_allclose(back, h, rtol=2e-5, atol=2e-5 * np.abs(h).max())


def test_add_part_option_defaults_to_thesis():
    import argparse

    from thinwall.parts import add_part_option

    parser = argparse.ArgumentParser()
    add_part_option(parser)
    assert parser.parse_args([]).part == "thesis"
    assert resolve_part(parser.parse_args(["--part", "pocketed_rib"]).part).shipped == "pocketed_rib"
