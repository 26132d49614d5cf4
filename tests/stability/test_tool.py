"""The flexible tool: relative tool-wall receptance (stability.tool) and the tool's tap test."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stability import WallDynamics
from stability.tool import relative_dynamics, tool_dynamics_from_file
from stiffness.frf import ModalFRF
from stiffness.frf_measured import synthetic_frf, write_frf_csv, write_frf_uff

modes = st.lists(st.tuples(st.floats(200, 5000), st.floats(0.005, 0.2), st.floats(500, 1e5)), min_size=1, max_size=3)


def _dyn(rows):
    f, z, k = zip(*rows)
    return WallDynamics.from_modes(f, z, k)


@settings(max_examples=40, deadline=None)
@given(wall=modes, tool=modes, ks=st.floats(0, 5e4), cs=st.floats(0, 2.0), freq=st.floats(10, 8000))
def test_relative_receptance_is_the_sum_of_the_wall_and_the_tool(wall, tool, ks, cs, freq):
    """The chip sees tool minus wall; the force on each is opposite, so the compliances add; the
    support acts on the wall only."""
    w, t = _dyn(wall), _dyn(tool)
    if ks > 0 or cs > 0:
        w = w.with_support(ks, cs)
    rel = relative_dynamics(w, t)
    expected = w.receptance_mm_per_N(freq) + t.receptance_mm_per_N(freq)
    assert rel.receptance_mm_per_N(freq) == pytest.approx(expected, rel=1e-9, abs=1e-15)
    assert rel.n_modes == w.n_modes + t.n_modes


def test_no_tool_is_the_wall_and_a_supported_tool_is_refused():
    w = _dyn([(800.0, 0.02, 3000.0)])
    assert relative_dynamics(w, None) is w
    with pytest.raises(Exception, match="tool"):
        relative_dynamics(w, w.with_support(1e3))


@pytest.mark.parametrize("suffix", [".csv", ".uff"])
def test_a_tool_tap_test_file_gives_its_modes_back(tmp_path, suffix):
    true = ModalFRF(natural_frequency_Hz=[1800.0], damping_ratio=[0.03], modal_compliance_mm_per_N=[1 / 8000.0])
    frf = synthetic_frf(true, np.linspace(200, 4000, 600))
    path = tmp_path / f"tool{suffix}"
    (write_frf_csv if suffix == ".csv" else write_frf_uff)(path, frf)
    dyn, fitted, _ = tool_dynamics_from_file(path)
    i = int(np.argmin(np.abs(fitted.natural_frequency_Hz - 1800.0)))
    assert fitted.natural_frequency_Hz[i] == pytest.approx(1800.0, rel=1e-3)
    assert fitted.damping_ratio[i] == pytest.approx(0.03, rel=2e-2)
    assert 1 / fitted.modal_compliance_mm_per_N[i] == pytest.approx(8000.0, rel=2e-2)
    assert dyn.receptance_mm_per_N(1800.0) == pytest.approx(true.receptance_mm_per_N(1800.0), rel=3e-2)
