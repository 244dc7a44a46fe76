# ib_solver rules: validation cases and 2D eels with named gaits (issue 4).
# One named target per case: `snakemake ib_cylinder_re40`, `snakemake ib_eel2d_G1`, ...
# Each runs `ib_solver.simulation.run_case` with the overrides of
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
    "ib_eel2d_G0": "eel2d",
    "ib_eel2d_G1": "eel2d-G1",
    "ib_eel2d_G2": "eel2d-G2",
    "ib_eel2d_Gglobal": "eel2d-Gglobal",
}


def _ib_overrides(case):
    from ib_solver.config import layer_overrides

    cfg = config.get("ib_solver", {}) or {}
    common = dict(cfg.get("common", {}) or {})
    if case.startswith("eel2d"):
        common = layer_overrides(common, cfg.get("eel"))
    return {"common": common, "case": dict((cfg.get("cases", {}) or {}).get(case, {}) or {})}


for _rule_name, _case in IB_CASES.items():

    rule:
        name:
            _rule_name
        input:
            results=(rules.optimise.output.json
                     if _case in ("eel2d-G2", "eel2d-Gglobal") else []),
        output:
            summary=f"{IBS}/{_case}/summary.json",
            diagnostics=f"{IBS}/{_case}/diagnostics.h5",
            fields=f"{IBS}/{_case}/fields.vtkhdf",
            points=f"{IBS}/{_case}/points.vtkhdf",
        params:
            case=_case,
            overrides=lambda wc, c=_case: _ib_overrides(c),
            outdir=f"{IBS}/{_case}",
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
