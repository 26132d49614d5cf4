"""Part files: one workpiece and the measurements made on it, as a TOML file.

>>> from thinwall.parts import resolve_part
>>> part = resolve_part("thesis")
>>> part.wall_spec.length_mm, part.material.name
(250.0, 'Aluminium 6082-T6')

:func:`resolve_part` takes a shipped part's name (``thinwall part list``) or a
file; :func:`load_part` a file. The :class:`Part`'s adapter methods build the
model objects (``wall()``, ``thickness_field()``, ``probe_points()``,
``frf_measurements()``, ``measured_sle()``, ``scenario()``).
:func:`add_part_option` gives a subcommand its ``--part NAME|FILE`` option.
"""

from thinwall.parts.adapters import FRFMeasurement
from thinwall.parts.load import load_part, material_table
from thinwall.parts.part import Part
from thinwall.parts.shipped import (DEFAULT_PART, add_part_option, resolve_part, shipped_part_file,
                                    shipped_parts)
from thinwall.parts.template import TEMPLATE

__all__ = ["Part", "load_part", "resolve_part", "shipped_parts", "shipped_part_file", "DEFAULT_PART",
           "add_part_option", "TEMPLATE", "FRFMeasurement", "material_table"]
