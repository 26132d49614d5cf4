"""Limit the BLAS thread pool around dense kernels (banded Cholesky, blocked substitution).

OpenBLAS's own threads collapse when the machine is oversubscribed: on the
shared 2-core machine with a load of 4, the banded factorization of a
30 000-DOF plate took 9 s with 2 BLAS threads and 0.13 s with one. The
plate and beam solvers therefore run their dense kernels with one BLAS
thread unless told otherwise. The results do not depend on it.

Works through ``openblas_set_num_threads_local`` of every OpenBLAS copy
loaded in the process (numpy and scipy each ship one); where none is found
(another BLAS, another OS) it does nothing.
"""

from __future__ import annotations

import contextlib
import ctypes
import functools

__all__ = ["blas_threads"]


@functools.lru_cache(maxsize=1)
def _setters():
    found = []
    try:
        with open("/proc/self/maps", encoding="utf-8") as maps:
            paths = {line.split()[-1] for line in maps if "openblas" in line.lower() and "/" in line}
    except OSError:
        return ()
    for path in sorted(paths):
        try:
            lib = ctypes.CDLL(path)
            fn = lib.openblas_set_num_threads_local
        except (OSError, AttributeError):
            continue
        fn.argtypes, fn.restype = [ctypes.c_int], ctypes.c_int
        found.append(fn)
    return tuple(found)


@contextlib.contextmanager
def blas_threads(n: int | None = 1):
    """Run the body with at most ``n`` BLAS threads (None = leave the pool alone)."""
    if n is None:
        yield
        return
    import numpy  # noqa: F401  (make sure the libraries are loaded before looking for them)
    import scipy.linalg  # noqa: F401
    previous = [fn(int(n)) for fn in _setters()]
    try:
        yield
    finally:
        for fn, old in zip(_setters(), previous):
            fn(old)
