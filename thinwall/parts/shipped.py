"""Shipped parts (``calibration_data/parts/<name>/part.toml``) and ``--part NAME|FILE``."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from thinwall_base.errors import InputFileError, UnknownModelError

__all__ = ["DEFAULT_PART", "shipped_parts", "shipped_part_file", "resolve_part", "add_part_option"]

#: The part every subcommand uses without --part: the thesis's wall and data.
DEFAULT_PART = "thesis"


def _parts_folder() -> Path:
    # a wheel installs package data as plain files, so this is a real folder
    return Path(str(resources.files("calibration_data").joinpath("parts")))


def shipped_parts() -> list[str]:
    """Names of the shipped parts (folders holding a ``part.toml``)."""
    folder = _parts_folder()
    if not folder.is_dir():
        return []
    return sorted(p.name for p in folder.iterdir() if (p / "part.toml").is_file())


def shipped_part_file(name: str) -> Path:
    """The ``part.toml`` of a shipped part; an unknown name lists the shipped ones."""
    path = _parts_folder() / name / "part.toml"
    if name not in shipped_parts():
        raise UnknownModelError(f"unknown part {name!r}: not a file and not a shipped part; shipped "
                                f"parts: {', '.join(shipped_parts())}")
    return path


def resolve_part(name_or_path=None):
    """A :class:`~thinwall.parts.Part` from a shipped name or a TOML file (None: the default).

    A value that names an existing file (or a folder holding ``part.toml``), or
    ends in ``.toml``, is a file; anything else must be a shipped part's name.
    """
    from thinwall.parts.load import load_part

    text = DEFAULT_PART if name_or_path is None else str(name_or_path)
    path = Path(text)
    if path.is_dir() and (path / "part.toml").is_file():
        path = path / "part.toml"
    if path.is_file() or path.suffix.lower() == ".toml" or "/" in text or "\\" in text:
        if not path.is_file():
            raise InputFileError(f"{text}: part file does not exist ({path.resolve()})")
        return load_part(path, label=text)
    file = shipped_part_file(text)
    return load_part(file, label=f"{text} (calibration_data/parts/{text}/part.toml)", shipped=text)


def add_part_option(parser, *, default: str | None = DEFAULT_PART) -> None:
    """Add ``--part NAME|FILE`` (shipped part or part file) to an argparse parser.

    The subcommand calls ``resolve_part(args.part)``; the default is the thesis part.
    """
    parser.add_argument("--part", metavar="NAME|FILE", default=default,
                        help="the workpiece: a shipped part (`thinwall part list`) or a part "
                             f"file (TOML); default {default!r}" if default else
                             "the workpiece: a shipped part (`thinwall part list`) or a part file (TOML)")
