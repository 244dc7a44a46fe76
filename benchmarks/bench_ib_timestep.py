"""Time-step study of the immersed-body solver at a fixed grid.

Usage::

    python benchmarks/bench_ib_timestep.py CASE DT_MAX [DT_MAX ...] [--set k=v ...] [--json]

Runs the shipped case ``CASE`` (see ``python -m ib_solver cases``) once for each
``time.dt_max`` (s), everything else equal, and prints the case's summary
numbers (Morison coefficients, drag, swimming speed, ...), the mean step each
run took (the CFL step where it is shorter than ``dt_max``), and between
successive runs the change of each number and of the final velocity field (rms
and max over the faces, lab frame), with the observed order: the ``p`` of an
error ``C dt^p`` that fits two successive changes (:func:`observed_order`).
List the steps from the largest down; a step above the CFL step gives the same
run as the default.  With
``--json`` it prints one JSON object ``{"case", "rows", "differences"}``.

This measures what a step at a fixed grid does to the results, which a grid
study with the step tied to the grid (CFL) cannot separate from the grid.  For
example (``VALIDATION.md``, "The time step at a fixed grid")::

    python benchmarks/bench_ib_timestep.py oscillating-cylinder 1 0.0095 0.00475 0.002375 \
        --set fluid.workers=1
"""

from __future__ import annotations

import argparse
import itertools
import math
import time

import numpy as np
from scipy.optimize import brentq

from ib_solver.run.cases import CASES, get_case
from ib_solver.run.config import DEFAULTS, apply_set, merge
from ib_solver.run.simulation import Simulation
from kinematics.cli_output import emit
from kinematics.validation import ParameterError

KEYS = ("slip_rms", "Cd", "Cl_amplitude", "St", "Cd_morison", "Ci_morison", "U_over_Uw", "Cl_mean")


def observed_order(d_prev: float, d: float, a: float, b: float, c: float) -> float | None:
    """Order ``p`` for which an error ``C dt^p`` changes by ``d_prev`` from step ``a`` to ``b`` and
    by ``d`` from ``b`` to ``c`` (``a > b > c``), or None when no ``p`` in [-10, 20] fits.

    ``(a^p - b^p) / (b^p - c^p) = d_prev / d``; for equal ratios ``a/b = b/c = r`` this is
    ``p = log(d_prev / d) / log r``.
    """
    if not (d_prev > 0 and d > 0 and a > b > c > 0):
        return None
    r1, r2, target = a / b, b / c, math.log(d_prev / d)

    def g(p):
        if abs(p) < 1e-12:
            return math.log(math.log(r1) / math.log(r2)) - target
        return p * math.log(r2) + math.log((r1**p - 1.0) / (r2**p - 1.0)) - target

    lo, hi = -10.0, 20.0
    if g(lo) * g(hi) > 0:
        return None
    return float(brentq(g, lo, hi, xtol=1e-12))


def run_measuring_slip(sim: Simulation) -> float:
    """Step ``sim`` to ``time.t_end`` (as :meth:`Simulation.run`, without files) and return the
    body's slip after the constraint correction, ``rms |J u^{n+1} - U_b|`` over its points and over
    the steps with ``t >= analysis.t_avg``, divided by ``analysis.U_ref``: the part of the
    prescribed velocity that the one correction a step leaves unimposed (body 0)."""
    ib, cfg = sim.ib, sim.cfg
    t_end, t_avg = float(cfg["time"]["t_end"]), float(cfg["analysis"]["t_avg"])
    sim.record()
    sq = []
    while ib.t < t_end * (1 - 1e-12):
        ib.step(sim.choose_dt())
        sim.record()
        if sim.bodies and ib.t >= t_avg:
            X, res = ib.last_constraint[0]
            sq.append(float(((ib.transfer.interpolate(sim.fluid.velocity, X) - res.U_b) ** 2)
                            .sum(axis=1).mean()))
    return math.sqrt(np.mean(sq)) / float(cfg["analysis"]["U_ref"]) if sq else math.nan


def differences(rows: list[dict], fields: list[list[np.ndarray]]) -> list[dict]:
    """Changes between successive runs (summary numbers and final fields) and observed orders."""
    out = []
    for k in range(1, len(rows)):
        a, b = rows[k - 1], rows[k]
        d = {"from_dt": a["dt_mean"], "to_dt": b["dt_mean"]}
        for key in KEYS:
            va, vb = a.get(key), b.get(key)
            # skip numbers that are zero by symmetry (round-off, e.g. an in-line body's lift)
            if isinstance(va, float) and isinstance(vb, float) and max(abs(va), abs(vb)) > 1e-10:
                d[key] = abs(vb - va)
        fa, fb = fields[k - 1], fields[k]
        d["u_rms"] = float(np.sqrt(sum(((x - y) ** 2).sum() for x, y in zip(fa, fb, strict=True))
                                   / sum(x.size for x in fa)))
        d["u_max"] = float(max(np.abs(x - y).max() for x, y in zip(fa, fb, strict=True)))
        if out:
            # change k-1 is over (dt_{k-2}, dt_{k-1}), change k over (dt_{k-1}, dt_k)
            p = out[-1]
            d["order"] = {q: observed_order(p[q], d[q], p["from_dt"], p["to_dt"], d["to_dt"])
                          for q in d if q not in ("from_dt", "to_dt") and q in p}
        out.append(d)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case", choices=sorted(CASES))
    ap.add_argument("dt_max", nargs="+", type=float, help="time.dt_max values (s), > 0")
    ap.add_argument("--set", action="append", default=[], help="override, name=value")
    ap.add_argument("--json", action="store_true", help="print one JSON object at the end")
    a = ap.parse_args()
    if min(a.dt_max) <= 0:
        ap.error(f"dt_max must be > 0 (got {min(a.dt_max)})")
    if any(x <= y for x, y in itertools.pairwise(a.dt_max)):
        ap.error(f"dt_max must be listed from the largest down, got {a.dt_max}")
    cfgs = []
    for dt in a.dt_max:
        cfg = merge(DEFAULTS, get_case(a.case))
        for s in a.set:
            cfg = apply_set(cfg, s)
        cfg = apply_set(cfg, f"time.dt_max={dt!r}")
        try:
            Simulation(cfg)  # raises on a bad configuration, before any run starts
        except ParameterError as e:
            ap.error(str(e))
        cfgs.append((dt, cfg))
    rows, fields = [], []
    for dt, cfg in cfgs:
        t0 = time.perf_counter()
        sim = Simulation(cfg)
        slip = run_measuring_slip(sim)
        s = sim.summary()
        wall = time.perf_counter() - t0
        t_end = float(cfg["time"]["t_end"])
        row = {"dt_max": dt, "steps": s["steps"], "dt_mean": t_end / s["steps"], "wall_s": wall,
               "slip_rms": slip,
               **{k: s[k] for k in KEYS if isinstance(s.get(k), float)}}
        rows.append(row)
        fields.append([np.asarray(c) + w for c, w in zip(sim.velocity(), sim.ib.W, strict=True)])
        if not a.json:
            vals = ", ".join(f"{k} {row[k]:.5g}" for k in KEYS if k in row)
            print(f"{a.case} dt_max {dt:g}: {row['steps']} steps (mean dt {row['dt_mean']:.4g}), "
                  f"{vals}, {wall:.0f} s", flush=True)
    diffs = differences(rows, fields)
    if a.json:
        emit({"case": a.case, "sets": a.set, "rows": rows, "differences": diffs}, True)
        return
    for d in diffs:
        vals = ", ".join(f"{k} {v:.3g}" for k, v in d.items() if isinstance(v, float)
                         and k not in ("from_dt", "to_dt"))
        orders = d.get("order", {})
        ords = ", ".join(f"{k} {v:.2f}" for k, v in orders.items() if v is not None)
        print(f"change {d['from_dt']:.4g} -> {d['to_dt']:.4g}: {vals}"
              + (f"; observed order {ords}" if ords else ""))


if __name__ == "__main__":
    main()
