"""forcecoef.fit_trial_table: the one trial table -> recordings -> averages -> fit pipeline."""

from __future__ import annotations

import shutil

import numpy as np
import pytest

import calibration_data
from forcecoef import TrialTableFit, fit_trial_table
from forcecoef.averaging import average_trial
from forcecoef.fit import fit
from forcecoef.io import read_recording
from forcecoef.trials import read_trial_table
from thinwall_base.errors import FitError

TABLE = calibration_data.recordings_path() / "trials.csv"


@pytest.fixture(scope="module")
def example():
    return fit_trial_table(TABLE)


def test_same_fits_as_the_steps_one_by_one(example):
    trials = read_trial_table(TABLE)
    steps = fit([average_trial(t, read_recording(t.file)[0]) for t in trials])
    assert isinstance(example, TrialTableFit) and len(example) == len(steps) == 4
    for ours, theirs in zip(example, steps):
        assert ours.group == theirs.group
        assert ours.coefficients.as_dict() == theirs.coefficients.as_dict()
        assert dict(ours.diagnostics.ci95) == dict(theirs.diagnostics.ci95)
    assert len(example.averages) == len(example.trials) == 16


def test_frames_and_records_carry_every_group(example):
    frame = example.to_frame()
    assert len(frame) == 4 * 6
    assert list(frame.columns) == ["group", "rpm", "coefficient", "unit", "value", "ci95_low",
                                   "ci95_high"]
    assert (frame["ci95_low"] <= frame["value"]).all() and (frame["value"] <= frame["ci95_high"]).all()
    first = example.fits[0]
    assert frame.loc[0, "value"] == first.coefficients.ktc and frame.loc[0, "unit"] == "N/mm^2"
    record = example.group_records()[0]
    assert record["Ktc_N_per_mm2"] == first.coefficients.ktc
    assert record["Kte_ci95_N_per_mm"] == list(first.diagnostics.ci95["Kte"])
    trials = example.trials_frame()
    assert len(trials) == 16 and set(trials["group"]) == {"1300", "2300", "3300", "4300"}
    np.testing.assert_array_equal(trials[["mean_Fx_N", "mean_Fy_N", "mean_Fz_N"]].to_numpy()[:4],
                                  first.diagnostics.mean_forces_N)


def test_repr_is_one_short_line(example):
    text = repr(example)
    assert text.startswith("TrialTableFit(") and "\n" not in text and len(text) < 400
    assert "16 trials" in text and "4 group(s)" in text and "0 warning(s)" in text


def test_progress_wraps_the_trials_and_errors_name_the_table(tmp_path):
    seen = []

    def progress(trials):
        for trial in trials:
            seen.append(trial.file.name)
            yield trial

    folder = calibration_data.recordings_path()
    lines = TABLE.read_text().splitlines()
    rows = [line for line in lines[1:] if line.startswith("slot_n1300_fz0.05")]
    for path in folder.glob("slot_n1300_fz0.05*"):
        shutil.copy(path, tmp_path / path.name)
    table = tmp_path / "one_feed.csv"
    table.write_text("\n".join([lines[0]] + rows) + "\n")
    with pytest.raises(FitError, match=f"^{table}: group '1300': fewer than two distinct feeds"):
        fit_trial_table(table, progress=progress)
    assert seen == ["slot_n1300_fz0.05.csv"]
