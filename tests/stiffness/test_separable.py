"""Separable map (measured k(x) x beam r(y)) and the path means of Table 4.4."""

import numpy as np
import pytest

from stiffness.beam import BeamStiffnessMap
from stiffness.measured import measured_map
from stiffness.separable import TABLE_4_4_MEAN_STIFFNESS_N_PER_MM, path_mean_stiffness, path_means, separable_map
from stiffness.paths import path_by_name
from thinwall_base.errors import InvalidParameterError


def test_is_product_of_profile_and_ratio():
    s = separable_map()
    m, b = measured_map(), BeamStiffnessMap()
    x, y = np.array([-10.0, -125.0, -200.0]), np.array([0.0, -50.0, -95.0])
    expected = m.stiffness_N_per_mm(x, y) * b.stiffness_N_per_mm(x, y) / b.stiffness_N_per_mm(0.0, 0.0)
    assert np.allclose(s.stiffness_N_per_mm(x, y), expected, rtol=1e-12)
    assert np.allclose(s.stiffness_N_per_mm(x, 0.0), m.stiffness_N_per_mm(x, 0.0))


def test_reference_height_option():
    s = separable_map(reference_y_mm=-6.0)
    assert np.allclose(s.stiffness_N_per_mm([-10.0, -125.0], -6.0), measured_map().stiffness_N_per_mm([-10, -125], -6))
    with pytest.raises(InvalidParameterError, match="reference_y_mm"):
        separable_map(reference_y_mm=5.0)


def test_path_mean_of_constant_map_is_the_constant():
    s = measured_map()
    p = path_by_name("straight")
    assert path_mean_stiffness(s, p) == pytest.approx(np.trapezoid(s.sample_path(p), p.s_mm) / p.length_mm)


@pytest.mark.parametrize("path", ["rectangle", "circle"])
def test_path_means_vs_table_4_4(path):
    # Thesis Table 4.4 prints 3.99e3 (rectangle) and 5.82e4 N/mm (circle). Our separable map gives
    # 4.56e3 and 6.69e4 N/mm: both 14-15 % above. The ratio is the same for both paths although their
    # height ranges differ by a factor ~10 in r(y), so the gap is a common factor, not the beam ratio.
    # We do not tune to match; the test pins the result: 0-20 % above, both ratios within 1 %.
    res = path_means(separable_map())
    ratio = res[path]["ratio_to_table"]
    assert res[path]["table_4_4_N_per_mm"] == TABLE_4_4_MEAN_STIFFNESS_N_PER_MM[path]
    assert 1.0 < ratio < 1.2
    other = res["circle" if path == "rectangle" else "rectangle"]["ratio_to_table"]
    assert ratio == pytest.approx(other, rel=0.01)


@pytest.mark.parametrize("path", ["rectangle", "circle"])
def test_top_element_normalisation_explains_table_4_4(path):
    # Hypothesis for the gap (docstring of stiffness.separable): r normalised at the 21-element beam's
    # first node below the top ("evaluated at the top element", §4.3.4.1). Then both means fall within
    # 2 % of Table 4.4 (1.2 % and 0.7 %); the tolerance only allows for path sampling in the thesis.
    from stiffness.separable import THESIS_TOP_ELEMENT_Y_MM
    res = path_means(separable_map(reference_y_mm=THESIS_TOP_ELEMENT_Y_MM))
    assert res[path]["ratio_to_table"] == pytest.approx(1.0, abs=0.02)
