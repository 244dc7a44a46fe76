"""File input/output of the kinematics package (the only module that opens files).

* Optimisation results: JSON (the whole results dict of
  :func:`kinematics.optimise.run`) and HDF5 (the same numbers as arrays:
  ``/local/params`` (5,), ``/global/params`` (n_max, 5), ``/global/alpha``,
  ``/global/alpha_<frame>``, ``/global/min_distance``, ``/global/n_hits``,
  ``/named_gaits/<name>/params``; the JSON text in the root attribute
  ``results_json``).
* α table: CSV (one row per gait and frame) and HDF5 (``/<gait>/params``,
  ``/<gait>/alpha_<frame>``, ``/<gait>/alpha_chain_<frame>``).
* Backbone time series: VTKHDF PolyData via :mod:`kinematics.vtkhdf`.
* Figures: PNG and PDF.

Every file is written to ``<name>.part`` and renamed when complete.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import h5py
import numpy as np

from kinematics.cli_output import _jsonable
from kinematics.curvature_law import PARAM_NAMES
from kinematics.frames import FRAMES
from kinematics.vtkhdf import write_polydata_series


def _part(path) -> tuple[Path, Path]:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return path, path.with_name(path.name + ".part")


def _pvec(params: dict) -> np.ndarray:
    return np.array([params[n] for n in PARAM_NAMES], dtype=float)


def write_optimise_results(results: dict, json_path, h5_path=None) -> None:
    """Save :func:`kinematics.optimise.run` results as JSON (and HDF5)."""
    text = json.dumps(_jsonable(results), indent=2)
    path, tmp = _part(json_path)
    tmp.write_text(text + "\n")
    if h5_path is not None:
        hpath, htmp = _part(h5_path)
        with h5py.File(htmp, "w") as f:
            f.attrs["results_json"] = text
            f.attrs["param_names"] = ",".join(PARAM_NAMES)
            f.attrs["units_alpha"] = "L*f"
            f.attrs["frame"] = results["frame"]
            g = f.create_group("local")
            g["params"] = _pvec(results["local"]["params"])
            g["alpha"] = results["local"]["alpha"]
            glob = results.get("global")
            if glob:
                gg = f.create_group("global")
                mx = glob["local_maxima"]
                gg["params"] = np.array([_pvec(m["params"]) for m in mx])
                gg["alpha"] = np.array([m["alpha"] for m in mx])
                for fr in FRAMES:
                    gg[f"alpha_{fr}"] = np.array([m["alpha_by_frame"][fr] for m in mx])
                gg["min_distance"] = np.array([m["min_distance"] for m in mx])
                gg["n_hits"] = np.array([m["n_hits"] for m in mx], dtype="i8")
            ng = f.create_group("named_gaits")
            for name, v in results["named_gaits"].items():
                sub = ng.create_group(name)
                sub["params"] = _pvec(v["params"])
                sub["alpha"] = v["alpha"]
        htmp.replace(hpath)
    tmp.replace(path)


def read_optimise_results(path) -> dict:
    """Load an ``optimise.json`` (or the HDF5 file's embedded JSON)."""
    path = Path(path)
    if path.suffix in (".h5", ".hdf5"):
        with h5py.File(path, "r") as f:
            return json.loads(f.attrs["results_json"])
    return json.loads(path.read_text())


def write_alpha_table(rows: list[dict], csv_path, h5_path) -> None:
    """Write α rows (``gait``, the 5 params, ``frame``, ``alpha``, ``alpha_chain``).

    ``rows`` come from :func:`kinematics.tables.alpha_table`.
    """
    cols = ["gait", *PARAM_NAMES, "frame", "alpha", "alpha_chain", "n_chain"]
    path, tmp = _part(csv_path)
    with open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=cols)
        w.writeheader()
        for r in rows:
            w.writerow({c: r[c] for c in cols})
    hpath, htmp = _part(h5_path)
    with h5py.File(htmp, "w") as f:
        f.attrs["units_alpha"] = "L*f"
        f.attrs["param_names"] = ",".join(PARAM_NAMES)
        for r in rows:
            g = f.require_group(r["gait"])
            if "params" not in g:
                g["params"] = np.array([r[n] for n in PARAM_NAMES], dtype=float)
                g.attrs["n_chain"] = r["n_chain"]
            g[f"alpha_{r['frame']}"] = r["alpha"]
            g[f"alpha_chain_{r['frame']}"] = r["alpha_chain"]
    htmp.replace(hpath)
    tmp.replace(path)


def write_backbone_vtkhdf(path, state, kappa=None) -> Path:
    """Backbone series (``MidlineState`` with arrays ``(n_t, n_s)``) as VTKHDF PolyData.

    Point data: ``velocity`` (x_t, y_t, 0), ``theta``, ``theta_t``, ``s`` and,
    if given, ``kappa`` (``(n_t, n_s)``).
    """
    t = np.atleast_1d(state.t)
    pts = np.stack([state.x, state.y], -1)
    pdata = {
        "velocity": np.stack([state.x_t, state.y_t], -1),
        "theta": state.theta,
        "theta_t": state.theta_t,
        "s": np.broadcast_to(state.s, state.x.shape),
    }
    if kappa is not None:
        pdata["kappa"] = kappa
    return write_polydata_series(path, t, pts, pdata, connect="line")


def save_figure(fig, png_path, pdf_path, dpi: int = 150) -> None:
    """Save a matplotlib figure as PNG and PDF (atomically)."""
    for p, fmt in ((png_path, "png"), (pdf_path, "pdf")):
        path, tmp = _part(p)
        fig.savefig(tmp, format=fmt, dpi=dpi, bbox_inches="tight")
        tmp.replace(path)
