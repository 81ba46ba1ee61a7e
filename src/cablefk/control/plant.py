"""The plants the PD loop drives: the small :class:`Plant` interface and the MuJoCo robot.

:class:`MujocoPlant` is the full 6-DOF rigid body of :mod:`cablefk.physics.sim` with
slack-able cables, stepped in time (its dynamics, not its settled equilibria).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cablefk.model.robot import Robot, angles_from_rotation

FloatArray = NDArray[np.float64]


class Plant(Protocol):
    """What the loop needs from a robot (simulated or emulated).

    A plant may also offer ``pose_parts() -> (position (3,), rotation (3, 3))``; the loop then
    logs rotation matrices and reads all the angles off them at the end, which is cheaper
    than converting every tick.
    """

    def reset(self, lengths: FloatArray, settle_time: float = 0.0) -> None:
        """Put the robot at rest at the equilibrium of ``lengths`` ``(n,)`` m."""

    def apply(self, lengths: FloatArray) -> None:
        """Command cable lengths ``(n,)`` m (held until the next call)."""

    def advance(self, duration: float) -> None:
        """Step the dynamics forward by ``duration`` s."""

    def measured_lengths(self) -> FloatArray:
        """Cable lengths ``(n,)`` m as the encoders report them."""

    def pose(self) -> FloatArray:
        """True pose ``(6,)`` of the EE (m, rad)."""

    def tension(self) -> FloatArray:
        """Cable tensions ``(n,)`` N."""

    def failure(self) -> str | None:
        """``None`` while the simulation is sound, otherwise what went wrong."""


def plant_limits(cfg: Mapping[str, Any]) -> dict[str, float]:
    """The failure limits of :class:`MujocoPlant` from the ``control`` config section."""
    return {"speed_limit": float(cfg["plant_speed_limit"]),
            "tension_limit": float(cfg["tension_limit"]),
            "overstretch_limit": float(cfg["overstretch_limit"]),
            "fight_time": float(cfg["fight_time"])}


def pose_to_qpos(pose: ArrayLike) -> FloatArray:
    """Free-joint ``qpos`` ``(7,)`` (position, quaternion w x y z) of a pose ``(6,)``.

    The same as :func:`cablefk.physics.sim.pose_to_qpos`; imported on use, like MuJoCo itself.
    """
    from cablefk.physics import sim

    return sim.pose_to_qpos(pose)


class MujocoPlant:
    """The MuJoCo rigid-body robot of :mod:`cablefk.physics.sim`, stepped in time.

    Cable ``i`` is the limited tendon ``i`` (range ``[0, L_i]``, the contract of
    :func:`cablefk.physics.sim.build_model`); commanding a length sets ``tendon_range[i, 1]``. The
    encoders read the commanded lengths. Tensions are the tendon-limit constraint forces.

    Args:
        robot: the robot the model was built from (used for the starting equilibrium).
        model: a compiled ``mujoco.MjModel``; built from ``sim_params`` if omitted.
        sim_params: :class:`cablefk.physics.sim.SimParams` for the model and the start settling.
        damping: optional ``(linear N s/m, angular N m s/rad)`` viscous damping of the EE's
            free joint, replacing the model's (air and joint losses; ``None`` keeps it).
        speed_limit: EE speed above which the simulation counts as blown up, m/s.
        tension_limit: cable tension above which the cables are fighting each other (the
            commanded lengths admit no pose), N.
        overstretch_limit: a limited tendon stretched beyond its commanded length by more
            than this means the lengths admit no pose (the soft limit gives way), m.
        fight_time: the stretch or tension must stay above its limit this long before the
            plant counts as failed, s (a cable snapping taut overshoots for a moment).
    """

    def __init__(self, robot: Robot, model: Any = None, sim_params: Any = None,
                 damping: tuple[float, float] | None = None, speed_limit: float = 5.0,
                 tension_limit: float = 1000.0, overstretch_limit: float = 1e-3,
                 fight_time: float = 0.1) -> None:
        import mujoco

        from cablefk.physics import sim

        self.robot = robot
        self.sim_params = sim_params if sim_params is not None else sim.SimParams()
        self.model = model if model is not None else sim.build_model(robot, self.sim_params)
        self.data = mujoco.MjData(self.model)
        self._mj = mujoco
        self._sim = sim
        self._ee = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, "ee")
        if self._ee < 0:
            raise ValueError("model: no body named 'ee'")
        jnt = self.model.body_jntadr[self._ee]
        self._qadr = int(self.model.jnt_qposadr[jnt])
        self._vadr = int(self.model.jnt_dofadr[jnt])
        if damping is not None:
            lin, ang = (float(v) for v in damping)
            if min(lin, ang) < 0 or not np.isfinite([lin, ang]).all():
                raise ValueError(f"damping: expected two finite values >= 0, got {damping!r}")
            self.model.dof_damping[self._vadr:self._vadr + 3] = lin
            self.model.dof_damping[self._vadr + 3:self._vadr + 6] = ang
        for name, value in (("speed_limit", speed_limit), ("tension_limit", tension_limit),
                            ("overstretch_limit", overstretch_limit)):
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name}: must be a positive number, got {value}")
        self.speed_limit = float(speed_limit)
        self.tension_limit = float(tension_limit)
        self.overstretch_limit = float(overstretch_limit)
        if not (math.isfinite(fight_time) and fight_time >= 0):
            raise ValueError(f"fight_time: must be >= 0 (s), got {fight_time}")
        self.fight_time = float(fight_time)
        self._fight_start: float | None = None
        self._tension_at, self._tension = math.nan, np.zeros(robot.n_cables)
        self._bad_qacc = int(mujoco.mjtWarning.mjWARN_BADQACC)
        self.n = robot.n_cables
        self._commanded = np.full(self.n, np.nan)

    @property
    def timestep(self) -> float:
        """Physics time step, s."""
        return float(self.model.opt.timestep)

    def start_pose(self, lengths: FloatArray) -> FloatArray:
        """Equilibrium pose ``(6,)`` of the nominal robot at ``lengths`` (sim's settler)."""
        from cablefk.physics import sim

        result = sim.Settler(self.robot, self.sim_params).settle(lengths)
        if not np.all(np.isfinite(result.pose)):
            raise ValueError(f"lengths: no equilibrium at the start lengths {lengths.tolist()}")
        return np.asarray(result.pose, dtype=float)

    def set_cable_lengths(self, lengths: FloatArray) -> None:
        """Set the physical cable lengths in the model (tendon limits)."""
        self._tension_at = math.nan
        self.model.tendon_range[:self.n, 1] = lengths

    def set_pose(self, pose: FloatArray) -> None:
        """Place the EE at ``pose`` ``(6,)`` at rest."""
        self._tension_at = math.nan
        self.data.qvel[:] = 0.0
        self.data.qacc_warmstart[:] = 0.0
        self.data.qpos[self._qadr:self._qadr + 7] = self._sim.pose_to_qpos(pose)
        self._mj.mj_forward(self.model, self.data)

    def reset(self, lengths: ArrayLike, settle_time: float = 0.0) -> None:
        """Rest at the equilibrium of ``lengths``, then run ``settle_time`` s of dynamics."""
        lengths = self.robot.check_lengths(lengths).astype(float)
        self._mj.mj_resetData(self.model, self.data)
        self._fight_start = None
        self.apply(lengths)
        self.set_pose(self.start_pose(lengths))
        self.advance(settle_time)
        self.data.time = 0.0

    def apply(self, lengths: FloatArray) -> None:
        """Command lengths ``(n,)`` m."""
        self._commanded = np.array(lengths, dtype=float)
        self.set_cable_lengths(self._commanded)

    def _steps(self, duration: float) -> int:
        steps = int(round(duration / self.timestep))
        if abs(steps * self.timestep - duration) > 1e-9 * max(1.0, duration):
            raise ValueError(f"duration: {duration} s is not a multiple of the time step "
                             f"{self.timestep} s (choose control.rate accordingly)")
        return steps

    def advance(self, duration: float) -> None:
        """Step the dynamics by ``duration`` s (a whole number of time steps)."""
        steps = self._steps(duration)
        if steps:
            self._mj.mj_step(self.model, self.data, nstep=steps)
            # mj_step leaves the derived quantities (body poses, constraint forces) at the
            # state before its last integration; recompute them at the new state.
            self._mj.mj_forward(self.model, self.data)

    def measured_lengths(self) -> FloatArray:
        """The commanded lengths (ideal encoders), m."""
        return self._commanded.copy()

    def pose_parts(self) -> tuple[FloatArray, FloatArray]:
        """True EE position ``(3,)`` m and rotation matrix ``(3, 3)`` (cheap, for logging)."""
        return self.data.xpos[self._ee].copy(), self.data.xmat[self._ee].reshape(3, 3).copy()

    def pose(self) -> FloatArray:
        """True pose ``(6,)`` read off the EE body (position m, angles rad)."""
        xpos, rot = self.pose_parts()
        return np.concatenate([xpos, angles_from_rotation(rot)])

    def tension(self) -> FloatArray:
        """Cable tensions ``(n,)`` N at the current state (cached until the state moves)."""
        d = self.data
        if self._tension_at != d.time:
            self._tension = self._tensions()
            self._tension_at = d.time
        return self._tension.copy()

    def _tensions(self) -> FloatArray:
        """Tendon-limit constraint forces ``(n,)`` N (0 for a slack cable)."""
        return self._sim.tendon_limit_forces(self.data, self.n)

    def overstretch(self) -> float:
        """Largest stretch of a cable beyond its commanded length, m (limited tendons)."""
        return float((self.data.ten_length[:self.n] - self.model.tendon_range[:self.n, 1]).max())

    def failure(self) -> str | None:
        """What went wrong, or ``None``: a non-finite state, an EE faster than the speed
        limit, MuJoCo's instability warning, or cables fighting each other (stretched past
        their lengths, or tensions above the limit: the commanded lengths admit no pose)."""
        d = self.data
        v = d.qvel[self._vadr:self._vadr + 3]
        speed = math.sqrt(float(v @ v))
        if not (math.isfinite(float(d.qpos.sum())) and math.isfinite(speed)):
            return "the simulation state is not finite"
        if speed > self.speed_limit:
            return (f"the end-effector moves at {speed:.3g} m/s, above the plausible "
                    f"{self.speed_limit:.3g} m/s: the simulation blew up")
        if d.warning[self._bad_qacc].number > 0:
            return "MuJoCo reported an unstable acceleration (mjWARN_BADQACC)"
        stretch = self.overstretch()
        tension = float(self.tension().max(initial=0.0))
        if stretch <= self.overstretch_limit and tension <= self.tension_limit:
            self._fight_start = None
            return None
        if self._fight_start is None:
            self._fight_start = float(d.time)
        if d.time - self._fight_start < self.fight_time - 1e-12:
            return None
        return (f"for {d.time - self._fight_start:.3f} s the cables fought each other (a cable "
                f"stretched {stretch * 1e3:.2f} mm beyond its commanded length, tensions up to "
                f"{tension:.3g} N; limits {self.overstretch_limit * 1e3:.2f} mm, "
                f"{self.tension_limit:.3g} N): the commanded lengths admit no pose, they are "
                "below what the geometry allows")
