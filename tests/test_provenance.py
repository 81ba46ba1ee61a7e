"""Provenance: config hash is canonical, benchmark walls are read, the rebuild stamp is kept."""

from __future__ import annotations

import json
import time

from cablefk import provenance

from .conftest import REPO


def test_config_hash_ignores_key_order_but_not_values():
    a = provenance.config_hash({"x": 1, "y": [1, 2]})
    assert a == provenance.config_hash({"y": [1, 2], "x": 1})
    assert a != provenance.config_hash({"x": 2, "y": [1, 2]})


def test_collect_reads_benchmark_files(tmp_path):
    bench = tmp_path / "dataset_shard_0.tsv"
    bench.write_text("s\th:m:s\tmax_rss\n12.5\t0:00:12\t300.2\n")
    record = provenance.collect({"seed": 1}, [bench], REPO)
    assert record["rules"]["dataset_shard_0"] == {"wall_s": 12.5, "max_rss_mb": 300.2}
    assert record["packages"]["mujoco"] == "4.0.1"
    assert len(record["git"]["commit"]) == 40


def test_stamp_full_then_partial_keeps_the_full_rebuild_time(tmp_path):
    path = tmp_path / "provenance.json"
    path.write_text(json.dumps({"rules": {}}))
    provenance.stamp(path, started=time.time() - 42.0, full=True, previous=None)
    full = json.loads(path.read_text())["full_rebuild_wall_s"]
    assert 41.0 <= full <= 60.0
    previous = tmp_path / "previous.json"
    previous.write_text(path.read_text())
    path.write_text(json.dumps({"rules": {"new": 1}}))  # a partial rerun rewrote the file
    provenance.stamp(path, started=time.time(), full=False, previous=previous)
    assert json.loads(path.read_text())["full_rebuild_wall_s"] == full
