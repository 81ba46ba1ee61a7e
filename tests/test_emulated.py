"""The MuJoCo plant in the loop, and the emulated plant with its imperfections."""

from __future__ import annotations

import functools

import numpy as np
import pandas as pd
import pytest

from cablefk.control.emulated import IMPERFECTIONS, EmulatedPlant, Imperfections, true_robot
from cablefk.control.loop import ControlParams, track, zero_angle_lengths
from cablefk.control.path import Helix
from cablefk.control.plant import MujocoPlant

from .conftest import fast_tier_runs, paper_robot

PARAMS = ControlParams(rate=125.0, hold=0.5, settle_time=0.5)
SHORT = Helix(t_end=1.0, duration=2.0, offset=(0.0, 0.0, 0.10))
FULL = Imperfections(cable_axial_stiffness=1000.0, cable_density=0.01, cable_segments=3,
                     cable_joint_damping=1e-3, cable_joint_armature=1e-5, anchor_error=0.002,
                     encoder_resolution=1e-4, actuator_lag=0.02, seed=3)


def start_lengths(robot):
    return zero_angle_lengths(robot, SHORT.position(0.0))


def test_mujoco_plant_rests_at_the_settled_equilibrium():
    robot = paper_robot()
    plant = MujocoPlant(robot)
    lengths = start_lengths(robot)
    plant.reset(lengths, settle_time=0.5)
    # At the symmetric start every cable is taut and carries a quarter of the weight's
    # vertical share: sum of T_i u_i,z = m g.
    tension = plant.tension()
    assert np.all(tension > 0)
    u = robot.anchors - robot.attachment_points(plant.pose())
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    assert u[:, 2] @ tension == pytest.approx(robot.weight, rel=1e-3)
    np.testing.assert_allclose(plant.measured_lengths(), lengths)
    assert plant.failure() is None


# A whole helix (~0.4 s): in make test.
@pytest.mark.extended
def test_open_loop_point_mass_follows_the_helix_quasi_statically():
    robot = paper_robot()
    robot = robot.replace(attachments=np.zeros_like(robot.attachments))
    errors = []
    for duration in (8.0, 16.0):
        helix = Helix(t_end=2.5, duration=duration, offset=(0.0, 0.0, 0.10))
        result = track(robot, MujocoPlant(robot), helix, PARAMS.replace(hold=1.5),
                       feedback="open_loop")
        errors.append(result.errors)
    # The only error left is the dynamic lag of the moving pendulum: it halves with the speed,
    # and once the path rests the point mass sits exactly on it.
    assert errors[1].max() < 0.6 * errors[0].max()
    assert errors[1].max() < 1e-3
    assert errors[1][-1] < 1e-5


# MuJoCo runs (~0.2 s): in make test.
@pytest.mark.extended
def test_larger_end_effector_gives_larger_open_loop_error_in_mujoco():
    base = paper_robot()
    helix = Helix(t_end=2.5, duration=4.0, offset=(0.0, 0.0, 0.10))
    maxima = []
    for scale in (0.0, 1.0, 2.5):
        robot = base.replace(attachments=base.attachments * scale)
        result = track(robot, MujocoPlant(robot), helix, PARAMS, feedback="open_loop")
        maxima.append(result.errors.max())
    assert maxima[0] < maxima[1] < maxima[2]


def test_perfect_feedback_tracks_the_helix_on_the_rigid_body():
    robot = paper_robot()
    helix = Helix(t_end=2.5, duration=6.0, offset=(0.0, 0.0, 0.10))
    open_loop = track(robot, MujocoPlant(robot), helix, PARAMS, feedback="open_loop")
    closed = track(robot, MujocoPlant(robot), helix, PARAMS, feedback="true")
    assert closed.completed
    assert closed.errors.max() < 0.25 * open_loop.errors.max()
    assert closed.errors[-1] < 1e-4


def test_zero_imperfections_reproduce_the_nominal_plant():
    robot = paper_robot()
    nominal = track(robot, MujocoPlant(robot), SHORT, PARAMS, feedback="true")
    emulated = track(robot, EmulatedPlant(robot, FULL.none()), SHORT, PARAMS, feedback="true")
    pd.testing.assert_frame_equal(nominal.frame, emulated.frame, check_exact=True)


@pytest.mark.parametrize("name", fast_tier_runs("cable_axial_stiffness", IMPERFECTIONS))
def test_each_imperfection_changes_the_run_and_stays_stable(name):
    robot = paper_robot()
    imp = FULL.only(name)
    assert imp.active == (name,)
    nominal = _nominal_estimate_run()
    result = track(robot, EmulatedPlant(robot, imp), SHORT, PARAMS, feedback="estimate",
                   estimator=trilaterate(robot))
    assert result.completed, result.reason
    cols = ["x", "y", "z", "lm1", "lm2", "lm3", "lm4"]
    diff = np.abs(result.frame[cols].to_numpy() - nominal.frame[cols].to_numpy()).max()
    assert diff > 1e-7


@functools.cache
def _nominal_estimate_run():
    """The nominal plant on :data:`SHORT` with :func:`trilaterate` feedback: the same run for
    every imperfection, so made once (the tests only read it)."""
    robot = paper_robot()
    return track(robot, MujocoPlant(robot), SHORT, PARAMS, feedback="estimate",
                 estimator=trilaterate(robot))


def trilaterate(robot):
    """A stand-in FK model: the zero-angle position whose IK lengths are the measured ones."""
    from cablefk.learn.features import Trilateration

    position = Trilateration(robot)
    return lambda lengths: np.r_[position(lengths), 0.0, 0.0, 0.0]


# A tracking run (~0.2 s): in make test.
@pytest.mark.extended
def test_all_imperfections_together_stay_stable():
    robot = paper_robot()
    result = track(robot, EmulatedPlant(robot, FULL), SHORT, PARAMS, feedback="true")
    assert result.completed, result.reason
    assert result.errors[-1] < 2e-3


def test_encoder_counts_from_the_start_lengths():
    robot = paper_robot()
    q = 1e-3
    plant = EmulatedPlant(robot, Imperfections(encoder_resolution=q))
    lengths = start_lengths(robot)
    plant.reset(lengths)
    np.testing.assert_allclose(plant.measured_lengths(), lengths)
    plant.apply(lengths - [0.0004, 0.0006, 0.0016, 0.0])
    np.testing.assert_allclose(plant.measured_lengths() - lengths, [0.0, -0.001, -0.002, 0.0],
                               atol=1e-15)


def test_actuator_lag_is_first_order():
    robot = paper_robot()
    tau = 0.05
    plant = EmulatedPlant(robot, Imperfections(actuator_lag=tau))
    lengths = start_lengths(robot)
    plant.reset(lengths)
    step = np.array([-0.002, 0.0, 0.0, 0.0])
    plant.apply(lengths + step)
    np.testing.assert_allclose(plant.measured_lengths(), lengths)  # nothing moved yet
    plant.advance(0.1)
    expected = lengths + step * (1.0 - np.exp(-0.1 / tau))
    np.testing.assert_allclose(plant.physical_lengths(), expected, atol=1e-12)


def test_elastic_cables_stretch_by_tension_over_stiffness():
    robot = paper_robot()
    ea = 500.0
    plant = EmulatedPlant(robot, Imperfections(cable_axial_stiffness=ea))
    lengths = start_lengths(robot)
    plant.reset(lengths, settle_time=2.0)
    distance = np.linalg.norm(robot.anchors - robot.attachment_points(plant.pose()), axis=1)
    tension = plant.tension()
    np.testing.assert_allclose(distance - lengths, tension * lengths / ea, rtol=1e-6)
    rigid = MujocoPlant(robot)
    rigid.reset(lengths, settle_time=2.0)
    assert plant.pose()[2] < rigid.pose()[2] - 1e-4  # hangs lower by the stretch


def test_massive_cables_hang_from_their_anchors():
    robot = paper_robot()
    imp = Imperfections(cable_density=0.05, cable_segments=4, cable_joint_damping=1e-3,
                        cable_joint_armature=1e-5)
    plant = EmulatedPlant(robot, imp)
    lengths = start_lengths(robot)
    plant.reset(lengths, settle_time=2.0)
    assert plant.failure() is None
    rigid = MujocoPlant(robot)
    rigid.reset(lengths, settle_time=2.0)
    # Inextensible chains of the same lengths: the EE stays where the massless cables hold it,
    # within the chains' sag, and the pins carry at least the EE's weight.
    np.testing.assert_allclose(plant.pose()[:3], rigid.pose()[:3], atol=1e-3)
    assert plant.tension().sum() > rigid.tension().sum() * 0.99
    assert plant.model.nv == 6 + 4 * 4 * 3


def test_anchor_errors_are_seeded():
    robot = paper_robot()
    a = true_robot(robot, Imperfections(anchor_error=0.002, seed=1)).anchors
    b = true_robot(robot, Imperfections(anchor_error=0.002, seed=1)).anchors
    c = true_robot(robot, Imperfections(anchor_error=0.002, seed=2)).anchors
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)
    assert 1e-4 < np.abs(a - robot.anchors).max() < 0.01
    assert true_robot(robot, Imperfections()) is robot


def test_blown_up_plant_is_detected():
    robot = paper_robot()
    plant = MujocoPlant(robot, speed_limit=1.0)
    plant.reset(start_lengths(robot))
    plant.data.qvel[0] = 3.0
    assert "blew up" in plant.failure()


@pytest.mark.parametrize("kwargs, key", [
    ({"cable_density": -1.0}, "cable_density"), ({"cable_segments": 0}, "cable_segments"),
    ({"actuator_lag": float("inf")}, "actuator_lag")])
def test_bad_imperfections_name_the_key(kwargs, key):
    with pytest.raises(ValueError, match=f"emulated.{key}"):
        Imperfections(**kwargs)


def test_imperfections_from_config():
    imp = Imperfections.from_config({"anchor_error": 0.001, "actuator_lag": 0.01}, seed=5)
    assert imp.active == ("anchor_error", "actuator_lag") and imp.seed == 5
    with pytest.raises(ValueError, match="unknown keys"):
        Imperfections.from_config({"wind": 1.0})


@pytest.mark.parametrize("target, fails", [(0.27, False), (0.25, True)])
def test_lengths_that_admit_no_pose_stop_the_plant(target, fails):
    """Reeling every cable in until no pose fits: the plant reports it (pairs still reach)."""
    robot = paper_robot()
    start = zero_angle_lengths(robot, np.array([0.0, 0.0, 0.1]))
    plant = MujocoPlant(robot)
    plant.reset(start)
    failure = None
    for k in range(250):
        plant.apply(start + (target - start) * min(1.0, (k + 1) / 125))
        plant.advance(0.008)
        failure = plant.failure()
        if failure:
            break
    assert (failure is not None) == fails, failure
