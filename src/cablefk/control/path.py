"""The desired path of the control experiments: the paper's conical helix (eq. H).

``x = c t sin t + x0``, ``y = c t cos t + y0``, ``z = c t + z0`` with the coefficient
``c = 0.05`` m/rad (docs/PAPER.md eq. H). The paper gives neither the range of the parameter
``t`` nor its timing, so both come from config: ``t`` runs from ``t_start`` to ``t_end``
over ``duration`` seconds under a time law (``linear``: constant ``dt/dtime``;
``quintic``: rest to rest, zero velocity and acceleration at both ends). The offset
``[x0, y0, z0]`` (m) places the helix inside the workspace the FK model was trained on.

Before a run, :func:`check_path` verifies that every desired point can be held by the
cables at all (a point-mass static equilibrium with non-negative tensions exists) and lies
inside an optional box (the FK model's training region); a point that fails raises
:class:`PathOutsideWorkspace` naming the time and the point.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cablefk.model.robot import Robot

FloatArray = NDArray[np.float64]

TIME_LAWS = ("linear", "quintic")


class StoppedAt:
    """Mixin for errors that name where along a path something failed.

    Subclasses set ``TEMPLATE`` with ``{time}`` (s, 3 decimals) and ``{point}`` (m, rounded to
    5 decimals) fields; the reason follows after a colon.

    Attributes:
        time: time of the failing point, s.
        point: ``(3,)`` the desired position at that time, m.
        reason: what failed.
    """

    TEMPLATE = "at time {time} s, point {point} m"

    def __init__(self, time: float, point: ArrayLike, reason: str) -> None:
        self.time = float(time)
        self.point = np.asarray(point, dtype=float)
        self.reason = reason
        where = self.TEMPLATE.format(time=f"{self.time:.3f}",
                                     point=np.round(self.point, 5).tolist())
        super().__init__(f"{where}: {reason}")


class PathOutsideWorkspace(StoppedAt, ValueError):
    """A desired point the robot cannot hold, or outside the allowed box."""

    TEMPLATE = "desired path leaves the workspace at time {time} s, point {point} m"


def _time_law(u: FloatArray, law: str) -> tuple[FloatArray, FloatArray]:
    """Progress ``s(u)`` in [0, 1] and its derivative ``ds/du`` for ``u`` clipped to [0, 1]."""
    inside = (u > 0.0) & (u < 1.0)
    uc = np.clip(u, 0.0, 1.0)
    if law == "linear":
        return uc, inside.astype(float)
    s = uc**3 * (10.0 - 15.0 * uc + 6.0 * uc**2)
    ds = 30.0 * uc**2 * (1.0 - uc) ** 2
    return s, np.where(inside, ds, 0.0)


@dataclasses.dataclass(frozen=True)
class Helix:
    """The conical helix of eq. H with its timing.

    Attributes:
        coefficient: ``c`` in m/rad.
        t_start: first value of the helix parameter ``t``, rad.
        t_end: last value of ``t``, rad.
        duration: time to go from ``t_start`` to ``t_end``, s.
        offset: ``(3,)`` translation ``[x0, y0, z0]`` added to eq. H, m.
        time_law: ``"linear"`` or ``"quintic"`` (rest to rest).
    """

    coefficient: float = 0.05
    t_start: float = 0.0
    t_end: float = 2.5
    duration: float = 20.0
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    time_law: str = "quintic"

    def __post_init__(self) -> None:
        for name in ("coefficient", "t_start", "t_end", "duration"):
            value = float(getattr(self, name))
            if not np.isfinite(value):
                raise ValueError(f"helix.{name}: must be finite, got {value}")
            object.__setattr__(self, name, value)
        if self.duration <= 0:
            raise ValueError(f"helix.duration: must be positive (s), got {self.duration}")
        if self.t_end == self.t_start:
            raise ValueError("helix.t_end: must differ from helix.t_start (rad)")
        offset = tuple(float(v) for v in np.asarray(self.offset, dtype=float).reshape(-1))
        if len(offset) != 3 or not np.all(np.isfinite(offset)):
            raise ValueError(f"helix.offset: expected 3 finite values (m), got {self.offset!r}")
        object.__setattr__(self, "offset", offset)
        if self.time_law not in TIME_LAWS:
            raise ValueError(f"helix.time_law: expected one of {TIME_LAWS}, got {self.time_law!r}")

    @classmethod
    def from_config(cls, cfg: Mapping[str, Any]) -> Helix:
        """Build from the ``control.helix`` config section."""
        return cls(coefficient=cfg["coefficient"], t_start=cfg["t_start"], t_end=cfg["t_end"],
                   duration=cfg["duration"], offset=tuple(cfg.get("offset", (0.0, 0.0, 0.0))),
                   time_law=cfg.get("time_law", "quintic"))

    def parameter(self, time: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Helix parameter ``t`` (rad) and its rate ``dt/dtime`` (rad/s) at ``time`` (s).

        Before 0 and after ``duration`` the path rests at its end points.
        """
        tau = np.asarray(time, dtype=float)
        s, ds = _time_law(tau / self.duration, self.time_law)
        span = self.t_end - self.t_start
        return self.t_start + span * s, span * ds / self.duration

    def position(self, time: ArrayLike) -> FloatArray:
        """Desired position ``(..., 3)`` m at ``time`` ``(...)`` s."""
        t, _ = self.parameter(time)
        c = self.coefficient
        return np.stack([c * t * np.sin(t), c * t * np.cos(t), c * t], axis=-1) + self.offset

    def velocity(self, time: ArrayLike) -> FloatArray:
        """Desired velocity ``(..., 3)`` m/s at ``time`` ``(...)`` s (chain rule through t)."""
        t, rate = self.parameter(time)
        c = self.coefficient
        dp = np.stack([c * (np.sin(t) + t * np.cos(t)), c * (np.cos(t) - t * np.sin(t)),
                       np.full_like(t, c)], axis=-1)
        return dp * rate[..., None]

    def times(self, rate: float, hold: float = 0.0) -> FloatArray:
        """Tick times ``(m,)`` s at ``rate`` Hz from 0 to ``duration + hold`` inclusive."""
        if not np.isfinite(rate) or rate <= 0:
            raise ValueError(f"rate: must be a positive frequency (Hz), got {rate}")
        if not np.isfinite(hold) or hold < 0:
            raise ValueError(f"hold: must be >= 0 (s), got {hold}")
        steps = int(round((self.duration + hold) * rate))
        return np.arange(steps + 1) / rate


def holding_tensions(robot: Robot, point: ArrayLike) -> tuple[FloatArray, float]:
    """Non-negative cable tensions that hold the EE at ``point`` as a point mass, zero angles.

    The cables pull from the attachments (at zero angles, ``point + b_i``) towards the anchors;
    the tensions ``t >= 0`` minimising ``|| sum_i t_i u_i - m g e_z ||`` are found by NNLS.

    Returns:
        ``(n,)`` tensions in N and the relative residual (0 when the weight is held exactly).
    """
    from scipy.optimize import nnls  # imported here: scipy is slow to import

    c = np.asarray(point, dtype=float)
    to_anchor = robot.anchors - (c + robot.attachments)
    u = to_anchor / np.linalg.norm(to_anchor, axis=1, keepdims=True)
    weight = np.array([0.0, 0.0, robot.weight])
    tension, residual = nnls(u.T, weight)
    return tension, float(residual / robot.weight)


def check_path(robot: Robot, times: ArrayLike, points: ArrayLike,
               box: ArrayLike | None = None, tolerance: float = 1e-6) -> None:
    """Raise :class:`PathOutsideWorkspace` at the first desired point the robot cannot hold.

    Args:
        robot: the robot (its anchors, attachments and weight).
        times: ``(m,)`` times of the points, s (only used to report where it fails).
        points: ``(m, 3)`` desired positions, m.
        box: optional ``(2, 3)`` ``[lower, upper]`` corners of the allowed region, m (the
            region the FK model was trained on).
        tolerance: relative residual of the weight above which a point counts as not held.
    """
    pts = np.asarray(points, dtype=float)
    tt = np.asarray(times, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 3 or tt.shape != pts.shape[:1]:
        raise ValueError(f"points: expected shape (m, 3) with times (m,), got {pts.shape} "
                         f"and {tt.shape}")
    if box is not None:
        lo, hi = np.asarray(box, dtype=float)
        outside = np.any((pts < lo) | (pts > hi), axis=1)
        if outside.any():
            k = int(np.argmax(outside))
            raise PathOutsideWorkspace(tt[k], pts[k], f"outside the box {lo.tolist()} .. "
                                       f"{hi.tolist()} m the FK model was trained on")
    bad = ~np.all(np.isfinite(pts), axis=1)
    if bad.any():
        k = int(np.argmax(bad))
        raise PathOutsideWorkspace(tt[k], pts[k], "not a finite point")
    # A path that rests repeats its points: check each distinct point once, in time order.
    _, first = np.unique(pts, axis=0, return_index=True)
    for k in np.sort(first):
        _, residual = holding_tensions(robot, pts[k])
        if residual > tolerance:
            raise PathOutsideWorkspace(tt[k], pts[k], "no set of non-negative cable tensions "
                                       f"holds the weight there (residual {residual:.2g} of m g)")
