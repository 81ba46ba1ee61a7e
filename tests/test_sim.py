"""cablefk.physics.sim: the MuJoCo model, settling to the lowest equilibrium, bad input."""

from __future__ import annotations

import dataclasses
import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize

from cablefk.model.robot import Robot, rotation
from cablefk.physics import sim

from .conftest import ROBOTS, ROBOTS_FAST_UNEVEN, paper_robot, three_cable_robot, uneven_robot

POS_TOL = 5e-5  # m: the goal, 0.05 mm
ANG_TOL = np.radians(0.05)  # rad: the goal, 0.05 deg
REFERENCE = Path(__file__).parent / "data" / "reference_equilibria.csv"


def eq5_slsqp(robot: Robot, lengths: np.ndarray, starts: np.ndarray) -> np.ndarray:
    """Independent oracle: eq. 5 by SLSQP from several starts, the lowest local optimum."""
    best = None
    for x0 in starts:
        res = minimize(lambda q: q[2], x0, jac=lambda q: np.r_[0.0, 0, 1, 0, 0, 0],
                       method="SLSQP", options={"ftol": 1e-14, "maxiter": 500},
                       constraints=[{"type": "ineq", "fun": lambda q: lengths**2 - np.sum(
                           robot.cable_vectors(q) ** 2, axis=1)}])
        if res.success and (best is None or res.x[2] < best[2]):
            best = res.x
    assert best is not None
    return best


def random_lengths(robot: Robot, count: int, seed: int) -> np.ndarray:
    """Lengths of random poses in the middle of the workspace (random angles too)."""
    rng = np.random.default_rng(seed)
    centre = robot.anchors.mean(axis=0)
    poses = np.c_[centre[:2] + rng.uniform(-0.04, 0.04, (count, 2)),
                  centre[2] - rng.uniform(0.18, 0.3, count), rng.uniform(-0.3, 0.3, (count, 3))]
    return robot.ik(poses)


def assert_same_pose(a: np.ndarray, b: np.ndarray, angles: bool = True) -> None:
    assert np.abs(a[:3] - b[:3]).max() < POS_TOL, (a, b)
    if angles:
        assert np.abs(rotation(a[3:]) - rotation(b[3:])).max() < ANG_TOL, (a, b)


def one_cable_robot() -> Robot:
    return Robot(anchors=[[0.1, -0.05, 0.5]], attachments=[[0.02, 0.01, 0.03]], mass=0.5,
                 inertia=[0.002, 0.003, 0.004])


# -------------------------------------------------------------------------------- the model
def test_model_xml_matches_the_contract():
    robot = uneven_robot()
    root = ET.fromstring(sim.model_xml(robot, sim.SimParams()))
    body = root.find("worldbody/body[@name='ee']")
    assert body.find("joint").get("type") == "free"
    inertial = body.find("inertial")
    assert float(inertial.get("mass")) == pytest.approx(robot.mass)
    np.testing.assert_allclose([float(v) for v in inertial.get("diaginertia").split()],
                               robot.inertia)
    sites = {s.get("name"): s for s in root.iter("site") if s.get("name")}
    for i in range(robot.n_cables):
        np.testing.assert_allclose([float(v) for v in sites[f"anchor{i}"].get("pos").split()],
                                   robot.anchors[i])
        np.testing.assert_allclose([float(v) for v in sites[f"attach{i}"].get("pos").split()],
                                   robot.attachments[i])
    tendons = root.findall("tendon/spatial")
    assert [t.get("name") for t in tendons] == [f"cable{i}" for i in range(robot.n_cables)]
    assert all(t.get("limited") == "true" for t in tendons)
    gravity = [float(v) for v in root.find("option").get("gravity").split()]
    assert gravity == pytest.approx([0, 0, -robot.gravity])


def test_build_model_tendon_ranges_are_the_lengths_at_run_time():
    robot = paper_robot()
    params = sim.SimParams()
    model = sim.build_model(robot, params)
    assert model.ntendon == robot.n_cables
    assert model.body("ee").mass[0] == pytest.approx(robot.mass)
    np.testing.assert_allclose(model.dof_damping, [params.linear_damping] * 3
                               + [params.angular_damping] * 3)
    model.tendon_range[:, 1] = [0.3, 0.31, 0.32, 0.33]
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)  # the changed ranges are accepted without recompiling
    assert model.tendon_range[2, 1] == pytest.approx(0.32)


def test_sim_params_reject_bad_values():
    with pytest.raises(ValueError, match="sim.tendon_timeconst"):
        sim.SimParams(timestep=0.01, tendon_timeconst=0.015)
    with pytest.raises(ValueError, match="unknown keys"):
        sim.SimParams.from_config({"time_step": 0.002})
    with pytest.raises(ValueError, match="sim.integrator"):
        sim.SimParams(integrator="verlet")


# ------------------------------------------------------------------------ analytic oracles
def test_one_cable_hangs_straight_below_the_anchor_at_L_plus_b():
    robot = one_cable_robot()
    length = 0.3
    res = sim.settle(robot, [length])
    assert res.converged
    expected = robot.anchors[0] - [0, 0, length + np.linalg.norm(robot.attachments[0])]
    np.testing.assert_allclose(res.pose[:3], expected, atol=1e-7)
    assert res.taut[0] and res.tension[0] == pytest.approx(robot.weight, rel=1e-9)
    assert res.neutral  # it can spin about the vertical cable


@pytest.mark.parametrize("position", [[0.0, 0.0, 0.1], [0.05, -0.1, 0.02], [-0.08, 0.15, 0.18]])
def test_point_mass_with_ik_lengths_returns_the_commanded_position(position):
    robot = paper_robot().replace(attachments=np.zeros((4, 3)))
    pose = np.r_[position, 0.0, 0.0, 0.0]
    res = sim.settle(robot, robot.ik(pose))
    # Four cables on a point are statically indeterminate: which ones carry the weight is
    # not unique, but the position is.
    assert res.converged and res.taut.sum() >= 3
    np.testing.assert_allclose(res.pose[:3], position, atol=1e-7)


@settings(max_examples=8, deadline=None)
@given(st.floats(-0.09, 0.09), st.floats(-0.18, 0.18), st.floats(-0.02, 0.2))
def test_point_mass_property(x, y, z):
    robot = paper_robot().replace(attachments=np.zeros((4, 3)))
    res = sim.settle(robot, robot.ik([x, y, z, 0, 0, 0]))
    np.testing.assert_allclose(res.pose[:3], [x, y, z], atol=1e-7)


def test_slack_cable_has_zero_tension_and_is_not_taut():
    robot = paper_robot()
    lengths = robot.ik([0.02, 0.03, 0.1, 0, 0, 0]) + [0.02, 0, 0, 0]  # cable 1 much longer
    res = sim.settle(robot, lengths)
    assert res.converged
    assert not res.taut[0] and res.tension[0] == 0.0
    assert robot.ik(res.pose)[0] < lengths[0] - 1e-4  # really slack at the rest pose
    assert res.taut[1:].any()
    # Static balance with the reported tensions.
    assert res.residual < 1e-6


def test_tensions_equal_the_tendon_limit_forces_of_the_unrefined_simulation():
    robot = uneven_robot()
    lengths = random_lengths(robot, 3, seed=4)
    tight = sim.SimParams(refine=False, stop_displacement=1e-8, stop_rotation_deg=1e-6,
                          stop_speed=1e-8, stop_angular_speed_deg=1e-6, max_steps=40000)
    raw = sim.settle_many(robot, lengths, continuation=False, params=tight)
    fine = sim.settle_many(robot, lengths, continuation=False)
    assert raw.converged.all() and fine.converged.all()
    np.testing.assert_allclose(raw.tension, fine.tension, atol=2e-3 * robot.weight)
    # Without refinement the soft tendon limits stretch the cables by micrometres only.
    assert np.abs(raw.pose[:, :3] - fine.pose[:, :3]).max() < POS_TOL


# ------------------------------------------------------------------ the independent optimum
def test_reference_equilibria_of_the_papers_robot():
    table = np.loadtxt(REFERENCE, delimiter=",", skiprows=1)
    robot = paper_robot()
    for continuation in (False, True):
        res = sim.settle_many(robot, table[:, 3:7], continuation=continuation)
        assert res.converged.all()
        np.testing.assert_array_equal(res.taut.sum(axis=1), table[:, 13])
        for k in range(len(table)):
            assert_same_pose(res.pose[k], table[k, 7:13])


@pytest.mark.parametrize("name", ROBOTS_FAST_UNEVEN)
def test_settle_agrees_with_an_independent_optimiser(name):
    robot = ROBOTS[name]()
    lengths = random_lengths(robot, 5, seed=21)
    res = sim.settle_many(robot, lengths, continuation=False)
    assert res.converged.all()
    rng = np.random.default_rng(0)
    for k, L in enumerate(lengths):
        start = np.r_[robot.anchors.mean(axis=0) - [0, 0, 0.25], 0, 0, 0]
        starts = [start] + [start + np.r_[0, 0, 0, rng.uniform(-0.6, 0.6, 3)] for _ in range(5)]
        best = eq5_slsqp(robot, L, np.array(starts))
        assert_same_pose(res.pose[k], best, angles=not res.neutral[k])
        assert np.all(robot.ik(res.pose[k]) <= L + 1e-9)  # no cable longer than its length


@pytest.mark.parametrize("make", [three_cable_robot, uneven_robot, paper_robot],
                         ids=["three_cable", "uneven", "paper"])
def test_continuation_and_settling_from_rest_give_the_same_pose(make):
    robot = make()
    centre = robot.anchors.mean(axis=0)
    t = np.linspace(-0.06, 0.06, 25)
    commanded = np.c_[centre[0] + t, centre[1] + 0.5 * t, np.full_like(t, centre[2] - 0.22),
                      np.zeros((t.size, 3))]
    lengths = robot.ik(commanded)
    along = sim.settle_many(robot, lengths, continuation=True)
    rest = sim.settle_many(robot, lengths, continuation=False)
    assert along.converged.all() and rest.converged.all()
    for k in range(len(t)):
        assert_same_pose(along.pose[k], rest.pose[k], angles=not along.neutral[k])


def test_initial_pose_is_used_and_lands_at_the_same_minimum():
    robot = paper_robot()
    lengths = robot.ik([0.01, -0.02, 0.09, 0, 0, 0])
    base = sim.settle(robot, lengths)
    released = sim.settle(robot, lengths, initial_pose=[0.0, -0.01, 0.07, 0.3, -0.2, 0.1])
    assert released.converged
    assert_same_pose(base.pose, released.pose)


# ------------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("lengths", [[0.3, 0.3, -0.3, 0.3], [0.3, 0.0, 0.3, 0.3],
                                     [0.3, np.nan, 0.3, 0.3], [0.3, 0.3, 0.3]])
def test_bad_lengths_raise_naming_the_argument(lengths):
    with pytest.raises(ValueError, match="lengths"):
        sim.settle(paper_robot(), lengths)


def test_bad_initial_pose_raises():
    with pytest.raises(ValueError, match="initial_pose"):
        sim.settle(paper_robot(), [0.3] * 4, initial_pose=[0, 0, 0.1])


def test_lengths_without_equilibrium_are_flagged_not_silent():
    robot = paper_robot()
    short = np.full(4, 0.05)  # the spheres about the anchors do not meet
    res = sim.settle_many(robot, np.vstack([short, robot.ik([0, 0, 0.1, 0, 0, 0])]))
    assert res.converged.tolist() == [False, True]
    assert res.status[0] == "no_equilibrium"
    assert np.isnan(res.pose[0]).all() and np.isnan(res.tension[0]).all()
    assert not res.taut[0].any()


# ------------------------------------------------------------------------ the start helper
@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(1, 5))
def test_lowest_point_in_balls_is_feasible_and_lowest(seed, n):
    rng = np.random.default_rng(seed)
    centres = rng.uniform(-0.2, 0.2, (n, 3))
    radii = np.linalg.norm(centres - rng.uniform(-0.1, 0.1, 3), axis=1) + rng.uniform(0, 0.1, n)
    point, feasible = sim.lowest_point_in_balls(centres, radii)
    assert feasible  # the random point is inside every ball by construction
    assert np.all(np.linalg.norm(point - centres, axis=1) <= radii + 1e-9)
    # No sampled feasible point is lower.
    cloud = point + rng.normal(0, 0.05, (4000, 3))
    inside = np.all(np.linalg.norm(cloud[:, None] - centres, axis=2) <= radii, axis=1)
    assert np.all(cloud[inside, 2] >= point[2] - 1e-9)


def test_lowest_point_in_balls_reports_empty_intersections():
    point, feasible = sim.lowest_point_in_balls([[0, 0, 0], [1, 0, 0]], [0.4, 0.4])
    assert not feasible and np.isnan(point).all()


# ----------------------------------------------------------------------------- neutrality
def test_two_diagonal_cables_give_a_neutral_equilibrium():
    robot = paper_robot()
    # Far in a corner only the diagonal pair carries the EE; its line passes through the COM.
    lengths = robot.ik([-0.1, -0.18, 0.03, 0, 0, 0])
    res = sim.settle(robot, lengths)
    assert res.converged
    assert res.taut.sum() == 2
    assert res.neutral
    pair = np.flatnonzero(res.taut)
    assert np.allclose(robot.attachments[pair[0]], -robot.attachments[pair[1]])


def test_swing_frequencies_of_a_pendulum():
    # One cable, attachment at the COM: a point pendulum, omega = sqrt(g / L).
    robot = Robot(anchors=[[0, 0, 1.0]], attachments=[[0, 0, 0]], mass=1.0,
                  inertia=[0.01, 0.01, 0.01])
    length = 0.5
    omega = sim.swing_frequencies(robot, [0, 0, 0.5, 0, 0, 0], [robot.weight], [True])
    # Two swing modes at sqrt(g / L); rotation is free (three zero modes).
    np.testing.assert_allclose(np.sort(omega)[-2:], np.sqrt(robot.gravity / length), rtol=1e-9)
    np.testing.assert_allclose(np.sort(omega)[:3], 0.0, atol=1e-6)


def test_speedup_is_lowered_for_fast_swing_modes():
    robot = three_cable_robot()
    params = sim.SimParams()
    s = sim.choose_speedup(robot, params)
    assert 1.0 <= s < params.relaxation_speedup
    assert sim.choose_speedup(paper_robot(), params) == params.relaxation_speedup
    assert sim.choose_speedup(robot, dataclasses.replace(params, relaxation_speedup=2.0)) <= 2.0
