"""The stiffness-model registry: every registered name builds a working map."""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from stiffness import available_maps, build_map
from stiffness.maps import StiffnessMap, Wall, looks_like_metres
from thinwall_base.errors import InvalidParameterError, UnknownModelError

@pytest.mark.parametrize("name", available_maps())
def test_builds_positive_map(name):
    m = build_map(name)
    assert isinstance(m, StiffnessMap) and m.name == name
    k = m.stiffness_N_per_mm(np.array([-10.0, -125.0]), np.array([-6.0, -50.0]))
    assert np.all(np.isfinite(k)) and np.all(k > 0)
    assert m.describe()["model"] == name


def test_names():
    assert available_maps() == ["beam", "calibrated", "measured", "plate", "separable"]


def test_unknown_name_lists_known():
    with pytest.raises(UnknownModelError, match="known models: beam, calibrated, measured, plate, separable, solid"):
        build_map("shell")


def test_option_not_taken():
    with pytest.raises(InvalidParameterError, match="'measured' does not take n_elements"):
        build_map("measured", n_elements=3)


@settings(deadline=None, max_examples=15)
@given(st.sampled_from(available_maps()), st.floats(-250.0, 0.0), st.floats(-101.0, 0.0))
def test_every_model_positive_finite_off_the_clamp(name, x, y):
    assume(not looks_like_metres(Wall(), x, y))   # refused as metres (test_clamps)
    k = _cached(name).stiffness_N_per_mm(x, y)
    assert np.isfinite(k) and k > 0


_MAPS = {}


def _cached(name):
    if name not in _MAPS:
        _MAPS[name] = build_map(name, mesh_size_mm=10.0) if name in ("plate", "calibrated") else build_map(name)
    return _MAPS[name]


def test_scaled_map():
    base = build_map("beam")
    assert base.scaled(2.0).stiffness_N_per_mm(-1.0, -6.0) == pytest.approx(2 * base.stiffness_N_per_mm(-1.0, -6.0))


def test_beam_defaults_match_app_b4_parameters():
    # the beam's defaults are the App. B.4 values the data helper transcribed (calibration_data)
    import calibration_data
    from stiffness.beam import BeamModel

    params, _ = calibration_data.load_parameters("beam_fe_parameters")
    m = BeamModel()
    assert m.n_elements == params["elements"]
    assert m.base_stiffness_N_per_mm == params["base_spring_N_per_mm"]
    assert m.rayleigh_mass_per_s == params["rayleigh_alpha_per_s"]
    assert m.rayleigh_stiffness_s == params["rayleigh_beta_s"]
    assert m.wall.height_mm == params["height_mm"] and m.width == params["width_mm"]
    assert m.wall.youngs_modulus_MPa == params["youngs_modulus_MPa"]
    assert m.wall.density_t_per_mm3 == params["density_t_per_mm3"]


@pytest.mark.parametrize("name", ["plate", "calibrated"])
def test_zero_mesh_size_is_an_error_not_the_default(name):
    with pytest.raises(InvalidParameterError, match="mesh_size_mm must be > 0"):
        build_map(name, mesh_size_mm=0.0)


def test_beam_thickness_field_is_averaged_over_the_given_wall():
    # a field that is thin only where x < -250 mm: on a 500 mm wall the beam sees it, on the default 250 mm not
    from stiffness.maps import Wall
    from stiffness.thickness import ThicknessField

    long_wall = Wall(length_mm=500.0)
    field = ThicknessField(x_mm=[-500.0, -251.0, -250.0, 0.0], y_mm=[-101.6, 0.0],
                           thickness_mm=[[5.0, 5.0, 9.5, 9.5]] * 2)
    thinned = build_map("beam", wall=long_wall, thickness=field).model.thickness_mm
    assert np.all(thinned < 9.0)
    untouched = build_map("beam", thickness=field).model.thickness_mm
    assert np.allclose(untouched, 9.5)


def test_the_solid_is_registered_but_left_out_of_the_all_model_loops():
    # the reports draw every map of available_maps(); the solid meshes a 3-D part, so it is built by name
    assert available_maps(include_heavy=True) == ["beam", "calibrated", "measured", "plate", "separable", "solid"]
    with pytest.raises(InvalidParameterError, match="'solid' does not take n_elements"):
        build_map("solid", n_elements=3)
