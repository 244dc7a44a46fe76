"""Command line: ``python -m kinematics {alpha, optimise}``.

``alpha``: α of a gait (``--gait G0|G1|G2|Gglobal``, or ``--params K0 K1 K2 K3 TAU``) in a
frame (``--frame head|com|momentum-free``), plus the other frames.  G2 and Gglobal are
read from ``--results optimise.json`` when it is given, else they are the shipped values
(:data:`kinematics.gaits.RECORDED_OPTIMA`: G2 as the paper states it, Gglobal the default
study's recorded optimum).  ``--json`` prints one object: ``alpha`` (units L f, in
``frame``), ``frame``, ``params``, ``gait``, ``source`` (where the parameters come from:
``fixed``, ``parameters``, ``results <path>`` or the recorded provenance),
``alpha_by_frame``, ``units``, ``ramp``, ``n_s``, ``n_t``, ``n_body``.

``optimise``: local maximisation from G0 (gait G2); with ``--global`` also
the global search. ``--json`` prints ``params`` and ``alpha`` of the optimum
(G2 without ``--global``, Gglobal with it), ``frame``, ``G2``, and with
``--global`` ``local_maxima`` (list of {params, alpha, ...}). ``--out DIR``
writes ``DIR/optimise.json`` and ``DIR/optimise.h5``. Settings come from
``--config FILE`` (its ``kinematics`` section) and ``--set name=value``
(``optimise`` fields, or ``alpha.<field>``).
"""

from __future__ import annotations

import argparse
import sys

from undulate_shared.cli import emit, fail
from undulate_shared.validation import ParameterError, parse_assignment


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m kinematics", description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="command", required=True)
    a = sub.add_parser("alpha", help="alpha of a gait in a frame")
    a.add_argument("--gait", default="G0")
    a.add_argument("--params", nargs=5, type=float, metavar=("K0", "K1", "K2", "K3", "TAU"))
    a.add_argument("--frame", default="head")
    a.add_argument("--results", help="optimise.json providing G2 / Gglobal (default: their "
                   "shipped values, kinematics.gaits.RECORDED_OPTIMA)")
    a.add_argument("--no-ramp", action="store_true", help="switch off the tanh ramp")
    a.add_argument("--n-s", type=int, default=256)
    a.add_argument("--n-t", type=int, default=64)
    a.add_argument("--n-body", type=int, default=None, help="mean over N link midpoints")
    a.add_argument("--mass", default="uniform",
                   help="mass model of the com/momentum-free frames: uniform, ibamr2d, ibamr3d, kk2d, kk3d")
    a.add_argument("--L", type=float, default=1.0)
    a.add_argument("--f", type=float, default=1.0)
    a.add_argument("--json", action="store_true")
    o = sub.add_parser("optimise", help="maximise alpha (local from G0, --global)")
    o.add_argument("--global", dest="do_global", action="store_true")
    o.add_argument("--out", help="directory for optimise.json and optimise.h5")
    o.add_argument("--config", help="YAML config file (its kinematics section)")
    o.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    o.add_argument("--json", action="store_true")
    return p


def _alpha(args) -> int:
    from kinematics.alpha import AlphaSettings, alpha_all_frames
    from kinematics.curvature_law import CurvatureLaw, Gait
    from kinematics.frames import FRAMES
    from kinematics.gaits import OPTIMISED_GAITS, get_gait, recorded_gait
    from undulate_shared.validation import require_choice

    require_choice("frame", args.frame, FRAMES)
    if args.params is not None:
        gait, name, source = Gait.from_params(args.params), "custom", "parameters"
    elif args.gait in OPTIMISED_GAITS and args.results is None:
        rec = recorded_gait(args.gait)
        gait, name, source = rec.gait, args.gait, f"recorded: {rec.source}"
    else:
        gait, name = get_gait(args.gait, args.results), args.gait
        source = f"results {args.results}" if args.gait in OPTIMISED_GAITS else "fixed"
    settings = AlphaSettings(n_s=args.n_s, n_t=args.n_t, n_body=args.n_body, n_contact=args.n_s,
                             mass=args.mass)
    law = CurvatureLaw(gait, args.L, args.f, not args.no_ramp)
    by_frame = alpha_all_frames(law, settings)
    res = {"gait": name, "params": gait.as_dict(), "source": source, "frame": args.frame,
           "alpha": by_frame[args.frame], "alpha_by_frame": by_frame, "units": "L*f",
           "ramp": law.ramp, "n_s": args.n_s, "n_t": args.n_t, "n_body": args.n_body,
           "mass": args.mass}
    text = "\n".join([f"gait {name}: " + " ".join(f"{k}={v:g}" for k, v in gait.as_dict().items())
                      + f" ({source})",
                      *(f"  alpha[{fr}] = {v:.6f} L f" + (" <-" if fr == args.frame else "")
                        for fr, v in by_frame.items())])
    emit(res, args.json, text)
    return 0


def _optimise(args) -> int:
    import yaml

    from kinematics.config import KinematicsConfig
    from kinematics.gaits import GLOBAL_OPTIMUM, LOCAL_OPTIMUM

    cfg = {}
    if args.config:
        with open(args.config) as fh:
            cfg = (yaml.safe_load(fh) or {}).get("kinematics") or {}
    cfg = dict(cfg)
    for item in args.set:
        key, value = parse_assignment(item)
        if key.startswith("alpha."):
            cfg.setdefault("alpha", {})
            cfg["alpha"] = {**cfg["alpha"], key.split(".", 1)[1]: value}
        elif key in ("L", "f", "ramp"):
            cfg[key] = value
        else:
            cfg["optimise"] = {**(cfg.get("optimise") or {}), key: value}
    kc = KinematicsConfig.from_dict(cfg)
    from kinematics.optimise import run

    res = run(kc.optimise, do_global=args.do_global)
    if args.out:
        from pathlib import Path

        from kinematics.io import write_optimise_results

        write_optimise_results(res, Path(args.out) / "optimise.json", Path(args.out) / "optimise.h5")
    best = res["named_gaits"][GLOBAL_OPTIMUM if args.do_global else LOCAL_OPTIMUM]
    loc = res["named_gaits"][LOCAL_OPTIMUM]
    out = {"params": best["params"], "alpha": best["alpha"], "frame": res["frame"],
           "units": "L*f", LOCAL_OPTIMUM: loc}
    lines = [f"{LOCAL_OPTIMUM} (local from G0, frame {res['frame']}): alpha = "
             f"{loc['alpha']:.6f} L f",
             "   " + " ".join(f"{k}={v:.5g}" for k, v in loc["params"].items())]
    if args.do_global:
        out["local_maxima"] = [{"params": m["params"], "alpha": m["alpha"], "n_hits": m["n_hits"],
                                "alpha_by_frame": m["alpha_by_frame"],
                                "min_distance": m["min_distance"]}
                               for m in res["global"]["local_maxima"]]
        out[GLOBAL_OPTIMUM] = res["named_gaits"][GLOBAL_OPTIMUM]
        lines.append(f"local maxima ({len(out['local_maxima'])}):")
        lines += [f"  alpha = {m['alpha']:.6f}  " + " ".join(f"{k}={v:.5g}" for k, v in m["params"].items())
                  + f"  ({m['n_hits']} starts)" for m in out["local_maxima"]]
    if args.out:
        out["out"] = str(args.out)
    emit(out, args.json, "\n".join(lines))
    return 0


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    try:
        if args.command == "alpha":
            return _alpha(args)
        return _optimise(args)
    except (ParameterError, FileNotFoundError) as exc:
        return fail(str(exc), args.json)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
