"""Contracts of statics.static_tensions not pinned elsewhere (mutmut round 4 survivors).

Where the taut cables' wrenches are dependent (four cable lines through one point: a point
EE, attachments at its COM, at the centre of a square of anchors) the rigid-cable tensions
are indeterminate and static_tensions picks the minimum-norm, equal-compliance ones (its
comment), for a light EE too: the non-negative fit is only for sets whose unconstrained
solution pulls a cable the wrong way, not for small positive tensions.
"""

from __future__ import annotations

import numpy as np
import pytest

from cablefk.model.robot import Robot
from cablefk.physics import statics

SQUARE = [[0.3, 0.3, 0.4], [-0.3, 0.3, 0.4], [-0.3, -0.3, 0.4], [0.3, -0.3, 0.4]]


@pytest.mark.parametrize("mass", [0.05, 0.1, 1.0])
def test_concurrent_cables_share_the_weight_equally_however_light_the_ee(mass):
    robot = Robot(anchors=SQUARE, attachments=np.zeros((4, 3)), mass=mass,
                  inertia=[1e-4, 1e-4, 1e-4])
    centre = np.array([0.0, 0.0, 0.2])
    T = statics.static_tensions(robot, centre, np.eye(3), np.ones(4, bool))
    u = robot.anchors - centre
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    np.testing.assert_allclose(T, np.full(4, robot.weight / (4 * u[0, 2])), rtol=1e-9)
    np.testing.assert_allclose(T @ u, [0, 0, robot.weight], atol=1e-9 * robot.weight)
