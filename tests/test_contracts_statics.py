"""Contracts of cablefk.physics.statics' wrappers not pinned elsewhere.

- ``lowest_points(..., params=...)`` solves its ``eq5`` entry with those settings;
- ``socp_solver(robot, backend, params=...)`` is a solver with those settings (both
  back-ends), not the cached default one;
- ``lowest_point_point_mass`` and ``outer_ball_lowest_point`` pass ``tensions=False`` on
  (tensions NaN, the duals kept);
- ``validate_rest_poses(..., solver=...)`` uses that solver;
- a batch result's row carries its amortised share of the batch's wall time.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from cablefk.model.robot import rotation
from cablefk.physics import statics

from .conftest import paper_robot

POSE = np.array([0.01, -0.01, 0.08, 0.05, -0.04, 0.02])


def test_lowest_points_solves_eq5_with_the_given_params():
    """One SLSQP iteration cannot converge: eq. 5 then has no pose (NaN); with the default
    settings it has one. The other three entries do not depend on ``params``."""
    robot = paper_robot()
    lengths = robot.ik(POSE)
    starved = statics.StaticsParams(starts=1, maxiter=1)
    assert statics.lowest_equilibrium(robot, lengths, params=starved).status == "failed"
    points = statics.lowest_points(robot, lengths, POSE, params=starved)
    assert np.all(np.isnan(points["eq5"]))
    assert np.all(np.isfinite(points["socp"])) and np.all(np.isfinite(points["shells"]))
    np.testing.assert_array_equal(points["mujoco"], POSE[:3])
    default = statics.lowest_points(robot, lengths, POSE, params=statics.StaticsParams(starts=2))
    assert np.all(np.isfinite(default["eq5"]))


@pytest.mark.parametrize("backend", ["cvxpy", "clarabel"])
def test_socp_solver_with_params_uses_them(backend):
    """A taut tolerance of 1 m calls every cable taut; the default one does not."""
    robot = paper_robot()
    lengths = robot.ik(POSE)
    lengths[0] += 0.01  # cable 1 slack at this orientation
    R = rotation(POSE[3:])
    default = statics.socp_solver(robot, backend).solve(lengths, R)
    assert not default.taut.all()
    loose = statics.StaticsParams(taut_tol=1.0)
    solver = statics.socp_solver(robot, backend, params=loose)
    assert solver.params == loose
    assert solver.solve(lengths, R).taut.all()
    # ... and the cached default solver is not changed by it.
    assert not statics.socp_solver(robot, backend).solve(lengths, R).taut.all()


@pytest.mark.parametrize("which", ["point_mass", "outer_ball"])
def test_point_mass_wrappers_pass_tensions_on(which):
    robot = paper_robot()
    lengths = robot.ik(POSE)
    fn = (statics.lowest_point_point_mass if which == "point_mass"
          else statics.outer_ball_lowest_point)
    kw = {"backend": "clarabel"}
    full = fn(robot, lengths, tensions=True, **kw)
    bare = fn(robot, lengths, tensions=False, **kw)
    assert full.status == bare.status == "optimal"
    assert np.all(np.isfinite(full.tension)) and np.all(np.isnan(bare.tension))
    np.testing.assert_allclose(bare.dual_tension, full.dual_tension)
    np.testing.assert_allclose(bare.position, full.position)


def test_validate_rest_poses_uses_the_given_solver():
    robot = paper_robot()
    poses = np.array([POSE, POSE + [0.005, 0.0, 0.01, 0.0, 0.02, 0.0]])
    lengths = robot.ik(poses)
    lengths[:, 0] += 0.01  # cable 1 slack
    tensions = np.ones_like(lengths)
    loose = statics.ClarabelSOCP(robot, statics.StaticsParams(taut_tol=1.0))
    out = statics.validate_rest_poses(robot, lengths, poses, tensions, solver=loose)
    assert out["n_taut_socp"].tolist() == [4, 4]
    default = statics.validate_rest_poses(robot, lengths, poses, tensions)
    assert np.all(default["n_taut_socp"] < 4)


def test_a_batch_row_carries_its_share_of_the_wall_time():
    robot = paper_robot()
    lengths = robot.ik(np.array([POSE, POSE, POSE]))
    batch = statics.socp_solver(robot, "clarabel").solve_many(lengths, rotation(POSE[3:]))
    assert batch.seconds > 0
    for k in range(3):
        assert batch[k].seconds == pytest.approx(batch.seconds / 3, rel=1e-12)
    assert dataclasses.astuple(batch[1])[4] == "optimal"
