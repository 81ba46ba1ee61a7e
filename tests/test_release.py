"""Releases at fixed lengths (Fig. 6): feasible release poses, a release that comes to rest."""

import mujoco
import numpy as np
import pytest

from cablefk.physics import release, sim

from .conftest import paper_robot

CFG = {"release_offset": 0.02, "release_angle_deg": 15.0, "releases": 3}


def setup():
    robot = paper_robot()
    lengths = robot.ik(np.array([0.01, -0.02, 0.08, 0.0, 0.0, 0.0]))
    return robot, lengths, sim.settle(robot, lengths)


def test_release_poses_keep_every_cable_within_its_length():
    robot, lengths, rest = setup()
    poses = release.release_poses(robot, lengths, rest.pose, CFG, np.random.default_rng(0))
    assert poses.shape == (3, 6)
    assert np.all(robot.ik(poses) <= lengths)
    assert np.all(np.abs(poses[:, :3] - rest.pose[:3]) <= CFG["release_offset"])


def test_infeasible_release_settings_are_refused():
    robot, lengths, rest = setup()
    with pytest.raises(ValueError, match="release_offset"):
        release.release_poses(robot, lengths - 0.05, rest.pose, CFG, np.random.default_rng(0),
                              tries=50)


def test_a_release_loses_potential_energy_towards_the_rest_pose():
    robot, lengths, rest = setup()
    model = release.physical_model(robot, sim.SimParams(), lengths)
    assert np.allclose(model.tendon_range[:, 1], lengths)
    pose = release.release_poses(robot, lengths, rest.pose, CFG, np.random.default_rng(1))[0]
    t, com, pe = release.simulate_release(model, mujoco.MjData(model), robot, pose, 1.0)
    assert t[0] == 0.0 and t[-1] == pytest.approx(1.0, abs=0.01) and com.shape == (len(t), 3)
    assert pe[-1] < pe[0]
    assert np.linalg.norm(com[-1] - rest.pose[:3]) < np.linalg.norm(com[0] - rest.pose[:3])
