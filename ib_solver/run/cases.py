"""Validation cases shipped by name (``python -m ib_solver run --case NAME``).

Each case is a set of overrides of :data:`ib_solver.run.config.DEFAULTS`; any value
can be changed again with ``--set``.  Set-ups (our choices, see the report):

* ``cylinder-re20/40/100/200`` -- fixed cylinder ``D = 1`` at ``(16, 16)`` in a
  periodic box ``[0, 64] x [0, 32]`` (blockage ``D / L_y = 1/32``; 16 D from
  the inflow, 43 D to the fringe) with a uniform background flow ``U = 1``
  maintained by a fringe band ``x in [59, 64]`` (Nordström et al. 1999);
  ``mu = U D / Re``.  The box matters: in ``32 x 16`` the Re 40 drag was
  4-5 % higher at the same resolution.  References (Dennis & Chang 1970,
  Liu, Zheng & Sung 1998 and others) are in :data:`REFERENCE` with each
  quantity's band and its sources.  At Re 100 and 200 an initial cross-flow
  perturbation of 0.1 U (``fluid.perturbation``) starts the shedding.
* ``channel-cylinder-re20`` -- Schäfer & Turek 1996 benchmark 2D-1: cylinder
  ``D = 0.1`` at ``(0.2, 0.2)`` in the channel ``[0, 2.2] x [0, 0.41]`` with
  no-slip walls, parabolic inflow of mean ``0.2`` (peak 0.3), convective
  outflow, ``nu = 1e-3`` (``Re = 20`` on the mean), steady.  The bounded
  (multigrid) path with a body; the resolution must be a multiple of 100.
* ``oscillating-cylinder`` -- Dütsch et al. 1998: in-line oscillation in fluid
  at rest, ``Re = U_max D / nu = 100``, ``KC = U_max / (f D) = 5``.
* ``sphere-re100`` -- fixed sphere ``D = 1`` at ``(4, 4, 4)`` in a periodic box
  ``16 x 8 x 8`` with a fringe ``x in [13, 16]`` (reference Cd ~= 1.09).
* ``eel3d`` -- the same eel in 3D, ``8L x 4L x L`` (runs; not validated).
* ``eel2d`` (gait G0), ``eel2d-G1``, ``eel2d-G2``, ``eel2d-Gglobal`` (one per named gait of
  :mod:`kinematics.gaits`, named by :func:`eel_case_name`) -- IBAMR's
  eel2d: ``L = 1``, ``rho = 1``, ``mu = 0.785 / 5609``, periodic ``8L x 4L``,
  ``f = 1``, tanh ramp, fluid at rest, no fringe.
* ``cylinder-re100-amr``, ``eel2d-amr``, ``sphere-re100-amr`` -- the adaptive-grid variants
  (``amr`` block, :mod:`ib_solver.ib.adaptive`): the cylinder at finest ``D/32`` over three
  levels (ratios 4, 4; cells with ``|omega| > 0.5, 1`` per second refined on levels 0, 1); the
  eel on IBAMR's eel2d hierarchy (coarsest ``32 x 16``, ratio 4, four levels, finest 256 cells
  per L, thresholds 0.25, 0.5, 1); gait by ``--set body.gait=G1``; the sphere at finest
  ``D/16`` over three levels (coarsest ``D/4``, ratios 2, 2, thresholds 0.5, 1).  The finest
  spacing by ``--set resolution=...`` (a multiple of the coarsest cells' ``prod(ratios)``).
* ``eel2d-carling`` -- the eel of IBAMR's ``eel2d`` example with the kinematics it ships:
  the prescribed midline of Carling, Williams & Bowtell (1998), lateral displacement
  ``0.125 L ((s/L + 0.03125)/1.03125) sin(2 pi (s/L - f t))`` (wavelength L, tail amplitude
  0.125 L, peak tail speed ``2 pi f 0.125 L = 0.785 L f``), made inextensible
  (:mod:`kinematics.carling`; ``--set body.kinematics=carling-graph`` for the example's own
  stretching midline), no ramp (the body starts bent in fluid at rest, as in the example),
  on the same body, ``mu = 0.785 / 5609`` (Re 5609 on the tail speed, 7145 on ``L^2 f /
  nu``), periodic ``8L x 4L``; adaptive: coarsest ``32 x 16`` (``L/4``), four levels, ratios
  4, 4, 4 (finest ``L/256``), cells with ``|omega| > 0.5, 1, 2`` per second refined on levels
  0-2.  The finest spacing is ``resolution`` (cells per L) with ``amr.levels`` and
  ``amr.ratios`` keeping the coarsest at ``L/4``: ``--set resolution=128 --set amr.levels=4
  --set amr.ratios=[4,4,2] --set amr.vorticity_thresholds=[0.5,1.0,2.0]`` for ``L/128``,
  ``resolution=64``, ``amr.levels=3``, ``amr.ratios=[4,4]``, thresholds ``[0.5,1.0]`` for
  ``L/64``.  Its summary adds the slip ratio (``slip_ratio``, :mod:`kinematics.wave`; give
  ``output.points_interval`` 0.02 so that the points sample the wave) and ``U_over_U_tail``.
* ``eel3d-amr`` -- the 3D eel of ``eel3d`` on the paper's hierarchy with cubic cells:
  coarsest ``L/4`` (``32 x 16 x 4``; the paper's ``32 x 16 x 8`` has cells of
  ``0.25 x 0.25 x 0.125`` L, which this solver does not support), ratios 4, 4, 2, four
  levels, finest ``L/128`` in every direction (the paper's finest is ``L/128`` in x and y,
  ``L/256`` in z), cells with ``|omega| > 2f`` refined on levels 0-2 as in the paper; gait
  by ``--set body.gait=G1``.  The finest spacing is ``resolution`` (cells per L), with
  ``amr.levels`` and ``amr.ratios`` giving the coarsest ``L/4`` again: ``--set resolution=64
  --set amr.levels=3 --set amr.ratios=[4,4] --set amr.vorticity_thresholds=[2,2]`` for
  ``L/64``, ``resolution=32``, ``amr.ratios=[4,2]`` for ``L/32``.
* ``eel2d-frame`` -- the same eel (gait G0; ``--set body.gait=G1`` etc.) in a
  periodic ``5L x 2L`` box that follows it (``frame.enabled``,
  :class:`ib_solver.ib.frame.FollowingFrame`): the eel is held near
  ``x = 1.5 L``, the flow enters from the fringe ``x in [4L, 5L]`` (relaxed to
  the lab-frame fluid at rest) and its wake leaves through it.  A quarter of
  the cells of ``eel2d``; the speed differs from ``eel2d``'s by the box and the
  frame (-2.1 % at 64 and -1.5 % at 128 cells per L for G2, see ``VALIDATION.md``);
  not for Gglobal, whose frame and lab runs part by 7 % at 192 cells per L.
"""

from __future__ import annotations

import copy
from typing import NamedTuple

from kinematics.gaits import NAMED_GAITS
from undulate_shared.validation import require_choice


def _cylinder(re: float, t_end: float, t_avg: float) -> dict:
    return {
        "case": f"cylinder-re{re:g}",
        "domain": {"lower": [0.0, 0.0], "upper": [64.0, 32.0], "bc": ["periodic", "periodic"]},
        "resolution": 16.0,
        "fluid": {"rho": 1.0, "mu": 1.0 / re, "U_inf": [1.0, 0.0],
                  "perturbation": 0.1 if re > 50 else 0.0},
        "fringe": {"enabled": True, "x0": 59.0, "x1": 64.0, "sigma_max": 5.0},
        "body": {"type": "cylinder", "centre": [16.0, 16.0], "diameter": 1.0},
        "time": {"t_end": t_end, "dt_max": 0.05},
        "analysis": {"U_ref": 1.0, "t_avg": t_avg},
    }


def eel_case_name(gait: str) -> str:
    """The shipped 2D eel case of a named gait (:mod:`kinematics.gaits`): ``eel2d`` for the
    first (G0), ``eel2d-<gait>`` for the others."""
    return "eel2d" if gait == NAMED_GAITS[0] else f"eel2d-{gait}"


def _eel(gait: str) -> dict:
    return {
        "case": eel_case_name(gait),
        "domain": {"lower": [0.0, 0.0], "upper": [8.0, 4.0], "bc": ["periodic", "periodic"]},
        "resolution": 64.0,
        "fluid": {"rho": 1.0, "mu": 0.785 / 5609.0, "U_inf": [0.0, 0.0]},
        "fringe": {"enabled": False},
        "body": {"type": "eel", "centre": [5.0, 2.0], "gait": gait, "length": 1.0,
                 "tail_beat_frequency": 1.0, "ramp": True, "profile": "ibamr"},
        "time": {"t_end": 10.0, "dt_max": 0.01},
        "analysis": {"U_ref": 1.0, "t_avg": 5.0},
    }


def _carling() -> dict:
    """The eel2d set-up with the Carling midline (``body.kinematics = carling``, no ramp)."""
    base = _eel("G0")
    base["body"].update(kinematics="carling", ramp=False)
    return base


def _amr(base: dict, name: str, resolution: float, ratios, thresholds) -> dict:
    """``base`` on the adaptive grid: finest ``resolution``, the ratios and vorticity
    thresholds given (IBAMR-like tagging and regridding settings otherwise, except that a
    regrid keeps the current hierarchy while it still holds the tags and has at most 25 %
    more cells than a new one: ``amr.reuse_tolerance`` 0.25, see :mod:`ib_solver.ib.adaptive`;
    ``--set amr.reuse_tolerance=null`` for IBAMR's every-regrid behaviour)."""
    return {**copy.deepcopy(base), "case": name, "resolution": float(resolution),
            "amr": {"levels": len(ratios) + 1, "ratios": list(ratios),
                    "vorticity_thresholds": list(thresholds), "regrid_interval": 0.5,
                    "tag_buffer": 2, "efficiency": 0.6, "combine": 0.8,
                    "reuse_tolerance": 0.25}}


#: the fixed sphere at Re 100 (``sphere-re100``)
_SPHERE = {
    "case": "sphere-re100",
    "dim": 3,
    "domain": {"lower": [0.0, 0.0, 0.0], "upper": [16.0, 8.0, 8.0],
               "bc": ["periodic", "periodic", "periodic"]},
    "resolution": 8.0,
    "fluid": {"rho": 1.0, "mu": 0.01, "U_inf": [1.0, 0.0, 0.0]},
    "fringe": {"enabled": True, "x0": 13.0, "x1": 16.0, "sigma_max": 5.0},
    "body": {"type": "sphere", "centre": [4.0, 4.0, 4.0], "diameter": 1.0},
    "time": {"t_end": 30.0, "dt_max": 0.05},
    "analysis": {"U_ref": 1.0, "t_avg": 20.0},
}


#: the 3D curvature-law eel (IBAMR eel3d-like body: elliptical sections) in 8L x 4L x L (the
#: paper's domain) on a uniform grid (``eel3d``); coarse uniform grids resolve the body poorly
_EEL3D = {
    "case": "eel3d",
    "dim": 3,
    "domain": {"lower": [0.0, 0.0, 0.0], "upper": [8.0, 4.0, 1.0],
               "bc": ["periodic", "periodic", "periodic"]},
    "resolution": 16.0,
    "fluid": {"rho": 1.0, "mu": 0.785 / 5609.0, "U_inf": [0.0, 0.0, 0.0]},
    "fringe": {"enabled": False},
    "body": {"type": "eel", "centre": [5.0, 2.0, 0.5], "gait": "G0", "length": 1.0,
             "tail_beat_frequency": 1.0, "ramp": True, "profile": "ibamr"},
    "time": {"t_end": 6.0, "dt_max": 0.01},
    "analysis": {"U_ref": 1.0, "t_avg": 5.0},
}


CASES: dict[str, dict] = {
    "cylinder-re20": _cylinder(20, 40.0, 30.0),
    "cylinder-re40": _cylinder(40, 50.0, 40.0),
    "cylinder-re100": _cylinder(100, 150.0, 100.0),
    "cylinder-re200": _cylinder(200, 70.0, 40.0),  # shedding saturated by t ~ 30
    "channel-cylinder-re20": {
        "case": "channel-cylinder-re20",
        "domain": {"lower": [0.0, 0.0], "upper": [2.2, 0.41], "bc": ["inflow-outflow", "wall"],
                   "inflow": 0.2, "inflow_profile": "parabolic"},
        "resolution": 200.0,
        "fluid": {"rho": 1.0, "mu": 1.0e-3, "U_inf": [0.0, 0.0]},
        "fringe": {"enabled": False},
        "body": {"type": "cylinder", "centre": [0.2, 0.2], "diameter": 0.1},
        "time": {"t_end": 15.0, "dt_max": 0.01},
        "analysis": {"U_ref": 0.2, "t_avg": 12.0},
    },
    "oscillating-cylinder": {
        "case": "oscillating-cylinder",
        "domain": {"lower": [0.0, 0.0], "upper": [24.0, 24.0], "bc": ["periodic", "periodic"]},
        "resolution": 16.0,
        "fluid": {"rho": 1.0, "mu": 0.01, "U_inf": [0.0, 0.0]},
        "fringe": {"enabled": False},
        # KC = 2 pi A / D = 5, f = U_max / (KC D) = 0.2 Hz, Re = U_max D / nu = 100.
        "body": {"type": "oscillating_cylinder", "centre": [12.0, 12.0], "diameter": 1.0,
                 "amplitude": 5.0 / (2.0 * 3.141592653589793), "frequency": 0.2},
        "time": {"t_end": 25.0, "dt_max": 0.05},
        "analysis": {"U_ref": 1.0, "t_avg": 10.0},
    },
    "sphere-re100": _SPHERE,
    "eel3d": _EEL3D,
    **{eel_case_name(g): _eel(g) for g in NAMED_GAITS},
    # the adaptive variants: cylinder at finest D/32 (coarsest D/2, ratios 4, 4); IBAMR's
    # eel2d hierarchy (coarsest 32 x 16, ratio 4, 4 levels: finest 256 cells per L; its
    # vorticity thresholds 0.25, 0.5, 1 on levels 0-2)
    "cylinder-re100-amr": _amr(_cylinder(100, 150.0, 100.0), "cylinder-re100-amr", 32.0,
                               (4, 4), (0.5, 1.0)),
    "eel2d-amr": _amr(_eel("G0"), "eel2d-amr", 256.0, (4, 4, 4), (0.25, 0.5, 1.0)),
    "sphere-re100-amr": _amr(_SPHERE, "sphere-re100-amr", 16.0, (2, 2), (0.5, 1.0)),
    # IBAMR's eel2d example as it ships its kinematics: the Carling midline, no ramp
    "eel2d-carling": _amr(_carling(), "eel2d-carling", 256.0, (4, 4, 4), (0.5, 1.0, 2.0)),
    # the paper's 3D hierarchy with cubic cells: coarsest L/4 (32 x 16 x 4), ratios 4, 4, 2,
    # finest L/128, |omega| > 2f tagged on levels 0-2
    "eel3d-amr": _amr(_EEL3D, "eel3d-amr", 128.0, (4, 4, 2), (2.0, 2.0, 2.0)),
    "eel2d-frame": {
        **_eel("G0"),
        "case": "eel2d-frame",
        "domain": {"lower": [0.0, 0.0], "upper": [5.0, 2.0], "bc": ["periodic", "periodic"]},
        "fringe": {"enabled": True, "x0": 4.0, "x1": 5.0, "sigma_max": 10.0},
        "frame": {"enabled": True, "tau": 1.0},
        "body": {**_eel("G0")["body"], "centre": [1.5, 1.0]},
    },
}


def get_case(name: str) -> dict:
    """A deep copy of the overrides of case ``name``."""
    require_choice("case", name, CASES)
    return copy.deepcopy(CASES[name])


class Ref(NamedTuple):
    """A literature reference: the primary value and the band spanned by the sources."""

    value: float
    low: float
    high: float
    sources: str


#: Reference values of the validation cases.  ``value`` is the primary source
#: (the first one named), ``[low, high]`` the spread of the sources named.
REFERENCE: dict[str, dict[str, Ref]] = {
    "cylinder-re20": {
        "Cd": Ref(2.045, 2.00, 2.06, "Dennis & Chang 1970 2.045; Fornberg 1980 2.00; "
                  "Linnick & Fasel 2005 2.06; Taira & Colonius 2007 2.06"),
        "recirculation_length": Ref(0.94, 0.91, 0.94, "Dennis & Chang 1970 0.94; Fornberg 1980 "
                                    "0.91; Linnick & Fasel 2005 0.93; Taira & Colonius 2007 0.94"),
    },
    "cylinder-re40": {
        "Cd": Ref(1.522, 1.498, 1.54, "Dennis & Chang 1970 1.522; Fornberg 1980 1.498; "
                  "Linnick & Fasel 2005 1.54; Taira & Colonius 2007 1.54"),
        "recirculation_length": Ref(2.345, 2.24, 2.345, "Dennis & Chang 1970 2.345; Fornberg "
                                    "1980 2.24; Linnick & Fasel 2005 2.28; Taira & Colonius "
                                    "2007 2.30"),
    },
    "cylinder-re100": {
        "Cd": Ref(1.35, 1.33, 1.45, "Liu, Zheng & Sung 1998 1.35; Calhoun 2002 1.33; "
                  "Lai & Peskin 2000 1.447"),
        "Cl_amplitude": Ref(0.339, 0.298, 0.339, "Liu, Zheng & Sung 1998 0.339; Lai & Peskin "
                            "2000 0.330; Calhoun 2002 0.298"),
        "St": Ref(0.164, 0.164, 0.175, "Liu, Zheng & Sung 1998 0.164; Lai & Peskin 2000 "
                  "0.165; Calhoun 2002 0.175"),
    },
    "cylinder-re200": {
        "Cd": Ref(1.31, 1.31, 1.40, "Liu, Zheng & Sung 1998 1.31; Linnick & Fasel 2005 1.34; "
                  "Braza et al. 1986 1.40"),
        "Cl_amplitude": Ref(0.69, 0.668, 0.75, "Liu, Zheng & Sung 1998 0.69; Calhoun 2002 "
                            "0.668; Linnick & Fasel 2005 0.69; Braza et al. 1986 0.75"),
        "St": Ref(0.192, 0.192, 0.202, "Liu, Zheng & Sung 1998 0.192; Linnick & Fasel 2005 "
                  "0.197; Calhoun 2002 0.202"),
    },
    "channel-cylinder-re20": {
        "Cd": Ref(5.58, 5.57, 5.59, "Schäfer & Turek 1996 (2D-1) 5.57-5.59"),
        "Cl_mean": Ref(0.0107, 0.0104, 0.0110, "Schäfer & Turek 1996 (2D-1) 0.0104-0.0110"),
        "recirculation_length": Ref(0.847, 0.842, 0.852, "Schäfer & Turek 1996 (2D-1) "
                                    "L_a = 0.0842-0.0852 for D = 0.1"),
    },
    "sphere-re100": {
        "Cd": Ref(1.09, 1.08, 1.09, "Clift, Grace & Weber 1978 1.09; Fornberg 1988 1.085; "
                  "Johnson & Patel 1999 1.08"),
    },
    "oscillating-cylinder": {
        "Cd_morison": Ref(2.09, 2.09, 2.09, "Dütsch et al. 1998 2.09"),
        "Ci_morison": Ref(1.45, 1.45, 1.45, "Dütsch et al. 1998 1.45"),
    },
}

#: Allowed distance from the reference band (the issue's 5 %).
BAND_TOLERANCE = 0.05

QUANTITIES = ("Cd", "Cl_amplitude", "Cl_mean", "St", "recirculation_length", "Cd_morison", "Ci_morison",
              "U_over_Uw", "U_over_U_tail", "slip_ratio")


def band_error(v: float, ref: Ref) -> float:
    """Relative distance of ``v`` from ``[ref.low, ref.high]`` (0 inside, signed outside)."""
    if v > ref.high:
        return (v - ref.high) / ref.high
    if v < ref.low:
        return (v - ref.low) / ref.low
    return 0.0


def compare(summary: dict) -> list[dict]:
    """Rows of one run summary against :data:`REFERENCE`.

    Each row: ``case, quantity, value, reference`` (primary), ``rel_error``
    (against the primary value), ``band_low, band_high, band_error`` (distance
    from the band), ``within`` (``|band_error| <= BAND_TOLERANCE``), ``sources``.
    """
    ref = REFERENCE.get(summary.get("case", ""), {})
    rows = []
    for q in QUANTITIES:
        if q in summary and summary[q] is not None:
            r = ref.get(q)
            v = float(summary[q])
            row = {"case": summary["case"], "quantity": q, "value": v,
                   "reference": None, "rel_error": None, "band_low": None, "band_high": None,
                   "band_error": None, "within": None, "sources": None,
                   "resolution": summary.get("resolution"), "grid": summary.get("grid")}
            if r is not None:
                be = band_error(v, r)
                row.update(reference=r.value, rel_error=(v - r.value) / r.value, band_low=r.low,
                           band_high=r.high, band_error=be,
                           within=bool(abs(be) <= BAND_TOLERANCE), sources=r.sources)
            rows.append(row)
    return rows


def validation_table(summary_paths, csv_path, json_path) -> list[dict]:
    """Tabulate run summaries against :data:`REFERENCE` (CSV and JSON)."""
    from ib_solver.run import io

    rows = [row for p in summary_paths for row in compare(io.read_json(p))]
    io.write_csv(csv_path, rows, ["case", "quantity", "value", "reference", "rel_error",
                                  "band_low", "band_high", "band_error", "within", "resolution",
                                  "grid", "sources"])
    io.write_json(json_path, {"rows": rows})
    return rows
