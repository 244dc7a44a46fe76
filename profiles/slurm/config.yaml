# Cluster runs:  snakemake --profile profiles/slurm all --configfile config/paper.yaml
# Needs snakemake-executor-plugin-slurm, undulate's slurm extra:  pip install -e ".[slurm]"
# Check first with a dry run:  snakemake -n --profile profiles/slurm all --configfile config/paper.yaml
#
# Nothing here needs editing: set these in the environment (README, "Cluster runs").
#   UNDULATE_SLURM_PARTITION  partition of every job (default: the cluster's default
#                             partition, the one `sinfo` marks with *)
#   UNDULATE_SLURM_ACCOUNT    account of every job (default: none given; on a cluster with
#                             accounting the plugin guesses it from your last job)
#   UNDULATE_SLURM_STATUS     how Snakemake sees jobs end: auto (default), sacct or squeue.
#                             auto: sacct if the cluster keeps accounting
#                             (AccountingStorageType in `scontrol show config`), else squeue
#   UNDULATE_SLURM_RESOURCES  a YAML file of resources merged over the ones below, per rule:
#                             {rule: {runtime: min, mem_mb: MB}}, with the keys `all` (every
#                             rule) and `default` (rules not listed below); time limits are
#                             `runtime` (minutes). profiles/slurm/one-node.yaml is one.
#   UNDULATE_SLURM_POLL       seconds before the first status check, and after a job ends
#                             (default 40)
# Threads per job are not set here: each solver rule asks Slurm for as many CPUs as its
# FFT threads, `ib_solver.common.fluid.workers` of the workflow config.
# With Slurm's commands on PATH, the partition is checked before anything is submitted: an
# unknown or unavailable partition stops Snakemake with the cluster's list of partitions.
__use_yte__: true
__definitions__:
  - import os, shutil, subprocess, yaml
  - |
    def env(name, default=""):
        return (os.environ.get(name) or default).strip()
  - |
    class SlurmSettingError(SystemExit):
        """Stops Snakemake with its message (a SystemExit passes yte and argparse unwrapped)."""
  - |
    def slurm_out(*cmd):
        """Output of a Slurm command, or None off a cluster (not on PATH, or it failed)."""
        if shutil.which(cmd[0]) is None:
            return None
        try:
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=30)
        except (OSError, subprocess.TimeoutExpired):
            return None
        return r.stdout if r.returncode == 0 else None
  - |
    def slurm_config():
        """`scontrol show config` as a dict (empty off a cluster)."""
        out = slurm_out("scontrol", "show", "config") or ""
        return {k.strip(): v.strip() for k, _, v in
                (line.partition("=") for line in out.splitlines()) if _}
  - |
    def partition():
        """The partition of every job: asked for, or the cluster's default; checked."""
        want = env("UNDULATE_SLURM_PARTITION")
        out = slurm_out("sinfo", "-h", "-o", "%P %a")
        if out is None:          # no cluster here (a dry run on a laptop): nothing to check
            return want
        parts = dict(line.split()[:2] for line in out.splitlines() if line.strip())
        names = ", ".join(parts) or "none"
        if not want:
            want = next((p for p in parts if p.endswith("*")), "").rstrip("*")
            if not want:
                raise SlurmSettingError(
                    "profiles/slurm: this cluster has no default partition; set "
                    f"UNDULATE_SLURM_PARTITION to one of: {names}")
        avail = parts.get(want, parts.get(want + "*"))
        if avail is None:
            raise SlurmSettingError(
                f"profiles/slurm: UNDULATE_SLURM_PARTITION={want} is not a partition of this "
                f"cluster (sinfo lists: {names})")
        if avail != "up":
            raise SlurmSettingError(
                f"profiles/slurm: partition {want} is {avail}, jobs would wait for ever; "
                f"choose another with UNDULATE_SLURM_PARTITION (sinfo lists: {names})")
        return want
  - |
    def status_command(cfg, poll):
        """sacct with accounting, squeue without (or as UNDULATE_SLURM_STATUS says)."""
        want = env("UNDULATE_SLURM_STATUS", "auto")
        if want not in ("auto", "sacct", "squeue"):
            raise SlurmSettingError(
                f"profiles/slurm: UNDULATE_SLURM_STATUS={want}: use auto, sacct or squeue")
        storage = cfg.get("AccountingStorageType")
        if want == "auto":
            if storage is None:
                return None      # no cluster here: the plugin's own default
            want = "sacct" if storage != "accounting_storage/none" else "squeue"
        age = int((cfg.get("MinJobAge") or "300").split()[0])
        if want == "squeue" and age < 3 * poll and shutil.which("sacct"):
            # the plugin would quietly switch to sacct, which sees nothing without accounting
            raise SlurmSettingError(
                f"profiles/slurm: squeue forgets a finished job after MinJobAge = {age} s, "
                f"less than 3 x UNDULATE_SLURM_POLL = {3 * poll} s: lower "
                "UNDULATE_SLURM_POLL or use UNDULATE_SLURM_STATUS=sacct (accounting)")
        return want
  - |
    def extra_resources():
        """UNDULATE_SLURM_RESOURCES: {rule or 'default': {resource: value}}."""
        path = env("UNDULATE_SLURM_RESOURCES")
        if not path:
            return {}
        try:
            with open(os.path.expanduser(path)) as fh:
                extra = yaml.safe_load(fh) or {}
        except OSError as e:
            raise SlurmSettingError(f"profiles/slurm: UNDULATE_SLURM_RESOURCES: {e}") from e
        if not (isinstance(extra, dict) and all(isinstance(v, dict) for v in extra.values())):
            raise SlurmSettingError(
                f"profiles/slurm: {path} must map rule names (or 'default') to "
                "{resource: value}")
        return extra
  - |
    def merged(base, extra):
        out = {k: dict(v) for k, v in base.items()}
        for k, v in extra.items():
            out.setdefault(k, {}).update(v)
        return out
  - |
    POLL = int(env("UNDULATE_SLURM_POLL", "40"))
    CFG = slurm_config()
    STATUS = status_command(CFG, POLL)
    NO_ACCOUNTING = CFG.get("AccountingStorageType") == "accounting_storage/none"
    EXTRA = extra_resources()
  # Resources sized from the benchmark TSVs of a default run on a 2-core laptop
  # (results/benchmarks/*.tsv) with headroom for the paper's resolutions (config/paper.yaml):
  # the resolved eels dominate.  runtime: minutes (Slurm's time limit), mem_mb: MB.
  - |
    RULES = {
        "cmp_resolved":        {"runtime": 2880, "mem_mb": 16000},
        "cmp_resolved_source": {"runtime": 2880, "mem_mb": 16000},
        "cmp_eel3d":           {"runtime": 2880, "mem_mb": 32000},
        "ib_eel2d_G0":         {"runtime": 720, "mem_mb": 8000},
        "ib_eel2d_G1":         {"runtime": 720, "mem_mb": 8000},
        "ib_eel2d_G2":         {"runtime": 720, "mem_mb": 8000},
        "ib_eel2d_Gglobal":    {"runtime": 720, "mem_mb": 8000},
        "ib_cylinder_re20":    {"runtime": 240, "mem_mb": 4000},
        "ib_cylinder_re40":    {"runtime": 240, "mem_mb": 4000},
        "ib_cylinder_re100":   {"runtime": 480, "mem_mb": 4000},
        "ib_cylinder_re200":   {"runtime": 480, "mem_mb": 4000},
        "ib_oscillating_cylinder": {"runtime": 240, "mem_mb": 4000},
        "ib_sphere_re100":     {"runtime": 1440, "mem_mb": 16000},
        "fig9":                {"runtime": 120, "mem_mb": 2000},
        "fig12":               {"runtime": 120, "mem_mb": 2000},
        "table3":              {"runtime": 60, "mem_mb": 2000},
        "fig2":                {"runtime": 60, "mem_mb": 2000},
        "optimise":            {"runtime": 60, "mem_mb": 2000},
    }
  - |
    DEFAULT = {"runtime": 30, "mem_mb": 2000}
    # UNDULATE_SLURM_RESOURCES: `all` for every rule, then `default` (rules not listed
    # here), then each rule's own entry
    ALL = EXTRA.get("all", {})
    DEFAULT.update(ALL)
    DEFAULT.update(EXTRA.get("default", {}))
    SET = merged(merged(RULES, {k: ALL for k in RULES}),
                 {k: v for k, v in EXTRA.items() if k not in ("all", "default")})
    PARTITION = partition()
    ACCOUNT = env("UNDULATE_SLURM_ACCOUNT")
    if PARTITION:
        DEFAULT["slurm_partition"] = repr(PARTITION)   # quoted: a name like `all` stays a name
    if ACCOUNT:
        DEFAULT["slurm_account"] = repr(ACCOUNT)
executor: slurm
jobs: 100
latency-wait: 60
rerun-incomplete: true
slurm-init-seconds-before-status-checks: ?POLL
?if STATUS:
  slurm-status-command: ?STATUS
?if NO_ACCOUNTING and not ACCOUNT:
  slurm-no-account: true
default-resources: ?DEFAULT
set-resources: ?SET
