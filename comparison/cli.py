"""Command line: ``python -m comparison convergence --resolutions N ... --values U ...``.

The grid-convergence study of the comparison (:func:`comparison.convergence.study`)
on values given by hand, e.g. per-period speeds read with ``python -m ib_solver
periods``: the least-squares uncertainty, the fits, the first-order constant of
each pair of grids, and optionally

- ``--perturb REL``: the uncertainty with each value in turn moved by ``-REL`` and
  ``+REL`` (relative), for values known only to ``REL``;
- ``--next N``: which values of a run at the finer grid ``N`` would meet the
  tolerance (:func:`comparison.convergence.pass_band`), to plan that run.

``--json`` prints exactly one JSON object on stdout; exit status 0 on success, 2
on bad input.
"""

from __future__ import annotations

import argparse
import math

from undulate_shared.cli import emit, fail
from undulate_shared.validation import ParameterError, require_int, require_range

from . import convergence


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m comparison", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="command", required=True)
    c = sub.add_parser("convergence", help="grid-convergence study of values given by hand")
    c.add_argument("--resolutions", type=float, nargs="+", required=True, metavar="N",
                   help="cells per L of each grid")
    c.add_argument("--values", type=float, nargs="+", required=True, metavar="U",
                   help="the value on each grid, in the order of --resolutions")
    c.add_argument("--tolerance", type=float, default=0.05,
                   help="relative, in (0, 1); default 0.05")
    c.add_argument("--perturb", type=float, default=None, metavar="REL",
                   help="move each value by -REL and +REL in turn, REL in [0, 0.5)")
    c.add_argument("--next", type=float, default=None, metavar="N",
                   help="a finer grid: the values there that would meet the tolerance")
    c.add_argument("--scan", type=float, nargs=2, default=(-0.05, 0.10), metavar=("LO", "HI"),
                   help="range of the --next value relative to the finest given value, "
                        "in (-0.5, 0.5); default -0.05 0.10")
    c.add_argument("--json", action="store_true", help="one JSON object on stdout")
    r = sub.add_parser("ranking", help="the gait-ranking study (issue 27) on the runs found")
    r.add_argument("--root", required=True, help="the study's folder (results/ranking: "
                   "predictors/<gait>.json, resolved/<gait>/n<res>/summary.json)")
    r.add_argument("--config", nargs="+", default=["config/config.yaml"], metavar="YAML",
                   help="config files, later ones override (default config/config.yaml)")
    r.add_argument("--results", default=None, help="optimise.json (needed with --out)")
    r.add_argument("--out", default=None, help="also write the table, statistics and figures here")
    r.add_argument("--json", action="store_true", help="one JSON object on stdout")
    args = ap.parse_args(argv)
    try:
        if args.command == "ranking":
            from .ranking_cli import ranking_command, ranking_text

            out = ranking_command(args)
            emit(out, args.json, text=ranking_text(out))
            return 0
        out = _convergence(args)
    except ParameterError as e:
        return fail(str(e), args.json)
    emit(out, args.json, text=_text(out))
    return 0


def _convergence(args) -> dict:
    res, val = args.resolutions, args.values
    if len(res) != len(val):
        raise ParameterError(f"--values needs one value per resolution: {len(res)} resolutions, "
                             f"{len(val)} values")
    for n in res:
        require_int("--resolutions", n, lo=1)
    if len(set(res)) != len(res):
        raise ParameterError(f"--resolutions must be distinct, got {res}")
    for v in val:
        require_range("--values", v)
    tol = require_range("--tolerance", args.tolerance, 0.0, 1.0, lo_open=True, hi_open=True)
    if args.perturb is not None:
        require_range("--perturb", args.perturb, 0.0, 0.5, hi_open=True)
    if args.next is not None:
        require_range("--next", args.next, max(res), None, lo_open=True)
        require_int("--next", args.next)
        lo = require_range("--scan LO", args.scan[0], -0.5, 0.5, lo_open=True, hi_open=True)
        require_range("--scan HI", args.scan[1], lo, 0.5, lo_open=True, hi_open=True)
    out = {"study": convergence.study(res, val, tol),
           "uncertainty_fit": convergence.grid_uncertainty(res, val),
           "pair_constants": convergence.pair_constants(res, val) if len(res) >= 2 else []}
    if args.perturb is not None:
        out["perturb"] = args.perturb
        out["perturbed"] = convergence.perturbed_uncertainty(res, val, args.perturb)
    if args.next is not None:
        f1 = out["study"]["finest"]
        bands = convergence.pass_band(res, val, args.next, tol, scan=tuple(args.scan))
        out["next"] = {"resolution": args.next, "scan": list(args.scan),
                       "pass_relative": [list(b) for b in bands],
                       "pass_values": [[f1 * (1 + lo), f1 * (1 + hi)] for lo, hi in bands]}
    return out


def _pct(x) -> str:
    return "n/a" if x is None or x != x else f"{100 * x:.2f} %"


def _text(out: dict) -> str:
    s, u = out["study"], out["uncertainty_fit"]
    lines = ["grids: " + ", ".join(f"{n:g}: {v:.6g}" for n, v in zip(s["resolutions"], s["values"], strict=True)),
             "first-order constant per pair, dU/d(1/N): "
             + ", ".join(f"{c:.3g}" for c in out["pair_constants"]),
             (f"least-squares uncertainty {_pct(s['uncertainty'])}; its fit"
              + ("" if u["fit_order"] == u["order"]
                 else f" (free order {u['order']:.3g} outside the band)")
              + f": p = {u['fit_order']:.3g}, U* = {u['limit']:.5g}, finest off by "
              f"{_pct(u['error'])} of itself, sigma {_pct(u['sigma'])}, "
              + ("weights ~ N" if u["weighted"] else "equal weights")
              + f", safety factor {u['safety_factor']:g}\n"
              f"free-order fit, equal weights: p = {s['lsq_order']:.3g}, U* = {s['lsq_limit']:.5g}, "
              f"finest off by {_pct(s['lsq_error'])} of U*")
             if math.isfinite(s["uncertainty"]) else
             f"least-squares uncertainty: needs four grids; estimate from the two finest changes "
             f"{_pct(s['error_estimate'])} (observed order {s['order']:.3g})",
             f"first-order fit: U* = {s['fit_limit']:.5g}, finest off by {_pct(s['fit_error'])} of U*, "
             f"largest misfit {_pct(s['fit_residual'])}",
             f"criterion: {s['criterion']}, tolerance {_pct(s['tolerance'])}: "
             + ("converged" if s["converged"] else "not converged")]
    if "perturbed" in out:
        lines.append(f"each value moved by -/+{_pct(out['perturb'])}: uncertainty")
        lines += [f"  {r['resolution']:g}: {_pct(r['uncertainty_minus'])} / "
                  f"{_pct(r['uncertainty_plus'])}" for r in out["perturbed"]]
    if "next" in out:
        nx = out["next"]
        if nx["pass_values"]:
            lines.append(f"a run at {nx['resolution']:g} meets the tolerance for: " + "; ".join(
                f"{a:.5g} to {b:.5g} ({100 * p:+.2f} to {100 * q:+.2f} % over the finest)"
                for (a, b), (p, q) in zip(nx["pass_values"], nx["pass_relative"], strict=True)))
        else:
            lines.append(f"no value of a run at {nx['resolution']:g} within "
                         f"{100 * nx['scan'][0]:+.1f} to {100 * nx['scan'][1]:+.1f} % meets the tolerance")
    return "\n".join(lines)
