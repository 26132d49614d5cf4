"""One gmsh session at a time: initialise once per process, a fresh model per use, quiet terminal."""

from __future__ import annotations

import contextlib
import threading

__all__ = ["gmsh_session"]

_LOCK = threading.Lock()


@contextlib.contextmanager
def gmsh_session(threads: int = 1):
    """Context with an empty gmsh model (gmsh is one global state: a lock serialises users)."""
    import gmsh

    with _LOCK:
        if not gmsh.isInitialized():
            # interruptible=False: gmsh must not install its own SIGINT handler in a library
            gmsh.initialize(readConfigFiles=False, interruptible=False)
        # options and the size callback outlive gmsh.clear(): start every use from gmsh's defaults
        gmsh.option.restoreDefaults()
        gmsh.model.mesh.removeSizeCallback()
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.option.setNumber("General.Verbosity", 2)
        gmsh.option.setNumber("General.NumThreads", threads)
        gmsh.option.setNumber("Mesh.MaxNumThreads3D", 1)   # one thread: the same mesh on every run (a cache key)
        gmsh.option.setNumber("Mesh.MaxNumThreads2D", 1)
        gmsh.clear()
        try:
            yield gmsh
        finally:
            gmsh.clear()
