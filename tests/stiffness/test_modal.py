"""Modal analysis and point FRFs: analytical frequencies, convergence, static limit, damping."""

import math

import numpy as np
import pytest

from stiffness.beam import BeamModel, BeamStiffnessMap
from stiffness.maps import Wall
from stiffness.measured import measured_map
from stiffness.modal import modal_analysis, point_frf, rayleigh_damping_ratio
from stiffness.plate import PlateModel, PlateStiffnessMap
from thinwall_base.errors import InvalidParameterError

WALL_EI = 70000.0 * 250.0 * 9.5**3 / 12
WALL_RHOA = 2.70e-9 * 250.0 * 9.5
CANTILEVER_BETA_L = np.array([1.8751041, 4.6940911, 7.8547574])


def test_beam_frequencies_match_cantilever_theory():
    # rigid base: f_n = (beta_n L)^2/(2 pi L^2) sqrt(EI/(rho A)); 21 Hermite elements with consistent mass
    # are within 1e-4 for the first three modes
    basis = modal_analysis(BeamStiffnessMap(BeamModel(base_stiffness_N_per_mm=math.inf)), 3)
    exact = CANTILEVER_BETA_L**2 / (2 * math.pi * 101.6**2) * math.sqrt(WALL_EI / WALL_RHOA)
    assert np.allclose(basis.natural_frequency_Hz, exact, rtol=1e-4)


def test_modes_mass_normalised():
    beam = BeamStiffnessMap()
    basis = modal_analysis(beam, 4)
    K, M = beam.fe_matrices()
    assert np.allclose(basis.shapes.T @ (M @ basis.shapes), np.eye(4), atol=1e-9)


def test_plate_frequencies_converge_with_mesh(plate10, plate5):
    f = [modal_analysis(m, 6).natural_frequency_Hz for m in
         (plate10, plate5, PlateStiffnessMap(PlateModel(mesh_size_mm=2.5)))]
    last, previous = np.abs(f[2] / f[1] - 1), np.abs(f[1] / f[0] - 1)
    assert np.all(last < 1e-3)
    assert np.all(last <= previous)
    assert f[2][0] == pytest.approx(796.6, abs=1.0)   # first (bending) mode of the wall, pinned for the report


@pytest.mark.parametrize("damping", ["rayleigh", "modal"])
def test_static_limit_equals_static_compliance_beam(damping):
    beam = BeamStiffnessMap()
    frf = point_frf(beam, -125.0, -6.0, n_modes=3, damping=damping)
    assert frf.receptance_mm_per_N(0.0).real == pytest.approx(1 / beam.stiffness_N_per_mm(-125.0, -6.0), rel=1e-10)
    assert frf.residual_mm_per_N > 0


@pytest.mark.parametrize("point", [(-10.0, -6.0), (-125.0, -50.0)])
def test_static_limit_equals_static_compliance_plate(plate5, point):
    frf = point_frf(plate5, *point, n_modes=8)
    H0 = frf.receptance_mm_per_N(np.array([0.0]))[0]
    assert H0.imag == 0.0
    assert H0.real == pytest.approx(1 / plate5.stiffness_N_per_mm(*point), rel=1e-10)


def test_more_modes_smaller_residual(plate10):
    few = point_frf(plate10, -10.0, -6.0, n_modes=3)
    many = point_frf(plate10, -10.0, -6.0, n_modes=12)
    assert many.residual_mm_per_N < few.residual_mm_per_N
    assert many.static_compliance_mm_per_N == pytest.approx(few.static_compliance_mm_per_N, rel=1e-10)


def test_rayleigh_damping_ratio_formula():
    f = np.array([100.0, 1000.0])
    w = 2 * math.pi * f
    assert np.allclose(rayleigh_damping_ratio(f, 1.0, 2e-5), 1 / (2 * w) + 2e-5 * w / 2)
    frf = point_frf(BeamStiffnessMap(), -125.0, -6.0, n_modes=2, damping="modal", damping_ratio=0.03)
    assert np.allclose(frf.damping_ratio, 0.03)


def test_resonance_peak_near_first_mode(plate10):
    frf = point_frf(plate10, -125.0, -6.0, n_modes=6, damping="modal", damping_ratio=0.01)
    f = np.linspace(500, 1000, 2001)
    peak = f[np.argmax(np.abs(frf.receptance_mm_per_N(f)))]
    assert peak == pytest.approx(frf.natural_frequency_Hz[0], rel=2e-3)


def test_bad_inputs():
    with pytest.raises(InvalidParameterError, match="needs an FE model"):
        modal_analysis(measured_map(), 3)
    with pytest.raises(InvalidParameterError, match="damping must be one of"):
        point_frf(BeamStiffnessMap(), -1.0, -1.0, damping="hysteretic")
    with pytest.raises(InvalidParameterError, match="n_modes"):
        modal_analysis(BeamStiffnessMap(), 0)


def test_sparse_modes_are_reproducible(plate10):
    # ARPACK starts from a fixed vector: the same model gives the same modes, bit for bit
    a, b = modal_analysis(plate10, 6), modal_analysis(plate10, 6)
    assert np.array_equal(a.natural_frequency_Hz, b.natural_frequency_Hz) and np.array_equal(a.shapes, b.shapes)


def test_beam_solve_uses_its_factorization():
    beam = BeamStiffnessMap()
    K, _ = beam.fe_matrices()
    rhs = np.arange(K.shape[0], dtype=float)
    assert np.allclose(K @ beam.solve(rhs), rhs, rtol=1e-10, atol=1e-9 * np.abs(rhs).max())


def test_damping_follows_the_wall_material():
    # the thesis wall keeps Rayleigh (today's outputs); a wall with fe_damping="modal" gets its material's
    # ratio on every mode, and an explicit damping= still wins
    thesis = PlateStiffnessMap(PlateModel(mesh_size_mm=25.0))
    modes = modal_analysis(thesis, 4)
    old = point_frf(thesis, -125.0, 0.0, modes=modes)
    assert np.allclose(old.damping_ratio, rayleigh_damping_ratio(modes.natural_frequency_Hz, 1.0, 2e-5))
    part = PlateStiffnessMap(PlateModel(wall=Wall(fe_damping="modal", damping_ratio=0.015), mesh_size_mm=25.0))
    new = point_frf(part, -125.0, 0.0, modes=modes)
    assert np.all(new.damping_ratio == 0.015)
    assert np.allclose(point_frf(part, -125.0, 0.0, modes=modes, damping="rayleigh").damping_ratio,
                       old.damping_ratio)
    assert np.all(point_frf(thesis, -125.0, 0.0, modes=modes, damping="modal").damping_ratio == 0.02)
