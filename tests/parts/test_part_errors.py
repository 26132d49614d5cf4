"""Every bad field of a part file is one line naming the file, the dotted key and what is wrong."""

from __future__ import annotations

import json

import pytest

from thinwall.cli import main
from thinwall.parts import load_part
from thinwall_base.errors import InputFileError

BASE = """\
name = "test part"
[wall]
length_mm = 180.0
height_mm = 60.0
thickness_mm = 5.0
clamped = ["bottom", "left"]
pockets = [ { x_mm = [-120.0, -60.0], y_mm = [-45.0, -15.0], floor_mm = 2.0 } ]
[material]
name = "Al 6082-T6"
[measurements]
stiffness = "probe.csv"
sle = "sle.csv"
frf = "taps.csv"
position_error = "case1"
[process]
scenario = "scenario_peripheral"
[support]
paths = ["straight"]
"""

PROBE = "x_mm,y_mm,stiffness_N_per_mm\n-10,-6,1000\n-90,-6,1500\n"
SLE = "x_mm,support_force_N,sle_mm\n-10,0,0.05\n-90,0,0.03\n-10,100,0.02\n"
TAPS = "x_mm,y_mm,file\n-90,-6,tap1.csv\n"
TAP1 = "freq_Hz,re_mm_per_N,im_mm_per_N,coherence\n10,1e-4,-1e-6,0.99\n20,1.1e-4,-2e-6,0.98\n"


def write_part(folder, text=BASE, files=None):
    contents = {"probe.csv": PROBE, "sle.csv": SLE, "taps.csv": TAPS, "tap1.csv": TAP1, **(files or {})}
    for name, body in contents.items():
        if body is not None:
            (folder / name).write_text(body, encoding="utf-8")
    path = folder / "part.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_base_part_is_valid(tmp_path):
    part = load_part(write_part(tmp_path))
    assert part.wall_spec.clamped == ("bottom", "left")
    assert len(part.probe_points()) == 2


# (what to replace, replacement, extra files, expected key, expected text)
CASES = [
    ("length_mm = 180.0", "lenght_mm = 180.0", None, "wall.lenght_mm", "did you mean 'length_mm'"),
    ("length_mm = 180.0", "length_m = 0.18", None, "wall.length_m",
     "wrong unit: use length_mm (0.18 m = 180 mm)"),
    ("length_mm = 180.0", "length = 180.0", None, "wall.length", "give the unit in the key: use length_mm"),
    ("length_mm = 180.0", "length_mm = 0.18", None, "wall.length_mm", "looks like metres"),
    ("thickness_mm = 5.0", "thickness_mm = 0.005", None, "wall.thickness_mm", "looks like metres"),
    ("x_mm = [-120.0, -60.0]", "x_mm = [-200.0, -60.0]", None, "wall.pockets[0].x_mm", "outside the wall"),
    ("x_mm = [-120.0, -60.0]", "x_mm = [60.0, 120.0]", None, "wall.pockets[0].x_mm",
     "did you mean [-120, -60]?"),
    ("x_mm = [-120.0, -60.0]", "x_mm = [-60.0, -120.0]", None, "wall.pockets[0].x_mm", "lo < hi"),
    ("x_mm = [-120.0, -60.0], y_mm = [-45.0, -15.0]", "x_mm = [-0.12, -0.06], y_mm = [-0.045, -0.015]",
     None, "wall.pockets[0]", "look like metres"),
    ("floor_mm = 2.0 } ]", "floor_mm = 2.0 }, { x_mm = [-70.0, -20.0], y_mm = [-30.0, -5.0], "
     "floor_mm = 3.0 } ]", None, "wall.pockets[1]", "overlaps wall.pockets[0]"),
    ("floor_mm = 2.0", "floor_mm = 5.0", None, "wall.pockets[0].floor_mm", "thinner than the wall"),
    ("floor_mm = 2.0", "floor_mm = 2.0, depth_mm = 3.0", None, "wall.pockets[0].depth_mm", "unknown key"),
    ('clamped = ["bottom", "left"]', 'clamped = ["bottom", "lft"]', None, "wall.clamped[1]",
     "no edge 'lft'"),
    ('clamped = ["bottom", "left"]', 'clamped = ["bottom", "top"]', None, "wall.clamped[1]",
     "the top edge (Yw = 0) is the free edge"),
    ('clamped = ["bottom", "left"]', 'clamped = ["left"]', None, "wall.clamped", "bottom edge clamped"),
    ("thickness_mm = 5.0", 'thickness_mm = 5.0\ngeometry = "rib.stl"', None, "wall.geometry", "not both"),
    ("thickness_mm = 5.0", "", None, "wall.thickness_mm", "missing (give thickness_mm or geometry)"),
    ('name = "Al 6082-T6"', 'name = "unobtainium"', None, "material.name", "unknown material"),
    ('name = "Al 6082-T6"', "E_GPa = 70.0", None, "material.E_GPa",
     "wrong unit: use E_MPa (70 GPa = 70000 MPa)"),
    ('name = "Al 6082-T6"', "E_MPa = 70.0\npoisson = 0.33\ndensity_t_per_mm3 = 2.7e-9", None,
     "material.E_MPa", "looks like GPa"),
    ('name = "Al 6082-T6"', "E_MPa = 70000.0\npoisson = 0.33", None, "material.density_t_per_mm3",
     "missing"),
    ('name = "Al 6082-T6"', 'name = "Al 6082-T6"\ndensity_t_per_mm3 = 2700.0', None,
     "material.density_t_per_mm3", "1 g/cm^3 = 1e-9 t/mm^3"),
    ('name = "Al 6082-T6"', 'name = "Al 6082-T6"\ndamping_ratio = 2.0', None, "material.damping_ratio",
     "must lie in (0, 1)"),
    ('stiffness = "probe.csv"', 'stiffness = "nothere.csv"', None, "measurements.stiffness",
     "nothere.csv does not exist"),
    ("[material]", "[materials]", None, "materials", "did you mean 'material'"),
    ('scenario = "scenario_peripheral"', "Ktc = 1168.0", None, "process.Ktc", "use Ktc_N_per_mm2"),
    ('scenario = "scenario_peripheral"', "Ktc_N_per_mm2 = 1168.0", None, "process.Krc_N_per_mm2",
     "missing"),
    ('scenario = "scenario_peripheral"', 'scenario = "scenario_nowhere"', None, "process.scenario",
     "neither a shipped scenario"),
    ('scenario = "scenario_peripheral"', 'group = "6000"', None, "process.group", "only applies"),
    ('position_error = "case1"', 'position_error = "case7"', None, "measurements.position_error[0]",
     "neither a named case"),
    ('paths = ["straight"]', 'paths = ["zigzag"]', None, "support.paths[0]", "neither a named path"),
    ('paths = ["straight"]', "force_limit_kN = 0.35", None, "support.force_limit_kN",
     "wrong unit: use force_limit_N (0.35 kN = 350 N)"),
    ("[measurements]", "[measurements]\nmodes = [ { x_mm = -90.0, y_mm = -6.0, fn_Hz = 900.0, "
     "damping_ratio = 0.02, stiffness_N_per_mm = 2000.0 } ]", None, "measurements.modes", "not both"),
    (None, None, {"probe.csv": "x_mm,y_mm,k_N_per_mm\n-10,-6,1000\n"}, "measurements.stiffness",
     "column 'k_N_per_mm' is not one of"),
    (None, None, {"probe.csv": "x_mm,y_mm,stiffness_N_per_mm\n10,-6,1000\n"}, "measurements.stiffness",
     "workpiece coordinates are <= 0"),
    (None, None, {"probe.csv": "x_mm,y_mm,stiffness_N_per_mm\n-0.01,-0.006,1000\n"},
     "measurements.stiffness", "look like metres"),
    (None, None, {"probe.csv": "x_mm,y_mm,stiffness_N_per_mm\n-10,-6,abc\n"}, "measurements.stiffness",
     "column 'stiffness_N_per_mm', data row 1"),
    (None, None, {"probe.csv": "x_mm,y_mm,force_N\n-10,-6,100\n"}, "measurements.stiffness",
     "missing column displacement_mm"),
    (None, None, {"sle.csv": "x_mm,support_force_N,sle_mm\n-10,-50,0.05\n"}, "measurements.sle",
     "must be >= 0 N"),
    # issue 20 §3: a table in um (190 "mm" on a 5 mm wall) is refused, not only warned about
    (None, None, {"sle.csv": "x_mm,support_force_N,sle_mm\n-10,0,190\n-90,0,30\n"}, "measurements.sle",
     "more than the wall's thickness_mm = 5 mm; are the values in um?"),
    ('scenario = "scenario_peripheral"', 'scenario = "scenario_peripheral"\nprobe_y_mm = 6.0', None,
     "process.probe_y_mm", "6 mm is not on the wall"),
    (None, None, {"sle.csv": "x_mm,force_N,sle_mm\n-10,50,0.05\n"}, "measurements.sle",
     "did you mean 'support_force_N'"),
    (None, None, {"taps.csv": "x_mm,y_mm,file\n-90,-6,missing.csv\n"}, "measurements.frf row 1",
     "missing.csv does not exist"),
    (None, None, {"taps.csv": "x_mm,y_mm,file\n-90,-6,tap1.txt\n", "tap1.txt": "x"}, "measurements.frf row 1",
     "unknown FRF format '.txt'"),
    (None, None, {"taps.csv": "x_mm,y_mm,file\n-90,-6,tap1.uff\n", "tap1.uff": "hello\n"},
     "measurements.frf row 1", "not a UFF file"),
    (None, None, {"taps.csv": "x_mm,y_mm,file\n-90,-6,tap1.unv\n", "tap1.unv": "    -1\n    55\n"},
     "measurements.frf row 1", "UFF dataset '55', expected 58"),
    (None, None, {"tap1.csv": "freq_Hz,re_in_per_N,im_in_per_N\n10,1,1\n20,1,1\n"}, "measurements.frf row 1",
     "unit 'in_per_N' is not one of"),
    (None, None, {"tap1.csv": "freq_Hz,mag_mm_per_N\n10,1\n20,1\n"}, "measurements.frf row 1",
     "needs a phase_deg column"),
    (None, None, {"tap1.csv": "freq_Hz,re_mm_per_N,im_mm_per_N,coherence\n10,1,1,1.5\n20,1,1,1\n"},
     "measurements.frf row 1", "'coherence' must lie in [0, 1]"),
    (None, None, {"tap1.csv": "f_Hz,re_mm_per_N,im_mm_per_N\n10,1,1\n20,1,1\n"}, "measurements.frf row 1",
     "first column must be freq_Hz"),
]


@pytest.mark.parametrize("old, new, files, key, text", CASES, ids=[c[3] + ":" + c[4][:24] for c in CASES])
def test_bad_field_is_one_line_naming_file_and_key(tmp_path, old, new, files, key, text):
    body = BASE if old is None else BASE.replace(old, new, 1)
    assert old is None or body != BASE, f"test case does not apply: {old!r} not in the base part"
    path = write_part(tmp_path, body, files)
    with pytest.raises(InputFileError) as info:
        load_part(path)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(f"{path}: {key}"), message
    assert text in message, message


def test_missing_file_message_gives_resolved_path(tmp_path):
    path = write_part(tmp_path, BASE.replace('"probe.csv"', '"data/probe.csv"'))
    with pytest.raises(InputFileError, match=str(tmp_path.resolve() / "data" / "probe.csv")):
        load_part(path)


def test_coefficients_json_needs_a_group_when_it_holds_several(tmp_path):
    keys = ("Ktc_N_per_mm2", "Krc_N_per_mm2", "Kac_N_per_mm2", "Kte_N_per_mm", "Kre_N_per_mm", "Kae_N_per_mm")
    fit = {"results": [{"group": "6000", **dict(zip(keys, (800.0, 300.0, 0.0, 10.0, 8.0, 0.0)))},
                       {"group": "9000", **dict(zip(keys, (700.0, 250.0, 0.0, 9.0, 7.0, 0.0)))}]}
    (tmp_path / "coefficients.json").write_text(json.dumps(fit))
    body = BASE.replace('scenario = "scenario_peripheral"',
                        'scenario = "scenario_peripheral"\ncoefficients = "coefficients.json"')
    with pytest.raises(InputFileError, match=r"process.group: coefficients.json holds groups 6000, 9000"):
        load_part(write_part(tmp_path, body))
    part = load_part(write_part(tmp_path, body.replace('coefficients = "coefficients.json"',
                                                       'coefficients = "coefficients.json"\ngroup = "9000"')))
    c = part.scenario().coefficients
    assert (c.ktc, c.krc, c.kte, c.kre) == (700.0, 250.0, 9.0, 7.0)
    with pytest.raises(InputFileError, match="no group '7000'"):
        load_part(write_part(tmp_path, body.replace('coefficients = "coefficients.json"',
                                                    'coefficients = "coefficients.json"\ngroup = "7000"')))


def test_cli_check_of_a_bad_part_is_one_line_and_exit_2(tmp_path, capsys):
    path = write_part(tmp_path, BASE.replace("floor_mm = 2.0", "floor_mm = 7.0"))
    assert main(["part", "check", str(path)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and "wall.pockets[0].floor_mm" in lines[0]


def test_not_valid_toml_names_the_file(tmp_path):
    path = write_part(tmp_path, BASE + "\n[wall\n")
    with pytest.raises(InputFileError, match=f"{path}: not valid TOML"):
        load_part(path)


def test_a_material_name_is_a_label_when_its_values_are_given(tmp_path):
    """issue 20 §3: "Al 7075-T6" with E, nu, rho given is not refused for missing from Table 3.1."""
    text = BASE.replace('name = "Al 6082-T6"', 'name = "Al 7075-T6"\nE_MPa = 71700.0\npoisson = 0.33\n'
                                                'density_t_per_mm3 = 2.81e-9')
    part = load_part(write_part(tmp_path, text))
    assert part.material.name == "Al 7075-T6" and part.material.E_MPa == 71700.0
    assert part.material.from_table == ()
    with pytest.raises(InputFileError, match="material.name.*unknown material"):  # name alone still looked up
        load_part(write_part(tmp_path, BASE.replace('name = "Al 6082-T6"', 'name = "Al 7075-T6"')))


SCENARIO_WITHOUT_COEFFICIENTS = """[tool]
flutes = 2
diameter_mm = 20.0
helix_deg = 25.0
[cut]
feed_mm_per_tooth = 0.107
axial_depth_mm = 10.0
radial_depth_mm = 2.0
rpm = 7000.0
milling = "down"
"""


def test_a_user_scenario_takes_the_part_files_coefficients(tmp_path):
    """issue 20 §3: the part's inline coefficients stand in for the scenario's missing [coefficients]."""
    text = BASE.replace('scenario = "scenario_peripheral"', 'scenario = "cut.toml"\nKtc_N_per_mm2 = 900.0\n'
                                                             'Krc_N_per_mm2 = 300.0')
    part = load_part(write_part(tmp_path, text, {"cut.toml": SCENARIO_WITHOUT_COEFFICIENTS}))
    scenario = part.scenario()
    assert scenario.coefficients.ktc == 900.0 and scenario.coefficients.krc == 300.0
    with pytest.raises(InputFileError, match=r"process.scenario.*missing section \[coefficients\]"):
        load_part(write_part(tmp_path, BASE.replace('scenario = "scenario_peripheral"', 'scenario = "cut.toml"'),
                             {"cut.toml": SCENARIO_WITHOUT_COEFFICIENTS}))
