"""Position-error cases (Case 2 RECONSTRUCTED), the force table, the processes and the registry."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from controllers.forcetable import build_force_table, force_period_rad
from controllers.position_error import (PositionErrorProfile, case2_targets, position_error_case,
                                        reconstruct_case2)
from controllers.process import face_process, peripheral_process
from controllers.registry import available_controllers, controller_spec, default_gains
from forcecoef.model import cutting_forces
from thinwall_base.errors import InvalidParameterError, OutOfDomainError, UnknownModelError


def test_case_0_and_1_are_the_thesis_values():
    assert position_error_case(0).at(np.array([0.0, 100.0])).tolist() == [0.0, 0.0]
    # -0.1161 mm: thesis §4.3.3, the mean error measured by Onawumi et al.
    assert position_error_case(1).mean_mm() == pytest.approx(-0.1161)
    assert not position_error_case(1).reconstructed


def test_case_2_reconstruction_meets_the_thesis_statements():
    p = reconstruct_case2()
    assert p.reconstructed and "RECONSTRUCTED" in p.label and "RECONSTRUCTED" in p.source
    # §4.3.3 bounds, to the solver's precision
    assert p.error_mm.min() == pytest.approx(-0.204, abs=1e-9)
    assert p.error_mm.max() == pytest.approx(-0.054, abs=1e-9)
    # mean: Case 1's -0.1161 minus the difference of the Table 4.3 unsupported SLE (0.131 - 0.129)
    assert p.mean_mm() == pytest.approx(-0.1161 - (0.131 - 0.129), abs=1e-9)
    # Table 4.4: -0.128 mm over the 150 mm rectangle (a constraint) ...
    assert p.mean_mm(150.0) == pytest.approx(-0.128, abs=1e-9)
    # ... and -0.127 mm over the 157 mm circle, a check (not fitted): within the printed rounding
    assert p.mean_mm(50 * math.pi) == pytest.approx(-0.127, abs=5e-4)


def test_case_2_is_deterministic_and_smooth():
    a, b = reconstruct_case2(), reconstruct_case2()
    np.testing.assert_array_equal(a.error_mm, b.error_mm)
    slope = np.diff(a.error_mm) / np.diff(a.s_mm)
    assert np.max(np.abs(slope)) < 0.01   # mm per mm of travel: a robot error, not noise
    assert case2_targets().min_mm == -0.204


@pytest.mark.parametrize("case", [3, -1, "1", True])
def test_unknown_case_is_rejected(case):
    with pytest.raises(UnknownModelError, match="known cases: 0, 1, 2"):
        position_error_case(case)


def test_profile_validation():
    with pytest.raises(InvalidParameterError, match="increase strictly"):
        PositionErrorProfile(name="x", s_mm=np.array([0.0, 0.0]), error_mm=np.array([0.0, 1.0]),
                             reconstructed=False, source="t")


@pytest.fixture(scope="module")
def face_table():
    p = face_process()
    return p, build_force_table(p.scenario, depth_kind="axial", component="Fz",
                                depth_range_mm=(1.0, 3.0), angle_step_deg=0.5, disc_height_mm=0.025)


@settings(deadline=None, max_examples=20)
@given(angles=st.lists(st.floats(0.0, 100.0), min_size=1, max_size=50), depth=st.floats(1.0, 3.0))
def test_force_table_matches_cutting_forces(face_table, angles, depth):
    process, table = face_table
    phi = np.asarray(angles)
    # same disc grid as the table: one call whose largest depth is the table's top row
    ph = np.append(phi, 0.0)
    dep = np.append(np.full(phi.shape, depth), table.max_depth_mm)
    direct = cutting_forces(ph, tool=process.tool, coefficients=process.coefficients,
                            feed_mm_per_tooth=process.cut.feed_mm_per_tooth, axial_depth_mm=dep,
                            radial_depth_mm=process.cut.radial_depth_mm, milling=process.cut.milling,
                            n_discs=table.n_discs)[2][:-1]
    # exact in depth (rows on the disc boundaries); linear in angle over 0.5 deg: < 0.02 N of ~50 N
    np.testing.assert_allclose(table.force_N(phi, depth), direct, atol=0.02)


def test_force_table_is_periodic_and_bounded(face_table):
    process, table = face_table
    assert table.period_rad == pytest.approx(2 * math.pi / 3)
    phi = np.linspace(0, 1, 7)
    np.testing.assert_allclose(table.force_N(phi, 2.0), table.force_N(phi + table.period_rad, 2.0), atol=1e-12)
    assert float(table.force_N(0.3, 0.0)) == 0.0
    with pytest.raises(OutOfDomainError, match="exceeds the force table's range"):
        table.force_N(0.0, 3.5)
    # slope: the piecewise-linear depth dependence gives the finite difference inside a disc
    f, s = table.force_and_slope(np.array([0.2]), np.array([2.01]))
    f2 = table.force_N(np.array([0.2]), np.array([2.011]))
    assert s[0] == pytest.approx((f2[0] - f[0]) / 0.001, rel=1e-6)


def test_processes_couple_the_right_depth_and_force():
    face, peripheral = face_process(), peripheral_process()
    assert (face.depth_kind, face.component, face.nominal_depth_mm) == ("axial", "Fz", 2.0)
    assert (peripheral.depth_kind, peripheral.component, peripheral.nominal_depth_mm) == ("radial", "Fy", 2.0)
    assert face.feed_speed_mm_per_s == pytest.approx(0.2 * 3 * 4300 / 60)
    assert force_period_rad(face.tool) == pytest.approx(2 * math.pi / 3)
    assert face.with_radial_immersion(64.0).cut.radial_depth_mm == pytest.approx(7.68)
    for bad in (0.0, -5.0, 100.5, math.nan):
        with pytest.raises(InvalidParameterError, match=r"radial immersion must lie in \(0, 100\] %"):
            face.with_radial_immersion(bad)


def test_registry_names_and_default_gains():
    assert available_controllers() == ["none", "fcm", "fmm", "tcm", "fmm-gs", "tcm-ff", "planner"]
    # Eq 4.1 / 4.2 come from calibration_data
    assert (default_gains("fmm").kp, default_gains("fmm").ki) == (9.86e-5, 1.97e-2)
    assert (default_gains("tcm").kp, default_gains("tcm").ki) == (-0.192, -38.3)
    assert default_gains("planner") is None and default_gains("none") is None
    assert controller_spec("tcm").plant_sign == -1 and controller_spec("fmm").plant_sign == +1
    with pytest.raises(UnknownModelError, match="known controllers: none, fcm, fmm, tcm, fmm-gs, tcm-ff, planner"):
        controller_spec("lqr")


def test_available_cases_are_the_shipped_ones():
    import calibration_data

    from controllers.position_error import available_cases, check_case

    params, _ = calibration_data.load_parameters("position_error_cases")
    assert [f"case{c}" for c in available_cases()] == sorted(k for k in params if k.startswith("case"))
    with pytest.raises(UnknownModelError, match="known cases: 0, 1, 2"):
        check_case(3)
