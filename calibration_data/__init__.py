"""Every number from the thesis that thinwall uses, as checked tables.

CSV tables load as pandas DataFrames, TOML parameter sets as dicts; each comes
with a metadata record (source table/figure/equation, units, notes, whether it
is synthetic). Files are read with :mod:`importlib.resources`, so the data
work from an installed wheel.

>>> from calibration_data import load_table
>>> frame, meta = load_table("coefficients_face")
>>> meta["units"]["Ktc_N_per_mm2"]
'N/mm^2'
"""

from calibration_data._catalog import CATALOG, TableSpec
from calibration_data.load import (list_tables, load_parameters, load_table, recordings_path,
                                   table_metadata, table_spec)

__all__ = ["list_tables", "load_table", "load_parameters", "table_metadata", "recordings_path",
           "table_spec", "TableSpec", "CATALOG"]
