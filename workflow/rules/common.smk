# Helpers shared by the rules files.


def log_path(name):
    """Log file of a rule (every rule writes one)."""
    return f"{RESULTS}/logs/{name}.log"


def bench_path(name):
    """Snakemake benchmark TSV (wall time, memory) of a rule."""
    return f"{RESULTS}/benchmarks/{name}.tsv"


def solver_threads(case, overrides):
    """FFT threads of one ib_solver run, its ``fluid.workers`` after the config's overrides
    (as ``ib_solver.run.simulation.run_case`` applies them): the rule's threads, so a local
    run with ``--cores N`` and a Slurm job (``--cpus-per-task``) give the run the CPUs it
    uses."""
    from ib_solver.run.cases import get_case
    from ib_solver.run.config import DEFAULTS, apply_overrides, merge

    cfg = merge(DEFAULTS, get_case(case))
    for part in ("common", "case"):
        cfg = apply_overrides(cfg, dict((overrides or {}).get(part, {}) or {}))
    return int(cfg["fluid"]["workers"])
