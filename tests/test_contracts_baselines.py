"""Contracts of cablefk.learn.baselines stated in its docstrings and not pinned elsewhere.

Checks: ``scaled_rmse`` is the per-output RMSE (over rows) averaged over outputs (not the
largest, not one pooled RMSE); ``time_single_queries`` cycles through the samples and
reports the median in us; ``time_batch`` tiles to at least ``min_rows`` rows; ``eq5_on_subset``
passes ``params`` on to the multi-start, picks sorted rows and reports the median time in us;
the standardised wrapper returns outputs in their own units.
"""

from __future__ import annotations

import numpy as np
import pytest

from cablefk.learn import baselines as bl


def test_scaled_rmse_averages_the_per_output_rmse():
    true = np.zeros((2, 2))
    pred = np.array([[0.0, 3.0], [2.0, 3.0]])  # RMSE per output: sqrt(2), 3
    assert bl.scaled_rmse(pred, true, [1.0, 1.0]) == pytest.approx((np.sqrt(2) + 3) / 2)
    assert bl.scaled_rmse(pred, true, [1.0, 3.0]) == pytest.approx((np.sqrt(2) + 1) / 2)


class FakeClock:
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


def test_single_query_time_is_the_median_of_cycled_samples_in_us(monkeypatch):
    clock = FakeClock()
    monkeypatch.setattr(bl.time, "perf_counter", clock)
    seen = []
    durations = iter([0.0, 1e-6, 1e-6, 1e-6, 1e-6, 1e-3])  # warm-up, then 5 timed calls

    def predict(x):
        seen.append(float(x[0]))
        clock.now += next(durations)

    us = bl.time_single_queries(predict, np.arange(6.0).reshape(3, 2), repeats=5)
    assert us == pytest.approx(1.0)
    assert seen == [0.0, 0.0, 2.0, 4.0, 0.0, 2.0]


def test_batch_is_tiled_to_at_least_min_rows(monkeypatch):
    clock = FakeClock()
    monkeypatch.setattr(bl.time, "perf_counter", clock)
    sizes = []

    def predict(X):
        sizes.append(len(X))
        clock.now += 0.5

    rate = bl.time_batch(predict, np.ones((3, 2)), min_rows=1000)
    assert sizes[-1] == 1002
    assert rate == pytest.approx(1002 / 0.5)


def test_eq5_on_subset_passes_params_and_reports_median_us(monkeypatch):
    from cablefk.physics import statics

    calls = []

    class Res:
        def __init__(self, ok, seconds):
            self.pose = np.zeros(6) if ok else np.full(6, np.nan)
            self.seconds = seconds

    times = iter([1e-3, 2e-3, 9.0])
    oks = iter([True, False, True])

    def fake(robot, lengths, seed, params):
        calls.append(params)
        return Res(next(oks), next(times))

    monkeypatch.setattr(statics, "lowest_equilibrium", fake)
    marker = object()
    pick, ok, poses, us = bl.eq5_on_subset("robot", np.ones((10, 4)), 3,
                                           np.random.default_rng(0), marker)
    assert calls == [marker] * 3
    assert list(pick) == sorted(pick) and len(set(pick.tolist())) == 3
    assert ok.tolist() == [True, False, True] and poses.shape == (2, 6)
    assert us == pytest.approx(2e3)


def test_standardised_predictions_are_in_output_units():
    class Echo:
        def predict(self, X):
            return X[:, :2]

    model = bl._Standardised(Echo(), np.array([1.0, -2.0]), np.array([10.0, 0.5]))
    np.testing.assert_allclose(model.predict([0.1, 2.0]), [[2.0, -1.0]])
