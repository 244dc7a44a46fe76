"""File output of reduced_model: HDF5 data, VTKHDF chain motion, figures, CSV.

The one module of the package that opens files. Every writer writes to
``<name>.part`` and renames at the end (:func:`undulate_shared.files.atomic_path`), so an
interrupted run leaves nothing that looks complete.

* Runs (:func:`write_results_h5`): one group per :class:`~reduced_model.simulate.ChainResult`,
  its datasets described by :data:`RESULT_METADATA`.
* Analysis targets, Figs. 4-9, 12 (:mod:`reduced_model.analyses`; :func:`write_analysis_h5`,
  :func:`read_analysis_h5`): one group per item of the nested dict; NumPy arrays and scalars
  become datasets, strings become attributes; a ``units`` dict in a group becomes the
  ``units`` attribute of the datasets it names.  Every dataset also gets ``units`` (when the
  group gives none) and a one-line ``description`` from :data:`ANALYSIS_DATASETS`, looked up
  by its path from the longest suffix to the bare name (``a/periodic/residual``,
  ``periodic/residual``, ``residual``); a dataset it does not know is an error, so a new
  output is described when it is added.
* Chain motion: VTKHDF PolyData (:func:`write_chain_vtkhdf`); figures: PNG and PDF
  (:func:`save_figure`); tables: CSV (:func:`write_csv`); the command line's YAML
  (:func:`read_yaml`).
"""

from __future__ import annotations

import csv
import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from undulate_shared.catalogue import Catalogue
from undulate_shared.files import atomic_path
from undulate_shared.vtkhdf import write_polydata_series

from .simulate import ChainResult


def _write_attrs(g: h5py.Group, attrs: Mapping[str, Any]) -> None:
    for k, v in attrs.items():
        if isinstance(v, dict | list | tuple) or v is None:
            g.attrs[k] = json.dumps(v)
        else:
            g.attrs[k] = v


#: ``(units, description)`` of the datasets of a run's group (:func:`write_result_group`)
RESULT_METADATA = Catalogue("reduced_model.io.RESULT_METADATA", {
    "t": ("s", "sample times"),
    "com_u": ("m/s", "centre-of-mass velocity along +x (the chain swims toward -x)"),
    "com_v": ("m/s", "centre-of-mass velocity along +y"),
    "com_x": ("m", "centre-of-mass x"),
    "com_y": ("m", "centre-of-mass y"),
    "x": ("m", "x of each link's centre, (n_t, N), link 0 the head"),
    "y": ("m", "y of each link's centre, (n_t, N)"),
    "phi": ("rad", "angle of each link with the x axis, (n_t, N)"),
    "u": ("m/s", "x velocity of each link's centre, (n_t, N)"),
    "v": ("m/s", "y velocity of each link's centre, (n_t, N)"),
    "omega": ("rad/s", "angular velocity of each link, (n_t, N)"),
})


def _dataset(g: h5py.Group, name: str, data, units: str, description: str, **kw) -> None:
    ds = g.create_dataset(name, data=data, **kw)
    ds.attrs["units"], ds.attrs["description"] = units, description


def write_result_group(g: h5py.Group, result: ChainResult, attrs: Mapping[str, Any] | None = None,
                       full: bool = True) -> None:
    """Store a ChainResult in an HDF5 group (datasets t, com_u, com_v, and link arrays, each
    with ``units`` and ``description``, :data:`RESULT_METADATA`)."""
    for name in ("t", "com_u", "com_v", "com_x", "com_y"):
        data = result.t if name == "t" else getattr(result, name)
        _dataset(g, name, data, *RESULT_METADATA[name])
    if full:
        for name in ("x", "y", "phi", "u", "v", "omega"):
            _dataset(g, name, getattr(result, name), *RESULT_METADATA[name], compression="gzip")
    meta = {
        "model": result.model,
        "params": result.params.to_dict(),
        "actuation": getattr(result.actuation, "describe", lambda: repr(result.actuation))(),
        "U_over_Uw": result.U_over_Uw(),
        "steady_speed_m_s": result.steady_speed(),
        "samples_per_period": result.samples_per_period,
    }
    meta.update(attrs or {})
    _write_attrs(g, meta)


def write_results_h5(path: str | Path, groups: Mapping[str, ChainResult],
                     attrs: Mapping[str, Any] | None = None,
                     tables: Mapping[str, np.ndarray] | None = None, full: bool = True,
                     table_attrs: Mapping[str, tuple[str, str]] | None = None) -> Path:
    """Write several runs (one group each), optional top-level datasets and attributes;
    ``table_attrs`` gives each table's ``(units, description)`` (required for every table)."""
    path = Path(path)
    with atomic_path(path) as tmp, h5py.File(tmp, "w") as f:
        _write_attrs(f, attrs or {})
        for name, res in groups.items():
            write_result_group(f.create_group(name), res, full=full)
        for name, arr in (tables or {}).items():
            units, description = (table_attrs or {})[name]
            _dataset(f, name, arr, units, description)
    return path


# ------------------------------------------------------------------ analysis targets

_SOLVE = "of the periodic-orbit solve of each sweep point"
#: ``(units, description)`` of the datasets of the analysis targets (:func:`write_analysis_h5`),
#: by path suffix (:class:`~undulate_shared.catalogue.Catalogue`)
ANALYSIS_DATASETS = Catalogue("reduced_model.io.ANALYSIS_DATASETS", {
    # the rigid link (Figs. 4, 5)
    "link/L": ("m", "length of the rigid link"),
    "link/radius": ("m", "radius of the rigid link"),
    "link/m": ("kg", "mass of the link"),
    "link/I": ("kg m^2", "moment of inertia of the link about its centre"),
    "link/b_perp": ("N s/m", "normal drag coefficient of the link (Eq. 9)"),
    "link/b_par": ("N s/m", "tangential drag coefficient of the link (Eq. 9)"),
    "link/b_phi": ("N m s", "rotational drag coefficient of the link"),
    "forcing/F0": ("N", "amplitude of the transverse force on the link"),
    "forcing/tau0": ("N m", "amplitude of the torque on the link"),
    "forcing/Omega": ("rad/s", "angular frequency of the force and the torque"),
    "curve/theta": ("rad", "phase difference between torque and force (analytical curve)"),
    "curve/U": ("m/s", "steady swimming speed from Eq. 33 against the phase difference"),
    "points/theta": ("rad", "phase differences integrated numerically"),
    "points/U_numerical": ("m/s", "steady speed from integrating Eqs. 25-27"),
    "points/U_analytic": ("m/s", "steady speed from Eq. 33 at the same phases"),
    "flow/A_f": ("m/s", "amplitude of the travelling transverse flow (Eq. 34)"),
    "flow/f": ("Hz", "frequency of the travelling flow"),
    "flow/wavelength": ("m", "wavelength of the travelling flow"),
    "trajectory/t": ("s", "sample times of the link in the flow"),
    "trajectory/x": ("m", "x of the link's centre"),
    "trajectory/y": ("m", "y of the link's centre"),
    "trajectory/phi": ("rad", "angle of the link with the x axis"),
    "trajectory/u": ("m/s", "x velocity of the link's centre"),
    # the chain's parameters (Fig. 6)
    "params/N": ("1", "number of links"),
    "params/L": ("m", "body length"),
    "params/radius": ("m", "link radius (per link or one value)"),
    "params/E": ("Pa", "Young's modulus (per link or one value)"),
    "params/delta": ("N m s", "joint damping coefficient (per link or one value)"),
    "params/K": ("N/m", "joint penalty spring stiffness"),
    "params/rho_body": ("kg/m^3", "body density"),
    "params/rho_f": ("kg/m^3", "fluid density"),
    "params/mu": ("Pa s", "fluid viscosity"),
    "params/f": ("Hz", "actuation frequency"),
    "params/C_N": ("1", "Taylor normal drag coefficient (Eq. 7)"),
    "params/B": ("m", "travelling-wave amplitude (Eq. 11)"),
    "params/wavelength": ("m", "travelling-wave wavelength (default L)"),
    "run/t": ("s", "sample times"),
    "run/x": ("m", "x of each link's centre, (n_t, N)"),
    "run/y": ("m", "y of each link's centre, (n_t, N)"),
    "run/phi": ("rad", "angle of each link with the x axis, (n_t, N)"),
    "run/com_u": ("m/s", "centre-of-mass velocity along +x"),
    "run/com_v": ("m/s", "centre-of-mass velocity along +y"),
    "run/snapshot_index": ("1", "sample indices of the snapshots drawn"),
    # the modal analysis (Fig. 7)
    "modal/n_underdamped": ("1", "number of underdamped modes"),
    "modal/n_overdamped": ("1", "number of overdamped modes"),
    "modal/n_rigid": ("1", "number of rigid-body (zero) modes"),
    "modal/omega": ("rad/s", "damped angular frequency of each underdamped mode"),
    "modal/freq_hz": ("Hz", "damped frequency of each underdamped mode"),
    "modal/omega_undamped": ("rad/s", "undamped angular frequency of each underdamped mode"),
    "modal/damping_ratio": ("1", "damping ratio of each underdamped mode"),
    "modal/eigenvalues_real": ("1/s", "real parts of the eigenvalues (Eqs. 49-54)"),
    "modal/eigenvalues_imag": ("1/s", "imaginary parts of the eigenvalues"),
    "shapes/s": ("m", "arc length of the joints"),
    "shapes/shapes": ("1", "transverse displacement of the first modes (normalised), one row "
                           "per mode"),
    "weights/underdamped": ("m", "weight of each underdamped mode in the forced response"),
    "weights/forcing_hz": ("Hz", "forcing frequency of the response"),
    # beam modes (Fig. 8)
    "coefficients/t": ("s", "sample times of the last period"),
    "coefficients/coeffs": ("m", "coefficient of each beam mode at each time (columns: rigid "
                                 "translation, rigid rotation, elastic modes)"),
    "coefficients/residual": ("m", "rms residual of the projection at each time"),
    "coefficients/amplitude": ("m", "largest |coefficient| of each mode over the period"),
    "beam/betaL": ("1", "roots beta L of the free-free Euler-Bernoulli beam"),
    "beam/s": ("m", "arc length of the deflection samples"),
    "deflection/w": ("m", "body-frame transverse deflection, (n_t, n_s)"),
    # the sweeps (Figs. 9, 12)
    "values": ("1", "the swept parameter: frequency f (Fig. 9) or Young's modulus E (Fig. 12)"),
    "U_over_Uw": ("1", "steady speed U/(L f), head first positive"),
    "alpha": ("m/s", "alpha = sum_i <v_i phi_i> / N over the last period"),
    "alpha_hat": ("1", "alpha / (L f), sign as in the figure's axis"),
    "shapes": ("m", "body shapes of the last period: (point, x/y) per snapshot and sweep point"),
    "wall_s": ("s", "wall time of each sweep point"),
    "periods_run": ("1", "periods integrated at each sweep point"),
    "last_change": ("1", "relative change of the per-period speed at the last period"),
    "settled": ("1", "1 if the per-period speed settled within max_periods"),
    "meta/max_periods": ("1", "largest number of periods marched per point"),
    "meta/periods": ("1", "periods marched before the settling test"),
    "meta/rtol": ("1", "integrator relative tolerance"),
    "meta/samples_per_period": ("1", "output samples per period"),
    "meta/tol": ("1", "settling tolerance on the per-period speed (relative)"),
    "meta/workers": ("1", "worker processes of the sweep"),
    "periodic/method_used": ("none", "'periodic' (the orbit) or 'march' (the fallback) per "
                                     "point"),
    "periodic/periodic_accepted": ("1", "1 if the periodic orbit was accepted"),
    "periodic/converged": ("1", f"1 if the Newton iteration {_SOLVE} converged"),
    "periodic/stable": ("1", "1 if the orbit's Floquet multipliers are inside the unit circle"),
    "periodic/residual": ("1", f"relative residual {_SOLVE}"),
    "periodic/iterations": ("1", f"Newton iterations {_SOLVE}"),
    "periodic/n_monodromy": ("1", f"monodromy evaluations {_SOLVE}"),
    "periodic/n_periods": ("1", f"one-period integrations {_SOLVE}"),
    "periodic/warmup_periods": ("1", f"periods marched before {_SOLVE}"),
    "periodic/var_steps": ("1", f"variational steps {_SOLVE}"),
    "periodic/picard_periods": ("1", f"Picard periods {_SOLVE}"),
    "periodic/floquet_exact": ("1", "1 if the Floquet multipliers come from the exact map"),
    "periodic/floquet_residual": ("1", "residual of the Floquet multipliers' computation"),
    "periodic/tol_used": ("1", f"tolerance {_SOLVE}"),
    "periodic/rtol_used": ("1", f"integrator tolerance {_SOLVE}"),
    "periodic/warm_started": ("1", "1 if the solve started from the neighbouring point's orbit"),
    "periodic/escaped": ("1", "1 if the iteration left its trust region"),
    "periodic/solve_wall_s": ("s", f"wall time {_SOLVE}"),
    "periodic/U_over_Uw_orbit": ("1", "U/(L f) on the periodic orbit"),
    "periodic/rotation_per_period": ("rad", "rotation of the body over one period on the orbit"),
    "periodic/max_multiplier": ("1", "largest |Floquet multiplier| of the orbit"),
    "periodic/multipliers_real": ("1", "real parts of the Floquet multipliers (NaN padded)"),
    "periodic/multipliers_imag": ("1", "imaginary parts of the Floquet multipliers (NaN "
                                       "padded)"),
    "observed_kappa/E_opt": ("Pa", "Young's modulus of (a)'s fastest point"),
    "observed_kappa/coeffs_real": ("1/m", "real parts of the Fourier coefficients of the "
                                          "curvature observed there, per joint and harmonic"),
    "observed_kappa/coeffs_imag": ("1/m", "imaginary parts of those coefficients"),
    # Fig. 12(b): does a body actuated with the observed curvature move as its source?
    "E": ("Pa", "Young's modulus of the run compared"),
    "kappa_max_rel": ("1", "max |kappa - kappa_source| over max |kappa_source|"),
    "kappa_rms_rel": ("1", "rms of kappa - kappa_source over the rms of kappa_source"),
    "angle_max_rad": ("rad", "largest difference of the link angles (about the mean angle)"),
    "lateral_max_over_L": ("1", "largest difference of the body-frame lateral shape, over L"),
    "lateral_rms_over_L": ("1", "rms difference of the body-frame lateral shape, over L"),
    "follow/b_at_E_max/U_over_Uw": ("1", "U/(L f) of the run compared"),
    "follow/b_at_E_opt/U_over_Uw": ("1", "U/(L f) of the run compared"),
    "U_over_Uw_ref": ("1", "U/(L f) of the source run"),
    "speed_rel": ("1", "relative difference of the two speeds"),
    # summaries (one value each)
    "summary/wall_s_total": ("s", "wall time of the whole target"),
    "summary/wall_s": ("s", "wall time of the run"),
    "summary/total_wall_s": ("s", "summed wall time of the sweep points"),
    "summary/max_abs_error": ("m/s", "largest |numerical - analytical| speed"),
    "summary/max_rel_error_vs_peak": ("1", "largest error relative to the curve's peak"),
    "summary/max_rel_error": ("1", "largest error relative to the analytical speed"),
    "summary/theta_zero": ("rad", "phase difference of zero speed"),
    "summary/H_at_theta_zero": ("m/s", "analytical speed at that phase (zero to round-off)"),
    "summary/U_simulated": ("m/s", "mean swimming speed of the run"),
    "summary/U_eq41_from_run": ("m/s", "Eq. 41's speed from the run's own motion"),
    "summary/U_eq41_analytic": ("m/s", "Eq. 41's speed from the analytical motion"),
    "summary/U_eq45": ("m/s", "Eq. 45's speed from the run's motion"),
    "summary/inertia_term": ("m/s", "the inertia term left out of the estimate"),
    "summary/rel_error_analytic": ("1", "relative gap of the run's speed to the analytical one"),
    "summary/rel_gap_eq41_run": ("1", "relative gap of Eq. 41 (run's motion) to the run"),
    "summary/rel_gap_eq45": ("1", "relative gap of Eq. 45 to the run's speed"),
    "summary/rel_gap_eq45_with_inertia": ("1", "the same with the inertia term"),
    "summary/max_abs_phi": ("rad", "largest |link angle| of the run"),
    "summary/n_underdamped": ("1", "number of underdamped modes"),
    "summary/n_overdamped": ("1", "number of overdamped modes"),
    "summary/n_rigid": ("1", "number of rigid-body modes"),
    "summary/omega_1": ("rad/s", "damped angular frequency of the first mode"),
    "summary/omega_2": ("rad/s", "damped angular frequency of the second mode"),
    "summary/freq_hz_1": ("Hz", "frequency of the first mode"),
    "summary/freq_hz_2": ("Hz", "frequency of the second mode"),
    "summary/forcing_hz": ("Hz", "actuation frequency"),
    "summary/reconstruction_rel_error": ("1", "relative error of the response rebuilt from "
                                              "the modes"),
    "summary/penalty_omega_scale": ("rad/s", "sqrt(K/m), the joint springs' frequency scale"),
    "summary/n_underdamped_below_half_penalty_scale": ("1", "underdamped modes below half that "
                                                            "scale"),
    "summary/U_over_Uw": ("1", "steady speed U/(L f) of the run, head first positive"),
    "summary/max_residual_m": ("m", "largest residual of the beam-mode projection"),
    "summary/max_deflection_m": ("m", "largest body-frame deflection"),
    "summary/dominant_mode": ("1", "elastic beam mode with the largest amplitude"),
    "summary/share_first_three": ("1", "share of the first three elastic modes in the squared "
                                       "amplitudes"),
    "summary/peak_f_hz": ("Hz", "frequency of the fastest sweep point"),
    "summary/peak_U_over_Uw": ("1", "its U/(L f)"),
    "summary/max_periods_run": ("1", "most periods integrated at one point"),
    "summary/unsettled_f_hz": ("Hz", "frequencies whose speed did not settle"),
    "summary/unsettled_E_a": ("Pa", "moduli of (a) whose speed did not settle"),
    "summary/unsettled_E_b": ("Pa", "moduli of (b) whose speed did not settle"),
    "summary/n_periodic": ("1", "sweep points with an accepted periodic orbit"),
    "summary/n_fallback": ("1", "sweep points that fell back to the march"),
    "summary/fallback_values": ("1", "swept values (Hz or Pa) that fell back to the march"),
    "summary/max_residual": ("1", "largest residual of the periodic solves"),
    "summary/max_multiplier": ("1", "largest |Floquet multiplier| over the sweep"),
    "n_periodic": ("1", "sweep points with an accepted periodic orbit"),
    "n_fallback": ("1", "sweep points that fell back to the march"),
    "fallback_values": ("1", "swept values (Pa) that fell back to the march"),
    "max_residual": ("1", "largest residual of the periodic solves"),
    "max_multiplier": ("1", "largest |Floquet multiplier| over the sweep"),
    "summary/a_peak_E": ("Pa", "Young's modulus of (a)'s fastest point"),
    "summary/a_peak_U_over_Uw": ("1", "U/(L f) there"),
    "summary/a_alpha_hat_at_peak": ("1", "alpha/(L f) there"),
    "summary/a_U_over_Uw_at_Emax": ("1", "(a)'s U/(L f) at the largest E"),
    "summary/b_peak_E": ("Pa", "Young's modulus of (b)'s fastest point"),
    "summary/b_peak_U_over_Uw": ("1", "U/(L f) there"),
    "summary/b_U_over_Uw_at_Emax": ("1", "(b)'s U/(L f) at the largest E"),
    "summary/source_U_over_Uw": ("1", "U/(L f) of the run the curvature was observed in"),
})


def _write_analysis_group(g: h5py.Group, data: dict[str, Any]) -> None:
    units = data.get("units", {})
    for key, val in data.items():
        if key == "units":
            continue
        if isinstance(val, dict):
            _write_analysis_group(g.create_group(key), val)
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
            default_units, description = ANALYSIS_DATASETS.describe(ds.name)
            ds.attrs["units"] = units.get(key, default_units)
            ds.attrs["description"] = description


def write_analysis_h5(path: str | Path, data: dict[str, Any],
                      attrs: dict[str, Any] | None = None) -> None:
    """Write an analysis target's nested dict of arrays to HDF5 at ``path`` (layout in the
    module docstring; every dataset described by :data:`ANALYSIS_DATASETS`)."""
    with atomic_path(path) as tmp, h5py.File(tmp, "w") as f:
        for k, v in (attrs or {}).items():
            f.attrs[k] = v if isinstance(v, str | int | float) else json.dumps(v, default=str)
        _write_analysis_group(f, data)


def read_analysis_h5(path: str | Path) -> dict[str, Any]:
    """Read back what :func:`write_analysis_h5` wrote (datasets as arrays, attributes as
    values)."""
    def rec(g):
        out: dict[str, Any] = dict(g.attrs)
        for k, v in g.items():
            out[k] = rec(v) if isinstance(v, h5py.Group) else v[()]
        return out

    with h5py.File(path, "r") as f:
        return rec(f)


def chain_points(result: ChainResult) -> tuple[np.ndarray, np.ndarray]:
    """Joint points of the chain, (n_t, N+1, 2), and their velocities (n_t, N+1, 2).

    End points of the links; where the two links meeting at a joint disagree
    (PM springs stretched) the mean of their ends is used.
    """
    h2 = 0.5 * result.params.h
    c, s = np.cos(result.phi), np.sin(result.phi)
    head = np.stack([result.x - h2 * c, result.y - h2 * s], axis=-1)
    tail = np.stack([result.x + h2 * c, result.y + h2 * s], axis=-1)
    vhead = np.stack([result.u + h2 * result.omega * s, result.v - h2 * result.omega * c], axis=-1)
    vtail = np.stack([result.u - h2 * result.omega * s, result.v + h2 * result.omega * c], axis=-1)
    n_t, n = result.x.shape
    pts = np.empty((n_t, n + 1, 2))
    vel = np.empty((n_t, n + 1, 2))
    pts[:, 0], vel[:, 0] = head[:, 0], vhead[:, 0]
    pts[:, n], vel[:, n] = tail[:, -1], vtail[:, -1]
    pts[:, 1:n] = 0.5 * (tail[:, :-1] + head[:, 1:])
    vel[:, 1:n] = 0.5 * (vtail[:, :-1] + vhead[:, 1:])
    return pts, vel


def write_chain_vtkhdf(path: str | Path, result: ChainResult, every: int = 1) -> Path:
    """Chain motion as a VTKHDF PolyData time series (a polyline through the joints)."""
    pts, vel = chain_points(result)
    sl = slice(None, None, max(1, int(every)))
    attrs = {"velocity": {"units": "m/s", "description": "velocity (x, y, 0) of each joint (the "
                          "mean of the two links' ends)"}}
    return write_polydata_series(path, result.t[sl], pts[sl], {"velocity": vel[sl]},
                                 connect="line", point_data_attrs=attrs)


def save_figure(fig, png: str | Path, pdf: str | Path | None = None, dpi: int = 150,
                close: bool = False) -> None:
    """Save a matplotlib figure as PNG (and PDF); ``close`` closes it afterwards."""
    for target, fmt in ((png, "png"), (pdf, "pdf")):
        if target is None:
            continue
        with atomic_path(target) as tmp:
            fig.savefig(tmp, format=fmt, dpi=dpi, bbox_inches="tight")
    if close:
        import matplotlib.pyplot as plt

        plt.close(fig)


def write_csv(path: str | Path, header: Sequence[str], rows: Sequence[Sequence[Any]]) -> Path:
    """A CSV table with one header line."""
    path = Path(path)
    with atomic_path(path) as tmp, open(tmp, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)
    return path


def read_yaml(path: str | Path) -> dict[str, Any]:
    """A YAML mapping (swimmer configuration of the command line)."""
    import yaml

    with open(path) as fh:
        data = yaml.safe_load(fh) or {}
    if not isinstance(data, dict):
        raise ValueError(f"{path}: expected a mapping of name: value")
    return data
