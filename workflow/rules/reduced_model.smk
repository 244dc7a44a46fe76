# ---- chain models of reduced_model (PM, constrained, leading order): Figs. 2-3, Table 3 ----
# Science in reduced_model/targets.py; thin scripts workflow/scripts/rm_*.py.

from workflow.lib.rule_helpers import config_section as _section


rule fig2:
    # Table 1 body, Taylor drag, B = 2.5 and 3.5 cm: PM (solid) vs constrained (dashed)
    output:
        png=f"{RESULTS}/reduced_model/fig2.png",
        pdf=f"{RESULTS}/reduced_model/fig2.pdf",
        h5=f"{RESULTS}/reduced_model/fig2.h5",
        vtk=f"{RESULTS}/reduced_model/fig2_chain.vtkhdf",
    params:
        cfg=lambda wc: _section(config, "reduced_model", "fig2"),
    log:
        log_path("fig2"),
    benchmark:
        bench_path("fig2")
    script:
        "../scripts/rm_fig2.py"


TARGETS["fig2"] = rules.fig2.output


rule fig3:
    # Table 2 body, Lighthill drag: constrained, PM and leading-order models
    output:
        png=f"{RESULTS}/reduced_model/fig3.png",
        pdf=f"{RESULTS}/reduced_model/fig3.pdf",
        h5=f"{RESULTS}/reduced_model/fig3.h5",
        vtk=f"{RESULTS}/reduced_model/fig3_chain.vtkhdf",
    params:
        cfg=lambda wc: _section(config, "reduced_model", "fig3"),
    log:
        log_path("fig3"),
    benchmark:
        bench_path("fig3")
    script:
        "../scripts/rm_fig3.py"


TARGETS["fig3"] = rules.fig3.output


rule table3:
    # power budget (Eqs. 46-48) of the PM chain against Young's modulus
    output:
        csv=f"{RESULTS}/reduced_model/table3.csv",
        h5=f"{RESULTS}/reduced_model/table3.h5",
        png=f"{RESULTS}/reduced_model/table3.png",
        pdf=f"{RESULTS}/reduced_model/table3.pdf",
    params:
        cfg=lambda wc: _section(config, "reduced_model", "table3"),
    log:
        log_path("table3"),
    benchmark:
        bench_path("table3")
    script:
        "../scripts/rm_table3.py"


TARGETS["table3"] = rules.table3.output



# ---- analyses of reduced_model (modal, passive, sweeps): Figs. 4-9 and 12 ----
# Science in reduced_model/{modal,passive,sweeps}.py; one thin script for all.

rule fig4:
    # rigid link under force and phase-shifted torque (Eq. 33 vs integration)
    output:
        png=f"{RESULTS}/reduced_model/fig4.png",
        pdf=f"{RESULTS}/reduced_model/fig4.pdf",
        h5=f"{RESULTS}/reduced_model/fig4.h5",
    params:
        cfg=lambda wc: _section(config, "reduced_model", "fig4"),
    log:
        log_path("fig4"),
    benchmark:
        bench_path("fig4")
    script:
        "../scripts/rm_analysis.py"


TARGETS["fig4"] = rules.fig4.output


rule fig5:
    # rigid link in the travelling transverse flow (Eqs. 34-41)
    output:
        png=f"{RESULTS}/reduced_model/fig5.png",
        pdf=f"{RESULTS}/reduced_model/fig5.pdf",
        h5=f"{RESULTS}/reduced_model/fig5.h5",
    params:
        cfg=lambda wc: _section(config, "reduced_model", "fig5"),
    log:
        log_path("fig5"),
    benchmark:
        bench_path("fig5")
    script:
        "../scripts/rm_analysis.py"


TARGETS["fig5"] = rules.fig5.output


rule fig6:
    # passive flexible body in the flow (Eqs. 42-45)
    output:
        png=f"{RESULTS}/reduced_model/fig6.png",
        pdf=f"{RESULTS}/reduced_model/fig6.pdf",
        h5=f"{RESULTS}/reduced_model/fig6.h5",
    params:
        cfg=lambda wc: _section(config, "reduced_model", "fig6"),
    log:
        log_path("fig6"),
    benchmark:
        bench_path("fig6")
    script:
        "../scripts/rm_analysis.py"


TARGETS["fig6"] = rules.fig6.output


rule fig7:
    # modal analysis of the Table 2 body (Eqs. 49-54)
    output:
        png=f"{RESULTS}/reduced_model/fig7.png",
        pdf=f"{RESULTS}/reduced_model/fig7.pdf",
        h5=f"{RESULTS}/reduced_model/fig7.h5",
    params:
        cfg=lambda wc: _section(config, "reduced_model", "fig7"),
    log:
        log_path("fig7"),
    benchmark:
        bench_path("fig7")
    script:
        "../scripts/rm_analysis.py"


TARGETS["fig7"] = rules.fig7.output


rule fig8:
    # free-free beam mode weights of the nonlinear PM deformation
    output:
        png=f"{RESULTS}/reduced_model/fig8.png",
        pdf=f"{RESULTS}/reduced_model/fig8.pdf",
        h5=f"{RESULTS}/reduced_model/fig8.h5",
    params:
        cfg=lambda wc: _section(config, "reduced_model", "fig8"),
    log:
        log_path("fig8"),
    benchmark:
        bench_path("fig8")
    script:
        "../scripts/rm_analysis.py"


TARGETS["fig8"] = rules.fig8.output


rule fig9:
    # wave efficiency against forcing frequency
    output:
        png=f"{RESULTS}/reduced_model/fig9.png",
        pdf=f"{RESULTS}/reduced_model/fig9.pdf",
        h5=f"{RESULTS}/reduced_model/fig9.h5",
    params:
        cfg=lambda wc: _section(config, "reduced_model", "fig9"),
    log:
        log_path("fig9"),
    benchmark:
        bench_path("fig9")
    script:
        "../scripts/rm_analysis.py"


TARGETS["fig9"] = rules.fig9.output


rule fig12:
    # U/(Lf) and alpha against Young's modulus (a: travelling wave, b: observed optimum)
    output:
        png=f"{RESULTS}/reduced_model/fig12.png",
        pdf=f"{RESULTS}/reduced_model/fig12.pdf",
        h5=f"{RESULTS}/reduced_model/fig12.h5",
    params:
        cfg=lambda wc: _section(config, "reduced_model", "fig12"),
    log:
        log_path("fig12"),
    benchmark:
        bench_path("fig12")
    script:
        "../scripts/rm_analysis.py"


TARGETS["fig12"] = rules.fig12.output
