"""File input and output of :mod:`ib_solver` (with :mod:`ib_solver.run.vtkhdf`, which
writes the field and point series, the only modules that open files).

* Case configuration: YAML (:func:`read_yaml`).
* Diagnostics time series and the run summary: HDF5 (:func:`write_diagnostics`).
* Checkpoints: HDF5 holding a nested tree of arrays/scalars/None/lists
  (:func:`write_checkpoint`, :func:`read_checkpoint`); values are stored at
  full precision, so a restart reproduces the run bit for bit.
* JSON and CSV tables.

Every output is written to ``<name>.part`` and renamed when complete
(:func:`undulate_shared.files.atomic_path`), so an aborted run leaves nothing that looks
complete.
"""

from __future__ import annotations

import json
from pathlib import Path

import h5py
import numpy as np

from undulate_shared.cli import jsonable
from undulate_shared.files import atomic_path, write_text


def read_yaml(path) -> dict:
    """Read a YAML mapping from ``path``."""
    import yaml

    with open(path) as fh:
        data = yaml.safe_load(fh)
    return data or {}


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
    with atomic_path(path) as tmp, h5py.File(tmp, "w") as f:
        _write_tree(f, tree)
    return path


def read_checkpoint(path) -> dict:
    """Read a checkpoint written by :func:`write_checkpoint`."""
    with h5py.File(path, "r") as f:
        return _read_tree(f)


#: ``units`` and ``description`` of the diagnostics series (:func:`series_metadata`), by name
#: pattern (``{i}`` a body's index); 2D forces, torques and energies are per unit span
#: (units by dimension where they differ)
SERIES_METADATA = {
    "t": ("s", "time of each recorded step"),
    "b{i}_centre": ("m", "body {i}'s centre of mass, lab frame, per axis"),
    "b{i}_V": ("m/s", "body {i}'s centre-of-mass velocity, lab frame, per axis"),
    "b{i}_angle": ("rad", "body {i}'s rigid rotation angle (2D: integrated angular velocity)"),
    "b{i}_omega": ("rad/s", "body {i}'s angular velocity (2D: about z; 3D: per axis)"),
    "b{i}_F": ({2: "N/m", 3: "N"}, "hydrodynamic force of the fluid on body {i}, per axis"),
    "b{i}_T": ({2: "N", 3: "N m"}, "hydrodynamic torque of the fluid on body {i} about its "
                                   "centre"),
    "frame_W": ("m/s", "velocity of the following frame along x, lab frame"),
    "frame_S": ("m", "origin of the following frame along x, lab frame"),
    "field_t": ("s", "time of each field diagnostic (every output.field_diag_every steps)"),
    "field_div_max": ("1/s", "max |D u| of the velocity after the constraint correction"),
    "field_kinetic_energy": ({2: "J/m", 3: "J"}, "fluid kinetic energy (rho/2) sum u^2 dV"),
    "field_enstrophy": ({2: "m^2/s^2", 3: "m^3/s^2"}, "enstrophy (1/2) sum |omega|^2 dV"),
}


def series_metadata(name: str, dim: int = 2) -> tuple[str, str] | None:
    """``(units, description)`` of a diagnostics series of a ``dim``-dimensional run
    (:data:`SERIES_METADATA`), or None for a name it does not know."""
    import re

    for pattern, (units, text) in SERIES_METADATA.items():
        m = re.fullmatch(re.escape(pattern).replace(r"\{i\}", r"(\d+)"), name)
        if m:
            i = m.group(1) if m.groups() else ""
            return (units[int(dim)] if isinstance(units, dict) else units), text.replace("{i}", i)
    return None


def write_diagnostics(path, series: dict, summary: dict, config: dict) -> Path:
    """Diagnostics HDF5: ``/series/<name>`` arrays (each with ``units`` and ``description``,
    :data:`SERIES_METADATA`), ``summary`` and ``config`` as JSON attributes."""
    path = Path(path)
    with atomic_path(path) as tmp, h5py.File(tmp, "w") as f:
        g = f.create_group("series")
        for k, v in series.items():
            ds = g.create_dataset(k, data=np.asarray(v, dtype=float))
            meta = series_metadata(k, int((config or {}).get("dim", 2)))
            if meta is not None:
                ds.attrs["units"], ds.attrs["description"] = meta
        f.attrs["summary"] = json.dumps(jsonable(summary))
        f.attrs["config"] = json.dumps(jsonable(config))
    return path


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
    return write_text(path, json.dumps(jsonable(obj), indent=1))


def read_json(path) -> dict:
    """Read a JSON object."""
    with open(path) as fh:
        return json.load(fh)


def write_csv(path, rows: list[dict], columns: list[str]) -> Path:
    """Write ``rows`` as CSV with the given ``columns`` (atomically)."""
    import csv

    path = Path(path)
    with atomic_path(path) as tmp, open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=columns, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in columns})
    return path
