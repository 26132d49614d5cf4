"""The closed loop along a path: plant identities, limits, contact, and the solver against a plain loop."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from controllers.forcetable import build_force_table
from controllers.loop import ControllerConfig, SimulationSettings, simulate_pass
from controllers.pid import DiscretePID, PIDGains, PIDState, pid_output
from controllers.position_error import PositionErrorProfile, position_error_case
from controllers.process import Process, face_process
from controllers.registry import default_gains
from sle_models.coupling import solve_deflected_depth
from stiffness import build_map
from stiffness.paths import polyline_path, straight_path
from thinwall_base.errors import InvalidParameterError, UnknownModelError


@pytest.fixture(scope="module")
def process():
    return face_process()


@pytest.fixture(scope="module")
def measured():
    return build_map("measured")


@pytest.fixture(scope="module")
def separable():
    return build_map("separable")


def short(length_mm):
    return straight_path(x_end_mm=-250.0 + length_mm)


CASE1 = PositionErrorProfile(name="case1", s_mm=np.array([0.0]), error_mm=np.array([-0.1161]),
                             reconstructed=False, source="thesis §4.3.3 (hard-coded for the test)")


def sequential_reference(process, stiffness, path, error, controller, table, period_s=0.01):
    """A plain closed loop: period by period, the algebraic loop solved by Newton on the exact plant."""
    sim = simulate_pass(process, stiffness, path, position_error=error, force_table=table,
                        controller=ControllerConfig(controller=controller))
    d0 = process.nominal_depth_mm
    gains = default_gains(controller)
    pid = DiscretePID(gains=gains, period_s=period_s)
    state = PIDState()
    pushes = []
    for p in range(sim.period_time_s.size):
        idx = np.flatnonzero(sim.period_index == p)
        phi = process.spindle_rad_per_s * sim.time_s[idx]
        k = sim.stiffness_N_per_mm[idx]
        delta = sim.position_error_mm[idx]

        def measure(u):
            sol = solve_deflected_depth(lambda d: table.force_N(phi, d), d0, k * u, k, delta, tol_mm=1e-12)
            if controller == "fmm":
                return float(np.mean(k * u - sol.cutting_force_N))
            return float(np.mean(d0 - sol.depth_mm))

        u = pushes[-1] if pushes else 0.0
        for _ in range(50):
            h = 1e-7
            slope = (measure(u + h) - measure(u - h)) / (2 * h)
            offset = measure(u) - slope * u
            new, _e, new_state = pid_output(pid, state, setpoint=0.0, offset=offset, slope=slope, lower=0.0,
                                            upper=math.inf)
            if abs(new - u) < 1e-13:
                break
            u = new
        state = new_state
        pushes.append(new)
    return sim, np.array(pushes)


@pytest.mark.parametrize("controller", ["fmm", "tcm"])
def test_waveform_relaxation_equals_a_plain_sequential_loop(process, measured, controller):
    # the pass solver (linearise, run the controller, solve the plant for all samples, repeat) must
    # give the closed loop that a period-by-period simulation gives (same force table, same PID)
    table = build_force_table(process.scenario, depth_kind="axial",
                              component="Fz", depth_range_mm=(1.4, 2.6), angle_step_deg=0.5, disc_height_mm=0.025)
    sim, reference = sequential_reference(process, measured, short(3.0), CASE1, controller, table)
    assert sim.converged
    # tolerance: both solve the plant to <= 1e-7 mm (solve_deflected_depth's tolerance)
    np.testing.assert_allclose(sim.period_push_mm, reference, rtol=0, atol=2e-7)


def test_table_and_direct_force_model_give_the_same_loop(process, measured):
    # the force table interpolates cutting_forces in angle only (0.5 deg): the loop must not notice
    path = short(3.0)
    config = ControllerConfig(controller="tcm")
    a = simulate_pass(process, measured, path, position_error=CASE1, controller=config)
    b = simulate_pass(process, measured, path, position_error=CASE1, controller=config,
                      settings=SimulationSettings(force_evaluation="direct"))
    # 1e-5 mm: force differences of ~0.01 N from the two disc grids, over k ~ 2000 N/mm
    np.testing.assert_allclose(a.period_push_mm, b.period_push_mm, atol=1e-5)
    assert abs(a.summary()["mean_sle_mm"] - b.summary()["mean_sle_mm"]) < 1e-5


def test_every_sample_satisfies_the_plant_equations(process, measured):
    r = simulate_pass(process, measured, short(20.0), position_error=CASE1, controller=ControllerConfig(controller="tcm"))
    k, fs, fc, delta = r.stiffness_N_per_mm, r.support_force_N, r.cutting_force_N, r.position_error_mm
    np.testing.assert_allclose(fs, k * r.push_mm, rtol=1e-12)                      # Fs = k dz
    # SLE = (Fc - Fs)/k - delta_pe (DESIGN.md), within the depth solver's tolerance (1e-7 mm)
    np.testing.assert_allclose(r.sle_mm, (fc - fs) / k - delta, atol=2e-7)
    np.testing.assert_allclose(r.depth_mm, process.nominal_depth_mm - r.sle_mm, atol=1e-12)
    for p in np.unique(r.period_index):                                             # zero-order hold
        assert np.ptp(r.push_mm[r.period_index == p]) == 0.0


def test_the_tool_moves_at_the_feed_speed(process, measured):
    path = short(20.0)
    r = simulate_pass(process, measured, path)
    speed = 0.2 * 3 * 4300 / 60.0   # c N n / 60, Table 4.2 [mm/s]
    assert r.s_mm[-1] == pytest.approx(path.length_mm, abs=speed * (r.time_s[1] - r.time_s[0]))
    np.testing.assert_allclose(r.s_mm, speed * r.time_s)
    assert r.period_time_s.size == math.floor(r.time_s[-1] / 0.01 + 1e-9) + 1


def test_an_infinitely_stiff_wall_leaves_only_the_position_error(process, measured):
    # analytical limit k -> inf: the wall does not deflect under the cutting force, so unsupported and
    # FMM (Fw -> 0 with a negligible push) leave SLE = -delta_pe; TCM nulls the SLE with a push equal to
    # the position error, dz = -delta_pe (the thesis's plant pushes the wall by dz whatever k is)
    rigid = measured.scaled(1e5)
    path = short(10.0)
    none = simulate_pass(process, rigid, path, position_error=CASE1).summary()
    fmm = simulate_pass(process, rigid, path, position_error=CASE1, controller=ControllerConfig(controller="fmm")).summary()
    assert none["mean_sle_mm"] == pytest.approx(0.1161, abs=1e-6)
    assert fmm["mean_sle_mm"] == pytest.approx(0.1161, abs=1e-6)
    tcm = simulate_pass(process, rigid, path, position_error=CASE1, controller=ControllerConfig(controller="tcm"))
    settled = tcm.time_s > 0.2   # 20 periods: the error has decayed by 0.68^20 ~ 5e-4 of the step
    np.testing.assert_allclose(tcm.push_mm[settled], 0.1161, atol=1e-4)


@settings(deadline=None, max_examples=12)
@given(vertices=st.lists(st.tuples(st.floats(-240.0, -10.0), st.floats(-90.0, 0.0)), min_size=2, max_size=4,
                         unique=True),
       error=st.floats(-0.3, 0.05), limit=st.floats(20.0, 600.0),
       controller=st.sampled_from(["tcm", "tcm-ff", "planner", "fcm"]))
def test_safe_mode_never_exceeds_its_force_limit(process, separable, vertices, error, limit, controller):
    pts = np.asarray(vertices)
    if np.any(np.hypot(*np.diff(pts, axis=0).T) < 1.0):
        return  # degenerate segment
    path = polyline_path("random", pts, spacing_mm=0.5)
    if path.length_mm > 40.0:   # keep the example short: the first 40 mm
        keep = path.s_mm <= 40.0
        path = polyline_path("random", np.column_stack([path.x_mm[keep], path.y_mm[keep]])[::10], 0.5) \
            if keep.sum() >= 20 else path
    profile = PositionErrorProfile(name="random", s_mm=np.array([0.0, 20.0]), error_mm=np.array([error, error / 2]),
                                   reconstructed=False, source="test")
    config = ControllerConfig(controller=controller, force_limit_N=limit,
                              target_force_N=2 * limit if controller == "fcm" else None)
    r = simulate_pass(process, separable, path, position_error=profile, controller=config)
    assert np.max(r.support_force_N) <= limit
    assert np.min(r.support_force_N) >= 0.0


def test_anti_windup_recovers_within_a_few_periods_after_the_limit_is_released(process, measured):
    # TCM, 150 N limit: a deep position error (-0.3 mm) asks for ~700 N for the first 6 mm (the push
    # sits at the limit), then a small one (-0.01 mm) asks for ~70 N (the limit is released)
    step = PositionErrorProfile(name="step", s_mm=np.array([0.0, 6.0, 6.001, 30.0]),
                                error_mm=np.array([-0.3, -0.3, -0.01, -0.01]), reconstructed=False, source="test")
    path = short(12.0)
    speed = process.feed_speed_mm_per_s
    release = 6.0 / speed

    def periods_to_settle(anti_windup):
        r = simulate_pass(process, measured, path, position_error=step,
                          controller=ControllerConfig(controller="tcm", force_limit_N=150.0),
                          settings=SimulationSettings(anti_windup=anti_windup))
        assert np.max(r.support_force_N) <= 150.0
        saturated = np.isclose(r.period_push_mm, r.period_upper_mm)
        assert saturated[(r.period_time_s > 0.03) & (r.period_time_s < release - 0.01)].all()
        after = r.period_time_s >= release
        sle = np.array([np.mean(r.sle_mm[r.period_index == p]) for p in np.flatnonzero(after)])
        settled = np.abs(sle) < 0.02 * 0.29       # 2 % of the error step
        last_bad = np.flatnonzero(~settled)
        return 0 if last_bad.size == 0 else int(last_bad[-1]) + 1

    with_aw = periods_to_settle(True)
    without = periods_to_settle(False)
    assert with_aw <= 12, f"anti-windup settles within ~0.1 s + a period after the release, took {with_aw}"
    assert without > with_aw + 5, "the wound-up integrator must be visibly slower (else the test cannot fail)"


def test_contact_loss_is_reported_not_raised():
    # positive helix (Table 3.5): Fz < 0 pulls the wall off the support. FMM wants a negative push,
    # the caster cannot pull: the support force reaches 0 and the cutting force never presses the wall
    from forcecoef.scenario import load_scenario

    s = load_scenario("scenario_face_positive_helix")
    positive = Process(scenario=s, operation="face")
    r = simulate_pass(positive, build_map("measured"), short(10.0), controller=ControllerConfig(controller="fmm"))
    assert r.contact.contact_lost
    support = r.contact.event("support_force_zero")
    cutting = r.contact.event("cutting_force_zero")
    assert support is not None and cutting is not None
    assert support.first_time_s == pytest.approx(0.0) and support.first_x_mm == pytest.approx(-250.0)
    assert support.fraction > 0.9
    unsupported = simulate_pass(positive, build_map("measured"), short(10.0))
    assert not unsupported.contact.contact_lost      # no support, nothing to lose


def test_full_slot_with_the_negative_helix_keeps_contact(process, measured):
    r = simulate_pass(process, measured, short(10.0), controller=ControllerConfig(controller="fmm"))
    assert not r.contact.contact_lost and r.contact.events == ()


def test_fcm_holds_its_target_force(process, measured):
    config = ControllerConfig(controller="fcm", target_force_N=200.0)
    r = simulate_pass(process, measured, short(20.0), controller=config)
    settled = r.time_s > 0.15
    # near the wall's end k rises ~36 N/mm per mm (1550 N/mm per s at the feed): a ramp the PI loop
    # follows with a lag error ~ (dk/dt / k) F / (Ki k) ~ 2 % of the target (the thesis measured 2.5 %
    # tracking error with its real FCM, §5.2.1.1)
    np.testing.assert_allclose(r.support_force_N[settled], 200.0, rtol=2.5e-2)
    # mid-wall the stiffness is flat (parabola vertex at X -125): no ramp, the force is held tightly
    mid = simulate_pass(process, measured, straight_path(x_start_mm=-135.0, x_end_mm=-115.0), controller=config)
    np.testing.assert_allclose(mid.support_force_N[mid.time_s > 0.15], 200.0, rtol=2e-3)


@settings(deadline=None, max_examples=8)
@given(low=st.floats(0.0, 300.0), extra=st.floats(20.0, 300.0))
def test_more_support_force_leaves_less_material(process, measured, low, extra):
    path = short(8.0)

    def sle(force):
        return simulate_pass(process, measured, path, controller=ControllerConfig(
            controller="fcm", target_force_N=force)).summary()["mean_sle_mm"]

    assert sle(low + extra) < sle(low)


def test_wrong_sign_gains_are_rejected_with_the_reason(process, measured):
    with pytest.raises(InvalidParameterError, match=r"tcm: .*wrong sign for the plant.*removes material.*"
                       r"positive feedback"):
        simulate_pass(process, measured, short(2.0),
                      controller=ControllerConfig(controller="tcm", gains=PIDGains(kp=0.192, ki=38.3)))
    with pytest.raises(InvalidParameterError, match="fmm: .*wrong sign"):
        simulate_pass(process, measured, short(2.0),
                      controller=ControllerConfig(controller="fmm", gains=PIDGains(kp=-1e-4, ki=-2e-2)))
    with pytest.raises(InvalidParameterError, match="no feedback loop"):
        simulate_pass(process, measured, short(2.0),
                      controller=ControllerConfig(controller="planner", gains=PIDGains(kp=1.0, ki=1.0)))


@pytest.mark.parametrize("kwargs, match", [
    ({"controller": "pid"}, "unknown controller 'pid'; known controllers: none, fcm, fmm, tcm"),
    ({"force_limit_N": 0.0}, "force_limit_N must be > 0 N"),
    ({"force_limit_N": -350.0}, "force_limit_N must be > 0 N"),
    ({"position_error_estimate": "guess"}, "position_error_estimate must be one of exact, mean, none"),
    ({"min_push_mm": -0.1}, "cannot pull"),
])
def test_bad_controller_config_is_rejected(kwargs, match):
    with pytest.raises((InvalidParameterError, UnknownModelError), match=match):
        ControllerConfig(**kwargs)


@pytest.mark.parametrize("kwargs, match", [
    ({"period_s": 0.0}, "period_s must be > 0 s"),
    ({"period_s": -0.01}, "period_s must be > 0 s"),
    ({"feedback_delay_periods": 2}, "0 or 1"),
    ({"measurement": "median"}, "measurement must be one of mean, instant"),
])
def test_bad_settings_are_rejected(kwargs, match):
    with pytest.raises(InvalidParameterError, match=match):
        SimulationSettings(**kwargs)


def test_reconstructed_case_is_labelled_in_the_result(process, measured):
    r = simulate_pass(process, measured, short(2.0), position_error=position_error_case(2))
    assert "RECONSTRUCTED" in r.position_error
    assert any("RECONSTRUCTED" in note for note in r.notes)


def test_pass_step_on_a_uniform_wall_is_the_design_step(process):
    """FCM measures Fs = k dz: on a wall of uniform stiffness the pass's plant is the design's static
    gain k, so the step read off the simulated pass (0 N -> set-point) is the design step response."""
    from stiffness import measured_map

    uniform = measured_map(x_mm=[-250.0, -125.0, 0.0], stiffness_N_per_mm=[3000.0] * 3)
    r = simulate_pass(process, uniform, short(60.0), controller=ControllerConfig(controller="fcm"))
    assert r.pass_step is not None and r.pass_step.initial == 0.0 and r.pass_step.final == 120.0
    assert r.pass_step.rise_time_s == pytest.approx(r.step.rise_time_s, abs=1e-12)
    assert r.pass_step.settling_time_s == pytest.approx(r.step.settling_time_s, abs=1e-12)
    np.testing.assert_allclose(r.period_measured, r.period_push_mm * 3000.0, rtol=1e-12)


def test_pass_step_is_undefined_without_feedback(process, measured):
    for name in ("none", "planner"):
        r = simulate_pass(process, measured, short(5.0), controller=ControllerConfig(controller=name))
        s = r.summary()
        assert r.pass_step is None and s["pass_rise_time_s"] is None and s["pass_settling_time_s"] is None
        assert np.all(np.isnan(r.period_measured))


@pytest.mark.parametrize("controller", ["fmm", "tcm"])
def test_pass_step_starts_from_the_unpushed_signal(process, measured, controller):
    """The step of the pass runs from the signal the first period would measure without push to 0."""
    r = simulate_pass(process, measured, short(40.0), position_error=CASE1,
                      controller=ControllerConfig(controller=controller))
    unsupported = simulate_pass(process, measured, short(40.0), position_error=CASE1,
                                controller=ControllerConfig(controller="none"))
    first = unsupported.period_index == 0
    if controller == "tcm":    # thickness error: the period-mean SLE of the unsupported wall
        expected = float(np.mean(unsupported.sle_mm[first]))
    else:                      # total force Fs - Fc with Fs = 0
        expected = float(np.mean(-unsupported.cutting_force_N[first]))
    assert r.pass_step.initial == pytest.approx(expected, rel=1e-6)
    assert r.pass_step.final == 0.0
    assert 0 < r.pass_step.rise_time_s <= r.pass_step.settling_time_s < r.time_s[-1]
