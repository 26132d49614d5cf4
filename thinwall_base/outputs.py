"""Atomic, non-clobbering output files and folders.

Every writer in thinwall goes through :func:`atomic_write_text`,
:func:`atomic_write_bytes` or :func:`new_output_dir`: the content lands in a
temporary file next to the target and is renamed into place, so a crash never
leaves half a file, and an existing target is never replaced unless ``force``.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

from thinwall_base.errors import OutputExistsError

__all__ = ["check_writable", "atomic_write_text", "atomic_write_bytes", "new_output_dir",
           "atomic_savefig"]


def check_writable(path, *, force: bool = False) -> Path:
    """Raise before any work is written if ``path`` exists and ``force`` is False."""
    path = Path(path)
    if path.is_dir():  # --force replaces files, never a folder (os.replace would fail after the work)
        raise OutputExistsError(f"{path}: is a folder, not a file name")
    if path.exists() and not force:
        raise OutputExistsError(f"{path}: exists; pass --force to overwrite it")
    if not path.parent.exists():
        raise OutputExistsError(f"{path}: folder {path.parent} does not exist")
    return path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write_bytes(path, data: bytes, *, force: bool = False) -> Path:
    """Write ``data`` to ``path`` through a temporary file and a rename."""
    path = check_writable(path, force=force)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the usual permissions
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def atomic_write_text(path, text: str, *, force: bool = False) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    return atomic_write_bytes(path, text.encode("utf-8"), force=force)


def atomic_savefig(fig, path, *, force: bool = False, **savefig_kwargs) -> Path:
    """Save a matplotlib figure atomically (format from the suffix)."""
    import io

    path = check_writable(path, force=force)
    buffer = io.BytesIO()
    fmt = path.suffix.lstrip(".") or "png"
    fig.savefig(buffer, format=fmt, **savefig_kwargs)
    return atomic_write_bytes(path, buffer.getvalue(), force=force)


def new_output_dir(path, *, force: bool = False):
    """Return a temporary sibling folder to fill, and a function that publishes it.

    The folder only appears under its final name when ``publish()`` is called;
    with ``force`` an existing folder is replaced at that moment.
    """
    path = Path(path)
    if path.exists() and not force:
        raise OutputExistsError(f"{path}: exists; pass --force to replace it")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.exists():
        raise OutputExistsError(f"{path}: folder {parent} does not exist")
    tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.", dir=parent))
    os.chmod(tmp, 0o777 & ~_umask())  # mkdtemp makes 0700

    def publish() -> Path:
        if path.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{path.name}.old.", dir=parent))
            os.replace(path, old / path.name)
            os.replace(tmp, path)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(tmp, path)
        return path

    def discard() -> None:
        shutil.rmtree(tmp, ignore_errors=True)

    return tmp, publish, discard
