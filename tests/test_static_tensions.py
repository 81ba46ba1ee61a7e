"""Contract of statics.static_tensions: tensions (N) are non-negative and slack cables carry 0,
for any pose and any stated taut set, including sets that cannot hold the pose (the
non-negative least squares of its docstring); where the set can, the wrench balances."""

from __future__ import annotations

import numpy as np
import pytest

from cablefk.model.robot import rotation
from cablefk.physics import statics

from .conftest import ROBOTS


def _cases(robot, count: int, seed: int):
    rng = np.random.default_rng(seed)
    lo, hi = robot.anchors.min(axis=0), robot.anchors.max(axis=0)
    pos = np.c_[rng.uniform(lo[0], hi[0], count), rng.uniform(lo[1], hi[1], count),
                lo[2] - rng.uniform(0.05, 0.3, count)]
    R = rotation(rng.uniform(-0.8, 0.8, (count, 3)))
    taut = rng.random((count, robot.n_cables)) < 0.6
    return pos, R, taut


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_tensions_are_non_negative_for_any_taut_set(name):
    robot = ROBOTS[name]()
    pos, R, taut = _cases(robot, 400, seed=24)
    T = statics.static_tensions(robot, pos, R, taut)
    assert T.shape == taut.shape
    assert np.all(np.isfinite(T))
    assert np.all(T >= 0), T.min()
    assert np.all(T[~taut] == 0)
    # Not vacuous: for many of these sets the unconstrained solution needs a push (a cable
    # pulling the wrong way), i.e. the stated set cannot hold the pose.
    assert _needs_push(robot, pos, R, taut).mean() > 0.1


def _needs_push(robot, pos, R, taut):
    """Rows whose taut cables cannot balance the weight with tensions >= 0 (least squares)."""
    out = np.zeros(len(pos), bool)
    for j in range(len(pos)):
        if not taut[j].any():
            continue
        u = robot.anchors[taut[j]] - (pos[j] + robot.attachments[taut[j]] @ R[j].T)
        u /= np.linalg.norm(u, axis=1, keepdims=True)
        sol, *_ = np.linalg.lstsq(u.T, [0, 0, robot.weight], rcond=None)
        out[j] = sol.min() < 0
    return out


def test_a_single_cable_not_above_the_com_still_gets_a_non_negative_tension():
    robot = ROBOTS["paper"]()
    # COM well to the side of anchor 0, only cable 0 stated taut: it cannot hold the pose.
    a = robot.anchors[0]
    for taut in ([True, False, False, False], [True, True, False, False]):
        T = statics.static_tensions(robot, a + [0.3, 0.3, -0.05], np.eye(3), taut)
        assert np.all(T >= 0) and T[~np.array(taut)].sum() == 0


def test_a_set_that_holds_the_pose_balances_the_weight():
    robot = ROBOTS["paper"]()
    pose = np.array([0.01, -0.02, 0.1, 0, 0, 0])
    c, R = pose[:3], rotation(pose[3:])
    T = statics.static_tensions(robot, c, R, np.ones(4, bool))
    u = robot.anchors - (c + robot.attachments @ R.T)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    np.testing.assert_allclose(T @ u, [0, 0, robot.weight], atol=1e-9 * robot.weight)
    assert np.all(T > 0)


def test_a_batch_with_slack_rows_and_several_patterns_balances_every_holdable_row():
    """Rows of different taut patterns in one call (an all-slack row first in sort order):
    each row that its pattern can hold balances the weight; the all-slack row carries 0."""
    robot = ROBOTS["paper"]()
    pose = np.array([0.01, -0.02, 0.1, 0, 0, 0])
    c, R = pose[:3], rotation(pose[3:])
    taut = np.array([[False] * 4, [True] * 4, [True] * 4, [False] * 4])
    pos = np.array([c, c, c + [0.001, 0, 0], c])
    T = statics.static_tensions(robot, pos, np.repeat(R[None], 4, axis=0), taut)
    assert np.all(T[[0, 3]] == 0)
    for j in (1, 2):
        u = robot.anchors - (pos[j] + robot.attachments @ R.T)
        u /= np.linalg.norm(u, axis=1, keepdims=True)
        np.testing.assert_allclose(T[j] @ u, [0, 0, robot.weight], atol=1e-6 * robot.weight)
    # two rows of one pattern that both need the non-negative fit (cable 0 alone, COM aside)
    a = robot.anchors[0]
    side = np.array([a + [0.3, 0.3, -0.05], a + [-0.3, 0.3, -0.05]])
    one = np.array([[True, True, False, False]] * 2)
    T = statics.static_tensions(robot, side, np.repeat(np.eye(3)[None], 2, axis=0), one)
    assert np.all(T >= 0) and np.all(T[:, 2:] == 0)
