# ib_solver rules: validation cases and 2D eels with named gaits (issue 4).
# One named target per case: `snakemake ib_cylinder_re40`, `snakemake ib_eel2d_G1`, ...
# Each runs `ib_solver.run.simulation.run_case` with the overrides of
# config["ib_solver"]["cases"][<case>] on top of the shipped case; `ib_validation`
# tabulates every summary against its reference.

IBS = f"{RESULTS}/ib_solver"

IB_CASES = {
    "ib_cylinder_re20": "cylinder-re20",
    "ib_cylinder_re40": "cylinder-re40",
    "ib_cylinder_re100": "cylinder-re100",
    "ib_cylinder_re200": "cylinder-re200",
    "ib_channel_cylinder_re20": "channel-cylinder-re20",
    "ib_oscillating_cylinder": "oscillating-cylinder",
    "ib_sphere_re100": "sphere-re100",
}
# one 2D eel per named gait (kinematics.gaits); the optimised ones need optimise.json
from kinematics.gaits import NAMED_GAITS, needs_optimisation
from ib_solver.run.cases import eel_case_name
# the overrides of one case, as the config check at parse time builds them (common.smk)
from comparison.solver_runs import ib_rule_overrides as _ib_overrides

IB_CASES.update({f"ib_eel2d_{_g}": eel_case_name(_g) for _g in NAMED_GAITS})
_IB_OPTIMISED = {eel_case_name(_g) for _g in NAMED_GAITS if needs_optimisation(_g)}


for _rule_name, _case in IB_CASES.items():

    rule:
        name:
            _rule_name
        input:
            results=(rules.optimise.output.json if _case in _IB_OPTIMISED else []),
        output:
            summary=f"{IBS}/{_case}/summary.json",
            diagnostics=f"{IBS}/{_case}/diagnostics.h5",
            fields=f"{IBS}/{_case}/fields.vtkhdf",
            points=f"{IBS}/{_case}/points.vtkhdf",
        params:
            case=_case,
            # ib_solver.common (+ .eel for the eels) and ib_solver.cases.<case>
            overrides=lambda wc, c=_case: _ib_overrides(config.get("ib_solver"), c),
            outdir=lambda wc, output: os.path.dirname(output.summary),
        threads: solver_threads(_case, _ib_overrides(config.get("ib_solver"), _case))  # workers
        log:
            log_path(_rule_name),
        benchmark:
            bench_path(_rule_name)
        script:
            "../scripts/ib_run.py"

    TARGETS[_rule_name] = getattr(rules, _rule_name).output


rule ib_validation:
    input:
        summaries=[f"{IBS}/{c}/summary.json" for c in IB_CASES.values()],
    output:
        csv=f"{IBS}/validation.csv",
        json=f"{IBS}/validation.json",
    log:
        log_path("ib_validation"),
    benchmark:
        bench_path("ib_validation")
    script:
        "../scripts/ib_validation.py"


TARGETS["ib_validation"] = rules.ib_validation.output
