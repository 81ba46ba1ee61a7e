"""Provenance: config hash is canonical, benchmark walls are read, the full rebuild is recorded."""

from __future__ import annotations

import json
import time

import pytest

from cablefk.report import provenance

from .conftest import REPO, needs_git


def test_config_hash_ignores_key_order_but_not_values():
    a = provenance.config_hash({"x": 1, "y": [1, 2]})
    assert a == provenance.config_hash({"y": [1, 2], "x": 1})
    assert a != provenance.config_hash({"x": 2, "y": [1, 2]})


@needs_git
def test_collect_reads_benchmark_files(tmp_path):
    bench = tmp_path / "dataset_shard_0.tsv"
    bench.write_text("s\th:m:s\tmax_rss\n12.5\t0:00:12\t300.2\n")
    record = provenance.collect({"seed": 1}, [bench], REPO)
    assert record["rules"]["dataset_shard_0"] == {"wall_s": 12.5, "max_rss_mb": 300.2}
    assert record["packages"]["mujoco"] == "4.0.1"
    assert len(record["git"]["commit"]) == 40


@needs_git
def test_full_rebuild_record_has_the_wall_time_and_commit(tmp_path):
    path = tmp_path / "full_rebuild.json"
    provenance.record_full_rebuild(path, started=time.time() - 42.0, repo=REPO)
    record = json.loads(path.read_text())
    assert 41.0 <= record["full_rebuild_wall_s"] <= 60.0
    assert len(record["git"]["commit"]) == 40 and record["cpus"] >= 1
    with pytest.raises(ValueError, match="started"):
        provenance.record_full_rebuild(path, started=time.time() + 100.0, repo=REPO)
    assert json.loads(path.read_text()) == record  # a refused call leaves the file alone


def test_make_reproduce_records_the_full_rebuild_outside_the_snakemake_outputs():
    makefile = (REPO / "Makefile").read_text()
    assert "cablefk.report.provenance full-rebuild reports/full_rebuild.json" in makefile
    smk = "".join(p.read_text() for p in (REPO / "workflow" / "rules").glob("*.smk"))
    assert "full_rebuild.json" not in smk  # never a rule output: snakemake would delete it
