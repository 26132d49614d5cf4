"""``thinwall data list`` / ``thinwall data show`` through ``thinwall.cli.main``."""

from __future__ import annotations

import json

import pandas as pd

import calibration_data as cd
from thinwall.cli import main


def _run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_list_prints_every_table(capsys):
    code, out, err = _run(capsys, "data", "list")
    assert code == 0 and err == ""
    lines = out.splitlines()
    assert lines[0].split() == ["name", "kind", "source"]          # the description on a line of its own
    assert max(len(line) for line in lines) <= 100
    for name in cd.list_tables():
        assert any(line.startswith(name + " ") for line in lines), name
    assert "Table 6.3" in out and "synthetic" in out


def test_list_json_is_a_list_of_metadata_records(capsys):
    code, out, _ = _run(capsys, "data", "list", "--json")
    assert code == 0
    records = json.loads(out)["results"]
    assert [r["name"] for r in records] == cd.list_tables()
    assert records[0] == cd.table_metadata(records[0]["name"])


def test_show_table_prints_units_source_and_all_digits(capsys):
    code, out, err = _run(capsys, "data", "show", "sle_measured")
    assert code == 0 and err == ""
    assert "Table 6.3" in out and "x_mm [mm]" in out and "sle_mm [mm]" in out
    assert "0.1649069" in out and "-0.0005328" in out and "0.023449" in out
    assert "CONTRADICTION" in out


def test_show_parameters_prints_keys_values_units(capsys):
    code, out, _ = _run(capsys, "data", "show", "controller_gains")
    assert code == 0
    line = next(l for l in out.splitlines() if l.startswith("fmm.kp "))
    assert line.split() == ["fmm.kp", "9.86e-05", "mm/N"]
    assert "Eq 4.1" in out and "tcm.ki" in out


def test_show_json_table(capsys):
    code, out, _ = _run(capsys, "data", "show", "coefficients_peripheral", "--json")
    assert code == 0
    payload = json.loads(out)
    assert set(payload) == {"results", "warnings", "inputs", "metadata"}
    assert payload["inputs"]["name"] == "coefficients_peripheral"
    row = payload["results"][0]
    assert row["Ktc_N_per_mm2"] == 1168.0 and row["Kac_N_per_mm2"] is None   # NaN -> null
    assert payload["metadata"]["units"]["rpm"] == "rpm"


def test_show_json_parameters(capsys):
    code, out, _ = _run(capsys, "data", "show", "scenario_face", "--json")
    assert code == 0
    payload = json.loads(out)
    assert set(payload) == {"results", "warnings", "inputs", "metadata", "parameters"}
    assert {"key", "value", "unit"} == set(payload["results"][0])
    assert payload["parameters"] == cd.load_parameters("scenario_face")[0]


def test_unknown_name_is_one_line_exit_2(capsys):
    code, out, err = _run(capsys, "data", "show", "tabel_6_3")
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1
    assert err.startswith("thinwall data: error: unknown calibration table 'tabel_6_3'")
    assert "sle_measured" in err


def test_csv_writes_refuses_to_overwrite_and_force_replaces(capsys, tmp_path):
    target = tmp_path / "sle.csv"
    code, out, _ = _run(capsys, "data", "show", "sle_measured", "--csv", str(target))
    assert code == 0 and f"wrote {target}" in out
    written = pd.read_csv(target)
    pd.testing.assert_frame_equal(written, cd.load_table("sle_measured")[0])

    target.write_text("keep me\n")
    code, out, err = _run(capsys, "data", "show", "sle_measured", "--csv", str(target))
    assert code == 2 and "exists" in err and "--force" in err and out == ""
    assert target.read_text() == "keep me\n"

    code, _, _ = _run(capsys, "data", "show", "sle_measured", "--csv", str(target), "--force")
    assert code == 0 and target.read_text().startswith("x_mm,support_force_N,sle_mm\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sle.csv"]   # no temporary left over


def test_csv_of_a_parameter_set_and_json_stays_clean(capsys, tmp_path):
    target = tmp_path / "gains.csv"
    code, out, _ = _run(capsys, "data", "show", "controller_gains", "--csv", str(target), "--json")
    assert code == 0
    json.loads(out)                                   # stdout holds only the JSON
    table = pd.read_csv(target)
    assert list(table.columns) == ["key", "value", "unit"]
    assert table.set_index("key").loc["tcm.kp", "value"] == "-0.192"


def test_csv_into_missing_folder_writes_nothing(capsys, tmp_path):
    target = tmp_path / "nope" / "x.csv"
    code, _, err = _run(capsys, "data", "show", "sle_measured", "--csv", str(target))
    assert code == 2 and "does not exist" in err
    assert not (tmp_path / "nope").exists()


def test_data_needs_an_action(capsys):
    try:                              # main() returns argparse's exit code (or raises it)
        code = main(["data"])
    except SystemExit as exc:
        code = exc.code
    assert code == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


def test_show_reported_values_one_row_per_entry(capsys, tmp_path):
    target = tmp_path / "reported.csv"
    code, out, _ = _run(capsys, "data", "show", "reported_values", "--csv", str(target))
    assert code == 0
    line = next(l for l in out.splitlines() if l.startswith("peripheral_max_Fy_measured "))
    assert line.split()[1:3] == ["467.0", "N"]
    table = pd.read_csv(target)
    assert list(table.columns) == ["entry", "value", "unit", "source", "note"]
    assert len(table) == len(cd.load_parameters("reported_values")[0])
