

# ---- analyses of reduced_model (modal, passive, sweeps): Figs. 4-9 and 12 ----
# Science in reduced_model/{modal,passive,sweeps}.py; one thin script for all.

def _rma_cfg(name):
    return lambda wc: (config.get("reduced_model") or {}).get(name) or {}


rule fig4:
    # rigid link under force and phase-shifted torque (Eq. 33 vs integration)
    output:
        png=f"{RESULTS}/reduced_model/fig4.png",
        pdf=f"{RESULTS}/reduced_model/fig4.pdf",
        h5=f"{RESULTS}/reduced_model/fig4.h5",
    params:
        cfg=_rma_cfg("fig4"),
    log:
        log_path("fig4"),
    benchmark:
        bench_path("fig4")
    script:
        "../scripts/rma_target.py"


TARGETS["fig4"] = rules.fig4.output


rule fig5:
    # rigid link in the travelling transverse flow (Eqs. 34-41)
    output:
        png=f"{RESULTS}/reduced_model/fig5.png",
        pdf=f"{RESULTS}/reduced_model/fig5.pdf",
        h5=f"{RESULTS}/reduced_model/fig5.h5",
    params:
        cfg=_rma_cfg("fig5"),
    log:
        log_path("fig5"),
    benchmark:
        bench_path("fig5")
    script:
        "../scripts/rma_target.py"


TARGETS["fig5"] = rules.fig5.output


rule fig6:
    # passive flexible body in the flow (Eqs. 42-45)
    output:
        png=f"{RESULTS}/reduced_model/fig6.png",
        pdf=f"{RESULTS}/reduced_model/fig6.pdf",
        h5=f"{RESULTS}/reduced_model/fig6.h5",
    params:
        cfg=_rma_cfg("fig6"),
    log:
        log_path("fig6"),
    benchmark:
        bench_path("fig6")
    script:
        "../scripts/rma_target.py"


TARGETS["fig6"] = rules.fig6.output


rule fig7:
    # modal analysis of the Table 2 body (Eqs. 49-54)
    output:
        png=f"{RESULTS}/reduced_model/fig7.png",
        pdf=f"{RESULTS}/reduced_model/fig7.pdf",
        h5=f"{RESULTS}/reduced_model/fig7.h5",
    params:
        cfg=_rma_cfg("fig7"),
    log:
        log_path("fig7"),
    benchmark:
        bench_path("fig7")
    script:
        "../scripts/rma_target.py"


TARGETS["fig7"] = rules.fig7.output


rule fig8:
    # free-free beam mode weights of the nonlinear PM deformation
    output:
        png=f"{RESULTS}/reduced_model/fig8.png",
        pdf=f"{RESULTS}/reduced_model/fig8.pdf",
        h5=f"{RESULTS}/reduced_model/fig8.h5",
    params:
        cfg=_rma_cfg("fig8"),
    log:
        log_path("fig8"),
    benchmark:
        bench_path("fig8")
    script:
        "../scripts/rma_target.py"


TARGETS["fig8"] = rules.fig8.output


rule fig9:
    # wave efficiency against forcing frequency
    output:
        png=f"{RESULTS}/reduced_model/fig9.png",
        pdf=f"{RESULTS}/reduced_model/fig9.pdf",
        h5=f"{RESULTS}/reduced_model/fig9.h5",
    params:
        cfg=_rma_cfg("fig9"),
    log:
        log_path("fig9"),
    benchmark:
        bench_path("fig9")
    script:
        "../scripts/rma_target.py"


TARGETS["fig9"] = rules.fig9.output


rule fig12:
    # U/(Lf) and alpha against Young's modulus (a: travelling wave, b: observed optimum)
    output:
        png=f"{RESULTS}/reduced_model/fig12.png",
        pdf=f"{RESULTS}/reduced_model/fig12.pdf",
        h5=f"{RESULTS}/reduced_model/fig12.h5",
    params:
        cfg=_rma_cfg("fig12"),
    log:
        log_path("fig12"),
    benchmark:
        bench_path("fig12")
    script:
        "../scripts/rma_target.py"


TARGETS["fig12"] = rules.fig12.output
