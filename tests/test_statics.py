"""Equilibrium solvers: fixed-orientation SOCP (cvxpy and direct Clarabel) and eq. 5 by SLSQP.

Oracles: a point mass at its IK lengths, one cable (the COM hangs at L + |b| below the
anchor), a symmetric robot, infeasible lengths, the wrench balance, and the independent
reference equilibria (tests/data/reference_equilibria.csv, copied from the paper folder).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cablefk.model.robot import Robot, rotation
from cablefk.physics import statics

from .conftest import fast_tier_runs, paper_robot, three_cable_robot, uneven_robot

DATA = Path(__file__).parent / "data"
BACKENDS = ["cvxpy", "clarabel"]


def reference() -> pd.DataFrame:
    return pd.read_csv(DATA / "reference_equilibria.csv")


def one_cable_robot(b=(0.01, -0.02, 0.015)) -> Robot:
    return Robot(anchors=[[0.1, -0.2, 0.5]], attachments=[list(b)], mass=0.3,
                 inertia=[1e-3, 1e-3, 1e-3])


def symmetric_robot() -> Robot:
    """Square anchors and a square attachment frame 10 mm above the COM (stable level)."""
    s = np.array([[-1, 1], [1, 1], [1, -1], [-1, -1]], dtype=float)
    return Robot(anchors=np.c_[0.2 * s, np.full(4, 0.5)],
                 attachments=np.c_[0.02 * s, np.full(4, 0.01)], mass=0.5,
                 inertia=[2e-3, 2e-3, 3e-3])


# ------------------------------------------------------------------------- SOCP
PAPER = paper_robot()  # one instance: the compiled SOCPs are cached per robot


@pytest.mark.parametrize("backend", BACKENDS)
@settings(max_examples=20, deadline=None)
@given(x=st.floats(-0.1, 0.1), y=st.floats(-0.2, 0.2), z=st.floats(-0.1, 0.2))
def test_point_mass_ik_lengths_return_commanded_position(backend, x, y, z):
    robot = PAPER
    c = np.array([x, y, z])
    lengths = np.linalg.norm(c - robot.anchors, axis=1)
    res = statics.lowest_point_point_mass(robot, lengths, backend=backend)
    assert res.status == "optimal"
    np.testing.assert_allclose(res.position, c, atol=1e-7)
    assert res.taut.all()


@pytest.mark.parametrize("backend", BACKENDS)
def test_socp_at_reference_orientation_gives_reference_position(backend):
    ref = reference()
    robot = paper_robot()
    lengths = ref[["l1", "l2", "l3", "l4"]].to_numpy()
    pose = ref[["x", "y", "z", "alpha", "beta", "gamma"]].to_numpy()
    res = statics.socp_solver(robot, backend).solve_many(lengths, rotation(pose[:, 3:]))
    assert (res.status == "optimal").all()
    np.testing.assert_allclose(res.position, pose[:, :3], atol=2e-7)


@pytest.mark.parametrize("backend", BACKENDS)
def test_one_cable_socp_hangs_straight_below_the_ball_centre(backend):
    robot = one_cable_robot()
    rot = rotation([0.3, -0.2, 0.5])
    res = statics.lowest_point_fixed_orientation(robot, [0.25], rot, backend=backend)
    expected = robot.anchors[0] - rot @ robot.attachments[0] - [0.0, 0.0, 0.25]
    np.testing.assert_allclose(res.position, expected, atol=1e-8)
    np.testing.assert_allclose(res.tension, [robot.weight], rtol=1e-6)
    np.testing.assert_allclose(res.dual_tension, [robot.weight], rtol=1e-6)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("make", [paper_robot, three_cable_robot, uneven_robot])
def test_socp_duals_balance_the_weight(backend, make):
    robot = make()
    rng = np.random.default_rng(3)
    poses = np.c_[rng.uniform(-0.04, 0.04, (6, 2)), rng.uniform(0.0, 0.12, 6),
                  rng.uniform(-0.3, 0.3, (6, 3))]
    res = statics.socp_solver(robot, backend).solve_many(robot.ik(poses), rotation(poses[:, 3:]))
    assert (res.status == "optimal").all()
    for k in range(len(poses)):
        d = robot.anchors - res.position[k] - robot.attachments @ rotation(poses[k, 3:]).T
        u = d / np.linalg.norm(d, axis=1, keepdims=True)
        for tension in (res.dual_tension[k], res.tension[k]):
            np.testing.assert_allclose(tension @ u, [0, 0, robot.weight], atol=1e-5)
        assert np.all(res.tension[k][~res.taut[k]] == 0)


@pytest.mark.parametrize("backend", BACKENDS)
def test_infeasible_lengths_return_infeasible_status(backend):
    robot = paper_robot()
    short = np.full(4, 0.05)  # the anchors are >= 0.26 m apart: the balls cannot meet
    res = statics.lowest_point_fixed_orientation(robot, short, np.eye(3), backend=backend)
    assert res.status == "infeasible"
    assert np.isnan(res.position).all() and np.isnan(res.tension).all()
    assert statics.lowest_point_point_mass(robot, short, backend=backend).status == "infeasible"


def test_batch_with_one_infeasible_sample_keeps_the_others():
    robot = paper_robot()
    poses = np.array([[0.0, 0.0, 0.1, 0.0, 0.0, 0.0], [0.02, -0.03, 0.05, 0.1, 0.0, 0.0],
                      [0.01, 0.01, 0.08, 0.0, 0.2, 0.0]])
    lengths = robot.ik(poses)
    lengths[1] = 0.05
    solver = statics.FixedOrientationSOCP(robot, batch_size=3)
    res = solver.solve_many(lengths, rotation(poses[:, 3:]))
    assert list(res.status) == ["optimal", "infeasible", "optimal"]
    np.testing.assert_allclose(res.position[[0, 2]], poses[[0, 2], :3], atol=1e-7)


def test_cvxpy_batches_and_direct_clarabel_agree():
    robot = uneven_robot()
    rng = np.random.default_rng(5)
    poses = np.c_[rng.uniform(-0.05, 0.05, (10, 2)), rng.uniform(0.0, 0.1, 10),
                  rng.uniform(-0.4, 0.4, (10, 3))]
    lengths = robot.ik(poses) + rng.uniform(0, 0.01, (10, 4))  # some cables go slack
    rot = rotation(rng.uniform(-0.4, 0.4, (10, 3)))
    a = statics.FixedOrientationSOCP(robot, batch_size=4).solve_many(lengths, rot)
    b = statics.ClarabelSOCP(robot).solve_many(lengths, rot)
    c = [statics.FixedOrientationSOCP(robot, batch_size=1).solve(lengths[k], rot[k])
         for k in range(10)]
    # Interior-point accuracy in the flat (horizontal) directions ~ sqrt(gap): 1e-12 -> < 1 um.
    np.testing.assert_allclose(a.position, b.position, atol=1e-6)
    np.testing.assert_allclose(a.position, [r.position for r in c], atol=1e-6)
    np.testing.assert_array_equal(a.taut, b.taut)
    np.testing.assert_allclose(a.tension, b.tension, atol=1e-5)


@settings(max_examples=20, deadline=None)
@given(shift=st.tuples(*[st.floats(-1.0, 1.0)] * 3))
def test_socp_translates_with_the_anchors(shift):
    robot = three_cable_robot()
    moved = robot.replace(anchors=robot.anchors + np.array(shift))
    lengths, rot = [0.45, 0.42, 0.47], rotation([0.1, -0.2, 0.3])
    a = statics.lowest_point_fixed_orientation(robot, lengths, rot, backend="clarabel")
    b = statics.lowest_point_fixed_orientation(moved, lengths, rot, backend="clarabel")
    np.testing.assert_allclose(b.position, a.position + np.array(shift), atol=1e-7)


@pytest.mark.parametrize(("lengths", "rot", "match"), [
    ([0.3, 0.3, 0.3], np.eye(3), "lengths"),
    ([0.3, 0.3, -0.3, 0.3], np.eye(3), "lengths"),
    ([0.3, np.nan, 0.3, 0.3], np.eye(3), "lengths"),
    ([0.3] * 4, 2 * np.eye(3), "R"),
    ([0.3] * 4, np.eye(2), "R"),
])
def test_socp_bad_input_names_the_argument(lengths, rot, match):
    with pytest.raises(ValueError, match=match):
        statics.lowest_point_fixed_orientation(paper_robot(), lengths, rot)


# ------------------------------------------------------------------------- eq. 5
def test_lowest_equilibrium_matches_reference_equilibria():
    ref = reference().iloc[::3]
    robot = paper_robot()
    for _, row in ref.iterrows():
        res = statics.lowest_equilibrium(robot, row[["l1", "l2", "l3", "l4"]].to_numpy(float),
                                         starts=6, seed=1)
        expected = row[["x", "y", "z", "alpha", "beta", "gamma"]].to_numpy(float)
        assert res.status == "optimal"
        np.testing.assert_allclose(res.pose[:3], expected[:3], atol=1e-6)
        np.testing.assert_allclose(res.pose[3:], expected[3:], atol=1e-5)
        assert res.taut.sum() == row["n_taut"]


def test_one_cable_equilibrium_hangs_at_length_plus_arm_below_the_anchor():
    robot = one_cable_robot()
    res = statics.lowest_equilibrium(robot, [0.3], starts=5, seed=2)
    arm = np.linalg.norm(robot.attachments[0])
    np.testing.assert_allclose(res.pose[:3], robot.anchors[0] - [0, 0, 0.3 + arm], atol=1e-6)
    np.testing.assert_allclose(res.tension, [robot.weight], rtol=1e-5)
    # Turning about the vertical leaves every point in place: one minimum, not a continuum.
    assert res.n_local_minima == 1 and res.taut.all()


def test_symmetric_robot_symmetric_lengths_level_pose_equal_tensions():
    robot = symmetric_robot()
    length = 0.4
    res = statics.lowest_equilibrium(robot, np.full(4, length), starts=8, seed=0)
    horizontal = np.hypot(0.18, 0.18)
    z = 0.5 - 0.01 - np.sqrt(length**2 - horizontal**2)
    np.testing.assert_allclose(res.pose, [0, 0, z, 0, 0, 0], atol=1e-6)
    cos_theta = np.sqrt(length**2 - horizontal**2) / length
    np.testing.assert_allclose(res.tension, robot.weight / (4 * cos_theta), rtol=1e-4)
    assert res.unique_lowest and res.n_local_minima == 1


def test_point_mass_equilibrium_same_from_any_start():
    robot = statics.point_mass(paper_robot())
    c = np.array([0.03, -0.05, 0.09])
    lengths = np.linalg.norm(c - robot.anchors, axis=1)
    rng = np.random.default_rng(0)
    v0 = np.c_[rng.uniform(-0.1, 0.1, (6, 2)), rng.uniform(-0.2, 0.2, 6),
               rng.uniform(-1, 1, (6, 3))]
    res = statics.lowest_equilibrium(robot, lengths, starts=v0)
    np.testing.assert_allclose(res.pose[:3], c, atol=1e-7)
    assert res.n_converged == 6 and res.n_local_minima == 1


@pytest.mark.parametrize("make", fast_tier_runs(uneven_robot,
                                                [paper_robot, three_cable_robot, uneven_robot]))
@settings(max_examples=6, deadline=None)
@given(pose=st.tuples(st.floats(-0.05, 0.05), st.floats(-0.05, 0.05), st.floats(0.0, 0.12),
                      *[st.floats(-0.5, 0.5)] * 3))
def test_equilibrium_is_feasible_no_higher_than_a_known_pose_and_balanced(make, pose):
    robot = make()
    lengths = robot.ik(np.array(pose))
    res = statics.lowest_equilibrium(robot, lengths, starts=6, seed=0)
    assert res.status == "optimal"
    assert np.all(robot.ik(res.pose) <= lengths + 1e-8)
    assert res.pose[2] <= pose[2] + 1e-9
    assert res.residual < 1e-5 * robot.weight + 1e-6
    assert np.all(res.tension[~res.taut] < 1e-6)


def test_angle_limit_bounds_the_angles():
    ref = reference()
    row = ref.loc[ref["beta"].abs().idxmax()]  # |beta| = 0.80 rad at the free equilibrium
    lengths = row[["l1", "l2", "l3", "l4"]].to_numpy(float)
    res = statics.lowest_equilibrium(paper_robot(), lengths, starts=4, seed=0,
                                     angle_limit=np.pi / 4)
    assert np.abs(res.pose[3:]).max() <= np.pi / 4 + 1e-9
    assert res.pose[2] > row["z"]  # the bound makes the optimum higher than the free one


def test_infeasible_lengths_equilibrium_status():
    res = statics.lowest_equilibrium(paper_robot(), np.full(4, 0.05), starts=3)
    assert res.status == "infeasible" and np.isnan(res.pose).all() and res.n_local_minima == 0


def test_seeded_starts_are_reproducible():
    lengths = reference().loc[0, ["l1", "l2", "l3", "l4"]].to_numpy(float)
    a = statics.lowest_equilibrium(paper_robot(), lengths, starts=4, seed=7)
    b = statics.lowest_equilibrium(paper_robot(), lengths, starts=4, seed=7)
    np.testing.assert_array_equal(a.pose, b.pose)
    np.testing.assert_array_equal(a.minima, b.minima)


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"lengths": [0.3, 0.3]}, "lengths"),
    ({"starts": 0}, "starts"),
    ({"starts": np.zeros((2, 5))}, "starts"),
    ({"angle_limit": -1.0}, "angle_limit"),
])
def test_equilibrium_bad_input_names_the_argument(kwargs, match):
    args = {"lengths": [0.3] * 4} | kwargs
    with pytest.raises(ValueError, match=match):
        statics.lowest_equilibrium(paper_robot(), **args)


def test_params_from_config_reads_degrees_and_rejects_bad_values():
    section = {"starts": 5, "start_angle_deg": 30, "angle_bound_deg": 45, "slsqp_ftol": 1e-12,
               "slsqp_maxiter": 100, "feasibility_tol_m": 1e-9, "taut_tol_m": 1e-6,
               "minima_tol_m": 1e-4, "minima_height_tol_m": 1e-7,
               "clarabel": {"tol_gap_abs": 1e-10}, "socp_batch_size": 8}
    params = statics.StaticsParams.from_config(section)
    assert params.angle_bound == pytest.approx(np.pi / 4)
    assert params.start_angle == pytest.approx(np.pi / 6)
    with pytest.raises(ValueError, match="starts"):
        statics.StaticsParams.from_config(section | {"starts": 0})
    with pytest.raises(ValueError, match="unknown keys"):
        statics.StaticsParams.from_config(section | {"strats": 3})
    partial = statics.StaticsParams.from_config({"taut_tol_m": 1e-5})
    assert partial.taut_tol == 1e-5 and partial.starts == statics.StaticsParams().starts


# ------------------------------------------------------------------------- vs MuJoCo
@pytest.mark.parametrize(("make", "sim_params"), [
    (uneven_robot, {}),
    # The 3-cable robot's small inertia needs a gentler fictitious-mass factor than the
    # default (400): with it the settler hits max_steps (reported to the SIM developer).
    (three_cable_robot, {"relaxation_speedup": 40.0}),
    (paper_robot, {}),
])
def test_lowest_equilibrium_agrees_with_mujoco_settling(make, sim_params):
    from cablefk.physics import sim
    robot = make()
    rng = np.random.default_rng(11)
    poses = np.c_[rng.uniform(-0.05, 0.05, (4, 2)), rng.uniform(0.0, 0.12, 4),
                  rng.uniform(-0.3, 0.3, (4, 3))]
    lengths = robot.ik(poses)
    settled = sim.settle_many(robot, lengths, continuation=False,
                              params=sim.SimParams(**sim_params))
    assert settled.converged.all()
    for k in range(len(poses)):
        res = statics.lowest_equilibrium(robot, lengths[k], starts=6, seed=k)
        assert statics.pose_distance(robot, res.pose, settled.pose[k]) < 1e-6
        np.testing.assert_allclose(res.tension, settled.tension[k], atol=1e-4 * robot.weight)
        np.testing.assert_array_equal(res.taut, settled.taut[k])


# ------------------------------------------------------------------------- validation
def test_validate_rest_poses_finds_agreement_and_flags_a_wrong_pose():
    robot = uneven_robot()
    ref_lengths = robot.ik(np.array([[0.01, 0.02, 0.08, 0.1, 0.0, 0.0],
                                     [-0.03, 0.01, 0.05, 0.0, 0.2, 0.1]]))
    eqs = [statics.lowest_equilibrium(robot, lengths, starts=4, seed=0)
           for lengths in ref_lengths]
    poses = np.array([e.pose for e in eqs])
    tensions = np.array([e.tension for e in eqs])
    res = statics.validate_rest_poses(robot, ref_lengths, poses, tensions)
    assert np.all(res["position_error_m"] < 1e-7)
    assert np.all(res["tension_error_n"] < 1e-5)
    wrong = poses.copy()
    wrong[1, 2] += 1e-3  # a rest pose 1 mm too high is not the lowest point
    res = statics.validate_rest_poses(robot, ref_lengths, wrong, tensions)
    assert res["position_error_m"][1] == pytest.approx(1e-3, rel=1e-3)
    with pytest.raises(ValueError, match="poses"):
        statics.validate_rest_poses(robot, ref_lengths, np.full((2, 6), np.nan), tensions)


@given(st.integers(1, 8), st.integers(0, 2**32 - 1), st.floats(1e-6, 1e3))
@settings(max_examples=50, deadline=None)
def test_eq5_constraint_jacobian_helpers_equal_numpys_to_the_bit(n, seed, scale):
    """SLSQP's constraint callbacks use their own row-wise cross product and norm (for speed):
    they must give numpy's results exactly, so no equilibrium moves by a bit."""
    rng = np.random.default_rng(seed)
    a, b = rng.normal(size=(n, 3)) * scale, rng.normal(size=(n, 3))
    assert np.array_equal(statics._cross_rows(a, b), np.cross(a, b))
    robot, pose = paper_robot(), np.r_[rng.normal(0, 0.05, 3), rng.uniform(-0.5, 0.5, 3)]
    problem = statics._Eq5(robot, robot.ik(pose) + 1e-3)
    rb = robot.attachments @ rotation(pose[3:]).T
    d = pose[:3] + rb - robot.anchors
    u = d / np.linalg.norm(d, axis=1)[:, None]
    assert np.array_equal(problem.fun(pose), robot.ik(pose) + 1e-3 - np.linalg.norm(d, axis=1))
    assert np.array_equal(problem.jac(pose), -np.hstack(
        [u, np.cross(rb, u) @ statics.euler_rate_matrix(pose[3:])]))
