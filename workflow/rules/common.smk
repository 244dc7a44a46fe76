# Helpers shared by the rules files, and the check of every immersed-body run's settings.

# Every ib_solver setting the config reaches (ib_solver.common, .eel, .cases.<name>, and the
# comparison's own settings and resolved(_3d).overrides) is merged onto its case as the rules
# merge it and checked by the solver's own validation now, while the Snakefile is parsed, so
# that `snakemake -n` stops on a bad value with one message naming the config key
# (comparison.solver_runs; nothing is built or run).
from comparison.solver_runs import check_workflow_config as _check_workflow_config
from undulate_shared.validation import ParameterError as _ParameterError
# solver_threads(case, overrides): the FFT threads (fluid.workers) of one ib_solver run, the
# threads of its rule. The rules files' helpers live in workflow/lib (see its __init__).
from workflow.lib.rule_helpers import solver_threads

try:
    _check_workflow_config(config)
except _ParameterError as _exc:
    raise WorkflowError(f"invalid workflow config:\n{_exc}") from None


def log_path(name):
    """Log file of a rule (every rule writes one)."""
    return f"{RESULTS}/logs/{name}.log"


def bench_path(name):
    """Snakemake benchmark TSV (wall time, memory) of a rule."""
    return f"{RESULTS}/benchmarks/{name}.tsv"

