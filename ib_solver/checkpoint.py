"""Checkpoint trees: everything a :class:`~ib_solver.simulation.Simulation` needs to resume.

A checkpoint holds the integrator's state (velocity, pressure, time, step,
every body's centre/velocity/rotation/force, the fluid solver's history such
as the previous advection term and time step), the diagnostics recorded so
far, the Lagrangian-point frames kept for output, the number of field frames
already written, the next output/checkpoint times and, for a run started from
another resolution's state, where that state came from (:mod:`ib_solver.regrid`).  Arrays are stored
unchanged (float64), so a run killed and restarted from its last checkpoint
continues with exactly the same numbers as an uninterrupted run.  The file is
written by :func:`ib_solver.io.write_checkpoint` (atomically).
"""

from __future__ import annotations

import json

import numpy as np

from ib_solver import io
from ib_solver.config import recorded
from ib_solver.diagnostics import History
from kinematics.validation import ParameterError


def to_tree(sim) -> dict:
    """Serialisable state of ``sim``."""
    return {
        "integrator": sim.ib.state_dict(),
        "history": sim.history.as_state(),
        "field_history": sim.field_history.as_state(),
        "points_t": np.array(sim.points_t, dtype=float),
        "points_X": (np.array(sim.points_X) if sim.points_X else np.zeros((0, 0, sim.dim))),
        "n_field_frames": 0 if sim.fields is None else sim.fields.n,
        "next": {"field": sim.next_field, "points": sim.next_points, "ckpt": sim.next_ckpt},
        "config_json": json.dumps(sim.config_for_record(), sort_keys=True),
        "init_json": json.dumps(sim.init_from),
    }


def flat_integrator_state(tree: dict) -> dict:
    """The integrator's state of a checkpoint tree as the flat dict of
    :meth:`~ib_solver.integrator.IBIntegrator.load_state_dict` (keys ``body<i>/<key>``,
    ``fluid/<key>``)."""
    flat = dict(tree["integrator"])
    fluid = flat.pop("fluid", None)
    if isinstance(fluid, dict):
        for k, v in fluid.items():
            flat[f"fluid/{k}"] = v
    # Bodies were written as nested groups body<i>/<key>.
    for k in [k for k in flat if k.startswith("body") and isinstance(flat[k], dict)]:
        for kk, vv in flat.pop(k).items():
            flat[f"{k}/{kk}"] = vv
    return flat


def save(sim, path) -> None:
    """Write the checkpoint of ``sim`` to ``path``."""
    io.write_checkpoint(path, to_tree(sim))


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
    if stored != sim.config_for_record():
        raise ValueError(f"checkpoint {path} was written by a different configuration")
    sim.ib.load_state_dict(flat_integrator_state(tree))
    sim.init_from = json.loads(tree.get("init_json", "null"))
    sim.history = History.from_state(tree["history"])
    sim.field_history = History.from_state(tree["field_history"])
    sim.points_t = list(np.atleast_1d(tree["points_t"]))
    px = np.asarray(tree["points_X"])
    sim.points_X = list(px) if px.size else []
    sim.next_field = float(tree["next"]["field"])
    sim.next_points = float(tree["next"]["points"])
    sim.next_ckpt = float(tree["next"]["ckpt"])
    return int(tree["n_field_frames"])
