"""All file input and output of :mod:`comparison` (the only module that opens files).

* Resolved runs: ``summary.json`` and ``diagnostics.h5`` through
  :mod:`ib_solver.run.io`; one vorticity frame of ``fields.vtkhdf`` (VTKHDF
  ImageData, arrays in VTK ``[y, x]`` order, returned as ``(nx, ny)``) and one
  frame of ``points.vtkhdf`` (PolyData, ``(n_points, 3)``).
* Reduced runs: HDF5 ``/series/{t,tf,U,V}`` and scalar attributes.
* Tables: CSV (header row, one row per record) and HDF5 (one group per
  table, one dataset per column; strings as UTF-8).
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
