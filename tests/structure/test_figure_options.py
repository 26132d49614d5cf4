"""`thinwall stiffness --png/--glb/--ply`: wrong suffixes and existing files are refused before any solve."""

import pytest

from thinwall.cli import main


@pytest.mark.parametrize("option, name", [("--glb", "map.ply"), ("--ply", "map.glb"), ("--png", "map.jpg")])
def test_a_wrong_suffix_is_refused(option, name, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["stiffness", "--model", "solid", "--grid", "3,3", option, name]) != 0
    err = capsys.readouterr().err
    assert option in err and name in err and "must end in" in err
    assert not (tmp_path / name).exists()


def test_an_existing_figure_is_not_overwritten_without_force(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "map.glb").write_bytes(b"old")
    assert main(["stiffness", "--model", "solid", "--grid", "3,3", "--glb", "map.glb"]) != 0
    assert "--force" in capsys.readouterr().err
    assert (tmp_path / "map.glb").read_bytes() == b"old"


def test_two_outputs_may_not_name_one_file(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["stiffness", "--model", "plate", "--grid", "3,3", "--glb", "m.glb", "--mesh-out", "m.glb"]) != 0
    assert "different files" in capsys.readouterr().err
