"""Contracts of cablefk.learn.fk that mutation testing found unpinned (docs/mutation.md)."""

from __future__ import annotations

import numpy as np
import pytest

from cablefk.learn.fk import FKModel, error_stats

from .test_fk import synthetic_dataset


def test_error_stats_of_nonzero_poses_in_display_units():
    true = np.tile([0.01, -0.02, 0.1, 0.1, -0.2, 0.3], (100, 1))
    pred = true.copy()
    pred[:, 0] += np.linspace(0.0, 0.002, 100)  # m: error up to 2 mm
    pred[:, 4] -= np.radians(1.0)  # 1 deg everywhere
    stats = {s["output"]: s for s in error_stats(pred, true)}
    assert set(stats["x"]) == {"output", "mae", "rmse", "max", "p99", "unit"}
    e = np.linspace(0.0, 2.0, 100)
    assert stats["x"]["mae"] == pytest.approx(e.mean())
    assert stats["x"]["rmse"] == pytest.approx(np.sqrt(np.mean(e**2)))
    assert stats["x"]["max"] == pytest.approx(2.0)
    assert stats["x"]["p99"] == pytest.approx(np.percentile(e, 99)) and stats["x"]["p99"] < 2.0
    assert stats["beta"] == pytest.approx({"output": "beta", "mae": 1.0, "rmse": 1.0,
                                           "max": 1.0, "p99": 1.0, "unit": "deg"})
    assert stats["y"]["mae"] == 0.0 and stats["gamma"]["max"] == pytest.approx(0.0, abs=1e-12)


def test_one_sample_as_a_list_or_float32_gives_one_pose():
    robot, L, pose = synthetic_dataset(600)
    model = FKModel(4, "trilateration", robot).fit(L, pose)
    ref = model.predict(L[0])
    assert ref.shape == (6,)
    np.testing.assert_allclose(model.predict(list(L[0])), ref, rtol=1e-12)
    np.testing.assert_allclose(model.predict(L[0].astype(np.float32)), ref, atol=1e-6)
