"""Shared, cached inputs of the report sections.

Several sections use the same expensive objects (the stiffness maps, the SLE
benchmark, the peripheral support sweep). :class:`ReportContext` builds each
once per report and hands the same object to every section that asks; a
section built alone (in a test) gets a fresh context and builds only what it
needs. The context holds no results of its own: it only memoises calls into
the other packages' public APIs.
"""

from __future__ import annotations

from typing import Callable

__all__ = ["ReportContext"]


class ReportContext:
    """Memo of shared inputs, keyed by name.

    An entry may also be *deferred*: a :class:`concurrent.futures.Future`
    computing it in a worker process (see :func:`reports.build.build_report`).
    Asking for it waits for the worker; if the worker process broke (not an
    error of the computation itself, which is re-raised), the entry is
    computed here instead.
    """

    def __init__(self):
        self._memo: dict = {}
        self._deferred: dict = {}

    def has(self, key: str) -> bool:
        """Whether ``key`` is computed or being computed."""
        return key in self._memo or key in self._deferred

    def defer(self, key: str, future) -> None:
        """Let ``future`` provide ``key`` (unless it is already known)."""
        if not self.has(key):
            self._deferred[key] = future

    def memo(self, key: str, factory: Callable[[], object]):
        """``factory()`` the first time ``key`` is asked for, the same object after."""
        if key not in self._memo:
            future = self._deferred.pop(key, None)
            if future is not None:
                from concurrent.futures.process import BrokenProcessPool

                try:
                    self._memo[key] = future.result()
                    return self._memo[key]
                except BrokenProcessPool:
                    pass  # the worker died (out of memory, killed): compute it here
            self._memo[key] = factory()
        return self._memo[key]

    def scenario(self, name: str):
        """A shipped scenario (``forcecoef.scenario.load_scenario``)."""
        from forcecoef.scenario import load_scenario

        return self.memo(f"scenario:{name}", lambda: load_scenario(name))

    def stiffness_map(self, name: str):
        """A stiffness map by model name (``stiffness.build_map``), default options."""
        from stiffness import build_map

        return self.memo(f"stiffness:{name}", lambda: build_map(name))
