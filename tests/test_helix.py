"""The desired path (eq. H), its time law and the workspace check before a run."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cablefk.control.path import Helix, PathOutsideWorkspace, check_path, holding_tensions


def test_position_is_eq_h_with_offset():
    h = Helix(coefficient=0.05, t_start=0.0, t_end=2.0, duration=4.0, offset=(0.0, 0.0, 0.1),
              time_law="linear")
    # Linear law: halfway in time is t = 1 rad.
    np.testing.assert_allclose(h.position(2.0),
                               [0.05 * np.sin(1.0), 0.05 * np.cos(1.0), 0.05 + 0.1])
    np.testing.assert_allclose(h.position(0.0), [0.0, 0.0, 0.1])
    np.testing.assert_allclose(h.position([0.0, 4.0])[1],
                               [0.1 * np.sin(2.0), 0.1 * np.cos(2.0), 0.1 + 0.1])


@pytest.mark.parametrize("law", ["linear", "quintic"])
def test_path_rests_at_its_ends(law):
    h = Helix(t_start=0.5, t_end=2.0, duration=3.0, time_law=law)
    np.testing.assert_allclose(h.position(-1.0), h.position(0.0))
    np.testing.assert_allclose(h.position(10.0), h.position(3.0))
    np.testing.assert_allclose(h.velocity([-1.0, 10.0]), 0.0)


def test_quintic_starts_and_ends_at_zero_velocity():
    h = Helix(duration=5.0, time_law="quintic")
    np.testing.assert_allclose(h.velocity([0.0, 5.0]), 0.0, atol=1e-15)
    assert np.linalg.norm(h.velocity(2.5)) > 0


@settings(max_examples=40, deadline=None)
@given(time=st.floats(0.05, 9.95), law=st.sampled_from(["linear", "quintic"]),
       t0=st.floats(-1.0, 1.0), span=st.floats(0.5, 3.0))
def test_velocity_is_the_time_derivative_of_position(time, law, t0, span):
    h = Helix(t_start=t0, t_end=t0 + span, duration=10.0, time_law=law)
    eps = 1e-6
    fd = (h.position(time + eps) - h.position(time - eps)) / (2 * eps)
    np.testing.assert_allclose(h.velocity(time), fd, atol=1e-7)


def test_times_cover_duration_and_hold():
    h = Helix(duration=2.0)
    t = h.times(rate=50.0, hold=1.0)
    assert t[0] == 0.0 and t[-1] == pytest.approx(3.0) and t.size == 151
    with pytest.raises(ValueError, match="rate"):
        h.times(rate=0.0)
    with pytest.raises(ValueError, match="hold"):
        h.times(rate=10.0, hold=-1.0)


def test_from_config():
    h = Helix.from_config({"coefficient": 0.05, "t_start": 0.0, "t_end": 2.5,
                           "duration": 20.0, "offset": [0, 0, 0.08], "time_law": "linear"})
    assert h.offset == (0.0, 0.0, 0.08) and h.time_law == "linear"


@pytest.mark.parametrize("kwargs, key", [
    ({"duration": 0.0}, "duration"),
    ({"t_start": 1.0, "t_end": 1.0}, "t_end"),
    ({"time_law": "cubic"}, "time_law"),
    ({"offset": (0.0, 0.0)}, "offset"),
    ({"coefficient": float("nan")}, "coefficient"),
])
def test_bad_helix_names_the_key(kwargs, key):
    with pytest.raises(ValueError, match=key):
        Helix(**kwargs)


def test_holding_tensions_balance_the_weight(any_robot):
    point = any_robot.anchors.mean(axis=0) - [0.0, 0.0, 0.2]
    tension, residual = holding_tensions(any_robot, point)
    assert residual < 1e-9 and np.all(tension >= 0)
    u = any_robot.anchors - (point + any_robot.attachments)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    np.testing.assert_allclose(u.T @ tension, [0.0, 0.0, any_robot.weight], atol=1e-9)


def test_check_path_accepts_the_helix_below_the_anchors(robot):
    h = Helix(t_end=2.5, duration=10.0, offset=(0.0, 0.0, 0.08))
    t = h.times(rate=10.0)
    check_path(robot, t, h.position(t))


def test_check_path_reports_time_and_point_above_the_anchors(robot):
    # z = c t climbs past the anchors (z = 0.26 m) once t > 0.26 / 0.05 = 5.2 rad.
    h = Helix(t_start=0.0, t_end=7.0, duration=7.0, time_law="linear")
    t = h.times(rate=10.0)
    with pytest.raises(PathOutsideWorkspace, match="leaves the workspace at time") as info:
        check_path(robot, t, h.position(t))
    assert 3.0 < info.value.time < 5.3
    np.testing.assert_allclose(info.value.point, h.position(info.value.time))


def test_check_path_box(robot):
    h = Helix(t_end=2.5, duration=10.0)
    t = h.times(rate=10.0)
    box = [[-0.2, -0.2, -0.1], [0.2, 0.2, 0.05]]
    with pytest.raises(PathOutsideWorkspace, match="box") as info:
        check_path(robot, t, h.position(t), box=box)
    assert info.value.point[2] > 0.05


def test_check_path_outside_the_anchor_footprint(robot):
    points = np.array([[0.0, 0.0, 0.0], [0.5, 0.0, 0.0]])
    with pytest.raises(PathOutsideWorkspace, match="tensions") as info:
        check_path(robot, [0.0, 1.0], points)
    assert info.value.time == 1.0


def test_check_path_bad_shapes(robot):
    with pytest.raises(ValueError, match="points"):
        check_path(robot, [0.0], np.zeros((1, 2)))
