"""Exception classes shared by every thinwall package.

Each subclasses a built-in exception (so ``except ValueError`` still works)
and :class:`ThinwallError`, which the command line turns into a one-line
message and a non-zero exit instead of a traceback.
"""

__all__ = [
    "ThinwallError",
    "InvalidParameterError",
    "InputFileError",
    "UnknownModelError",
    "OutOfDomainError",
    "FitError",
    "OutputExistsError",
]


class ThinwallError(Exception):
    """Base of every error that is the user's input, not a bug."""


class InvalidParameterError(ThinwallError, ValueError):
    """A parameter is out of its physical range (message names it, its unit and value)."""


class InputFileError(ThinwallError, ValueError):
    """A file cannot be used; the message names the file and, where it applies, row/column."""


class UnknownModelError(ThinwallError, ValueError):
    """A model, table, controller or path name is unknown; the message lists the known ones."""


class OutOfDomainError(ThinwallError, ValueError):
    """A query point lies outside the domain of a model (e.g. outside the wall)."""


class FitError(ThinwallError, RuntimeError):
    """A fit could not be carried out (too few distinct feeds, singular system, ...)."""


class OutputExistsError(ThinwallError, FileExistsError):
    """An output file or folder exists and ``force`` was not given."""
