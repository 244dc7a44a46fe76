"""Domain validation and the owned layout of a uniform level."""

import numpy as np
import pytest

from ib_solver.mesh import Domain, uniform_level
from undulate_shared.validation import ParameterError


def test_layout_2d_mixed_bc():
    g = uniform_level((8, 4), (0.0, -1.0), (4.0, 1.0), ("inflow-outflow", "wall"), inflow=2.0)
    assert g.dim == 2 and g.dx == 0.5 and g.cell_volume == 0.25
    assert g.face_shape(0) == (9, 4) and g.face_shape(1) == (8, 5)
    assert g.face_origin(0) == (0.0, -0.75) and g.face_origin(1) == (0.25, -1.0)
    assert g.cell_origin() == (0.25, -0.75)
    np.testing.assert_allclose(g.cell_centres(1), [-0.75, -0.25, 0.25, 0.75])
    np.testing.assert_allclose(g.face_coords(1, 1), [-1.0, -0.5, 0.0, 0.5, 1.0])
    np.testing.assert_allclose(g.face_coords(0, 0), np.arange(9) * 0.5)
    assert [a.shape for a in g.zeros_velocity()] == [(9, 4), (8, 5)]


def test_layout_3d_periodic():
    g = uniform_level((8, 8, 4), (0.0,) * 3, (1.0, 1.0, 0.5), ("periodic",) * 3)
    assert g.all_periodic and g.dim == 3
    assert all(g.face_shape(d) == (8, 8, 4) for d in range(3))
    assert g.face_origin(2) == (0.0625, 0.0625, 0.0)
    X, Y, Z = g.face_mesh(2)
    assert X.shape == (8, 8, 4) and Z[0, 0, 1] == 0.125


@pytest.mark.parametrize("kw, name", [
    ({"n": (3, 8)}, r"n\[0\]"),
    ({"n": (8,)}, "n must have 2 or 3"),
    ({"n": (8, 8.5)}, r"n\[1\]"),
    ({"upper": (1.0, 2.0)}, "isotropic"),
    ({"bc": ("periodic", "open")}, r"bc\[1\]"),
    ({"bc": ("periodic", "inflow-outflow")}, r"bc\[1\]"),
    ({"inflow": 1.0}, "inflow"),
    ({"upper": (0.0, 1.0)}, r"upper\[0\]"),
    ({"lower": (0.0,)}, "lower"),
])
def test_bad_grid_rejected_naming_parameter(kw, name):
    args = {"n": (8, 8), "lower": (0.0, 0.0), "upper": (1.0, 1.0), "bc": ("periodic",) * 2} | kw
    with pytest.raises(ParameterError, match=name):
        Domain(**args)


def test_axis_index_checked():
    g = uniform_level((8, 8), (0.0, 0.0), (1.0, 1.0), ("periodic",) * 2)
    with pytest.raises(ParameterError, match="d must be"):
        g.face_shape(2)
