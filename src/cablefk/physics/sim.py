"""The cable robot in MuJoCo, and settling it to its static equilibrium (eq. 5).

The model (:func:`model_xml`, :func:`build_model`) is a free body ``"ee"`` with the robot's mass
and inertia, sites ``"anchor{i}"`` (world) and ``"attach{i}"`` (EE frame), and one limited spatial
tendon per cable, in cable order, with range ``[0, L_i]``: a tendon limit pulls but never pushes,
so a cable can go slack. Gravity is along -z. Set a cable length at run time with
``model.tendon_range[i, 1] = L_i``.

Settling (:class:`Settler`, :func:`settle`, :func:`settle_many`) has five parts:

1. **Start.** With no initial pose, the EE starts at rest at the lowest point of the feasible set
   at zero angles (:func:`cablefk.physics.balls.lowest_point_in_balls`): every cable no longer than
   its length, so nothing is overstretched. Along a sweep (``continuation=True``) each sample
   starts, at rest, from the previous sample's rest pose.
2. **Dynamic relaxation in MuJoCo.** The rest pose of eq. 5 does not depend on the mass, the
   inertia or the damping, only on the weight's direction. The settler therefore uses fictitious
   masses, as dynamic relaxation does: mass and inertia divided by a factor ``s``, gravity
   multiplied by ``s`` (so the weight, and with it every cable tension, stays the physical one).
   That is the physical model run ``sqrt(s)`` times faster, except that the tendon limits keep
   their time constant, so they stay stiff against the swing as long as
   ``sqrt(s) * omega_max * tendon_timeconst <= relaxation_mode_limit``; :func:`choose_speedup`
   picks the largest such ``s <= relaxation_speedup`` from the fastest swing mode
   (:func:`swing_frequencies`) at a reference equilibrium of the robot (400 for the paper's
   robot, about 100 for a light 3-cable one). The dissipation is mass-proportional viscous
   damping of the free joint, ``2 a m`` on translation and ``2 a I_k`` on rotation axis ``k``
   with ``a = relaxation_damping_rate`` (1/s of physical time): every underdamped swing mode
   decays as ``exp(-a t)``; ``a`` near the slowest swing frequency is near-critical. The
   ``implicitfast`` integrator treats the damping implicitly.
3. **Stopping test.** Every ``check_every`` steps the settler stops when the centre of mass
   moved less than ``stop_displacement`` (m) and the EE turned less than ``stop_rotation_deg``
   over the last check window, and its speeds, in physical time, are below ``stop_speed`` (m/s)
   and ``stop_angular_speed_deg`` (deg/s). Along a sweep a sample starts from the previous rest
   pose unless that pose is longer than a new cable length by more than
   ``max_start_overstretch`` (then from the default start).
4. **Refinement.** The soft tendon limits leave the cables stretched by micrometres and the
   loose stopping test leaves the EE within a fraction of a millimetre of rest; with ``refine``
   the pose is made exact by Newton's method on the KKT conditions of eq. 5 for the taut cables
   MuJoCo found (force and torque balance, taut lengths equal to ``L_i``), with an active-set
   update (negative tension -> slack, overlong slack cable -> taut;
   :func:`cablefk.physics.kkt.refine`).
   The refined pose is accepted only if it is a local minimum of eq. 5 (tensions >= 0, slack
   cables no longer than their length, positive semi-definite reduced Hessian) within
   ``refine_max_shift`` m and ``refine_max_shift_deg`` of the pose MuJoCo came to rest at. At a
   *neutral* minimum (the EE can turn without changing its height, e.g. two taut cables whose
   attachment line passes through the centre of mass, as in the paper's robot) the angles are
   not set by the lengths: only the shift of the centre of mass is checked and the result says
   ``neutral``.
5. **Failures.** A sample whose refinement is rejected settles on from its rest pose with
   ten-times tighter thresholds and is refined again; a sample that still fails, hits
   ``max_steps`` or blows up is settled again from rest by a gentler settler (``s / 10``, down
   to the physical model). One that fails there too, or whose lengths admit no pose at all
   (the balls of eq. 6 do not meet), is returned with ``converged = False`` and a NaN pose,
   never a silent one; ``status`` says why.

Units SI; poses ``[x, y, z, alpha, beta, gamma]`` with the angles read off the rotation (eq. 2).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from functools import lru_cache
from typing import Any

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from cablefk.model.counts import is_count
from cablefk.model.robot import Robot, angles_from_rotation, rotation
from cablefk.physics.balls import default_start, lowest_point_in_balls
from cablefk.physics.kkt import RESIDUAL_LENGTH, refine, residual, swing_frequencies

# The start (cablefk.physics.balls) and the refinement (cablefk.physics.kkt) are parts of
# settling: their public names stay importable from here.
__all__ = ["RESIDUAL_LENGTH", "SettleResult", "Settler", "SimParams", "build_model",
           "choose_speedup", "default_start", "initial_lengths", "initial_position",
           "lowest_point_in_balls", "mjcf_numbers", "model_extent", "model_xml",
           "pose_to_qpos", "refine", "residual", "settle", "settle_many", "swing_frequencies",
           "tendon_limit_forces"]

FloatArray = NDArray[np.float64]


# ----------------------------------------------------------------------------------------------
# Parameters and results
# ----------------------------------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class SimParams:
    """Numerical parameters of the MuJoCo model and of settling (config section ``sim``).

    Attributes:
        timestep: MuJoCo time step, s (of the relaxation model when settling).
        integrator: MuJoCo integrator name (``implicitfast``, ``implicit``, ``Euler``, ``RK4``).
        tendon_timeconst: time constant of the tendon-limit constraint (solref), s; at least
            twice the time step (MuJoCo's stability rule).
        tendon_dampratio: damping ratio of the tendon-limit constraint (solref), -.
        tendon_solimp: ``[d0, dwidth, width]`` impedance of the tendon limit (solimp); ``d``
            close to 1 makes the limit stiff (cable stretch about ``(1 - d) g tc^2``).
        linear_damping: viscous damping of the free joint's translation in the physical model
            (:func:`build_model` with ``speedup=1``: Fig. 6, the control plant), N s/m. The
            settler uses ``relaxation_damping_rate`` instead.
        angular_damping: the same for the free joint's rotation, N m s/rad.
        relaxation_speedup: largest fictitious-mass factor ``s`` of the settling model
            (1 = physical); the settler lowers it for robots with fast swing modes (below).
        relaxation_mode_limit: the settler picks ``s`` so that ``sqrt(s) * omega_max *
            tendon_timeconst`` stays below this, with ``omega_max`` (rad/s) the fastest swing
            mode at a reference equilibrium: the cables must stay stiff against the swing.
        relaxation_damping_rate: decay rate ``a`` (1/s, physical time) of the settling model's
            mass-proportional damping: ``2 a m`` on translation, ``2 a I_k`` on each rotation
            axis, so every underdamped swing mode decays as ``exp(-a t)``.
        check_every: MuJoCo steps between two stopping tests.
        max_steps: step budget of one settle.
        stop_displacement: stopping test, centre-of-mass displacement per check window, m.
        stop_rotation_deg: stopping test, rotation per check window, deg.
        stop_speed: stopping test, centre-of-mass speed in physical time, m/s.
        stop_angular_speed_deg: stopping test, angular speed in physical time, deg/s.
        refine: make the rest pose exact by Newton refinement (see the module docstring).
        refine_max_shift: largest accepted move of the centre of mass by the refinement, m.
        refine_max_shift_deg: largest accepted rotation by the refinement, deg.
        max_start_overstretch: along a sweep, restart from the default start when the previous
            rest pose is longer than a new cable length by more than this, m.
    """

    timestep: float = 0.004
    integrator: str = "implicitfast"
    tendon_timeconst: float = 0.008
    tendon_dampratio: float = 1.0
    tendon_solimp: tuple[float, float, float] = (0.9999, 0.99999, 0.001)
    linear_damping: float = 3.6
    angular_damping: float = 0.042
    relaxation_speedup: float = 400.0
    relaxation_mode_limit: float = 0.6
    relaxation_damping_rate: float = 2.6
    check_every: int = 8
    max_steps: int = 4000
    stop_displacement: float = 2e-4
    stop_rotation_deg: float = 0.05
    stop_speed: float = 5e-4
    stop_angular_speed_deg: float = 0.2
    refine: bool = True
    refine_max_shift: float = 1e-3
    refine_max_shift_deg: float = 1.0
    max_start_overstretch: float = 0.005

    def __post_init__(self) -> None:
        positive = ("timestep", "tendon_timeconst", "tendon_dampratio", "relaxation_speedup",
                    "relaxation_mode_limit", "relaxation_damping_rate",
                    "stop_displacement", "stop_rotation_deg", "stop_speed",
                    "stop_angular_speed_deg", "refine_max_shift", "refine_max_shift_deg",
                    "max_start_overstretch")
        for name in positive:
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise ValueError(f"sim.{name}: must be a positive number, got {value!r}")
        for name in ("linear_damping", "angular_damping"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
                raise ValueError(f"sim.{name}: must be a non-negative number, got {value!r}")
        for name in ("check_every", "max_steps"):
            value = getattr(self, name)
            if not is_count(value, 1):
                raise ValueError(f"sim.{name}: must be a positive integer, got {value!r}")
        if self.tendon_timeconst < 2 * self.timestep:
            raise ValueError(
                f"sim.tendon_timeconst: {self.tendon_timeconst} s is below 2 x sim.timestep "
                f"({2 * self.timestep} s); MuJoCo would silently stiffen the limit. Raise it or "
                "lower the time step")
        imp = tuple(float(v) for v in self.tendon_solimp)
        if len(imp) != 3 or not (0 < imp[0] < 1 and 0 < imp[1] < 1 and imp[2] > 0):
            raise ValueError(f"sim.tendon_solimp: expected [d0, dwidth, width] with 0 < d < 1 "
                             f"and width > 0, got {self.tendon_solimp!r}")
        object.__setattr__(self, "tendon_solimp", imp)
        if self.integrator.lower() not in _INTEGRATORS:
            raise ValueError(f"sim.integrator: one of {sorted(_INTEGRATORS)}, "
                             f"got {self.integrator!r}")

    @classmethod
    def from_config(cls, section: Mapping[str, Any] | None) -> SimParams:
        """Parameters from the ``sim`` config section; missing keys keep their defaults."""
        section = dict(section or {})
        names = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(section) - names)
        if unknown:
            raise ValueError(f"sim: unknown keys {unknown}; known keys are {sorted(names)}")
        if "tendon_solimp" in section:
            section["tendon_solimp"] = tuple(section["tendon_solimp"])
        return cls(**section)

    def to_config(self) -> dict[str, Any]:
        """The ``sim`` config section that rebuilds these parameters."""
        out = dataclasses.asdict(self)
        out["tendon_solimp"] = list(self.tendon_solimp)
        return out


_INTEGRATORS = {"euler": "Euler", "rk4": "RK4", "implicit": "implicit",
                "implicitfast": "implicitfast"}


@dataclasses.dataclass(frozen=True)
class SettleResult:
    """Result of settling one sample, or ``m`` samples stacked along the first axis.

    Attributes:
        pose: ``(6,)`` or ``(m, 6)`` rest pose ``[x, y, z, alpha, beta, gamma]`` (m, rad);
            NaN where ``converged`` is False.
        taut: ``(n,)`` or ``(m, n)`` bool, cable taut (tension > 0) at the rest pose.
        tension: ``(n,)`` or ``(m, n)`` cable tensions, N (0 for slack cables, NaN if not
            converged).
        converged: bool or ``(m,)``: the settle met the stopping test and its checks.
        residual: float or ``(m,)``, dimensionless equilibrium residual at the returned pose:
            the largest of |net force| / (m g), |net torque| / (m g * 1 mm) and the length error
            of any taut cable (or overstretch of a slack one) / 1 mm.
        steps: int or ``(m,)`` MuJoCo steps used.
        status: str or ``(m,)`` object array: ``"ok"``, ``"no_equilibrium"`` (lengths admit no
            pose), ``"no_start"`` (no feasible start found), ``"max_steps"``, ``"unstable"``,
            ``"refine_failed"``.
        raw_pose: ``(6,)`` or ``(m, 6)`` pose MuJoCo came to rest at, before refinement.
        neutral: bool or ``(m,)``: the rest pose is a neutral equilibrium, the EE can turn
            without changing its height (for instance two taut cables whose attachment line
            passes through the centre of mass, as in the paper's robot); the angles are then
            not set by the lengths and are those reached from MuJoCo's rest pose.
    """

    pose: FloatArray
    taut: NDArray[np.bool_]
    tension: FloatArray
    converged: Any
    residual: Any
    steps: Any
    status: Any
    raw_pose: FloatArray
    neutral: Any

    def __getitem__(self, index: int) -> SettleResult:
        """Sample ``index`` of a stacked result, as a single-sample result."""
        return SettleResult(**{f.name: _item(getattr(self, f.name), index)
                               for f in dataclasses.fields(self)})


def _item(value: Any, index: int) -> Any:
    out = value[index]
    return out.item() if isinstance(out, np.generic) else out


# ----------------------------------------------------------------------------------------------
# The MuJoCo model
# ----------------------------------------------------------------------------------------------
def mjcf_numbers(values: ArrayLike) -> str:
    """Numbers as an MJCF attribute value: space-separated, every digit kept (``repr``)."""
    return " ".join(repr(float(v)) for v in np.atleast_1d(np.asarray(values, dtype=float)))


def model_extent(robot: Robot) -> float:
    """The anchors' largest extent along an axis, m (1 if they coincide): the model's scale."""
    return float(np.ptp(robot.anchors, axis=0).max()) or 1.0


def initial_position(robot: Robot) -> FloatArray:
    """``(3,)`` where the EE starts in the model, m: half the anchors' extent below their
    centroid."""
    return robot.anchors.mean(axis=0) - [0.0, 0.0, 0.5 * model_extent(robot)]


def initial_lengths(robot: Robot) -> FloatArray:
    """``(n,)`` cable lengths, m, with the EE at :func:`initial_position` at zero angles
    (every cable exactly taut there)."""
    return robot.ik(np.concatenate([initial_position(robot), np.zeros(3)]))


def model_xml(robot: Robot, params: SimParams | None = None, speedup: float = 1.0,
              lengths: ArrayLike | None = None) -> str:
    """MJCF text of the robot: free body ``"ee"``, sites, one limited spatial tendon per cable.

    Args:
        robot: the robot (geometry, mass, inertia, gravity).
        params: numerical parameters (time step, integrator, tendon softness, damping).
        speedup: fictitious-mass factor ``s``: mass and inertia / s, gravity * s, damping
            / sqrt(s). 1 (the default) gives the physical model.
        lengths: ``(n,)`` initial upper tendon ranges, m; default: the cable lengths with the
            EE at its initial place in the model (zero angles, below the anchors' centroid by
            half the anchors' extent), so every cable starts exactly taut.

    Returns:
        The MJCF document as a string. The free joint's ``damping`` attribute is the linear
        damping; MJCF has one damping value per joint, so :func:`build_model` sets the
        rotational dofs to ``angular_damping`` (written in a comment here).
    """
    p = params or SimParams()
    s = float(speedup)
    if not (math.isfinite(s) and s > 0):
        raise ValueError(f"speedup: must be positive, got {speedup!r}")
    n = robot.n_cables
    extent, start = model_extent(robot), initial_position(robot)
    if lengths is None:
        lengths = initial_lengths(robot)
    lengths = robot.check_lengths(lengths)
    mass, inertia, grav = robot.mass / s, robot.inertia / s, robot.gravity * s
    lin, ang = p.linear_damping / math.sqrt(s), p.angular_damping / math.sqrt(s)
    plate = np.maximum(np.abs(robot.attachments).max(axis=0), extent / 100)
    plate[2] = max(plate[2], extent / 200)
    anchors = "\n".join(
        f'    <site name="anchor{i}" pos="{mjcf_numbers(a)}" size="{extent / 80:.6g}" '
        'rgba=".2 .2 .8 1"/>'
        for i, a in enumerate(robot.anchors))
    attach = "\n".join(
        f'      <site name="attach{i}" pos="{mjcf_numbers(b)}" size="{extent / 120:.6g}" '
        'rgba=".8 .2 .2 1"/>' for i, b in enumerate(robot.attachments))
    imp = mjcf_numbers(p.tendon_solimp)
    light = mjcf_numbers(robot.anchors.mean(0) + [0, 0, extent])
    tendons = "\n".join(
        f'    <spatial name="cable{i}" limited="true" range="0 {float(L)!r}" '
        f'solreflimit="{p.tendon_timeconst!r} {p.tendon_dampratio!r}" solimplimit="{imp}" '
        f'width="{extent / 300:.6g}" rgba=".1 .1 .1 1">\n'
        f'      <site site="anchor{i}"/>\n      <site site="attach{i}"/>\n    </spatial>'
        for i, L in enumerate(lengths))
    return f"""<mujoco model="cablefk">
  <!-- Generated by cablefk.physics.sim.model_xml from the robot section of config.yaml. SI units.
       {n} cables; tendon i joins site anchor{{i}} (world) to attach{{i}} (EE frame), limited to
       [0, L_i]: it pulls but never pushes. Set lengths at run time with tendon_range[i, 1].
       fictitious-mass speedup s = {s!r} (1 = physical model).
       rotational damping of the free joint: {ang!r} N m s/rad (set by build_model; MJCF allows
       one damping value per joint, the one below is the translational damping). -->
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{p.timestep!r}" gravity="0 0 {-grav!r}"
          integrator="{_INTEGRATORS[p.integrator.lower()]}">
    <flag contact="disable"/>
  </option>
  <visual>
    <global offwidth="1200" offheight="900"/>
    <headlight ambient=".35 .35 .35" diffuse=".7 .7 .7"/>
  </visual>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="1 1 1" rgb2=".75 .8 .88"
             width="64" height="64"/>
  </asset>
  <worldbody>
    <light pos="{light}" dir="0 0 -1" directional="true"/>
{anchors}
    <body name="ee" pos="{mjcf_numbers(start)}">
      <joint name="ee" type="free" damping="{lin!r}"/>
      <inertial pos="0 0 0" mass="{mass!r}" diaginertia="{mjcf_numbers(inertia)}"/>
      <geom name="ee" type="box" size="{mjcf_numbers(plate)}" contype="0" conaffinity="0"
            rgba=".7 .7 .7 1"/>
{attach}
    </body>
  </worldbody>
  <tendon>
{tendons}
  </tendon>
</mujoco>
"""


def build_model(robot: Robot, params: SimParams | None = None,
                speedup: float = 1.0) -> mujoco.MjModel:
    """Compile :func:`model_xml` and set the free joint's rotational damping.

    Returns the ``mujoco.MjModel``; change cable lengths with ``model.tendon_range[i, 1]``.
    """
    p = params or SimParams()
    model = mujoco.MjModel.from_xml_string(model_xml(robot, p, speedup))
    model.dof_damping[3:6] = p.angular_damping / math.sqrt(speedup)
    return model


def pose_to_qpos(pose: ArrayLike) -> FloatArray:
    """Free-joint ``qpos`` ``(7,)`` (position m, quaternion w x y z) of a pose ``(6,)``."""
    p = np.asarray(pose, dtype=float)
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, rotation(p[3:]).reshape(-1))
    return np.r_[p[:3], quat]


def _pose_of(data: mujoco.MjData) -> FloatArray:
    return np.concatenate([data.xpos[1], angles_from_rotation(data.xmat[1].reshape(3, 3))])


_LIMIT_TENDON = int(mujoco.mjtConstraint.mjCNSTR_LIMIT_TENDON)


#: A cable whose distance is at least its length less this (m) is guessed taut: a soft tendon
#: limit that carries load is stretched past L_i, a slack cable is shorter.
TAUT_TOLERANCE = 1e-7


def taut_guess(distances: ArrayLike, lengths: ArrayLike) -> NDArray[np.bool_]:
    """Cables guessed taut at rest: distance ``>= L - TAUT_TOLERANCE``, same shape as lengths.

    Args:
        distances: anchor-to-attachment distances (MuJoCo's tendon lengths), m.
        lengths: the cable lengths ``L_i``, m (any shape broadcasting with ``distances``).
    """
    return np.asarray(distances, dtype=float) >= np.asarray(lengths, dtype=float) - TAUT_TOLERANCE


def tendon_limit_forces(data: mujoco.MjData, n: int) -> FloatArray:
    """Tendon-limit constraint forces ``(n,)`` N of tendons ``0..n-1`` (0 for a slack one).

    These are the cable tensions of the model: a limited tendon pulls only at its limit.
    """
    nefc = data.nefc
    rows = data.efc_type[:nefc] == _LIMIT_TENDON
    return np.bincount(data.efc_id[:nefc][rows], weights=data.efc_force[:nefc][rows],
                       minlength=n)[:n]


# ----------------------------------------------------------------------------------------------
# Settling
# ----------------------------------------------------------------------------------------------
@lru_cache(maxsize=32)
def choose_speedup(robot: Robot, params: SimParams) -> float:
    """Fictitious-mass factor of the settling model for this robot.

    The largest ``s <= relaxation_speedup`` with ``sqrt(s) * omega_max * tendon_timeconst <=
    relaxation_mode_limit``, where ``omega_max`` is the fastest swing mode at a reference
    equilibrium: the EE hanging from lengths of a zero-angle pose below the anchors' centroid
    (half their extent lower), settled with a gentle factor. Cached per robot and parameters.
    """
    p = params
    gentle = min(p.relaxation_speedup, 16.0)
    probe = Settler(robot, p, speedup=gentle).settle(initial_lengths(robot))
    if not probe.converged:
        return gentle
    omega = swing_frequencies(robot, probe.pose, probe.tension, probe.taut)
    if omega.size == 0 or omega.max() <= 0:
        return float(p.relaxation_speedup)
    s = (p.relaxation_mode_limit / (omega.max() * p.tendon_timeconst)) ** 2
    return float(np.clip(s, 1.0, p.relaxation_speedup))


class Settler:
    """Settles the robot to rest for many cable-length vectors, reusing one model and data.

    See the module docstring for the start, the dissipation, the stopping test and the
    refinement. Not thread-safe (one MuJoCo data); make one settler per process or thread.
    """

    def __init__(self, robot: Robot, params: SimParams | None = None,
                 speedup: float | None = None) -> None:
        self.robot = robot
        self.params = params or SimParams()
        #: fictitious-mass factor in use (see SimParams.relaxation_mode_limit)
        self.speedup = float(speedup) if speedup is not None else choose_speedup(robot,
                                                                                 self.params)
        self.model, self.data = self._build(self.speedup)
        self._tol = self._thresholds(self.speedup)
        self._fallback: Settler | None = None

    def _build(self, s: float) -> tuple[mujoco.MjModel, mujoco.MjData]:
        """Relaxation model with fictitious masses ``/ s`` and mass-proportional damping."""
        p, robot = self.params, self.robot
        model = build_model(robot, p, speedup=s)
        rate = 2 * p.relaxation_damping_rate / math.sqrt(s)
        model.dof_damping[:3] = rate * robot.mass
        model.dof_damping[3:6] = rate * robot.inertia
        return model, mujoco.MjData(model)

    def _thresholds(self, s: float) -> FloatArray:
        """Stopping thresholds per check window, in the relaxation model's units."""
        p = self.params
        root = math.sqrt(s)  # the relaxation clock runs sqrt(s) times faster than physical time
        # Order of the tested vector: qpos change (3 position, 4 quaternion), qvel (3 + 3).
        return np.repeat([
            p.stop_displacement,
            math.radians(p.stop_rotation_deg) / 2,  # a unit quaternion moves by ~ angle / 2
            p.stop_speed * root,
            math.radians(p.stop_angular_speed_deg) * root,
        ], [3, 4, 3, 3])

    def fallback(self) -> Settler:
        """A gentler settler (speedup / 10) for samples this one fails on, built once."""
        if self._fallback is None:
            self._fallback = Settler(self.robot, self.params, speedup=max(1.0, self.speedup / 10))
        return self._fallback

    # -- one relaxation run ---------------------------------------------------------------------
    def _relax(self, lengths: FloatArray, qpos: FloatArray, tighten: float = 1.0,
               budget: int | None = None) -> tuple[int, str]:
        """Run MuJoCo from ``qpos`` at rest until the stopping test holds; returns steps, status."""
        model, data, p = self.model, self.data, self.params
        model.tendon_range[:, 1] = lengths
        data.qpos[:] = qpos
        data.qvel[:] = 0.0
        data.qacc_warmstart[:] = 0.0
        warnings = int(data.warning.number.sum())
        tol = self._tol / tighten
        buf, prev = np.empty(13), qpos.copy()
        k, steps, limit = p.check_every, 0, budget or p.max_steps
        while steps < limit:
            mujoco.mj_step(model, data, nstep=k)
            steps += k
            # |change of qpos over the window| and |qvel|, against their thresholds at once.
            np.subtract(data.qpos, prev, out=buf[:7])
            buf[7:] = data.qvel
            prev[:] = data.qpos
            if (np.abs(buf, out=buf) < tol).all():
                break
        else:
            return steps, "max_steps"
        if int(data.warning.number.sum()) != warnings or not np.all(np.isfinite(data.qpos)):
            return steps, "unstable"
        return steps, "ok"

    def _taut_guess(self, lengths: FloatArray) -> NDArray:
        return taut_guess(self.data.ten_length, lengths)

    # -- public API -----------------------------------------------------------------------------
    def settle(self, lengths: ArrayLike, initial_pose: ArrayLike | None = None) -> SettleResult:
        """Settle one sample.

        Args:
            lengths: ``(n,)`` cable lengths, m.
            initial_pose: ``(6,)`` start pose at rest; default: :func:`default_start`.

        Returns:
            A single-sample :class:`SettleResult`.
        """
        L = self.robot.check_lengths(lengths)
        if L.ndim != 1:
            raise ValueError(f"lengths: expected shape ({self.robot.n_cables},), got {L.shape}; "
                             "use settle_many for several samples")
        starts = None
        if initial_pose is not None:
            starts = np.asarray(initial_pose, dtype=float)
            if starts.shape != (6,) or not np.all(np.isfinite(starts)):
                raise ValueError(f"initial_pose: expected 6 finite values [x, y, z, alpha, "
                                 f"beta, gamma], got {initial_pose!r}")
            starts = starts[None]
        return self._run(L[None], continuation=False, starts=starts)[0]

    def settle_many(self, lengths: ArrayLike, continuation: bool = True) -> SettleResult:
        """Settle ``m`` samples in order.

        Args:
            lengths: ``(m, n)`` cable lengths, m.
            continuation: start each sample from the previous sample's rest pose (a
                quasi-static sweep) instead of from :func:`default_start`.

        Returns:
            A stacked :class:`SettleResult` (``.pose`` ``(m, 6)`` and so on).
        """
        L = self.robot.check_lengths(lengths)
        if L.ndim != 2:
            raise ValueError(f"lengths: expected shape (m, {self.robot.n_cables}), got {L.shape}")
        return self._run(L, continuation=continuation, starts=None)

    # -- the work -------------------------------------------------------------------------------
    def _run(self, L: FloatArray, continuation: bool, starts: FloatArray | None) -> SettleResult:
        m, n = L.shape
        p, data = self.params, self.data
        default, has_start, possible = default_start(self.robot, L)
        raw_q = np.full((m, 7), np.nan)
        raw_x = np.full((m, 12), np.nan)  # xpos and xmat of the EE at rest
        ten = np.full((m, n), np.nan)  # cable distances at rest (tendon lengths)
        forces = np.full((m, n), np.nan)
        steps = np.zeros(m, dtype=int)
        status = np.full(m, "ok", dtype=object)
        prev = -1  # the previous sample at rest, for continuation
        for j in range(m):
            if not possible[j]:
                status[j], prev = "no_equilibrium", -1
                continue
            if starts is not None:
                q0 = pose_to_qpos(starts[j])
            elif continuation and prev >= 0 and (ten[prev] - L[j]).max() <= p.max_start_overstretch:
                q0 = raw_q[prev]
            elif has_start[j]:
                q0 = pose_to_qpos(default[j])
            else:
                status[j], prev = "no_start", -1
                continue
            steps[j], status[j] = self._relax(L[j], q0)
            if status[j] != "ok":
                prev = -1
                continue
            raw_q[j], raw_x[j, :3], raw_x[j, 3:] = data.qpos, data.xpos[1], data.xmat[1]
            ten[j] = data.ten_length
            if not p.refine:
                forces[j] = tendon_limit_forces(data, n)
            prev = j
        raw = np.concatenate([raw_x[:, :3], angles_from_rotation(raw_x[:, 3:].reshape(m, 3, 3))],
                             axis=1)
        taut = taut_guess(ten, L)
        good = status == "ok"
        pose, tension = np.full((m, 6), np.nan), np.full((m, n), np.nan)
        neutral = np.zeros(m, dtype=bool)
        if p.refine and good.any():
            rows = np.flatnonzero(good)
            fine, lam, tt, ok, neu = refine(self.robot, raw[rows], L[rows], taut[rows],
                                             p.refine_max_shift, p.refine_max_shift_deg)
            pose[rows[ok]], tension[rows[ok]], taut[rows] = fine[ok], lam[ok], tt
            neutral[rows] = neu
            for j in rows[~ok]:
                self._retry(j, L[j], raw_q[j], raw, pose, tension, taut, steps, status, neutral)
        elif good.any():
            pose[good], tension[good] = raw[good], np.where(taut[good], forces[good], 0.0)
        # Samples the fast relaxation model could not settle: again, from rest, with a gentler
        # fictitious-mass factor (fast swing modes at some poses), down to the physical model.
        failed = np.flatnonzero(np.isin(status, ("max_steps", "unstable", "refine_failed")))
        if failed.size and self.speedup > 1.0:
            again = self.fallback()._run(L[failed], continuation=False,
                                         starts=None if starts is None else starts[failed])
            for name, arr in (("pose", pose), ("tension", tension), ("taut", taut),
                              ("status", status), ("raw_pose", raw), ("neutral", neutral)):
                arr[failed] = getattr(again, name)
            steps[failed] += again.steps
        conv = status == "ok"
        taut &= conv[:, None]
        res = np.full(m, np.nan)
        if conv.any():
            res[conv] = residual(self.robot, pose[conv], L[conv], tension[conv])
        return SettleResult(pose=pose, taut=taut, tension=tension, converged=conv,
                            residual=res, steps=steps, status=status, raw_pose=raw,
                            neutral=neutral & conv)


    def _retry(self, j, lengths, q_raw, raw, pose, tension, taut, steps, status,
               neutral) -> None:
        """Sample ``j`` failed its refinement: settle on from its rest pose, 10x tighter."""
        more, st = self._relax(lengths, q_raw, tighten=10.0)
        steps[j] += more
        if st != "ok":
            status[j] = st
            return
        raw[j] = _pose_of(self.data)
        fine, lam, tt, ok, neu = refine(self.robot, raw[j][None], lengths[None],
                                        self._taut_guess(lengths)[None],
                                        self.params.refine_max_shift,
                                        self.params.refine_max_shift_deg)
        if ok[0]:
            pose[j], tension[j], taut[j], neutral[j] = fine[0], lam[0], tt[0], neu[0]
        else:
            status[j] = "refine_failed"


@lru_cache(maxsize=8)
def _cached_settler(robot: Robot, params: SimParams) -> Settler:
    return Settler(robot, params)


def settle(robot: Robot, lengths: ArrayLike, initial_pose: ArrayLike | None = None,
           params: SimParams | None = None) -> SettleResult:
    """Settle one sample (``(n,)`` lengths, m); see :meth:`Settler.settle`."""
    return _cached_settler(robot, params or SimParams()).settle(lengths, initial_pose)


def settle_many(robot: Robot, lengths: ArrayLike, continuation: bool = True,
                params: SimParams | None = None) -> SettleResult:
    """Settle ``(m, n)`` samples in order; see :meth:`Settler.settle_many`."""
    return _cached_settler(robot, params or SimParams()).settle_many(lengths, continuation)
