"""Many simulated passes (speeds x depths x positions), serially or on a Dask cluster.

One task is one :func:`simulation.simulate_pass`; it returns the pass's summary (chatter, its
frequency, the largest SLE, the SLE on the probing line, contact loss), not its histories, so what
travels back from a worker is a few hundred bytes. With a ``distributed.Client`` (a local cluster
or a connection, ``thinwall simulate --workers/--scheduler``, the path ``thinwall lobes`` uses) the
tasks run on its workers; without one they run here, one after the other, with the same results.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from thinwall_base.errors import InvalidParameterError

__all__ = ["PassCase", "sweep_cases", "sweep_passes", "pass_summary"]


@dataclass(frozen=True, slots=True)
class PassCase:
    """One pass of a sweep: speed, axial depth and where it runs. [rpm], [mm], [mm], [mm]"""

    rpm: float
    axial_depth_mm: float
    x_start_mm: float
    x_stop_mm: float


def sweep_cases(rpm, depths_mm, x_starts_mm, pass_length_mm: float, *, direction: float = -1.0) -> list[PassCase]:
    """The grid speeds x depths x positions, each pass ``pass_length_mm`` long from its start. [-]"""
    if not (math.isfinite(pass_length_mm) and pass_length_mm > 0):
        raise InvalidParameterError(f"--pass-length must be > 0 mm, got {pass_length_mm!r}")
    rpm, depths, starts = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (rpm, depths_mm, x_starts_mm))
    if np.any(rpm <= 0) or np.any(depths <= 0):
        raise InvalidParameterError("sweep: speeds and depths must be > 0")
    return [PassCase(float(n), float(a), float(x), float(x + direction * pass_length_mm))
            for n, a, x in itertools.product(rpm, depths, starts)]


def pass_summary(result, probe_y_mm: float) -> dict:
    """The small record of one pass: :meth:`PassResult.summary`'s verdicts and the probing line's SLE."""
    s = result.summary()
    _, line = result.sle_along(probe_y_mm)
    finite = line[np.isfinite(line)]
    return {"chatter": s["chatter"], "chatter_frequency_Hz": s["chatter_frequency_Hz"],
            "max_sle_mm": s["max_sle_mm"], "probe_max_sle_mm": float(np.max(np.abs(finite))) if finite.size else None,
            "probe_settled_sle_mm": result.settled_sle(probe_y_mm), "contact_lost_mm": s["contact_lost_mm"],
            "diverged": s["diverged"], "growth_per_tooth": s["growth_per_tooth"],
            "non_synchronous_ratio": s["non_synchronous_ratio"], "max_force_y_N": s["max_force_y_N"],
            "steps_per_tooth": s["steps_per_tooth"], "warnings": list(result.warnings)}


def _one(case: PassCase, *, scenario, wall, probe_y_mm, head, steps_per_tooth, options):
    import dataclasses

    from simulation.machining import minimum_steps_per_tooth, simulate_pass

    cut = dataclasses.replace(scenario.cut, rpm=case.rpm, axial_depth_mm=case.axial_depth_mm)
    sc = dataclasses.replace(scenario, cut=cut)
    y = probe_y_mm if -case.axial_depth_mm <= probe_y_mm <= 0 else -case.axial_depth_mm / 2
    steps = steps_per_tooth
    if steps is None:
        steps = minimum_steps_per_tooth(wall, 60.0 / (sc.tool.flutes * case.rpm), head=head,
                                        x_mm=np.linspace(case.x_start_mm, case.x_stop_mm, 5), y_mm=y,
                                        least=100)
    try:
        result = simulate_pass(sc, wall, x_start_mm=case.x_start_mm, x_stop_mm=case.x_stop_mm, head=head,
                               steps_per_tooth=steps, reference_y_mm=y, **options)
    except InvalidParameterError as exc:   # one refused pass (too long, too coarse) does not stop the sweep
        return {**dataclasses.asdict(case), "probe_y_mm": y, "error": str(exc)}
    return {**dataclasses.asdict(case), "probe_y_mm": y, **pass_summary(result, y)}


def sweep_passes(scenario, wall, cases, *, probe_y_mm: float, head=None, steps_per_tooth: int | None = None,
                 client=None, **options) -> list[dict]:
    """The summary of every pass of ``cases`` (:class:`PassCase`), in their order.

    Parameters
    ----------
    scenario, wall, head
        As :func:`simulation.simulate_pass` (the cut's speed and depth come from each case). [-]
    cases : sequence of PassCase
    probe_y_mm : float
        Probing line (the middle of a shallower cut). [mm]
    steps_per_tooth : int or None
        None: the fewest each pass accepts (at least 100; :func:`simulation.minimum_steps_per_tooth`). [-]
    client : distributed.Client or None
        Run the passes as tasks on its workers (None: here, serially). [-]
    **options
        Further keywords of :func:`simulation.simulate_pass` (disc_height_mm, max_steps, engine, ...).
    """
    cases = list(cases)
    if not cases:
        raise InvalidParameterError("sweep: no passes to simulate")
    kwargs = dict(scenario=scenario, wall=wall, probe_y_mm=float(probe_y_mm), head=head,
                  steps_per_tooth=steps_per_tooth, options=options)
    if client is None:
        return [_one(case, **kwargs) for case in cases]
    futures = client.map(_one, cases, **kwargs, pure=False)
    return client.gather(futures)
