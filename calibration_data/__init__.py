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

from calibration_data.geometry import PROBING_LINE_Y_MM
from thinwall_base.lazy import lazy_exports

#: public name -> submodule; imported on first use (PEP 562), so that the constants
#: (e.g. ``PROBING_LINE_Y_MM`` for the CLI's option defaults) do not import pandas.
_EXPORTS = {
    "calibration_data._catalog": ("CATALOG", "TableSpec"),
    "calibration_data.load": ("list_tables", "load_columns", "load_parameters", "load_table", "recordings_path",
                              "table_metadata", "table_spec"),
}
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)


__all__ = ["list_tables", "load_table", "load_columns", "load_parameters", "table_metadata", "recordings_path",
           "table_spec", "TableSpec", "CATALOG", "PROBING_LINE_Y_MM"]
