"""File input/output of the kinematics package (the only module that opens files).

* Optimisation results: JSON (the whole results dict of
  :func:`kinematics.optimise.run`) and HDF5 (the same numbers as arrays:
  ``/local/params`` (5,), ``/global/params`` (n_max, 5), ``/global/alpha``,
  ``/global/alpha_<frame>``, ``/global/min_distance``, ``/global/n_hits``,
  ``/named_gaits/<name>/params``; the JSON text in the root attribute
  ``results_json``).
* α table: CSV (one row per gait and frame) and HDF5 (``/<gait>/params``,
  ``/<gait>/alpha_<frame>``, ``/<gait>/alpha_chain_<frame>``).
* Backbone time series: VTKHDF PolyData via :mod:`undulate_shared.vtkhdf`.
* Figures: PNG and PDF.

Every file is written to ``<name>.part`` and renamed when complete
(:func:`undulate_shared.files.atomic_path`).
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import h5py
import numpy as np

from kinematics.curvature_law import PARAM_NAMES
from kinematics.frames import FRAMES
from undulate_shared.cli import jsonable
from undulate_shared.files import atomic_path
from undulate_shared.vtkhdf import write_polydata_series


def _pvec(params: dict) -> np.ndarray:
    return np.array([params[n] for n in PARAM_NAMES], dtype=float)


#: units of a gait's five parameters ``(K0, K1, K2, K3, tau_tail)`` as stored
_PARAM_UNITS = "K0-K3: 1/L (curvature times body length); tau_tail: 1"


def _put(g: h5py.Group, name: str, data, units: str, description: str) -> None:
    """A dataset with its ``units`` and ``description`` attributes."""
    ds = g.create_dataset(name, data=data)
    ds.attrs["units"], ds.attrs["description"] = units, description


def write_optimise_results(results: dict, json_path, h5_path=None) -> None:
    """Save :func:`kinematics.optimise.run` results as JSON (and HDF5)."""
    text = json.dumps(jsonable(results), indent=2)
    # the HDF5 file is renamed into place first, then the JSON; a failure removes both
    with atomic_path(json_path) as tmp:
        tmp.write_text(text + "\n")
        if h5_path is not None:
            _write_optimise_h5(results, text, h5_path)


def _write_optimise_h5(results: dict, text: str, h5_path) -> None:
    with atomic_path(h5_path) as htmp, h5py.File(htmp, "w") as f:
        f.attrs["results_json"] = text
        f.attrs["param_names"] = ",".join(PARAM_NAMES)
        f.attrs["units_alpha"] = "L*f"
        f.attrs["frame"] = results["frame"]
        fr0 = results["frame"]
        g = f.create_group("local")
        _put(g, "params", _pvec(results["local"]["params"]), _PARAM_UNITS,
             f"gait parameters ({', '.join(PARAM_NAMES)}) of the local optimum from G0")
        _put(g, "alpha", results["local"]["alpha"], "L*f",
             f"alpha of the local optimum, {fr0} frame")
        glob = results.get("global")
        if glob:
            gg = f.create_group("global")
            mx = glob["local_maxima"]
            _put(gg, "params", np.array([_pvec(m["params"]) for m in mx]), _PARAM_UNITS,
                 "gait parameters of each distinct local maximum of the global search, "
                 "one row each")
            _put(gg, "alpha", np.array([m["alpha"] for m in mx]), "L*f",
                 f"alpha of each local maximum, {fr0} frame (the optimised one)")
            for fr in FRAMES:
                _put(gg, f"alpha_{fr}", np.array([m["alpha_by_frame"][fr] for m in mx]),
                     "L*f", f"alpha of each local maximum in the {fr} frame")
            _put(gg, "min_distance", np.array([m["min_distance"] for m in mx]), "L",
                 "smallest self-contact distance of the body over the period (the "
                 "optimiser's constraint, >= its clearance) of each maximum")
            _put(gg, "n_hits", np.array([m["n_hits"] for m in mx], dtype="i8"), "1",
                 "number of starts that converged to each maximum")
        ng = f.create_group("named_gaits")
        for name, v in results["named_gaits"].items():
            sub = ng.create_group(name)
            _put(sub, "params", _pvec(v["params"]), _PARAM_UNITS,
                 f"gait parameters of {name}")
            _put(sub, "alpha", v["alpha"], "L*f", f"alpha of {name}, {fr0} frame")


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
    # the HDF5 file is renamed into place first, then the CSV; a failure removes both
    with atomic_path(csv_path) as tmp:
        with open(tmp, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=cols)
            w.writeheader()
            for r in rows:
                w.writerow({c: r[c] for c in cols})
        _write_alpha_h5(rows, h5_path)


def _write_alpha_h5(rows: list[dict], h5_path) -> None:
    with atomic_path(h5_path) as htmp, h5py.File(htmp, "w") as f:
        f.attrs["units_alpha"] = "L*f"
        f.attrs["param_names"] = ",".join(PARAM_NAMES)
        for r in rows:
            g = f.require_group(r["gait"])
            if "params" not in g:
                _put(g, "params", np.array([r[n] for n in PARAM_NAMES], dtype=float),
                     _PARAM_UNITS, f"gait parameters ({', '.join(PARAM_NAMES)}) of {r['gait']}")
                g.attrs["n_chain"] = r["n_chain"]
            _put(g, f"alpha_{r['frame']}", r["alpha"], "L*f",
                 f"alpha of the continuous body in the {r['frame']} frame")
            _put(g, f"alpha_chain_{r['frame']}", r["alpha_chain"], "L*f",
                 f"alpha of the {r['n_chain']}-link chain sampling of the body in the "
                 f"{r['frame']} frame")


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
    attrs = {"velocity": {"units": "m/s", "description": "velocity (x_t, y_t, 0) of each "
                          "backbone point"},
             "theta": {"units": "rad", "description": "tangent angle of the backbone"},
             "theta_t": {"units": "rad/s", "description": "rate of change of the tangent angle"},
             "s": {"units": "m", "description": "arc length from the head"},
             "kappa": {"units": "1/m", "description": "curvature of the backbone"}}
    return write_polydata_series(path, t, pts, pdata, connect="line", point_data_attrs=attrs)


def save_figure(fig, png_path, pdf_path, dpi: int = 150) -> None:
    """Save a matplotlib figure as PNG and PDF (atomically)."""
    for p, fmt in ((png_path, "png"), (pdf_path, "pdf")):
        with atomic_path(p) as tmp:
            fig.savefig(tmp, format=fmt, dpi=dpi, bbox_inches="tight")
