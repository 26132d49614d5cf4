"""Floquet maps and lobe envelopes over many speeds, serially or on a Dask cluster.

The speeds are cut into chunks (``speeds_per_chunk``, large enough that a chunk
costs seconds and scheduling little); each chunk is the same computation as in
the serial run, so the results are identical, bit for bit. With a
``distributed.Client`` the chunks run on its workers (a local cluster, or an
existing one the caller connected to); without one they run here, one after
the other. Dask is imported only when a client is given.
"""

from __future__ import annotations

from contextlib import contextmanager

import numpy as np

from stability.sdm import DEFAULT_STEPS, sdm_envelope, spectral_radius
from thinwall_base.errors import InvalidParameterError

__all__ = ["sweep_spectral_radius", "sweep_envelope", "sweep_positions", "local_cluster", "DEFAULT_SPEEDS_PER_CHUNK"]

#: Speeds per task: at 200 depths and 30 steps, about 2-4 s of work for one mode. [-]
DEFAULT_SPEEDS_PER_CHUNK = 25


@contextmanager
def local_cluster(n_workers: int):
    """``with local_cluster(n) as cluster``: a ``distributed.LocalCluster`` of n single-threaded workers.

    One thread per process and single-threaded BLAS (the chunks are numpy; BLAS threads would fight
    over the cores). Two of distributed's defaults are switched off because they made each sdm task
    cost about 1.6-1.8 x its serial time here (benchmarks/stability_dask_sweep.py): the statistical
    profiler (a stack sample every 10 ms), and ``MALLOC_TRIM_THRESHOLD_=65536``, which makes glibc hand
    every freed temporary array back to the kernel, so each numpy temporary is a fresh page-faulted
    mapping. The settings hold for the cluster's whole life, so a worker the nanny restarts gets them
    too; the cluster is closed on leaving the block.
    """
    import logging

    import dask
    from distributed import LocalCluster

    environ = {"OMP_NUM_THREADS": 1, "MKL_NUM_THREADS": 1, "OPENBLAS_NUM_THREADS": 1}  # no MALLOC_TRIM_THRESHOLD_
    with dask.config.set({"distributed.worker.profile.enabled": False,
                          "distributed.nanny.pre-spawn-environ": environ}):
        cluster = LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True, dashboard_address=":0",
                               silence_logs=logging.ERROR)
        try:
            yield cluster
        finally:
            cluster.close()


def _chunks(rpm, speeds_per_chunk):
    if not (isinstance(speeds_per_chunk, (int, np.integer)) and speeds_per_chunk >= 1):
        raise InvalidParameterError(f"speeds_per_chunk must be an integer >= 1, got {speeds_per_chunk!r}")
    rpm = np.atleast_1d(np.asarray(rpm, dtype=float))
    return [rpm[i:i + speeds_per_chunk] for i in range(0, rpm.size, speeds_per_chunk)]


def _run(func, chunks, client, **kwargs):
    if client is None:
        return [func(chunk, **kwargs) for chunk in chunks]
    futures = client.map(func, chunks, **kwargs, pure=False)
    return client.gather(futures)


def _radius_chunk(rpm, *, process, dynamics, depth_mm, steps):
    return spectral_radius(process, dynamics, rpm, depth_mm, steps=steps)


def _envelope_chunk(rpm, *, process, dynamics, depth_max_mm, n_depths, steps, bisections):
    out = sdm_envelope(process, dynamics, rpm, depth_max_mm, n_depths=n_depths, steps=steps, bisections=bisections)
    return out["depth_limit_mm"], out["kind"], out["multiplier"]


def sweep_spectral_radius(process, dynamics, rpm, depth_mm, *, client=None, steps: int = DEFAULT_STEPS,
                          speeds_per_chunk: int = DEFAULT_SPEEDS_PER_CHUNK) -> np.ndarray:
    """max |Floquet multiplier| on rpm x depth_mm, chunked over speeds (``client``: a distributed.Client). [-]"""
    parts = _run(_radius_chunk, _chunks(rpm, speeds_per_chunk), client, process=process, dynamics=dynamics,
                 depth_mm=np.asarray(depth_mm, dtype=float), steps=steps)
    return np.concatenate(parts, axis=0)


def sweep_envelope(process, dynamics, rpm, depth_max_mm: float, *, client=None, n_depths: int = 200,
                   steps: int = DEFAULT_STEPS, bisections: int = 12,
                   speeds_per_chunk: int = DEFAULT_SPEEDS_PER_CHUNK, return_multiplier: bool = False) -> tuple:
    """Limiting depth [mm] and kind at each speed (as :func:`stability.sdm.sdm_envelope`), chunked over speeds.

    ``return_multiplier``: also the critical Floquet multiplier at each limit (complex, nan where none).
    """
    parts = _run(_envelope_chunk, _chunks(rpm, speeds_per_chunk), client, process=process, dynamics=dynamics,
                 depth_max_mm=depth_max_mm, n_depths=n_depths, steps=steps, bisections=bisections)
    out = (np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts]))
    return out + (np.concatenate([p[2] for p in parts]),) if return_multiplier else out


def _positions_chunk(dynamics, *, process, rpm, method, depth_max_mm, n_depths, steps, bisections, axial_discs=None):
    from stability.lobes import stability_lobes

    return [stability_lobes(process, d, rpm, method=method, depth_max_mm=depth_max_mm, n_depths=n_depths,
                            steps=steps, bisections=bisections, axial_discs=axial_discs) for d in dynamics]


def sweep_positions(process, dynamics, rpm, *, client=None, method: str = "sdm", depth_max_mm: float | None = None,
                    n_depths: int = 200, steps: int | None = None, bisections: int = 12,
                    positions_per_chunk: int = 1, axial_discs: int | None = None) -> list:
    """Lobes at many points of the wall (one ``WallDynamics`` each), all speeds of a point in one task.

    A task is :func:`stability.lobes.stability_lobes` over every speed of ``positions_per_chunk``
    positions (vectorised across the speeds), so a task costs seconds for an sdm map of a few
    hundred speeds and the scheduling little; serial and distributed runs give identical results.

    Parameters
    ----------
    process : CuttingProcess
    dynamics : sequence of WallDynamics
        The wall's dynamics at each position (support included). [-]
    rpm : array_like (S,)
        Spindle speeds. [rpm]
    client : distributed.Client or None
        Run the tasks on its workers; None = here, one after the other. [-]
    method, depth_max_mm, n_depths, steps, bisections
        As :func:`stability.lobes.stability_lobes` (``depth_max_mm`` None: per position). [-]
    positions_per_chunk : int
        Positions per task. [-]
    axial_discs : int or None
        Resolve the helix with this many axial discs (``stability.sdm_helix``). [-]

    Returns
    -------
    list of StabilityLobes
        One per position, in order.
    """
    dynamics = list(dynamics)
    if not (isinstance(positions_per_chunk, (int, np.integer)) and positions_per_chunk >= 1):
        raise InvalidParameterError(f"positions_per_chunk must be an integer >= 1, got {positions_per_chunk!r}")
    if not dynamics:
        raise InvalidParameterError("sweep_positions: no positions given")
    chunks = [dynamics[i:i + positions_per_chunk] for i in range(0, len(dynamics), positions_per_chunk)]
    parts = _run(_positions_chunk, chunks, client, process=process, rpm=np.asarray(rpm, dtype=float),
                 method=method, depth_max_mm=depth_max_mm, n_depths=n_depths, steps=steps, bisections=bisections,
                 axial_discs=axial_discs)
    return [lobes for part in parts for lobes in part]
