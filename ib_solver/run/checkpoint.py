"""Checkpoint trees: everything a :class:`~ib_solver.run.simulation.Simulation` needs to resume.

A checkpoint (format :data:`FORMAT_VERSION`) holds the integrator's state -- time, step, the
following frame, every body's centre/velocity/rotation/force, and the fluid's state per
level and patch (each patch's box and its owned velocity, pressure and advection history
``N^n``, with the previous time step) -- the diagnostics recorded so far, the
Lagrangian-point frames kept for output (positions and point data), the number of field frames already written, the
next output/checkpoint times and, for a run started from another resolution's state, where
that state came from (:mod:`ib_solver.run.sequencing`).  Arrays are stored unchanged
(float64), so a run killed and restarted from its last checkpoint continues with exactly the
same numbers as an uninterrupted run.  The per-patch pieces are joined into the level's
owned layout on reading, so a checkpoint also resumes on another cut of the level into
patches.  The file is written by :func:`ib_solver.run.io.write_checkpoint` (atomically).

Format 1 (written before the patch hierarchy, undulate up to commit ``dcd3033``: no
``format_version``; the velocity, pressure and history as whole-domain arrays with flat keys
``u<d>``, ``p``, ``fluid/n_prev_<d>``) is read and converted to a one-patch level, with a
line on standard error saying so.  A newer format is refused with a message.
"""

from __future__ import annotations

import json
import sys

import numpy as np

from ib_solver.run import io
from ib_solver.run.config import recorded
from ib_solver.run.history import History
from undulate_shared.validation import ParameterError

#: Layout of the checkpoint tree written by :func:`to_tree`.
FORMAT_VERSION = 2


def to_tree(sim) -> dict:
    """Serialisable state of ``sim``."""
    return {
        "format_version": FORMAT_VERSION,
        "integrator": sim.ib.state_dict(),
        "history": sim.history.as_state(),
        "field_history": sim.field_history.as_state(),
        "points_t": np.array(sim.points_t, dtype=float),
        "points_X": (np.array(sim.points_X) if sim.points_X else np.zeros((0, 0, sim.dim))),
        "points_data": {k: np.array(v) for k, v in sim.points_data.items()},
        "n_field_frames": 0 if sim.fields is None else sim.fields.n,
        "next": {"field": sim.next_field, "points": sim.next_points,
                 "points_dense": sim.next_dense, "ckpt": sim.next_ckpt},
        "config_json": json.dumps(sim.config_for_record(), sort_keys=True),
        "init_json": json.dumps(sim.init_from),
        "adaptive": ({} if sim.adaptive is None else
                     {"accumulated": float(sim.adaptive.accumulated),
                      "regrids": int(sim.adaptive.regrids),
                      "reused": int(sim.adaptive.reused)}),
    }


def _legacy_integrator(flat: dict, path) -> dict:
    """A format-1 integrator group as the format-2 one (one patch covering the level)."""
    fluid = dict(flat.get("fluid") or {})
    dim = sum(1 for k in flat if k.startswith("u") and k[1:].isdigit())
    n = tuple(np.asarray(flat["p"]).shape)
    piece = {"lo": np.zeros(dim, dtype=np.int64), "hi": np.array(n) - 1,
             "p": np.asarray(flat["p"], dtype=float)}
    for d in range(dim):
        piece[f"u{d}"] = np.asarray(flat[f"u{d}"], dtype=float)
    has_prev = int(np.asarray(fluid.get("has_prev", 0)))
    if has_prev:
        for d in range(dim):
            piece[f"n_prev_{d}"] = np.asarray(fluid[f"n_prev_{d}"], dtype=float)
    bodies = []
    i = 0
    while f"body{i}" in flat:
        bodies.append(dict(flat[f"body{i}"]))
        i += 1
    zero = np.zeros(dim)
    sys.stderr.write(f"{path}: a format-1 checkpoint (uniform-grid layout); read as one patch\n")
    return {"t": flat["t"], "step": flat["step"],
            "frame": {k: np.asarray(flat.get(f"frame_{k}", zero), dtype=float)
                      for k in ("W", "S", "a")},
            "bodies": bodies,
            "fluid": {"has_prev": has_prev, "dt_prev": fluid.get("dt_prev", 0.0),
                      "steps": fluid.get("steps", 0),
                      "levels": [{"ratio": 1, "patches": [piece]}]}}


def integrator_state(tree: dict, path="checkpoint") -> dict:
    """The integrator group of a checkpoint tree in the current format (format 1 converted;
    a newer format refused naming ``path``)."""
    version = int(np.asarray(tree.get("format_version", 1)))
    if version > FORMAT_VERSION:
        raise ParameterError(f"{path} is a format-{version} checkpoint, newer than this "
                             f"undulate reads (format {FORMAT_VERSION}); update undulate")
    if version == 1:
        return _legacy_integrator(tree["integrator"], path)
    return tree["integrator"]


def save(sim, path) -> None:
    """Write the checkpoint of ``sim`` to ``path``."""
    io.write_checkpoint(path, to_tree(sim))


def config_differences(a: dict, b: dict, prefix: str = "") -> list[str]:
    """The dotted keys whose values differ between two recorded configurations, with the
    two values (``amr.point_values: False != True``)."""
    out = []
    for k in sorted(set(a) | set(b)):
        x, y = a.get(k), b.get(k)
        if isinstance(x, dict) and isinstance(y, dict):
            out += config_differences(x, y, f"{prefix}{k}.")
        elif x != y:
            out.append(f"{prefix}{k}: {x!r} != {y!r}")
    return out


def restore(sim, path) -> int:
    """Load ``path`` into ``sim`` (built from the same configuration); return the field frame count.

    Raises
    ------
    ValueError if the checkpoint was written with a different configuration.
    """
    tree = io.read_checkpoint(path)
    try:
        stored = recorded(tree["config_json"])
    except ParameterError as e:
        raise ValueError(f"checkpoint {path} was written by a different configuration "
                         f"({e})") from e
    current = sim.config_for_record()
    if stored != current:
        raise ValueError(f"checkpoint {path} was written by a different configuration "
                         f"(differing: {', '.join(config_differences(stored, current))})")
    sim.ib.load_state_dict(integrator_state(tree, path))
    ad = tree.get("adaptive") or {}
    if sim.adaptive is not None and ad:
        sim.adaptive.accumulated = float(np.asarray(ad["accumulated"]))
        sim.adaptive.regrids = int(np.asarray(ad["regrids"]))
        sim.adaptive.reused = int(np.asarray(ad.get("reused", 0)))
    sim.init_from = json.loads(tree.get("init_json", "null"))
    sim.history = History.from_state(tree["history"])
    sim.field_history = History.from_state(tree["field_history"])
    sim.points_t = list(np.atleast_1d(tree["points_t"]))
    px = np.asarray(tree["points_X"])
    sim.points_X = list(px) if px.size else []
    # the frames' point data; an array the checkpoint's writer did not keep (an older
    # undulate) is NaN for the frames before it
    data = dict(tree.get("points_data") or {})
    if sim.points_X:
        for k, v in sim.point_data().items():
            if k not in data:
                data[k] = np.full((len(sim.points_X),) + v.shape, np.nan)
    sim.points_data = {k: list(np.asarray(v)) for k, v in data.items()}
    sim.next_field = float(tree["next"]["field"])
    sim.next_points = float(tree["next"]["points"])
    nd = tree["next"].get("points_dense")
    sim.next_dense = sim.dense_points_after(sim.ib.t) if nd is None else float(nd)
    sim.next_ckpt = float(tree["next"]["ckpt"])
    return int(tree["n_field_frames"])
