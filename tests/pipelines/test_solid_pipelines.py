"""--model solid through the part pipelines on a small coarse wall (slow: one mesh, one factorisation; the
calibration recovery and the SLE inputs heavy)."""

import math

import numpy as np
import pytest

from thinwall.parts.load import load_part
from thinwall.pipelines.solid import SolidOptions

pytestmark = pytest.mark.slow

SMALL = """
name = "small wall"
[wall]
length_mm = 60.0
height_mm = 30.0
thickness_mm = 3.0
clamped = ["bottom"]
[material]
name = "Al 6082-T6"
damping_ratio = 0.02
[process]
scenario = "scenario_peripheral"
probe_y_mm = -6.0
"""
OPTIONS = SolidOptions(mesh_size_mm=6.0, elements_through=1, grid_mm=10.0)


@pytest.fixture(scope="module")
def part(tmp_path_factory):
    folder = tmp_path_factory.mktemp("small_wall")
    (folder / "part.toml").write_text(SMALL, encoding="utf-8")
    return load_part(folder / "part.toml")


@pytest.fixture(scope="module", autouse=True)
def _cache(tmp_path_factory):
    mp = pytest.MonkeyPatch()
    mp.setenv("THINWALL_CACHE_DIR", str(tmp_path_factory.getbasetemp() / "solid_pipeline_cache"))
    yield
    mp.undo()


@pytest.fixture(scope="module")
def solid_map(part):
    from thinwall.pipelines.control import part_stiffness_map

    smap, described = part_stiffness_map(part, model="solid", solid_options=OPTIONS)
    assert described.startswith("solid (") and "nominal modulus" in described and "valid up to the clamps" in described
    return smap


def test_the_sampled_solid_matches_the_solid_off_its_grid(solid_map):
    x, y = np.array([-33.0, -17.0, -45.0]), np.array([-6.0, -13.0, -21.0])
    direct = solid_map.solid_stiffness(x, y)
    # cubic interpolation of the compliance between 10 mm samples of the coarse solid: 3 % at these points
    assert solid_map.stiffness_N_per_mm(x, y) == pytest.approx(direct, rel=0.03)
    # the wall is stiffer towards its clamped bottom edge
    k = solid_map.stiffness_N_per_mm(np.full(3, -30.0), np.array([-5.0, -15.0, -25.0]))
    assert k[0] < k[1] < k[2]


@pytest.mark.heavy   # 30-100 s here: eight factorisations / FE FRFs at every position
def test_the_sle_inputs_take_the_solid_map_and_its_modes(part, solid_map):
    from thinwall.pipelines.sle import inputs_record, sle_inputs_for_part

    inputs = sle_inputs_for_part(part, x_mm=[-40.0, -20.0], model="solid", solid_options=OPTIONS)
    assert inputs.stiffness_model == "solid" and inputs_record(inputs)["stiffness_model"] == "solid"
    assert inputs.case.stiffness is solid_map
    assert any("FE solid modes" in n for n in inputs.notes)
    # each FRF's static limit is the map's compliance (scaled to it)
    for x, frf in zip([-40.0, -20.0], inputs.case.frf):
        assert frf.static_compliance_mm_per_N == pytest.approx(1 / float(solid_map.stiffness_N_per_mm(x, -6.0)),
                                                               rel=1e-6)


def test_the_controller_pass_records_the_solid(part):
    from thinwall.pipelines.control import prepare_pass

    prepared = prepare_pass(part, model="solid", solid_options=OPTIONS)
    assert prepared.inputs["model"] == "solid" and prepared.stiffness_model.startswith("solid (")
    assert np.all(np.isfinite(prepared.stiffness_N_per_mm)) and np.all(prepared.stiffness_N_per_mm > 0)


def test_the_wall_dynamics_for_the_lobes_are_the_solids(part, solid_map):
    from thinwall.pipelines.stability import PartDynamics

    wall = PartDynamics(part, "auto", n_modes=4, model="solid", solid_options=OPTIONS)
    assert wall.describe()["model"] == "solid" and wall.map is solid_map
    wall.check(-30.0, -6.0)
    frf = wall.frf(-30.0, -6.0)
    basis = solid_map.modal_basis(4)
    assert np.asarray(frf.natural_frequency_Hz)[0] == pytest.approx(float(basis.natural_frequency_Hz[0]))
    # the FRF's static limit is the solid's own point compliance (read on the patch, not interpolated)
    k = float(solid_map.solid_stiffness([-30.0], [-6.0])[0])
    assert frf.static_compliance_mm_per_N == pytest.approx(1 / k, rel=0.05)
    dyn, _ = wall.at(-30.0, -6.0)
    assert math.isfinite(float(np.min(dyn.natural_frequency_Hz)))


@pytest.mark.heavy   # 30-100 s here: eight factorisations / FE FRFs at every position
def test_the_solid_calibration_recovers_a_modulus_and_a_clamp_compliance(part):
    """Points made by the spring-clamped solid itself (s = 1.1, q = 2 q0, five heights): the fit finds them
    (1 %: the PCHIP interpolation of c1 between the solved compliances is the only approximation)."""
    from stiffness.solid_calibration import SpringClampedSolid, calibrate_solid
    from thinwall.pipelines.solid import solid_part_map

    smap, _, _ = solid_part_map(part, OPTIONS, calibrate=False)
    solid = smap.solid
    x, y = np.array([-30.0, -15.0, -45.0, -30.0, -30.0]), np.array([-4.0, -8.0, -12.0, -18.0, -24.0])
    q0 = 3.0 / part.material.E_MPa
    truth = 1.0 / SpringClampedSolid(solid, 2.0 * q0, 1.1).compliance_at(solid.face_points(x, y))
    cal = calibrate_solid(solid, x, y, truth)
    assert cal.free == ("modulus_scale", "clamp_compliance") and cal.at_bound == ()
    assert cal.modulus_scale == pytest.approx(1.1, rel=0.01)
    assert cal.clamp_compliance_mm3_per_N == pytest.approx(2.0 * q0, rel=0.03)
    assert cal.chi_square < 1e-2 and not cal.warnings
    # points of the rigidly clamped solid: the compliance stays at its bound 0 (rigid), the modulus is found
    rigid = 0.95 * np.asarray(solid.stiffness_N_per_mm(x, y))
    cal = calibrate_solid(solid, x, y, rigid)
    assert cal.at_bound == ("clamp_compliance",) and cal.clamp_compliance_mm3_per_N == 0.0
    assert cal.modulus_scale == pytest.approx(0.95, rel=1e-3)
    # two points: the modulus alone
    cal = calibrate_solid(solid, x[:2], y[:2], rigid[:2])
    assert cal.free == ("modulus_scale",) and "not fitted" in cal.text()
