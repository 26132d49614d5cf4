"""Bad input: one clear error naming what is wrong, before any computation."""

from dataclasses import replace

import numpy as np
import pandas as pd
import pytest

from forcecoef.model import Cut
from forcecoef.scenario import Scenario
from sle_models import MeasuredSLE, SLECase, epm, predict_sle, register_sle_model, static
from thinwall_base.errors import InvalidParameterError, OutOfDomainError, UnknownModelError


@pytest.mark.parametrize("x", [[10.0], [-250.5], [np.nan]])
def test_positions_outside_the_wall(probe_case, x):
    with pytest.raises(OutOfDomainError):
        replace(probe_case, x_mm=x)


def test_position_outside_names_the_point(probe_case):
    with pytest.raises(OutOfDomainError, match=r"point \(x=10, y=-6\) mm lies outside the wall"):
        static(SLECase(scenario=probe_case.scenario, x_mm=[10.0], stiffness=probe_case.stiffness))


def test_height_outside_the_cut(probe_case):
    with pytest.raises(OutOfDomainError, match=r"y_mm = -12 mm is outside the cut: an axial depth of 10 mm machines"):
        predict_sle("static", replace(probe_case, y_mm=-12.0), 0.0)


@pytest.mark.parametrize("force", [-1.0, np.inf, np.nan])
def test_bad_support_force(probe_case, force):
    with pytest.raises(InvalidParameterError, match="support_force_N must be"):
        predict_sle("epm", probe_case, force)


def test_support_profile_of_the_wrong_length(probe_case):
    with pytest.raises(InvalidParameterError, match=r"one value per position \(12\), got 3"):
        predict_sle("static", probe_case, [0.0, 1.0, 2.0])


def test_up_milling_is_refused(probe_case):
    case = replace(probe_case, scenario=replace(probe_case.scenario, cut=replace(probe_case.cut, milling="up")))
    with pytest.raises(InvalidParameterError, match="implemented for down milling"):
        predict_sle("epm", case, 0.0)


def test_missing_stiffness_when_calling_a_model_directly(probe_case):
    with pytest.raises(InvalidParameterError, match="model 'epm' requires stiffness"):
        epm(replace(probe_case, x_mm=[-10.0], stiffness=None))


def test_missing_inputs_through_the_dispatcher(probe_case):
    with pytest.raises(InvalidParameterError, match=r"model 'hybrid' requires frf: the wall's FRF"):
        predict_sle("hybrid", probe_case, 0.0)
    with pytest.raises(InvalidParameterError, match=r"model 'npm' requires measured_sle"):
        predict_sle("npm", replace(probe_case, measured_sle=None), 0.0)
    with pytest.raises(InvalidParameterError, match=r"model 'epm' requires stiffness"):
        predict_sle("epm", replace(probe_case, stiffness=None), 0.0)


def test_unknown_model_name(probe_case):
    with pytest.raises(UnknownModelError, match="known models: static, frequency, hybrid, epm, npm, npm-m"):
        predict_sle("Static", probe_case, 0.0)


def test_bad_options(probe_case):
    with pytest.raises(InvalidParameterError, match="generating_force must be one of 'generation', 'peak'"):
        predict_sle("epm", probe_case, 0.0, options={"generating_force": "mean"})
    with pytest.raises(InvalidParameterError, match="cutting_force must be one of"):
        predict_sle("npm", probe_case, 0.0, options={"cutting_force": "measured"})
    with pytest.raises(InvalidParameterError, match="steps_per_tooth must be an integer >= 8"):
        predict_sle("static", probe_case, 0.0, options={"steps_per_tooth": 4})


def test_frf_count_must_match_the_positions(probe_case):
    from stiffness.frf import ModalFRF

    frf = ModalFRF(natural_frequency_Hz=[800.0], damping_ratio=[0.05], modal_compliance_mm_per_N=[1e-4])
    with pytest.raises(InvalidParameterError, match=r"one FRF per position expected \(12\), got 2"):
        replace(probe_case, frf=(frf, frf))


def test_measured_table_needs_its_columns():
    with pytest.raises(InvalidParameterError, match="lacks column"):
        MeasuredSLE.from_frame(pd.DataFrame({"x_mm": [-10.0], "sle_mm": [0.1]}))
    with pytest.raises(InvalidParameterError, match="support_force_N must be >= 0 N"):
        MeasuredSLE(x_mm=[-10.0], support_force_N=[-5.0], sle_mm=[0.1])


def test_case_type_checks(probe_case):
    with pytest.raises(InvalidParameterError, match="cut must be a forcecoef.model.Cut"):
        Scenario(probe_case.tool, {"feed": 0.1}, probe_case.coefficients)
    with pytest.raises(InvalidParameterError, match="SLECase.scenario must be a forcecoef.scenario.Scenario"):
        SLECase(scenario=(probe_case.tool, probe_case.cut, probe_case.coefficients), x_mm=[-10.0])
    with pytest.raises(InvalidParameterError, match="exceeds the tool diameter"):
        replace(probe_case.scenario, cut=Cut(feed_mm_per_tooth=0.1, axial_depth_mm=10, radial_depth_mm=25, rpm=7000))


def test_models_take_the_case_first(probe_case):
    with pytest.raises(InvalidParameterError, match="must take \\(case, support_force_N, \\*, options...\\)"):
        register_sle_model("old-style-test")(lambda *, tool, cut, support_force_N=0.0: None)
