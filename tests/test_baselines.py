"""Baselines: the no-statics pose, the tuned MLP and RBF models, the timers."""

from __future__ import annotations

import numpy as np
import pytest

from cablefk.learn import baselines as bl

from .test_fk import synthetic_dataset


def test_commanded_pose_has_zero_angles():
    out = bl.commanded_pose([[0.1, 0.2, 0.3], [0.0, -0.1, -0.2]])
    np.testing.assert_array_equal(out, [[0.1, 0.2, 0.3, 0, 0, 0], [0.0, -0.1, -0.2, 0, 0, 0]])
    with pytest.raises(ValueError, match="commanded_xyz"):
        bl.commanded_pose([0.1, 0.2, 0.3])


def test_scaled_rmse_weighs_outputs_by_their_spread():
    true = np.zeros((4, 2))
    pred = np.array([[1.0, 10.0]] * 4)
    assert bl.scaled_rmse(pred, true, [1.0, 10.0]) == pytest.approx(1.0)
    assert bl.scaled_rmse(pred, true, [2.0, 20.0]) == pytest.approx(0.5)


def _split():
    _, L, pose = synthetic_dataset(900, seed=3)
    return L[:500], pose[:500], L[500:700], pose[500:700], L[700:], pose[700:]


# Fits (~0.3 s): in make test.
@pytest.mark.extended
def test_rbf_learns_the_smooth_map_and_tunes_on_validation():
    L, P, Lv, Pv, Lt, Pt = _split()
    model, info = bl.fit_rbf(L, P, Lv, Pv, subset=400, gammas=[0.01, 1000.0], alphas=[1e-6],
                             rng=np.random.default_rng(0))
    assert info["subset"] == 400 and len(info["tried"]) == 2
    best = min(info["tried"], key=lambda s: s["score"])
    assert info["best"] == {"gamma": best["gamma"], "alpha": best["alpha"]}
    assert info["best"]["gamma"] == 0.01  # a needle-thin kernel does not generalise
    err = np.abs(model.predict(Lt) - Pt).mean(axis=0)
    spread = Pt.std(axis=0)
    assert np.all(err < 0.05 * spread)
    assert model.predict(Lt[0]).shape == (1, 6)


# Fits (~0.2 s): in make test.
@pytest.mark.extended
def test_mlp_fits_and_reports_its_choice():
    L, P, Lv, Pv, Lt, Pt = _split()
    model, info = bl.fit_mlp(L, P, Lv, Pv, hidden=[[16]], alphas=[1e-4, 1e-2], max_iter=60,
                             seed=0)
    assert len(info["tried"]) == 2 and info["best"]["hidden"] == (16,)
    assert 1 <= info["epochs"] <= 60
    pred = model.predict(Lt)
    assert pred.shape == Pt.shape
    # Better than predicting the mean: it learned something.
    assert np.mean((pred - Pt) ** 2) < np.mean((P.mean(axis=0) - Pt) ** 2)


def test_timers_measure_and_check_input():
    calls = []
    us = bl.time_single_queries(lambda x: calls.append(x.copy()), np.ones((3, 2)), repeats=10)
    assert us > 0 and len(calls) == 11  # one warm-up
    rate = bl.time_batch(lambda X: X.sum(axis=1), np.ones((5, 2)), min_rows=1000)
    assert rate > 0
    with pytest.raises(ValueError, match="repeats"):
        bl.time_single_queries(len, np.ones((3, 2)), repeats=0)
    with pytest.raises(ValueError, match="samples"):
        bl.time_single_queries(len, np.ones(3), repeats=2)
    with pytest.raises(ValueError, match="L"):
        bl.fit_rbf(np.ones(3), np.ones((3, 6)), np.ones((3, 1)), np.ones((3, 6)), 2, [1.0],
                   [1.0], np.random.default_rng(0))
