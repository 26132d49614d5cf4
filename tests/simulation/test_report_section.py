"""The report's virtual-machining section (reports.sections.simulation) and its shared builder."""

from __future__ import annotations

import numpy as np
import pytest

from simulation import ModalWall, SupportHead

from .conftest import with_cut


@pytest.fixture(scope="module")
def small_pass(thesis_scenario):
    from reports.sections.simulation import simulated_pass

    sc = with_cut(thesis_scenario, axial_depth_mm=1.0)
    wall = ModalWall.from_modes([800.0], [0.03], [2500.0])
    head = SupportHead(stiffness_N_per_mm=100.0, preload_N=50.0, height_mm=-0.5)
    return sc, simulated_pass(sc, wall, x_range=(0.0, -4.0), probe_y_mm=-0.5, head=head)


def test_the_section_leads_with_the_verdict_and_draws_the_four_panels(small_pass):
    from reports.sections.simulation import pass_section

    sc, result = small_pass
    xs, line = result.sle_along(-0.5)
    section = pass_section(key="simulation", title="t", result=result, probe_y_mm=-0.5,
                           shortcuts={"frequency": np.full(xs.size, 0.01)}, source="test", what="A test pass.")
    assert section.answer.startswith("The simulated pass is **stable**")
    assert "frequency 10 µm" in section.answer and "never loses contact" in section.answer
    assert section.summary["chatter"] is False and section.summary["contact_lost_mm"] == []
    assert section.summary["probe_max_sle_mm"] == pytest.approx(float(np.nanmax(np.abs(line))))
    (figure,) = section.figures
    assert len(figure.figure.axes) == 5          # four panels and the surface image's colour bar
    assert result.steps_per_tooth == 100         # 800 Hz and a soft head: the floor of 100 steps


def test_the_steps_follow_the_stiff_head(thesis_scenario):
    from simulation import minimum_steps_per_tooth

    wall = ModalWall.from_modes([800.0], [0.03], [2500.0])
    soft = minimum_steps_per_tooth(wall, 60 / 14000, least=8)
    stiff = minimum_steps_per_tooth(wall, 60 / 14000, head=SupportHead(stiffness_N_per_mm=1e5), least=8)
    # the coupled mode: 800 Hz x sqrt(1 + k_s / k) = 800 x sqrt(41) = 5123 Hz; 20 steps per period, +1 % margin
    assert soft == int(np.ceil(20 * 800 * 60 / 14000 * 1.01))
    assert stiff == int(np.ceil(20 * 800 * np.sqrt(41) * 60 / 14000 * 1.01))


@pytest.mark.slow
def test_the_thesis_section_builds_with_the_benchmark_table():
    from reports.context import ReportContext
    from reports.sections import build_section

    section = build_section("simulation", ReportContext())
    assert section.available, section.unavailable
    table = section.tables[0].frame
    assert list(table.model) == ["simulation", "frequency", "static", "epm"]
    assert section.answer.startswith("The simulated pass")
    assert "As an SLE model on Table 6.3" in section.answer
