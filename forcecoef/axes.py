"""Mapping from dynamometer channels to the force on the tool in the tool frame.

A table dynamometer measures the force on the **workpiece** along its own
axes, which need not coincide with the tool frame (X feed, Y normal to the
machined wall, Z tool axis; DESIGN.md). A mapping names, for the tool-frame
X, Y and Z of the force **on the tool**, the signed dynamometer channel that
measures it::

    "-x,-y,-z"   dynamometer axes coincide with the tool frame; it measures
                 the force on the workpiece, the negative of the force on the
                 tool (the default)
    "+y,+x,-z"   dynamometer X measures the normal (tool Y) force and Y the
                 feed (tool X) force, e.g. the real DynoWare exports in
                 ``shared/data/dynoware-slot-6000rpm``

Each entry is an optional sign (``+`` when omitted) and one of ``x``, ``y``,
``z`` (case-insensitive); the three letters must be a permutation of x, y, z.
Entries may be separated by commas, semicolons or spaces, or not at all
(``+y+x-z``), which keeps a ``dyno_axes`` cell of a CSV table unquoted.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from thinwall_base.errors import InvalidParameterError

__all__ = ["DynoAxes", "DEFAULT_DYNO_AXES", "parse_dyno_axes"]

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
    """Parse ``"+y,+x,-z"`` into :class:`DynoAxes`; errors name ``option``.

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
