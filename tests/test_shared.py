"""Shared infrastructure: parameter validation, JSON CLI output and the VTKHDF writers."""

import io
import json
from contextlib import redirect_stdout

import numpy as np
import pytest

from undulate_shared.cli import emit
from undulate_shared.validation import (
    ParameterError,
    parse_assignment,
    reject_unknown_keys,
    require_choice,
    require_int,
    require_range,
)
from undulate_shared.vtkhdf import write_imagedata_series, write_polydata_series

vtk = pytest.importorskip("vtk")
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402


def test_range_message_names_parameter_and_interval():
    with pytest.raises(ParameterError, match=r"tau_tail must be in \[1.4, 1.73\], got 2"):
        require_range("tau_tail", 2, 1.4, 1.73)
    with pytest.raises(ParameterError, match=r"E must be in \(0, inf\)"):
        require_range("E", 0.0, 0.0, None, lo_open=True)
    assert require_range("x", 1.5, 1.0, 2.0) == 1.5
    with pytest.raises(ParameterError, match="finite"):
        require_range("x", float("nan"))


def test_int_choice_and_unknown_keys():
    with pytest.raises(ParameterError, match=r"N must be an integer in \[2, inf\]"):
        require_int("N", 1, 2)
    with pytest.raises(ParameterError, match="N must be an integer"):
        require_int("N", 2.5, 2)
    with pytest.raises(ParameterError, match="drag must be one of"):
        require_choice("drag", "stokes", ("taylor", "lighthill"))
    with pytest.raises(ParameterError, match="unknown key.*colour"):
        reject_unknown_keys("Body", {"colour": 1, "N": 2}, ["N"])
    assert parse_assignment("B=0.00123") == ("B", 0.00123)
    with pytest.raises(ParameterError):
        parse_assignment("B0.1")


def test_emit_json_is_one_object():
    buf = io.StringIO()
    with redirect_stdout(buf):
        emit({"alpha": np.float64(0.5), "params": np.arange(3), "bad": float("nan")}, True)
    lines = buf.getvalue().splitlines()
    assert len(lines) == 1
    assert json.loads(lines[0]) == {"alpha": 0.5, "params": [0, 1, 2], "bad": None}


def _read(path, step):
    r = vtk.vtkHDFReader()
    r.SetFileName(str(path))
    r.UpdateInformation()
    r.SetStep(step)
    r.Update()
    return r, r.GetOutput()


def test_polydata_series_round_trip(tmp_path):
    times = np.array([0.0, 0.25, 0.5])
    s = np.linspace(0.0, 1.0, 7)
    pts = np.stack([np.stack([s, 0.1 * k * s**2], axis=-1) for k in range(3)])
    vel = np.stack([np.stack([0 * s, 0.1 * s**2 + k], axis=-1) for k in range(3)])
    path = write_polydata_series(tmp_path / "b.vtkhdf", times, pts, {"velocity": vel})
    for k in range(3):
        r, out = _read(path, k)
        assert r.GetNumberOfSteps() == 3
        assert out.GetNumberOfPoints() == 7 and out.GetNumberOfLines() == 1
        got = vtk_to_numpy(out.GetPoints().GetData())
        np.testing.assert_allclose(got[:, :2], pts[k])
        np.testing.assert_allclose(vtk_to_numpy(out.GetPointData().GetArray("velocity"))[:, :2], vel[k])
    assert not (tmp_path / "b.vtkhdf.part").exists()


def test_polydata_vertices(tmp_path):
    pts = np.random.default_rng(0).random((2, 5, 3))
    path = write_polydata_series(tmp_path / "p.vtkhdf", [0.0, 1.0], pts, connect="vertex")
    _, out = _read(path, 1)
    assert out.GetNumberOfVerts() == 5
    np.testing.assert_allclose(vtk_to_numpy(out.GetPoints().GetData()), pts[1])


@pytest.mark.parametrize("shape", [(6, 4), (5, 4, 3)])
def test_imagedata_series_round_trip(tmp_path, shape):
    dim = len(shape)
    rng = np.random.default_rng(1)
    scal = rng.random((2, *shape))
    vec = rng.random((2, *shape, dim))
    path = write_imagedata_series(tmp_path / "f.vtkhdf", [0.0, 0.5], [0.1] * dim, [0.2] * dim,
                                  {"p": scal, "u": vec})
    _, out = _read(path, 1)
    assert out.GetDimensions()[:dim] == shape
    # VTK stores x fastest: flatten in Fortran order of [x, y, z].
    np.testing.assert_allclose(vtk_to_numpy(out.GetPointData().GetArray("p")), scal[1].ravel(order="F"))
    u = vtk_to_numpy(out.GetPointData().GetArray("u"))
    np.testing.assert_allclose(u[:, :dim], vec[1].reshape(-1, dim, order="F"))
    # a sample point at index (1, 2, ...) sits at origin + index * spacing
    np.testing.assert_allclose(out.GetPoint(1 + shape[0] * 2)[:2], [0.1 + 0.2, 0.1 + 0.4])
