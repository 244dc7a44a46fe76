"""File output of the analysis targets (Figs. 4-9, 12): HDF5 data and PNG/PDF figures.

The only module of the analyses that opens files.  Every file is written to
``<path>.part`` and renamed at the end, so an interrupted run leaves nothing that looks
complete.  HDF5 layout: one group per item of the nested dict; NumPy arrays and scalars
become datasets, strings become attributes; a ``units`` dict in a group becomes the
``units`` attribute of the datasets it names.
"""

from __future__ import annotations

import json
import os
from typing import Any

import h5py
import numpy as np


def _write_group(g: h5py.Group, data: dict[str, Any]) -> None:
    units = data.get("units", {})
    for key, val in data.items():
        if key == "units":
            continue
        if isinstance(val, dict):
            _write_group(g.create_group(key), val)
        elif isinstance(val, str):
            g.attrs[key] = val
        elif val is None:
            g.attrs[key] = "none"
        else:
            arr = np.asarray(val)
            if arr.dtype == object:
                g.attrs[key] = json.dumps(val, default=str)
                continue
            ds = g.create_dataset(key, data=arr)
            if key in units:
                ds.attrs["units"] = units[key]


def write_h5(path: str, data: dict[str, Any], attrs: dict[str, Any] | None = None) -> None:
    """Write a nested dict of arrays to HDF5 at ``path`` (atomically via ``.part``)."""
    part = f"{path}.part"
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with h5py.File(part, "w") as f:
        for k, v in (attrs or {}).items():
            f.attrs[k] = v if isinstance(v, str | int | float) else json.dumps(v, default=str)
        _write_group(f, data)
    os.replace(part, path)


def read_h5(path: str) -> dict[str, Any]:
    """Read back what :func:`write_h5` wrote (datasets as arrays, attributes as values)."""
    def rec(g):
        out: dict[str, Any] = dict(g.attrs)
        for k, v in g.items():
            out[k] = rec(v) if isinstance(v, h5py.Group) else v[()]
        return out

    with h5py.File(path, "r") as f:
        return rec(f)


def save_figure(fig, png: str, pdf: str, dpi: int = 150) -> None:
    """Save a matplotlib figure as PNG and PDF (atomically via ``.part``) and close it."""
    import matplotlib.pyplot as plt

    for path, fmt in ((png, "png"), (pdf, "pdf")):
        os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
        part = f"{path}.part"
        fig.savefig(part, format=fmt, dpi=dpi, bbox_inches="tight")
        os.replace(part, path)
    plt.close(fig)
