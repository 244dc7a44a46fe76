"""File input and output of :mod:`ib_solver` (with :mod:`ib_solver.run.vtkhdf`, which
writes the field and point series, the only modules that open files).

* Case configuration: YAML (:func:`read_yaml`).
* Diagnostics time series and the run summary: HDF5 (:func:`write_diagnostics`).
* Checkpoints: HDF5 holding a nested tree of arrays/scalars/None/lists
  (:func:`write_checkpoint`, :func:`read_checkpoint`); values are stored at
  full precision, so a restart reproduces the run bit for bit.
* JSON and CSV tables.

Every output is written to ``<name>.part`` and renamed when complete (:func:`part`,
:func:`finish`), so an aborted run leaves nothing that looks complete.
"""

from __future__ import annotations

import json
from pathlib import Path

import h5py
import numpy as np


def read_yaml(path) -> dict:
    """Read a YAML mapping from ``path``."""
    import yaml

    with open(path) as fh:
        data = yaml.safe_load(fh)
    return data or {}


def part(path) -> Path:
    """The in-progress name ``<path>.part``."""
    path = Path(path)
    return path.with_name(path.name + ".part")


def finish(path) -> Path:
    """Rename ``<path>.part`` to ``path``."""
    part(path).replace(path)
    return Path(path)


def _write_tree(g: h5py.Group, obj) -> None:
    for k, v in obj.items():
        k = str(k)
        if v is None:
            sub = g.create_group(k)
            sub.attrs["__kind__"] = "none"
        elif isinstance(v, dict):
            sub = g.create_group(k)
            sub.attrs["__kind__"] = "dict"
            _write_tree(sub, v)
        elif isinstance(v, list | tuple):
            sub = g.create_group(k)
            sub.attrs["__kind__"] = "list"
            sub.attrs["__len__"] = len(v)
            _write_tree(sub, {str(i): x for i, x in enumerate(v)})
        elif isinstance(v, str):
            g.attrs[k] = v
        else:
            g.create_dataset(k, data=np.asarray(v))


def _read_tree(g: h5py.Group):
    kind = g.attrs.get("__kind__", "dict")
    if kind == "none":
        return None
    out = {k: (_read_tree(v) if isinstance(v, h5py.Group) else _read_value(v))
           for k, v in g.items()}
    for k, v in g.attrs.items():
        if not k.startswith("__"):
            out[k] = v if not isinstance(v, bytes) else v.decode()
    if kind == "list":
        return [out[str(i)] for i in range(int(g.attrs["__len__"]))]
    return out


def _read_value(ds: h5py.Dataset):
    a = ds[()]
    if isinstance(a, np.ndarray):
        return a
    return a.item() if hasattr(a, "item") else a


def write_checkpoint(path, tree: dict) -> Path:
    """Write a checkpoint tree (nested dict of arrays/scalars/str/None/lists) atomically."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with h5py.File(part(path), "w") as f:
        _write_tree(f, tree)
    return finish(path)


def read_checkpoint(path) -> dict:
    """Read a checkpoint written by :func:`write_checkpoint`."""
    with h5py.File(path, "r") as f:
        return _read_tree(f)


def write_diagnostics(path, series: dict, summary: dict, config: dict) -> Path:
    """Diagnostics HDF5: ``/series/<name>`` arrays, ``summary`` and ``config`` as JSON attributes."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with h5py.File(part(path), "w") as f:
        g = f.create_group("series")
        for k, v in series.items():
            g.create_dataset(k, data=np.asarray(v, dtype=float))
        from kinematics.cli_output import _jsonable

        f.attrs["summary"] = json.dumps(_jsonable(summary))
        f.attrs["config"] = json.dumps(_jsonable(config))
    return finish(path)


def read_diagnostics(path) -> tuple[dict, dict]:
    """Read :func:`write_diagnostics` output: (series, summary)."""
    with h5py.File(path, "r") as f:
        series = {k: f["series"][k][()] for k in f["series"]}
        summary = json.loads(f.attrs["summary"])
    return series, summary


def read_history(path) -> tuple[dict, dict]:
    """The recorded time series and configuration of any run file: a checkpoint, a kept
    state or final state (``history``, ``config_json``) or ``diagnostics.h5`` (``series``,
    ``config``). Returns ``(series, config)``; reads none of a checkpoint's fields."""
    with h5py.File(path, "r") as f:
        if "history" in f:
            series = {k: np.asarray(v) for k, v in _read_tree(f["history"]).items()}
            cfg = f.attrs["config_json"]
        elif "series" in f:
            series = {k: f["series"][k][()] for k in f["series"]}
            cfg = f.attrs.get("config", "{}")
        else:
            raise ValueError(f"{path} is neither a checkpoint nor a diagnostics file of "
                             "ib_solver (no 'history' or 'series' group)")
    return series, json.loads(cfg.decode() if isinstance(cfg, bytes) else cfg)


def write_json(path, obj: dict) -> Path:
    """Write ``obj`` as JSON (atomically)."""
    from kinematics.cli_output import _jsonable

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    part(path).write_text(json.dumps(_jsonable(obj), indent=1))
    return finish(path)


def read_json(path) -> dict:
    """Read a JSON object."""
    with open(path) as fh:
        return json.load(fh)


def write_csv(path, rows: list[dict], columns: list[str]) -> Path:
    """Write ``rows`` as CSV with the given ``columns`` (atomically)."""
    import csv

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(part(path), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=columns, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in columns})
    return finish(path)
