"""The ``thinwall`` console command.

Every module in this package that defines ``register(subparsers)`` adds one
subcommand; ``main`` discovers them, so a new subcommand is one new module.
Errors that are the user's (:class:`thinwall_base.errors.ThinwallError`) become a
one-line message on stderr and exit status 2; nothing is written. With ``--json``
the error is also printed on stdout as ``{"error": "..."}``.

Start-up stays cheap: the subcommand modules import only argparse and the
ground package at module level; each imports its numerical packages inside
its handler, so ``thinwall --help`` never loads numpy, scipy or
python-control (``benchmarks/cli_startup.py``).
"""

from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import re
import sys

from thinwall import __version__
from thinwall.cli._common import emit_error
from thinwall_base.errors import ThinwallError

__all__ = ["main", "build_parser"]


class _DefaultsHelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """Show a default only where there is one and the help does not already say it."""

    def _get_help_string(self, action):
        text = action.help or ""
        if action.default in (None, False, argparse.SUPPRESS) or "default" in text:
            return text
        return super()._get_help_string(action)


class _OneLineParser(argparse.ArgumentParser):
    """argparse, but a usage error is one line (the usage is in --help), and a value
    that starts with a minus and a digit is a value: workpiece coordinates are
    negative (``--points -10,-6;-125,-6``, ``--x -10,-125``), and so is a signed axis
    list (``--dyno-axes -x,-y,-z``)."""

    def __init__(self, *args, **kwargs):
        if kwargs.get("formatter_class") is argparse.ArgumentDefaultsHelpFormatter:
            kwargs["formatter_class"] = _DefaultsHelpFormatter
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(r"^-(\.?\d|[xyzXYZ],)")  # also -x,-y,-z (--dyno-axes)

    def error(self, message):  # noqa: D401 - argparse API
        line = f"{self.prog}: error: {' '.join(message.split())}"
        if _JSON_REQUESTED[0]:
            emit_error(line)
        self.exit(2, line + "\n")


#: Whether the command line being parsed asks for --json (a usage error is then JSON too).
_JSON_REQUESTED = [False]


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The ``thinwall`` parser; with ``command`` (a subcommand's name) only that subcommand is registered.

    Registering all thirteen subcommands costs more than some whole commands (issue 20 §4,
    ``thinwall control --case 2``); a name that is not a subcommand registers them all, so that
    the usage error lists the choices.
    """
    parser = _OneLineParser(
        prog="thinwall",
        description="Milling thin walls with a support robot: cutting-force coefficients, "
        "stiffness maps, form-error (SLE) models and support-robot controllers.",
    )
    parser.add_argument("--version", action="version", version=f"thinwall {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    subparsers.required = True
    names = sorted(info.name for info in pkgutil.iter_modules(__path__) if not info.name.startswith("_"))
    if command in names and hasattr(importlib.import_module(f"{__name__}.{command}"), "register"):
        names = [command]
    for name in names:
        module = importlib.import_module(f"{__name__}.{name}")
        if hasattr(module, "register"):
            module.register(subparsers)
    return parser


def _fail(line: str, json_requested: bool) -> int:
    """One line on stderr (and ``{"error": line}`` on stdout with --json); exit status 2."""
    if json_requested:
        emit_error(line)
    print(line, file=sys.stderr)
    return 2


def main(argv=None) -> int:
    """Run the ``thinwall`` command with ``argv`` (default ``sys.argv[1:]``); return the exit status."""
    from thinwall._installation import InstallationError, check_installation

    argv = list(sys.argv[1:] if argv is None else argv)
    json_requested = "--json" in argv
    try:
        check_installation()
    except InstallationError as exc:
        return _fail(f"thinwall: error: {exc}", json_requested)
    # the subcommand is the first word (``thinwall`` has no option taking a value)
    parser = build_parser(next((a for a in argv if not a.startswith("-")), None))
    _JSON_REQUESTED[0] = json_requested
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version or a usage error already printed
        return int(exc.code or 0)
    finally:
        _JSON_REQUESTED[0] = False
    try:
        return int(args.func(args) or 0)
    except ThinwallError as exc:
        message = " ".join(str(exc).split())  # one line, whatever the message held
        return _fail(f"thinwall {args.command}: error: {message}", json_requested and getattr(args, "json", False))
    except KeyboardInterrupt:
        print("thinwall: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # e.g. `thinwall ... --json | head`: stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
