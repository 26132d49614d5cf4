"""The L-profile layout against D.1 Table 1, and the pocket coordinates."""

import numpy as np
import pytest

from pocket_milling.layout import PocketProfile, default_profile
from thinwall_base.errors import InvalidParameterError


def test_d1_table1_dimensions_and_pocket_counts():
    p = default_profile()
    assert (p.length_mm, p.width_mm, p.height_mm) == (496, 215, 72)
    pockets = p.pockets()
    assert len(pockets) == 8 and sum(q.open_side is not None for q in pockets) == 2
    assert all((q.length_mm, q.width_mm, q.top_mm - q.floor_mm) == (122, 88, 30) for q in pockets)
    # pockets stay inside the part and do not overlap; 2 mm left between neighbours
    for a in pockets:
        assert 0 <= a.x_mm[0] and a.x_mm[1] <= 496 and 0 < a.y_mm[0] and a.y_mm[1] < 215
        for b in pockets:
            if a.number < b.number:
                overlap_x = min(a.x_mm[1], b.x_mm[1]) - max(a.x_mm[0], b.x_mm[0])
                overlap_y = min(a.y_mm[1], b.y_mm[1]) - max(a.y_mm[0], b.y_mm[0])
                assert overlap_x <= -2 + 1e-9 or overlap_y <= -2 + 1e-9


def test_probe_points_and_wall_points_in_pocket_coordinates():
    q = default_profile().pocket(2)
    uv = q.probe_points_uv()
    assert uv.shape == (9, 2) and tuple(uv[4]) == (61.0, 44.0)     # point 5 in the centre (D.1 Fig 9)
    np.testing.assert_allclose(q.floor_point(61, 44), [124 + 61, 2 + 44, 0])
    point, normal = q.wall_point("x0", 10, 5)
    np.testing.assert_allclose(point, [124, 12, 7]) and np.testing.assert_allclose(normal, [1, 0, 0])
    with pytest.raises(InvalidParameterError, match="outside the floor"):
        q.floor_point(130, 10)
    with pytest.raises(InvalidParameterError, match="open on side x0"):
        default_profile().pocket(1).wall_point("x0", 10, 5)
    with pytest.raises(InvalidParameterError, match="pocket must be 1..8"):
        default_profile().pocket(9)


def test_a_profile_whose_pockets_do_not_fit_is_refused():
    with pytest.raises(InvalidParameterError, match="need length_mm"):
        PocketProfile(length_mm=400.0)
