# Shared set-up of the workflow: schema check before any job, target list, helpers.
import json
import os

from snakemake.utils import min_version

min_version("9.0")

# Stops at DAG parse time, before any job (so `snakemake -n` refuses too): the schema
# (workflow/schemas/config.schema.json), finite numbers, then the checks across keys; the
# message names every key that is wrong, its value and the fix. Only the main process: a
# cluster job's own snakemake parses this file again with the config already checked, and
# the checks' imports cost a second or two per job.
if workflow.is_main_process:
    import sys

    from cablefk.checks import check_config, check_config_files
    from cablefk.model.config import ConfigError

    try:
        check_config_files(workflow.configfiles)  # duplicate keys, empty files: name the file
        check_config(config, overrides=dict(workflow.config_settings.config))  # --config only
    except ConfigError as _exc:  # the message is the whole story: no traceback
        print(f"ConfigError: {_exc}", file=sys.stderr)
        sys.exit(1)

# The same floating-point kernels on every x86-64 CPU (cablefk.determinism): NumPy's and
# OpenBLAS's run-time dispatch capped at AVX2, set here so that every job, local or on a
# cluster (sbatch exports this environment), inherits it; a value the user set is kept.
from cablefk.determinism import pin as _pin_kernels

_pin_kernels()

# Under `--sdm conda` every job runs in workflow/envs/cablefk.yaml (the lock's pins, written
# by cablefk.report.conda_env), which holds the dependencies but not cablefk itself: the jobs
# import this repository's src/, so they always run the checked-out code (its compiled
# kernels if `make venv` built them in place, the numpy path otherwise).
from snakemake.settings.types import DeploymentMethod as _DeploymentMethod

if _DeploymentMethod.CONDA in workflow.deployment_settings.deployment_method:
    _src = os.path.join(workflow.basedir, "src")
    _path = [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
    os.environ.update(PYTHONPATH=os.pathsep.join([_src] + _path))

# Every stage's rules file appends its final outputs here; `rule all` requests them all.
ALL_TARGETS = []

# Committed inputs that live in the repository (not in the working directory, so a run
# with --directory elsewhere, like the smoke test, still finds them).
REPO = workflow.basedir


def repo_path(relative):
    """Absolute path of a file committed in the repository."""
    return os.path.join(REPO, relative)


# Benchmark files of every rule, collected into reports/provenance.json. A rule with wildcards
# registers its pattern here too; its stage appends the expanded paths to EXTRA_BENCHMARKS.
BENCHMARKS = []
EXTRA_BENCHMARKS = []


def log_path(name):
    """Path of the log of a rule (or of one job of a rule with wildcards)."""
    return f"results/logs/{name}.log"


def timing_threads():
    """Threads of a timing rule: ``benchmarks.threads`` (a config value, so the scheduler that
    submits a job and the job itself agree on it, as a cluster needs). At --cores equal to
    it (``make reproduce`` on this project's 2-core machine) no other job runs beside a
    timing rule, so its numbers are uncontended; with more cores give --cores that value
    (or --jobs 1) when timing."""
    return int(config["benchmarks"]["threads"])


def bench(name):
    """Path of the Snakemake benchmark file of a rule (collected into provenance)."""
    path = f"results/benchmarks/{name}.tsv"
    BENCHMARKS.append(path)
    return path


def all_benchmarks(exclude=()):
    """Every concrete benchmark file of the workflow except those of ``exclude`` rules."""
    skip = {f"results/benchmarks/{name}.tsv" for name in exclude}
    files = [b for b in BENCHMARKS if "{" not in b] + EXTRA_BENCHMARKS
    return sorted(set(files) - skip)


# Inputs of the report rules (workflow/rules/report.smk): the tables their specs read, so a
# rule reruns when one changes.
def comparison_sources():
    """Every table the comparison spec reads (so the rule reruns when one changes)."""
    import yaml

    with open(repo_path("workflow/data/comparison.yaml")) as fh:
        specs = yaml.safe_load(fh)["specs"]
    sources = set()

    def visit(spec):
        for item in spec if isinstance(spec, list) else [spec]:
            if "source" in item and not item["source"].startswith("config:"):
                sources.add(item["source"])
            for key in ("times", "divide_by"):
                if key in item:
                    visit(item[key])

    for spec in specs.values():
        visit(spec)
    return sorted(sources)


def goal_sources():
    """Every table the performance goals read."""
    import yaml

    with open(repo_path("workflow/data/performance_goals.yaml")) as fh:
        return sorted({g["source"] for g in yaml.safe_load(fh).values()})
