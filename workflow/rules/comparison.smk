# comparison rules: fig10, fig11, fig10_3d, fig11_3d, compare (issues 5, 26), report_index.
# The reduced chain-link model against the resolved 2D (and 3D) eel for the same gaits.
# Science in the `comparison` package; scripts are thin.
#   cmp_reduced   {CMP}/reduced/{gait}.h5                  one chain-link run per gait
#   cmp_resolved  {CMP}/eel/{gait}/n{res}/summary.json ...  one ib_solver run per gait and resolution
#   cmp_eel3d     {CMP}/eel3d/{gait}/n{res}/summary.json ... one 3D run per gait and rung
#                 (comparison.resolved_3d: eel3d-amr on the rung's hierarchy, or the uniform eel3d)
#   compare       tables (CSV + HDF5; the 3D ones too) and the convergence figure
#   fig10, fig11  the paper's Figs. 10 and 11 (2D)
#   thrust        the thrust distribution along the body (G0, G2, Gglobal) and slip_ratio.csv
#   fig10_3d, fig11_3d  Figs. 10 and 11 for the 3D eel (finest rung; when resolved_3d.enabled)
#   report_index  captioned copies of every other figure/table, for `snakemake --report`

from comparison.config import ComparisonConfig as _CmpConfig
from comparison.resolved import run_key as _run_key
from comparison.resolved import run_key_3d as _run_key_3d
from workflow.lib import rule_helpers as _lib

CMP = f"{RESULTS}/comparison"
_CMP = _CmpConfig.from_dict(config.get("comparison"))
CMP_GAITS = _CMP.gait_names(config["kinematics"])
CMP_RES = list(_CMP.resolved.resolutions)
CMP_FIG = _CMP.resolved.figure_resolution   # the finest run from rest: Figs. 10-11, the wake
CMP_SEQ_FROM = _CMP.resolved.sequence_from  # grid sequencing: finer runs start from its state
CMP_3D = _CMP.resolved_3d.enabled
CMP_GAITS_3D = _CMP.gait_names_3d(config["kinematics"]) if CMP_3D else []
CMP_RES_3D = list(_CMP.resolved_3d.resolutions)
CMP_FIG_3D = _CMP.resolved_3d.finest      # the finest rung: Figs. 10 and 11 in 3D
IB_CFG = config.get("ib_solver")

wildcard_constraints:
    res=r"\d+",


rule cmp_reduced:
    input:
        results=rules.optimise.output.json,
    output:
        h5=f"{CMP}/reduced/{{gait}}.h5",
    params:
        cmp=lambda wc: config.get("comparison") or {},
        kin=lambda wc: config["kinematics"],
    log:
        log_path("cmp_reduced_{gait}"),
    benchmark:
        bench_path("cmp_reduced_{gait}")
    script:
        "../scripts/cmp_reduced.py"


rule cmp_resolved:
    input:
        results=rules.optimise.output.json,
        # the state a sequenced resolution starts from ([] for a run from rest)
        start=lambda wc: _lib.start_inputs(_CMP.resolved, f"{CMP}/eel", wc.gait, wc.res),
    output:
        summary=f"{CMP}/eel/{{gait}}/n{{res}}/summary.json",
        diagnostics=f"{CMP}/eel/{{gait}}/n{{res}}/diagnostics.h5",
        fields=f"{CMP}/eel/{{gait}}/n{{res}}/fields.vtkhdf",
        points=f"{CMP}/eel/{{gait}}/n{{res}}/points.vtkhdf",
    params:
        # what makes this run's results (comparison.resolved.run_key): a change to the
        # rest of the study (other grids or gaits, tolerance, run control) reruns nothing
        run=lambda wc: _run_key(_CMP.resolved, IB_CFG, config["kinematics"], wc.gait,
                                int(wc.res)),
        outdir=lambda wc, output: os.path.dirname(output.summary),
        source_dir=lambda wc: _lib.sequence_source(_CMP.resolved, f"{CMP}/eel", wc.gait, wc.res),
    threads: _lib.resolved_threads(_CMP, IB_CFG, 2)   # fluid.workers: the CPUs of its Slurm job
    resources:
        # cluster requests (profiles/slurm); ignored by local runs
        runtime=lambda wc: _lib.resolved_resources(_CMP.resolved, int(wc.res))["runtime"],
        mem_mb=lambda wc: _lib.resolved_resources(_CMP.resolved, int(wc.res))["mem_mb"],
    log:
        log_path("cmp_resolved_{gait}_n{res}"),
    benchmark:
        bench_path("cmp_resolved_{gait}_n{res}")
    script:
        "../scripts/cmp_resolved.py"


if CMP_SEQ_FROM is not None:
    # the run the finer ones start from also keeps its state at sequence_time
    from ib_solver.run.config import state_file as _state_file

    use rule cmp_resolved as cmp_resolved_source with:
        output:
            summary=f"{CMP}/eel/{{gait}}/n{{res}}/summary.json",
            diagnostics=f"{CMP}/eel/{{gait}}/n{{res}}/diagnostics.h5",
            fields=f"{CMP}/eel/{{gait}}/n{{res}}/fields.vtkhdf",
            points=f"{CMP}/eel/{{gait}}/n{{res}}/points.vtkhdf",
            state=f"{CMP}/eel/{{gait}}/n{{res}}/{_state_file(_CMP.resolved.sequence_time)}",
        wildcard_constraints:
            res=str(CMP_SEQ_FROM),

    ruleorder: cmp_resolved_source > cmp_resolved


rule cmp_eel3d:
    input:
        results=rules.optimise.output.json,
    output:
        summary=f"{CMP}/eel3d/{{gait}}/n{{res}}/summary.json",
        diagnostics=f"{CMP}/eel3d/{{gait}}/n{{res}}/diagnostics.h5",
        fields=f"{CMP}/eel3d/{{gait}}/n{{res}}/fields.vtkhdf",
        points=f"{CMP}/eel3d/{{gait}}/n{{res}}/points.vtkhdf",
    params:
        # what makes this run's results (comparison.resolved.run_key_3d): other gaits or
        # rungs, the figures' settings and run control (threads, checkpoints) rerun nothing
        run=lambda wc: _run_key_3d(_CMP.resolved_3d, IB_CFG, config["kinematics"], wc.gait,
                                   int(wc.res)),
        outdir=lambda wc, output: os.path.dirname(output.summary),
    threads: _lib.resolved_threads(_CMP, IB_CFG, 3)   # fluid.workers: the CPUs of its Slurm job
    resources:
        # cluster requests (profiles/slurm, whose set-resources take precedence); a job
        # stopped by its time limit resumes from its folder's checkpoint.h5 when run again
        runtime=lambda wc: _lib.resolved_3d_resources(_CMP.resolved_3d, int(wc.res))["runtime"],
        mem_mb=lambda wc: _lib.resolved_3d_resources(_CMP.resolved_3d, int(wc.res))["mem_mb"],
    log:
        log_path("cmp_eel3d_{gait}_n{res}"),
    benchmark:
        bench_path("cmp_eel3d_{gait}_n{res}")
    script:
        "../scripts/cmp_eel3d.py"


rule compare:
    input:
        alpha=rules.alpha_table.output.csv,
        results=rules.optimise.output.json,
        reduced=expand(f"{CMP}/reduced/{{gait}}.h5", gait=CMP_GAITS),
        resolved=expand(f"{CMP}/eel/{{gait}}/n{{res}}/{{f}}", gait=CMP_GAITS, res=CMP_RES,
                        f=["summary.json", "diagnostics.h5", "fields.vtkhdf", "points.vtkhdf"]),
        eel3d=expand(f"{CMP}/eel3d/{{gait}}/n{{res}}/{{f}}", gait=CMP_GAITS_3D, res=CMP_RES_3D,
                     f=["summary.json", "diagnostics.h5"]),
    output:
        csv=report(f"{CMP}/comparison.csv", caption="../report/compare.rst",
                   category="5 Comparison", labels={"table": "per gait"}),
        convergence_csv=report(f"{CMP}/convergence.csv", caption="../report/convergence.rst",
                               category="5 Comparison", labels={"table": "per resolution"}),
        study_csv=report(f"{CMP}/convergence_study.csv", caption="../report/convergence.rst",
                         category="5 Comparison", labels={"table": "convergence study"}),
        wake_csv=report(f"{CMP}/wake.csv", caption="../report/wake.rst",
                        category="5 Comparison", labels={"table": "wake"}),
        ranking_csv=report(f"{CMP}/ranking.csv", caption="../report/ranking.rst",
                           category="5 Comparison", labels={"table": "ranking"}),
        claims_csv=report(f"{CMP}/claims.csv", caption="../report/ranking.rst",
                          category="5 Comparison", labels={"table": "claims"}),
        convergence_3d_csv=report(f"{CMP}/convergence_3d.csv",
                                  caption="../report/convergence_3d.rst", category="5 Comparison",
                                  labels={"table": "3D per rung"}),
        study_3d_csv=report(f"{CMP}/convergence_study_3d.csv",
                            caption="../report/convergence_3d.rst", category="5 Comparison",
                            labels={"table": "3D convergence study"}),
        ranking_3d_csv=report(f"{CMP}/ranking_3d.csv", caption="../report/convergence_3d.rst",
                              category="5 Comparison", labels={"table": "3D ranking per rung"}),
        h5=f"{CMP}/comparison.h5",
        json=f"{CMP}/comparison.json",
        conv_png=report(f"{CMP}/convergence.png", caption="../report/convergence.rst",
                        category="5 Comparison", labels={"figure": "convergence"}),
        conv_pdf=f"{CMP}/convergence.pdf",
    params:
        cfg=lambda wc: config,
        gaits=CMP_GAITS,
        res=CMP_RES,
        gaits_3d=CMP_GAITS_3D,
        res_3d=CMP_RES_3D,
        cmp_dir=lambda wc, output: os.path.dirname(output.csv),
    log:
        log_path("compare"),
    benchmark:
        bench_path("compare")
    script:
        "../scripts/cmp_compare.py"


TARGETS["compare"] = rules.compare.output


rule fig10:
    input:
        reduced=expand(f"{CMP}/reduced/{{gait}}.h5", gait=CMP_GAITS),
        diagnostics=expand(f"{CMP}/eel/{{gait}}/n{CMP_FIG}/diagnostics.h5", gait=CMP_GAITS),
    output:
        png=report(f"{CMP}/fig10.png", caption="../report/fig10.rst", category="5 Comparison",
                   labels={"figure": "Fig. 10"}),
        pdf=f"{CMP}/fig10.pdf",
        h5=f"{CMP}/fig10.h5",
    params:
        cfg=lambda wc: config,
        gaits=CMP_GAITS,
        cmp_dir=lambda wc, output: os.path.dirname(output.png),
        res=CMP_FIG,
    log:
        log_path("fig10"),
    benchmark:
        bench_path("fig10")
    script:
        "../scripts/cmp_fig10.py"


TARGETS["fig10"] = rules.fig10.output


rule fig11:
    input:
        fields=expand(f"{CMP}/eel/{{gait}}/n{CMP_FIG}/fields.vtkhdf", gait=CMP_GAITS),
        points=expand(f"{CMP}/eel/{{gait}}/n{CMP_FIG}/points.vtkhdf", gait=CMP_GAITS),
    output:
        png=report(f"{CMP}/fig11.png", caption="../report/fig11.rst", category="5 Comparison",
                   labels={"figure": "Fig. 11 (2D)"}),
        pdf=f"{CMP}/fig11.pdf",
    params:
        cfg=lambda wc: config,
        gaits=CMP_GAITS,
        cmp_dir=lambda wc, output: os.path.dirname(output.png),
        res=CMP_FIG,
    log:
        log_path("fig11"),
    benchmark:
        bench_path("fig11")
    script:
        "../scripts/cmp_fig11.py"


TARGETS["fig11"] = rules.fig11.output


rule thrust:
    # where the 2D eel makes thrust and drag (G0, G2, Gglobal) and the slip ratio of every
    # gait, from the body points of the finest runs' last period (comparison.thrust)
    input:
        results=rules.optimise.output.json,
        points=expand(f"{CMP}/eel/{{gait}}/n{CMP_RES[-1]}/points.vtkhdf", gait=CMP_GAITS),
        diagnostics=expand(f"{CMP}/eel/{{gait}}/n{CMP_RES[-1]}/diagnostics.h5",
                           gait=CMP_GAITS),
    output:
        png=report(f"{CMP}/thrust_distribution.png", caption="../report/thrust.rst",
                   category="5 Comparison", labels={"figure": "thrust distribution"}),
        pdf=f"{CMP}/thrust_distribution.pdf",
        h5=f"{CMP}/thrust.h5",
        csv=report(f"{CMP}/slip_ratio.csv", caption="../report/slip_ratio.rst",
                   category="5 Comparison", labels={"table": "slip ratio"}),
    params:
        cfg=lambda wc: config,
        gaits=CMP_GAITS,
        cmp_dir=lambda wc, output: os.path.dirname(output.png),
        res=CMP_RES[-1],
    log:
        log_path("thrust"),
    benchmark:
        bench_path("thrust")
    script:
        "../scripts/cmp_thrust.py"


TARGETS["thrust"] = rules.thrust.output


rule fig10_3d:
    input:
        diagnostics=expand(f"{CMP}/eel3d/{{gait}}/n{CMP_FIG_3D}/diagnostics.h5",
                           gait=CMP_GAITS_3D),
        # the 2D run of each 3D gait that the 2D study has (its figure resolution)
        diagnostics_2d=expand(f"{CMP}/eel/{{gait}}/n{CMP_FIG}/diagnostics.h5",
                              gait=[g for g in CMP_GAITS_3D if g in CMP_GAITS]),
    output:
        png=report(f"{CMP}/fig10_3d.png", caption="../report/fig10_3d.rst",
                   category="5 Comparison", labels={"figure": "Fig. 10 (3D)"}),
        pdf=f"{CMP}/fig10_3d.pdf",
        h5=f"{CMP}/fig10_3d.h5",
    params:
        cfg=lambda wc: config,
        gaits_3d=CMP_GAITS_3D,
        gaits_2d=[g for g in CMP_GAITS_3D if g in CMP_GAITS],
        cmp_dir=lambda wc, output: os.path.dirname(output.png),
        res_3d=CMP_FIG_3D,
        res_2d=CMP_FIG,
    log:
        log_path("fig10_3d"),
    benchmark:
        bench_path("fig10_3d")
    script:
        "../scripts/cmp_fig10_3d.py"


rule fig11_3d:
    input:
        fields=expand(f"{CMP}/eel3d/{{gait}}/n{CMP_FIG_3D}/fields.vtkhdf", gait=CMP_GAITS_3D),
        points=expand(f"{CMP}/eel3d/{{gait}}/n{CMP_FIG_3D}/points.vtkhdf", gait=CMP_GAITS_3D),
    output:
        png=report(f"{CMP}/fig11_3d.png", caption="../report/fig11_3d.rst",
                   category="5 Comparison", labels={"figure": "Fig. 11 (3D)"}),
    params:
        cfg=lambda wc: config,
        gaits_3d=CMP_GAITS_3D,
        cmp_dir=lambda wc, output: os.path.dirname(output.png),
        res_3d=CMP_FIG_3D,
    resources:
        mem_mb=_lib.fig11_3d_mem_mb(_CMP.resolved_3d, CMP_FIG_3D),
    log:
        log_path("fig11_3d"),
    benchmark:
        bench_path("fig11_3d")
    script:
        "../scripts/cmp_fig11_3d.py"


rule wake_3d:
    input:
        fields=expand(f"{CMP}/eel3d/{{gait}}/n{CMP_FIG_3D}/fields.vtkhdf", gait=CMP_GAITS_3D),
        points=expand(f"{CMP}/eel3d/{{gait}}/n{CMP_FIG_3D}/points.vtkhdf", gait=CMP_GAITS_3D),
    output:
        csv=report(f"{CMP}/wake_3d.csv", caption="../report/wake_3d.rst",
                   category="5 Comparison", labels={"table": "3D wake"}),
        h5=f"{CMP}/wake_3d.h5",
    params:
        cfg=lambda wc: config,
        gaits_3d=CMP_GAITS_3D,
        cmp_dir=lambda wc, output: os.path.dirname(output.csv),
        res_3d=CMP_FIG_3D,
    resources:
        mem_mb=_lib.fig11_3d_mem_mb(_CMP.resolved_3d, CMP_FIG_3D),
    log:
        log_path("wake_3d"),
    benchmark:
        bench_path("wake_3d")
    script:
        "../scripts/cmp_wake_3d.py"


if CMP_3D:
    TARGETS["fig10_3d"] = rules.fig10_3d.output
    TARGETS["fig11_3d"] = rules.fig11_3d.output
    TARGETS["wake_3d"] = rules.wake_3d.output


# ---- report_index: captioned copies of the other packages' figures and tables ----
# (their rules do not wrap outputs in report(); copying keeps their rules untouched)

_REPORT_SOURCES = {
    # the gaits of rule `gaits` (named and extra, kinematics.smk)
    **{f"kinematics_{g}_midlines.png": f"{RESULTS}/kinematics/gaits/{g}_midlines.png"
       for g in KIN_GAITS},
    "kinematics_alpha_table.csv": f"{RESULTS}/kinematics/alpha_table.csv",
    **{f"reduced_model_{n}.png": f"{RESULTS}/reduced_model/{n}.png"
       for n in ("fig2", "fig3", "table3", "fig4", "fig5", "fig6", "fig7", "fig8", "fig9",
                 "fig12")},
    "reduced_model_table3.csv": f"{RESULTS}/reduced_model/table3.csv",
    "ib_solver_validation.csv": f"{RESULTS}/ib_solver/validation.csv",
}
_REPORT_CAPTIONS = {
    "kinematics": ("../report/kinematics.rst", "1 Kinematics"),
    "reduced_model": ("../report/reduced_model.rst", "2 Reduced model"),
    "ib_solver": ("../report/ib_solver.rst", "3 Immersed-body solver"),
}

# each copy's (caption, category): those of the package its name starts with
_REPORT_CAPTION_OF = {n: next(c for p, c in _REPORT_CAPTIONS.items() if n.startswith(p))
                      for n in _REPORT_SOURCES}


rule report_index:
    input:
        [_REPORT_SOURCES[n] for n in _REPORT_SOURCES],
    output:
        [report(f"{CMP}/report/{n}", caption=cap, category=cat, labels={"file": n})
         for n, (cap, cat) in _REPORT_CAPTION_OF.items()],
    log:
        log_path("report_index"),
    benchmark:
        bench_path("report_index")
    script:
        "../scripts/cmp_report_index.py"


TARGETS["report_index"] = rules.report_index.output
