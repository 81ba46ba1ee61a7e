"""Robot geometry: rotation, IK, Jacobians, bad input."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from cablefk.model.robot import Robot, angles_from_rotation, rotation

angle = st.floats(-np.pi, np.pi, allow_nan=False)
angles3 = st.tuples(angle, angle, angle)


def eq2_written_out(alpha: float, beta: float, gamma: float) -> np.ndarray:
    """Eq. 2 of the paper, term by term as reconstructed in docs/PAPER.md section 3 (the oracle)."""
    ca, sa, cb, sb, cg, sg = (np.cos(alpha), np.sin(alpha), np.cos(beta), np.sin(beta),
                              np.cos(gamma), np.sin(gamma))
    return np.array([
        [cg * cb, cg * sb * sa - ca * sg, cg * sb * ca + sg * sa],
        [cb * sg, cg * ca + sg * sb * sa, ca * sb * sg - cg * sa],
        [-sb, cb * sa, cb * ca],
    ])


@given(angles3)
def test_rotation_is_orthonormal_with_unit_determinant(a):
    rot = rotation(a)
    np.testing.assert_allclose(rot @ rot.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(rot) == pytest.approx(1.0, abs=1e-12)


@given(angles3)
def test_rotation_equals_eq2_and_scipy_extrinsic_xyz(a):
    rot = rotation(a)
    np.testing.assert_allclose(rot, eq2_written_out(*a), atol=1e-12)
    np.testing.assert_allclose(rot, Rotation.from_euler("xyz", a).as_matrix(), atol=1e-12)


@given(st.tuples(angle, st.floats(-1.5, 1.5), angle))
def test_angles_from_rotation_inverts_rotation(a):
    np.testing.assert_allclose(rotation(angles_from_rotation(rotation(a))), rotation(a),
                               atol=1e-10)


def test_rotation_is_vectorised():
    rng = np.random.default_rng(0)
    a = rng.uniform(-1, 1, size=(4, 5, 3))
    rot = rotation(a)
    assert rot.shape == (4, 5, 3, 3)
    np.testing.assert_allclose(rot[2, 3], eq2_written_out(*a[2, 3]), atol=1e-12)


def random_poses(rng: np.random.Generator, m: int) -> np.ndarray:
    pos = rng.uniform([-0.08, -0.15, 0.02], [0.08, 0.15, 0.18], size=(m, 3))
    ang = rng.uniform(-0.6, 0.6, size=(m, 3))
    return np.hstack([pos, ang])


def test_ik_is_eq1_and_vectorised(any_robot):
    rng = np.random.default_rng(1)
    poses = random_poses(rng, 7)
    lengths = any_robot.ik(poses)
    assert lengths.shape == (7, any_robot.n_cables)
    for pose, row in zip(poses, lengths, strict=True):
        r = eq2_written_out(*pose[3:])
        expect = [np.linalg.norm(a - pose[:3] - r @ b)
                  for a, b in zip(any_robot.anchors, any_robot.attachments, strict=True)]
        np.testing.assert_allclose(row, expect, rtol=1e-12)


def test_point_mass_ik_is_distance_to_anchors(any_robot):
    point = any_robot.replace(attachments=np.zeros_like(any_robot.attachments))
    rng = np.random.default_rng(2)
    poses = random_poses(rng, 5)
    expect = np.linalg.norm(point.anchors[None] - poses[:, None, :3], axis=-1)
    np.testing.assert_allclose(point.ik(poses), expect, rtol=1e-12)


def _angular_step(pose: np.ndarray, omega: np.ndarray, h: float) -> np.ndarray:
    """Pose after rotating by the world-frame angular velocity omega for time h."""
    rot = Rotation.from_rotvec(omega * h).as_matrix() @ rotation(pose[3:])
    return np.r_[pose[:3], angles_from_rotation(rot)]


def test_jacobian_matches_finite_differences(any_robot):
    rng = np.random.default_rng(3)
    h = 1e-6
    for pose in random_poses(rng, 10):
        jac = any_robot.jacobian(pose)
        assert jac.shape == (any_robot.n_cables, 6)
        v, omega = rng.normal(size=3), rng.normal(size=3)
        plus = np.r_[pose[:3] + v * h, _angular_step(pose, omega, h)[3:]]
        minus = np.r_[pose[:3] - v * h, _angular_step(pose, omega, -h)[3:]]
        fd = (any_robot.ik(plus) - any_robot.ik(minus)) / (2 * h)
        np.testing.assert_allclose(jac @ np.r_[v, omega], fd, atol=1e-7)


def test_jacobian_sign_relation_to_paper_eq4(robot):
    """J = -J_paper^T with s_i the unit vector from B_i to A_i."""
    pose = np.array([0.01, -0.02, 0.1, 0.1, -0.2, 0.3])
    l_vec = robot.cable_vectors(pose)
    s = l_vec / np.linalg.norm(l_vec, axis=1, keepdims=True)
    rb = (rotation(pose[3:]) @ robot.attachments.T).T
    j_paper = np.hstack([s, np.cross(rb, s)]).T  # (6, n), eq. 4
    np.testing.assert_allclose(robot.jacobian(pose), -j_paper.T, atol=1e-12)


def test_point_mass_jacobian_matches_finite_differences(any_robot):
    point = any_robot.replace(attachments=np.zeros_like(any_robot.attachments))
    rng = np.random.default_rng(4)
    h = 1e-6
    for pose in random_poses(rng, 10):
        c = pose[:3]
        jac = any_robot.point_mass_jacobian(c)
        assert jac.shape == (any_robot.n_cables, 3)
        for k in range(3):
            dc = np.zeros(6)
            dc[k] = h
            fd = (point.ik(np.r_[c, 0, 0, 0] + dc) - point.ik(np.r_[c, 0, 0, 0] - dc)) / (2 * h)
            np.testing.assert_allclose(jac[:, k], fd, atol=1e-8)


def test_robot_is_immutable(robot):
    with pytest.raises(AttributeError):
        robot.mass = 1.0
    with pytest.raises(ValueError):
        robot.anchors[0, 0] = 1.0


def _paper_dict(robot: Robot) -> dict:
    return robot.to_config()


def test_printed_table1_is_refused_with_pointer_to_erratum(robot):
    cfg = _paper_dict(robot)
    cfg["anchors"] = [[-0.13, 0.24, 0.26], [0.13, -0.24, 0.26], [-0.13, -0.24, 0.26],
                      [-0.13, -0.24, 0.26]]
    with pytest.raises(ValueError, match=r"a3 and a4 coincide.*erratum"):
        Robot.from_config(cfg)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"attachments": [[0, 0, 0]] * 3}, "4 anchors but 3 attachments"),
        ({"mass": 0.0}, "mass"),
        ({"mass": -1.0}, "mass"),
        ({"inertia": [0.008, 0.0, 0.005]}, "inertia"),
        ({"inertia": [0.008, 0.008]}, "inertia"),
        ({"gravity": -9.81}, "gravity"),
        ({"mass": float("nan")}, "mass"),
        ({"anchors": [[float("nan"), 0, 0.26], [0.1, 0, 0.26], [0, 0.1, 0.26], [0, -0.1, 0.26]]},
         "anchors"),
        ({"anchors": [[0, 0]] * 4}, "anchors"),
    ],
)
def test_bad_robot_input_raises_naming_the_problem(robot, change, message):
    cfg = {**_paper_dict(robot), **change}
    with pytest.raises(ValueError, match=message):
        Robot(**cfg)


@pytest.mark.parametrize("lengths", [[0.3, 0.3, 0.3], [0.3, -0.1, 0.3, 0.3], [0.3, 0, 0.3, 0.3],
                                     [0.3, float("nan"), 0.3, 0.3]])
def test_check_lengths_refuses_bad_lengths(robot, lengths):
    with pytest.raises(ValueError, match="lengths"):
        robot.check_lengths(lengths)


def test_bad_pose_shape_names_the_argument(robot):
    with pytest.raises(ValueError, match="poses"):
        robot.ik([0.0, 0.0, 0.1])
    with pytest.raises(ValueError, match="pose"):
        robot.jacobian(np.zeros((2, 6)))


@settings(max_examples=50)
@given(st.floats(0.05, 0.5), st.floats(0.0, 0.05))
def test_one_cable_ik_is_distance_from_anchor_minus_attachment(length, b):
    """One cable with the COM straight below the anchor at L + |b| and b pointing up: IK = L."""
    one = Robot(anchors=[[0.0, 0.0, 1.0]], attachments=[[0.0, 0.0, b]], mass=1.0,
                inertia=[1e-3, 1e-3, 1e-3])
    pose = np.array([0.0, 0.0, 1.0 - length - b, 0.0, 0.0, 0.0])
    assert one.ik(pose)[0] == pytest.approx(length, rel=1e-12)


def test_rotation_angle_of_relative_rotations():
    from cablefk.model.robot import rotation, rotation_angle

    a = rotation(np.array([[0.1, -0.2, 0.3], [0.0, 0.0, 0.0]]))
    b = rotation(np.array([[0.1, -0.2, 0.3 + 0.25], [0.0, 0.4, 0.0]]))
    rel = np.swapaxes(a, 1, 2) @ b
    np.testing.assert_allclose(rotation_angle(rel), [0.25, 0.4], atol=1e-12)
    assert rotation_angle(np.eye(3)) == 0.0  # a single matrix gives a scalar angle


@pytest.mark.parametrize("inertia", [[0.0, 1e-3, 1e-3], [1e-3, -1e-3, 1e-3]])
def test_a_moment_of_inertia_that_is_not_positive_is_refused(inertia):
    """The constructor (public API, not only the config schema) refuses a principal moment
    that is zero or negative: MuJoCo would integrate a body that does not turn."""
    with pytest.raises(ValueError, match="robot.inertia: moments must be positive"):
        Robot(anchors=[[-0.2, 0.2, 0.3], [0.2, 0.2, 0.3], [0.0, -0.2, 0.3]],
              attachments=[[-0.02, 0.02, 0.0], [0.02, 0.02, 0.0], [0.0, -0.02, 0.0]],
              mass=0.5, inertia=inertia)
