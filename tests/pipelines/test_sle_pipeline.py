"""thinwall.pipelines.sle: a part's SLE inputs, predictions and benchmark (issue 10 §2)."""

import shutil
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest

from sle_models import predict_sle
from sle_models.benchmark import run_benchmark
from sle_models.thesis import thesis_case
from thinwall.parts import load_part, resolve_part, shipped_part_file
from thinwall.pipelines.sle import (benchmark_part, predict_for_part, sle_inputs_for_part, sweep_for_part)
from thinwall_base.errors import InputFileError, InvalidParameterError


@pytest.fixture(scope="module")
def rib():
    return sle_inputs_for_part(resolve_part("pocketed_rib"))


def _copy_part(tmp_path, edit_toml=None, edit_sle=None):
    src = shipped_part_file("pocketed_rib").parent
    dst = tmp_path / "rib"
    shutil.copytree(src, dst)
    toml = dst / "part.toml"
    if edit_toml:
        toml.write_text(edit_toml(toml.read_text()))
    if edit_sle:
        frame = pd.read_csv(dst / "sle.csv", comment="#")
        edit_sle(frame).to_csv(dst / "sle.csv", index=False)
    return load_part(toml)


def test_thesis_part_gives_todays_numbers():
    """The thesis part must reproduce `thinwall sle benchmark` exactly (no tolerance: same inputs)."""
    result, inputs = benchmark_part("thesis", intervals=False)
    today = run_benchmark(thesis_case())
    pd.testing.assert_frame_equal(result.scores, today.scores)
    pred, _ = predict_for_part(inputs, "epm", 120.0, intervals=False)
    np.testing.assert_array_equal(pred.sle_mm, predict_sle("epm", thesis_case(), 120.0).sle_mm)


def test_part_uses_its_calibrated_map_its_line_and_its_measurements(rib):
    part = rib.part
    assert rib.case.stiffness.name == "calibrated"
    assert rib.case.y_mm == part.process.probe_y_mm
    table = part.measured_sle()
    np.testing.assert_array_equal(rib.case.x_mm, np.unique(table.x_mm))
    assert rib.case.measured_sle.x_mm.size == len(table)
    assert rib.case.wall.clamped == ("bottom", "left")


def test_measured_frfs_keep_their_own_static_limit(rib):
    """At a tapped position the FRF is that tap's modal fit, H(0) = sum of modal compliances + residual,
    not 1/k of the map (issue 9 §3)."""
    import stiffness

    part = rib.part
    taps = part.frf_measurements()
    checked = 0
    for tap in taps:
        j = np.flatnonzero(np.isclose(rib.case.x_mm, tap.x_mm))
        if j.size == 0:
            continue
        checked += 1
        fit = stiffness.fit_modal(tap.frf).modes
        h0_fit = fit.modal_compliance_mm_per_N.sum() + fit.residual_mm_per_N
        frf = rib.case.frf[j[0]]
        h0 = frf.modal_compliance_mm_per_N.sum() + frf.residual_mm_per_N
        assert h0 == pytest.approx(h0_fit, rel=1e-9)
        k_map = rib.case.stiffness.stiffness_N_per_mm([tap.x_mm], rib.case.y_mm)[0]
        assert abs(h0 * k_map - 1) > 1e-3  # its own, not forced to the map
    assert checked >= 2


def test_without_frfs_the_fe_modes_carry_the_parts_damping(tmp_path):
    part = _copy_part(tmp_path, edit_toml=lambda t: t.replace('frf = "taptests.csv"', "")
                      .replace("damping_ratio = 0.02", "damping_ratio = 0.035"))
    inputs = sle_inputs_for_part(part)
    for frf in inputs.case.frf:
        np.testing.assert_allclose(frf.damping_ratio, 0.035)
    assert any("FE plate modes" in n for n in inputs.notes)


def test_ours_shape_recovers_the_synthetic_parts_generating_force(rib):
    """pocketed_rib's SLE is the static model (generation force, plate stiffness) + 5 um noise
    (scripts/make_example_part.py), so ours-shape must find alpha = that force and beta = 1.
    Tolerance: 3 sigma of the LS estimate plus 2 % for the calibrated map against the true plate."""
    from sle_models.ours import identify_ours_shape

    theta, inv, s2, _ = identify_ours_shape(rib.case)
    sigma = np.sqrt(s2 * np.diag(inv))
    generation = predict_sle("static", rib.case, 0.0).cutting_force_N[0]
    assert abs(theta[0] - generation) <= 3 * sigma[0] + 0.02 * generation
    assert abs(theta[1] - 1.0) <= 3 * sigma[1] + 0.02


def test_benchmark_part_scores_out_of_sample_and_refuses_npm_on_overcut(rib):
    result, _ = benchmark_part(rib)
    assert set(result.validations) == {"in-sample", "leave-one-out"}
    # at 100 and 150 N the support exceeds the ~77 N generating force: SLE < 0, k_s undefined
    assert any(w.startswith("npm not scored") and "<= 0" in w for w in result.warnings)
    cov = result.coverage().set_index(["model", "validation"])
    # the static model made the data: its RMS error is the 5 um noise (4-6 um for 44 draws)
    assert 0.003 <= cov.loc[("static", "in-sample"), "rms_mm"] <= 0.006
    assert np.isfinite(cov.loc[("ours-shape", "leave-one-out"), "coverage"])


def test_two_support_forces_say_leave_one_out_is_impossible(tmp_path):
    part = _copy_part(tmp_path, edit_sle=lambda f: f[f.support_force_N.isin([0.0, 50.0])])
    result, _ = benchmark_part(part, models=["static", "ours-shape"])
    assert result.validations == ("in-sample",)
    assert any("leave-one-out is impossible" in w for w in result.warnings)


def test_measurements_on_another_line_are_refused(tmp_path):
    part = _copy_part(tmp_path, edit_sle=lambda f: f.assign(y_mm=-10.0))
    with pytest.raises(InvalidParameterError, match="measurements.sle.*probe_y_mm"):
        sle_inputs_for_part(part, need_frf=False)


def test_benchmark_without_measured_sle_names_the_key(tmp_path):
    part = _copy_part(tmp_path, edit_toml=lambda t: t.replace('sle = "sle.csv"', ""))
    with pytest.raises(InputFileError, match="measurements.sle"):
        benchmark_part(part, models=["static"])


def test_sweep_carries_the_intervals(rib):
    frame, _ = sweep_for_part(rib, "static", [0.0, 50.0])
    assert list(frame.support_force_N.unique()) == [0.0, 50.0]
    assert np.all(frame.sle_low_mm <= frame.sle_mm) and np.all(frame.sle_mm <= frame.sle_high_mm)
    assert np.all(frame.sle_high_mm > frame.sle_low_mm)


def test_coefficient_intervals_of_the_fit_json_widen_the_physics_band(tmp_path):
    """A part whose [process] coefficients come from a `thinwall fit --out` JSON with ci95 gets the
    coefficients' half-widths in its band; the static force is linear in each coefficient, so the
    Ktc contribution alone is |SLE(Ktc + h) - SLE(Ktc)| (checked by hand here)."""
    import json

    units = {"Ktc": "N_per_mm2", "Krc": "N_per_mm2", "Kac": "N_per_mm2", "Kte": "N_per_mm", "Kre": "N_per_mm",
             "Kae": "N_per_mm"}
    values = {"Ktc": 1168.0, "Krc": 632.0, "Kac": 0.0, "Kte": 0.75, "Kre": 0.27, "Kae": 0.0}
    record = {"group": "7000"}
    for k, v in values.items():   # the shape `thinwall fit --out` writes
        record[f"{k}_{units[k]}"] = v
        record[f"{k}_ci95_{units[k]}"] = [v - 50.0, v + 50.0] if k == "Ktc" else [v, v]
    doc = {"results": [record]}

    def add_json(text):
        (tmp_path / "rib" / "coefficients.json").write_text(json.dumps(doc))
        return text.replace('probe_y_mm = -6.0', 'probe_y_mm = -6.0\ncoefficients = "coefficients.json"')

    part = _copy_part(tmp_path, edit_toml=add_json)
    inputs = sle_inputs_for_part(part, need_frf=False)
    assert inputs.uncertainty.coefficient_halfwidth["ktc"] == pytest.approx(50.0)
    assert inputs.uncertainty.coefficient_halfwidth["krc"] == 0.0
    from sle_models.intervals import predict_with_interval

    only_ktc = replace(inputs.uncertainty, stiffness_relative_halfwidth=0.0)
    pred = predict_with_interval("static", inputs.case, 20.0, uncertainty=only_ktc, method="inputs")
    c = inputs.case.coefficients
    bumped = replace(inputs.case, scenario=replace(inputs.case.scenario, coefficients=replace(c, ktc=c.ktc + 50.0)))
    by_hand = np.abs(predict_sle("static", bumped, 20.0).sle_mm - predict_sle("static", inputs.case, 20.0).sle_mm)
    np.testing.assert_allclose(pred.sle_high_mm - pred.sle_mm, by_hand, rtol=1e-12)


def test_json_documents_follow_the_convention(rib):
    """{"results": [...], "warnings": [...], "inputs": {...}}, JSON-encodable, units in the keys."""
    import json

    from thinwall.pipelines.sle import benchmark_lines, benchmark_payload, prediction_payload
    from thinwall_base.jsonable import to_jsonable

    result, inputs = benchmark_part(rib, models=["static", "ours-shape"])
    doc = benchmark_payload(result, inputs)
    assert {"results", "warnings", "inputs", "coverage"} <= set(doc)
    assert doc["inputs"]["part_file"] == str(rib.part.file)
    json.dumps(to_jsonable(doc))
    text = "\n".join(benchmark_lines(result, inputs))
    assert "coverage" in text and "leave-one-out" in text
    pred, _ = predict_for_part(rib, "static", 30.0)
    record = prediction_payload(pred, inputs)["results"][0]
    assert {"x_mm", "sle_mm", "sle_low_mm", "sle_high_mm", "support_force_N"} <= set(record)


def test_frfs_outside_the_tapped_span_say_how_far_and_an_frf_in_metres_is_flagged(rib, tmp_path):
    """issue 20 §3: the warning is whole and gives the distance; an FRF in mm/N relabelled m/N (so read
    1000 x too large: H(0)*k = 1e3) is flagged against the map beyond a factor 3."""
    outside = [w for w in rib.warnings if "outside the tapped span" in w]
    assert len(outside) == 1
    assert "up to 15 mm away (x = -15 mm takes the FRF at -30 mm)" in outside[0]
    assert not any("static limit H(0)*k" in w for w in rib.warnings)
    part = _copy_part(tmp_path)
    tap1 = part.file.parent / "tap1.csv"
    tap1.write_text(tap1.read_text().replace("re_mm_per_N", "re_m_per_N").replace("im_mm_per_N", "im_m_per_N"))
    warned = [w for w in sle_inputs_for_part(load_part(part.file)).warnings if "static limit H(0)*k" in w]
    assert len(warned) == 1 and "tap1.csv" in warned[0] and "unit slip" in warned[0]
    import re

    assert re.search(r"H\(0\)\*k = (9\d\d|1\.0\de\+03)", warned[0]), warned[0]  # 0.993 x 1000
