"""Contracts of cablefk.learn.features stated in its docstrings and not pinned elsewhere.

Checks: ``trilateration+lengths`` is the position (3) first and then the lengths (n), the
same in ``__call__`` and ``one``; ``one`` of every feature set equals ``__call__``;
``lengths`` passes the lengths through; the packed constants have ``4 n + 10`` entries in
the documented order; ``zero_angle_position`` is the lowest of the two three-cable points.
"""

from __future__ import annotations

import numpy as np
import pytest

from cablefk.learn.features import FEATURE_SETS, Trilateration, make_features

from .conftest import three_cable_robot, uneven_robot


def _lengths(robot, c=(0.01, -0.02, 0.05)):
    return robot.ik(np.r_[c, 0.0, 0.0, 0.0])


def test_trilateration_plus_lengths_is_position_then_lengths():
    robot = uneven_robot()
    L = _lengths(robot)
    out = make_features(robot, "trilateration+lengths")(L)
    assert out.shape == (3 + robot.n_cables,)
    np.testing.assert_allclose(out[:3], Trilateration(robot)(L), atol=1e-12)
    np.testing.assert_array_equal(out[3:], L)


@pytest.mark.parametrize("kind", FEATURE_SETS)
def test_one_equals_call(kind):
    robot = three_cable_robot()  # a null space: the radius term counts
    L = _lengths(robot)
    fmap = make_features(robot, kind)
    np.testing.assert_allclose(fmap.one(L), fmap(L), atol=1e-12)


def test_lengths_feature_set_is_the_lengths():
    L = np.array([0.3, 0.31, 0.32, 0.33])
    np.testing.assert_array_equal(make_features(None, "lengths")(L), L)


def test_packed_layout():
    robot = uneven_robot()
    tri = Trilateration(robot)
    n = robot.n_cables
    packed = tri.packed()
    assert packed.shape == (4 * n + 10,)
    np.testing.assert_array_equal(packed[:3 * n].reshape(3, n), tri.A)
    np.testing.assert_array_equal(packed[3 * n:4 * n], np.full(n, 1.0 / n))
    np.testing.assert_array_equal(packed[4 * n:4 * n + 3], tri.c0)
    np.testing.assert_array_equal(packed[4 * n + 3:4 * n + 6], tri.dbar)
    assert packed[4 * n + 6] == tri.r0
    np.testing.assert_array_equal(packed[4 * n + 7:], tri.g)


def test_three_cables_give_the_lower_of_the_two_points():
    robot = three_cable_robot()
    c = np.array([0.02, 0.01, 0.1])
    L = _lengths(robot, c)
    d = robot.anchors - robot.attachments  # anchors seen by the COM at zero angles
    mirror = c.copy()
    mirror[2] = 2 * d[0, 2] - c[2]  # the anchors' plane is horizontal: the other point
    np.testing.assert_allclose(np.linalg.norm(mirror - d, axis=1), L, atol=1e-12)
    np.testing.assert_allclose(Trilateration(robot)(L), c, atol=1e-9)
