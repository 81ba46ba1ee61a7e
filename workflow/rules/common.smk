# Shared set-up of the workflow: schema check before any job, target list, helpers.
import json
import os

from snakemake.utils import min_version, validate

min_version("9.0")

# Stops before any job runs, naming the key that is wrong (cablefk.config adds the fix).
validate(config, schema="../schemas/config.schema.json")

# Every stage's rules file appends its final outputs here; `rule all` requests them all.
ALL_TARGETS = []

# Committed inputs that live in the repository (not in the working directory, so a run
# with --directory elsewhere, like the smoke test, still finds them).
REPO = workflow.basedir


def repo_path(relative):
    """Absolute path of a file committed in the repository."""
    return os.path.join(REPO, relative)


def bench(name):
    """Path of the Snakemake benchmark file of a rule (collected into provenance)."""
    return f"results/benchmarks/{name}.tsv"
