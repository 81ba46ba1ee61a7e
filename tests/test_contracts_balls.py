"""Contracts of cablefk.physics.balls not pinned elsewhere.

- ``default_start``: ``(poses, has_start, possible)``: a start pose at zero angles where the
  zero-angle balls meet (a NaN row otherwise), and ``possible`` from the outer balls of eq. 6
  (``L_i + |b_i|``), which can meet where the zero-angle balls do not;
- ``no_pose_fits``: its budgets. The proof is abandoned *past* ``max_cells`` cubes (a budget
  of exactly the cubes the proof needs still proves it) and *below* a half-diagonal of
  ``min_radius`` (a cube of exactly that size is still tested).
"""

from __future__ import annotations

import numpy as np
import pytest

from cablefk.physics import balls

from .conftest import paper_robot


def test_default_start_gives_level_starts_and_flags_each_case():
    robot = paper_robot()
    good = robot.ik(np.array([0.01, -0.02, 0.08, 0.0, 0.0, 0.0]))
    arm = np.linalg.norm(robot.attachments, axis=1)
    # Zero-angle balls miss (radius L_i about a_i - b_i) but the outer balls (L_i + |b_i|)
    # meet: find the scale between "outer balls just meet" and "zero-angle balls just meet".
    scales = np.linspace(0.2, 1.0, 801)
    _, has = balls.lowest_point_in_balls(robot.anchors - robot.attachments,
                                         scales[:, None] * good)
    _, outer = balls.lowest_point_in_balls(robot.anchors, scales[:, None] * good + arm)
    between = scales[outer & ~has]
    assert between.size, "no length scale separates the two tests on this robot"
    middle = between[len(between) // 2] * good
    hopeless = 0.05 * good
    poses, has_start, possible = balls.default_start(robot, np.vstack([good, middle, hopeless]))
    assert has_start.tolist() == [True, False, False]
    assert possible.tolist() == [True, True, False]
    np.testing.assert_array_equal(poses[0, 3:], 0.0)
    lowest, _ = balls.lowest_point_in_balls(robot.anchors - robot.attachments, good)
    np.testing.assert_allclose(poses[0, :3], lowest, atol=1e-12)
    assert np.all(np.isnan(poses[1:]))
    # One length set gives one row.
    one, has_one, possible_one = balls.default_start(robot, good)
    assert one.shape == (1, 6) and has_one.tolist() == [True] and possible_one.tolist() == [True]


def _cells_tested(robot, lengths, monkeypatch) -> int:
    """Cubes the proof tests (counted on the ball test it runs per cube)."""
    seen = []
    real = balls.lowest_point_in_balls

    def counting(centres, radii):
        seen.append(np.asarray(centres).shape[0])
        return real(centres, radii)

    monkeypatch.setattr(balls, "lowest_point_in_balls", counting)
    assert balls.no_pose_fits(robot, lengths)[0]
    monkeypatch.setattr(balls, "lowest_point_in_balls", real)
    return sum(seen)


# 0.05: the outer balls miss (one layer of cubes proves it); 0.82: they meet, and the
# proof needs cubes split a few times (a few thousand).
@pytest.mark.parametrize("scale", [0.05, 0.82])
def test_no_pose_fits_cell_budget_is_inclusive(scale, monkeypatch):
    """A budget of exactly the cubes the proof tests still proves it; one fewer gives up."""
    robot = paper_robot()
    lengths = scale * robot.ik(np.array([0.0, 0.0, 0.08, 0.0, 0.0, 0.0]))
    need = _cells_tested(robot, lengths, monkeypatch)
    assert balls.no_pose_fits(robot, lengths, max_cells=need)[0]
    assert not balls.no_pose_fits(robot, lengths, max_cells=need - 1)[0]


def test_no_pose_fits_min_radius_is_inclusive():
    """Lengths whose outer balls already miss are proved by the first layer of cubes
    (half-diagonal ``pi / 6 * sqrt 3``): a ``min_radius`` of exactly that still proves, a
    larger one gives up."""
    robot = paper_robot()
    lengths = 0.05 * robot.ik(np.array([0.0, 0.0, 0.08, 0.0, 0.0, 0.0]))
    first = (2 * np.pi / 6) / 2 * np.sqrt(3.0)
    assert balls.no_pose_fits(robot, lengths, min_radius=first)[0]
    assert not balls.no_pose_fits(robot, lengths, min_radius=np.nextafter(first, 4.0))[0]
