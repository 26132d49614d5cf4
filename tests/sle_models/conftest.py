"""Fixtures for the SLE-model tests: the thesis's inputs, hard-coded from the source.

Sources: P. L. Fomo Kengne, thesis (seed text 000_9cbf571da300b72f.txt) -
Table 3.4 (peripheral cut), App. C.6 Tables 6.3 (measured SLE), 6.4
(parabolic fits), 6.5 (analytical stiffness); paper D.2 (C. Sun et al.,
"Form error prediction in robotic assisted milling", Procedia CIRP 82 (2019)
491-496), Table 1 (measured static stiffness). Hard-coded so the tests do not
depend on the calibration_data package reading them correctly.
"""

import numpy as np
import pytest

from forcecoef.model import Cut, CuttingCoefficients, Tool
from forcecoef.scenario import Scenario
from sle_models import MeasuredSLE, SLECase
from stiffness import measured_map

from sle_thesis_tables import D2_TABLE_1_K, D2_TABLE_1_X_MM, FORCES_N, TABLE_6_3


def long_table(table):
    x = np.repeat(table[:, 0], len(FORCES_N))
    f = np.tile(FORCES_N, table.shape[0])
    return x, f, table[:, 1:].reshape(-1)


@pytest.fixture(scope="session")
def table_6_3() -> MeasuredSLE:
    x, f, s = long_table(TABLE_6_3)
    return MeasuredSLE(x_mm=x, support_force_N=f, sle_mm=s, source="thesis Table 6.3 (hard-coded)")


@pytest.fixture(scope="session")
def peripheral():
    """Thesis Table 3.4: 2 flutes, D 20 mm, helix 25 deg, c 0.107 mm, 7000 rpm, a 10 mm, b 2 mm, down milling."""
    tool = Tool(flutes=2, diameter_mm=20.0, helix_deg=25.0)
    cut = Cut(feed_mm_per_tooth=0.107, axial_depth_mm=10.0, radial_depth_mm=2.0, rpm=7000.0, milling="down")
    coefficients = CuttingCoefficients(ktc=1168.0, krc=632.0, kte=0.75, kre=0.27)
    return tool, cut, coefficients


@pytest.fixture(scope="session")
def table1_map():
    """Least-squares parabola through D.2 Table 1 (the thesis's Fig 4.1 profile)."""
    return measured_map(x_mm=D2_TABLE_1_X_MM, stiffness_N_per_mm=D2_TABLE_1_K)


@pytest.fixture(scope="session")
def probe_x():
    return TABLE_6_3[:, 0].copy()


@pytest.fixture(scope="session")
def probe_case(peripheral, table1_map, table_6_3, probe_x):
    tool, cut, coefficients = peripheral
    return SLECase(scenario=Scenario(tool, cut, coefficients), x_mm=probe_x, stiffness=table1_map,
                   measured_sle=table_6_3)
