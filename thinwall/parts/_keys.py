"""Checks on the keys and values of a part file: one line per problem, naming file and key.

Every check raises :class:`thinwall_base.errors.InputFileError` with the text
``"<file>: <dotted.key>: <what is wrong>"``. Unknown keys get the closest
known key (:mod:`difflib`), or, where only the unit differs
(``length_m``), the key with the unit thinwall takes and the converted value.
"""

from __future__ import annotations

import difflib
import math

from thinwall_base.errors import InputFileError
from thinwall_base.units import MM_PER_M

__all__ = ["Problem", "check_keys", "number", "positive", "string", "string_list", "pair",
           "table", "table_list"]

#: Unit tokens a key name may end with; a key made of a known base and these is a unit mix-up.
_UNIT_TOKENS = {"m", "cm", "mm", "um", "in", "inch", "inches", "ft", "pa", "kpa", "mpa", "gpa",
                "psi", "kg", "g", "t", "per", "m3", "cm3", "mm3", "n", "kn", "lbf", "hz", "khz",
                "rad", "s", "pct", "percent", "m2", "mm2", "n_per_m", "deg"}

#: Factors that turn a value in the unit of a wrong key into the unit thinwall takes.
_FACTORS = {("m", "mm"): 1000.0, ("cm", "mm"): 10.0, ("in", "mm"): 25.4, ("inch", "mm"): 25.4,
            ("um", "mm"): 1e-3, ("GPa", "MPa"): 1000.0, ("Pa", "MPa"): 1e-6, ("kPa", "MPa"): 1e-3,
            ("kg_per_m3", "t_per_mm3"): 1e-12, ("g_per_cm3", "t_per_mm3"): 1e-9,
            ("kHz", "Hz"): 1000.0, ("kN", "N"): 1000.0, ("N_per_m", "N_per_mm"): 1e-3,
            ("kN_per_mm", "N_per_mm"): 1000.0}


class Problem:
    """Builds the one-line errors for one part file."""

    def __init__(self, label: str):
        self.label = label

    def __call__(self, key: str, what: str) -> InputFileError:
        return InputFileError(f"{self.label}: {key}: {what}")


def _split_unit(key: str, known: dict[str, str]) -> tuple[str, str] | None:
    """(base, unit) of ``key`` if it is a known base followed by unit-like tokens."""
    for base in sorted({_base(k) for k in known}, key=len, reverse=True):
        if key == base:
            return base, ""
        if key.startswith(base + "_"):
            unit = key[len(base) + 1:]
            if all(tok.lower() in _UNIT_TOKENS for tok in unit.split("_")):
                return base, unit
    return None


def _base(key: str) -> str:
    """The name of a known key without its unit (``length_mm`` -> ``length``)."""
    for suffix in ("_N_per_mm2", "_N_per_mm", "_t_per_mm3", "_mm", "_MPa", "_Hz", "_N"):
        if key.endswith(suffix):
            return key[: -len(suffix)]
    return key


def check_keys(section: dict, known: dict[str, str], where: str, problem: Problem) -> None:
    """Refuse keys of ``section`` that are not in ``known`` ({key: unit or ""}).

    ``where`` is the dotted prefix (``"wall"``, ``"wall.pockets[0]"``, ``""`` at top level).
    """
    for key, value in section.items():
        if key in known:
            continue
        dotted = f"{where}.{key}" if where else key
        split = _split_unit(key, known)
        if split is not None:
            base, unit = split
            target = next(k for k in known if _base(k) == base)
            if target != key and target != base:
                target_unit = target[len(base) + 1:]
                factor = _FACTORS.get((unit, target_unit))
                hint = ""
                if factor is not None and isinstance(value, (int, float)) and not isinstance(value, bool):
                    hint = f" ({value:g} {unit} = {value * factor:g} {target_unit})"
                if unit:
                    raise problem(dotted, f"wrong unit: use {target}{hint}")
                raise problem(dotted, f"give the unit in the key: use {target}")
        close = difflib.get_close_matches(key, list(known), n=1, cutoff=0.5)
        hint = f"; did you mean {close[0]!r}?" if close else f"; known keys: {', '.join(known)}"
        raise problem(dotted, f"unknown key{hint}")


def number(value, key: str, problem: Problem, unit: str = "") -> float:
    """A finite real number (TOML int or float, not a bool or string)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        unit_text = f" [{unit}]" if unit else ""
        raise problem(key, f"must be a finite number{unit_text}, got {value!r}")
    return float(value)


def positive(value, key: str, problem: Problem, unit: str = "", *, metres_below: float | None = None) -> float:
    """A number > 0; below ``metres_below`` a length in mm is refused as probably metres."""
    x = number(value, key, problem, unit)
    if x <= 0:
        raise problem(key, f"must be > 0 {unit}, got {value!r}")
    if metres_below is not None and x < metres_below:
        raise problem(key, f"{x:g} mm looks like metres; the part file takes mm "
                           f"({x:g} m = {x * MM_PER_M:g} mm)")
    return x


def string(value, key: str, problem: Problem) -> str:
    if not isinstance(value, str) or not value.strip():
        raise problem(key, f"must be a non-empty string, got {value!r}")
    return value


def string_list(value, key: str, problem: Problem) -> tuple[str, ...]:
    """A string or a list of strings."""
    items = [value] if isinstance(value, str) else value
    if not isinstance(items, list) or not items:
        raise problem(key, f"must be a string or a non-empty list of strings, got {value!r}")
    return tuple(string(item, f"{key}[{i}]", problem) for i, item in enumerate(items))


def pair(value, key: str, problem: Problem, unit: str) -> tuple[float, float]:
    """A [lo, hi] pair of numbers with lo < hi."""
    if not isinstance(value, list) or len(value) != 2:
        raise problem(key, f"must be [lo, hi] in {unit}, got {value!r}")
    lo, hi = (number(v, key, problem, unit) for v in value)
    if not lo < hi:
        raise problem(key, f"must be [lo, hi] with lo < hi, got {value!r}")
    return lo, hi


def table(value, key: str, problem: Problem) -> dict:
    if not isinstance(value, dict):
        raise problem(key, f"must be a table ([{key}] or {{...}}), got {value!r}")
    return value


def table_list(value, key: str, problem: Problem) -> list[dict]:
    if not isinstance(value, list):
        raise problem(key, f"must be a list of tables [{{...}}, ...], got {value!r}")
    return [table(v, f"{key}[{i}]", problem) for i, v in enumerate(value)]

