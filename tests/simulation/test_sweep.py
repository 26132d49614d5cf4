"""Sweeps of passes (simulation.sweep, ``thinwall simulate --sweep-*``): the same passes as one by one."""

from __future__ import annotations

import json

import numpy as np
import pytest

from simulation import ModalWall, simulate_pass
from simulation.sweep import PassCase, pass_summary, sweep_cases, sweep_passes
from thinwall.cli import main
from thinwall_base.errors import InvalidParameterError

from .conftest import with_cut

WALL = ModalWall.from_modes([800.0], [0.03], [2500.0])


def test_the_grid_is_speeds_x_depths_x_starts():
    cases = sweep_cases([6000, 7000], [1.0, 2.0, 3.0], [0.0, -50.0], 10.0)
    assert len(cases) == 12
    assert cases[0] == PassCase(6000.0, 1.0, 0.0, -10.0) and cases[-1] == PassCase(7000.0, 3.0, -50.0, -60.0)
    with pytest.raises(InvalidParameterError, match="--pass-length must be > 0"):
        sweep_cases([7000], [1.0], [0.0], 0.0)


def test_a_serial_sweep_gives_each_pass_s_own_summary(thesis_scenario):
    cases = [PassCase(7000.0, 1.0, 0.0, -3.0), PassCase(6000.0, 1.0, -10.0, -13.0)]
    records = sweep_passes(thesis_scenario, WALL, cases, probe_y_mm=-0.5, steps_per_tooth=100)
    for case, rec in zip(cases, records):
        sc = with_cut(thesis_scenario, rpm=case.rpm, axial_depth_mm=case.axial_depth_mm)
        alone = simulate_pass(sc, WALL, x_start_mm=case.x_start_mm, x_stop_mm=case.x_stop_mm, steps_per_tooth=100,
                              reference_y_mm=-0.5)
        expected = pass_summary(alone, -0.5)
        assert rec["rpm"] == case.rpm and rec["x_start_mm"] == case.x_start_mm
        assert rec["probe_max_sle_mm"] == expected["probe_max_sle_mm"] and rec["chatter"] == expected["chatter"]
    assert records[0]["probe_max_sle_mm"] != records[1]["probe_max_sle_mm"]    # the speed matters


def test_a_refused_pass_is_reported_and_the_sweep_goes_on(thesis_scenario):
    cases = [PassCase(7000.0, 1.0, 0.0, -3.0), PassCase(7000.0, 1.0, 0.0, -0.01)]   # the second: < 4 teeth
    records = sweep_passes(thesis_scenario, WALL, cases, probe_y_mm=-0.5, steps_per_tooth=100)
    assert "error" not in records[0] and "shorter than four tooth periods" in records[1]["error"]


def test_cli_sweep_json_has_one_record_per_pass(capsys):
    code = main(["simulate", "--mode", "800,0.03,2500", "--depth", "1", "--x", "0:-5", "--sweep-rpm", "6000:7000:1000",
                 "--pass-length", "3", "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    doc = json.loads(out)
    assert [r["kind"] for r in doc["results"]] == ["pass", "pass"]
    assert [r["rpm"] for r in doc["results"]] == [6000.0, 7000.0]
    assert doc["inputs"]["sweep"]["pass_length_mm"] == 3.0
    assert np.isfinite(doc["results"][0]["probe_max_sle_mm"])


def test_cli_workers_without_a_sweep_is_refused(capsys):
    assert main(["simulate", "--mode", "800,0.03,2500", "--depth", "1", "--x", "0:-5", "--workers", "2"]) != 0
    assert "--workers/--scheduler run the passes of a sweep" in capsys.readouterr().err


@pytest.mark.slow
def test_a_dask_sweep_equals_the_serial_one(thesis_scenario):
    pytest.importorskip("distributed")
    from distributed import Client

    from stability.sweep import local_cluster

    cases = [PassCase(7000.0, 1.0, 0.0, -3.0), PassCase(7000.0, 3.0, 0.0, -3.0)]
    serial = sweep_passes(thesis_scenario, WALL, cases, probe_y_mm=-0.5, steps_per_tooth=100)
    with local_cluster(1) as cluster, Client(cluster) as client:
        distributed = sweep_passes(thesis_scenario, WALL, cases, probe_y_mm=-0.5, steps_per_tooth=100, client=client)
    assert [r["probe_max_sle_mm"] for r in distributed] == [r["probe_max_sle_mm"] for r in serial]
    assert [r["chatter"] for r in distributed] == [r["chatter"] for r in serial]
