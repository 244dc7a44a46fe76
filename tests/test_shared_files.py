"""The shared base's atomic writes, (units, description) catalogues and VTKHDF reader
(:mod:`undulate_shared.files`, :mod:`undulate_shared.catalogue`, :mod:`undulate_shared.vtkhdf`)."""

import numpy as np
import pytest

from undulate_shared.catalogue import Catalogue
from undulate_shared.files import atomic_path, finish, part_path, write_text
from undulate_shared.vtkhdf import read_polydata_series, write_polydata_series


def test_atomic_path_renames_on_success(tmp_path):
    target = tmp_path / "sub" / "a.txt"
    with atomic_path(target) as tmp:
        assert tmp == part_path(target) and tmp.parent == target.parent
        tmp.write_text("done")
        assert not target.exists()
    assert target.read_text() == "done" and not part_path(target).exists()


def test_atomic_path_failure_leaves_the_old_file_and_no_part(tmp_path):
    target = tmp_path / "a.txt"
    write_text(target, "old")
    with pytest.raises(RuntimeError, match="boom"):
        with atomic_path(target) as tmp:
            tmp.write_text("half")
            raise RuntimeError("boom")
    assert target.read_text() == "old"
    assert list(tmp_path.iterdir()) == [target]


def test_nested_atomic_paths_fail_together(tmp_path):
    a, b = tmp_path / "a.csv", tmp_path / "b.h5"
    with pytest.raises(ValueError):
        with atomic_path(a) as ta:
            ta.write_text("a")
            with atomic_path(b) as tb:
                tb.write_text("b")
                raise ValueError("second file failed")
    assert list(tmp_path.iterdir()) == []


def test_part_path_and_finish(tmp_path):
    target = tmp_path / "s.vtkhdf"
    part_path(target).write_text("series")
    assert finish(target) == target and target.read_text() == "series"
    assert not part_path(target).exists()


def test_catalogue_looks_up_the_longest_suffix_first():
    cat = Catalogue("test.CAT", {"residual": ("1", "any residual"),
                                 "periodic/residual": ("1", "residual of the periodic solve")})
    assert cat.lookup("/a/periodic/residual") == ("1", "residual of the periodic solve")
    assert cat.lookup("b/residual") == ("1", "any residual")
    assert cat.lookup("nothing") is None and cat.attrs("nothing") == {}
    assert cat.attrs("residual") == {"units": "1", "description": "any residual"}
    assert list(cat) == ["residual", "periodic/residual"] and cat["residual"][0] == "1"
    with pytest.raises(KeyError, match="nothing: no units and description in test.CAT"):
        cat.describe("nothing")


@pytest.mark.parametrize("value", [("m",), ("m", ""), ("m", "two\nlines"), ("m", 3)])
def test_catalogue_refuses_a_bad_entry(value):
    with pytest.raises(ValueError, match=r"test.CAT\['x'\]"):
        Catalogue("test.CAT", {"x": value})


def test_polydata_series_reads_back_and_a_failed_write_leaves_nothing(tmp_path):
    pts = np.random.default_rng(2).random((3, 4, 2))
    vel = np.ones((3, 4, 2))
    path = write_polydata_series(tmp_path / "p.vtkhdf", [0.0, 0.5, 1.0], pts, {"velocity": vel},
                                 point_data_attrs={"velocity": {"units": "m/s",
                                                                "description": "velocity"}})
    back = read_polydata_series(path)
    np.testing.assert_allclose(back["t"], [0.0, 0.5, 1.0])
    np.testing.assert_allclose(back["X"][..., :2], pts)
    np.testing.assert_allclose(back["point_data"]["velocity"][..., :2], vel)
    assert back["attrs"]["velocity"]["units"] == "m/s"
    with pytest.raises(ValueError, match="point_data"):
        write_polydata_series(tmp_path / "bad.vtkhdf", [0.0, 0.5, 1.0], pts,
                              {"velocity": np.ones((3, 5, 2))})
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.vtkhdf"]
