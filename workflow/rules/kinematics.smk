# kinematics rules: optimise, alpha_table, gaits (Bhalla et al. 2013, §3.3.2).
# The science lives in the `kinematics` package; scripts are thin.

from kinematics.gaits import names as _gait_names

KIN = f"{RESULTS}/kinematics"
# the named gaits and kinematics.extra_gaits, from the gait registry
KIN_GAITS = _gait_names(config["kinematics"].get("extra_gaits"))


rule optimise:
    output:
        json=f"{KIN}/optimise.json",
        h5=f"{KIN}/optimise.h5",
    params:
        cfg=lambda wc: config["kinematics"],
    log:
        log_path("optimise"),
    benchmark:
        bench_path("optimise")
    script:
        "../scripts/kin_optimise.py"


TARGETS["optimise"] = rules.optimise.output


rule alpha_table:
    input:
        results=rules.optimise.output.json,
    output:
        csv=f"{KIN}/alpha_table.csv",
        h5=f"{KIN}/alpha_table.h5",
    params:
        cfg=lambda wc: config["kinematics"],
    log:
        log_path("alpha_table"),
    benchmark:
        bench_path("alpha_table")
    script:
        "../scripts/kin_alpha_table.py"


TARGETS["alpha_table"] = rules.alpha_table.output


rule gaits:
    input:
        results=rules.optimise.output.json,
    output:
        png=[f"{KIN}/gaits/{g}_midlines.png" for g in KIN_GAITS],
        pdf=[f"{KIN}/gaits/{g}_midlines.pdf" for g in KIN_GAITS],
        vtkhdf=[f"{KIN}/gaits/{g}_backbone.vtkhdf" for g in KIN_GAITS],
    params:
        cfg=lambda wc: config["kinematics"],
        out_dir=lambda wc, output: os.path.dirname(output.png[0]),
    log:
        log_path("gaits"),
    benchmark:
        bench_path("gaits")
    script:
        "../scripts/kin_gaits.py"


TARGETS["gaits"] = rules.gaits.output
