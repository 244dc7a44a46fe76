"""The ghost fill: same-level copies (periodic images included), physical rules, and its
reverse for spreading, on levels cut into patches."""

import itertools

import numpy as np
import pytest

from ib_solver.fields import CellField, FaceField, G, PatchArrays, VelocityBC
from ib_solver.fields.layout import join_patches, split_patches
from ib_solver.mesh import uniform_level


def _owned_random(level, d, rng):
    shape = level.cell_shape() if d is None else level.face_shape(d)
    return rng.standard_normal(shape)


@pytest.mark.parametrize("dim, patches", [(2, (1, 1)), (2, (3, 2)), (3, (2, 1, 3))])
@pytest.mark.parametrize("d", [None, 0, 1])
def test_periodic_ghosts_are_the_periodic_images(dim, patches, d):
    """Every padded entry at global index i holds the owned value at i mod n."""
    n = (12, 8, 6)[:dim]
    lev = uniform_level(n, (0.0,) * dim, tuple(0.1 * m for m in n), ("periodic",) * dim,
                        patches=patches)
    a = _owned_random(lev, d, np.random.default_rng(1))
    f = PatchArrays(lev, d, G)
    f.scatter(a)
    for k in range(len(lev.patches)):
        arr, o = f.arrays[k], f.origins[k]
        idx = np.ix_(*[(np.arange(arr.shape[ax]) + o[ax]) % n[ax] for ax in range(dim)])
        assert np.array_equal(arr, a[idx]), k


@pytest.mark.parametrize("bc", [("periodic", "wall"), ("inflow-outflow", "slip"),
                                ("wall", "wall", "periodic"), ("inflow-outflow", "wall", "slip")])
def test_a_cut_level_fills_the_same_padded_values_as_one_patch(bc):
    """With walls, inflow and outflow: each patch's padded arrays are the window of the
    one-patch arrays (physical rules on the sides it touches, copies elsewhere)."""
    dim = len(bc)
    n = (12, 8, 6)[:dim]
    kw = {"inflow": 0.4, "inflow_profile": "parabolic"} if bc[0] == "inflow-outflow" else {}
    args = (n, (0.0,) * dim, tuple(0.1 * m for m in n), bc)
    one = uniform_level(*args, **kw)
    cut = uniform_level(*args, patches=(3, 2, 2)[:dim], **kw)
    rng = np.random.default_rng(2)
    u = [_owned_random(one, d, rng) for d in range(dim)]
    a, b = FaceField(one, G, VelocityBC(one.domain)), FaceField(cut, G, VelocityBC(cut.domain))
    a.scatter(u)
    b.scatter(u)
    for d in range(dim):
        ref, o_ref = a[d].arrays[0], a[d].origins[0]
        for k in range(len(cut.patches)):
            arr, o = b[d].arrays[k], b[d].origins[k]
            win = tuple(slice(o[ax] - o_ref[ax], o[ax] - o_ref[ax] + arr.shape[ax])
                        for ax in range(dim))
            assert np.array_equal(arr, ref[win]), (d, k)


def test_accumulate_adds_what_landed_on_copies_to_their_owners():
    """Add 1 to every entry of every padded array (owned or copy): after the accumulation
    each owned entry has gained its number of copies plus one -- the entries a spread would
    have reached -- and the copies equal their owners again."""
    lev = uniform_level((8, 6), (0.0, 0.0), (0.8, 0.6), ("periodic", "periodic"), patches=(2, 2))
    f = PatchArrays(lev, 0, G)
    f.scatter(np.zeros(lev.face_shape(0)))
    saved = f.schedule.save(f.arrays)
    for arr in f.arrays:
        arr += 1.0
    got = f.schedule.accumulate(f.arrays, saved)
    f.fill_ghosts([b + [lev.owned_box(p, 0)] for p, b in zip(lev.patches, got, strict=True)])
    total = f.gather()
    # the number of padded entries (over all patches) that are images of each owned face
    count = np.zeros(lev.face_shape(0))
    for k in range(len(lev.patches)):
        arr, o = f.arrays[k], f.origins[k]
        for i in itertools.product(*[range(m) for m in arr.shape]):
            g = tuple((i[ax] + o[ax]) % lev.n[ax] for ax in range(2))
            count[g] += 1
    assert np.array_equal(total, count)
    assert total.sum() == sum(a.size for a in f.arrays)   # nothing lost, nothing doubled
    for k in range(len(lev.patches)):   # copies refreshed
        arr, o = f.arrays[k], f.origins[k]
        idx = np.ix_(*[(np.arange(arr.shape[ax]) + o[ax]) % lev.n[ax] for ax in range(2)])
        assert np.array_equal(arr, total[idx])


def test_per_patch_pieces_rejoin_on_any_cut():
    rng = np.random.default_rng(4)
    a = uniform_level((10, 6), (0.0, 0.0), (1.0, 0.6), ("wall", "periodic"), patches=(3, 2))
    b = uniform_level((10, 6), (0.0, 0.0), (1.0, 0.6), ("wall", "periodic"), patches=(2, 3))
    arrays = {"u0": _owned_random(a, 0, rng), "u1": _owned_random(a, 1, rng),
              "p": _owned_random(a, None, rng)}
    pieces = split_patches(a, arrays)
    assert len(pieces) == 6
    back = join_patches(b, pieces, list(arrays))
    for k, v in arrays.items():
        assert np.array_equal(back[k], v), k
    c = CellField(b, 1)
    c.scatter(back["p"])
    assert np.array_equal(c.gather(), arrays["p"])
