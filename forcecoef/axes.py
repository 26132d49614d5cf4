"""Mapping from dynamometer channels to the force on the tool in the tool frame.

A table dynamometer measures the force on the **workpiece** along its own
axes, which need not coincide with the tool frame (X feed, Y normal to the
machined wall, Z tool axis; DESIGN.md). A mapping names, for the tool-frame
X, Y and Z of the force **on the tool**, the signed dynamometer channel that
measures it::

    "-x,-y,-z"   dynamometer axes coincide with the tool frame; it measures
                 the force on the workpiece, the negative of the force on the
                 tool (the default)
    "+y,+x,+z"   dynamometer X measures the normal (tool Y) force and Y the
                 feed (tool X) force, e.g. the real DynoWare exports in
                 ``shared/data/dynoware-slot-6000rpm``

Handedness: the dynamometer frame and the tool frame are both right-handed,
and the force on the tool is minus the force on the workpiece, so a mapping
of a real set-up is minus a proper rotation: its signed permutation matrix
has determinant -1 (``-x,-y,-z``, ``+y,+x,+z``, ``-y,-x,+z``, ``+y,-x,-z``,
...). A mapping with determinant +1 (``+y,+x,-z``, ``x,y,z``) is a
reflection that no right-handed dynamometer produces: one axis sign is
probably wrong, and a wrong Z sign flips Kac and Kae.
:func:`handedness_warning` says so; the fit reports it unless the channels
were inverted on purpose (``allow_reflected_axes``).

Each entry is an optional sign (``+`` when omitted) and one of ``x``, ``y``,
``z`` (case-insensitive); the three letters must be a permutation of x, y, z.
Entries may be separated by commas, semicolons or spaces, or not at all
(``+y+x+z``), which keeps a ``dyno_axes`` cell of a CSV table unquoted.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from thinwall_base.errors import InvalidParameterError

__all__ = ["DynoAxes", "DEFAULT_DYNO_AXES", "parse_dyno_axes", "handedness_warning"]

_LETTERS = ("x", "y", "z")


@dataclass(frozen=True, slots=True, kw_only=True)
class DynoAxes:
    """Signed dynamometer channel behind each tool-frame axis.

    Parameters
    ----------
    channel : tuple of int
        For tool-frame X, Y, Z: the index (0, 1, 2 = dynamometer X, Y, Z) of
        the channel that measures it. A permutation of (0, 1, 2). [-]
    sign : tuple of float
        For tool-frame X, Y, Z: +1 or -1, so that
        ``F_tool[i] = sign[i] * F_dyno[channel[i]]``. [-]
    """

    channel: tuple[int, int, int]
    sign: tuple[float, float, float]

    def __post_init__(self):
        channel = tuple(int(c) for c in self.channel)
        sign = tuple(float(s) for s in self.sign)
        if sorted(channel) != [0, 1, 2]:
            raise InvalidParameterError(
                f"DynoAxes.channel must be a permutation of (0, 1, 2), got {self.channel!r}")
        if len(sign) != 3 or any(s not in (-1.0, 1.0) for s in sign):
            raise InvalidParameterError(f"DynoAxes.sign must be three of +1/-1, got {self.sign!r}")
        object.__setattr__(self, "channel", channel)
        object.__setattr__(self, "sign", sign)

    @property
    def matrix(self) -> np.ndarray:
        """3x3 signed permutation M with ``F_tool = M @ F_dyno``. [-]"""
        matrix = np.zeros((3, 3))
        matrix[np.arange(3), list(self.channel)] = self.sign
        return matrix

    @property
    def determinant(self) -> float:
        """Determinant of :attr:`matrix`: -1 for a real (right-handed) set-up, +1 for a reflection. [-]"""
        return float(round(np.linalg.det(self.matrix)))

    @property
    def is_reflection(self) -> bool:
        """True when no right-handed dynamometer gives this mapping (determinant +1)."""
        return self.determinant > 0

    def to_tool(self, forces_N) -> np.ndarray:
        """Force on the tool in the tool frame from dynamometer channels.

        Parameters
        ----------
        forces_N : array_like, shape (..., 3)
            Dynamometer channels X, Y, Z as recorded. [N]

        Returns
        -------
        ndarray, shape (..., 3)
            Fx, Fy, Fz on the tool, tool frame. [N]
        """
        forces = np.asarray(forces_N, dtype=float)
        return forces[..., list(self.channel)] * np.asarray(self.sign)

    def to_dyno(self, tool_forces_N) -> np.ndarray:
        """Inverse of :meth:`to_tool`: dynamometer channels from the force on the tool. [N]"""
        tool = np.asarray(tool_forces_N, dtype=float)
        out = np.empty_like(tool)
        out[..., list(self.channel)] = tool * np.asarray(self.sign)
        return out

    def __str__(self) -> str:
        return ",".join(f"{'+' if s > 0 else '-'}{_LETTERS[c]}" for c, s in zip(self.channel, self.sign))


def parse_dyno_axes(text: str, *, option: str = "--dyno-axes") -> DynoAxes:
    """Parse ``"+y,+x,+z"`` into :class:`DynoAxes`; errors name ``option``.

    A reflection (determinant +1) is parsed (a dynamometer's channels may be
    inverted on purpose); :func:`handedness_warning` names it.

    Parameters
    ----------
    text : str
        Three comma-separated entries for tool-frame X, Y, Z, each an
        optional sign and a dynamometer axis letter.
    option : str
        Name used in error messages (option or table column).
    """
    if not isinstance(text, str):
        raise InvalidParameterError(f"{option}: expected text like '-x,-y,-z', got {text!r}")
    compact = re.sub(r"[\s,;]+", " ", text.strip().lower()).strip()
    parts = re.findall(r"[+-]?\s*[a-z]+", compact)
    if len(parts) != 3 or re.sub(r"[+-]?\s*[a-z]+", "", compact).strip() != "":
        raise InvalidParameterError(
            f"{option}: expected three signed axes for tool X, Y, Z like '-x,-y,-z', got {text!r}")
    channel, sign = [], []
    for part in parts:
        part = part.replace(" ", "")
        value = -1.0 if part[0] == "-" else 1.0
        part = part.lstrip("+-")
        if part not in _LETTERS:
            raise InvalidParameterError(
                f"{option}: each entry must be x, y or z with an optional sign, got {text!r}")
        channel.append(_LETTERS.index(part))
        sign.append(value)
    if sorted(channel) != [0, 1, 2]:
        raise InvalidParameterError(
            f"{option}: each of x, y, z must appear exactly once, got {text!r}")
    return DynoAxes(channel=tuple(channel), sign=tuple(sign))


#: Dynamometer aligned with the tool frame, measuring the force on the workpiece.
DEFAULT_DYNO_AXES = parse_dyno_axes("-x,-y,-z")


def handedness_warning(axes: DynoAxes) -> str | None:
    """The warning for a reflected mapping (module docstring), or None for a valid one."""
    if not axes.is_reflection:
        return None
    return (f"dyno_axes {axes}: a reflection (determinant +1), which no right-handed dynamometer "
            f"gives: one axis sign is probably wrong; it flips Kac and Kae (a valid mapping has "
            f"determinant -1, e.g. -x,-y,-z or +y,+x,+z); pass --allow-reflected-axes if the "
            f"channels were inverted on purpose")
