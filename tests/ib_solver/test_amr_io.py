"""The VTKHDF OverlappingAMR series of a patch hierarchy (ib_solver.run.vtkhdf.AMRSeriesWriter),
read back step by step with VTK's own reader (vtkHDFReader, SetStep): levels, blocks, their
boxes, origins, spacings and dimensions, every cell value, the covered cells VTK blanks, the
times; the unfinished ``.part``, a resume that truncates, and refused arguments."""

import h5py
import numpy as np
import pytest

from ib_solver.run.vtkhdf import AMRSeriesWriter
from undulate_shared.files import part_path as part
from undulate_shared.validation import ParameterError

vtk = pytest.importorskip("vtk")
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402

REFINED = vtk.vtkDataSetAttributes.REFINEDCELL


def _code(k, level, p, c, idx):
    """The value written at step k, level, patch p, component c, cell idx (level indices
    < 100): every digit group tells one of them apart."""
    i, j, z = (list(idx) + [0])[:3]
    return k * 1e9 + level * 1e8 + p * 1e7 + c * 1e6 + i * 1e4 + j * 1e2 + z


def _patch(k, level, p, lo, hi, names, dim):
    """``(lo, hi, arrays)`` with every value :func:`_code` of its own cell."""
    shape = tuple(h - a + 1 for a, h in zip(lo, hi, strict=True))
    idx = np.indices(shape) + np.array(lo).reshape((dim,) + (1,) * dim)
    arrays = {}
    for name, nc in names.items():
        comps = [_code(k, level, p, c, idx) for c in range(nc)]
        arrays[name] = comps[0] if nc == 1 else np.stack(comps, axis=-1)
    return (tuple(lo), tuple(hi), arrays)


def _series(boxes, names, dim):
    """``boxes[k][l]`` = list of (lo, hi) -> the ``levels`` argument of every step."""
    return [[[_patch(k, l, p, lo, hi, names, dim) for p, (lo, hi) in enumerate(level)]
             for l, level in enumerate(step)] for k, step in enumerate(boxes)]


@pytest.fixture
def vtk_messages():
    """Every error or warning VTK prints while the test runs (they do not raise)."""
    out = vtk.vtkStringOutputWindow()
    vtk.vtkOutputWindow.SetInstance(out)
    yield out
    vtk.vtkOutputWindow.SetInstance(vtk.vtkOutputWindow())


def _reader(path):
    r = vtk.vtkHDFReader()
    r.SetFileName(str(path))
    r.UpdateInformation()
    return r


def _read_step(r, k):
    r.SetStep(k)
    r.Update()
    amr = r.GetOutputDataObject(0)
    assert isinstance(amr, vtk.vtkOverlappingAMR)
    return amr


def _check_step(amr, k, t, boxes_k, names, dim, origin, h0, ratios):
    """Compare one step VTK read with what was written (``boxes_k[l]`` the (lo, hi) of
    level l; missing trailing levels are expected empty)."""
    n_levels = len(ratios) + 1
    factor = np.cumprod([1] + list(ratios))
    assert amr.GetInformation().Get(vtk.vtkDataObject.DATA_TIME_STEP()) == t
    assert amr.GetNumberOfLevels() == n_levels
    o3 = list(origin) + [0.0] * (3 - dim)
    for l in range(n_levels):
        level = boxes_k[l] if l < len(boxes_k) else []
        assert amr.GetNumberOfBlocks(l) == len(level), (k, l)
        h = h0 / factor[l]
        reps = (1 if l == 0 else 2) if dim == 2 else 1  # 2D: a thin 3D hierarchy
        for p, (lo, hi) in enumerate(level):
            lo3 = list(lo) + [0] * (3 - dim)
            hi3 = list(hi) + [reps - 1] * (3 - dim)
            corners = [0] * 6
            amr.GetAMRBox(l, p).GetDimensions(corners)
            assert corners == [v for a in range(3) for v in (lo3[a], hi3[a])], (k, l, p)
            g = amr.GetDataSetAsImageData(l, p)
            assert np.allclose(g.GetSpacing(), [h] * 3, rtol=1e-14)
            assert np.allclose(g.GetOrigin(), [o3[a] + lo3[a] * h for a in range(3)],
                               rtol=1e-14, atol=1e-14)
            n = [hi3[a] - lo3[a] + 1 for a in range(3)]
            assert g.GetDimensions() == tuple(m + 1 for m in n)
            # VTK's cell id -> (i, j, z), x fastest, in the level's index space
            cid = np.arange(n[0] * n[1] * n[2])
            ijz = [lo3[0] + cid % n[0], lo3[1] + (cid // n[0]) % n[1], lo3[2] + cid // (n[0] * n[1])]
            cell = ijz[:dim]
            cd = g.GetCellData()
            for name, nc in names.items():
                arr = cd.GetArray(name)
                assert arr is not None, (k, l, p, name)
                got = vtk_to_numpy(arr)
                want = np.stack([_code(k, l, p, c, cell) for c in range(nc)], axis=-1)
                if nc > 1:
                    want = np.concatenate([want, np.zeros((want.shape[0], 3 - nc))], axis=1)
                    assert got.shape == (cid.size, 3), (k, l, p, name)
                else:
                    want = want[:, 0]
                    assert got.shape == (cid.size,), (k, l, p, name)
                assert np.array_equal(got, want), (k, l, p, name)
            # the cells VTK marks refined: those under a box of the next level
            ghost = vtk_to_numpy(cd.GetArray("vtkGhostType"))
            covered = np.zeros(cid.size, dtype=bool)
            if l + 1 < len(boxes_k):
                r = ratios[l]
                for flo, fhi in boxes_k[l + 1]:
                    inside = np.ones(cid.size, dtype=bool)
                    for a in range(dim):
                        inside &= (ijz[a] >= flo[a] // r) & (ijz[a] <= fhi[a] // r)
                    if dim == 2:  # the child's two z layers cover the parent's z cells 0..1//r
                        inside &= ijz[2] <= 1 // r
                    covered |= inside
            assert np.array_equal((ghost & REFINED) != 0, covered), (k, l, p)


def _write(path, boxes, times, names, dim, origin, h0, ratios, close=True):
    w = AMRSeriesWriter(path, origin, h0, ratios, names, dim)
    for t, levels in zip(times, _series(boxes, names, dim), strict=True):
        w.append(t, levels)
    if close:
        w.close()
    return w


# 2D, two levels (ratio 2) on 16 x 8 level-0 cells; the boxes change at every step (regrids),
# level 1 is gone at step 2 (given as no level at all) and back at step 3
BOXES_2D = [
    [[((0, 0), (7, 7)), ((8, 0), (15, 7))], [((4, 4), (11, 9))]],
    [[((0, 0), (15, 7))], [((10, 2), (17, 7)), ((20, 8), (27, 13))]],
    [[((0, 0), (5, 7)), ((6, 0), (15, 7))]],
    [[((0, 0), (15, 7))], [((2, 2), (5, 13))]],
]
TIMES_2D = [0.0, 0.125, 0.25, 0.5]
NAMES_2D = {"pressure": 1, "velocity": 2, "vorticity": 1}

# 3D, three levels (ratios 2 then 4) on 8^3 level-0 cells; level 2 empty at step 1
BOXES_3D = [
    [[((0, 0, 0), (7, 7, 7))], [((2, 2, 2), (7, 5, 9))], [((12, 10, 10), (17, 15, 13))]],
    [[((0, 0, 0), (3, 7, 7)), ((4, 0, 0), (7, 7, 7))], [((6, 4, 0), (11, 9, 3))], []],
    [[((0, 0, 0), (7, 7, 7))], [((0, 0, 0), (3, 3, 3)), ((10, 10, 10), (15, 13, 15))],
     [((42, 42, 42), (47, 49, 45)), ((2, 2, 2), (5, 5, 5))]],
]
TIMES_3D = [0.1, 0.2, 0.4]
NAMES_3D = {"pressure": 1, "velocity": 3}


def test_2d_two_level_series_reads_back_every_step(tmp_path, vtk_messages):
    path = tmp_path / "amr2d.vtkhdf"
    origin, h0 = (-1.0, 0.5), 0.25
    _write(path, BOXES_2D, TIMES_2D, NAMES_2D, 2, origin, h0, [2])
    assert path.exists() and not part(path).exists()
    r = _reader(path)
    assert r.GetNumberOfSteps() == 4
    info = r.GetOutputInformation(0)
    assert info.Get(vtk.vtkStreamingDemandDrivenPipeline.TIME_STEPS()) == tuple(TIMES_2D)
    for k, t in enumerate(TIMES_2D):
        amr = _read_step(r, k)
        _check_step(amr, k, t, BOXES_2D[k], NAMES_2D, 2, origin, h0, [2])
    # back to an earlier step: nothing of the later steps leaks into it
    _check_step(_read_step(r, 1), 1, TIMES_2D[1], BOXES_2D[1], NAMES_2D, 2, origin, h0, [2])
    assert vtk_messages.GetOutput() == ""


# 2D, three levels with ratio 4 (IBAMR's eel2d hierarchy has four): the finer levels are
# two z layers thick in the file whatever their ratio
BOXES_2D_DEEP = [
    [[((0, 0), (15, 7))], [((8, 8), (31, 23))], [((40, 40), (79, 71))]],
    [[((0, 0), (15, 7))], [((4, 4), (27, 19)), ((36, 0), (47, 11))], [((24, 24), (63, 55))]],
]


def test_2d_three_level_ratio_4_series_reads_back_every_step(tmp_path, vtk_messages):
    path = tmp_path / "amr2d_deep.vtkhdf"
    origin, h0, ratios = (0.0, 0.0), 0.5, [4, 4]
    _write(path, BOXES_2D_DEEP, TIMES_2D[:2], NAMES_2D, 2, origin, h0, ratios)
    r = _reader(path)
    for k in (1, 0):
        _check_step(_read_step(r, k), k, TIMES_2D[k], BOXES_2D_DEEP[k], NAMES_2D, 2, origin, h0,
                    ratios)
    with h5py.File(path) as f:   # 2 layers on level 2, not 16
        assert f["VTKHDF/Level2/CellData/pressure"].shape == ((40 * 32 + 40 * 32) * 2,)
    assert vtk_messages.GetOutput() == ""


def test_3d_three_level_series_reads_back_every_step(tmp_path, vtk_messages):
    path = tmp_path / "amr3d.vtkhdf"
    origin, h0 = (0.5, -2.0, 1.0), 0.5
    _write(path, BOXES_3D, TIMES_3D, NAMES_3D, 3, origin, h0, [2, 4])
    r = _reader(path)
    assert r.GetNumberOfSteps() == 3
    assert r.GetOutputInformation(0).Get(
        vtk.vtkStreamingDemandDrivenPipeline.TIME_STEPS()) == tuple(TIMES_3D)
    for k in (2, 0, 1):  # in any order
        amr = _read_step(r, k)
        _check_step(amr, k, TIMES_3D[k], BOXES_3D[k], NAMES_3D, 3, origin, h0, [2, 4])
        assert amr.GetRefinementRatio(0) == 2
        if BOXES_3D[k][2]:
            assert amr.GetRefinementRatio(1) == 4
    assert vtk_messages.GetOutput() == ""


def test_file_layout_follows_the_specification(tmp_path):
    """The groups, datasets and attributes of VTKHDF 2.3's temporal OverlappingAMR, and the
    offsets: boxes counted in boxes, cell data in cells."""
    path = tmp_path / "amr2d.vtkhdf"
    _write(path, BOXES_2D, TIMES_2D, NAMES_2D, 2, (0.0, 0.0), 1.0, [2])
    with h5py.File(path, "r") as f:
        root = f["VTKHDF"]
        assert list(root.attrs["Version"]) == [2, 3]
        assert root.attrs["Type"] == b"OverlappingAMR"
        assert root.attrs["GridDescription"] == b"XYZ"
        assert list(root.attrs["Origin"]) == [0.0, 0.0, 0.0]
        st = root["Steps"]
        assert st.attrs["NSteps"] == 4 and list(st["Values"]) == TIMES_2D
        assert list(st["Level1/NumberOfAMRBoxes"]) == [1, 2, 0, 1]
        assert list(st["Level1/AMRBoxOffsets"]) == [0, 1, 3, 3]
        # level-1 cells (two z layers each in 2D): 8*6*2, 8*6*2 + 8*6*2, then 4*12*2
        assert list(st["Level1/CellDataOffsets/pressure"]) == [0, 96, 288, 288]
        assert root["Level1/CellData/pressure"].shape == (384,)
        assert root["Level1/CellData/velocity"].shape == (384, 3)
        assert root["Level1/AMRBox"][3].tolist() == [2, 5, 2, 13, 0, 1]
        assert list(root["Level0"].attrs["Spacing"]) == [1.0] * 3
        assert list(root["Level1"].attrs["Spacing"]) == [0.5] * 3


def test_vtk_refuses_2d_boxes_with_a_collapsed_z_extent(tmp_path, vtk_messages):
    """Why a 2D hierarchy is extruded in z: VTK 9.7's vtkHDFReader makes every block of an
    OverlappingAMR an XYZ grid, and refuses a block with klo = 0, khi = -1 (an XY plane),
    whatever GridDescription says. If this starts to pass, the extrusion can go."""
    path = tmp_path / "plane.vtkhdf"
    with h5py.File(path, "w") as f:
        root = f.create_group("VTKHDF")
        root.attrs["Version"] = np.array([2, 3])
        root.attrs.create("Type", np.bytes_("OverlappingAMR"),
                          dtype=h5py.string_dtype("ascii", 14))
        root.attrs.create("GridDescription", np.bytes_("XY"), dtype=h5py.string_dtype("ascii", 2))
        root.attrs["Origin"] = np.zeros(3)
        lev = root.create_group("Level0")
        lev.attrs["Spacing"] = np.ones(3)
        lev.create_dataset("AMRBox", data=np.array([[0, 3, 0, 3, 0, -1]]))
        lev.create_group("CellData").create_dataset("q", data=np.arange(16.0))
    r = _reader(path)
    r.Update()
    assert r.GetOutputDataObject(0).GetDataSetAsImageData(0, 0) is None
    assert "Inconsistent types of vtkCartesianGrid" in vtk_messages.GetOutput()


def test_unfinished_series_keeps_the_part_name(tmp_path):
    path = tmp_path / "amr.vtkhdf"
    w = _write(path, BOXES_2D[:2], TIMES_2D[:2], NAMES_2D, 2, (0.0, 0.0), 1.0, [2], close=False)
    assert part(path).exists() and not path.exists()
    w.close(complete=False)
    assert part(path).exists() and not path.exists()
    # an exception inside the context manager leaves it unfinished too
    with pytest.raises(RuntimeError):
        with AMRSeriesWriter(tmp_path / "b.vtkhdf", (0.0, 0.0), 1.0, [2], NAMES_2D, 2) as w:
            w.append(0.0, _series(BOXES_2D[:1], NAMES_2D, 2)[0])
            raise RuntimeError("killed")
    assert part(tmp_path / "b.vtkhdf").exists() and not (tmp_path / "b.vtkhdf").exists()


def test_resume_truncates_to_the_kept_steps(tmp_path, vtk_messages):
    path = tmp_path / "amr.vtkhdf"
    origin, h0, ratios = (0.0, 0.0, 0.0), 0.5, [2, 4]
    _write(path, BOXES_3D, TIMES_3D, NAMES_3D, 3, origin, h0, ratios, close=False).close(
        complete=False)
    # restart from a checkpoint taken after step 0: steps 1 and 2 are written again, other boxes
    w = AMRSeriesWriter(path, origin, h0, ratios, NAMES_3D, 3, resume_steps=1)
    new = [BOXES_3D[0],
           [[((0, 0, 0), (7, 7, 7))], [((8, 8, 8), (13, 11, 15))], [((40, 40, 40), (43, 45, 47))]],
           [[((0, 0, 0), (7, 7, 7))], [((0, 0, 0), (15, 15, 15))]]]
    times = [TIMES_3D[0], 0.15, 0.3]
    levels = _series(new, NAMES_3D, 3)
    with pytest.raises(ParameterError, match="greater than the previous"):
        w.append(TIMES_3D[0], levels[1])
    w.append(times[1], levels[1])
    w.append(times[2], levels[2])
    w.close()
    with h5py.File(path, "r") as f:
        root = f["VTKHDF"]
        for l in range(3):
            n_boxes = sum(len(s[l]) if l < len(s) else 0 for s in new)
            assert root[f"Level{l}/AMRBox"].shape == (n_boxes, 6)
        assert root["Level1/CellData/velocity"].shape == (6 * 4 * 8 + 6 * 4 * 8 + 16 ** 3, 3)
    r = _reader(path)
    assert r.GetNumberOfSteps() == 3
    for k in range(3):
        _check_step(_read_step(r, k), k, times[k], new[k], NAMES_3D, 3, origin, h0, ratios)
    assert vtk_messages.GetOutput() == ""


def test_resume_refuses_what_it_cannot_continue(tmp_path):
    path = tmp_path / "amr.vtkhdf"
    _write(path, BOXES_2D[:2], TIMES_2D[:2], NAMES_2D, 2, (0.0, 0.0), 1.0, [2],
           close=False).close(complete=False)
    with pytest.raises(ValueError, match="holds 2 steps"):
        AMRSeriesWriter(path, (0.0, 0.0), 1.0, [2], NAMES_2D, 2, resume_steps=3)
    with pytest.raises(ValueError, match="names"):
        AMRSeriesWriter(path, (0.0, 0.0), 1.0, [2], {"pressure": 1}, 2, resume_steps=1)
    with pytest.raises(ValueError, match="ratios"):
        AMRSeriesWriter(path, (0.0, 0.0), 1.0, [4], NAMES_2D, 2, resume_steps=1)
    with pytest.raises(ValueError, match="spacing0"):
        AMRSeriesWriter(path, (0.0, 0.0), 2.0, [2], NAMES_2D, 2, resume_steps=1)
    with pytest.raises(FileNotFoundError):
        AMRSeriesWriter(tmp_path / "none.vtkhdf", (0.0, 0.0), 1.0, [2], NAMES_2D, 2,
                        resume_steps=1)
    # resume_steps = 0 keeps nothing: a new series in the same file
    w = AMRSeriesWriter(path, (0.0, 0.0), 1.0, [2], NAMES_2D, 2, resume_steps=0)
    w.append(1.0, _series(BOXES_2D[2:3], NAMES_2D, 2)[0])
    w.close()
    with h5py.File(path, "r") as f:
        assert f["VTKHDF/Steps"].attrs["NSteps"] == 1
        assert f["VTKHDF/Level1/AMRBox"].shape == (0, 6)


def _good():
    return _series(BOXES_2D[:1], NAMES_2D, 2)[0]


def _bad_shape(levels):
    levels[1][0][2]["velocity"] = levels[1][0][2]["velocity"][..., 0]


def _missing(levels):
    del levels[0][1][2]["pressure"]


def _extra(levels):
    levels[0][0][2]["extra"] = levels[0][0][2]["pressure"]


def _lo_hi_3d(levels):
    lo, hi, a = levels[0][0]
    levels[0][0] = (lo + (0,), hi + (0,), a)


def _inverted(levels):
    lo, hi, a = levels[1][0]
    levels[1][0] = (hi, lo, a)


def _float_index(levels):
    lo, hi, a = levels[0][0]
    levels[0][0] = ((0.5, 0), hi, a)


def _complex(levels):
    levels[0][0][2]["pressure"] = levels[0][0][2]["pressure"] * 1j


@pytest.mark.parametrize("spoil, match", [
    (_bad_shape, r"levels\[1\]\[0\]\['velocity'\] must have shape \(8, 6, 2\)"),
    (_missing, r"levels\[0\]\[1\]: arrays must be a mapping with exactly the names"),
    (_extra, r"levels\[0\]\[0\]: arrays must be a mapping with exactly"),
    (_lo_hi_3d, r"levels\[0\]\[0\]: lo and hi must have 2 entries"),
    (_inverted, r"levels\[1\]\[0\]: the box .* holds no cell"),
    (_float_index, r"levels\[0\]\[0\]: lo and hi must be integer"),
    (_complex, r"levels\[0\]\[0\]\['pressure'\] must hold real numbers"),
    (lambda lv: lv.append(lv[1]), r"levels must be a list of 1 to 2 levels"),
    (lambda lv: lv[0].clear(), r"levels\[0\] must hold at least one patch"),
])
def test_append_refuses_bad_patches_and_leaves_the_file(tmp_path, spoil, match):
    path = tmp_path / "amr.vtkhdf"
    w = AMRSeriesWriter(path, (0.0, 0.0), 1.0, [2], NAMES_2D, 2)
    w.append(0.0, _good())
    levels = _good()
    spoil(levels)
    with pytest.raises(ParameterError, match=match):
        w.append(1.0, levels)
    w.append(1.0, _good())  # the refused step wrote nothing
    w.close()
    with h5py.File(path, "r") as f:
        assert f["VTKHDF/Steps"].attrs["NSteps"] == 2
        assert f["VTKHDF/Level1/AMRBox"].shape == (2, 6)
        assert list(f["VTKHDF/Steps/Level1/CellDataOffsets/pressure"]) == [0, 96]


def test_a_level_needs_the_level_below(tmp_path):
    w = AMRSeriesWriter(tmp_path / "a.vtkhdf", (0.0, 0.0, 0.0), 1.0, [2, 2], {"p": 1}, 3)
    lv = _series([[[((0, 0, 0), (3, 3, 3))], [], [((0, 0, 0), (1, 1, 1))]]], {"p": 1}, 3)[0]
    with pytest.raises(ParameterError, match=r"levels\[2\] has patches but levels\[1\] is empty"):
        w.append(0.0, lv)
    with pytest.raises(ParameterError, match="t must be finite"):
        w.append(float("nan"), lv[:1])
    w.close(complete=False)


@pytest.mark.parametrize("kwargs, match", [
    ({"dim": 4}, "dim must be 2 or 3"),
    ({"origin": (0.0, 0.0, 0.0)}, "origin must have 2 entries"),
    ({"spacing0": 0.0}, "spacing0 must be > 0"),
    ({"ratios": [2, 1]}, r"ratios\[1\] must be an integer >= 2"),
    ({"ratios": [2.0]}, r"ratios\[0\] must be an integer >= 2"),
    ({"names": {"u": 3}}, r"names\['u'\] must be 1 or dim = 2"),
    ({"names": {"a/b": 1}}, "without '/' or '.'"),
    ({"names": {"vtkGhostType": 1}}, "vtkGhostType"),
    ({"resume_steps": -1}, "resume_steps must be an integer >= 0"),
])
def test_writer_refuses_bad_arguments(tmp_path, kwargs, match):
    args = {"path": tmp_path / "a.vtkhdf", "origin": (0.0, 0.0), "spacing0": 1.0,
            "ratios": [2], "names": {"p": 1}, "dim": 2} | kwargs
    with pytest.raises(ParameterError, match=match):
        AMRSeriesWriter(**args)
    assert not part(tmp_path / "a.vtkhdf").exists()
