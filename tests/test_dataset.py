"""cablefk.data.shards: shards of settled sweeps, merged, split, summarised (smoke config)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import yaml

from cablefk import files
from cablefk.data import dataset, shards, sweeps
from cablefk.model.robot import Robot
from cablefk.physics import sim

from .conftest import REPO, load_repo_config


def smoke_config() -> dict:
    """config.yaml with tests/smoke_config.yaml merged over it (as Snakemake does)."""
    cfg = load_repo_config()
    with open(REPO / "tests" / "smoke_config.yaml") as fh:
        smoke = yaml.safe_load(fh)

    def merge(base: dict, over: dict) -> None:
        for key, value in over.items():
            if isinstance(value, dict) and isinstance(base.get(key), dict):
                merge(base[key], value)
            else:
                base[key] = value

    merge(cfg, smoke)
    return cfg


@pytest.fixture(scope="module")
def smoke():
    cfg = smoke_config()
    robot = Robot.from_config(cfg["robot"])
    sweep_params = sweeps.SweepParams.from_config(cfg["sweeps"])
    sim_params = sim.SimParams.from_config(cfg["sim"])
    params = shards.DatasetParams.from_config(cfg["dataset"])
    parts = [shards.settle_sweeps(robot, sweep_params, sim_params,
                                    shards.shard_sweeps(sweep_params.n_sweeps, params.shards, k))
              for k in range(params.shards)]
    merged = shards.assign_split(shards.merge_shards(parts), params, cfg["seed"],
                                  cfg["angle_limit_deg"])
    return cfg, robot, sweep_params, sim_params, params, parts, merged


def test_smoke_dataset_has_the_documented_columns_and_split(smoke):
    cfg, robot, sweep_params, _, params, _, df = smoke
    assert list(df.columns) == dataset.columns(robot.n_cables)
    assert {"l1", "l4", "tension4", "commanded_z", "split"} <= set(df.columns)
    assert len(df) == sweep_params.n_samples
    assert (df["split"] == "train").sum() == params.n_train
    assert (df["split"] == "test").sum() == params.n_test
    kept = dataset.kept_mask(df, cfg["angle_limit_deg"])
    assert set(df.loc[kept, "split"]) <= {"train", "test", "spare"}
    assert (df.loc[~kept, "split"] == "dropped").all()
    assert df.loc[df["converged"], "residual"].max() < 1e-6
    commanded = df[["commanded_x", "commanded_y", "commanded_z"]].to_numpy()
    np.testing.assert_allclose(df[["l1", "l2", "l3", "l4"]].to_numpy(),
                               robot.ik(np.c_[commanded, np.zeros((len(df), 3))]))


def test_results_do_not_depend_on_the_shard_count(smoke):
    _, robot, sweep_params, sim_params, _, parts, _ = smoke
    whole = shards.settle_sweeps(robot, sweep_params, sim_params, range(sweep_params.n_sweeps))
    pd.testing.assert_frame_equal(shards.merge_shards(parts), whole, check_exact=True)


def test_split_is_seeded_and_reproducible(smoke):
    cfg, _, _, _, params, parts, df = smoke
    again = shards.assign_split(shards.merge_shards(parts), params, cfg["seed"],
                                 cfg["angle_limit_deg"])
    assert again["split"].tolist() == df["split"].tolist()
    other = shards.assign_split(shards.merge_shards(parts), params, cfg["seed"] + 1,
                                 cfg["angle_limit_deg"])
    assert other["split"].tolist() != df["split"].tolist()


def test_too_few_kept_samples_is_an_error_naming_the_keys(smoke):
    cfg, _, _, _, _, parts, _ = smoke
    greedy = shards.DatasetParams(shards=2, n_train=10_000, n_test=10)
    with pytest.raises(ValueError, match="dataset.n_train"):
        shards.assign_split(shards.merge_shards(parts), greedy, cfg["seed"], 45)


def test_summary_counts_add_up(smoke):
    cfg, robot, _, _, params, _, df = smoke
    table = dataset.summary(df, cfg["angle_limit_deg"], robot.n_cables).set_index("quantity")
    value = table["value"]
    assert value["samples made (commanded)"] == len(df)
    assert (value["kept (converged, angles within limit)"] + value["dropped by the angle filter"]
            + value["not converged"]) == len(df)
    assert value["split train"] == params.n_train
    taut = sum(value[f"converged with {k} taut cables"] for k in range(robot.n_cables + 1))
    assert taut == df["converged"].sum()
    assert 0 < value["commanded-to-settled shift, kept: mean"] \
        <= value["commanded-to-settled shift, kept: max"]


def test_parquet_is_written_atomically(tmp_path, smoke):
    df = smoke[-1]
    target = tmp_path / "dataset.parquet"
    files.write_parquet(df, target)
    pd.testing.assert_frame_equal(pd.read_parquet(target), df)

    class Boom(Exception):
        pass

    bad = df.copy()
    bad["converged"] = [Boom() for _ in range(len(bad))]  # pyarrow cannot write this
    with pytest.raises(Exception):  # noqa: B017 (pyarrow's own error type)
        files.write_parquet(bad, tmp_path / "partial.parquet")
    assert not (tmp_path / "partial.parquet").exists()
    assert [p.name for p in tmp_path.iterdir()] == ["dataset.parquet"]


def test_shard_sweeps_partition_the_layers():
    parts = [shards.shard_sweeps(27, 8, k) for k in range(8)]
    assert np.array_equal(np.concatenate(parts), np.arange(27))
    assert max(map(len, parts)) - min(map(len, parts)) <= 1
    with pytest.raises(ValueError, match="shard"):
        shards.shard_sweeps(27, 8, 8)
    with pytest.raises(ValueError, match="dataset.shards"):
        shards.DatasetParams(shards=0, n_train=1, n_test=1)


def test_the_angle_filter_counts_only_converged_samples_it_dropped():
    """``summary``: "dropped by the angle filter" counts converged samples beyond the angle
    limit; a sample that did not converge is counted once, as not converged."""
    n = 4
    df = pd.DataFrame({c: np.zeros(3) for c in dataset.columns(n)})
    for i in range(n):
        df[f"l{i + 1}"] = 0.3
    df["converged"] = [True, True, False]
    df["alpha"] = [0.0, 0.9, np.nan]  # the second beyond 45 deg
    df["status"] = ["converged", "converged", "max_steps"]
    df["split"] = ["train", "dropped", "dropped"]
    df["n_taut"], df["neutral"] = 4, False
    table = dataset.summary(df, 45.0, n).set_index("quantity")["value"]
    assert table["dropped by the angle filter"] == 1
    assert table["not converged"] == 1
    assert table["kept (converged, angles within limit)"] == 1
