"""Cuts already made (stability.cuts, [measurements] cuts): read, and refused with the file and column named."""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from stability.cuts import read_cuts
from thinwall.parts import resolve_part, shipped_part_file
from thinwall_base.errors import InputFileError

GOOD = "rpm,axial_depth_mm,radial_depth_mm,result,chatter_frequency_Hz\n7000,10,2,stable,\n9000,4,2,chatter,812.5\n"


def test_a_good_file_is_read(tmp_path):
    path = tmp_path / "cuts.csv"
    path.write_text("# a comment\n" + GOOD)
    cuts = read_cuts(path)
    np.testing.assert_array_equal(cuts.stable, [True, False])
    assert np.isnan(cuts.chatter_frequency_Hz[0]) and cuts.chatter_frequency_Hz[1] == 812.5
    assert cuts.records()[1]["result"] == "chatter"


@pytest.mark.parametrize("text, message", [
    ("rpm,axial_depth_mm,result\n7000,10,stable\n", "missing column.*radial_depth_mm"),
    ("rpm,axial_depth_mm,radial_depth_mm,result,depth_um\n7000,10,2,stable,3\n", "unknown column.*depth_um"),
    ("rpm,axial_depth_mm,radial_depth_mm,result\n7000,ten,2,stable\n", "column axial_depth_mm, row 2.*not a number"),
    ("rpm,axial_depth_mm,radial_depth_mm,result\n7000,-1,2,stable\n", "column axial_depth_mm, row 2.*> 0"),
    ("rpm,axial_depth_mm,radial_depth_mm,result\n7000,10,2,ok\n", "column result, row 2.*stable or chatter"),
    ("rpm,axial_depth_mm,radial_depth_mm,result,chatter_frequency_Hz\n7000,10,2,stable,800\n",
     "column chatter_frequency_Hz, row 2: a stable cut"),
    ("rpm,axial_depth_mm,radial_depth_mm,result\n", "no cuts"),
    ("", "empty"),
])
def test_bad_files_are_refused_naming_file_and_column(tmp_path, text, message):
    path = tmp_path / "cuts.csv"
    path.write_text(text)
    with pytest.raises(InputFileError, match=message) as err:
        read_cuts(path)
    assert "cuts.csv" in str(err.value)


def test_a_part_file_names_the_key_of_a_bad_cuts_file(tmp_path):
    shutil.copytree(shipped_part_file("thesis").parent, tmp_path / "t")
    (tmp_path / "t" / "cuts.csv").write_text("rpm,axial_depth_mm,radial_depth_mm,result\n7000,10,2,maybe\n")
    with pytest.raises(InputFileError, match="measurements.cuts: .*cuts.csv: column result, row 2"):
        resolve_part(tmp_path / "t" / "part.toml")


def test_the_thesis_part_carries_its_stable_cut():
    cuts = read_cuts(resolve_part("thesis").measurements.cuts)
    assert (cuts.rpm[0], cuts.axial_depth_mm[0], cuts.radial_depth_mm[0], bool(cuts.stable[0])) == (7000, 10, 2, True)


@pytest.mark.parametrize("section, line, message", [
    ("process", "spindle_power_kW = -3.0", "process.spindle_power_kW: must be > 0"),
    ("process", 'spindle_torque_Nm = "a lot"', "process.spindle_torque_Nm"),
    ("measurements", 'tool_frf = "no_such_tool.uff"', "measurements.tool_frf: .*no_such_tool.uff: no such file"),
])
def test_spindle_and_tool_keys_are_checked(tmp_path, section, line, message):
    shutil.copytree(shipped_part_file("thesis").parent, tmp_path / "t")
    toml = tmp_path / "t" / "part.toml"
    toml.write_text(toml.read_text().replace(f"[{section}]\n", f"[{section}]\n{line}\n"))
    with pytest.raises(InputFileError, match=message):
        resolve_part(toml)


def test_spindle_keys_reach_the_part(tmp_path):
    shutil.copytree(shipped_part_file("thesis").parent, tmp_path / "t")
    toml = tmp_path / "t" / "part.toml"
    toml.write_text(toml.read_text().replace("[process]\n", "[process]\nspindle_power_kW = 15.0\n"
                                                            "spindle_torque_Nm = 30.0\n"))
    part = resolve_part(toml)
    assert (part.process.spindle_power_kW, part.process.spindle_torque_Nm) == (15.0, 30.0)
