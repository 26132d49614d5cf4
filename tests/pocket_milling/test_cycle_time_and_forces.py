"""Cycle time / MRR (D.1 Table 2) and the corner-radius forces of the Table 5.1 cuts."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy import integrate

from forcecoef.model import Cut, CuttingCoefficients, Tool, average_forces, helix_sign, immersion_angles
from pocket_milling.cycle_time import identify_overheads, material_removal_rate_mm3_per_min, nominal_cycle_time
from pocket_milling.layout import default_profile
from pocket_milling.process import cut_forces, load_process, pocket_cuts, pocket_tool, published_coefficients


def test_d1_table2_mrr_is_pocket_volume_over_cycle_time():
    # D.1 Table 2: 6.14 min -> 52,456 and 9.75 min -> 33,033 mm^3/min; 122 x 88 x 30 mm^3.
    # 322080 / 9.75 = 33033.8: D.1 truncates, so allow 1 mm^3/min.
    volume = default_profile().pocket_volume_mm3()
    assert volume == 122 * 88 * 30
    assert material_removal_rate_mm3_per_min(volume, 6.14) == pytest.approx(52456, abs=1.0)
    assert material_removal_rate_mm3_per_min(volume, 9.75) == pytest.approx(33033, abs=1.0)
    # the "37 % productivity" is the time saved
    assert 100 * (1 - 6.14 / 9.75) == pytest.approx(37.0, abs=0.1)


@pytest.mark.parametrize("condition", ["aggressive", "conservative"])
def test_nominal_cycle_time_mrr_is_volume_over_its_time(condition):
    ct = nominal_cycle_time(default_profile(), load_process(condition), pocket_tool())
    assert ct.material_removal_rate_mm3_per_min == pytest.approx(ct.pocket_volume_mm3 / ct.total_min, rel=1e-12)
    # roughing by hand: (122-0.4)(88-0.4)(30-0.5) mm^3 at 29.5 x 2 mm x fz*3*4000 mm/min
    fz = 0.30 if condition == "aggressive" else 0.15
    assert ct.roughing_min == pytest.approx(121.6 * 87.6 * 29.5 / (29.5 * 2 * fz * 3 * 4000), rel=1e-12)


def test_nominal_times_sit_below_d1s_because_the_nominal_path_never_cuts_air():
    aggressive = nominal_cycle_time(default_profile(), load_process("aggressive"), pocket_tool())
    conservative = nominal_cycle_time(default_profile(), load_process("conservative"), pocket_tool())
    assert aggressive.total_min < 6.14 and conservative.total_min < 9.75
    split = identify_overheads(6.14, 9.75)
    assert split["roughing_aggressive_min"] == pytest.approx(3.61, abs=1e-9)
    assert split["roughing_aggressive_min"] + split["finishing_and_air_min"] == pytest.approx(6.14)


@settings(max_examples=25, deadline=None)
@given(fz=st.floats(0.02, 0.5))
def test_halving_the_roughing_feed_doubles_the_roughing_time(fz):
    from dataclasses import replace
    base = replace(load_process("aggressive"), roughing_feed_mm_per_tooth=fz)
    half = replace(base, roughing_feed_mm_per_tooth=fz / 2)
    a = nominal_cycle_time(default_profile(), base, pocket_tool())
    b = nominal_cycle_time(default_profile(), half, pocket_tool())
    assert b.roughing_min == pytest.approx(2 * a.roughing_min, rel=1e-12)
    assert b.floor_finishing_min == a.floor_finishing_min


def _independent_mean_fz(tool: Tool, cut: Cut, co: CuttingCoefficients) -> float:
    """Mean axial force on the tool of a cut entirely on the torus, by plain double quadrature.

    (N / 2 pi) int_arc dphi int_0^kappa_a r_c dkappa [(Krc h + Kre) cos k - s (Kac h + Kae) sin k],
    h = c sin(phi) sin(kappa); written from the element force law, not from forcecoef's closed forms.
    """
    rc, a = tool.corner_radius_mm, cut.axial_depth_mm
    assert a <= rc
    k_a = math.acos(1 - a / rc)
    start, exit_ = (float(v) for v in immersion_angles(cut.radial_depth_mm, tool.diameter_mm, cut.milling))
    s = helix_sign(tool.helix_deg)
    c = cut.feed_mm_per_tooth

    def f(kappa, phi):
        h = c * math.sin(phi) * math.sin(kappa)
        return ((co.krc * h + co.kre) * math.cos(kappa) - s * (co.kac * h + co.kae) * math.sin(kappa)) * rc

    value, _ = integrate.dblquad(f, start, exit_, 0.0, k_a, epsabs=1e-10, epsrel=1e-10)
    return tool.flutes / (2 * math.pi) * value


@pytest.mark.parametrize("radial_mm", [8.0, 16.0, 3.0])
def test_floor_finishing_axial_force_matches_the_closed_form_average(radial_mm):
    tool, (co, _) = pocket_tool(), published_coefficients()
    cut = Cut(feed_mm_per_tooth=0.075, axial_depth_mm=0.5, radial_depth_mm=radial_mm, rpm=4000)
    closed = average_forces(tool, cut, co)[2]
    # forcecoef's closed form against an independent double integral: quadrature accuracy
    assert closed == pytest.approx(_independent_mean_fz(tool, cut, co), rel=1e-8)
    # and the disc model's time history averages to it (disc integrals are exact; 720 steps/rev)
    assert cut_forces(tool, cut, co)["history_mean_N"][2] == pytest.approx(closed, rel=2e-3)


def test_table_5_1_cuts_and_their_forces():
    cuts = pocket_cuts(load_process("aggressive"))
    assert (cuts["roughing"].axial_depth_mm, cuts["roughing"].radial_depth_mm) == (29.5, 2.0)
    assert cuts["floor_finishing"].axial_depth_mm == 0.5 and cuts["wall_finishing"].radial_depth_mm == 0.2
    tool, (co, _) = pocket_tool(), published_coefficients()
    rough_a = average_forces(tool, cuts["roughing"], co)
    rough_c = average_forces(tool, pocket_cuts(load_process("conservative"))["roughing"], co)
    # the aggressive feed raises the chip-thickness part only: F(0.30) - F(0.15) = F(0.15) - F(0)
    edge = average_forces(tool, cuts["roughing"], CuttingCoefficients(ktc=0, krc=0, kac=0, kte=co.kte,
                                                                       kre=co.kre, kae=co.kae))
    np.testing.assert_allclose(rough_a - rough_c, rough_c - edge, rtol=1e-10, atol=1e-9)
    # floor finishing: the floor-normal force (tool axis) is the largest share on the bull nose
    floor = average_forces(tool, cuts["floor_finishing"], co)
    assert floor[2] > 0  # the tool is pushed up, the floor down (away from the tool): undercut
