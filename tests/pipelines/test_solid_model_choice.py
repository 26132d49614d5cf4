"""--model plate|solid in the part pipelines (thinwall.pipelines.solid): which model answers and why,
the sampled solid map's interpolation and modulus scale, and the options of sle/control/lobes/report."""

import json
import math

import numpy as np
import pytest

from stiffness.maps import Wall
from thinwall.cli import main
from thinwall.parts import resolve_part
from thinwall.pipelines.solid import SampledSolidMap, SolidOptions, choose_model, plate_refusal
from thinwall_base.errors import InvalidParameterError


# ----------------------------------------------------------------------------- which model, and why

@pytest.mark.slow   # > 1 s: resolves a geometry part / evaluates 200 points
def test_a_part_with_geometry_is_refused_for_the_plate_and_named_the_solid():
    rib = resolve_part("ribbed_wall")
    assert "use --model solid" in plate_refusal(rib)
    for model in (None, "plate"):
        with pytest.raises(InvalidParameterError, match="use --model solid"):
            choose_model(rib, model)
    chosen, why = choose_model(rib, "solid")
    assert chosen == "solid" and "valid up to the clamps" in why and "as a box" not in why


def test_a_flat_wall_keeps_the_plate_as_the_fast_default_and_says_why():
    thesis = resolve_part("thesis")
    assert plate_refusal(thesis) is None
    chosen, why = choose_model(thesis, None)
    assert chosen == "plate" and "fast default" in why and "--model solid" in why
    chosen, why = choose_model(thesis, "solid")
    assert chosen == "solid" and "as a box" in why          # no [geometry]: the wall as a box
    with pytest.raises(InvalidParameterError, match="--model must be one of plate, solid"):
        choose_model(thesis, "beam")


@pytest.mark.parametrize("kwargs, message", [({"patch_mm": 0.0}, "--patch-mm"), ({"grid_mm": -1.0}, "--solid-grid"),
                                             ({"mesh_size_mm": math.nan}, "--mesh-size"),
                                             ({"elements_through": 0}, "--elements-through")])
def test_solid_options_refuse_bad_values_naming_the_option(kwargs, message):
    with pytest.raises(InvalidParameterError, match=message):
        SolidOptions(**kwargs)


# ----------------------------------------------------------------------------- the sampled map

class _FakeSolid:
    """A stand-in for SolidStiffnessMap: an analytic compliance, a 2-DOF FE model, counts its load cases."""

    name = "solid"

    def __init__(self, wall):
        self.wall, self.patch_mm, self.calls = wall, 4.0, 0

    @staticmethod
    def compliance(x, y):   # smooth, zero at the clamped bottom edge y = -H, like a cantilevered wall
        return 1e-4 * ((np.asarray(y) + 80.0) / 80.0) ** 2 * (1.2 + 0.3 * np.cos(np.pi * np.asarray(x) / 200.0))

    def stiffness_N_per_mm(self, x, y):
        self.calls += np.size(x)
        return 1.0 / self.compliance(x, y)

    def fe_matrices(self):
        import scipy.sparse
        return scipy.sparse.diags([4.0, 9.0]).tocsr(), scipy.sparse.identity(2).tocsr()

    def solve(self, rhs):
        return np.asarray(rhs) / np.array([4.0, 9.0])

    def modal_basis(self, n):
        from stiffness.modal import ModalBasis
        return ModalBasis(natural_frequency_Hz=np.array([2.0, 3.0]) / (2 * math.pi), shapes=np.eye(2))

    def describe(self):
        return {"model": "solid"}


@pytest.fixture(scope="module")
def sampled():
    wall = Wall(length_mm=200.0, height_mm=80.0, thickness_mm=3.0, clamped=("bottom",))
    return SampledSolidMap(_FakeSolid(wall), grid_mm=10.0)


@pytest.mark.slow   # > 1 s: resolves a geometry part / evaluates 200 points
def test_the_sampled_map_interpolates_the_solid_between_its_grid_points(sampled):
    rng = np.random.default_rng(3)
    x, y = rng.uniform(-198.0, -2.0, 200), rng.uniform(-70.0, -2.0, 200)   # off the grid, inside the face
    k = sampled.stiffness_N_per_mm(x, y)
    exact = 1.0 / _FakeSolid.compliance(x, y)
    # cubic through 10 mm samples of a quadratic-in-y, cosine-in-x compliance: well below 0.1 %
    assert np.max(np.abs(k / exact - 1)) < 1e-3
    gx, gy = sampled.grid()
    assert sampled.solid.calls == gx.size * gy.size          # one solid evaluation per grid point, once
    sampled.stiffness_N_per_mm(x, y)
    assert sampled.solid.calls == gx.size * gy.size


def test_the_half_patch_band_at_the_edges_takes_the_grid_edges_value(sampled):
    gx, gy = sampled.grid()
    k = sampled.stiffness_N_per_mm([-100.0, -100.0, -100.0], [-80.0, gy[0], -40.0])
    assert k[0] == pytest.approx(k[1]) and np.isfinite(k[0]) and k[0] > k[2] > 0


def test_a_modulus_scale_scales_stiffness_solves_and_frequencies_exactly():
    wall = Wall(length_mm=200.0, height_mm=80.0, thickness_mm=3.0, clamped=("bottom",))
    base = SampledSolidMap(_FakeSolid(wall), grid_mm=20.0)
    scaled = SampledSolidMap(_FakeSolid(wall), grid_mm=20.0, modulus_scale=1.44)
    assert scaled.stiffness_N_per_mm(-50.0, -30.0) == pytest.approx(1.44 * base.stiffness_N_per_mm(-50.0, -30.0))
    assert scaled.solve(np.ones(2)) == pytest.approx(base.solve(np.ones(2)) / 1.44)
    assert scaled.modal_basis(2).natural_frequency_Hz == pytest.approx(1.2 * base.modal_basis(2).natural_frequency_Hz)
    assert (scaled.fe_matrices()[0] - 1.44 * base.fe_matrices()[0]).nnz == 0
    with pytest.raises(InvalidParameterError, match="modulus scale"):
        SampledSolidMap(_FakeSolid(wall), modulus_scale=0.0)


# ----------------------------------------------------------------------------- the commands' options

def _error(capsys, argv):
    assert main(argv + ["--json"]) != 0
    return json.loads(capsys.readouterr().out)["error"]


@pytest.mark.slow   # > 1 s: resolves a geometry part / evaluates 200 points
def test_sle_says_its_model_option_is_the_sle_model_and_names_stiffness_solid(capsys):
    msg = _error(capsys, ["sle", "predict", "--part", "thesis", "--model", "solid"])
    assert "--stiffness solid" in msg
    msg = _error(capsys, ["sle", "predict", "--part", "thesis", "--model", "static", "--stiffness", "beam"])
    assert "plate" in msg and "solid" in msg


@pytest.mark.slow   # > 1 s: resolves a geometry part / evaluates 200 points
def test_the_plate_default_on_a_geometry_part_tells_the_user_to_use_the_solid(capsys):
    msg = _error(capsys, ["sle", "predict", "--part", "ribbed_wall", "--model", "static"])
    assert "use --model solid" in msg
    msg = _error(capsys, ["control", "--part", "ribbed_wall", "--controller", "fcm"])
    assert "use --model solid" in msg
    msg = _error(capsys, ["lobes", "--part", "pocket_cell", "--x", "-60", "--y", "-40", "--rpm", "5000:6000:500"])
    assert "use --model solid" in msg


def test_model_solid_needs_a_part_where_the_thesis_path_has_its_own_map(capsys):
    assert "needs --part" in _error(capsys, ["control", "--controller", "fcm", "--model", "solid"])
    assert "needs --part" in _error(capsys, ["lobes", "--x", "-125", "--y", "-6", "--rpm", "5000:6000:500",
                                             "--model", "solid"])


@pytest.mark.heavy   # 30 s on the loaded machine (the report's figures and sections)
def test_the_part_report_on_a_geometry_part_names_the_solid_instead_of_a_plate_answer():
    from thinwall.pipelines.report import build_part_report

    report = build_part_report(resolve_part("ribbed_wall"))
    missing = {s.key: s.unavailable for s in report.sections if not s.available}
    for key in ("stiffness", "controllers", "stability"):
        assert "use --model solid" in missing[key]
    assert report.meta["stiffness_model"] == "plate"
