"""The catalog, the loader and the files agree: every entry loads, no orphan files,
columns and units match the specs, loads are fresh copies, bad names are refused."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import pandas as pd
import pytest

import calibration_data as cd
from calibration_data._catalog import CATALOG, TEXT, BOOL, TableSpec
from calibration_data.load import _check_frame
from thinwall_base.errors import InputFileError, ThinwallError, UnknownModelError

METADATA_KEYS = {"name", "kind", "file", "description", "source", "units", "columns", "notes",
                 "synthetic"}
RECORDINGS = "example_recordings"
#: Column-name suffix -> unit, longest suffixes first.
SUFFIX_UNITS = {"_N_per_mm2": "N/mm^2", "_N_per_mm": "N/mm", "_m_per_min": "m/min",
                "_mm_per_tooth": "mm/tooth", "_mm": "mm", "_N": "N", "_pct": "%",
                "_deg": "deg", "_MPa": "MPa", "_GPa": "GPa", "_s": "s"}


def _recordings_present() -> bool:
    return resources.files("calibration_data").joinpath(CATALOG[RECORDINGS].file).is_file()


def _load(name):
    spec = cd.table_spec(name)
    return cd.load_table(name) if spec.kind == "table" else cd.load_parameters(name)


def _leaves(params: dict, prefix: str = ""):
    for key, value in params.items():
        if isinstance(value, dict):
            yield from _leaves(value, f"{prefix}{key}.")
        else:
            yield f"{prefix}{key}"


@pytest.mark.parametrize("name", cd.list_tables())
def test_every_entry_loads_with_complete_metadata(name):
    if name == RECORDINGS and not _recordings_present():
        pytest.skip("recordings/trials.csv not generated yet (scripts/make_example_recordings.py)")
    data, meta = _load(name)
    assert set(meta) == METADATA_KEYS
    assert meta["name"] == name
    assert meta["kind"] == CATALOG[name].kind
    assert meta["source"].strip() and meta["description"].strip()
    assert meta == cd.table_metadata(name)
    if meta["kind"] == "table":
        assert isinstance(data, pd.DataFrame) and len(data) > 0
    else:
        assert isinstance(data, dict) and data


def test_no_orphan_files_and_no_missing_files():
    """Every file in tables/ has a catalog entry and every catalog file exists."""
    folder = resources.files("calibration_data").joinpath("tables")
    shipped = {f"tables/{entry.name}" for entry in folder.iterdir()
               if entry.name.endswith((".csv", ".toml", ".json"))}
    catalogued = {spec.file for spec in CATALOG.values()}
    assert shipped - catalogued == set(), "files without a catalog entry"
    missing = {f for f in catalogued - shipped if not f.startswith("recordings/")}
    assert missing == set(), "catalog entries without a file"
    assert len(catalogued) == len(CATALOG), "two entries share a file"


@pytest.mark.parametrize("name", cd.list_tables("table"))
def test_table_columns_and_units_match_spec(name):
    if name == RECORDINGS and not _recordings_present():
        pytest.skip("recordings/trials.csv not generated yet")
    frame, meta = cd.load_table(name)
    spec = CATALOG[name]
    assert set(spec.required) <= set(frame.columns) <= set(spec.units)
    assert meta["columns"] == list(spec.required)
    for column in frame.columns:
        unit = meta["units"][column]
        if unit == BOOL:
            assert frame[column].dtype == bool
        elif unit != TEXT:
            assert pd.api.types.is_numeric_dtype(frame[column]), column
            if column not in spec.nullable:
                assert frame[column].notna().all(), column
    # A unit suffix in a column name agrees with the spec's unit (longest suffix wins).
    for column, unit in meta["units"].items():
        suffix = next((s for s in SUFFIX_UNITS if column.endswith(s)), None)
        if suffix is not None:
            assert unit == SUFFIX_UNITS[suffix], column


@pytest.mark.parametrize("name", cd.list_tables("parameters"))
def test_every_parameter_has_a_unit(name):
    params, meta = cd.load_parameters(name)
    units = meta["units"]
    for dotted in _leaves(params):
        pattern = "*." + dotted.split(".", 1)[-1]
        assert dotted in units or pattern in units, f"{name}: no unit for {dotted}"


def test_only_the_example_recordings_are_synthetic():
    assert [n for n in cd.list_tables() if cd.table_metadata(n)["synthetic"]] == [RECORDINGS]
    meta = cd.table_metadata(RECORDINGS)
    assert "make_example_recordings.py" in meta["source"] and "Table 3.3" in meta["source"]
    assert meta["file"] == "recordings/trials.csv"


def test_example_recordings_reference_existing_files():
    if not _recordings_present():
        pytest.skip("recordings/trials.csv not generated yet")
    frame, meta = cd.load_table(RECORDINGS)
    assert meta["synthetic"] is True
    folder = cd.recordings_path()
    for relative in frame["file"]:
        assert (folder / relative).is_file(), relative


def test_recordings_path_is_the_package_folder():
    path = cd.recordings_path()
    assert isinstance(path, Path) and path.name == "recordings"
    assert path.parent == Path(str(resources.files("calibration_data")))


def test_loads_are_fresh_copies():
    frame, meta = cd.load_table("sle_measured")
    frame.loc[0, "sle_mm"] = 99.0
    del frame["x_mm"]
    meta["units"]["sle_mm"] = "furlong"
    again, meta_again = cd.load_table("sle_measured")
    assert again.loc[0, "sle_mm"] == 0.1649069 and "x_mm" in again
    assert meta_again["units"]["sle_mm"] == "mm"
    params, _ = cd.load_parameters("scenario_face")
    params["tool"]["helix_deg"] = 0.0
    params.clear()
    assert cd.load_parameters("scenario_face")[0]["tool"]["helix_deg"] == -35.0


def test_unknown_name_lists_known_names():
    with pytest.raises(UnknownModelError) as info:
        cd.load_table("no_such_table")
    message = str(info.value)
    assert "no_such_table" in message and "sle_measured" in message and "controller_gains" in message
    assert isinstance(info.value, ThinwallError)
    for call in (cd.load_parameters, cd.table_metadata, cd.table_spec):
        with pytest.raises(UnknownModelError):
            call("no_such_table")


def test_kind_mismatch_is_refused():
    with pytest.raises(UnknownModelError, match="load_parameters"):
        cd.load_table("controller_gains")
    with pytest.raises(UnknownModelError, match="load_table"):
        cd.load_parameters("sle_measured")
    with pytest.raises(UnknownModelError):
        cd.list_tables("csv")


def test_list_tables_by_kind_partitions_the_catalog():
    tables, params = cd.list_tables("table"), cd.list_tables("parameters")
    assert sorted(tables + params) == sorted(cd.list_tables()) == sorted(CATALOG)
    assert "scenario_face" in params and "coefficients_face" in tables


@pytest.mark.parametrize("mutate, message", [
    (lambda f: f.drop(columns="sle_mm"), "missing columns"),
    (lambda f: f.assign(extra=1.0), "not in the catalog spec"),
    (lambda f: f.assign(sle_mm="abc"), "must be numeric"),
    (lambda f: f.assign(sle_mm=float("nan")), "is empty at line 2"),
    (lambda f: f.assign(sle_mm=float("inf")), "Inf"),
    (lambda f: f.iloc[0:0], "no rows"),
])
def test_frame_check_names_file_and_column(mutate, message):
    frame, _ = cd.load_table("sle_measured")
    with pytest.raises(InputFileError, match=message) as info:
        _check_frame(mutate(frame), CATALOG["sle_measured"], "calibration_data/tables/x.csv")
    assert "calibration_data/tables/x.csv" in str(info.value)


def test_nullable_columns_accept_empty_cells():
    frame, _ = cd.load_table("coefficients_peripheral")
    assert frame["Kac_N_per_mm2"].isna().all() and frame["Kae_N_per_mm"].isna().all()


def test_table_spec_validates_itself():
    with pytest.raises(ValueError, match="kind"):
        TableSpec(name="x", file="tables/x.csv", kind="sheet", description="d", source="s")
    with pytest.raises(ValueError, match="must end with"):
        TableSpec(name="x", file="tables/x.toml", kind="table", description="d", source="s")
    with pytest.raises(ValueError, match="without a unit"):
        TableSpec(name="x", file="tables/x.csv", kind="table", description="d", source="s",
                  units={"a_mm": "mm"}, required=("a_mm", "b_N"))
    spec = CATALOG["sle_measured"]
    with pytest.raises(AttributeError):
        spec.name = "other"
    with pytest.raises(TypeError):
        spec.units["x_mm"] = "m"


def test_load_columns_equals_load_table_without_pandas():
    """issue 20 §4: the small tables `thinwall control` reads come without pandas, with the same values."""
    import subprocess
    import sys

    import numpy as np

    import calibration_data

    frame, _ = calibration_data.load_table("paths_force_limits")
    columns = calibration_data.load_columns("paths_force_limits", ("path", "position_error_mm"))
    assert columns["path"].tolist() == frame["path"].tolist()
    np.testing.assert_array_equal(columns["position_error_mm"], frame["position_error_mm"].to_numpy(float))
    with pytest.raises(UnknownModelError, match="not numeric or text"):
        calibration_data.load_columns("paths_force_limits", ("no_such_column",))
    code = ("import sys, calibration_data; calibration_data.load_columns('stiffness_measured', ('x_mm',)); "
            "print('pandas' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"
