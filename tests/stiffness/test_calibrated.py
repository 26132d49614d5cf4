"""Calibration of the plate to D.2 Table 1: closed-form check, residuals, ratio, round trip, errors."""

import math

import numpy as np
import pytest

from stiffness.calibrated import (PARAMETER_NAMES, CalibratedStiffnessMap, calibrate_plate, calibrated_map,
                                  calibrated_plate_model)
from stiffness.plate import PlateStiffnessMap
from stiffness.maps import Wall
from thinwall_base.errors import FitError, InvalidParameterError

D2_X = np.array([-10.0, -67.5, -125.0, -182.5, -240.0])
D2_K = np.array([2500.0, 3333.0, 5000.0, 3333.0, 2500.0])


@pytest.fixture(scope="module")
def scale_fit():
    return calibrate_plate(free=("modulus_scale",))


def test_scale_only_fit_matches_closed_form(scale_fit):
    # compliance is nominal/scale, so the weighted least-squares 1/scale is sum(c_nom c_meas)/sum(c_nom^2)
    c_nom = 1 / scale_fit.nominal_N_per_mm
    inv_scale = np.sum(c_nom / D2_K) / np.sum(c_nom**2)
    assert scale_fit.parameters["modulus_scale"] == pytest.approx(1 / inv_scale, rel=1e-6)
    # not exact: the fit stands for "rigid" with a clamp compliance floor of 1e-6 H/D, which is not scaled
    assert np.allclose(scale_fit.predicted_N_per_mm, scale_fit.nominal_N_per_mm / inv_scale, rtol=1e-4)


def test_scale_only_residuals_within_rounding(scale_fit):
    # D.2's compliances are rounded to 0.1 um/N (sigma = 0.029 um/N); the fitted residuals lie within
    # 2 sigma of that rounding, chi^2 = 7.3 for 4 degrees of freedom
    r = (1 / scale_fit.predicted_N_per_mm - 1 / D2_K) / scale_fit.compliance_sigma_mm_per_N
    assert np.all(np.abs(r) < 2.0)
    assert scale_fit.chi_square == pytest.approx(np.sum(r**2), rel=1e-9)
    assert scale_fit.degrees_of_freedom == 4
    assert 0 < scale_fit.standard_deviation["modulus_scale"] < 0.1
    assert scale_fit.residuals_N_per_mm == pytest.approx(scale_fit.predicted_N_per_mm - D2_K)


def test_center_edge_ratio_reported(scale_fit):
    # measured 2:1; the nominal clamped plate already gives 1.92 (free side edges), a uniform E scale
    # cannot change it
    ratio = scale_fit.center_edge_ratio
    assert ratio["measured"] == pytest.approx(2.0)
    assert ratio["nominal_plate"] == pytest.approx(1.922, abs=0.005)
    assert ratio["calibrated"] == pytest.approx(ratio["nominal_plate"], rel=1e-6)


def test_full_model_is_nested_and_reports_bounds(scale_fit):
    full = calibrate_plate()
    assert full.free == PARAMETER_NAMES
    assert full.chi_square <= scale_fit.chi_square + 1e-9        # nested model cannot fit worse
    assert full.degrees_of_freedom == 2
    for name in full.at_bound:                                   # no two-sided sigma at a bound
        assert math.isnan(full.standard_deviation[name])
    d = full.as_dict()
    assert set(d) >= {"parameters", "standard_deviation", "correlation", "points", "center_edge_ratio"}


def test_round_trip_recovers_known_parameters():
    # synthetic measurements from known parameters at two heights are recovered by the fit
    wall = Wall()
    truth = (1.2, 0.1, 0.6)
    x = np.tile(D2_X, 2)
    y = np.repeat([-6.0, -40.0], 5)
    k = PlateStiffnessMap(calibrated_plate_model(wall, truth, mesh_size_mm=20.0)).stiffness_N_per_mm(x, y)
    fit = calibrate_plate(wall, x_mm=x, y_mm=y, stiffness_N_per_mm=k, free=PARAMETER_NAMES, fit_mesh_size_mm=20.0)
    got = [fit.parameters[n] for n in PARAMETER_NAMES]
    assert np.allclose(got, truth, rtol=1e-3, atol=1e-4)
    assert np.max(np.abs(fit.relative_residuals)) < 1e-6


def test_calibrated_map_and_registry():
    m = calibrated_map()
    assert isinstance(m, CalibratedStiffnessMap) and m.name == "calibrated"
    k = m.stiffness_N_per_mm(D2_X, -6.0)
    assert np.allclose(k, m.calibration.predicted_N_per_mm, rtol=2e-3)   # 5 mm map vs 10 mm fit mesh
    assert m.describe()["calibration"]["free"] == ["modulus_scale"]


def test_bad_inputs():
    with pytest.raises(FitError, match="at least 3 measured points"):
        calibrate_plate(x_mm=[-10, -125], y_mm=[-6, -6], stiffness_N_per_mm=[1, 2], free=PARAMETER_NAMES)
    with pytest.raises(InvalidParameterError, match="free parameters"):
        calibrate_plate(free=("youngs",))
    with pytest.raises(InvalidParameterError, match="together"):
        calibrate_plate(x_mm=[-10.0])
    with pytest.raises(InvalidParameterError, match="> 0 N/mm"):
        calibrate_plate(x_mm=[-10.0], y_mm=[-6.0], stiffness_N_per_mm=[-1.0], free=("modulus_scale",))
    with pytest.raises(InvalidParameterError, match="clamp compliances"):
        calibrated_plate_model(Wall(), (1.0, -1.0, 0.0))


# --- any wall, any points --------------------------------------------------------------------------------
OTHER = Wall(length_mm=180.0, height_mm=60.0, thickness_mm=5.0)


def _synthetic(wall, truth, x, y, noise=0.0):
    k = PlateStiffnessMap(calibrated_plate_model(wall, truth, mesh_size_mm=10.0)).stiffness_N_per_mm(x, y)
    return k * (1 + noise * np.random.default_rng(1).standard_normal(k.size))


def test_other_wall_two_heights_recovers_scale_and_clamp():
    x = np.tile([-150.0, -90.0, -30.0], 2)
    y = np.repeat([-5.0, -30.0], 3)
    k = _synthetic(OTHER, (1.1, 0.3, 0.3), x, y)
    fit = calibrate_plate(OTHER, x, y, k)
    assert fit.free == ("modulus_scale", "clamp_compliance")
    assert fit.parameters["modulus_scale"] == pytest.approx(1.1, rel=1e-3)
    assert fit.parameters["clamp_compliance"] == pytest.approx(0.3, rel=1e-3)
    assert fit.warnings == ()
    assert fit.chi_square < 1e-6 and fit.degrees_of_freedom == 4
    assert "5 % of each measured value" in fit.uncertainty
    d = fit.as_dict()
    assert len(d["points"]) == 6 and all("relative_residual" in p for p in d["points"])


def test_points_the_plate_cannot_fit_get_a_chi_square_warning():
    """Points made by the plate plus 3 % noise (5 % assumed) fit quietly; a point off by 40 % does not."""
    x = np.tile([-150.0, -90.0, -30.0], 2)
    y = np.repeat([-5.0, -30.0], 3)
    k = _synthetic(OTHER, (1.1, 0.3, 0.3), x, y, noise=0.03)
    assert not [w for w in calibrate_plate(OTHER, x, y, k).warnings if "chi^2" in w]
    k[1] *= 1.4
    (warning,) = [w for w in calibrate_plate(OTHER, x, y, k).warnings if "chi^2" in w]
    assert "above its 99 % point" in warning and "x=-90, y=-5 mm" in warning


def test_chi_square_quantile_within_a_percent_of_scipy():
    from scipy.stats import chi2

    from stiffness.calibrated import chi_square_quantile

    for dof in (1, 2, 3, 5, 10, 40, 200):
        assert chi_square_quantile(0.99, dof) == pytest.approx(chi2.ppf(0.99, dof), rel=0.01)


def test_one_height_warns_that_scale_and_clamp_are_confounded():
    x = np.array([-120.0, -90.0, -60.0])
    k = _synthetic(OTHER, (1.1, 0.3, 0.3), x, np.full(3, -5.0))
    fit = calibrate_plate(OTHER, x, np.full(3, -5.0), k)
    assert len(fit.warnings) == 1
    assert "not separately identifiable" in fit.warnings[0] and "one height" in fit.warnings[0]
    # modulus alone is identifiable from the same points
    assert calibrate_plate(OTHER, x, np.full(3, -5.0), k, free=("modulus_scale",)).warnings == ()


def test_symmetric_points_rank_deficient_warning():
    # two mirror points at one height carry one number: two parameters cannot both be found
    x = np.array([-60.0, -120.0])
    k = _synthetic(OTHER, (1.1, 0.3, 0.3), x, np.full(2, -5.0))
    fit = calibrate_plate(OTHER, x, np.full(2, -5.0), k)
    assert any("determine only 1 combination" in w for w in fit.warnings)


def test_side_clamped_wall_without_bottom_fits_modulus_only():
    wall = Wall(length_mm=180.0, height_mm=60.0, thickness_mm=5.0, clamped=("left", "right"))
    x, y = np.array([-120.0, -90.0, -60.0]), np.array([-10.0, -30.0, -50.0])
    k = _synthetic(wall, (0.9, 0.0, 0.0), x, y, noise=0.03)
    fit = calibrate_plate(wall, x, y, k)
    assert fit.free == ("modulus_scale",)
    assert fit.parameters["modulus_scale"] == pytest.approx(0.9, rel=0.05)
    # chi^2 with 3 % noise and a stated 5 % uncertainty: each residual is ~0.6 sigma
    assert fit.chi_square < 3 * 2
    with pytest.raises(InvalidParameterError, match="bottom clamp"):
        calibrate_plate(wall, x, y, k, free=("modulus_scale", "clamp_compliance"))


def test_calibrated_map_on_own_points_via_registry():
    from stiffness import build_map
    x = np.tile([-150.0, -90.0, -30.0], 2)
    y = np.repeat([-5.0, -30.0], 3)
    k = _synthetic(OTHER, (1.1, 0.3, 0.3), x, y)
    m = build_map("calibrated", wall=OTHER, points=(x, y, k))
    assert np.allclose(m.stiffness_N_per_mm(x, y), k, rtol=5e-3)   # 5 mm map vs 10 mm data
    meas = build_map("measured", wall=OTHER, points=(x, y, k))
    assert meas.describe()["points"][0]["x_mm"] == -150.0
    with pytest.raises(Exception, match="look like metres"):
        build_map("measured", wall=OTHER, points=(x / 1000, y / 1000, k))


# --- issue 20 item 1: the bound decision does not flip with floating-point details -----------------

from hypothesis import given, settings, strategies as st  # noqa: E402


@pytest.fixture(scope="module")
def rigid_clamp_points():
    """Points of a rigid-clamp wall with 3 % noise (this draw, sign flipped, asks for a clamp stiffer
    than rigid): the compliance fit sits at its bound 0. (With +3 % it is interior: 0.0067 +- 0.017.)"""
    x = np.tile([-150.0, -90.0, -30.0], 2)
    y = np.repeat([-5.0, -30.0], 3)
    k = _synthetic(OTHER, (1.1, 0.0, 0.0), x, y, noise=-0.03)
    return x, y, k


def test_rigid_clamp_is_held_at_its_bound_with_a_one_sided_limit(rigid_clamp_points):
    x, y, k = rigid_clamp_points
    fit = calibrate_plate(OTHER, x, y, k)
    assert fit.at_bound == ("clamp_compliance",)
    assert fit.parameters["clamp_compliance"] == 0.0                # exactly the bound, not 8e-17
    assert math.isnan(fit.standard_deviation["clamp_compliance"])
    assert 0 < fit.upper_limit_95["clamp_compliance"] < 1.0
    # with the compliance at 0, sigma(scale) is the scale-only fit's: the same numbers as free=("modulus_scale",)
    alone = calibrate_plate(OTHER, x, y, k, free=("modulus_scale",))
    assert fit.parameters["modulus_scale"] == pytest.approx(alone.parameters["modulus_scale"], rel=1e-7)
    assert fit.standard_deviation["modulus_scale"] == pytest.approx(alone.standard_deviation["modulus_scale"],
                                                                    rel=1e-6)


@settings(max_examples=6, deadline=None)
@given(st.lists(st.floats(-1e-7, 1e-7), min_size=6, max_size=6))
def test_bound_decision_is_stable_under_round_off(rigid_clamp_points, eps):
    """A relative perturbation of 1e-7 (far above BLAS round-off, far below any measurement) changes
    neither the decision nor the reported sigma beyond its 4th digit. Before the one-sided-gradient
    decision, the compliance ended at 8e-17 'at its bound' or at 1e-9 '+- 0.0004' by BLAS kernel."""
    x, y, k = rigid_clamp_points
    ref = calibrate_plate(OTHER, x, y, k)
    fit = calibrate_plate(OTHER, x, y, k * (1.0 + np.asarray(eps)))
    assert fit.at_bound == ref.at_bound
    assert fit.standard_deviation["modulus_scale"] == pytest.approx(ref.standard_deviation["modulus_scale"],
                                                                    rel=1e-4)


def test_compliance_released_when_the_gradient_points_inside():
    """A compliant clamp (0.3 H/D) is fitted off its bound even from a start next to it."""
    x = np.tile([-150.0, -90.0, -30.0], 2)
    y = np.repeat([-5.0, -30.0], 3)
    k = _synthetic(OTHER, (1.0, 0.02, 0.02), x, y)
    fit = calibrate_plate(OTHER, x, y, k)
    assert fit.at_bound == ()
    assert fit.parameters["clamp_compliance"] == pytest.approx(0.02, rel=1e-3)
