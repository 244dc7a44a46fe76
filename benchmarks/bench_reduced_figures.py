"""CPU time of the reduced-model figure set (Figs. 2-9, 12, Table 3), baseline vs candidate.

Issue 30's goal: the whole set in <= 2 CPU-minutes.  In one process, for each figure, the
computation of the figure's data (``reduced_model.targets.fig2_data``/``fig3_data``/
``table3_data`` -- plus ``fig2_steady`` for the candidate -- and
``reduced_model.analyses.fig4 .. fig12``; the figures are drawn but not written) with
the config of ``config/config.yaml``, by the baseline and by the candidate, ``--rounds``
times each, the order rotated from round to round and from figure to figure
(``timing.rotated_runs``: with one round the figures alternate baseline-first and
candidate-first), the fastest round (CPU) of each reported:

* baseline: ``reduced_model`` of commit ``--baseline`` (default HEAD), extracted with
  ``git archive`` into ``benchmarks/.baseline/<rev>/reduced_model_base`` with the
  ``kinematics`` and ``undulate_shared`` of that commit (``benchmarks/baseline.py``:
  ``kinematics_base``, ``undulate_shared_base``), so it runs as its own package beside the
  working tree's;
* candidate: the working tree's ``reduced_model``.

Prints CPU seconds (``time.process_time``) and wall seconds per figure, the totals and
the ratios baseline/candidate, and for the sweeps the largest relative difference of the
candidate's U/(L f) from the baseline's per point (the baseline marches to tol 1e-3, so
differences of that order are the baseline's settling error).

    python benchmarks/bench_reduced_figures.py [--figures fig9 fig12 ...] [--baseline REV]
        [--skip-baseline] [--rounds 1] [--config FILE] [--json]

Smallest: ``--figures table3 fig7`` with a ``--config`` whose ``reduced_model`` block holds
small settings, e.g. ``table3: {N: 8, B: 0.025, E: [5.0e+3, 2.0e+4], periods: 2,
samples_per_period: 20, rtol: 1.0e-4}`` (under a minute, most of it loading the baseline).
"""

import argparse
import importlib
import importlib.util
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import yaml  # noqa: E402
from timing import rotated_runs  # noqa: E402

from undulate_shared.cli import emit  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
FIGURES = ["fig2", "fig3", "table3", "fig4", "fig5", "fig6", "fig7", "fig8", "fig9", "fig12"]


def load_baseline(rev: str):
    """``reduced_model`` of commit ``rev`` imported as ``reduced_model_base``."""
    import baseline

    full = baseline.resolve(rev)
    dest = baseline.extract(full, ["reduced_model"])
    if str(dest) not in sys.path:
        sys.path.insert(0, str(dest))
    return importlib.import_module("reduced_model_base"), full[:12]


def _run(pkg, name: str, cfg: dict, candidate: bool):
    import matplotlib.pyplot as plt

    targets = importlib.import_module(f"{pkg.__name__}.targets")
    # the figures' module: ``analyses``; a baseline before issue 29 calls it ``_rma_figures``
    mod = "analyses" if importlib.util.find_spec(f"{pkg.__name__}.analyses") else "_rma_figures"
    figs = importlib.import_module(f"{pkg.__name__}.{mod}")
    c = cfg.get(name) or {}
    speeds = None
    if name == "fig2":
        cc, runs = targets.fig2_data(c)
        if candidate:
            targets.fig2_steady(targets._cfg("fig2", c))
        plt.close(targets.plot_fig2(cc, runs))
    elif name == "fig3":
        cc, runs = targets.fig3_data(c)
        plt.close(targets.plot_fig3(cc, runs))
    elif name == "table3":
        _, rows = targets.table3_data(c)
        speeds = np.array([r["U_over_Uw"] for r in rows])
    else:
        data, fig = figs.TARGETS[name](c)
        plt.close(fig)
        if name == "fig9":
            speeds = np.asarray(data["sweep"]["U_over_Uw"])
        elif name == "fig12":
            speeds = np.concatenate([data["a"]["U_over_Uw"], data["b"]["U_over_Uw"]])
    return speeds


def _timed(pkg, name, cfg, candidate):
    c0, w0 = time.process_time(), time.perf_counter()
    speeds = _run(pkg, name, cfg, candidate)
    return time.process_time() - c0, time.perf_counter() - w0, speeds


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--figures", nargs="+", default=FIGURES, choices=FIGURES)
    ap.add_argument("--baseline", default="HEAD")
    ap.add_argument("--skip-baseline", action="store_true", help="time the candidate only")
    ap.add_argument("--rounds", type=int, default=1, help="runs of each figure per side (>= 1)")
    ap.add_argument("--config", default=str(ROOT / "config" / "config.yaml"))
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args(argv)
    if a.rounds < 1:
        ap.error(f"--rounds must be >= 1 (got {a.rounds})")
    import logging

    import matplotlib

    matplotlib.use("Agg")
    logging.basicConfig(level=logging.WARNING)
    cfg = yaml.safe_load(open(a.config))["reduced_model"]
    import reduced_model as cand

    base, rev = (None, None) if a.skip_baseline else load_baseline(a.baseline)
    # JIT warm-up outside the timings (the compiled kernels are cached on disk)
    from reduced_model.actuation import TravellingWave
    from reduced_model.params import TABLE1
    from reduced_model.periodic import PeriodicSettings, periodic_orbit

    periodic_orbit(TABLE1.replace(N=6), TravellingWave(), PeriodicSettings(warmup_periods=1,
                                                                            maxiter=1))
    if base is not None:  # the baseline's compiled kernels too, where it has the same API
        try:
            bp = {m: importlib.import_module(f"{base.__name__}.{m}")
                  for m in ("actuation", "params", "periodic")}
            bp["periodic"].periodic_orbit(
                bp["params"].TABLE1.replace(N=6), bp["actuation"].TravellingWave(),
                bp["periodic"].PeriodicSettings(warmup_periods=1, maxiter=1))
        except (ImportError, AttributeError, TypeError):
            pass
    rows, lines = {}, []
    for i, name in enumerate(a.figures):
        r = {}
        fns = {"cand": lambda name=name: _timed(cand, name, cfg, True)}
        if base is not None:
            fns["base"] = lambda name=name: _timed(base, name, cfg, False)
        runs = {k: min(v, key=lambda x: x[0]) for k, v in rotated_runs(fns, a.rounds, i).items()}
        if base is not None:
            r["base_cpu_s"], r["base_wall_s"], sb = runs["base"]
        r["cand_cpu_s"], r["cand_wall_s"], sc = runs["cand"]
        if base is not None:
            r["cpu_ratio"] = r["base_cpu_s"] / r["cand_cpu_s"]
            if sb is not None and sc is not None:
                r["max_rel_diff_U"] = float(np.max(np.abs(sc - sb) / np.abs(sb)))
        rows[name] = r
        line = f"{name:7s} candidate {r['cand_cpu_s']:7.1f} CPU-s ({r['cand_wall_s']:6.1f} s wall)"
        if base is not None:
            line += (f", baseline {r['base_cpu_s']:7.1f} CPU-s ({r['base_wall_s']:6.1f} s wall)"
                     f", ratio {r['cpu_ratio']:.2f}")
            if "max_rel_diff_U" in r:
                line += f", max |dU|/U vs baseline {r['max_rel_diff_U']:.1e}"
        lines.append(line)
        print(line, flush=True, file=sys.stderr)
    tot = {k: float(sum(r.get(k, 0.0) for r in rows.values()))
           for k in ("base_cpu_s", "cand_cpu_s", "base_wall_s", "cand_wall_s")}
    lines.append(f"total: candidate {tot['cand_cpu_s']:.1f} CPU-s ({tot['cand_wall_s']:.1f} s wall)"
                 + (f", baseline {tot['base_cpu_s']:.1f} CPU-s ({tot['base_wall_s']:.1f} s wall), "
                    f"ratio {tot['base_cpu_s'] / tot['cand_cpu_s']:.2f}" if base is not None else "")
                 + f"; goal <= 120 CPU-s: {'met' if tot['cand_cpu_s'] <= 120 else 'NOT met'}")
    emit({"figures": rows, "totals": tot, "baseline_rev": rev, "rounds": a.rounds}, a.json,
         text="\n".join(lines))


if __name__ == "__main__":
    main()
