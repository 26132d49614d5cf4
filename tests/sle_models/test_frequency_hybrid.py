"""Frequency-domain and hybrid models (D.2 §2.2-2.3): static limit, equivalence, harmonic response."""

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from sle_models import predict_sle, scale_frf_to_stiffness
from sle_models.frequency import periodic_response_mm
from stiffness.frf import ModalFRF

X_FEW = np.array([-230.0, -130.0, -10.0])


def one_mode(f_Hz, zeta, k_N_per_mm, x=float("nan")):
    return ModalFRF(natural_frequency_Hz=[f_Hz], damping_ratio=[zeta], modal_compliance_mm_per_N=[1.0 / k_N_per_mm],
                    x_mm=x, y_mm=-6.0)


@pytest.fixture(scope="module")
def few(probe_case):
    return replace(probe_case, x_mm=X_FEW, measured_sle=None)


def rigid_frfs(case, residual_share=0.0):
    """FRFs whose modes are far above the harmonics (rigid dynamics), static limit = 1/k(x)."""
    k = case.stiffness.stiffness_N_per_mm(case.x_mm, case.y_mm)
    return tuple(ModalFRF(natural_frequency_Hz=[1e9], damping_ratio=[0.05],
                          modal_compliance_mm_per_N=[(1 - residual_share) / ki],
                          residual_mm_per_N=residual_share / ki) for ki in k)


@settings(deadline=None, max_examples=15)
@given(support=st.floats(0.0, 500.0), share=st.floats(0.0, 1.0))
@pytest.mark.parametrize("model", ["frequency", "hybrid"])
def test_static_limit_equals_the_static_model(few, model, support, share):
    """f_n -> infinity (rigid dynamics): H(f) = 1/k, and the response at t_m is (Fc(t_m) - Fs)/k."""
    case = replace(few, frf=rigid_frfs(few, share))
    dyn = predict_sle(model, case, support)
    stat = predict_sle("static", case, support)
    # The 1e9 Hz mode is not perfectly rigid: at the highest harmonic (180 x 233 Hz) it lags by
    # 2 zeta f/f_n = 4e-6 rad, an error of that order relative to the CUTTING deflection Fc/k. The SLE
    # (Fc - Fs)/k can be near zero (Fs ~ Fc), so the tolerance is 1e-5 of the cutting deflection
    # (a relative tolerance on the SLE failed at Fs = 70 N, where SLE = 3 % of Fc/k).
    np.testing.assert_allclose(dyn.sle_mm, stat.sle_mm, rtol=0, atol=1e-5 * np.max(stat.cutting_deflection_mm))
    np.testing.assert_allclose(dyn.cutting_force_N, stat.cutting_force_N, rtol=1e-12)


@settings(deadline=None, max_examples=15)
@given(support=st.floats(0.0, 500.0), fn=st.floats(150.0, 3000.0), zeta=st.floats(0.005, 0.3))
def test_frequency_equals_hybrid_when_the_frf_static_limit_is_the_measured_stiffness(few, support, fn, zeta):
    """Fs enters only the zero-frequency term: with H(0) = 1/k(x) both models coincide (D.2 Eq 8 vs Eq 10-11)."""
    k = few.stiffness.stiffness_N_per_mm(few.x_mm, few.y_mm)
    frfs = tuple(scale_frf_to_stiffness(one_mode(fn, zeta, 1000.0), ki) for ki in k)
    case = replace(few, frf=frfs)
    a, b = predict_sle("frequency", case, support), predict_sle("hybrid", case, support)
    np.testing.assert_allclose(a.sle_mm, b.sle_mm, rtol=1e-9, atol=1e-14)


def test_frequency_and_hybrid_differ_by_the_static_limit_of_the_frf(few):
    """An FRF twice as stiff statically as the map: the support term halves in the frequency model only."""
    k = few.stiffness.stiffness_N_per_mm(few.x_mm, few.y_mm)
    frfs = tuple(one_mode(800.0, 0.05, 2.0 * ki) for ki in k)
    case = replace(few, frf=frfs)
    a, b = predict_sle("frequency", case, 200.0), predict_sle("hybrid", case, 200.0)
    np.testing.assert_allclose(a.cutting_deflection_mm, b.cutting_deflection_mm)
    np.testing.assert_allclose(a.support_deflection_mm, 200.0 / (2 * k), rtol=1e-9)
    np.testing.assert_allclose(b.support_deflection_mm, 200.0 / k, rtol=1e-12)


def test_harmonic_response_of_a_cosine_force():
    """F(t) = F0 + F1 cos(w t): x(t) = H(0) F0 + |H(w)| F1 cos(w t + arg H(w)), exact at any t."""
    period = 1.0 / 233.3
    n = 64
    t = np.arange(n) * period / n
    force = 10.0 + 50.0 * np.cos(2 * math.pi * t / period)
    frf = one_mode(300.0, 0.03, 2000.0)
    freqs = np.arange(n // 2 + 1) / period
    H = frf.receptance_mm_per_N(freqs)[None, :]
    times = np.array([0.0, 0.37 * period])
    got = periodic_response_mm(force, H, times, period)
    h1 = frf.receptance_mm_per_N(1.0 / period)
    expected = 10.0 * frf.static_compliance_mm_per_N + 50.0 * np.abs(h1) * np.cos(
        2 * math.pi * times / period + np.angle(h1))
    np.testing.assert_allclose(got[0], expected, rtol=1e-12)


def test_a_mode_on_a_harmonic_amplifies_that_harmonic_by_one_over_two_zeta():
    """F(t) = F0 + F1 cos(w_n t) on a one-mode FRF tuned to w_n: the static term is F0/k and the
    harmonic comes out amplified by 1/(2 zeta) and a quarter period late (x1 = F1/(2 zeta k) sin(w_n t))."""
    period = 1.0 / 233.3
    n = 64
    t = np.arange(n) * period / n
    zeta, k = 0.01, 2000.0
    force = 10.0 + 50.0 * np.cos(2 * math.pi * t / period)
    frf = one_mode(1.0 / period, zeta, k)
    H = frf.receptance_mm_per_N(np.arange(n // 2 + 1) / period)[None, :]
    got = periodic_response_mm(force, H, t, period)[0]
    expected = 10.0 / k + 50.0 / (2 * zeta * k) * np.sin(2 * math.pi * t / period)
    np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-15)


@settings(deadline=None, max_examples=15)
@given(shift=st.integers(1, 359), fn=st.floats(150.0, 3000.0), zeta=st.floats(0.005, 0.3))
def test_shifting_the_force_history_shifts_the_response(few, shift, fn, zeta):
    """The response to a periodic force is periodic: a force history delayed by m samples gives the
    response delayed by m samples, and a whole tooth period leaves it unchanged (within rounding)."""
    from sle_models._common import nominal_force_samples

    forces = nominal_force_samples(few, n_discs=100, steps_per_tooth=360).over_period_N
    n = forces.size
    period = 2 * math.pi / few.tool.flutes / (few.cut.rpm * 2 * math.pi / 60.0)
    t = np.arange(n) * period / n
    H = one_mode(fn, zeta, 3000.0).receptance_mm_per_N(np.arange(n // 2 + 1) / period)[None, :]
    base = periodic_response_mm(forces, H, t, period)[0]
    delayed = periodic_response_mm(np.roll(forces, shift), H, t, period)[0]
    scale = np.max(np.abs(base))
    np.testing.assert_allclose(delayed, np.roll(base, shift), rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(periodic_response_mm(forces, H, t + period, period)[0], base, rtol=0,
                               atol=1e-12 * scale)


def test_modal_parameters_are_reported(few):
    frfs = tuple(one_mode(800.0, 0.05, 3000.0, x) for x in few.x_mm)
    pred = predict_sle("frequency", replace(few, frf=frfs), 0.0)
    modes = pred.info["frf_modes"]
    assert len(modes) == X_FEW.size
    assert modes[0]["natural_frequency_Hz"] == [800.0] and modes[0]["damping_ratio"] == [0.05]
    assert modes[0]["static_stiffness_N_per_mm"] == pytest.approx(3000.0)
