"""The four lowest points of Fig. 5 and the grid of points inside every shell."""

import numpy as np

from cablefk.physics import shells, sim, statics

from .conftest import paper_robot


def test_lowest_points_agree_and_the_shells_bound_them_from_below():
    robot = paper_robot()
    lengths = robot.ik(np.array([0.0, 0.02, 0.08, 0.0, 0.0, 0.0]))
    rest = sim.settle(robot, lengths)
    points = statics.lowest_points(robot, lengths, rest.pose,
                                   statics.StaticsParams(starts=4))
    assert sorted(points) == ["eq5", "mujoco", "shells", "socp"]
    assert np.linalg.norm(points["socp"] - points["mujoco"]) < 1e-4
    assert np.linalg.norm(points["eq5"] - points["mujoco"]) < 1e-3
    assert points["shells"][2] <= points["mujoco"][2] + 1e-9


def test_points_inside_lie_in_every_shell():
    robot = paper_robot()
    lengths = robot.ik(np.array([0.0, 0.0, 0.08, 0.0, 0.0, 0.0]))
    box = shells.intersection_box(robot, lengths, 24)
    inside = shells.points_inside(robot, lengths, box, 24)
    assert inside.ndim == 2 and inside.shape[1] == 3 and len(inside) > 0
    assert np.all(shells.shell_count(robot, lengths, inside) == robot.n_cables)
    assert np.all((inside >= box[0]) & (inside <= box[1]))
