# comparison rules: fig10, fig11, compare (issue 5), and report_index.
# The reduced chain-link model against the resolved 2D eel for the same gaits.
# Science in the `comparison` package; scripts are thin.
#   cmp_reduced   {CMP}/reduced/{gait}.h5                  one chain-link run per gait
#   cmp_resolved  {CMP}/eel/{gait}/n{res}/summary.json ...  one ib_solver run per gait and resolution
#   cmp_eel3d     {CMP}/eel3d/G0/summary.json ...           coarse 3D smoke run of G0
#   compare       tables (CSV + HDF5) and the convergence figure
#   fig10, fig11  the paper's Figs. 10 and 11 (2D)
#   report_index  captioned copies of every other figure/table, for `snakemake --report`

from comparison.config import ComparisonConfig as _CmpConfig
from kinematics.gaits import names as _gait_names

CMP = f"{RESULTS}/comparison"
_CMP = _CmpConfig.from_dict(config.get("comparison"))
CMP_GAITS = _CMP.gait_names(config["kinematics"])
CMP_RES = list(_CMP.resolved.resolutions)
CMP_FIG = _CMP.resolved.figure_resolution   # the finest run from rest: Figs. 10-11, the wake
CMP_SEQ_FROM = _CMP.resolved.sequence_from  # grid sequencing: finer runs start from its state
CMP_3D = _CMP.resolved_3d.enabled

wildcard_constraints:
    res=r"\d+",


def _cmp_res_est(res):
    from comparison.resolved import box_area, estimate_resources

    rs = _CMP.resolved
    cfl = float(rs.overrides.get("fluid.cfl", 0.3))
    start = rs.sequence_time if res in rs.sequenced else 0.0
    return estimate_resources(res, rs.t_end - start, cfl, area=box_area(rs))


def _cmp_dir(gait, res):
    return f"{CMP}/eel/{gait}/n{res}"


def _cmp_run_key(gait, res):
    from comparison.resolved import run_key

    return run_key(_CMP.resolved, config.get("ib_solver"), config["kinematics"], gait, res)


def _cmp_run_key_3d():
    from comparison.resolved import run_key_3d

    return run_key_3d(_CMP.resolved_3d, config.get("ib_solver"))


def _cmp_start(wc):
    """The state a sequenced resolution starts from (none for a run from rest)."""
    from comparison.resolved import start_state

    st = start_state(_CMP.resolved, int(wc.res), _cmp_dir(wc.gait, CMP_SEQ_FROM))
    return [] if st is None else [str(st)]


def _cmp_threads(dim):
    """The FFT threads (fluid.workers) of the resolved runs of this study."""
    from comparison.resolved import overrides

    if dim == 3:
        return solver_threads("eel3d", {"common": (config.get("ib_solver") or {}).get("common")})
    case = "eel2d-frame" if _CMP.resolved.box == "frame" else "eel2d"
    return solver_threads(case, overrides(config.get("ib_solver"), _CMP.resolved, CMP_RES[0]))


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
        start=_cmp_start,
    output:
        summary=f"{CMP}/eel/{{gait}}/n{{res}}/summary.json",
        diagnostics=f"{CMP}/eel/{{gait}}/n{{res}}/diagnostics.h5",
        fields=f"{CMP}/eel/{{gait}}/n{{res}}/fields.vtkhdf",
        points=f"{CMP}/eel/{{gait}}/n{{res}}/points.vtkhdf",
    params:
        # what makes this run's results (comparison.resolved.run_key): a change to the
        # rest of the study (other grids or gaits, tolerance, run control) reruns nothing
        run=lambda wc: _cmp_run_key(wc.gait, int(wc.res)),
        outdir=lambda wc: _cmp_dir(wc.gait, wc.res),
        source_dir=lambda wc: _cmp_dir(wc.gait, CMP_SEQ_FROM) if _cmp_start(wc) else None,
    threads: _cmp_threads(2)   # fluid.workers: the CPUs of its Slurm job
    resources:
        # cluster requests (profiles/slurm); ignored by local runs
        runtime=lambda wc: _cmp_res_est(int(wc.res))["runtime"],
        mem_mb=lambda wc: _cmp_res_est(int(wc.res))["mem_mb"],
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
    output:
        summary=f"{CMP}/eel3d/G0/summary.json",
        diagnostics=f"{CMP}/eel3d/G0/diagnostics.h5",
    threads: _cmp_threads(3)
    params:
        run=lambda wc: _cmp_run_key_3d(),
        outdir=f"{CMP}/eel3d/G0",
    log:
        log_path("cmp_eel3d"),
    benchmark:
        bench_path("cmp_eel3d")
    script:
        "../scripts/cmp_eel3d.py"


rule compare:
    input:
        alpha=rules.alpha_table.output.csv,
        results=rules.optimise.output.json,
        reduced=expand(f"{CMP}/reduced/{{gait}}.h5", gait=CMP_GAITS),
        resolved=expand(f"{CMP}/eel/{{gait}}/n{{res}}/{{f}}", gait=CMP_GAITS, res=CMP_RES,
                        f=["summary.json", "diagnostics.h5", "fields.vtkhdf", "points.vtkhdf"]),
        eel3d=[f"{CMP}/eel3d/G0/summary.json"] if CMP_3D else [],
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
        h5=f"{CMP}/comparison.h5",
        json=f"{CMP}/comparison.json",
        conv_png=report(f"{CMP}/convergence.png", caption="../report/convergence.rst",
                        category="5 Comparison", labels={"figure": "convergence"}),
        conv_pdf=f"{CMP}/convergence.pdf",
    params:
        cfg=lambda wc: config,
        gaits=CMP_GAITS,
        res=CMP_RES,
        cmp_dir=CMP,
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
        cmp_dir=CMP,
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
        cmp_dir=CMP,
        res=CMP_FIG,
    log:
        log_path("fig11"),
    benchmark:
        bench_path("fig11")
    script:
        "../scripts/cmp_fig11.py"


TARGETS["fig11"] = rules.fig11.output


# ---- report_index: captioned copies of the other packages' figures and tables ----
# (their rules do not wrap outputs in report(); copying keeps their rules untouched)

def _kin_report_gaits():
    """The gaits of rule `gaits` (named and extra), from the gait registry."""
    return _gait_names(config["kinematics"].get("extra_gaits"))


_REPORT_SOURCES = {
    **{f"kinematics_{g}_midlines.png": f"{RESULTS}/kinematics/gaits/{g}_midlines.png"
       for g in _kin_report_gaits()},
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


def _report_out(name):
    pkg = next(p for p in _REPORT_CAPTIONS if name.startswith(p))
    cap, cat = _REPORT_CAPTIONS[pkg]
    return report(f"{CMP}/report/{name}", caption=cap, category=cat, labels={"file": name})


rule report_index:
    input:
        [_REPORT_SOURCES[n] for n in _REPORT_SOURCES],
    output:
        [_report_out(n) for n in _REPORT_SOURCES],
    log:
        log_path("report_index"),
    benchmark:
        bench_path("report_index")
    script:
        "../scripts/cmp_report_index.py"


TARGETS["report_index"] = rules.report_index.output
