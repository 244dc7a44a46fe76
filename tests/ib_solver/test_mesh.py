"""Index space: boxes, box lists, levels and their owned entries, the hierarchy."""

import numpy as np
import pytest

from ib_solver.mesh import Box, BoxList, Domain, Hierarchy, Level, uniform_level
from undulate_shared.validation import ParameterError


def test_box_algebra():
    b = Box((2, 3), (5, 7))
    assert b.shape == (4, 5) and b.size == 20 and not b.empty
    assert b.intersection(Box((4, 0), (9, 4))) == Box((4, 3), (5, 4))
    assert b.intersection(Box((6, 0), (9, 9))).empty
    assert b.grow(1) == Box((1, 2), (6, 8)) and b.shift((1, -3)) == Box((3, 0), (6, 4))
    assert b.faces(1) == Box((2, 3), (5, 8))
    assert b.refine(4) == Box((8, 12), (23, 31)) and b.refine(4).coarsen(4) == b
    assert Box((1,), (6,)).coarsen(4) == Box((0,), (1,))
    assert b.contains(Box((3, 4), (5, 7))) and not b.contains(Box((1, 4), (5, 7)))
    assert b.contains_index((5, 3)) and not b.contains_index((6, 3))
    a = np.arange(100).reshape(10, 10)
    assert a[b.slices((0, 0))].shape == (4, 5) and a[b.slices((2, 3))][0, 0] == 0
    assert Box.from_shape((3, 4), lo=(1, 1)) == Box((1, 1), (3, 4))


def test_split_covers_the_box_with_nearly_equal_pieces():
    b = Box((0, 0, 0), (9, 6, 4))
    parts = b.split((3, 2, 1))
    assert len(parts) == 6
    assert BoxList(tuple(parts)).covers(b)
    assert sorted({p.shape[0] for p in parts}) == [3, 4]   # 10 = 4 + 3 + 3
    with pytest.raises(ParameterError, match=r"parts\[1\] must be in \[1, 7\]"):
        b.split((1, 8, 1))


def test_box_list_checks():
    a, b = Box((0, 0), (3, 3)), Box((4, 0), (7, 3))
    bl = BoxList((a, b))
    assert bl.disjoint() and bl.covers(Box((0, 0), (7, 3))) and bl.size == 32
    assert bl.bounding_box() == Box((0, 0), (7, 3))
    assert not BoxList((a, Box((3, 0), (7, 3)))).disjoint()
    assert not bl.covers(Box((0, 0), (8, 3)))


def test_owned_faces_of_patches():
    """Each face is owned once: the lower faces of a patch's cells, and on a bounded axis
    the upper boundary face by the patch touching it; the owned boxes tile the layout."""
    for bc, shape0 in ((("periodic", "wall"), (8, 6)), (("wall", "periodic"), (9, 6))):
        lev = uniform_level((8, 6), (0.0, 0.0), (4.0, 3.0), bc, patches=(2, 3))
        assert lev.face_shape(0) == shape0
        for d in (0, 1, None):
            shape = lev.cell_shape() if d is None else lev.face_shape(d)
            count = np.zeros(shape, dtype=int)
            for p in lev.patches:
                count[lev.owned_box(p, d).slices((0, 0))] += 1
            assert np.all(count == 1), (bc, d)


def test_level_and_hierarchy_validation():
    dom = Domain((8, 8), (0.0, 0.0), (1.0, 1.0), ("periodic", "periodic"))
    with pytest.raises(ParameterError, match="must not overlap"):
        Level(dom, [Box((0, 0), (4, 7)), Box((4, 0), (7, 7))])
    with pytest.raises(ParameterError, match="level 0 must cover"):
        Level(dom, [Box((0, 0), (3, 7))])
    with pytest.raises(ParameterError, match="inside the level"):
        Level(dom, [Box((0, 0), (8, 7))])
    fine = Level(dom, [Box((4, 4), (11, 11))], ratio=2, number=1)   # need not cover
    assert fine.dx == 1.0 / 16 and fine.n == (16, 16) and not fine.covers_domain
    h = Hierarchy.uniform(dom, (2, 2))
    assert h.n_levels == 1 and h.cells_per_level() == [64] and h.patches_per_level() == [4]
    with pytest.raises(ParameterError, match="level 0 that covers"):
        Hierarchy(dom, [fine])
