"""Clamped edges of the wall, query validation and the near-clamp trust band."""

import numpy as np
import pytest
import scipy.linalg

from stiffness import build_map
from stiffness.beam import BeamModel
from stiffness.maps import CLAMP_EDGES, Wall
from stiffness.measured import measured_map
from stiffness.plate import PlateModel, PlateStiffnessMap, assemble_plate
from thinwall_base.errors import InvalidParameterError, OutOfDomainError

CLAMP_SETS = [("bottom",), ("left",), ("right",), ("bottom", "left"), ("bottom", "right"), ("left", "right"),
              ("bottom", "left", "right")]


@pytest.mark.parametrize("clamped", CLAMP_SETS)
def test_rigid_body_restrained_for_every_clamp_set(clamped):
    # the reduced stiffness is positive definite (no rigid-body mode left) and the three rigid
    # motions of the free plate (w = 1, w = x, w = y) are each resisted
    model = PlateModel(wall=Wall(length_mm=120.0, height_mm=60.0, thickness_mm=4.0, clamped=clamped),
                       mesh_size_mm=20.0)
    K = assemble_plate(model).stiffness.toarray()
    lam = scipy.linalg.eigvalsh(K)
    assert lam[0] > 1e-9 * lam[-1]


def test_unclamped_wall_refused():
    with pytest.raises(InvalidParameterError, match="free body"):
        Wall(clamped=())


@pytest.mark.parametrize("bad", [("top",), ("bottom", "front"), 3])
def test_bad_clamp_names(bad):
    with pytest.raises(InvalidParameterError, match="Wall.clamped"):
        Wall(clamped=bad)


def test_clamp_set_is_canonical():
    assert Wall(clamped=["right", "bottom", "right"]).clamped == ("bottom", "right")
    assert Wall(clamped="left").clamped == ("left",)
    assert set(CLAMP_EDGES) == {"bottom", "left", "right"}


@pytest.mark.parametrize("clamped", CLAMP_SETS)
def test_clamped_edges_do_not_move(clamped):
    wall = Wall(length_mm=120.0, height_mm=60.0, thickness_mm=4.0, clamped=clamped)
    plate = PlateStiffnessMap(PlateModel(wall=wall, mesh_size_mm=10.0))
    on_edge = {"bottom": (-50.0, -60.0), "left": (-120.0, -30.0), "right": (0.0, -30.0)}
    for edge, (x, y) in on_edge.items():
        k = plate.stiffness_N_per_mm(x, y)
        assert np.isinf(k) == (edge in clamped), edge
    assert np.isfinite(plate.stiffness_N_per_mm(-60.0, 0.0))


def test_bottom_clamp_is_todays_plate():
    # thesis outputs unchanged: the CLI's --points '-10,-6;-67.5,-6;-125,-6'
    k = build_map("plate").stiffness_N_per_mm([-10.0, -67.5, -125.0], -6.0)
    assert np.allclose(k, [1792.48, 3011.86, 3445.02], atol=0.006)


def test_beam_refuses_side_clamps():
    with pytest.raises(InvalidParameterError, match="only clamp the bottom edge.*plate"):
        BeamModel(wall=Wall(clamped=("bottom", "left")))
    with pytest.raises(InvalidParameterError, match="only clamp the bottom"):
        build_map("separable", wall=Wall(clamped=("left",)))


@pytest.mark.parametrize("name", ["beam", "measured", "plate"])
def test_metre_queries_refused(name):
    smap = build_map(name)
    with pytest.raises(OutOfDomainError, match=r"look like metres.*x in \[-250, 0\] mm"):
        smap.stiffness_N_per_mm(-0.125, -0.006)
    with pytest.raises(OutOfDomainError, match=r"outside the wall \(x in \[-250, 0\] mm, y in \[-101.6, 0\]"):
        smap.stiffness_N_per_mm([-10.0, -300.0], -6.0)
    # one genuine point among tiny ones is not metres; the corner itself is a valid point
    assert np.all(np.isfinite(smap.stiffness_N_per_mm([-0.1, -125.0], [-0.005, -6.0])))
    assert np.isfinite(smap.stiffness_N_per_mm(0.0, 0.0))


def test_trust_band_warnings():
    wall = Wall(length_mm=200.0, height_mm=80.0, thickness_mm=6.0, clamped=("bottom", "left"))
    plate = PlateStiffnessMap(PlateModel(wall=wall, mesh_size_mm=10.0))
    assert plate.warnings_for([-100.0, -150.0], [-10.0, -20.0]) == []       # 50+ mm from both clamps
    near_bottom = plate.warnings_for([-100.0, -100.0], [-10.0, -60.0])       # 20 mm above the clamp
    assert len(near_bottom) == 1 and "1 of 2 point(s)" in near_bottom[0] and "30 mm" in near_bottom[0]
    near_left = plate.warnings_for(-185.0, -10.0)                            # 15 mm from the left clamp
    assert "at 15 mm" in near_left[0]
    # a right-edge point is far from every clamp of this wall
    assert plate.warnings_for(-1.0, -10.0) == []
    # measured data carry no model error near the clamp
    assert measured_map().warnings_for(-125.0, -100.0) == []
    with pytest.raises(OutOfDomainError):
        plate.warnings_for(-0.1, -0.01)
