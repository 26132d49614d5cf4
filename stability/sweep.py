"""Floquet maps and lobe envelopes over many speeds, serially or on a Dask cluster.

The speeds are cut into chunks (``speeds_per_chunk``, large enough that a chunk
costs seconds and scheduling little); each chunk is the same computation as in
the serial run, so the results are identical, bit for bit. With a
``distributed.Client`` the chunks run on its workers (a local cluster, or an
existing one the caller connected to); without one they run here, one after
the other. Dask is imported only when a client is given.
"""

from __future__ import annotations

import numpy as np

from stability.sdm import DEFAULT_STEPS, sdm_envelope, spectral_radius
from thinwall_base.errors import InvalidParameterError

__all__ = ["sweep_spectral_radius", "sweep_envelope", "DEFAULT_SPEEDS_PER_CHUNK"]

#: Speeds per task: at 200 depths and 30 steps, about 2-4 s of work for one mode. [-]
DEFAULT_SPEEDS_PER_CHUNK = 25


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
    return out["depth_limit_mm"], out["kind"]


def sweep_spectral_radius(process, dynamics, rpm, depth_mm, *, client=None, steps: int = DEFAULT_STEPS,
                          speeds_per_chunk: int = DEFAULT_SPEEDS_PER_CHUNK) -> np.ndarray:
    """max |Floquet multiplier| on rpm x depth_mm, chunked over speeds (``client``: a distributed.Client). [-]"""
    parts = _run(_radius_chunk, _chunks(rpm, speeds_per_chunk), client, process=process, dynamics=dynamics,
                 depth_mm=np.asarray(depth_mm, dtype=float), steps=steps)
    return np.concatenate(parts, axis=0)


def sweep_envelope(process, dynamics, rpm, depth_max_mm: float, *, client=None, n_depths: int = 200,
                   steps: int = DEFAULT_STEPS, bisections: int = 12,
                   speeds_per_chunk: int = DEFAULT_SPEEDS_PER_CHUNK) -> tuple[np.ndarray, np.ndarray]:
    """Limiting depth [mm] and kind at each speed (as :func:`stability.sdm.sdm_envelope`), chunked over speeds."""
    parts = _run(_envelope_chunk, _chunks(rpm, speeds_per_chunk), client, process=process, dynamics=dynamics,
                 depth_max_mm=depth_max_mm, n_depths=n_depths, steps=steps, bisections=bisections)
    return np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts])
