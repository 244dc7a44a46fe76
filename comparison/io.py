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

Every output is written to ``<name>.part`` and renamed when complete
(:func:`undulate_shared.files.atomic_path`).
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import h5py
import numpy as np

from undulate_shared.catalogue import Catalogue
from undulate_shared.cli import jsonable
from undulate_shared.files import atomic_path, write_text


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
    path = Path(path)
    with atomic_path(path) as tmp, h5py.File(tmp, "w") as f:
        for g, datasets in groups.items():
            grp = f.create_group(g)
            for name, (data, units, description) in datasets.items():
                ds = grp.create_dataset(name, data=np.asarray(data, float))
                ds.attrs["units"] = str(units)
                ds.attrs["description"] = str(description)
        for k, v in (attrs or {}).items():
            f.attrs[k] = json.dumps(v) if isinstance(v, dict | list) else v
    return path


_SPEED = "in units of L f, head first (-x) positive"
#: ``(units, description)`` of the series of a reduced run (:func:`write_reduced`)
REDUCED_SERIES = Catalogue("comparison.io.REDUCED_SERIES", {
    "t": ("s", "sample times of the chain's march"),
    "tf": ("1", "time t f (f the tail-beat frequency)"),
    "U": ("1", f"axial centre-of-mass velocity -V_x / (L f) of the chain, {_SPEED}"),
    "V": ("1", "lateral centre-of-mass velocity V_y / (L f) of the chain"),
})


def write_reduced(path, run: dict) -> Path:
    """Reduced-model run: arrays under ``/series`` (with ``units`` and ``description``,
    :data:`REDUCED_SERIES`), scalars as attributes."""
    path = Path(path)
    with atomic_path(path) as tmp, h5py.File(tmp, "w") as f:
        g = f.create_group("series")
        for k, v in run.items():
            if isinstance(v, np.ndarray):
                ds = g.create_dataset(k, data=v)
                if k in REDUCED_SERIES:
                    ds.attrs["units"], ds.attrs["description"] = REDUCED_SERIES[k]
            else:
                f.attrs[k] = v
    return path


def read_reduced(path) -> dict:
    with h5py.File(path, "r") as f:
        out = {k: f["series"][k][()] for k in f["series"]}
        out.update({k: (v.item() if hasattr(v, "item") else v) for k, v in f.attrs.items()})
    return out


def write_json(path, obj) -> Path:
    return write_text(path, json.dumps(jsonable(obj), indent=1))


def read_json(path) -> dict:
    with open(path) as fh:
        return json.load(fh)


def read_csv(path) -> list[dict]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def write_csv(path, rows: list[dict], columns: list[str]) -> Path:
    path = Path(path)
    with atomic_path(path) as tmp, open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=columns, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({c: _cell(r.get(c)) for c in columns})
    return path


def _cell(v):
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, list | tuple):
        return json.dumps(v)
    return "" if v is None else v


_K = "curvature amplitude times L (the curvature law's K_i, 1/L)"
#: ``(units, description)`` of the table columns (:func:`write_tables_h5`), by column name or
#: ``<table>/<column>``; a table ``resolved_<gait>`` / ``reduced_<gait>`` is looked up as
#: ``resolved`` / ``reduced``
COLUMNS = Catalogue("comparison.io.COLUMNS", {
    "gait": ("none", "gait name"),
    "K0": ("1/L", f"K0, {_K} at the head"), "K1": ("1/L", f"K1, {_K} at s = L/3"),
    "K2": ("1/L", f"K2, {_K} at s = 2L/3"), "K3": ("1/L", f"K3, {_K} at the tail"),
    "tau_tail": ("1", "phase lag of the curvature wave at the tail, in periods"),
    "alpha_head": ("L*f", "alpha of the gait in the head frame (kinematics)"),
    "alpha_com": ("L*f", "alpha of the gait in the centre-of-mass frame"),
    "alpha_momentum_free": ("L*f", "alpha of the gait in the momentum-free frame"),
    "alpha_chain_run": ("L*f", "alpha of the reduced chain's own motion"),
    "U_eq24_reduced": ("1", f"Eq. 24's speed estimate from the chain's motion, {_SPEED}"),
    "U_reduced": ("1", f"mean axial speed of the reduced chain, {_SPEED}"),
    "V_reduced": ("1", "mean lateral speed of the reduced chain over L f"),
    "kappa_error": ("1", "rms(kappa - kappa_target)/rms(kappa_target) of the chain, last period"),
    "resolution": ("cells per L", "grid resolution of the resolved run (finest level)"),
    "U_resolved": ("1", f"mean axial speed of the resolved eel over its last full period, "
                        f"{_SPEED}"),
    "V_resolved": ("1", "mean lateral speed of the resolved eel over L f, last full period"),
    "speed_resolved": ("1", "|mean velocity| of the resolved eel over L f, last full period"),
    "ratio": ("1", "U_reduced / U_resolved (finest grid)"),
    "U_resolved_extrapolated": ("1", "Richardson-extrapolated U_resolved (NaN without an order)"),
    "rel_change": ("1", "relative change of the value between the two finest grids"),
    "error_estimate": ("1", "estimated relative error of the finest grid's value"),
    "uncertainty": ("1", "least-squares relative uncertainty of the finest value (>= 4 grids)"),
    "order": ("1", "observed order of convergence (three finest grids)"),
    "criterion": ("none", "what the convergence test used ('least-squares uncertainty' or "
                          "'two finest changes')"),
    "grid_converged": ("1", "the grid criterion is met (boolean)"),
    "settled": ("1", "swimming is periodic: the last two periods' speeds agree within "
                     "settle_tol (boolean)"),
    "converged": ("1", "grid-converged and every run settled (boolean)"),
    "resolution_3d": ("cells per L", "finest rung of the 3D runs"),
    "U_resolved_3d": ("1", f"mean axial speed of the 3D eel on that rung, {_SPEED}"),
    "ratio_3d_2d": ("1", "U_resolved_3d / U_resolved"),
    "rank_alpha": ("1", "rank of the gait by alpha (1 = largest)"),
    "rank_reduced": ("1", "rank of the gait by U_reduced (1 = fastest)"),
    "rank_resolved": ("1", "rank of the gait by U_resolved (1 = fastest)"),
    "h": ("m", "grid spacing of the finest level"),
    "U_periods": ("none", "mean axial speed of each full period, over L f (JSON list)"),
    "first_period": ("1", "number of the first period of U_periods"),
    "settle_change": ("1", "relative change of the last two periods' mean speeds"),
    "steps": ("1", "time steps of the run"),
    "started_from": ("cells per L", "resolution whose state the run started from (NaN: rest)"),
    "start_time": ("s", "time the run started at"),
    "rel_change_to_finer": ("1", "relative change of U_resolved to the next finer grid"),
    "resolutions": ("none", "resolutions of the study, cells per L (JSON list)"),
    "values": ("none", "U_resolved at each resolution (JSON list)"),
    "finest": ("1", "U_resolved on the finest grid"),
    "oscillatory": ("1", "the three finest values alternate (boolean)"),
    "extrapolated": ("1", "Richardson-extrapolated value"),
    "gci": ("1", "grid convergence index of the finest grid"),
    "uncertainty_order": ("1", "order of the least-squares fit behind the uncertainty"),
    "uncertainty_safety_factor": ("1", "safety factor of the uncertainty"),
    "tolerance": ("1", "convergence tolerance on the relative error"),
    "settle_tol": ("1", "tolerance of the settling test"),
    "all_settled": ("1", "every run of the study settled (boolean)"),
    "unsettled": ("none", "resolutions whose run did not settle (JSON list)"),
    "fit_limit": ("1", "limit of the first-order fit to every grid"),
    "fit_error": ("1", "relative distance of the finest value to that limit"),
    "fit_residual": ("1", "rms residual of the first-order fit"),
    "lsq_order": ("1", "order of the free-order fit to every grid (>= 4 grids)"),
    "lsq_limit": ("1", "limit of the free-order fit"),
    "lsq_error": ("1", "relative distance of the finest value to that limit"),
    "relative_to": ("none", "reference gait of the relative study"),
    "relative_values": ("none", "U_resolved / U_resolved of the reference at each common "
                                "resolution (JSON list)"),
    "relative_rel_change": ("1", "relative change of that ratio between the two finest grids"),
    "relative_error_estimate": ("1", "estimated relative error of the ratio"),
    "relative_uncertainty": ("1", "least-squares uncertainty of the ratio"),
    "relative_criterion": ("none", "what the ratio's convergence test used"),
    "relative_converged": ("1", "the ratio is grid-converged (boolean)"),
    "time": ("s", "time of the snapshot"),
    "enstrophy": ("m^2/s^2", "enstrophy (1/2) sum omega^2 dA of the snapshot (per unit span)"),
    "enstrophy_wake": ("m^2/s^2", "enstrophy of the wake (outside the body's exclusion zone)"),
    "n_vortices": ("1", "number of vortices above the threshold"),
    "gamma_pos": ("m^2/s", "summed circulation of the positive vortices"),
    "gamma_neg": ("m^2/s", "summed circulation of the negative vortices"),
    "gamma_abs_max": ("m^2/s", "largest |circulation| of one vortex"),
    "gamma_abs_mean": ("m^2/s", "mean |circulation| of the vortices"),
    "max_abs_vorticity": ("1/s", "largest |vorticity| of the snapshot"),
    "score_a": ("none", "first ranking's score (JSON list)"),
    "score_b": ("none", "second ranking's score (JSON list)"),
    "kendall_tau": ("1", "Kendall's tau between the two rankings"),
    "same_order": ("1", "the two rankings agree (boolean)"),
    "discordant": ("none", "pairs the rankings order differently (JSON list)"),
    "order_a": ("none", "gaits in the first ranking's order (JSON list)"),
    "order_b": ("none", "gaits in the second ranking's order (JSON list)"),
    "claim": ("none", "the ranking claim 'first > second'"),
    "by_alpha": ("1", "the claim holds by alpha (boolean)"),
    "by_reduced": ("1", "the claim holds by the reduced model's speed (boolean)"),
    "by_resolved": ("1", "the claim holds by the resolved speed on the finest grid (boolean)"),
    "by_resolved_every_grid": ("1", "the claim holds on every grid (boolean)"),
    "adaptive": ("1", "the run used the adaptive grid (boolean)"),
    "levels": ("1", "levels of the grid hierarchy"),
    "cells": ("1", "cells of the hierarchy at the end of the run"),
    "gaits": ("none", "gaits ranked (JSON list)"),
    "order_resolved": ("none", "gaits by the 3D resolved speed (JSON list)"),
    "order_alpha": ("none", "gaits by alpha (JSON list)"),
    "kendall_tau_alpha": ("1", "Kendall's tau of the 3D ranking against alpha's"),
    "same_order_alpha": ("1", "the 3D ranking is alpha's (boolean)"),
    "discordant_alpha": ("none", "pairs the 3D ranking and alpha order differently"),
    "order_resolved_2d": ("none", "gaits by the 2D resolved speed (JSON list)"),
    "kendall_tau_2d": ("1", "Kendall's tau of the 3D ranking against the 2D one"),
    "same_order_2d": ("1", "the 3D ranking is the 2D one (boolean)"),
    "discordant_2d": ("none", "pairs the 3D and 2D rankings order differently"),
    "spacing": ("m", "spacing of the uniform box the hierarchy is resampled onto"),
    "n_structures": ("1", "number of vortex structures above the threshold"),
    "impulse_x": ("m^4/s", "x component of the wake's hydrodynamic impulse per unit density"),
    "impulse_y": ("m^4/s", "y component of the impulse per unit density"),
    "impulse_z": ("m^4/s", "z component of the impulse per unit density"),
    "impulse_max": ("m^4/s", "largest |impulse| of one structure per unit density"),
    "volume_structures": ("m^3", "volume of the structures"),
    "wake_3d/enstrophy": ("m^3/s^2", "enstrophy (1/2) sum |omega|^2 dV of the snapshot"),
    "wake_3d/enstrophy_wake": ("m^3/s^2", "enstrophy of the wake"),
    "dim": ("1", "dimension of the run"),
    "cells_per_level": ("none", "cells of each level (JSON list)"),
    "grid": ("none", "cells per axis of the coarsest level (JSON list)"),
    "t_end": ("s", "time the run ended at"),
    "U_over_Uw": ("1", "|mean velocity| / (L f) of the run's last full period"),
    "finite": ("1", "the run's speeds are finite (boolean)"),
    "resolved/tf": ("1", "time t f"), "reduced/tf": ("1", "time t f"),
    "resolved/U": ("1", f"axial centre-of-mass velocity of the resolved eel, {_SPEED}"),
    "resolved/V": ("1", "lateral centre-of-mass velocity of the resolved eel over L f"),
    "reduced/U": ("1", f"axial centre-of-mass velocity of the chain, {_SPEED}"),
    "reduced/V": ("1", "lateral centre-of-mass velocity of the chain over L f"),
})


def column_metadata(table: str, column: str) -> tuple[str, str] | None:
    """``(units, description)`` of a table column (:data:`COLUMNS`: ``<table>/<column>``,
    then ``<column>``), or None."""
    base = table.split("_", 1)[0] if table.startswith(("resolved_", "reduced_")) else table
    return COLUMNS.lookup(f"{base}/{column}")


def write_tables_h5(path, tables: dict[str, tuple[list[dict], list[str]]], attrs=None) -> Path:
    """HDF5 with one group per table (``{name: (rows, columns)}``), one dataset per column,
    each with ``units`` and ``description`` (:func:`column_metadata`)."""
    path = Path(path)
    with atomic_path(path) as tmp, h5py.File(tmp, "w") as f:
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
                meta = column_metadata(name, c)
                if meta is not None:
                    g[c].attrs["units"], g[c].attrs["description"] = meta
        for k, v in (attrs or {}).items():
            f.attrs[k] = json.dumps(v) if isinstance(v, dict | list) else v
    return path


def save_figure(fig, png, pdf=None, dpi: int = 150) -> None:
    for p in (png, pdf):
        if p is None:
            continue
        p = Path(p)
        with atomic_path(p) as tmp:
            fig.savefig(tmp, dpi=dpi, format=p.suffix.lstrip("."))


def copy_file(src, dst) -> Path:
    import shutil

    dst = Path(dst)
    with atomic_path(dst) as tmp:
        shutil.copyfile(src, tmp)
    return dst
