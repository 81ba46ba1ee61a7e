"""Workspace geometry (eq. 6 shells, Figs. 4-5) and the uniqueness study."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cablefk.data import dataset
from cablefk.model.robot import Robot
from cablefk.physics import shells, statics, uniqueness

from .conftest import paper_robot, three_cable_robot, uneven_robot

POSES = st.tuples(st.floats(-0.05, 0.05), st.floats(-0.05, 0.05), st.floats(0.0, 0.12),
                  *[st.floats(-0.6, 0.6)] * 3)


def test_shell_radii_are_length_minus_and_plus_the_arm():
    robot = Robot(anchors=[[0, 0, 1.0], [1, 0, 1.0]], attachments=[[0.03, 0.04, 0], [0, 0, 0.2]],
                  mass=1.0, inertia=[1, 1, 1])
    inner, outer = shells.shell_radii(robot, [0.5, 0.1])
    np.testing.assert_allclose(inner, [0.45, 0.0])  # clipped: the arm exceeds the cable
    np.testing.assert_allclose(outer, [0.55, 0.3])


ROBOTS = {"paper": paper_robot(), "three_cable": three_cable_robot(), "uneven": uneven_robot()}


@pytest.mark.parametrize("name", sorted(ROBOTS))
@settings(max_examples=30, deadline=None)
@given(pose=POSES)
def test_com_of_any_pose_lies_in_every_taut_shell(name, pose):
    robot = ROBOTS[name]
    lengths = robot.ik(np.array(pose))
    count = shells.shell_count(robot, lengths * (1 + 1e-12), np.array(pose[:3]))
    assert count == robot.n_cables


def test_shell_count_outside_and_slack_balls():
    robot = paper_robot()
    lengths = np.full(4, 0.3)
    far = robot.anchors[0] + [0, 0, -0.4]
    assert shells.shell_count(robot, lengths, far, taut=False) < 4
    near = robot.anchors[0] + [0, 0, -0.01]  # inside every ball but no taut shell
    assert shells.shell_count(robot, lengths, near) < shells.shell_count(
        robot, lengths, near, taut=False)
    with pytest.raises(ValueError, match="points"):
        shells.shell_count(robot, lengths, [0.0, 0.0])


@pytest.mark.parametrize("make", [paper_robot, three_cable_robot])
def test_intersection_box_holds_the_equilibrium_and_lower_bound_holds(make):
    robot = make()
    lengths = robot.ik(np.array([0.02, -0.01, 0.08, 0.1, -0.1, 0.05]))
    eq = statics.lowest_equilibrium(robot, lengths, starts=4, seed=0)
    lo, hi = shells.intersection_box(robot, lengths, 40, taut=False)
    assert np.all(eq.pose[:3] >= lo) and np.all(eq.pose[:3] <= hi)
    bound = statics.outer_ball_lowest_point(robot, lengths)
    assert bound.position[2] <= eq.pose[2] + 1e-9


def test_intersection_box_is_none_without_intersection():
    assert shells.intersection_box(paper_robot(), np.full(4, 0.05)) is None


def test_vertical_slice_shapes_and_counts():
    robot = paper_robot()
    x, z, count = shells.vertical_slice(robot, np.full(4, 0.3), 0.0, (-0.2, 0.2),
                                           (-0.1, 0.3), points=30)
    assert x.shape == z.shape == (30,) and count.shape == (30, 30)
    assert count.max() <= 4 and count.min() >= 0


def test_random_poses_inside_respect_lengths_and_angles():
    robot = paper_robot()
    lengths = robot.ik(np.array([0.0, 0.05, 0.1, 0.0, 0.0, 0.0]))
    rng = np.random.default_rng(4)
    poses = uniqueness.random_poses_inside(robot, lengths, 20, rng, np.pi / 4)
    assert poses.shape == (20, 6)
    assert np.all(robot.ik(poses) <= lengths + 1e-9)
    assert np.all(np.abs(poses[:, 3:]) <= np.pi / 4)
    assert np.ptp(poses[:, 2]) > 1e-3  # spread inside the workspace, not all at the bottom
    again = uniqueness.random_poses_inside(robot, lengths, 20, np.random.default_rng(4), np.pi / 4)
    np.testing.assert_array_equal(poses, again)
    with pytest.raises(ValueError, match="lengths"):
        uniqueness.random_poses_inside(robot, np.full(4, 0.05), 2, rng, np.pi / 4)


class _StandInSettler:
    """Settles to the eq. 5 optimum from any start (what a perfect simulator would do)."""

    def __init__(self, robot):
        self.robot = robot

    def settle(self, lengths, initial_pose=None):
        res = statics.lowest_equilibrium(self.robot, lengths, starts=2, seed=0)
        return type("R", (), {"pose": res.pose, "converged": True})()


def test_uniqueness_study_is_independent_of_workers_and_counts_releases():
    robot = paper_robot()
    lengths = robot.ik(np.array([[0.0, 0.05, 0.1, 0, 0, 0], [0.03, -0.08, 0.06, 0, 0, 0],
                                 [-0.05, 0.1, 0.12, 0, 0, 0]]))
    cfg = uniqueness.UniquenessSettings(starts=4, releases=2)
    seed = np.random.SeedSequence(3)
    one = uniqueness.uniqueness_study(robot, lengths, seed, cfg, statics.StaticsParams(),
                                     _StandInSettler, workers=1)
    two = uniqueness.uniqueness_study(robot, lengths, np.random.SeedSequence(3), cfg,
                                     statics.StaticsParams(), _StandInSettler, workers=2)
    pd.testing.assert_frame_equal(one, two, check_exact=True)
    assert (one["n_release_at_lowest"] == 2).all()
    summary = uniqueness.summarise_uniqueness(one, cfg).set_index("id")["value"]
    assert summary["releases"] == 6
    assert summary["releases_at_lowest"] == 6
    assert summary["releases_near_match_tol"] == 0


class _FixedSettler:
    """Comes to rest at one given pose, whatever the start."""

    def __init__(self, pose):
        self.pose = np.asarray(pose, float)

    def settle(self, lengths, initial_pose=None):
        return type("R", (), {"pose": self.pose, "converged": True})()


def _tied_equilibrium(robot, lengths):
    """Two minima, the second 1e-14 m above the first (a tie) and turned by 0.3 rad."""
    eq = statics.lowest_equilibrium(robot, lengths, starts=2, seed=0)
    other = eq.pose + np.array([0, 0, 1e-14, 0, 0, 0.3])
    return type("Eq", (), {"status": statics.OPTIMAL, "pose": eq.pose,
                           "minima": np.array([eq.pose, other])})()


def test_a_release_at_a_tied_minimum_is_at_the_lowest():
    robot = paper_robot()
    lengths = robot.ik(np.array([0.0, 0.05, 0.1, 0, 0, 0]))
    eq = _tied_equilibrium(robot, lengths)
    cfg = uniqueness.UniquenessSettings(releases=2, match_tol=1e-4)
    rng = np.random.default_rng(0)
    tied = np.array([True, True])
    out = uniqueness._releases(robot, lengths, eq, tied, rng, cfg, _FixedSettler(eq.minima[1]))
    assert (out["n_release_at_lowest"], out["n_release_at_other_minimum"]) == (2, 0)
    untied = uniqueness._releases(robot, lengths, eq, np.array([True, False]), rng, cfg,
                                  _FixedSettler(eq.minima[1]))
    assert (untied["n_release_at_lowest"], untied["n_release_at_other_minimum"]) == (0, 2)


def test_a_rest_near_the_match_tolerance_is_reported_as_a_near_tie():
    robot = paper_robot()
    lengths = robot.ik(np.array([0.0, 0.05, 0.1, 0, 0, 0]))
    eq = _tied_equilibrium(robot, lengths)
    cfg = uniqueness.UniquenessSettings(releases=1, match_tol=1e-4, match_margin=2.0)
    near = eq.pose + np.array([0.9e-4, 0, 0, 0, 0, 0])  # 0.9 x match_tol from the lowest
    out = uniqueness._releases(robot, lengths, eq, np.array([True, False]),
                               np.random.default_rng(0), cfg, _FixedSettler(near))
    assert out["n_release_near_match_tol"] == 1 and out["n_release_at_lowest"] == 1
    far = eq.pose + np.array([1e-9, 0, 0, 0, 0, 0])
    out = uniqueness._releases(robot, lengths, eq, np.array([True, False]),
                               np.random.default_rng(0), cfg, _FixedSettler(far))
    assert out["n_release_near_match_tol"] == 0
    with pytest.raises(ValueError, match="match_margin"):
        uniqueness.UniquenessSettings(match_margin=1.0)


def test_uniqueness_study_with_mujoco():
    from cablefk.physics import sim, uniqueness
    robot = paper_robot()
    lengths = robot.ik(np.array([[0.02, 0.04, 0.09, 0, 0, 0]]))
    cfg = uniqueness.UniquenessSettings(starts=4, releases=3)
    table = uniqueness.uniqueness_study(robot, lengths, np.random.SeedSequence(0), cfg,
                                       statics.StaticsParams(), sim.Settler)
    assert table.loc[0, "n_release_converged"] == 3
    assert table.loc[0, "n_release_at_lowest"] == 3
    assert table.loc[0, "n_local_minima"] == 1


def _frame(robot):
    poses = np.array([[0.0, 0.0, 0.1, 0, 0, 0], [0.05, 0.1, 0.05, 0.1, 0, 0],
                      [0.01, 0.02, 0.08, 1.2, 0, 0], [np.nan] * 6])
    frame = pd.DataFrame(poses, columns=dataset.POSE_COLUMNS)
    lengths = robot.ik(np.nan_to_num(poses))
    for i, col in enumerate(dataset.length_columns(robot.n_cables)):
        frame[col] = lengths[:, i]
    frame["converged"] = [True, True, True, False]
    frame["n_taut"] = [4, 4, 4, 0]
    return frame


def test_kept_mask_and_pick_example():
    robot = paper_robot()
    frame = _frame(robot)
    np.testing.assert_array_equal(dataset.kept_mask(frame, 45),
                                  [True, True, False, False])
    assert dataset.pick_example(frame, robot, 45, fraction=(1, 1, 0)) == 1
    assert dataset.pick_example(frame, robot, 45, row=2) == 2
    with pytest.raises(ValueError, match="example_row"):
        dataset.pick_example(frame, robot, 45, row=9)
    np.testing.assert_array_equal(dataset.sample_ids(frame), np.arange(4))


def test_a_rest_at_the_lowest_com_turned_away_counts_at_the_lowest_position_only():
    """n_release_at_lowest_position counts rests whose COM is within match_tol of the lowest
    one's, whatever their orientation; n_release_at_lowest needs the pose too."""
    robot = paper_robot()
    lengths = robot.ik(np.array([0.0, 0.05, 0.1, 0, 0, 0]))
    eq = _tied_equilibrium(robot, lengths)
    cfg = uniqueness.UniquenessSettings(releases=2, match_tol=1e-4)
    turned = eq.pose + np.array([0, 0, 0, 0, 0, 0.2])  # same COM, 0.2 rad about z
    out = uniqueness._releases(robot, lengths, eq, np.array([True, False]),
                               np.random.default_rng(0), cfg, _FixedSettler(turned))
    assert out["n_release_at_lowest_position"] == 2
    assert out["n_release_at_lowest"] == 0 and out["release_max_com_distance_m"] == 0.0
    moved = eq.pose + np.array([2e-4, 0, 0, 0, 0, 0])  # 2 x match_tol away, same rotation
    out = uniqueness._releases(robot, lengths, eq, np.array([True, False]),
                               np.random.default_rng(0), cfg, _FixedSettler(moved))
    assert out["n_release_at_lowest_position"] == 0


def test_release_poses_fill_the_angle_range_on_both_sides():
    """random_poses_inside: angles uniform in [-limit, limit], every cable within its length."""
    robot = paper_robot()
    lengths = robot.ik(np.array([0.0, 0.05, 0.1, 0, 0, 0]))
    limit = 0.3
    poses = uniqueness.random_poses_inside(robot, lengths, 60, np.random.default_rng(2), limit)
    angles = poses[:, 3:]
    assert np.all(np.abs(angles) <= limit)
    assert (angles < -limit / 2).any(axis=0).all() and (angles > limit / 2).any(axis=0).all()
    assert abs(angles.mean()) < 0.1 * limit
    reach = np.linalg.norm(robot.cable_vectors(poses), axis=2)
    assert np.all(reach <= lengths + 1e-9)
