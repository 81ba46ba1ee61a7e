"""PD position control of the cable robot along a desired path (the loop of Fig. 12).

Wiring (docs/PAPER.md section 4; section 8 item 11 leaves it open, this is the decision):

    e      = p_d - c_hat                               position error, m
    v_cmd  = v_ff + kp e + kd de/dt                    Cartesian velocity command, m/s
    dL/dt  = J_pm(c_hat) v_cmd                         cable-length rates, m/s
    L_cmd += dt dL/dt                                  integrated and sent to the winches

``c_hat`` is the feedback position (the FK model's estimate from the measured lengths, or
the true position for the controller's own limit), ``J_pm`` the point-mass Jacobian of the
paper's eq. J (``b_i = 0``, rows ``(c - a_i)^T / ||c - a_i||``), ``kp`` in 1/s, ``kd``
dimensionless, ``de/dt`` a backward difference over one control period and ``v_ff`` the
optional feedforward of the desired velocity (the secant to the next desired point).

The plant is anything with the small :class:`Plant` interface; :class:`MujocoPlant` is the
full 6-DOF rigid body of :mod:`cablefk.physics.sim` with slack-able cables, stepped in time (its
dynamics, not its settled equilibria). :func:`track` runs one experiment and returns a
:class:`TrackingResult` whose log holds desired, estimated and true pose, lengths and
tensions per tick. Bad input (a path point the robot cannot hold, commanded lengths below
what the geometry allows, a plant that blows up) stops the run: :func:`track` returns a
flagged, truncated log naming the time and the point, or raises with ``strict=True``.
"""

from __future__ import annotations

import dataclasses
import math
import time as _time
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from cablefk.control.path import Helix, StoppedAt, check_path
from cablefk.control.plant import MujocoPlant, Plant, plant_limits
from cablefk.data.dataset import POSE_COLUMNS
from cablefk.model.robot import Robot, angles_from_rotation

FloatArray = NDArray[np.float64]

#: Feedback modes of :func:`track`.
FEEDBACK_MODES = ("estimate", "true", "open_loop")



class TrackingStopped(StoppedAt, RuntimeError):
    """A tracking run stopped on bad input or a failing plant (raised with ``strict=True``).

    Attributes:
        time: time at which it stopped, s.
        point: ``(3,)`` desired position at that time, m.
        reason: what happened.
    """

    TEMPLATE = "tracking stopped at time {time} s, desired point {point} m"


@dataclasses.dataclass(frozen=True)
class ControlParams:
    """Settings of the PD loop (the ``control`` config section, without the path).

    Attributes:
        rate: control rate, Hz (one tick every ``1 / rate`` s).
        kp: proportional gain, 1/s (velocity command per metre of error).
        kd: derivative gain, dimensionless (velocity command per m/s of error rate).
        feedforward: add the desired velocity to the PD output.
        max_speed: bound on ``|v_cmd|``, m/s (0: unbounded).
        max_length_rate: bound on each ``|dL_i/dt|``, m/s (0: unbounded).
        min_length: shortest cable length the winches can command, m.
        abort_error: stop when ``|p_d - c_hat|`` exceeds this, m (0: never).
        hold: time the loop keeps running at the path's end point, s.
        settle_time: time the plant rests at the start lengths before the run, s.
    """

    rate: float = 100.0
    kp: float = 3.4
    kd: float = 0.1
    feedforward: bool = True
    max_speed: float = 0.0
    max_length_rate: float = 0.0
    min_length: float = 0.0
    abort_error: float = 0.0
    hold: float = 0.0
    settle_time: float = 0.0

    def __post_init__(self) -> None:
        fields = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        for name, value in fields.items():
            if name == "feedforward":
                continue
            if not np.isfinite(float(value)) or float(value) < 0:
                raise ValueError(f"control.{name}: must be a finite number >= 0, got {value}")
            object.__setattr__(self, name, float(value))
        if self.rate <= 0:
            raise ValueError(f"control.rate: must be positive (Hz), got {self.rate}")
        object.__setattr__(self, "feedforward", bool(self.feedforward))

    @property
    def dt(self) -> float:
        """Control period, s."""
        return 1.0 / self.rate

    @classmethod
    def from_config(cls, cfg: Mapping[str, Any]) -> ControlParams:
        """Build from the ``control`` config section (the ``helix`` sub-section is ignored)."""
        names = {f.name for f in dataclasses.fields(cls)}
        return cls(**{k: v for k, v in cfg.items() if k in names})

    def replace(self, **changes: Any) -> ControlParams:
        """A copy with some settings changed."""
        return dataclasses.replace(self, **changes)


class PDController:
    """The PD + point-mass Jacobian + integrator part of Fig. 12 (no estimator, no plant).

    Call :meth:`reset` with the starting lengths, then :meth:`step` once per tick. The tick
    works on Python floats: for a handful of cables that is several times faster than numpy
    on 3-vectors, and the controller must fit a real-time budget (<= 50 us per tick).
    """

    def __init__(self, robot: Robot, params: ControlParams) -> None:
        self.robot = robot
        self.params = params
        self._anchors = [tuple(a) for a in robot.anchors.tolist()]
        self._lengths: list[float] = [math.nan] * robot.n_cables
        self._e_prev: tuple[float, float, float] | None = None
        self._kd_rate = params.kd * params.rate

    @property
    def lengths(self) -> FloatArray:
        """Current commanded lengths ``(n,)``, m."""
        return np.array(self._lengths)

    def reset(self, lengths: ArrayLike) -> None:
        """Start from commanded ``lengths`` ``(n,)`` m, with no error history."""
        arr = np.asarray(self.robot.check_lengths(lengths), dtype=float)
        if arr.shape != (self.robot.n_cables,):
            raise ValueError(f"lengths: expected shape ({self.robot.n_cables},), "
                             f"got {arr.shape}")
        self._lengths = arr.tolist()
        self._e_prev = None

    def velocity(self, desired: ArrayLike, desired_velocity: ArrayLike,
                 position: ArrayLike) -> FloatArray:
        """Cartesian velocity command ``(3,)`` m/s; updates the error history."""
        return np.array(self._velocity(_floats3(desired), _floats3(desired_velocity),
                                       _floats3(position)))

    def _velocity(self, desired, ff, position) -> tuple[float, float, float]:
        p = self.params
        kp = p.kp
        ex, ey, ez = (desired[0] - position[0], desired[1] - position[1],
                      desired[2] - position[2])
        vx, vy, vz = kp * ex, kp * ey, kp * ez
        prev = self._e_prev
        # The derivative starts at zero: the first tick has no previous error to difference.
        if prev is not None:
            kd = self._kd_rate
            vx += kd * (ex - prev[0])
            vy += kd * (ey - prev[1])
            vz += kd * (ez - prev[2])
        self._e_prev = (ex, ey, ez)
        if p.feedforward:
            vx, vy, vz = vx + ff[0], vy + ff[1], vz + ff[2]
        bound = p.max_speed
        if bound > 0:
            norm = math.sqrt(vx * vx + vy * vy + vz * vz)
            if norm > bound:
                scale = bound / norm
                vx, vy, vz = vx * scale, vy * scale, vz * scale
        return vx, vy, vz

    def length_rates(self, position: ArrayLike, v: ArrayLike) -> FloatArray:
        """``dL/dt = J_pm(position) v`` ``(n,)`` m/s, each clipped to ``max_length_rate``."""
        return np.array(self._rates(_floats3(position), _floats3(v)))

    def _rates(self, position, v) -> list[float]:
        px, py, pz = position
        vx, vy, vz = v
        bound = self.params.max_length_rate
        out = []
        for ax, ay, az in self._anchors:
            qx, qy, qz = px - ax, py - ay, pz - az
            dist = math.sqrt(qx * qx + qy * qy + qz * qz)
            if dist == 0.0:
                raise ValueError(f"position: {list(position)} coincides with an anchor")
            rate = (qx * vx + qy * vy + qz * vz) / dist  # row e_i of eq. J times v
            if bound > 0:
                rate = min(max(rate, -bound), bound)
            out.append(rate)
        return out

    def step(self, desired: ArrayLike, desired_velocity: ArrayLike,
             position: ArrayLike) -> FloatArray:
        """One tick: PD on the position error, Jacobian, Euler integration.

        Args:
            desired: ``(3,)`` desired position at this tick, m.
            desired_velocity: ``(3,)`` feedforward velocity, m/s (ignored if disabled).
            position: ``(3,)`` feedback position, m.

        Returns:
            ``(n,)`` the new commanded lengths, m (also kept in :attr:`lengths`).
        """
        pos = _floats3(position)
        v = self._velocity(_floats3(desired), _floats3(desired_velocity), pos)
        dt = self.params.dt
        self._lengths = [L + dt * r for L, r in zip(self._lengths, self._rates(pos, v),
                                                    strict=True)]
        return np.array(self._lengths)


def _floats3(x: Any) -> list[float]:
    """Three Python floats from a length-3 array or sequence."""
    values = x.tolist() if isinstance(x, np.ndarray) else [float(v) for v in x]
    if len(values) != 3:
        raise ValueError(f"expected 3 values, got {len(values)}")
    return values


class LengthCheck:
    """Detects commanded lengths that no pose of the robot can take.

    Two cables ``i, j`` whose anchors are farther apart than ``L_i + L_j + |b_i - b_j|``
    cannot both reach the EE; a cable shorter than ``min_length`` cannot be commanded; and,
    if ``box`` is given, lengths outside it leave the region the FK model was trained on.
    """

    def __init__(self, robot: Robot, min_length: float = 0.0,
                 box: ArrayLike | None = None) -> None:
        n = robot.n_cables
        i, j = np.triu_indices(n, k=1)
        gap = np.linalg.norm(robot.anchors[i] - robot.anchors[j], axis=1)
        span = np.linalg.norm(robot.attachments[i] - robot.attachments[j], axis=1)
        # Plain floats: the check runs every tick.
        self._pairs = list(zip(i.tolist(), j.tolist(), (gap - span).tolist(), strict=True))
        self.min_length = float(min_length)
        self.box = None if box is None else np.asarray(box, dtype=float)
        if self.box is not None and self.box.shape != (2, n):
            raise ValueError(f"box: expected shape (2, {n}) [lower, upper] lengths, "
                             f"got {self.box.shape}")
        self._box = None if self.box is None else self.box.tolist()

    def violation(self, lengths: ArrayLike) -> str | None:
        """``None`` if ``lengths`` ``(n,)`` are feasible, otherwise what is wrong."""
        L = np.asarray(lengths, dtype=float).tolist()
        if not all(math.isfinite(v) for v in L):
            return f"commanded lengths are not finite: {L}"
        for k, v in enumerate(L):
            if v <= 0.0 or v < self.min_length:
                return (f"cable {k + 1} commanded to {v:.5f} m, below the minimum length "
                        f"{self.min_length:.5f} m")
        for i, j, need in self._pairs:
            if L[i] + L[j] < need:
                return (f"cables {i + 1} and {j + 1} commanded to {L[i]:.5f} and {L[j]:.5f} m "
                        f"cannot both reach the end-effector: their anchors need {need:.5f} m "
                        "together")
        if self._box is not None:
            lo, hi = self._box
            for k, v in enumerate(L):
                if v < lo[k] or v > hi[k]:
                    return (f"cable {k + 1} commanded to {v:.5f} m, outside the range "
                            f"{lo[k]:.5f} .. {hi[k]:.5f} m the FK model was trained on")
        return None


@dataclasses.dataclass(frozen=True)
class TrackingSetup:
    """What every helix-tracking run of the pipeline is built from, read from the config once.

    Attributes:
        robot: the nominal robot (config section ``robot``).
        helix: the desired path (``control.helix``).
        params: the PD loop (``control``).
        sim_params: :class:`cablefk.physics.sim.SimParams` of the MuJoCo plant (``sim``).
        limits: the plant's failure limits (:func:`plant_limits` of ``control``).
        box_margin: widening of the FK model's training length box, m
            (``control.training_box_margin``, see :func:`training_region`).
    """

    robot: Robot
    helix: Helix
    params: ControlParams
    sim_params: Any
    limits: dict[str, float]
    box_margin: float

    @classmethod
    def from_config(cls, robot: Mapping[str, Any], control: Mapping[str, Any],
                    sim: Mapping[str, Any] | None) -> TrackingSetup:
        """Build from the config sections ``robot``, ``control`` and ``sim``."""
        from cablefk.physics.sim import SimParams

        return cls(robot=Robot.from_config(robot), helix=Helix.from_config(control["helix"]),
                   params=ControlParams.from_config(control),
                   sim_params=SimParams.from_config(sim), limits=plant_limits(control),
                   box_margin=float(control["training_box_margin"]))

    def plant(self, robot: Robot | None = None) -> MujocoPlant:
        """A :class:`MujocoPlant` of ``robot`` (default: the nominal one) with these settings."""
        return MujocoPlant(self.robot if robot is None else robot, sim_params=self.sim_params,
                           **self.limits)

    def training_boxes(self, lengths: ArrayLike,
                       positions: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """:func:`training_region` of the FK model's training data, with :attr:`box_margin`."""
        return training_region(lengths, positions, self.box_margin)


@dataclasses.dataclass
class TrackingResult:
    """The log of one run and how it ended.

    Attributes:
        frame: one row per tick: ``time`` (s); desired ``x_d, y_d, z_d`` (m); estimated pose
            ``x_hat .. gamma_hat`` (m, rad; NaN without an estimator); true pose
            ``x .. gamma``; commanded lengths ``l1..ln`` (m) the plant holds at this tick
            (the next command is computed from this row); measured lengths ``lm1..lmn``;
            tensions ``tension1..n`` (N); ``extrapolated`` (nullable bool): the
            feedback's estimate was outside the estimator's domain (see :func:`track`).
        completed: the run reached its end.
        reason: why it stopped early ("" when completed).
        stop_time: time of the stop, s (NaN when completed).
        stop_point: ``(3,)`` desired point at the stop, m (NaN when completed).
        seconds: wall-clock time of the loop, s.
    """

    frame: pd.DataFrame
    completed: bool = True
    reason: str = ""
    stop_time: float = float("nan")
    stop_point: FloatArray = dataclasses.field(default_factory=lambda: np.full(3, np.nan))
    seconds: float = 0.0

    @property
    def errors(self) -> FloatArray:
        """Distance ``(m,)`` m between the true and the desired position at each tick."""
        return path_errors(self.frame)

    def summary(self, extent: float) -> dict[str, float]:
        """Max, RMS and final error (mm) and the max as % of ``extent`` (m)."""
        err = self.errors
        if err.size == 0:
            return {"max_error_mm": np.nan, "rms_error_mm": np.nan, "final_error_mm": np.nan,
                    "max_error_pct": np.nan}
        return {"max_error_mm": 1e3 * float(err.max()),
                "rms_error_mm": 1e3 * float(np.sqrt(np.mean(err**2))),
                "final_error_mm": 1e3 * float(err[-1]),
                "max_error_pct": 100.0 * float(err.max()) / extent}

    def status(self) -> dict[str, Any]:
        """How the run ended, as plain values (stored with the log; no wall-clock time, so
        two runs of one config write the same bytes)."""
        return {"completed": self.completed, "reason": self.reason,
                "stop_time": self.stop_time, "stop_point": np.asarray(self.stop_point).tolist()}

    def to_parquet(self, path: Any) -> None:
        """Write the log (status in the Parquet metadata), atomically."""
        from cablefk.files import atomic_path

        frame = self.frame.copy()
        frame.attrs = {"tracking": self.status()}
        with atomic_path(path) as tmp:
            frame.to_parquet(tmp, index=False)

    @classmethod
    def from_parquet(cls, path: Any) -> TrackingResult:
        """Read a log written by :meth:`to_parquet`."""
        frame = pd.read_parquet(path)
        status = frame.attrs.get("tracking")
        if status is None:
            raise ValueError(f"path: {path} is not a tracking log (no 'tracking' metadata)")
        return cls(frame=frame, completed=bool(status["completed"]), reason=status["reason"],
                   stop_time=float(status["stop_time"]),
                   stop_point=np.asarray(status["stop_point"], dtype=float))

    @property
    def estimate_errors(self) -> FloatArray:
        """Distance ``(m,)`` m between the estimated and the true position at each tick."""
        return _row_distances(self.frame, ["x_hat", "y_hat", "z_hat"], ["x", "y", "z"])

    def static_gaps(self, robot: Robot) -> FloatArray:
        """Distance ``(m,)`` m between the true position and the rest position of the measured
        lengths at each tick: the lowest equilibrium of eq. 5 (:func:`cablefk.physics.exact.
        solve_exact`, started from the true pose), NaN where that solve gives no position
        (status ``infeasible`` or ``failed``).

        This is how far the moving EE is from where it would hang at rest: the floor of the
        error of any static FK fed with these lengths, however exact.
        """
        from cablefk.physics.exact import solve_exact

        n = robot.n_cables
        lengths = self.frame[[f"lm{i + 1}" for i in range(n)]].to_numpy()
        true = self.frame[list(POSE_COLUMNS)].to_numpy()
        if len(lengths) == 0:
            return np.zeros(0)
        sol = solve_exact(robot, lengths, true)
        gaps = np.linalg.norm(sol["pose"][:, :3] - true[:, :3], axis=1)
        return np.where(np.isin(sol["status"], ("exact", "neutral")), gaps, np.nan)


def path_errors(frame: pd.DataFrame) -> FloatArray:
    """Distance ``(m,)`` m between the true ``x, y, z`` and the desired ``x_d, y_d, z_d`` of
    each row of a path log (a :class:`TrackingResult` frame or any table with those columns)."""
    return _row_distances(frame, ["x", "y", "z"], ["x_d", "y_d", "z_d"])


def _row_distances(frame: pd.DataFrame, a: list[str], b: list[str]) -> FloatArray:
    """Euclidean distance ``(m,)`` between the points in columns ``a`` and ``b`` per row."""
    d = frame[a].to_numpy() - frame[b].to_numpy()
    return np.linalg.norm(d, axis=1)


class _Log:
    """Preallocated per-tick arrays, turned into a DataFrame at the end."""

    def __init__(self, m: int, n: int) -> None:
        self.k = 0
        self.time = np.full(m, np.nan)
        self.desired = np.full((m, 3), np.nan)
        self.estimate = np.full((m, 6), np.nan)
        self.true = np.full((m, 6), np.nan)
        self.rotation: FloatArray | None = None  # (m, 3, 3) when the plant gives matrices
        self.commanded = np.full((m, n), np.nan)
        self.measured = np.full((m, n), np.nan)
        self.tension = np.full((m, n), np.nan)

    def frame(self) -> pd.DataFrame:
        k, n = self.k, self.commanded.shape[1]
        if self.rotation is not None and k:
            # Angles read off the logged rotation matrices, all at once.
            self.true[:k, 3:] = angles_from_rotation(self.rotation[:k])
        cols: dict[str, FloatArray] = {"time": self.time[:k]}
        for j, name in enumerate("xyz"):
            cols[f"{name}_d"] = self.desired[:k, j]
        for j, name in enumerate(POSE_COLUMNS):
            cols[f"{name}_hat"] = self.estimate[:k, j]
        for j, name in enumerate(POSE_COLUMNS):
            cols[name] = self.true[:k, j]
        for prefix, arr in (("l", self.commanded), ("lm", self.measured),
                            ("tension", self.tension)):
            for i in range(n):
                cols[f"{prefix}{i + 1}"] = arr[:k, i]
        return pd.DataFrame(cols)


def training_region(lengths: ArrayLike, positions: ArrayLike,
                    margin: float = 0.0) -> tuple[FloatArray, FloatArray]:
    """Boxes of the FK model's training data: lengths ``(2, n)`` (widened by ``margin`` m)
    and positions ``(2, 3)``, each ``[lower, upper]``, from ``(m, n)`` lengths and ``(m, 3+)``
    poses."""
    L = np.asarray(lengths, dtype=float)
    P = np.asarray(positions, dtype=float)[:, :3]
    if L.ndim != 2 or L.shape[0] == 0 or P.shape[0] != L.shape[0]:
        raise ValueError(f"lengths, positions: expected (m, n) and (m, 3) with m > 0, got "
                         f"{L.shape} and {P.shape}")
    if not np.isfinite(margin) or margin < 0:
        raise ValueError(f"margin: must be >= 0 (m), got {margin}")
    return (np.vstack([L.min(axis=0) - margin, L.max(axis=0) + margin]),
            np.vstack([P.min(axis=0), P.max(axis=0)]))


def scaled_end_effector(robot: Robot, diameter: float, reference_diameter: float) -> Robot:
    """The robot with an EE of ``diameter`` m: attachments ``b_i * diameter / reference``.

    The robot's own EE has ``reference_diameter``; mass and inertia stay as they are, so only
    the lever arms of the cables change (the Fig. 3 study). ``diameter = 0`` is a point mass.
    """
    if not np.isfinite(diameter) or diameter < 0:
        raise ValueError(f"diameter: must be >= 0 (m), got {diameter}")
    if not np.isfinite(reference_diameter) or reference_diameter <= 0:
        raise ValueError(f"reference_diameter: must be positive (m), got {reference_diameter}")
    return robot.replace(attachments=robot.attachments * (diameter / reference_diameter))


def zero_angle_lengths(robot: Robot, points: ArrayLike) -> FloatArray:
    """IK lengths ``(..., n)`` m of positions ``(..., 3)`` at zero angles (eq. 1)."""
    p = np.asarray(points, dtype=float)
    return robot.ik(np.concatenate([p, np.zeros(p.shape[:-1] + (3,))], axis=-1))


def track(robot: Robot, plant: Plant, path: Any, params: ControlParams,
          feedback: str = "estimate",
          estimator: Callable[[FloatArray], FloatArray] | None = None,
          length_box: ArrayLike | None = None, position_box: ArrayLike | None = None,
          strict: bool = False, domain: Callable[[FloatArray], Any] | None = None
          ) -> TrackingResult:
    """Run the loop of Fig. 12 along ``path`` on ``plant``; log every tick.

    Args:
        robot: the robot model the controller knows (IK, Jacobian, geometry checks).
        plant: the simulated or emulated robot.
        path: desired path with ``position(time)``, ``times(rate, hold)`` (e.g. a
            :class:`cablefk.control.path.Helix`).
        params: the controller settings.
        feedback: ``"estimate"`` (the estimator's position from the measured lengths),
            ``"true"`` (the plant's true position: the controller's own limit) or
            ``"open_loop"`` (the IK lengths of the desired point at zero angles, no feedback).
        estimator: measured lengths ``(n,)`` -> pose ``(6,)``; required for ``"estimate"``,
            otherwise only logged.
        length_box: optional ``(2, n)`` range of lengths the estimator was trained on; a
            command outside stops the run.
        position_box: optional ``(2, 3)`` box (m) every desired point must lie in.
        strict: raise :class:`TrackingStopped` instead of returning a flagged, truncated log.
        domain: measured lengths ``(k, n)`` -> ``(k,)`` bool, True where the estimator
            extrapolates (e.g. :meth:`cablefk.learn.fk.FKModel.extrapolated`); default: the
            ``extrapolated`` method of the object whose bound method ``estimator`` is (an
            ``FKModel.predict``). Evaluated on the logged ticks after the loop (no cost per
            tick) into the column ``extrapolated``; NA where nothing judged the feedback
            (no domain, or feedback other than ``"estimate"``).

    Raises:
        PathOutsideWorkspace: before the run, if a desired point cannot be held by the cables
            or lies outside ``position_box`` (the message names the time and the point).
    """
    if feedback not in FEEDBACK_MODES:
        raise ValueError(f"feedback: expected one of {FEEDBACK_MODES}, got {feedback!r}")
    if feedback == "estimate" and estimator is None:
        raise ValueError("estimator: required when feedback is 'estimate'")
    times = path.times(params.rate, params.hold)
    desired = np.asarray(path.position(times), dtype=float)
    check_path(robot, times, desired, box=position_box)
    # Feedforward as the secant to the next desired point: exact for the discrete loop.
    ff = np.zeros_like(desired)
    ff[:-1] = np.diff(desired, axis=0) * params.rate
    check = LengthCheck(robot, params.min_length, length_box)
    start = zero_angle_lengths(robot, desired[0])
    log = _Log(times.size, robot.n_cables)
    stop = check.violation(start)
    if stop is None:
        plant.reset(start, params.settle_time)
        controller = PDController(robot, params)
        controller.reset(start)
        t0 = _time.perf_counter()
        stop, k = _loop(robot, plant, controller, check, times, desired, ff, feedback,
                        estimator, params, log)
        seconds = _time.perf_counter() - t0
    else:
        k, seconds = 0, 0.0
    frame = log.frame()
    if domain is None:
        domain = getattr(getattr(estimator, "__self__", None), "extrapolated", None)
    frame["extrapolated"] = _extrapolated_ticks(
        domain if feedback == "estimate" else None,
        frame[[f"lm{i + 1}" for i in range(robot.n_cables)]].to_numpy())
    result = TrackingResult(frame=frame, seconds=seconds)
    if stop is not None:
        result.completed, result.reason = False, stop
        result.stop_time, result.stop_point = float(times[k]), desired[k].copy()
        if strict:
            raise TrackingStopped(times[k], desired[k], stop)
    result.frame.attrs = {"tracking": result.status()}
    return result


def _extrapolated_ticks(domain: Callable[[FloatArray], Any] | None,
                        measured: FloatArray) -> pd.Series:
    """Nullable bools ``(k,)``: the domain's verdict on each tick's measured lengths; NA
    without a domain and where the lengths are not finite and positive (nothing to judge)."""
    out = pd.array([pd.NA] * len(measured), dtype="boolean")
    if domain is None or len(measured) == 0:
        return pd.Series(out)
    ok = np.all(np.isfinite(measured), axis=1) & np.all(measured > 0, axis=1)
    if ok.any():
        out[ok] = np.asarray(domain(measured[ok]), dtype=bool)
    return pd.Series(out)


def _loop(robot: Robot, plant: Plant, controller: PDController, check: LengthCheck,
          times: FloatArray, desired: FloatArray, ff: FloatArray, feedback: str,
          estimator: Callable[[FloatArray], FloatArray] | None, params: ControlParams,
          log: _Log) -> tuple[str | None, int]:
    """The tick loop; returns (stop reason or None, index of the last logged tick)."""
    nan6 = np.full(6, np.nan)
    commanded = controller.lengths
    last = times.size - 1
    open_loop = zero_angle_lengths(robot, desired) if feedback == "open_loop" else None
    des, vel = desired.tolist(), ff.tolist()
    parts = getattr(plant, "pose_parts", None)
    if parts is not None:
        log.rotation = np.full((times.size, 3, 3), np.nan)
    abort = params.abort_error
    for k in range(times.size):
        measured = plant.measured_lengths()
        estimate = np.asarray(estimator(measured), dtype=float) if estimator else nan6
        if parts is not None:
            log.true[k, :3], log.rotation[k] = parts()
        else:
            log.true[k] = plant.pose()
        log.time[k], log.desired[k], log.estimate[k] = times[k], desired[k], estimate
        log.commanded[k], log.measured[k], log.tension[k] = commanded, measured, plant.tension()
        log.k = k + 1
        failure = plant.failure()
        if failure:
            return f"plant failure: {failure}", k
        if feedback == "open_loop":
            if k == last:
                return None, k
            commanded = open_loop[k + 1]
        else:
            position = (estimate[:3] if feedback == "estimate" else log.true[k, :3]).tolist()
            if not all(math.isfinite(v) for v in position):
                return f"feedback position is not finite ({feedback})", k
            if abort > 0:
                gap = math.dist(des[k], position)
                if gap > abort:
                    return (f"position error {gap * 1e3:.2f} mm exceeds control.abort_error "
                            f"{abort * 1e3:.2f} mm"), k
            if k == last:
                return None, k
            commanded = controller.step(des[k], vel[k], position)
        problem = check.violation(commanded)
        if problem:
            return problem, k
        plant.apply(commanded)
        plant.advance(params.dt)
    return None, last
