"""The whole chain on a user's part (issue 10 §5): fit -> part -> map -> FRF -> SLE -> controller.

Each step is checked against a calculation written here, not against the code it checks:

- fit: the part reads the coefficients ``thinwall fit --out`` wrote, unchanged;
- map: the calibrated modulus scale covers the generator's (1.0) within 3 sigma;
- FRF: for a single-mode FRF the frequency-domain SLE equals the steady periodic response of the
  mode under the same force history, found here by exact time stepping (matrix exponential with
  the force linear between samples) and the periodicity condition x(T) = x(0) -- a time-domain
  method, where the model uses the force's Fourier series;
- SLE benchmark: the part's synthetic table was made by the static model plus 5 um noise, so the
  static model's leave-one-out RMS error must be that noise (within 3x);
- controller: FCM holds its set-point, so the mean support force equals the target.
"""

from __future__ import annotations

import dataclasses
import json
import math
import shutil

import numpy as np
import pytest
from scipy.linalg import expm

from thinwall.cli import main


@pytest.fixture(scope="module")
def user_part(tmp_path_factory):
    """The pocketed_rib example copied to a user folder, its coefficients from `thinwall fit --out`."""
    import calibration_data
    from thinwall.parts import resolve_part

    folder = tmp_path_factory.mktemp("job4711")
    source = resolve_part("pocketed_rib").file.parent
    for item in source.iterdir():
        shutil.copy(item, folder / item.name)
    assert main(["fit", str(calibration_data.recordings_path() / "trials.csv"), "--out", str(folder / "fit")]) == 0
    text = (folder / "part.toml").read_text()
    assert "[process]" in text
    text = text.replace("[process]", '[process]\ncoefficients = "fit/coefficients.json"\ngroup = "4300"', 1)
    (folder / "part.toml").write_text(text)
    return folder / "part.toml"


def test_the_part_reads_the_fit_output_unchanged(user_part):
    from thinwall.parts import load_part

    fit = json.loads((user_part.parent / "fit" / "coefficients.json").read_text())
    group = next(g for g in fit["results"] if g["group"] == "4300")
    c = load_part(user_part).scenario().coefficients
    assert (c.ktc, c.kte) == (group["Ktc_N_per_mm2"], group["Kte_N_per_mm"])


def test_calibrated_map_recovers_the_generators_modulus(user_part, capsys):
    assert main(["stiffness", "--part", str(user_part), "--model", "calibrated", "--points", "-90,-30",
                 "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    cal = doc["calibration"]
    scale, sigma = cal["parameters"]["modulus_scale"], cal["standard_deviation"]["modulus_scale"]
    assert abs(scale - 1.0) < 3 * sigma  # scripts/make_example_part.py used the nominal modulus


def _steady_periodic_response(force_N, period_s, fn_Hz, zeta, k_N_per_mm):
    """x(t_n) of m x'' + c x' + k x = F(t), F linear between the samples, periodic in period_s. [mm]"""
    wn = 2 * math.pi * fn_Hz
    s = force_N.size
    h = period_s / s
    a = np.array([[0.0, 1.0], [-wn**2, -2 * zeta * wn]])
    b = np.array([0.0, wn**2 / k_N_per_mm])          # input F/m with m = k / wn^2 (static gain 1/k)
    # augmented exponential: state, force value and force slope over one step
    big = np.zeros((4, 4))
    big[:2, :2], big[:2, 2], big[2, 3] = a * h, b * h, 1.0
    e = expm(big)
    phi, g0, g1 = e[:2, :2], e[:2, 2], e[:2, 3]       # z+ = phi z + g0 F_n + g1 (F_{n+1} - F_n)
    f = np.append(force_N, force_N[0])
    drive = np.zeros(2)
    transfer = np.eye(2)
    for n in range(s):  # reference code: one step at a time, as a time integrator would
        drive = phi @ drive + g0 * f[n] + g1 * (f[n + 1] - f[n])
        transfer = phi @ transfer
    z = np.linalg.solve(np.eye(2) - transfer, drive)  # periodic: z(T) = z(0)
    xs = [z[0]]
    for n in range(s - 1):
        z = phi @ z + g0 * f[n] + g1 * (f[n + 1] - f[n])
        xs.append(z[0])
    return np.array(xs)


def test_frequency_sle_of_a_single_mode_is_the_time_domain_steady_state(user_part):
    from sle_models import frequency
    from sle_models._common import nominal_force_samples, resolve_discs
    from stiffness import ModalFRF
    from thinwall.parts import load_part
    from thinwall.pipelines.sle import sle_inputs_for_part
    from thinwall_base.units import RPM_TO_RAD_PER_S

    fn, zeta, k = 1400.0, 0.03, 1500.0
    mode = ModalFRF.single_mode(fn, zeta, k)
    case = dataclasses.replace(sle_inputs_for_part(load_part(user_part), x_mm=[-90.0], need_frf=False).case,
                               frf=mode)
    steps = 720
    support = 40.0
    pred = frequency(case, support, steps_per_tooth=steps)

    forces = nominal_force_samples(case, n_discs=resolve_discs(case, None), steps_per_tooth=steps)
    omega = case.cut.rpm * RPM_TO_RAD_PER_S
    period_s = (2 * math.pi / case.tool.flutes) / omega
    x = _steady_periodic_response(forces.over_period_N, period_s, fn, zeta, k)
    # the surface is generated when a flute passes: the deepest of the flutes' instants
    t_gen = np.mod(forces.generation_rad - forces.period_rad[0], 2 * math.pi / case.tool.flutes) / omega
    index = np.rint(t_gen / (period_s / steps)).astype(int) % steps
    expected = x[index].min() - support / k
    # linear-in-time forcing vs the trigonometric interpolation of the same samples: O(h^2) apart
    assert pred.sle_mm[0] == pytest.approx(expected, rel=0.01, abs=1e-5)


def test_the_static_model_explains_the_synthetic_table_to_its_noise(capsys):
    """On the shipped part (the coefficients the generator used; the user's fit above would change them)."""
    assert main(["sle", "benchmark", "--part", "pocketed_rib", "--models", "static,ours-shape", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    cov = {(c["model"], c["validation"]): c for c in doc["coverage"]}
    assert cov[("static", "leave-one-out")]["rms_mm"] < 3 * 0.005   # generator noise: 5 um RMS
    assert cov[("ours-shape", "leave-one-out")]["coverage"] >= 0.8    # its interval covers held-out forces


def test_fcm_holds_its_set_point_on_the_part(user_part, capsys, tmp_path):
    """On a 20 mm segment where k varies 1.7 %, after the start-up transient (the first three quarters of the
    pass), FCM's support force is the target (integral action: no steady error on a constant plant).
    The slow tail of the PI response is still 1 % off at 10 % of the pass; the last quarter is within 0.5 %."""
    import pandas as pd

    segment = tmp_path / "segment.csv"
    segment.write_text("x_mm,y_mm\n-75,-6\n-55,-6\n")
    series = tmp_path / "fcm.csv"
    assert main(["control", "--part", str(user_part), "--controller", "fcm", "--target-force", "100",
                 "--path", str(segment), "--csv", str(series), "--json"]) == 0
    record = json.loads(capsys.readouterr().out)["results"][0]
    frame = pd.read_csv(series)
    steady = frame[frame.time_s > 0.75 * frame.time_s.max()]
    assert steady.support_force_N.mean() == pytest.approx(100.0, rel=0.005)
    assert record["mean_sle_mm"] < record["unsupported_mean_sle_mm"]
