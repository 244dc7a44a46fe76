"""Values the rules compute from the config: parameter sections, solver threads, the resolved
runs' cluster requests and their grid-sequencing inputs.

Pure functions of their arguments (the config or the parsed settings objects), so the rules
files pass what they use explicitly. See ``workflow/lib/__init__.py`` for how to import them.
"""

from __future__ import annotations


def config_section(config: dict, *keys: str) -> dict:
    """The nested section ``config[keys[0]][keys[1]]...``; an absent or empty (None) level is
    ``{}``."""
    node = config
    for key in keys:
        node = (node or {}).get(key) or {}
    return node


def solver_threads(case: str, overrides: dict | None) -> int:
    """FFT threads of one ib_solver run, its ``fluid.workers`` after the config's overrides
    (as ``ib_solver.run.simulation.run_case`` applies them): the rule's threads, so a local
    run with ``--cores N`` and a Slurm job (``--cpus-per-task``) give the run the CPUs it
    uses."""
    from ib_solver.run.cases import get_case
    from ib_solver.run.config import DEFAULTS, apply_overrides, merge

    cfg = merge(DEFAULTS, get_case(case))
    for part in ("common", "case"):
        cfg = apply_overrides(cfg, dict((overrides or {}).get(part, {}) or {}))
    return int(cfg["fluid"]["workers"])


# ---- the comparison's resolved runs (workflow/rules/comparison.smk) ----

def resolved_resources(resolved, res: int) -> dict:
    """Cluster request ``{"runtime", "mem_mb"}`` of one 2D eel run at ``res`` cells per L
    (``comparison.resolved.estimate_resources``; a sequenced run simulates from
    ``sequence_time`` on). ``resolved``: the comparison's ``ResolvedSettings``."""
    from comparison.resolved import box_area, estimate_resources

    cfl = float(resolved.overrides.get("fluid.cfl", 0.3))
    start = resolved.sequence_time if res in resolved.sequenced else 0.0
    return estimate_resources(res, resolved.t_end - start, cfl, area=box_area(resolved))


def resolved_3d_resources(resolved_3d, res: int) -> dict:
    """Cluster request of one 3D eel run: the cost model of the eel3d-amr runs measured on this
    machine (cells, steps, CPU-s per cell and step, memory;
    ``comparison.resolved.estimate_resources_3d``), with a margin of 3."""
    from comparison.resolved import estimate_resources_3d

    return estimate_resources_3d(res, resolved_3d.t_end, resolved_3d.adaptive)


def fig11_3d_mem_mb(resolved_3d, finest: int) -> int:
    """Memory (MB) of the 3D figures at rung ``finest``: the resampled box, ~6 L^3 at the
    finest spacing, ~100 bytes a sample in all (the vorticity, velocity, their magnitude and
    the contour's copies), and the hierarchy."""
    h = resolved_3d.spacing or 1.0 / finest
    return int(1500 + 6.0 / h**3 * 100 / 1e6
               + resolved_3d_resources(resolved_3d, finest)["mem_mb"] / 3)


def start_inputs(resolved, eel_dir: str, gait: str, res) -> list[str]:
    """The state a sequenced resolution ``res`` of ``gait`` starts from, as the rule's input:
    in the ``sequence_from`` run's folder under ``eel_dir`` (``{CMP}/eel``); ``[]`` for a
    run from rest."""
    from comparison.resolved import start_state

    st = start_state(resolved, int(res), f"{eel_dir}/{gait}/n{resolved.sequence_from}")
    return [] if st is None else [str(st)]


def sequence_source(resolved, eel_dir: str, gait: str, res) -> str | None:
    """Folder of the run a sequenced resolution starts from (None for a run from rest)."""
    if not start_inputs(resolved, eel_dir, gait, res):
        return None
    return f"{eel_dir}/{gait}/n{resolved.sequence_from}"


def resolved_threads(cmp, ib_cfg: dict | None, dim: int) -> int:
    """The FFT threads (``fluid.workers``) of the resolved runs of the study ``cmp`` (the
    ``ComparisonConfig``) in ``dim`` dimensions: those of its first resolution (rung)."""
    from comparison.resolved import overrides

    if dim == 3:
        from comparison.resolved import case_name_3d, overrides_3d

        r3 = cmp.resolved_3d
        return solver_threads(case_name_3d(r3),
                              overrides_3d(ib_cfg, r3, "G0", list(r3.resolutions)[0]))
    case = "eel2d-frame" if cmp.resolved.box == "frame" else "eel2d"
    return solver_threads(case, overrides(ib_cfg, cmp.resolved, list(cmp.resolved.resolutions)[0]))
