"""``snakemake -n`` refuses a bad config at DAG parse time, before any job; any shard count
plans one job per shard."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from . import bad_inputs
from .conftest import REPO

SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))

pytestmark = pytest.mark.slow


def dry_run(workdir: Path, overlay: str, *targets: str) -> subprocess.CompletedProcess:
    """``snakemake -n`` of the repo's workflow with the YAML text ``overlay`` as an extra
    --configfile (written as a user would, so YAML reads it as it reads theirs)."""
    workdir.mkdir(parents=True, exist_ok=True)
    configfile = workdir / "overlay.yaml"
    configfile.write_text(overlay)
    return subprocess.run(
        [SNAKEMAKE, *targets, "-s", str(REPO / "Snakefile"), "--directory", str(workdir),
         "--configfile", str(configfile), "-n", "--quiet", "rules"],
        cwd=workdir, capture_output=True, text=True, timeout=300)


#: A few of the config cases of docs/bad_inputs.md, run through snakemake itself.
DRY_RUN_CASES = ["misspelled top-level section", "mass written 1e-10 (PyYAML reads a string)",
                 "more shards than layers", "helix leaving the sweeps"]


@pytest.mark.parametrize("case", [c for c in bad_inputs.config_cases()
                                  if c["case"] in DRY_RUN_CASES], ids=lambda c: c["case"])
def test_dry_run_refuses_a_bad_config_before_any_job(case, tmp_path):
    proc = dry_run(tmp_path, case["yaml"])
    said = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "ConfigError" in said and case["key"] in said, said[-3000:]
    assert "dataset_shard" not in said  # no job was planned
    assert not (tmp_path / "results").exists()


def test_a_thousand_and_one_shards_plan_a_job_each(tmp_path):
    overlay = {"sweeps": {"x": [-0.1, 0.1], "y": [-0.2, 0.2], "z": [-0.04, 0.22],
                          "spacing": [0.1, 0.2, 0.0002]},
               "dataset": {"shards": 1001, "n_train": 4000, "n_test": 50},
               # sizes the parse-time checks accept for 11,709 commanded samples
               "learning_curves": {"sizes": [1000, 2000]}}
    proc = dry_run(tmp_path, yaml.safe_dump(overlay), "results/dataset.parquet")
    assert proc.returncode == 0, proc.stderr[-3000:]
    counts = dict(re.findall(r"^(dataset_shard|dataset_merge)\s+(\d+)$", proc.stdout, re.M))
    assert counts == {"dataset_shard": "1001", "dataset_merge": "1"}, proc.stdout[-2000:]
