"""Chunked sweeps give the serial results exactly, here and on a local Dask cluster."""

from __future__ import annotations

import numpy as np
import pytest

from stability import CuttingProcess, WallDynamics
from stability.sdm import sdm_envelope, spectral_radius
from stability.sweep import sweep_envelope, sweep_spectral_radius

P = CuttingProcess(flutes=2, ktc_N_per_mm2=1168, krc_N_per_mm2=632, radial_immersion=0.1)
WALL = WallDynamics.from_modes([800.0, 1150.0], [0.02, 0.03], [3000.0, 4000.0])
RPM = np.linspace(8000, 20000, 13)
DEPTH = np.linspace(0.1, 4.0, 12)


def test_chunked_serial_sweep_is_the_one_shot_computation():
    one = spectral_radius(P, WALL, RPM, DEPTH, steps=12)
    chunked = sweep_spectral_radius(P, WALL, RPM, DEPTH, steps=12, speeds_per_chunk=4)
    assert np.array_equal(one, chunked)


def test_dask_local_cluster_gives_the_serial_results_bit_for_bit():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=":0") as cluster, distributed.Client(cluster) as client:
        radius = sweep_spectral_radius(P, WALL, RPM, DEPTH, steps=12, speeds_per_chunk=4, client=client)
        limit, kind = sweep_envelope(P, WALL, RPM, 5.0, n_depths=20, steps=12, speeds_per_chunk=5, client=client)
    assert np.array_equal(radius, spectral_radius(P, WALL, RPM, DEPTH, steps=12))
    serial = sdm_envelope(P, WALL, RPM, 5.0, n_depths=20, steps=12)
    assert np.array_equal(limit, serial["depth_limit_mm"]) and np.array_equal(kind, serial["kind"])
