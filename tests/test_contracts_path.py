"""Contracts of cablefk.control.path stated in its docstrings and not pinned elsewhere.

Checks: the box of ``check_path`` is inclusive at its faces, checked per axis, and the
first point outside is the one reported; ``tolerance`` is honoured; a non-finite point is
refused; ``holding_tensions`` returns the residual relative to the weight (1 when nothing
holds); ``Helix.from_config`` defaults ``offset`` to zero and ``time_law`` to quintic; a
negative duration is refused; ``times`` refuses an infinite rate.
"""

from __future__ import annotations

import numpy as np
import pytest

from cablefk.control.path import Helix, PathOutsideWorkspace, check_path, holding_tensions

from .conftest import paper_robot, uneven_robot


def _held_points(robot):
    centre = robot.anchors.mean(axis=0) - [0.0, 0.0, 0.2]
    return np.array([centre, centre + [0.01, 0.0, 0.0], centre + [0.0, 0.01, -0.01]])


def test_points_on_the_box_faces_are_inside():
    robot = uneven_robot()
    pts = _held_points(robot)
    check_path(robot, [0.0, 1.0, 2.0], pts, box=[pts.min(axis=0), pts.max(axis=0)])


def test_the_first_point_outside_the_box_is_reported():
    robot = uneven_robot()
    pts = _held_points(robot)
    lo = pts[0] - 0.001  # only the first point is strictly inside on every axis
    hi = pts[0] + 0.001
    hi[2] = pts[:, 2].max()  # the z bound admits every point: the others fail on x or y
    with pytest.raises(PathOutsideWorkspace, match="box") as info:
        check_path(robot, [0.0, 1.0, 2.0], pts, box=[lo, hi])
    assert info.value.time == 1.0
    np.testing.assert_array_equal(info.value.point, pts[1])


def test_a_point_outside_on_one_axis_only_is_refused():
    robot = uneven_robot()
    pts = _held_points(robot)[:1]
    lo, hi = pts[0] - 0.01, pts[0] + 0.01
    hi[2] = pts[0, 2] - 1e-6  # only z is out
    with pytest.raises(PathOutsideWorkspace, match="box"):
        check_path(robot, [0.0], pts, box=[lo, hi])


def test_tolerance_is_honoured():
    robot = paper_robot()
    points = np.array([[0.5, 0.0, 0.0]])  # outside the footprint: partly held only
    _, residual = holding_tensions(robot, points[0])
    assert 1e-3 < residual < 1.0
    check_path(robot, [0.0], points, tolerance=residual * 1.01)
    with pytest.raises(PathOutsideWorkspace, match="tensions"):
        check_path(robot, [0.0], points, tolerance=residual * 0.99)


def test_a_non_finite_point_is_refused():
    robot = paper_robot()
    with pytest.raises(PathOutsideWorkspace, match="not a finite point") as info:
        check_path(robot, [0.0, 0.5], [[0.0, 0.0, 0.1], [np.nan, 0.0, 0.1]])
    assert info.value.time == 0.5


def test_residual_is_relative_to_the_weight():
    robot = uneven_robot()  # weight 1.1 * 9.80665 N, far from 1
    above = robot.anchors.mean(axis=0) + [0.0, 0.0, 0.5]  # every cable pulls down
    tension, residual = holding_tensions(robot, above)
    np.testing.assert_array_equal(tension, 0.0)
    assert residual == pytest.approx(1.0, rel=1e-12)


def test_from_config_defaults():
    h = Helix.from_config({"coefficient": 0.05, "t_start": 0.0, "t_end": 2.5, "duration": 20.0})
    assert h.offset == (0.0, 0.0, 0.0) and h.time_law == "quintic"


def test_negative_duration_and_infinite_rate_are_refused():
    with pytest.raises(ValueError, match="helix.duration"):
        Helix(duration=-1.0)
    with pytest.raises(ValueError, match="rate"):
        Helix().times(rate=float("inf"))
