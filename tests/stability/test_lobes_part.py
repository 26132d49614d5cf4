"""`thinwall lobes --part` and `thinwall lobes map` end to end, checked against the library."""

from __future__ import annotations

import json
import shutil
import sys

import numpy as np
import pytest

from stability import WallDynamics, process_from_scenario
from stability.lobes import stability_lobes
from thinwall.cli import main
from thinwall.parts import resolve_part, shipped_part_file

RPM = "6000:12000:1500"
SMALL = ("--depths", "20", "--steps", "8")


def run(capsys, *argv):
    code = main(["lobes", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def limits(records, key="depth_limit_mm"):
    """JSON limits as floats (null: stable up to the grid top) -> inf, as the library writes them. [mm]"""
    return np.array([np.inf if r[key] is None else r[key] for r in records], dtype=float)


def lobes_json(capsys, *argv):
    code, out, err = run(capsys, *argv, "--json")
    assert code == 0, err + out
    return json.loads(out)


def test_measured_frf_at_a_tapped_point_is_that_points_fit(capsys):
    """At a tapped point the interpolation returns the point's own fit: the lobes are those of its modes."""
    from stiffness import fit_modal

    payload = lobes_json(capsys, "--part", "pocketed_rib", "--x", "-90", "--y", "-6", "--rpm", RPM, *SMALL)
    assert payload["inputs"]["frf"] == "measured" and payload["inputs"]["part"] == "pocketed_rib"
    part = resolve_part("pocketed_rib")
    measured = part.frf_measurements()
    fits = [fit_modal(m.frf) for m in measured]
    n = min(f.n_modes for f in fits)
    tap = next(m for m in measured if m.x_mm == -90)
    dyn, _ = WallDynamics.from_modal_frf(fit_modal(tap.frf, n_modes=n).modes)
    process = process_from_scenario(part.scenario())
    expected = stability_lobes(process, dyn, np.arange(6000, 12001, 1500.0), n_depths=20, steps=8)
    np.testing.assert_array_equal(limits(payload["results"]), expected.depth_limit_mm)
    assert any("SYNTHETIC" in w for w in payload["warnings"])


def test_part_support_section_gives_the_contact_stiffness(capsys, tmp_path):
    """[support] contact_stiffness_N_per_mm acts like --support-stiffness, and the support raises the limits."""
    src = shipped_part_file("pocketed_rib").parent
    shutil.copytree(src, tmp_path / "rib")
    toml = tmp_path / "rib" / "part.toml"
    toml.write_text(toml.read_text().replace("[support]\n", "[support]\ncontact_stiffness_N_per_mm = 10000.0\n"))
    common = ("--x", "-90", "--y", "-6", "--rpm", RPM, *SMALL, "--frf", "fe")
    from_part = lobes_json(capsys, "--part", str(toml), *common)
    from_option = lobes_json(capsys, "--part", "pocketed_rib", "--support-stiffness", "1e4", *common)
    assert from_part["inputs"]["support"]["stiffness_from"].endswith("support.contact_stiffness_N_per_mm")
    assert [r["depth_limit_mm"] for r in from_part["results"]] == [r["depth_limit_mm"]
                                                                   for r in from_option["results"]]
    sup, bare = limits(from_part["results"]), limits(from_part["results"], "depth_limit_unsupported_mm")
    assert np.min(sup) > 3 * np.min(bare)  # a 1e4 N/mm spring on a ~1e3 N/mm wall point


def test_part_fe_dynamics_use_the_part_wall_and_its_material_damping(capsys):
    payload = lobes_json(capsys, "--part", "pocketed_rib", "--x", "-90", "--y", "-30", "--rpm", RPM, *SMALL,
                         "--frf", "fe")
    assert payload["inputs"]["damping"].startswith("modal 0.02")
    from stability.support import wall_dynamics_from_fe
    from stiffness.modal import modal_analysis
    from stiffness.registry import build_map

    part = resolve_part("pocketed_rib")
    smap = build_map("plate", wall=part.wall(), thickness=part.thickness_field())
    dyn, _ = wall_dynamics_from_fe(smap, -90, -30, modes=modal_analysis(smap, 6), damping_ratio=0.02)
    assert np.all(dyn.damping_ratio == 0.02)
    expected = stability_lobes(process_from_scenario(part.scenario()), dyn, np.arange(6000, 12001, 1500.0),
                               n_depths=20, steps=8)
    np.testing.assert_array_equal(limits(payload["results"]), expected.depth_limit_mm)


@pytest.mark.parametrize("argv, message", [
    (("--part", "pocketed_rib", "--mode", "800,0.02,3000", "--x", "-90", "--y", "-6"), "--mode: not with --part"),
    (("--part", "pocketed_rib", "--x", "-90"), "--part needs the cutting point"),
    (("--part", "pocketed_rib", "--x", "-180", "--y", "-6", "--frf", "fe"), "clamped edge"),
    (("--part", "pocketed_rib", "--x", "-90", "--y", "-30", "--frf", "measured"), "use --frf fe"),
    (("--part", "thesis", "--x", "-90", "--y", "-6", "--frf", "measured"), "no measurements.frf"),
    (("--part", "pocketed_rib", "--x", "-100:-90:5", "--y", "-6"), "is for `thinwall lobes map`"),
    (("map", "--x=-100:-90:5"), "lobes map needs --part"),
    (("map", "--part", "pocketed_rib"), "needs the positions --x"),
    (("map", "--part", "pocketed_rib", "--x=-90:-100:5"), "--x: need START <= STOP"),
    (("--mode", "800,0.02,3000", "--workers", "1", "--scheduler", "tcp://x:1"), "not both"),
    (("--mode", "800,0.02,3000", "--workers", "1", "--method", "zoa"), "only the sdm method"),
])
def test_refusals_name_the_option(capsys, argv, message):
    code, out, err = run(capsys, "--rpm", RPM, *argv)
    assert code != 0
    assert message in err + out


def test_workers_without_dask_is_one_clear_line(capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed -> ImportError
    code, out, err = run(capsys, "--mode", "800,0.02,3000", "--rpm", RPM, *SMALL, "--workers", "2")
    assert code != 0
    assert "--workers needs Dask, which is not installed: pip install 'thinwall[sweep]'" in err
    assert len(err.strip().splitlines()) == 1


def map_argv(*extra):
    return ("map", "--part", "pocketed_rib", "--x=-150:-30:60", "--rpm", RPM, *SMALL, "--frf", "fe", *extra)


@pytest.mark.slow  # about 9 s: a map and its points
def test_map_rows_equal_the_single_point_lobes(capsys, tmp_path):
    """One FE basis for the map gives the same lobes as each point on its own; records, CSV and PNG."""
    csv, png = tmp_path / "m.csv", tmp_path / "m.png"
    payload = lobes_json(capsys, *map_argv("--support-stiffness", "1e4", "--csv", str(csv), "--png", str(png)))
    recs = payload["results"]
    assert len(recs) == 3 * 5
    assert all(set(r) == {"x_mm", "y_mm", "rpm", "depth_limit_mm", "kind"} for r in recs)
    assert {r["x_mm"] for r in recs} == {-150.0, -90.0, -30.0} and {r["y_mm"] for r in recs} == {-6.0}
    assert payload["inputs"]["support"]["point"] == "follows the cutting point"
    for x in (-150, -30):
        point = lobes_json(capsys, "--part", "pocketed_rib", "--x", str(x), "--y", "-6", "--rpm", RPM, *SMALL,
                           "--frf", "fe", "--support-stiffness", "1e4")
        assert [r["depth_limit_mm"] for r in recs if r["x_mm"] == x] == \
            [r["depth_limit_mm"] for r in point["results"]]
    assert csv.read_text().splitlines()[0] == "x_mm,y_mm,rpm,depth_limit_mm,kind"
    assert len(csv.read_text().splitlines()) == 1 + 15
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    code, out, err = run(capsys, *map_argv("--csv", str(csv)))
    assert code != 0 and "exists" in err  # no overwrite without --force


def test_map_with_measured_frfs_stays_between_the_tapped_points(capsys):
    payload = lobes_json(capsys, "map", "--part", "pocketed_rib", "--x=-165:-30:45", "--rpm", RPM, *SMALL)
    assert payload["inputs"]["frf"] == "measured" and len(payload["results"]) == 4 * 5
    code, out, err = run(capsys, "map", "--part", "pocketed_rib", "--x=-170:-30:70", "--rpm", RPM, *SMALL)
    assert code != 0 and "outside the tapped points" in err


@pytest.mark.slow  # about 7 s: starts a local Dask cluster
def test_map_on_a_local_dask_cluster_equals_the_serial_map(capsys):
    pytest.importorskip("distributed")
    serial = lobes_json(capsys, *map_argv())
    parallel = lobes_json(capsys, *map_argv("--workers", "2"))
    assert parallel["results"] == serial["results"]
    assert parallel["inputs"]["dask"]["workers"] == 2


def test_plain_lobes_on_a_local_dask_cluster_equal_the_serial_lobes(capsys):
    pytest.importorskip("distributed")
    argv = ("--mode", "800,0.02,3000", "--rpm", "6000:12000:500", *SMALL)
    serial = lobes_json(capsys, *argv)
    parallel = lobes_json(capsys, *argv, "--workers", "1", "--speeds-per-chunk", "4")
    assert parallel["results"] == serial["results"]


def test_scheduler_address_runs_on_an_existing_cluster(capsys):
    distributed = pytest.importorskip("distributed")
    serial = lobes_json(capsys, *map_argv())
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=":0") as cluster:
        remote = lobes_json(capsys, *map_argv("--scheduler", cluster.scheduler_address))
    assert remote["results"] == serial["results"]
    assert remote["inputs"]["dask"]["scheduler"] == cluster.scheduler_address


def test_unreachable_scheduler_is_one_clear_line(capsys):
    pytest.importorskip("distributed")
    code, out, err = run(capsys, "--mode", "800,0.02,3000", "--rpm", RPM, *SMALL, "--scheduler", "tcp://127.0.0.1:9",
                         "--scheduler-timeout", "1")
    assert code != 0 and "--scheduler tcp://127.0.0.1:9: cannot connect" in err


def test_supported_tap_tests_identify_the_contact(capsys, tmp_path):
    """measurements.frf_supported: k and c fitted to the coupled FRF come back inside their 95 % intervals,
    and the lobes at the interval ends are reported."""
    from stiffness import MeasuredFRF, write_frf_csv
    from stiffness.contact import SupportCoupling
    from thinwall.pipelines.stability import PartDynamics

    src = shipped_part_file("pocketed_rib").parent
    shutil.copytree(src, tmp_path / "rib")
    part = resolve_part(str(tmp_path / "rib" / "part.toml"))
    wall_frf = PartDynamics(part, "measured").frf(-90.0, -6.0)
    f = np.linspace(100.0, 3000.0, 300)
    rng = np.random.default_rng(7)
    for force in (120.0, 280.0):
        h = SupportCoupling(8000.0, 0.4, control="position").couple(wall_frf.receptance_mm_per_N(f), f)
        h = h * (1 + 0.01 * (rng.standard_normal(f.size) + 1j * rng.standard_normal(f.size)))
        write_frf_csv(tmp_path / "rib" / f"sup{force:.0f}.csv", MeasuredFRF(freq_Hz=f, receptance_mm_per_N=h))
    toml = tmp_path / "rib" / "part.toml"
    text = toml.read_text().replace("[process]", 'frf_supported = [{ force_N = 120.0, file = "sup120.csv", x_mm = -90.0, '
                                    'y_mm = -6.0 }, { force_N = 280.0, file = "sup280.csv", x_mm = -90.0, y_mm = -6.0 }]'
                                    "\n\n[process]", 1)
    toml.write_text(text)
    payload = lobes_json(capsys, "--part", str(toml), "--x", "-90", "--y", "-6", "--rpm", "6000:7500:1500", *SMALL)
    ident = payload["inputs"]["support"]["identified"]
    # 1 % noise on 600 points: the estimates are within 1 % (interval coverage is tested in tests/stiffness)
    assert ident["stiffness_N_per_mm"] == pytest.approx(8000.0, rel=0.01)
    assert ident["damping_Ns_per_mm"] == pytest.approx(0.4, rel=0.01)
    ends = {(r["parameter"], r["end"]) for r in ident["lobes"]}
    assert ("stiffness_N_per_mm", "low") in ends and ("damping_Ns_per_mm", "high") in ends
    assert payload["inputs"]["support"]["stiffness_N_per_mm"] == pytest.approx(ident["stiffness_N_per_mm"])
