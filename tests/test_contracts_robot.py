"""Contracts of cablefk.model.robot stated in its docstrings and not pinned elsewhere.

Checks: the constructor refuses a zero gravity (positive, not non-negative) and an
infinite mass; the rigid-body inertia bound is inclusive and the refusal names the
offending axis; ``from_config`` defaults ``gravity`` to 9.81; ``to_config`` rebuilds
the robot; ``replace`` validates again; ``weight`` is ``m g``; ``point_mass_jacobian``
refuses a position on an anchor; ``check_lengths`` honours ``max_ndim`` (inclusive) and
``n_cables=None`` (any count); ``rotation`` refuses a wrong shape.
"""

from __future__ import annotations

import numpy as np
import pytest

from cablefk.model.robot import Robot, check_lengths, rotation

from .conftest import load_repo_config, paper_robot, three_cable_robot

ANCHORS = [[-0.2, 0.2, 0.3], [0.2, 0.2, 0.3], [0.0, -0.2, 0.3]]
ATTACH = [[-0.02, 0.02, 0.0], [0.02, 0.02, 0.0], [0.0, -0.02, 0.0]]


def make(**kw) -> Robot:
    args = {"anchors": ANCHORS, "attachments": ATTACH, "mass": 0.5,
            "inertia": [1e-3, 1e-3, 1e-3], **kw}
    return Robot(**args)


@pytest.mark.parametrize("name", ["gravity", "mass"])
def test_zero_gravity_or_mass_is_refused(name):
    with pytest.raises(ValueError, match=f"robot.{name}: must be a positive"):
        make(**{name: 0.0})


@pytest.mark.parametrize("name", ["gravity", "mass"])
def test_infinite_gravity_or_mass_is_refused(name):
    with pytest.raises(ValueError, match=f"robot.{name}"):
        make(**{name: float("inf")})


def test_inertia_at_the_rigid_body_bound_is_accepted():
    """Each principal moment at most the sum of the other two: equality (a flat plate) passes."""
    robot = make(inertia=[1e-3, 2e-3, 3e-3])
    np.testing.assert_array_equal(robot.inertia, [1e-3, 2e-3, 3e-3])


@pytest.mark.parametrize(("inertia", "axis"), [([3e-3, 1e-3, 1e-3], "Ixx"),
                                               ([1e-3, 3e-3, 1e-3], "Iyy"),
                                               ([1e-3, 1e-3, 3e-3], "Izz")])
def test_inertia_beyond_the_rigid_body_bound_is_refused_naming_the_axis(inertia, axis):
    with pytest.raises(ValueError, match=f"not the inertia of a rigid body: {axis} ="):
        make(inertia=inertia)


def test_from_config_defaults_gravity_to_9_81():
    cfg = load_repo_config()["robot"]
    cfg.pop("gravity", None)
    assert Robot.from_config(cfg).gravity == 9.81


def test_to_config_rebuilds_the_same_robot():
    robot = make(gravity=9.5, mass=0.7, inertia=[1e-3, 1.5e-3, 2e-3])
    back = Robot.from_config(robot.to_config())
    for field in ("anchors", "attachments", "inertia"):
        np.testing.assert_array_equal(getattr(back, field), getattr(robot, field))
    assert (back.mass, back.gravity) == (0.7, 9.5)


def test_replace_validates_again():
    with pytest.raises(ValueError, match="robot.mass"):
        paper_robot().replace(mass=-1.0)


def test_weight_is_mass_times_gravity():
    assert make(mass=0.5, gravity=9.5).weight == pytest.approx(4.75, rel=1e-15)


def test_point_mass_jacobian_refuses_a_position_on_an_anchor():
    robot = three_cable_robot()
    with pytest.raises(ValueError, match="coincides with an anchor"):
        robot.point_mass_jacobian(robot.anchors[2])


def test_check_lengths_max_ndim_is_inclusive():
    ok = check_lengths(np.full((2, 3), 0.3), 3, max_ndim=2)
    assert ok.shape == (2, 3)
    with pytest.raises(ValueError, match="lengths"):
        check_lengths(np.full((1, 2, 3), 0.3), 3, max_ndim=2)


def test_check_lengths_without_a_count_accepts_any_count():
    assert check_lengths([0.1, 0.2, 0.3, 0.4, 0.5], None).shape == (5,)
    with pytest.raises(ValueError, match="positive"):
        check_lengths([0.1, 0.0], None)


def test_rotation_refuses_a_wrong_shape():
    with pytest.raises(ValueError, match="angles"):
        rotation([0.1, 0.2])
