"""Every HDF5 dataset the pipeline writes carries ``units`` and a one-line ``description``.

The walk reads the outputs of the smoke study (``config/smoke.yaml``) that the session's
``smoke_study`` fixture (tests/conftest.py) runs once for the workflow and comparison tests;
it runs nothing of its own.  Restart states (``state_t*.h5``, ``final_state.h5``,
``checkpoint.h5``: the solver's full state for ``--init-from`` and resumption, read back by
:mod:`ib_solver.run.checkpoint` only) are not result files and are not walked.
"""

from pathlib import Path

import h5py
import numpy as np
import pytest

RESTART_STATES = ("state_t", "final_state", "checkpoint")


def _outputs(results: Path) -> list[Path]:
    return sorted(p for p in results.rglob("*") if p.suffix in (".h5", ".vtkhdf")
                  and not p.name.startswith(RESTART_STATES))


def _text(v) -> str:
    return v.decode() if isinstance(v, bytes) else str(v)


def lacking(path: Path) -> list[str]:
    """The datasets of ``path`` without ``units`` or a one-line, non-empty ``description``."""
    bad = []

    def visit(name, obj):
        if not isinstance(obj, h5py.Dataset):
            return
        a = obj.attrs
        if "units" not in a or "description" not in a:
            bad.append(f"{name}: no {'units' if 'units' not in a else 'description'}")
            return
        d = _text(a["description"])
        if not d.strip() or "\n" in d:
            bad.append(f"{name}: description {d!r} is not one line")

    with h5py.File(path, "r") as f:
        f.visititems(visit)
    return bad


def test_every_dataset_of_the_smoke_study_has_units_and_description(smoke_study):
    assert smoke_study.run.returncode == 0, smoke_study.run.stderr[-3000:]
    files = _outputs(smoke_study.results)
    kinds = {p.suffix for p in files}
    assert {".h5", ".vtkhdf"} <= kinds and len(files) > 40, [str(p) for p in files]
    missing = {str(p.relative_to(smoke_study.results)): b for p in files if (b := lacking(p))}
    assert not missing, "\n".join(f"{k}: {v[:5]} ({len(v)} in all)" for k, v in missing.items())


def test_vtk_still_reads_the_annotated_files(smoke_study):
    """The attributes sit on datasets where VTK's reader ignores them: every VTKHDF output
    of the smoke study opens with ``vtkHDFReader`` and has points or cells."""
    vtk = pytest.importorskip("vtk")
    files = [p for p in _outputs(smoke_study.results) if p.suffix == ".vtkhdf"]
    assert files
    for p in files:
        r = vtk.vtkHDFReader()
        r.SetFileName(str(p))
        r.Update()
        out = r.GetOutputDataObject(0)
        assert out is not None, p
        n = (out.GetNumberOfPoints() if hasattr(out, "GetNumberOfPoints") else 0) or (
            out.GetNumberOfCells() if hasattr(out, "GetNumberOfCells") else 0)
        assert n > 0, p


def test_walk_finds_a_dataset_without_attributes(tmp_path):
    """The check itself: a file with an undescribed dataset is reported."""
    p = tmp_path / "x.h5"
    with h5py.File(p, "w") as f:
        f["ok"] = np.zeros(3)
        f["ok"].attrs["units"], f["ok"].attrs["description"] = "m", "a length"
        f["g/bad"] = np.zeros(2)
        f["g/two"] = np.zeros(2)
        f["g/two"].attrs["units"], f["g/two"].attrs["description"] = "1", "two\nlines"
    assert lacking(p) == ["g/bad: no units", "g/two: description 'two\\nlines' is not one line"]


def test_writers_describe_their_datasets(tmp_path):
    """Writers checked directly (no workflow): the kinematics VTKHDF layout, the ib_solver
    diagnostics, the reduced model's run groups and the comparison's tables."""
    from comparison.io import write_tables_h5
    from ib_solver.run.io import write_diagnostics
    from undulate_shared.vtkhdf import write_imagedata_series, write_polydata_series

    write_polydata_series(tmp_path / "p.vtkhdf", [0.0, 1.0], np.zeros((2, 3, 2)),
                          {"velocity": np.zeros((2, 3, 2))}, connect="vertex")
    write_imagedata_series(tmp_path / "i.vtkhdf", [0.0], [0.0, 0.0], [1.0, 1.0],
                           {"pressure": np.zeros((1, 4, 3))})
    write_diagnostics(tmp_path / "d.h5", {"t": [0.0, 1.0], "b0_F": np.zeros((2, 2)),
                                          "field_enstrophy": [1.0]}, {}, {"dim": 2})
    write_tables_h5(tmp_path / "t.h5", {"convergence": ([{"gait": "G0", "resolution": 64,
                                                          "settled": True}],
                                                        ["gait", "resolution", "settled"])})
    for name in ("p.vtkhdf", "i.vtkhdf", "d.h5", "t.h5"):
        assert lacking(tmp_path / name) == [], name
    with h5py.File(tmp_path / "d.h5") as f:
        assert _text(f["series/b0_F"].attrs["units"]) == "N/m"            # per unit span
    with h5py.File(tmp_path / "p.vtkhdf") as f:
        assert _text(f["VTKHDF/Points"].attrs["units"]) == "m"
        assert _text(f["VTKHDF/PointData/velocity"].attrs["units"]) == "m/s"
