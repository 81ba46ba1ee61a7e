"""A shard's rows (cablefk.data.shards): each settle result field in its dataset column, the
merge order, the split's sizes and labels (mutmut survivors of issue 24: column names and
dtypes that no test read back)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from cablefk.data import dataset, shards

from .conftest import ROBOTS


def _result(m: int, n: int, rng: np.random.Generator) -> SimpleNamespace:
    return SimpleNamespace(
        pose=rng.normal(size=(m, 6)) * 0.1, taut=rng.random((m, n)) < 0.5,
        tension=rng.random((m, n)), converged=np.arange(m) % 3 != 0,
        residual=rng.random(m) * 1e-6, neutral=np.arange(m) % 4 == 1,
        steps=np.arange(m) * 10 + 7,
        status=np.array(["ok", "max_steps"] * (m // 2) + ["ok"] * (m % 2)))


@pytest.mark.parametrize("name", ["paper", "three_cable"])
def test_every_settle_field_lands_in_its_column(name):
    robot = ROBOTS[name]()
    n, m = robot.n_cables, 5
    rng = np.random.default_rng(0)
    res = _result(m, n, rng)
    lengths, commanded = rng.random((m, n)), rng.random((m, 3))
    sweep = np.array([4, 4, 5, 5, 5])
    frame = shards._frame(robot, lengths, commanded, sweep, res)
    assert list(frame.columns) == dataset.columns(n)
    for i in range(n):
        np.testing.assert_array_equal(frame[f"l{i + 1}"], lengths[:, i])
        np.testing.assert_array_equal(frame[f"tension{i + 1}"], res.tension[:, i])
    for j, col in enumerate(dataset.POSE_COLUMNS):
        np.testing.assert_array_equal(frame[col], res.pose[:, j])
    for j, a in enumerate("xyz"):
        np.testing.assert_array_equal(frame[f"commanded_{a}"], commanded[:, j])
    np.testing.assert_array_equal(frame["n_taut"], res.taut.sum(axis=1))
    np.testing.assert_array_equal(frame["converged"], res.converged)
    np.testing.assert_array_equal(frame["residual"], res.residual)
    np.testing.assert_array_equal(frame["neutral"], res.neutral)
    np.testing.assert_array_equal(frame["steps"], res.steps)
    np.testing.assert_array_equal(frame["status"], res.status)
    np.testing.assert_array_equal(frame["sweep"], sweep)
    assert (frame["split"] == "").all()
    dtypes = frame.dtypes
    assert dtypes["n_taut"] == np.int64 and dtypes["steps"] == np.int64
    assert dtypes["sweep"] == np.int64
    assert dtypes["converged"] == np.dtype(bool) and dtypes["neutral"] == np.dtype(bool)
    assert dtypes["residual"] == np.dtype(float)


def test_no_sweeps_give_an_empty_table_with_the_dataset_columns():
    robot = ROBOTS["paper"]()
    empty = shards.settle_sweeps(robot, None, None, [])
    assert list(empty.columns) == dataset.columns(robot.n_cables) and len(empty) == 0
    assert all(dtype == np.dtype(float) for dtype in empty.dtypes)


def test_merge_sorts_by_sweep_keeping_the_order_within_one_and_renumbers_rows():
    a = pd.DataFrame({"sweep": [2, 2, 0], "v": [1, 2, 3]}, index=[5, 6, 7])
    b = pd.DataFrame({"sweep": [1, 0, 2], "v": [4, 5, 6]}, index=[0, 1, 2])
    merged = shards.merge_shards([a, b])
    assert merged["sweep"].tolist() == [0, 0, 1, 2, 2, 2]
    assert merged["v"].tolist() == [3, 5, 4, 1, 2, 6]
    assert merged.index.tolist() == list(range(6))


def _kept_frame(m: int, kept: int) -> pd.DataFrame:
    frame = pd.DataFrame({c: np.zeros(m) for c in dataset.columns(4)})
    frame["converged"] = np.arange(m) < kept
    frame["status"] = "ok"
    frame["split"] = ""
    return frame


def test_the_split_takes_exactly_the_kept_samples_it_needs():
    frame = _kept_frame(10, 7)
    params = shards.DatasetParams(shards=1, n_train=4, n_test=3)
    out = shards.assign_split(frame, params, seed=1, angle_limit_deg=45.0)
    counts = out["split"].value_counts().to_dict()
    assert counts == {"train": 4, "test": 3, "dropped": 3}
    assert (out.loc[~frame["converged"], "split"] == "dropped").all()
    assert isinstance(out["split"].iloc[0], str)
    spare = shards.assign_split(frame, shards.DatasetParams(shards=1, n_train=2, n_test=3),
                                seed=1, angle_limit_deg=45.0)
    assert spare["split"].value_counts().to_dict() == {"train": 2, "test": 3, "spare": 2,
                                                       "dropped": 3}
    with pytest.raises(ValueError, match="only 7 kept samples"):
        shards.assign_split(frame, shards.DatasetParams(shards=1, n_train=5, n_test=3), seed=1,
                            angle_limit_deg=45.0)


def test_the_columns_have_the_dataset_dtypes_whatever_the_result_holds():
    """A shard's columns carry the dataset's dtypes (bool flags, int64 counts, float64
    residuals, text status) even when the settle result hands back plain lists, as a
    stand-in settler or an older result may: the shard digests and the merge depend on them."""
    robot = ROBOTS["paper"]()
    m, n = 4, robot.n_cables
    rng = np.random.default_rng(1)
    res = SimpleNamespace(pose=rng.normal(size=(m, 6)), taut=(rng.random((m, n)) < 0.5).tolist(),
                          tension=rng.random((m, n)), converged=[1, 0, 1, 1],
                          residual=[0, 1, 0, 2], neutral=[0, 0, 1, 0], steps=[7.0, 8.0, 9.0, 1.0],
                          status=[1, 2, 3, 4])
    frame = shards._frame(robot, rng.random((m, n)), rng.random((m, 3)), [2.0, 2.0, 3.0, 3.0],
                          res)
    dtypes = {c: frame[c].dtype for c in ("converged", "neutral", "residual", "steps", "sweep",
                                          "n_taut")}
    assert dtypes == {"converged": np.dtype(bool), "neutral": np.dtype(bool),
                      "residual": np.dtype(np.float64), "steps": np.dtype(np.int64),
                      "sweep": np.dtype(np.int64), "n_taut": np.dtype(np.int64)}
    assert frame["status"].tolist() == ["1", "2", "3", "4"]
    assert frame["converged"].tolist() == [True, False, True, True]
    assert list(frame.columns) == dataset.columns(n)
    assert shards.shard_sweeps(10, 3, 1).dtype == np.int64
    assert shards.shard_sweeps(np.int32(10), 3, 0).dtype == np.int64
