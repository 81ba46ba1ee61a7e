"""Logic moved out of the rule scripts (thin scripts, issue 25): the control-timing table,
the baselines' eq. 5 subset and notes, Fig. 7's validity slice. Small inputs, fast."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from cablefk.control.loop import ControlParams
from cablefk.learn import baselines as bl
from cablefk.learn.lolimot import LoLiMoTRegressor
from cablefk.physics.statics import StaticsParams
from cablefk.report import control_timing as ct
from cablefk.report import lolimot_tables as tables
from cablefk.report.lolimot_slice import validity_slice

from .conftest import load_repo_config, paper_robot


# ------------------------------------------------------------------ performance_control
def test_per_call_us_times_each_call_once():
    calls = []
    out = ct.per_call_us(lambda a, b: calls.append(a + b), [(1, 2), (3, 4), (5, 6)])
    assert calls == [3, 7, 11] and out.shape == (3,) and np.all(out >= 0)


def test_tick_inputs_cycle_the_log_and_feed_forward_the_desired_differences():
    log = pd.DataFrame({"lm1": [1.0, 2.0], "lm2": [3.0, 4.0], "x_d": [0.0, 0.1],
                        "y_d": [0.0, 0.0], "z_d": [0.0, 0.2], "x_hat": [9.0, 8.0],
                        "y_hat": [0.0, 0.0], "z_hat": [0.0, 0.0]})
    lengths, desired, ff, est = ct.tick_inputs(log, 2, 3, rate=10.0)
    np.testing.assert_array_equal(lengths, [[1, 3], [2, 4], [1, 3]])
    np.testing.assert_allclose(ff, [[1.0, 0, 2.0], [-1.0, 0, -2.0], [0, 0, 0]])
    assert est[:, 0].tolist() == [9.0, 8.0, 9.0] and desired.shape == (3, 3)


def test_time_ticks_and_the_table_have_every_row():
    robot = paper_robot()
    params = ControlParams.from_config(load_repo_config()["control"])
    lengths = np.tile(robot.ik(np.array([0.0, 0.0, 0.1, 0, 0, 0])), (4, 1))
    desired = np.tile([0.0, 0.0, 0.1], (4, 1))
    predict = lambda L: np.r_[0.0, 0.0, 0.1, 0, 0, 0]  # noqa: E731
    times = ct.time_ticks(robot, params, predict, lengths, desired, 0 * desired, desired)
    assert {k: v.shape for k, v in times.items()} == {"fk": (4,), "pd": (4,), "tick": (4,)}
    table = ct.timing_table({"fk": np.ones(4), "pd": np.ones(4), "tick": np.arange(4.0)},
                            realtime=3.0, wall=2.0)
    assert table["unit"].tolist() == ["us"] * 4 + ["x real time", "s"]
    assert table["value"].tolist()[0] == 1.5 and table["value"].tolist()[-2:] == [3.0, 2.0]
    note = ct.timing_notes(300, "improved", "lengths", 12, 2.84, 0.3, 100.0)
    assert "300 ticks" in note and "(2.8 s simulated, including 0.3 s" in note
    assert "\n" not in note and "  " not in note


# ------------------------------------------------------------------ baselines
def test_lolimot_fit_seconds_sum_the_improved_fits():
    fit = tables.lolimot_fit_seconds({"fit_seconds": {"paper": 1.0, "improved_k0.4": 2.0,
                                                      "improved_k0.6": 3.0}})
    assert fit == {"paper": 1.0, "improved_k0.4": 2.0, "improved_k0.6": 3.0, "improved": 5.0}
    assert tables.neuron_note({"x": 3, "y": 2}) == "neurons x 3, y 2"


def test_eq5_on_subset_solves_the_picked_rows():
    robot = paper_robot()
    poses = np.array([[0.0, 0.0, 0.1, 0, 0, 0], [0.02, 0.0, 0.08, 0, 0, 0],
                      [0.0, 0.03, 0.09, 0, 0, 0]])
    lengths = np.array([robot.ik(p) for p in poses])
    rng = np.random.default_rng(0)
    pick, ok, solved, query_us = bl.eq5_on_subset(robot, lengths, 2, rng,
                                                  StaticsParams(starts=1))
    assert len(pick) == 2 and np.all(np.diff(pick) > 0) and ok.all() and query_us > 0
    assert solved.shape == (2, 6)
    # The same draws as before the move: the rows, then one seed per row.
    again = np.random.default_rng(0)
    assert pick.tolist() == np.sort(again.choice(3, size=2, replace=False)).tolist()
    np.testing.assert_allclose(solved[:, :3], poses[pick, :3], atol=0.03)


# ------------------------------------------------------------------ fig07
def test_validity_slice_is_normalised_and_cuts_the_rectangle_it_holds():
    rng = np.random.default_rng(1)
    X = rng.uniform(0, 1, (300, 3))
    reg = LoLiMoTRegressor(n_neurons=4).fit(X, np.sin(3 * X[:, 0]) + X[:, 1] ** 2)
    sl = validity_slice(reg, X, n_grid=21)
    assert sl.phi.shape == (21, 21, reg.n_neurons_) and len(sl.dims) == 2
    np.testing.assert_allclose(sl.phi.sum(axis=2), 1.0)
    assert any(np.array_equal(sl.anchor, x) for x in X)  # a training sample
    rects = sl.rectangles()
    assert len(rects) == reg.n_neurons_
    assert sum(r["holds"] for r in rects) >= 1
    assert all(r["on_slice"] for r in rects if r["holds"])
    assert sl.line().shape == (21, reg.n_neurons_)
    G0, _ = sl.mesh()
    assert G0.shape == (21, 21) and G0[0, 0] == pytest.approx(X[:, sl.dims[0]].min())
