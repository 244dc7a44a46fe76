"""Command line of reduced_model: ``python -m reduced_model run|modes|power``.

Examples::

    python -m reduced_model run --body table2 --drag lighthill --model pm --json
    python -m reduced_model run --config swimmer.yaml --set B=0.00123 --periods 6 --out run.h5
    python -m reduced_model power --body table1 --set E=2e4 --periods 15 --json
    python -m reduced_model modes --body table2 --json

Parameters are resolved in order: the preset (``--body``), the YAML file
(``--config``; keys = ChainParams fields and the run keys below), the
``--set name=value`` overrides, then the explicit flags. Run keys:
``model``, ``periods``, ``samples_per_period``, ``rtol``, ``gait``,
``exact_curvature``, ``ramp``. With ``--json`` exactly one JSON object is
printed on stdout; progress bars go to stderr.

Speeds (``run``, see :func:`speeds`): the chain swims head first toward -x;
``U_axial_over_Uw`` is its speed along that direction over ``L f`` (positive head
first), ``V_com_m_s`` its mean velocity in the lab's axes (signed).  ``warnings``
lists the model's range checks that failed (:mod:`reduced_model.validity`).
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from typing import Any

from undulate_shared.cli import emit, fail
from undulate_shared.validation import ParameterError, parse_assignment, reject_unknown_keys

from .params import PRESETS, ChainParams

RUN_KEYS = {
    "model": "pm",
    "periods": 5.0,
    "samples_per_period": 100,
    "rtol": 1e-6,
    "gait": None,
    "exact_curvature": False,
    "ramp": True,
}


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python -m reduced_model", description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)
    for name, text in (("run", "simulate a swimmer and report its steady speed"),
                       ("power", "power budget (Eqs. 46-48) over the last steady cycle"),
                       ("modes", "modal analysis of the leading-order chain (Eqs. 49-54)")):
        p = sub.add_parser(name, help=text)
        p.add_argument("--body", choices=sorted(PRESETS), default="table1", help="parameter preset")
        p.add_argument("--config", help="YAML file: ChainParams fields and run keys")
        p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                       help="override one parameter or run key (value parsed as YAML)")
        p.add_argument("--model", choices=["pm", "leading-order", "constrained"])
        p.add_argument("--drag", choices=["taylor", "lighthill"])
        p.add_argument("--gait", help="curvature-law actuation (Eq. 55), e.g. G0; default travelling wave")
        p.add_argument("--periods", type=float)
        p.add_argument("--samples-per-period", type=int)
        p.add_argument("--rtol", type=float)
        p.add_argument("--exact-curvature", action="store_true", default=None,
                       help="exact curvature of the travelling wave instead of y0''")
        p.add_argument("--out", help="write the run to this HDF5 file")
        p.add_argument("--vtk", help="also write the chain motion as VTKHDF")
        p.add_argument("--json", action="store_true", help="print one JSON object")
    return ap


def resolve(args: argparse.Namespace) -> tuple[ChainParams, dict[str, Any]]:
    """Parameters and run options from preset, config file, --set and flags."""
    from .io import read_yaml

    values: dict[str, Any] = {}
    run = dict(RUN_KEYS)
    allowed = set(ChainParams.field_names()) | set(RUN_KEYS)
    sources = []
    if args.config:
        sources.append(read_yaml(args.config))
    sets = dict(parse_assignment(s) for s in args.set)
    sources.append(sets)
    for src in sources:
        reject_unknown_keys("swimmer configuration", src, allowed)
        for k, v in src.items():
            (run if k in RUN_KEYS else values)[k] = v
    if args.drag:
        values["drag"] = args.drag
    for key in ("model", "gait", "periods", "samples_per_period", "rtol", "exact_curvature"):
        v = getattr(args, key)
        if v is not None:
            run[key] = v
    params = ChainParams.from_dict(values, base=PRESETS[args.body])
    return params, run


def _actuation(run: dict[str, Any]):
    from .actuation import CurvatureLawActuation, TravellingWave

    if run["gait"]:
        return CurvatureLawActuation(run["gait"], ramp=bool(run["ramp"]))
    return TravellingWave(exact=bool(run["exact_curvature"]), ramp=bool(run["ramp"]))


def _warnings(res) -> list[dict[str, str]]:
    """The run's range warnings (:mod:`reduced_model.validity`) for the JSON output."""
    return [{"category": c.__name__, "message": m} for c, m in res.warnings]


def _simulate(params, run, progress=True):
    from .simulate import simulate
    from .validity import ReducedModelWarning

    # the range warnings go into the output (``warnings``), not a second time to stderr
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ReducedModelWarning)
        return simulate(params, model=run["model"], actuation=_actuation(run),
                        periods=run["periods"], samples_per_period=int(run["samples_per_period"]),
                        rtol=float(run["rtol"]), progress=progress)


def _write(args, result, extra):
    from .io import write_chain_vtkhdf, write_results_h5

    if args.out:
        write_results_h5(args.out, {"run": result}, attrs=extra)
    if args.vtk:
        write_chain_vtkhdf(args.vtk, result)


def speeds(res, params) -> dict[str, Any]:
    """The steady speeds of a run, named by direction and sign (the ``run --json`` fields).

    The chain starts along +x with its head at the -x end and swims head first, toward -x
    (as the resolved eel of :mod:`ib_solver`).  Over the last full period:

    * ``U_axial_over_Uw`` -- the centre of mass's mean speed along the swimming direction
      (-x) over ``U_w = L f``: positive when the body swims head first (the name and the
      sign of ``ib_solver``'s summary key); ``U_axial_m_s`` the same in m/s;
    * ``V_lateral_over_Uw`` -- its mean transverse (+y) velocity over ``L f``;
    * ``V_com_m_s`` -- the mean centre-of-mass velocity ``[V_x, V_y]`` in the lab's axes (m/s,
      signed: ``V_x = -U_axial_m_s``);
    * ``alpha_x_m_s`` -- ``alpha = sum_i <v_i phi_i> / N``, signed along +x (a swimming speed
      estimate: ``-alpha_x_m_s / U_w`` compares with ``U_axial_over_Uw``);
    * with the Lighthill drag, ``U_axial_over_Uw_eq24`` -- Eq. 24's estimate of
      ``U_axial_over_Uw`` from the run's own link motion.

    Until issue 29 the fields were ``U_over_Uw`` (= ``U_axial_over_Uw``), ``V_over_Uw``
    (= ``V_lateral_over_Uw``), ``steady_speed_m_s`` (= ``V_x``, signed +x: negative for a
    head-first swimmer), ``alpha_m_s`` and ``U_over_Uw_eq24``; they are not printed any more.
    """
    U_w = params.U_w
    vx, vy = res.steady_speed(), res.steady_lateral_speed()
    out: dict[str, Any] = {
        "swimming_direction": "-x",
        "U_w_m_s": U_w,
        "U_axial_over_Uw": -vx / U_w,
        "U_axial_m_s": -vx,
        "V_lateral_over_Uw": vy / U_w,
        "V_com_m_s": [vx, vy],
        "alpha_x_m_s": res.alpha(),
    }
    if params.drag == "lighthill":
        out["U_axial_over_Uw_eq24"] = -res.alpha_eq24() / U_w
    return out


def cmd_run(args) -> int:
    params, run = resolve(args)
    t0 = time.perf_counter()
    res = _simulate(params, run)
    out: dict[str, Any] = {
        **speeds(res, params),
        "model": run["model"],
        "actuation": _actuation(run).describe(),
        "run": {k: run[k] for k in ("periods", "samples_per_period", "rtol")},
        "params": params.to_dict(),
        "warnings": _warnings(res),
        "wall_s": time.perf_counter() - t0,
    }
    _write(args, res, {"summary": {k: v for k, v in out.items() if k != "params"}})
    text = (f"{run['model']} N={params.N} drag={params.drag}: U/(Lf) = "
            f"{out['U_axial_over_Uw']:.5f} along -x (head first), V/(Lf) = "
            f"{out['V_lateral_over_Uw']:.5f} along +y, wall {out['wall_s']:.1f} s")
    text += "".join(f"\nwarning ({w['category']}): {w['message']}" for w in out["warnings"])
    emit(out, args.json, text)
    return 0


def cmd_power(args) -> int:
    from .power import TERMS, power_budget

    params, run = resolve(args)
    res = _simulate(params, run)
    pb = power_budget(res)
    out = {k: pb[k] for k in TERMS}
    out["residuals"] = {k: pb[k] for k in ("dKE_omega", "dKE_y", "dKE_x")}
    out["U_axial_over_Uw"] = res.U_over_Uw()     # head first (-x) positive, see speeds()
    out["model"] = run["model"]
    out["warnings"] = _warnings(res)
    out["params"] = params.to_dict()
    _write(args, res, {"power": {k: pb[k] for k in pb}})
    text = "\n".join(f"{k:10s} {pb[k]: .5e} W" for k in TERMS)
    emit(out, args.json, text)
    return 0


def cmd_modes(args) -> int:
    params, _ = resolve(args)
    try:
        from .modal import modal_analysis
    except ImportError as exc:
        return fail(f"modal analysis is not available: reduced_model.modal could not be imported ({exc})",
                    args.json)
    res = modal_analysis(params)
    d = res.to_dict()
    d["params"] = params.to_dict()
    text = (f"{d.get('n_underdamped')} underdamped, {d.get('n_overdamped')} overdamped modes; "
            f"first natural frequencies (Hz): {list(d.get('freq_hz', []))[:4]}")
    emit(d, args.json, text)
    return 0


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        return {"run": cmd_run, "power": cmd_power, "modes": cmd_modes}[args.command](args)
    except (ParameterError, ValueError, OSError) as exc:
        return fail(str(exc), args.json)


if __name__ == "__main__":
    sys.exit(main())
