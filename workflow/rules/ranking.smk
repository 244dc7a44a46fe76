# ranking rules (issue 27): which cheap predictor orders gaits the way the resolved flow does.
# Science in comparison.ranking_study (and .predictors, .elongated_body); scripts are thin.
#   rank_resolved    {RNK}/resolved/{gait}/n{res}/summary.json   one ib_solver eel2d-amr run per
#                    gait and grid (the ib_solver CLI, --restart: a stopped run resumes from its
#                    checkpoint; a finished one is never rerun), to ranking.t_end and on from its
#                    end state, extend_periods at a time, until settled or at max_t_end
#   rank_predictors  {RNK}/predictors/{gait}.json                 every predictor of one gait
#   ranking_study    table (CSV + HDF5), statistics, summary JSON, the two figures
# `ranking.enabled` (false in config/config.yaml; config/ranking.yaml turns it on) adds
# ranking_study to rule `all`; the target can always be asked for by name.

from comparison.ranking_study import fine_gait_names as _rank_fine
from comparison.ranking_study import gait_names as _rank_names
from comparison.ranking_study import settings_from as _rank_settings

RNK = f"{RESULTS}/ranking"
_RNK = _rank_settings(config)
RNK_GAITS = _rank_names(config)
RNK_FINE = _rank_fine(config)
RNK_RES = _RNK.resolution
RNK_FINE_RES = _RNK.fine_resolution


rule rank_resolved:
    input:
        results=rules.optimise.output.json,
    output:
        summary=f"{RNK}/resolved/{{gait}}/n{{res}}/summary.json",
    params:
        # what makes the run (Snakemake reruns on a change): the gait, the grid's hierarchy,
        # the simulated time and checkpoints, and with extension on (max_t_end > t_end) the
        # settling rule. A rerun continues the run from its folder's end state when the new
        # settings ask for more time and otherwise only rewrites summary.json: raising
        # max_t_end or tightening settle_tol continues the unsettled runs, a settled run is
        # never run again (comparison.ranking_runs.run_resolved_gait)
        run=lambda wc: [wc.gait, int(wc.res), _RNK.amr(int(wc.res)), _RNK.t_end,
                        _RNK.checkpoint_interval, *_RNK.settling_key()],
        outdir=lambda wc: f"{RNK}/resolved/{wc.gait}/n{wc.res}",
    wildcard_constraints:
        res=r"\d+",
    log:
        log_path("rank_resolved_{gait}_n{res}"),
    benchmark:
        bench_path("rank_resolved_{gait}_n{res}")
    script:
        "../scripts/rank_resolved.py"


rule rank_predictors:
    input:
        results=rules.optimise.output.json,
    output:
        json=f"{RNK}/predictors/{{gait}}.json",
    params:
        run=lambda wc: [config.get("ranking") or {}, (config.get("comparison") or {}).get("reduced")],
    log:
        log_path("rank_predictors_{gait}"),
    benchmark:
        bench_path("rank_predictors_{gait}")
    script:
        "../scripts/rank_predictors.py"


rule ranking_study:
    input:
        results=rules.optimise.output.json,
        predictors=expand(f"{RNK}/predictors/{{gait}}.json", gait=RNK_GAITS),
        resolved=expand(f"{RNK}/resolved/{{gait}}/n{RNK_RES}/summary.json", gait=RNK_GAITS),
        fine=expand(f"{RNK}/resolved/{{gait}}/n{RNK_FINE_RES}/summary.json", gait=RNK_FINE),
    output:
        csv=report(f"{RNK}/ranking_table.csv", caption="../report/ranking_study.rst",
                   category="6 Gait ranking", labels={"table": "gait x predictor"}),
        h5=f"{RNK}/ranking_table.h5",
        stats_csv=report(f"{RNK}/ranking_statistics.csv", caption="../report/ranking_study.rst",
                         category="6 Gait ranking", labels={"table": "statistics"}),
        json=f"{RNK}/ranking_study.json",
        predictors_png=report(f"{RNK}/ranking_predictors.png",
                              caption="../report/ranking_study.rst", category="6 Gait ranking",
                              labels={"figure": "predictors"}),
        midlines_png=report(f"{RNK}/ranking_midlines.png", caption="../report/ranking_study.rst",
                            category="6 Gait ranking", labels={"figure": "midlines"}),
    params:
        root=lambda wc, output: os.path.dirname(output.csv),
    log:
        log_path("ranking_study"),
    benchmark:
        bench_path("ranking_study")
    script:
        "../scripts/rank_study.py"


if _RNK.enabled:
    TARGETS["ranking_study"] = rules.ranking_study.output
