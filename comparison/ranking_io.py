"""Files of the gait-ranking study: JSON caches, the table (CSV and HDF5), the statistics.

Every file is written to ``<name>.part`` and renamed when complete
(:func:`undulate_shared.files.atomic_path`).
"""

from __future__ import annotations

import csv
import json
import math

import h5py
import numpy as np

from undulate_shared import files


def read_json(path) -> dict:
    with open(path) as f:
        return json.load(f)


def finite_or_none(x):
    """JSON-safe number."""
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def dumps(obj) -> str:
    """JSON text with NaN written as null."""
    def fix(o):
        if isinstance(o, dict):
            return {str(k): fix(v) for k, v in o.items()}
        if isinstance(o, list | tuple):
            return [fix(v) for v in o]
        if isinstance(o, np.generic):
            o = o.item()
        return finite_or_none(o)
    return json.dumps(fix(obj), indent=1)


def write_table(rows: list[dict], csv_path, h5_path, columns: dict) -> None:
    """The gait x predictor table as CSV and HDF5.

    ``columns`` : name -> (units, description) of every column that has them; the HDF5 file
    has one dataset per column (``gait`` as strings) with ``units`` and ``description``.
    """
    keys = list(rows[0]) if rows else ["gait"]
    with files.atomic_path(csv_path) as tmp, open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k) for k in keys})
    with files.atomic_path(h5_path) as tmp, h5py.File(tmp, "w") as h:
        h.attrs["description"] = "gait-ranking study (issue 27): one row per gait"
        for k in keys:
            vals = [r.get(k) for r in rows]
            if k == "gait":
                d = h.create_dataset(k, data=np.array(vals, dtype=h5py.string_dtype()))
            elif all(isinstance(v, bool | np.bool_) for v in vals):
                d = h.create_dataset(k, data=np.array(vals, bool))
            else:
                d = h.create_dataset(k, data=np.array([np.nan if v is None else v
                                                       for v in vals], float))
            units, desc = columns.get(k, ("1", k))
            d.attrs["units"] = units
            d.attrs["description"] = desc


def write_statistics_csv(per: dict, path) -> None:
    """One row per predictor: τ, ρ with intervals, best gait, Gglobal < G2, wrong pairs."""
    keys = ["predictor", "n", "kendall_tau", "tau_lo", "tau_hi", "spearman_rho", "rho_lo",
            "rho_hi", "tau_vs_extrap", "best_predicted", "best_resolved", "best_matches",
            "gglobal_below_g2", "goal", "n_wrong_pairs", "n_pairs", "wrong_pairs"]
    with files.atomic_path(path) as tmp, open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for name, s in per.items():
            row = {k: s.get(k) for k in keys if k != "predictor"}
            row["predictor"] = name
            row["wrong_pairs"] = " ".join(f"{a}<>{b}" for a, b in s.get("wrong_pairs", []))
            w.writerow(row)
