# Helpers shared by the rules files.


def log_path(name):
    """Log file of a rule (every rule writes one)."""
    return f"{RESULTS}/logs/{name}.log"


def bench_path(name):
    """Snakemake benchmark TSV (wall time, memory) of a rule."""
    return f"{RESULTS}/benchmarks/{name}.tsv"
