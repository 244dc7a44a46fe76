"""Every immersed-body run of the workflow, its settings checked when the workflow starts.

The workflow config reaches :mod:`ib_solver` through ``ib_solver.common`` (every run),
``ib_solver.eel`` (the 2D eels), ``ib_solver.cases.<name>`` (one case of the ib_solver
rules), and the comparison's own settings and ``comparison.resolved.overrides`` /
``comparison.resolved_3d.overrides``.  :func:`check_workflow_config` builds the overrides of
every run exactly as the rules do (``workflow/rules/ib_solver.smk``'s ``_ib_overrides``;
:func:`comparison.resolved.overrides` and :func:`~comparison.resolved.overrides_3d`), and
checks each with :func:`ib_solver.run.overrides.check_run` -- the solver's own validation,
nothing built or run -- so that a bad value stops ``snakemake -n`` with one message that
names the configuration key, e.g. ``ib_solver.eel.resolution: resolution = 0.3 cells per
metre gives 2 cells along axis 0 ...``.  ``workflow/rules/common.smk`` calls it while the
Snakefile is parsed.

It lives in ``comparison``, the package at the top of the data flow, because it needs the
solver and the comparison's settings both.
"""

from __future__ import annotations

from ib_solver.run.cases import REFERENCE, eel_case_name
from ib_solver.run.config import layer_overrides
from ib_solver.run.overrides import check_run, provenance
from kinematics.gaits import NAMED_GAITS, is_named, user_gaits
from undulate_shared.validation import ParameterError

from .config import ComparisonConfig


def ib_rule_cases() -> list[str]:
    """The cases the ib_solver rules run (``workflow/rules/ib_solver.smk``): the validation
    cases (those with references, :data:`ib_solver.run.cases.REFERENCE`) and one 2D eel per
    named gait; a test checks the list against the workflow's dry run."""
    return [*REFERENCE, *(eel_case_name(g) for g in NAMED_GAITS)]


def ib_rule_overrides(ib_cfg: dict | None, case: str) -> dict:
    """The overrides of one ib_solver rule, as ``ib_solver.smk``'s ``_ib_overrides``."""
    cfg = ib_cfg or {}
    common = dict(cfg.get("common", {}) or {})
    if case.startswith("eel2d"):
        common = layer_overrides(common, cfg.get("eel"))
    return {"common": common, "case": dict((cfg.get("cases", {}) or {}).get(case, {}) or {})}


def _ib_rule_runs(ib_cfg: dict):
    cases = ib_cfg.get("cases") or {}
    run = ib_rule_cases()
    for name in cases:
        if name not in run:
            raise ParameterError(
                f"ib_solver.cases.{name}: no ib_solver rule runs case {name!r} (they run "
                f"{', '.join(run)}); the comparison's runs take comparison.resolved.overrides "
                "and comparison.resolved_3d.overrides")
    for case in run:
        sources = [("ib_solver.common", ib_cfg.get("common"))]
        if case.startswith("eel2d"):
            sources.append(("ib_solver.eel", ib_cfg.get("eel")))
        sources.append((f"ib_solver.cases.{case}", cases.get(case)))
        yield case, ib_rule_overrides(ib_cfg, case), provenance(*sources), f"case {case}"


def _comparison_runs(cfg: dict, ib_cfg: dict):
    from .resolved import case_name, case_name_3d, overrides, overrides_3d

    cmp = ComparisonConfig.from_dict(cfg.get("comparison"))
    kin = cfg.get("kinematics") or {}
    extra = user_gaits(kin.get("extra_gaits"))
    rs = cmp.resolved
    own = {"resolution": "comparison.resolved.resolutions",
           "time.t_end": "comparison.resolved.t_end",
           "output.field_interval": "comparison.resolved.field_interval",
           "output.points_interval": "comparison.resolved.field_interval",
           "output.checkpoint_interval": "comparison.resolved.checkpoint_interval",
           "output.state_times": "comparison.resolved.sequence_time",
           "output.points_dense_interval": "comparison.resolved.points_interval",
           "output.points_dense_from": "comparison.resolved.points_window",
           "body.gait": "comparison.gaits", "case": "comparison.gaits"}
    for gait in cmp.gait_names(kin):
        for res in rs.resolutions:
            over = overrides(ib_cfg, rs, res)            # as comparison.resolved.run_resolved
            if rs.box == "frame":
                case = "eel2d-frame"
                over["case"]["body.gait"] = (gait if is_named(gait)
                                             else [float(x) for x in extra[gait].params])
            elif is_named(gait):
                case = case_name(gait)
            else:
                case = "eel2d"
                over["case"]["body.gait"] = [float(x) for x in extra[gait].params]
            origin = provenance(("ib_solver.common", ib_cfg.get("common")),
                                ("ib_solver.eel", ib_cfg.get("eel")), own,
                                ("comparison.resolved.overrides", rs.overrides))
            yield case, over, origin, f"comparison run {gait} at {res} cells per L"
    r3 = cmp.resolved_3d
    if not r3.enabled:
        return
    p = "comparison.resolved_3d."
    own3 = {"resolution": p + "resolutions", "time.t_end": p + "t_end",
            "output.field_interval": p + "field_interval",
            "output.points_interval": p + "field_interval",
            "output.checkpoint_interval": p + "checkpoint_interval",
            "body.gait": p + "gaits", "amr.levels": p + "resolutions",
            "amr.ratios": p + "resolutions", "amr.vorticity_thresholds": p + "resolutions"}
    for gait in cmp.gait_names_3d(kin):
        params = None if is_named(gait) else extra[gait].params
        for res in r3.resolutions:
            over = overrides_3d(ib_cfg, r3, gait, res, params)
            origin = provenance(("ib_solver.common", ib_cfg.get("common")), own3,
                                ("comparison.resolved_3d.overrides", r3.overrides))
            yield (case_name_3d(r3), over, origin,
                   f"comparison 3D run {gait} at {res} cells per L")


def check_workflow_config(cfg: dict) -> int:
    """Check the settings of every immersed-body run of the workflow config ``cfg``.

    Returns the number of runs checked.  Raises :class:`ParameterError` with one message: one
    line per set of configuration keys at fault (the first run's words; the same keys fail
    the other grids with other numbers), with the number of runs it stops (three named).
    """
    ib_cfg = dict(cfg.get("ib_solver") or {})
    problems: dict[str, list[str]] = {}
    n = 0
    for runs in (_ib_rule_runs(ib_cfg), _comparison_runs(cfg, ib_cfg)):
        for case, over, origin, where in runs:
            n += 1
            try:
                check_run(case, over, origin)
            except ParameterError as exc:
                keys = str(exc).split(": ", 1)[0]
                problems.setdefault(keys, [str(exc)]).append(where)
    if problems:
        lines = []
        for text, *where in problems.values():
            more = f" and {len(where) - 3} more" if len(where) > 3 else ""
            lines.append(f"{text} (in {len(where)} run{'s' if len(where) > 1 else ''}: "
                         f"{'; '.join(where[:3])}{more})")
        raise ParameterError("\n".join(lines))
    return n
