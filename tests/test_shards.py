"""Shard files carry a record of what they hold; the merge refuses any set that is not exactly
the sweeps of one config, once each, in order (whatever the shard count)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from cablefk.data import shards

DIGEST = shards.config_digest({"mass": 0.6}, {"x": [0, 1]}, {"timestep": 0.004})


def in_memory(n_sweeps: int, count: int, per: int = 2, digest: str = DIGEST):
    parts = []
    for k in range(count):
        ids = shards.shard_sweeps(n_sweeps, count, k)
        df = pd.DataFrame({"sweep": np.repeat(ids, per)})
        parts.append((f"shard_{k:03d}", df, shards.ShardRecord(k, count, tuple(ids.tolist()),
                                                              digest)))
    return parts


@pytest.mark.parametrize("n_sweeps, count", [(1, 1), (5, 5), (27, 8), (30, 4), (2, 3)])
def test_shard_sweeps_is_numpys_even_partition(n_sweeps, count):
    expect = np.array_split(np.arange(n_sweeps), count)
    got = [shards.shard_sweeps(n_sweeps, count, k) for k in range(count)]
    assert [g.tolist() for g in got] == [e.tolist() for e in expect]


# The large cases (~0.5 s each) in make test: (27, 8) splits sweeps unevenly too.
@pytest.mark.parametrize("n_sweeps, count", [
    (1, 1), (27, 8), pytest.param(1301, 1001, marks=pytest.mark.extended),
    pytest.param(5000, 1234, marks=pytest.mark.extended)])
def test_any_shard_count_merges(n_sweeps, count):
    shards.check_shards(in_memory(n_sweeps, count), DIGEST, n_sweeps, 2)


def test_swapped_shards_are_refused_naming_the_file():
    parts = in_memory(27, 8)
    parts[3], parts[4] = (parts[3][0], *parts[4][1:]), (parts[4][0], *parts[3][1:])
    with pytest.raises(ValueError, match=r"shard shard_003: holds shard 4 of 8"):
        shards.check_shards(parts, DIGEST, 27, 2)


def test_a_foreign_shard_is_refused():
    parts = in_memory(27, 8)
    parts[5] = in_memory(27, 8, digest=shards.config_digest({"mass": 0.7}, {}, {}))[5]
    with pytest.raises(ValueError, match=r"shard shard_005: made from another config"):
        shards.check_shards(parts, DIGEST, 27, 2)


def test_a_missing_shard_is_refused():
    with pytest.raises(ValueError, match=r"expected shard 0 of 7"):
        shards.check_shards(in_memory(27, 8)[1:], DIGEST, 27, 2)


def test_rows_that_contradict_the_record_are_refused():
    parts = in_memory(27, 8)
    name, df, rec = parts[2]
    parts[2] = (name, df.assign(sweep=df["sweep"].to_numpy()[::-1] * 0 + 26), rec)
    with pytest.raises(ValueError, match=r"shard shard_002: rows per sweep"):
        shards.check_shards(parts, DIGEST, 27, 2)


def test_the_digest_changes_with_every_section_and_not_with_key_order():
    base = shards.config_digest({"a": 1, "b": 2}, {"x": [0, 1]}, {"t": 0.004})
    assert base == shards.config_digest({"b": 2, "a": 1}, {"x": [0, 1]}, {"t": 0.004})
    assert len({base, shards.config_digest({"a": 1, "b": 3}, {"x": [0, 1]}, {"t": 0.004}),
                shards.config_digest({"a": 1, "b": 2}, {"x": [0, 2]}, {"t": 0.004}),
                shards.config_digest({"a": 1, "b": 2}, {"x": [0, 1]}, {"t": 0.005})}) == 4


def test_the_record_round_trips_through_the_file(tmp_path):
    rec = shards.ShardRecord(3, 1001, (7, 8), DIGEST)
    df = pd.DataFrame({"sweep": [7, 8]})
    shards.write_shard(df, tmp_path / "s.parquet", rec)
    back, rec2 = shards.read_shard(tmp_path / "s.parquet")
    assert rec2.data_sha256 == shards.data_digest(df) == shards.data_digest(back)
    assert rec2 == shards.ShardRecord(3, 1001, (7, 8), DIGEST, rec2.data_sha256)
    pd.testing.assert_frame_equal(back, df)


def test_a_malformed_record_is_refused():
    with pytest.raises(ValueError, match=r"shard s\.parquet: malformed 'cablefk.shard' record"):
        shards.ShardRecord.from_metadata({shards.SHARD_KEY: '{"shard": 1}'}, "s.parquet")
