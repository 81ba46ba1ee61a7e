"""Contracts of cablefk.physics.shells not pinned elsewhere.

- ``shell_count``: a shell of eq. 6 is closed: a point exactly at the inner or the outer
  radius is inside it (``<=`` / ``>=``, not strict);
- ``vertical_slice`` passes ``taut`` on to ``shell_count`` and lays the counts out as
  ``count[j, k]`` = the point ``(x[k], y, z[j])``;
- ``intersection_box`` passes ``taut`` on (the outer balls may meet where the taut shells do
  not) and, with ``below_anchors``, keeps the box below the lowest anchor.
"""

from __future__ import annotations

import numpy as np
import pytest

from cablefk.model.robot import Robot
from cablefk.physics import shells

from .conftest import paper_robot, uneven_robot


def _one_cable_robot() -> Robot:
    # |b| = 0.25 exactly: inner radius 0.25, outer 0.75 for a 0.5 m cable (binary-exact).
    return Robot(anchors=[[0.0, 0.0, 1.0]], attachments=[[0.25, 0.0, 0.0]], mass=1.0,
                 inertia=[1.0, 1.0, 1.0])


def test_a_point_on_either_radius_of_a_shell_is_inside_it():
    robot = _one_cable_robot()
    on_outer, on_inner = [0.0, 0.0, 0.25], [0.0, 0.0, 0.75]  # 0.75 and 0.25 below the anchor
    assert shells.shell_count(robot, [0.5], on_outer) == 1
    assert shells.shell_count(robot, [0.5], on_inner) == 1
    assert shells.shell_count(robot, [0.5], on_inner, taut=False) == 1
    just_out = [0.0, 0.0, 0.25 - 1e-9]
    just_in_hole = [0.0, 0.0, 0.75 + 1e-9]
    assert shells.shell_count(robot, [0.5], just_out) == 0
    assert shells.shell_count(robot, [0.5], just_in_hole) == 0
    assert shells.shell_count(robot, [0.5], just_in_hole, taut=False) == 1


def test_vertical_slice_passes_taut_on_and_indexes_z_then_x():
    robot = paper_robot()
    lengths = np.full(4, 0.3)
    y = 0.01
    for taut in (True, False):
        x, z, count = shells.vertical_slice(robot, lengths, y, (-0.25, 0.25), (-0.1, 0.3),
                                            points=9, taut=taut)
        for j in (0, 4, 8):
            for k in (1, 5, 7):
                want = shells.shell_count(robot, lengths, [x[k], y, z[j]], taut=taut)
                assert count[j, k] == want, (taut, j, k)
    # The two modes differ somewhere on this slice (near the anchors: balls, not shells).
    _, _, taut_counts = shells.vertical_slice(robot, lengths, y, (-0.25, 0.25), (-0.1, 0.3),
                                              points=9)
    _, _, ball_counts = shells.vertical_slice(robot, lengths, y, (-0.25, 0.25), (-0.1, 0.3),
                                              points=9, taut=False)
    assert np.any(ball_counts > taut_counts)


def test_intersection_box_passes_taut_on():
    """One cable far longer than the others: its taut shell (inner radius ``L - |b|``)
    misses the others' shells, but the outer balls still meet (that cable slack)."""
    robot = paper_robot()
    lengths = robot.ik(np.array([0.0, 0.0, 0.08, 0.0, 0.0, 0.0]))
    lengths[0] += 0.4
    assert shells.intersection_box(robot, lengths, 24, taut=True) is None
    box = shells.intersection_box(robot, lengths, 24, taut=False)
    assert box is not None and np.all(box[0] <= box[1])


@pytest.mark.parametrize("robot, length", [(paper_robot(), 0.45), (uneven_robot(), 0.35)],
                         ids=["paper", "uneven anchors"])
def test_intersection_box_below_anchors_stays_below_the_lowest_anchor(robot, length):
    """Long cables: the balls reach well above the anchors. On the uneven robot (anchors at
    0.28-0.36 m) the lowest and the highest anchor differ: the box stops at the lowest."""
    lengths = np.full(robot.n_cables, length)
    low = shells.intersection_box(robot, lengths, 24, taut=False, below_anchors=True)
    both = shells.intersection_box(robot, lengths, 24, taut=False, below_anchors=False)
    top = robot.anchors[:, 2].min()
    assert low[1][2] <= top
    assert both[1][2] > top + 0.05
