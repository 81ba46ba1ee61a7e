"""The PD loop of Fig. 12: Jacobian, convergence, open loop, bad input (quasi-static plants).

The plants here are stand-ins with known answers: a point mass that sits at the lowest point
of the intersection of the balls ``|c - a_i| <= L_i``, and a rigid body at its lowest
equilibrium (eq. 5 by SLSQP, warm-started from the previous pose). The MuJoCo plant is
tested in ``test_emulated.py``.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize

from cablefk.control.loop import (
    ControlParams,
    LengthCheck,
    PDController,
    TrackingResult,
    TrackingStopped,
    scaled_end_effector,
    track,
    training_region,
    zero_angle_lengths,
)
from cablefk.control.path import Helix, PathOutsideWorkspace

from .conftest import ROBOTS, ROBOTS_FAST_UNEVEN, paper_robot

#: Gradient of the objective (the height): exact, so SLSQP need not difference it.
_DZ = np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])


class QuasiStaticPlant:
    """Rests at the lowest equilibrium of the commanded lengths after every command."""

    def __init__(self, robot, point_mass: bool) -> None:
        self.robot, self.point_mass = robot, point_mass
        self.lengths = None
        self._pose = np.zeros(6)

    def _solve(self) -> np.ndarray:
        robot, lengths = self.robot, self.lengths
        if self.point_mass:
            fun = lambda c: lengths - np.linalg.norm(robot.anchors - c, axis=1)  # noqa: E731
            x0 = self._pose[:3]
            res = minimize(lambda c: c[2], x0, jac=lambda c: np.array([0.0, 0.0, 1.0]),
                           constraints=[{"type": "ineq", "fun": fun}], method="SLSQP",
                           options={"ftol": 1e-14, "maxiter": 200})
            return np.r_[res.x, 0.0, 0.0, 0.0]
        res = minimize(lambda p: p[2], self._pose, jac=lambda p: _DZ,
                       constraints=[{"type": "ineq", "fun": lambda p: lengths - robot.ik(p)}],
                       method="SLSQP", options={"ftol": 1e-14, "maxiter": 300})
        return res.x

    def reset(self, lengths, settle_time=0.0):
        self.lengths = np.array(lengths, dtype=float)
        # Start a little below and tilted so SLSQP leaves the unstable level start.
        c = self.robot.anchors.mean(axis=0) - [0.0, 0.0, np.max(lengths)]
        self._pose = np.r_[c, 0.01, -0.01, 0.0] if not self.point_mass else np.r_[c, 0, 0, 0]
        self._pose = self._solve()

    def apply(self, lengths):
        self.lengths = np.array(lengths, dtype=float)

    def advance(self, duration):
        self._pose = self._solve()

    def measured_lengths(self):
        return self.lengths.copy()

    def pose(self):
        return self._pose.copy()

    def tension(self):
        return np.zeros(self.robot.n_cables)

    def failure(self):
        return None


class StepPath:
    """Rests at ``start`` at time 0, then at ``target``."""

    def __init__(self, start, target, duration) -> None:
        self.start, self.target, self.duration = np.asarray(start), np.asarray(target), duration

    def times(self, rate, hold=0.0):
        return np.arange(int(round((self.duration + hold) * rate)) + 1) / rate

    def position(self, time):
        t = np.asarray(time, dtype=float)[..., None]
        return np.where(t <= 0.0, self.start, self.target)


def point_mass_robot(robot):
    return robot.replace(attachments=np.zeros_like(robot.attachments))


def centre_below(robot, depth):
    return robot.anchors.mean(axis=0) - [0.0, 0.0, depth]


# ----------------------------------------------------------------------------- Jacobian
@settings(max_examples=40, deadline=None)
@given(name=st.sampled_from(sorted(ROBOTS)),
       offset=st.lists(st.floats(-0.05, 0.05), min_size=3, max_size=3),
       v=st.lists(st.floats(-0.2, 0.2), min_size=3, max_size=3))
@pytest.mark.slow  # ~1 s quiet
def test_point_mass_jacobian_matches_finite_differences(name, offset, v):
    robot = ROBOTS[name]()
    c = centre_below(robot, 0.2) + np.asarray(offset)
    v = np.asarray(v)
    ctrl = PDController(robot, ControlParams())
    eps = 1e-6
    lengths = lambda p: np.linalg.norm(p - robot.anchors, axis=1)  # noqa: E731
    fd = (lengths(c + eps * v) - lengths(c - eps * v)) / (2 * eps)
    np.testing.assert_allclose(ctrl.length_rates(c, v), fd, atol=1e-8)
    np.testing.assert_allclose(ctrl.length_rates(c, v), robot.point_mass_jacobian(c) @ v,
                               atol=1e-12)


def test_length_rate_saturation():
    robot = paper_robot()
    ctrl = PDController(robot, ControlParams(max_length_rate=0.01))
    rates = ctrl.length_rates(np.zeros(3), np.array([0.0, 0.0, 1.0]))
    assert np.all(np.abs(rates) <= 0.01 + 1e-15) and np.allclose(np.abs(rates), 0.01)


def test_speed_saturation_and_derivative():
    robot = paper_robot()
    ctrl = PDController(robot, ControlParams(kp=2.0, kd=0.5, rate=10.0, feedforward=False,
                                             max_speed=0.05))
    ctrl.reset(zero_angle_lengths(robot, np.zeros(3)))
    v0 = ctrl.velocity(np.array([0.01, 0.0, 0.0]), np.zeros(3), np.zeros(3))
    np.testing.assert_allclose(v0, [0.02, 0.0, 0.0])  # first tick: no derivative kick
    v1 = ctrl.velocity(np.array([0.02, 0.0, 0.0]), np.zeros(3), np.zeros(3))
    # kp e + kd de/dt = 2 * 0.02 + 0.5 * (0.01 * 10) = 0.09 m/s, clipped to 0.05 m/s.
    np.testing.assert_allclose(v1, [0.05, 0.0, 0.0])


# ----------------------------------------------------------------------------- the loop
@pytest.mark.parametrize("name", ROBOTS_FAST_UNEVEN)
def test_perfect_feedback_converges_to_a_constant_target(name):
    robot = point_mass_robot(ROBOTS[name]())
    start, target = centre_below(robot, 0.2), centre_below(robot, 0.17) + [0.02, -0.015, 0.0]
    params = ControlParams(rate=20.0, feedforward=False)
    plant = QuasiStaticPlant(robot, point_mass=True)
    result = track(robot, plant, StepPath(start, target, 6.0), params, feedback="true")
    assert result.completed
    err = result.errors
    assert err[0] < 1e-9 and err[1] > 0.02  # the target jumps away after the first tick
    # e decays like exp(-kp t / (1 + kd)) for the kinematic plant: ~1e-8 after 6 s.
    assert err[-1] < 1e-5
    assert np.all(np.diff(err[1:]) <= 1e-9)  # and monotonically


def test_feedback_removes_the_rigid_body_offset():
    robot = paper_robot()
    start = np.array([0.0, 0.0, 0.0])
    target = np.array([0.06, 0.02, 0.06])
    plant = QuasiStaticPlant(robot, point_mass=False)
    params = ControlParams(rate=10.0, feedforward=False)
    open_loop = track(robot, plant, StepPath(start, target, 1.0), params, feedback="open_loop")
    closed = track(robot, QuasiStaticPlant(robot, point_mass=False),
                   StepPath(start, target, 6.0), params, feedback="true")
    assert open_loop.errors[-1] > 5e-3  # the EE-size gap of Fig. 3
    assert closed.errors[-1] < 1e-4


def test_open_loop_point_mass_follows_the_helix_exactly():
    robot = point_mass_robot(paper_robot())
    helix = Helix(t_end=2.5, duration=5.0, offset=(0.0, 0.0, 0.08))
    plant = QuasiStaticPlant(robot, point_mass=True)
    result = track(robot, plant, helix, ControlParams(rate=10.0), feedback="open_loop")
    assert result.completed and result.frame.shape[0] == 51
    assert result.errors.max() < 1e-6


@pytest.mark.slow  # > 1 s
def test_larger_end_effector_gives_larger_open_loop_error():
    base = paper_robot()
    helix = Helix(t_end=2.5, duration=3.0, offset=(0.0, 0.0, 0.08))
    maxima = []
    for scale in (0.5, 1.0, 2.0):
        robot = base.replace(attachments=base.attachments * scale)
        result = track(robot, QuasiStaticPlant(robot, point_mass=False), helix,
                       ControlParams(rate=4.0), feedback="open_loop")
        maxima.append(result.errors.max())
    assert maxima[0] < maxima[1] < maxima[2]


def test_estimate_feedback_uses_the_estimator():
    robot = point_mass_robot(paper_robot())
    bias = np.array([0.002, 0.0, 0.0, 0.0, 0.0, 0.0])
    calls = []

    def estimator(lengths):
        calls.append(lengths)
        plant_view = QuasiStaticPlant(robot, point_mass=True)
        plant_view.reset(lengths)
        return plant_view.pose() + bias  # a consistently biased FK model

    target = centre_below(robot, 0.2)
    params = ControlParams(rate=10.0, feedforward=False)
    result = track(robot, QuasiStaticPlant(robot, point_mass=True),
                   StepPath(target, target, 5.0), params, feedback="estimate",
                   estimator=estimator)
    assert len(calls) == result.frame.shape[0]
    # The loop drives the *estimate* to the target, so the true position ends off by the bias.
    final = result.frame.iloc[-1]
    np.testing.assert_allclose([final.x, final.y, final.z], target - bias[:3], atol=2e-5)
    np.testing.assert_allclose([final.x_hat, final.y_hat, final.z_hat], target, atol=2e-5)


# ----------------------------------------------------------------------------- bad input
def test_lengths_below_geometry_stop_the_run_with_time_and_point():
    robot = point_mass_robot(paper_robot())
    target = centre_below(robot, 0.2)

    def broken_estimator(lengths):
        return np.r_[target - [0.0, 0.0, 0.5], 0.0, 0.0, 0.0]  # always "far too low"

    params = ControlParams(rate=10.0, feedforward=False, kp=0.5)
    path = StepPath(target, target, 10.0)
    result = track(robot, QuasiStaticPlant(robot, point_mass=True), path, params,
                   feedback="estimate", estimator=broken_estimator)
    assert not result.completed
    assert "cannot both reach" in result.reason or "minimum length" in result.reason
    assert 0 < result.stop_time < 10.0
    np.testing.assert_allclose(result.stop_point, target)
    assert result.frame.shape[0] < 101  # truncated at the stop
    assert result.frame.attrs["tracking"]["completed"] is False
    with pytest.raises(TrackingStopped, match="tracking stopped at time"):
        track(robot, QuasiStaticPlant(robot, point_mass=True), path, params,
              feedback="estimate", estimator=broken_estimator, strict=True)


def test_min_length_and_training_box():
    robot = paper_robot()
    lengths = zero_angle_lengths(robot, np.zeros(3))
    assert LengthCheck(robot).violation(lengths) is None
    assert "minimum length" in LengthCheck(robot, min_length=0.4).violation(lengths)
    box = np.vstack([lengths + 0.01, lengths + 0.02])
    assert "trained on" in LengthCheck(robot, box=box).violation(lengths)
    assert "not finite" in LengthCheck(robot).violation(lengths * np.nan)
    with pytest.raises(ValueError, match="box"):
        LengthCheck(robot, box=np.zeros((2, 3)))


def test_path_leaving_the_workspace_raises_before_the_run():
    robot = paper_robot()
    helix = Helix(t_end=7.0, duration=7.0, time_law="linear")  # climbs above the anchors
    with pytest.raises(PathOutsideWorkspace, match="leaves the workspace at time"):
        track(robot, QuasiStaticPlant(robot, point_mass=False), helix,
              ControlParams(rate=10.0), feedback="open_loop")


def test_abort_error():
    robot = point_mass_robot(paper_robot())
    start = centre_below(robot, 0.2)
    path = StepPath(start, start + [0.05, 0.0, 0.0], 2.0)
    result = track(robot, QuasiStaticPlant(robot, point_mass=True), path,
                   ControlParams(rate=10.0, abort_error=0.01, feedforward=False),
                   feedback="true")
    assert not result.completed and "abort_error" in result.reason
    assert result.stop_time == pytest.approx(0.1)


@pytest.mark.parametrize("kwargs, key", [
    ({"rate": 0.0}, "rate"), ({"kp": -1.0}, "kp"), ({"hold": float("nan")}, "hold")])
def test_bad_params_name_the_key(kwargs, key):
    with pytest.raises(ValueError, match=f"control.{key}"):
        ControlParams(**kwargs)


def test_bad_feedback_mode():
    robot = paper_robot()
    with pytest.raises(ValueError, match="feedback"):
        track(robot, QuasiStaticPlant(robot, True), Helix(), ControlParams(), feedback="magic")
    with pytest.raises(ValueError, match="estimator"):
        track(robot, QuasiStaticPlant(robot, True), Helix(), ControlParams())


def test_params_from_config_ignore_the_path():
    p = ControlParams.from_config({"rate": 200, "kp": 3.4, "kd": 0.1, "helix": {"t_end": 2}})
    assert p.rate == 200.0 and p.dt == 0.005


def test_log_round_trips_through_parquet(tmp_path):
    robot = point_mass_robot(paper_robot())
    start = centre_below(robot, 0.2)
    result = track(robot, QuasiStaticPlant(robot, point_mass=True),
                   StepPath(start, start + [0.05, 0.0, 0.0], 2.0),
                   ControlParams(rate=10.0, abort_error=0.01, feedforward=False),
                   feedback="true")
    path = tmp_path / "log.parquet"
    result.to_parquet(path)
    back = TrackingResult.from_parquet(path)
    pd.testing.assert_frame_equal(back.frame, result.frame, check_exact=True)
    assert (back.completed, back.reason, back.stop_time) == (False, result.reason, 0.1)
    np.testing.assert_array_equal(back.stop_point, result.stop_point)
    assert path.read_bytes() == _rewritten(result, tmp_path)  # same bytes every time


def _rewritten(result, tmp_path):
    other = tmp_path / "again.parquet"
    result.to_parquet(other)
    return other.read_bytes()


def test_summary_units():
    frame = pd.DataFrame({"x": [0.0, 0.003], "y": [0.0, 0.004], "z": [0.0, 0.0],
                          "x_d": [0.0, 0.0], "y_d": [0.0, 0.0], "z_d": [0.0, 0.0]})
    s = TrackingResult(frame=frame).summary(extent=0.5)
    assert s["max_error_mm"] == pytest.approx(5.0)
    assert s["final_error_mm"] == pytest.approx(5.0)
    assert s["rms_error_mm"] == pytest.approx(np.sqrt(12.5))
    assert s["max_error_pct"] == pytest.approx(1.0)


def test_training_region_and_scaled_end_effector():
    L = np.array([[0.3, 0.31], [0.32, 0.29]])
    P = np.array([[0.0, 0.1, 0.2, 0.0, 0.0, 0.0], [0.01, -0.1, 0.25, 0.0, 0.0, 0.0]])
    lengths, positions = training_region(L, P, margin=0.01)
    np.testing.assert_allclose(lengths, [[0.29, 0.28], [0.33, 0.32]])
    np.testing.assert_allclose(positions, [[0.0, -0.1, 0.2], [0.01, 0.1, 0.25]])
    robot = paper_robot()
    big = scaled_end_effector(robot, 0.10, 0.04)
    np.testing.assert_allclose(big.attachments, robot.attachments * 2.5)
    assert big.mass == robot.mass and np.all(big.inertia == robot.inertia)
    assert np.all(scaled_end_effector(robot, 0.0, 0.04).attachments == 0)
    with pytest.raises(ValueError, match="diameter"):
        scaled_end_effector(robot, -0.01, 0.04)


def test_static_gap_is_the_distance_from_rest_and_nan_without_a_rest(any_robot):
    """TrackingResult.static_gaps: zero where the EE hangs at rest, the offset where it does
    not, NaN where the measured lengths admit no pose."""
    from cablefk.physics.exact import solve_exact

    centre = any_robot.anchors.mean(axis=0) - [0.0, 0.0, 0.15]
    lengths = any_robot.ik(np.r_[centre, 0.0, 0.0, 0.0])
    rest = solve_exact(any_robot, lengths, np.r_[centre, 0.0, 0.0, 0.0])["pose"][0]
    moved = rest + [0.0, 0.002, 0.0, 0.0, 0.0, 0.0]
    short = np.full(any_robot.n_cables, 1e-3)   # far too short for the EE to fit
    rows = np.vstack([np.r_[rest, lengths], np.r_[moved, lengths], np.r_[rest, short]])
    names = ["x", "y", "z", "alpha", "beta", "gamma"]
    names += [f"lm{i + 1}" for i in range(any_robot.n_cables)]
    gaps = TrackingResult(frame=pd.DataFrame(rows, columns=names)).static_gaps(any_robot)
    assert gaps[0] == pytest.approx(0.0, abs=1e-9)
    assert gaps[1] == pytest.approx(0.002, abs=1e-9)
    assert np.isnan(gaps[2])
