"""Property: a pocket is accepted exactly when it lies on the wall and is thinner than it.

(and is not a pocket given in metres: every coordinate within 1 mm of the corner is refused)
"""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from thinwall.parts import load_part
from thinwall_base.errors import InputFileError

coordinate = st.floats(min_value=-250.0, max_value=50.0, allow_nan=False).map(lambda v: round(v, 2))


@settings(max_examples=60, deadline=None)
@given(x=st.tuples(coordinate, coordinate), y=st.tuples(coordinate, coordinate),
       floor=st.floats(min_value=0.1, max_value=8.0).map(lambda v: round(v, 2)))
def test_pocket_accepted_iff_inside_and_thinner(tmp_path_factory, x, y, floor):
    folder = tmp_path_factory.mktemp("pocket")
    path = folder / "part.toml"
    path.write_text('name = "p"\n[wall]\nlength_mm = 180.0\nheight_mm = 60.0\nthickness_mm = 5.0\n'
                    f'pockets = [ {{ x_mm = [{x[0]!r}, {x[1]!r}], y_mm = [{y[0]!r}, {y[1]!r}], '
                    f'floor_mm = {floor!r} }} ]\n[material]\nname = "Al 6082-T6"\n')
    valid = (x[0] < x[1] and y[0] < y[1] and x[0] >= -180 and x[1] <= 0 and y[0] >= -60 and y[1] <= 0
             and floor < 5.0 and max(abs(v) for v in x + y) >= 1)   # all within 1 mm: metres
    try:
        part = load_part(path)
    except InputFileError as exc:
        assert not valid, str(exc)
        assert "wall.pockets[0]" in str(exc) and "\n" not in str(exc)
    else:
        assert valid
        assert part.wall_spec.pockets[0].floor_mm == floor
