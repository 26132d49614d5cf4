"""The simulation as an SLE model of the registry (sle_models.simulated): the frequency model on a stable
cut, the static model on a rigid wall, and the constant-force superposition it rests on."""

import numpy as np
import pytest

from .conftest import with_cut
from simulation import ModalWall, SupportHead, simulate_pass
from sle_models import SLECase, predict_sle
from stiffness.frf import ModalFRF
from thinwall_base.errors import InvalidParameterError

#: one stable mode (800 Hz, 3 %, 2500 N/mm at the cut) and a second one above the default 4 kHz cut-off
TWO = ModalFRF(natural_frequency_Hz=[800.0, 6000.0], damping_ratio=[0.03, 0.05],
               modal_compliance_mm_per_N=[1 / 2500.0, 1 / 40000.0])


@pytest.fixture(scope="module")
def shallow_case(thesis_scenario):
    """A stable 1 mm cut (the one of test_simulation's steady-state checks), two positions, one FRF."""
    sc = with_cut(thesis_scenario, axial_depth_mm=1.0)
    return SLECase(scenario=sc, x_mm=[-100.0, -50.0], frf=TWO, y_mm=-0.5)


def test_a_stable_cut_gives_the_frequency_model_within_1_um(shallow_case, monkeypatch):
    # the 6 kHz mode enters quasi-statically (module doc); the frequency model takes it dynamically: both are
    # 1/16 of the compliance, far above the 233 Hz tooth frequency, so they differ by far less than 1 um
    monkeypatch.setenv("THINWALL_CACHE_DIR", "off")
    sim = predict_sle("simulation", shallow_case, 0.0)
    freq = predict_sle("frequency", shallow_case, 0.0)
    assert not any(sim.info["chatter"])
    assert sim.info["quasi_static_share"][0] == pytest.approx((1 / 40000) / (1 / 2500 + 1 / 40000))
    np.testing.assert_allclose(sim.sle_mm, freq.sle_mm, atol=1e-3)   # issue 19 §2: within 1 um (here 0.5 um)
    assert abs(sim.sle_mm[0]) > 2e-3                      # the comparison is not between two zeros (3 um)


def test_the_support_force_shifts_the_surface_by_its_static_deflection(shallow_case):
    # the model's superposition (module doc) against the simulation of a very soft head pushing Fs at the
    # cutting point: a 1 N/mm head on a 2500 N/mm mode changes the dynamics by 0.04 %, i.e. < 0.1 um here
    fs = 150.0
    pred = predict_sle("simulation", shallow_case, fs)
    frf = ModalFRF(natural_frequency_Hz=[800.0], damping_ratio=[0.03], modal_compliance_mm_per_N=[1 / 2500.0])
    one = predict_sle("simulation", SLECase(scenario=shallow_case.scenario, x_mm=[-100.0], frf=frf, y_mm=-0.5), fs)
    wall = ModalWall.from_modes([800.0], [0.03], [2500.0])
    steps = one.info["steps_per_tooth"][0]
    r = simulate_pass(shallow_case.scenario, wall, x_start_mm=-100.0, x_stop_mm=-100.0 - 80 * 0.107,
                      head=SupportHead(stiffness_N_per_mm=1.0, preload_N=fs, height_mm=-0.5),
                      steps_per_tooth=steps, reference_y_mm=-0.5)
    assert np.all(r.in_contact)
    assert one.sle_mm[0] == pytest.approx(r.settled_sle(-0.5), abs=2e-4)
    assert one.sle_mm[0] < -0.04                          # the push dominates: Fs / k = 0.06 mm
    np.testing.assert_allclose(pred.support_deflection_mm, fs * (1 / 2500 + 1 / 40000))


def test_a_wall_without_modes_below_the_cutoff_is_the_static_model(shallow_case):
    stiff = ModalFRF(natural_frequency_Hz=[9000.0], damping_ratio=[0.05], modal_compliance_mm_per_N=[1 / 5000.0])
    from stiffness import measured_map

    case = SLECase(scenario=shallow_case.scenario, x_mm=shallow_case.x_mm, frf=stiff, y_mm=-0.5,
                   stiffness=measured_map(x_mm=[-250.0, -125.0, 0.0], stiffness_N_per_mm=[5000.0] * 3))
    sim = predict_sle("simulation", case, 40.0)
    np.testing.assert_allclose(sim.sle_mm, predict_sle("static", case, 40.0).sle_mm, rtol=1e-9)
    assert sim.info["steps_per_tooth"] == []              # nothing was simulated


def test_bad_options_are_refused_by_name(shallow_case):
    with pytest.raises(InvalidParameterError, match="teeth must be an integer >= 4"):
        predict_sle("simulation", shallow_case, 0.0, options={"teeth": 3})
    with pytest.raises(InvalidParameterError, match="max_mode_Hz must be a number > 0"):
        predict_sle("simulation", shallow_case, 0.0, options={"max_mode_Hz": -1.0})
    overdamped = ModalFRF(natural_frequency_Hz=[800.0], damping_ratio=[1.2], modal_compliance_mm_per_N=[1e-3])
    from dataclasses import replace

    with pytest.raises(InvalidParameterError, match="damping >= 1"):
        predict_sle("simulation", replace(shallow_case, frf=overdamped), 0.0)
