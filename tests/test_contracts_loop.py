"""Contracts of cablefk.control.loop's ``track`` and ``LengthCheck`` not pinned elsewhere.

- ``track`` passes ``position_box`` on to the path check (a point outside raises before the
  run), ``length_box`` and ``params.min_length`` on to the length check (a command outside
  stops the run, naming why), ``params.settle_time`` on to ``plant.reset`` and
  ``params.hold`` on to ``path.times``;
- ``LengthCheck``'s limits are inclusive: a length of exactly ``min_length``, a pair whose
  lengths sum to exactly what their anchors need and a length on the edge of ``box`` pass;
- ``training_region`` refuses a negative margin.

The plant is a point mass resting at the lowest point of the balls ``|c - a_i| <= L_i``
(closed form, :func:`cablefk.physics.balls.lowest_point_in_balls`): fast and exact.
"""

from __future__ import annotations

import numpy as np
import pytest

from cablefk.control.loop import ControlParams, LengthCheck, track, training_region
from cablefk.control.path import PathOutsideWorkspace
from cablefk.model.robot import Robot
from cablefk.physics.balls import lowest_point_in_balls

from .conftest import paper_robot


def point_mass() -> Robot:
    robot = paper_robot()
    return robot.replace(attachments=np.zeros_like(robot.attachments))


class BallPlant:
    """A point mass at the lowest point of its cable balls; records its calls."""

    def __init__(self, robot: Robot) -> None:
        self.robot, self.lengths, self.resets = robot, None, []

    def reset(self, lengths, settle_time=0.0):
        self.resets.append(float(settle_time))
        self.lengths = np.array(lengths, dtype=float)

    def apply(self, lengths):
        self.lengths = np.array(lengths, dtype=float)

    def advance(self, duration):
        pass

    def measured_lengths(self):
        return self.lengths.copy()

    def pose(self):
        c, _ = lowest_point_in_balls(self.robot.anchors, self.lengths)
        return np.r_[c, 0.0, 0.0, 0.0]

    def tension(self):
        return np.zeros(self.robot.n_cables)

    def failure(self):
        return None


class Hold:
    """Rests at ``point``; records the ``hold`` it was asked for."""

    def __init__(self, point, duration=0.3) -> None:
        self.point, self.duration, self.holds = np.asarray(point, float), duration, []

    def times(self, rate, hold=0.0):
        self.holds.append(hold)
        return np.arange(int(round((self.duration + hold) * rate)) + 1) / rate

    def position(self, time):
        return np.broadcast_to(self.point, np.shape(time) + (3,)).copy()


CENTRE = np.array([0.0, 0.0, 0.05])
PARAMS = ControlParams(rate=10.0, feedforward=False)


def _run(**kw):
    robot = point_mass()
    params = kw.pop("params", PARAMS)
    path = kw.pop("path", Hold(CENTRE))
    plant = BallPlant(robot)
    return track(robot, plant, path, params, feedback="true", **kw), plant, path


def test_track_checks_the_path_against_position_box():
    box = np.array([CENTRE - 0.01, CENTRE + 0.01])
    result, _, _ = _run(position_box=box)
    assert result.completed
    off = np.array([CENTRE + 0.02, CENTRE + 0.03])
    with pytest.raises(PathOutsideWorkspace):
        _run(position_box=off)


def test_track_stops_on_a_command_outside_length_box():
    result, _, _ = _run()
    start = result.frame[["l1", "l2", "l3", "l4"]].to_numpy()[0]
    inside = np.vstack([start - 0.01, start + 0.01])
    assert _run(length_box=inside)[0].completed
    outside = np.vstack([start + 0.01, start + 0.02])
    stopped, _, _ = _run(length_box=outside)
    assert not stopped.completed and "trained on" in stopped.reason


def test_track_stops_on_a_command_below_min_length():
    result, _, _ = _run()
    shortest = result.frame[["l1", "l2", "l3", "l4"]].to_numpy().min()
    stopped, _, _ = _run(params=PARAMS.replace(min_length=shortest + 0.01))
    assert not stopped.completed and "minimum length" in stopped.reason
    assert _run(params=PARAMS.replace(min_length=shortest - 0.01))[0].completed


def test_track_passes_settle_time_and_hold_on():
    result, plant, path = _run(params=PARAMS.replace(settle_time=0.7, hold=0.2))
    assert plant.resets == [0.7]
    assert path.holds == [0.2]
    assert len(result.frame) == int(round((0.3 + 0.2) * 10)) + 1


def test_length_check_limits_are_inclusive():
    robot = Robot(anchors=[[0.0, 0.0, 1.0], [1.0, 0.0, 1.0]],
                  attachments=[[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]], mass=1.0,
                  inertia=[1.0, 1.0, 1.0])
    check = LengthCheck(robot, min_length=0.25, box=[[0.25, 0.25], [0.75, 0.75]])
    assert check.violation([0.25, 0.75]) is None  # min, box edges, sum = anchor gap (1 m)
    assert check.violation([0.5, 0.5]) is None
    assert "minimum length" in check.violation([np.nextafter(0.25, 0.0), 0.75])
    assert "cannot both reach" in LengthCheck(robot).violation([0.5, 0.5 - 1e-12])
    assert "trained on" in check.violation([0.5, np.nextafter(0.75, 1.0)])
    assert "minimum length" in LengthCheck(robot).violation([0.0, 1.0])  # zero is never a length


def test_training_region_refuses_a_negative_margin():
    L, P = np.ones((2, 4)), np.zeros((2, 6))
    with pytest.raises(ValueError, match="margin"):
        training_region(L, P, margin=-1e-3)
    with pytest.raises(ValueError, match="lengths, positions"):
        training_region(L, P[:1])
    lo_hi, _ = training_region(L, P, margin=0.0)
    np.testing.assert_array_equal(lo_hi, np.ones((2, 4)))
