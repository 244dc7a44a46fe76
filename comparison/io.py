"""All file input and output of :mod:`comparison` (the only module that opens files).

* Resolved runs: ``summary.json`` and ``diagnostics.h5`` through
  :mod:`ib_solver.run.io`; one vorticity frame of ``fields.vtkhdf`` (VTKHDF
  ImageData, arrays in VTK ``[y, x]`` order, returned as ``(nx, ny)``) and one
  frame of ``points.vtkhdf`` (PolyData, ``(n_points, 3)``).
* 3D runs: one frame of ``fields.vtkhdf`` as a patch hierarchy
  (:func:`read_hierarchy_frame`): the OverlappingAMR series of an adaptive run
  (:class:`ib_solver.run.vtkhdf.AMRSeriesWriter`) or the ImageData series of a
  uniform one, cell arrays returned in ``[x, y, z]`` index order.
* Reduced runs: HDF5 ``/series/{t,tf,U,V}`` and scalar attributes.
* Tables: CSV (header row, one row per record) and HDF5 (one group per
  table, one dataset per column; strings as UTF-8); plotted series as HDF5
  datasets with ``units`` and ``description`` attributes (:func:`write_series_h5`).
* Figures: PNG + PDF.

Every output is written to ``<name>.part`` and renamed when complete.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import h5py
import numpy as np


def _part(path) -> tuple[Path, Path]:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return path, path.with_name(path.name + ".part")


def read_summary(path) -> dict:
    from ib_solver.run.io import read_json

    return read_json(path)


def read_diagnostics(path) -> tuple[dict, dict]:
    from ib_solver.run.io import read_diagnostics as rd

    return rd(path)


def read_field_frame(path, name: str, time: float, tol: float = 1e-6) -> dict:
    """Frame of ``name`` at ``time`` (s) of a 2D field series.

    Returns
    -------
    dict with ``data`` (nx, ny) or (nx, ny, 3), ``origin`` (2,) m (cell 0 centre),
    ``spacing`` (m), ``time`` (the frame's time, s).
    """
    with h5py.File(path, "r") as f:
        root = f["VTKHDF"]
        times = root["Steps"]["Values"][()]
        k = int(np.argmin(np.abs(times - time)))
        if abs(times[k] - time) > tol:
            raise ValueError(f"{path}: no frame at t = {time} (closest {times[k]})")
        off = int(root["Steps"]["PointDataOffsets"][name][k])
        a = root["PointData"][name][off]
        origin = root.attrs["Origin"][:2].astype(float)
        spacing = float(root.attrs["Spacing"][0])
    a = np.asarray(a, float)
    data = a.T if a.ndim == 2 else np.transpose(a, (1, 0, 2))
    return {"data": data, "origin": origin, "spacing": spacing, "time": float(times[k])}


def read_points_frame(path, time: float, tol: float = 1e-6) -> np.ndarray:
    """Lagrangian points (n_points, 3) at ``time`` of a PolyData series."""
    with h5py.File(path, "r") as f:
        root = f["VTKHDF"]
        times = root["Steps"]["Values"][()]
        k = int(np.argmin(np.abs(times - time)))
        if abs(times[k] - time) > tol:
            raise ValueError(f"{path}: no points at t = {time} (closest {times[k]})")
        off = int(root["Steps"]["PointOffsets"][k])
        n = int(root["NumberOfPoints"][k])
        return np.asarray(root["Points"][off:off + n], float)


def _text(v) -> str:
    return v.decode() if isinstance(v, bytes | np.bytes_) else str(v)


def _frame_index(path, times: np.ndarray, time: float, tol: float) -> int:
    if times.size == 0:
        raise ValueError(f"{path}: no frames")
    k = int(np.argmin(np.abs(times - time)))
    if abs(times[k] - time) > tol:
        raise ValueError(f"{path}: no frame at t = {time} (closest {times[k]})")
    return k


def _vtk_to_xyz(flat: np.ndarray, n: tuple) -> np.ndarray:
    """VTK's flat cell (or point) array of a box of ``n = (nx, ny, nz)``, x fastest, as
    ``(nx, ny, nz[, 3])``."""
    a = np.asarray(flat, float).reshape(tuple(reversed(n)) + flat.shape[1:])
    return np.transpose(a, (2, 1, 0) + ((3,) if a.ndim == 4 else ()))


def read_hierarchy_frame(path, names, time: float, tol: float = 1e-6) -> dict:
    """Cell arrays ``names`` at ``time`` (s) of a 3D field series, as a patch hierarchy.

    An adaptive run's OverlappingAMR series gives its levels and patches at that step; a
    uniform run's ImageData series (values at cell centres) gives one level of one patch.

    Returns
    -------
    dict with ``time`` (the frame's, s), ``origin`` (3,) the domain's lower corner (m, the
    corner of cell ``(0, 0, 0)`` of every level) and ``levels``, coarsest first: each
    ``{"spacing": h (m), "patches": [{"lo": (3,) int, "hi": (3,) int (inclusive cell
    indices in the level's index space), name: (nx, ny, nz) or (nx, ny, nz, 3)}]}``.
    """
    names = list(names)
    with h5py.File(path, "r") as f:
        root = f["VTKHDF"]
        kind = _text(root.attrs["Type"])
        times = root["Steps"]["Values"][()]
        k = _frame_index(path, times, time, tol)
        if kind == "ImageData":
            h = np.asarray(root.attrs["Spacing"], float)
            ext = np.asarray(root.attrs["WholeExtent"], int)
            n = tuple(int(ext[2 * a + 1] - ext[2 * a] + 1) for a in range(3))
            if n[2] < 2 or not np.allclose(h, h[0], rtol=1e-12):
                raise ValueError(f"{path}: not a 3D series of cubic cells")
            patch = {"lo": np.zeros(3, int), "hi": np.array(n) - 1}
            for name in names:
                off = int(root["Steps"]["PointDataOffsets"][name][k])
                a = np.asarray(root["PointData"][name][off], float)      # (nz, ny, nx[, 3])
                patch[name] = np.transpose(a, (2, 1, 0) + ((3,) if a.ndim == 4 else ()))
            origin = np.asarray(root.attrs["Origin"], float) - 0.5 * h   # cell 0's corner
            levels = [{"spacing": float(h[0]), "patches": [patch]}]
        elif kind == "OverlappingAMR":
            if "undulate_amr" in f and int(f["undulate_amr"].attrs["dim"]) != 3:
                raise ValueError(f"{path}: a 2D hierarchy (3D series only)")
            origin = np.asarray(root.attrs["Origin"], float)
            levels = []
            steps = root["Steps"]
            for l in range(sum(1 for g in root if g.startswith("Level"))):
                lev, sl = root[f"Level{l}"], steps[f"Level{l}"]
                nb = int(sl["NumberOfAMRBoxes"][k])
                if nb == 0:
                    break
                b0 = int(sl["AMRBoxOffsets"][k])
                rows = np.asarray(lev["AMRBox"][b0:b0 + nb], int)
                data = {}
                for name in names:
                    c0 = int(sl["CellDataOffsets"][name][k])
                    ncell = int(np.sum(np.prod(rows[:, 1::2] - rows[:, 0::2] + 1, axis=1)))
                    data[name] = lev["CellData"][name][c0:c0 + ncell]
                patches, c = [], 0
                for row in rows:
                    lo, hi = row[0::2], row[1::2]
                    n = tuple(int(v) for v in hi - lo + 1)
                    m = int(np.prod(n))
                    p = {"lo": lo.copy(), "hi": hi.copy()}
                    for name in names:
                        p[name] = _vtk_to_xyz(data[name][c:c + m], n)
                    patches.append(p)
                    c += m
                levels.append({"spacing": float(lev.attrs["Spacing"][0]), "patches": patches})
        else:
            raise ValueError(f"{path}: VTKHDF type {kind!r}, not ImageData or OverlappingAMR")
    return {"time": float(times[k]), "origin": origin, "levels": levels}


def write_series_h5(path, groups: dict, attrs=None) -> Path:
    """Plotted data: ``{group: {name: (array, units, description)}}``, one dataset per
    name with attributes ``units`` and ``description``; ``attrs`` on the file."""
    path, tmp = _part(path)
    with h5py.File(tmp, "w") as f:
        for g, datasets in groups.items():
            grp = f.create_group(g)
            for name, (data, units, description) in datasets.items():
                ds = grp.create_dataset(name, data=np.asarray(data, float))
                ds.attrs["units"] = str(units)
                ds.attrs["description"] = str(description)
        for k, v in (attrs or {}).items():
            f.attrs[k] = json.dumps(v) if isinstance(v, dict | list) else v
    tmp.replace(path)
    return path


def write_reduced(path, run: dict) -> Path:
    """Reduced-model run: arrays under ``/series``, scalars as attributes."""
    path, tmp = _part(path)
    with h5py.File(tmp, "w") as f:
        g = f.create_group("series")
        for k, v in run.items():
            if isinstance(v, np.ndarray):
                g.create_dataset(k, data=v)
            else:
                f.attrs[k] = v
    tmp.replace(path)
    return path


def read_reduced(path) -> dict:
    with h5py.File(path, "r") as f:
        out = {k: f["series"][k][()] for k in f["series"]}
        out.update({k: (v.item() if hasattr(v, "item") else v) for k, v in f.attrs.items()})
    return out


def write_json(path, obj) -> Path:
    from kinematics.cli_output import _jsonable

    path, tmp = _part(path)
    tmp.write_text(json.dumps(_jsonable(obj), indent=1))
    tmp.replace(path)
    return path


def read_json(path) -> dict:
    with open(path) as fh:
        return json.load(fh)


def read_csv(path) -> list[dict]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def write_csv(path, rows: list[dict], columns: list[str]) -> Path:
    path, tmp = _part(path)
    with open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=columns, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({c: _cell(r.get(c)) for c in columns})
    tmp.replace(path)
    return path


def _cell(v):
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, list | tuple):
        return json.dumps(v)
    return "" if v is None else v


def write_tables_h5(path, tables: dict[str, tuple[list[dict], list[str]]], attrs=None) -> Path:
    """HDF5 with one group per table (``{name: (rows, columns)}``), one dataset per column."""
    path, tmp = _part(path)
    with h5py.File(tmp, "w") as f:
        for name, (rows, cols) in tables.items():
            g = f.create_group(name)
            for c in cols:
                vals = [r.get(c) for r in rows]
                if all(isinstance(v, bool | np.bool_) for v in vals) and vals:
                    g.create_dataset(c, data=np.array(vals, bool))
                elif all(isinstance(v, int | float | np.number) and not isinstance(v, bool)
                         or v is None for v in vals):
                    g.create_dataset(c, data=np.array([np.nan if v is None else v for v in vals],
                                                      float))
                else:
                    g.create_dataset(c, data=np.array([str(_cell(v)) for v in vals], dtype=object),
                                     dtype=h5py.string_dtype())
        for k, v in (attrs or {}).items():
            f.attrs[k] = json.dumps(v) if isinstance(v, dict | list) else v
    tmp.replace(path)
    return path


def save_figure(fig, png, pdf=None, dpi: int = 150) -> None:
    for p in (png, pdf):
        if p is None:
            continue
        p, tmp = _part(p)
        fig.savefig(tmp, dpi=dpi, format=p.suffix.lstrip("."))
        tmp.replace(p)


def copy_file(src, dst) -> Path:
    import shutil

    dst, tmp = _part(dst)
    shutil.copyfile(src, tmp)
    tmp.replace(dst)
    return dst
