"""Contracts of the eq. 5 program (cablefk.physics.statics.lowest_equilibrium) that
mutation testing found unpinned (docs/mutation.md)."""

from __future__ import annotations

import numpy as np
import pytest

from cablefk.physics import statics

from .conftest import paper_robot

LEVEL = np.array([0.02, -0.01, 0.12, 0.0, 0.0, 0.0])


def test_angle_limit_of_exactly_pi_is_allowed_and_zero_refused():
    robot = paper_robot()
    lengths = robot.ik(LEVEL)
    free = statics.lowest_equilibrium(robot, lengths, starts=3, seed=0)
    at_pi = statics.lowest_equilibrium(robot, lengths, starts=3, seed=0, angle_limit=np.pi)
    np.testing.assert_allclose(at_pi.pose, free.pose, atol=1e-6)
    with pytest.raises(ValueError, match=r"angle_limit: expected a bound in \(0, pi\] rad"):
        statics.lowest_equilibrium(robot, lengths, angle_limit=0.0)


def test_a_loose_angle_bound_changes_nothing():
    """A bound the free optimum does not reach must leave it where it is (both signs)."""
    robot = paper_robot()
    for pose in (LEVEL, LEVEL + [0, 0, 0, 0.1, -0.1, 0.05], LEVEL + [0, 0, 0, -0.1, 0.1, -0.05]):
        lengths = robot.ik(pose)
        free = statics.lowest_equilibrium(robot, lengths, starts=3, seed=0)
        loose = statics.lowest_equilibrium(robot, lengths, starts=3, seed=0, angle_limit=1.0)
        assert np.abs(free.pose[3:]).max() < 0.9
        np.testing.assert_allclose(loose.pose, free.pose, atol=1e-6)


def test_wrong_length_count_is_named_with_the_expected_shape():
    """One sample at a time: a batch of lengths is refused with the shape it should have."""
    with pytest.raises(ValueError, match=r"^lengths: expected shape \(4,\), got \(2, 4\)$"):
        statics.lowest_equilibrium(paper_robot(), [[0.3] * 4] * 2)


@pytest.mark.parametrize("name", ["paper", "three_cable", "uneven"])
def test_wrench_residual_is_the_norm_of_its_documented_wrench(name):
    """wrench_residual's docstring, written out: the norm of sum_i T_i [u_i; (R b_i) x u_i]
    minus the weight, moments about the COM; random poses and tensions of each robot."""
    from cablefk.model.robot import rotation

    from .conftest import ROBOTS

    robot = ROBOTS[name]()
    rng = np.random.default_rng(4)
    for _ in range(20):
        pose = np.r_[rng.uniform(-0.05, 0.05, 2), rng.uniform(0.0, 0.1), rng.uniform(-0.4, 0.4, 3)]
        tension = rng.uniform(0.0, 3.0, robot.n_cables)
        R = rotation(pose[3:])
        force, moment = np.zeros(3), np.zeros(3)
        for a, b, t in zip(robot.anchors, robot.attachments, tension, strict=True):
            arm = R @ b
            u = (a - pose[:3] - arm) / np.linalg.norm(a - pose[:3] - arm)
            force += t * u
            moment += t * np.cross(arm, u)
        force[2] -= robot.weight
        expected = np.sqrt(force @ force + moment @ moment)
        assert statics.wrench_residual(robot, pose, tension) == pytest.approx(expected, rel=1e-12)


# ------------------------------------------------ round 4 (fresh planted bugs, 2026-12-22)
@pytest.mark.parametrize("reflection", [np.diag([1.0, 1.0, -1.0]),
                                        np.array([[0.0, 1, 0], [1, 0, 0], [0, 0, 1]])])
def test_a_reflection_is_not_a_rotation(reflection):
    """An orthogonal matrix with determinant -1 mirrors the end-effector: refused, as any
    matrix that is not a rotation is."""
    robot = paper_robot()
    with pytest.raises(ValueError, match=r"R: not a rotation matrix"):
        statics.lowest_point_fixed_orientation(robot, np.full(robot.n_cables, 1.2),
                                               reflection, backend="clarabel")


def test_rest_pose_tension_error_is_the_largest_per_cable_difference():
    """``validate_rest_poses``: ``tension_error_n`` is the largest per-cable difference, so
    one cable 0.5 N off gives 0.5 N (not spread over the cables)."""
    robot = paper_robot()
    lengths = np.full(robot.n_cables, 1.0)
    eq = statics.lowest_equilibrium(robot, lengths, starts=4, seed=0)
    sim = eq.tension.copy()
    sim[int(np.argmax(sim))] += 0.5
    out = statics.validate_rest_poses(robot, lengths[None], eq.pose[None], sim[None],
                                      solver=statics.socp_solver(robot, "clarabel"))
    assert out["tension_error_n"][0] == pytest.approx(0.5, abs=1e-3)
    assert out["position_error_m"][0] < 1e-6


@pytest.mark.parametrize("start_angle, angle_bound, lim", [
    (np.pi / 4, 0.1, 0.1),     # the bound is tighter: starts within it
    (0.3, 1.0, 0.3),           # the start range is tighter
    (0.3, None, 0.3)])         # unbounded
def test_start_angles_lie_within_the_start_range_and_the_angle_bound(start_angle, angle_bound,
                                                                      lim):
    robot = paper_robot()
    lengths = robot.ik(np.array([0.01, -0.02, 0.08, 0.0, 0.0, 0.0]))
    params = statics.StaticsParams(start_angle=start_angle, angle_bound=angle_bound)
    poses = statics._start_poses(robot, lengths, 64, np.random.default_rng(0), params,
                                 np.zeros(3))
    assert poses.shape == (64, 6) and np.array_equal(poses[0, 3:], np.zeros(3))
    angles = np.abs(poses[1:, 3:])
    assert angles.max() <= lim
    assert angles.max() > 0.8 * lim  # the range is used, not a narrower one


@pytest.mark.parametrize("maxiter", [1, 15, 100])
def test_a_run_stopped_by_its_iteration_limit_is_not_a_converged_start(monkeypatch, maxiter):
    """``n_converged`` counts the starts that ended in a feasible local minimum: an SLSQP run
    that stopped at ``maxiter`` is not one, even where its last point is feasible (a deep
    pose, 30 cm below the anchors' plane, whose SLSQP runs need more than 15 iterations)."""
    runs = []
    real = statics.minimize

    def recording(*args, **kwargs):
        res = real(*args, **kwargs)
        runs.append(bool(res.success))
        return res

    monkeypatch.setattr(statics, "minimize", recording)
    robot = paper_robot()
    lengths = robot.ik(np.array([[0.02, -0.01, -0.3, 0.05, -0.03, 0.02]]))[0]
    eq = statics.lowest_equilibrium(robot, lengths, starts=8, seed=0,
                                    params=statics.StaticsParams(maxiter=maxiter))
    assert len(runs) >= 8
    assert eq.n_converged <= sum(runs)
    assert (eq.status == "optimal") == (eq.n_converged > 0)
    if maxiter == 100:
        assert eq.n_converged > 0  # not vacuous: with iterations enough, starts converge
