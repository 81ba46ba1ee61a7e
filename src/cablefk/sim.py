"""The cable robot in MuJoCo, and settling it to its static equilibrium (eq. 5).

The model (:func:`model_xml`, :func:`build_model`) is a free body ``"ee"`` with the robot's mass
and inertia, sites ``"anchor{i}"`` (world) and ``"attach{i}"`` (EE frame), and one limited spatial
tendon per cable, in cable order, with range ``[0, L_i]``: a tendon limit pulls but never pushes,
so a cable can go slack. Gravity is along -z. Set a cable length at run time with
``model.tendon_range[i, 1] = L_i``.

Settling (:class:`Settler`, :func:`settle`, :func:`settle_many`) has five parts:

1. **Start.** With no initial pose, the EE starts at rest at the lowest point of the feasible set
   at zero angles (:func:`lowest_point_in_balls`): every cable no longer than its length, so
   nothing is overstretched. Along a sweep (``continuation=True``) each sample starts, at rest,
   from the previous sample's rest pose.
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
   update (negative tension -> slack, overlong slack cable -> taut). The refined pose is
   accepted only if it is a local minimum of eq. 5 (tensions >= 0, slack cables no longer than
   their length, positive semi-definite reduced Hessian) within ``refine_max_shift`` m and
   ``refine_max_shift_deg`` of the pose MuJoCo came to rest at. At a *neutral* minimum (the
   EE can turn without changing its height, e.g. two taut cables whose attachment line passes
   through the centre of mass, as in the paper's robot) the angles are not set by the lengths:
   only the shift of the centre of mass is checked and the result says ``neutral``.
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
import itertools
import math
from collections.abc import Mapping
from functools import lru_cache
from typing import Any

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from cablefk.robot import Robot, angles_from_rotation, rotation

FloatArray = NDArray[np.float64]

#: Reference length (m) that makes torque and length errors dimensionless in ``residual``.
RESIDUAL_LENGTH = 1e-3
#: Absolute tolerance (m) of "inside a ball" when looking for a feasible start.
_BALL_TOL = 1e-9
#: Newton iterations of the refinement, and its tolerance on the KKT residual (relative to the
#: weight for forces and torques, to _LENGTH_TOL_SCALE for lengths).
_NEWTON_ITERS = 25
_NEWTON_TOL = 1e-11
_LENGTH_TOL_SCALE = 1.0  # m
#: Active-set rounds of the refinement.
_ACTIVE_SET_ROUNDS = 6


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
            if int(getattr(self, name)) < 1:
                raise ValueError(f"sim.{name}: must be a positive integer")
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
        """Parameters from the ``sim`` config section; missing keys keep their defaults.

        The nested mappings ``settling_figure`` and ``benchmark`` of that section belong to
        the figure and benchmark rules and are ignored here.
        """
        section = {k: v for k, v in dict(section or {}).items() if k not in _NESTED}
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


#: Sub-sections of the ``sim`` config section read by rules, not by :class:`SimParams`.
_NESTED = ("settling_figure", "benchmark")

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
def _fmt(values: ArrayLike) -> str:
    return " ".join(repr(float(v)) for v in np.atleast_1d(np.asarray(values, dtype=float)))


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
    extent = float(np.ptp(robot.anchors, axis=0).max()) or 1.0
    start = robot.anchors.mean(axis=0) - [0, 0, 0.5 * extent]
    if lengths is None:
        lengths = robot.ik(np.concatenate([start, np.zeros(3)]))
    lengths = robot.check_lengths(lengths)
    mass, inertia, grav = robot.mass / s, robot.inertia / s, robot.gravity * s
    lin, ang = p.linear_damping / math.sqrt(s), p.angular_damping / math.sqrt(s)
    plate = np.maximum(np.abs(robot.attachments).max(axis=0), extent / 100)
    plate[2] = max(plate[2], extent / 200)
    anchors = "\n".join(
        f'    <site name="anchor{i}" pos="{_fmt(a)}" size="{extent / 80:.6g}" rgba=".2 .2 .8 1"/>'
        for i, a in enumerate(robot.anchors))
    attach = "\n".join(
        f'      <site name="attach{i}" pos="{_fmt(b)}" size="{extent / 120:.6g}" '
        'rgba=".8 .2 .2 1"/>' for i, b in enumerate(robot.attachments))
    imp = _fmt(p.tendon_solimp)
    tendons = "\n".join(
        f'    <spatial name="cable{i}" limited="true" range="0 {float(L)!r}" '
        f'solreflimit="{p.tendon_timeconst!r} {p.tendon_dampratio!r}" solimplimit="{imp}" '
        f'width="{extent / 300:.6g}" rgba=".1 .1 .1 1">\n'
        f'      <site site="anchor{i}"/>\n      <site site="attach{i}"/>\n    </spatial>'
        for i, L in enumerate(lengths))
    return f"""<mujoco model="cablefk">
  <!-- Generated by cablefk.sim.model_xml from the robot section of config.yaml. SI units.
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
    <light pos="{_fmt(robot.anchors.mean(0) + [0, 0, extent])}" dir="0 0 -1" directional="true"/>
{anchors}
    <body name="ee" pos="{_fmt(start)}">
      <joint name="ee" type="free" damping="{lin!r}"/>
      <inertial pos="0 0 0" mass="{mass!r}" diaginertia="{_fmt(inertia)}"/>
      <geom name="ee" type="box" size="{_fmt(plate)}" contype="0" conaffinity="0"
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


# ----------------------------------------------------------------------------------------------
# A feasible start: the lowest point of an intersection of balls
# ----------------------------------------------------------------------------------------------
def lowest_point_in_balls(centres: ArrayLike, radii: ArrayLike) -> tuple[FloatArray, NDArray]:
    """Lowest point of the intersection of balls, exactly, vectorised over samples.

    The minimum of ``z`` over an intersection of balls in 3-D lies at the bottom of one ball,
    at the bottom of the circle where two spheres meet, or at a point where three meet; the
    function enumerates these candidates and keeps the lowest one inside every ball.

    Args:
        centres: ``(n, 3)`` or ``(m, n, 3)`` ball centres, m.
        radii: ``(n,)`` or ``(m, n)`` radii, m.

    Returns:
        ``(points, feasible)``: ``(m, 3)`` (or ``(3,)``) lowest points, NaN where the
        intersection is empty, and the ``(m,)`` (or scalar) bool ``feasible``.
    """
    r = np.asarray(radii, dtype=float)
    single = r.ndim == 1
    r = np.atleast_2d(r)
    c = np.broadcast_to(np.asarray(centres, dtype=float), r.shape + (3,))
    n = r.shape[1]
    cands = [c - r[..., None] * np.array([0.0, 0.0, 1.0])]
    if n >= 2:
        i, j = np.array(list(itertools.combinations(range(n), 2))).T
        cands.append(_circle_bottoms(c[:, i], r[:, i], c[:, j], r[:, j]))
    if n >= 3:
        i, j, k = np.array(list(itertools.combinations(range(n), 3))).T
        cands.append(_three_sphere_points(c[:, i], r[:, i], c[:, j], r[:, j], c[:, k], r[:, k]))
    pts = np.concatenate(cands, axis=1)  # (m, K, 3), NaN where a candidate does not exist
    gap = np.linalg.norm(pts[:, :, None, :] - c[:, None, :, :], axis=-1) - r[:, None, :]
    inside = np.all(gap <= _BALL_TOL, axis=-1) & np.all(np.isfinite(pts), axis=-1)
    z = np.where(inside, pts[..., 2], np.inf)
    best = np.argmin(z, axis=1)
    feasible = np.isfinite(z[np.arange(len(z)), best])
    out = np.where(feasible[:, None], pts[np.arange(len(z)), best], np.nan)
    return (out[0], bool(feasible[0])) if single else (out, feasible)


def _circle_bottoms(c1: FloatArray, r1: FloatArray, c2: FloatArray,
                    r2: FloatArray) -> FloatArray:
    """Lowest points of the circles where pairs of spheres meet (NaN where they do not)."""
    d_vec = c2 - c1
    d = np.linalg.norm(d_vec, axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        nrm = d_vec / d[..., None]
        a = (d**2 + r1**2 - r2**2) / (2 * d)
        rho = np.sqrt(r1**2 - a**2)  # NaN where the spheres do not meet
        centre = c1 + a[..., None] * nrm
        down = np.array([0.0, 0.0, -1.0]) - nrm * (-nrm[..., 2:3])
        size = np.linalg.norm(down, axis=-1, keepdims=True)
        # A horizontal circle (vertical axis) is equally low everywhere: take any point on it.
        horiz = np.cross(nrm, [1.0, 0.0, 0.0])
        down = np.where(size > 1e-12, down / size, horiz / np.linalg.norm(horiz, axis=-1,
                                                                         keepdims=True))
    return centre + rho[..., None] * down


def _three_sphere_points(c1, r1, c2, r2, c3, r3) -> FloatArray:
    """Both points where triples of spheres meet, ``(m, 2 T, 3)``, NaN where they do not."""
    with np.errstate(invalid="ignore", divide="ignore"):
        ex = c2 - c1
        d = np.linalg.norm(ex, axis=-1)
        ex = ex / d[..., None]
        t = c3 - c1
        i = np.einsum("...k,...k->...", ex, t)
        ey = t - i[..., None] * ex
        j = np.linalg.norm(ey, axis=-1)
        ey = ey / j[..., None]
        ez = np.cross(ex, ey)
        x = (r1**2 - r2**2 + d**2) / (2 * d)
        y = (r1**2 - r3**2 + i**2 + j**2 - 2 * i * x) / (2 * j)
        z = np.sqrt(r1**2 - x**2 - y**2)
        base = c1 + x[..., None] * ex + y[..., None] * ey
        return np.concatenate([base + z[..., None] * ez, base - z[..., None] * ez], axis=1)


def default_start(robot: Robot, lengths: ArrayLike) -> tuple[FloatArray, NDArray, NDArray]:
    """Feasible rest starts: the lowest zero-angle pose with every cable within its length.

    At zero angles attachment ``i`` sits at ``c + b_i``, so ``c`` lies in the ball of radius
    ``L_i`` about ``a_i - b_i``. Also checks the necessary condition for any pose to exist: the
    balls of radius ``L_i + |b_i|`` about ``a_i`` meet (eq. 6).

    Args:
        robot: the robot.
        lengths: ``(n,)`` or ``(m, n)`` cable lengths, m (validated).

    Returns:
        ``(poses, has_start, possible)``: ``(m, 6)`` start poses (NaN rows without a start),
        ``(m,)`` bool a zero-angle start exists, ``(m,)`` bool the relaxation test passed.
    """
    L = np.atleast_2d(robot.check_lengths(lengths))
    point, has_start = lowest_point_in_balls(robot.anchors - robot.attachments, L)
    reach = L + np.linalg.norm(robot.attachments, axis=1)
    _, possible = lowest_point_in_balls(robot.anchors, reach)
    poses = np.concatenate([point, np.where(has_start[:, None], 0.0, np.nan) * np.ones((1, 3))],
                           axis=1)
    return poses, has_start, possible


# ----------------------------------------------------------------------------------------------
# Exact refinement: Newton on the KKT conditions of eq. 5, batched over samples
# ----------------------------------------------------------------------------------------------
def _skew(v: FloatArray) -> FloatArray:
    """``(..., 3) -> (..., 3, 3)`` cross-product matrices."""
    out = np.zeros(v.shape + (3,))
    out[..., 0, 1], out[..., 0, 2] = -v[..., 2], v[..., 1]
    out[..., 1, 0], out[..., 1, 2] = v[..., 2], -v[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -v[..., 1], v[..., 0]
    return out


def _expm_so3(w: FloatArray) -> FloatArray:
    """Rodrigues: ``(m, 3)`` rotation vectors -> ``(m, 3, 3)`` rotations."""
    th = np.linalg.norm(w, axis=-1)[:, None, None]
    k = _skew(w)
    small = th < 1e-8
    safe = np.where(small, 1.0, th)
    a = np.where(small, 1.0, np.sin(safe) / safe)
    b = np.where(small, 0.5, (1 - np.cos(safe)) / safe**2)
    return np.eye(3) + a * k + b * (k @ k)


def _cable_terms(robot: Robot, c: FloatArray, rot: FloatArray):
    """Per-cable geometry at poses: ``r = R b`` (m, n, 3), unit ``u`` to the anchor, length."""
    r = np.einsum("mij,nj->mni", rot, robot.attachments)
    d = robot.anchors - c[:, None, :] - r
    rho = np.linalg.norm(d, axis=-1)
    u = d / rho[..., None]
    return r, u, rho


def _wrench_rows(r: FloatArray, u: FloatArray) -> FloatArray:
    """``(m, n, 6)`` generalized force of a unit tension: ``[u, r x u]`` (force, torque)."""
    ru = np.stack([r[..., 1] * u[..., 2] - r[..., 2] * u[..., 1],
                   r[..., 2] * u[..., 0] - r[..., 0] * u[..., 2],
                   r[..., 0] * u[..., 1] - r[..., 1] * u[..., 0]], axis=-1)
    return np.concatenate([u, ru], axis=-1)


def _lagrangian_hessian(r, u, rho, lam) -> FloatArray:
    """``(m, 6, 6)`` Hessian of ``sum_i lam_i (||a_i - c - exp(w) R b_i|| - L_i)`` at w = 0."""
    eye = np.eye(3)
    p = (eye - u[..., :, None] * u[..., None, :]) * (lam / rho)[..., None, None]
    s = _skew(r)
    ps = p @ s
    h = np.empty(r.shape[:1] + (6, 6))
    h[:, :3, :3] = p.sum(axis=1)
    h[:, :3, 3:] = -ps.sum(axis=1)
    h[:, 3:, :3] = np.swapaxes(h[:, :3, 3:], 1, 2)
    ur = np.einsum("mn,mni,mnj->mij", lam, u, r)
    ww = np.einsum("mnji,mnjl->mil", s, ps) - 0.5 * (ur + np.swapaxes(ur, 1, 2))
    h[:, 3:, 3:] = ww + np.einsum("mn,mn->m", lam, np.einsum("mni,mni->mn", u, r))[:, None,
                                                                                  None] * eye
    return h


def _initial_tensions(g: FloatArray, taut: NDArray, weight: FloatArray) -> FloatArray:
    """Least-squares tensions of the taut cables that balance the weight, ``(m, n)``."""
    gm = g * taut[..., None]
    a = gm @ np.swapaxes(gm, 1, 2) + np.eye(g.shape[1]) * (~taut)[:, None, :]
    a += np.eye(g.shape[1]) * 1e-12
    return np.linalg.solve(a, (gm @ weight[:, :, None]))[..., 0]


def _newton(robot: Robot, c: FloatArray, rot: FloatArray, L: FloatArray, taut: NDArray):
    """Newton iterations on the KKT system for fixed active sets; returns c, R, lam, ok.

    Unknowns per sample: the centre of mass ``c``, a rotation increment ``w`` (``R <- exp(w) R``)
    and the tensions ``lam``. Equations: force and torque balance, ``||a_i - c - R b_i|| = L_i``
    for taut cables and ``lam_i = 0`` for slack ones. Samples leave the loop once converged.
    """
    m, n = L.shape
    c, rot = c.copy(), rot.copy()
    weight = np.zeros((m, 6))
    weight[:, 2] = robot.weight
    r, u, rho = _cable_terms(robot, c, rot)
    lam = _initial_tensions(_wrench_rows(r, u), taut, weight)
    ok = np.zeros(m, dtype=bool)
    live = np.arange(m)
    idx = np.arange(n)
    scale = robot.weight / max(float(np.abs(L).max()), 1e-9)
    for _ in range(_NEWTON_ITERS + 1):
        cl, rl, laml, Ll, tl = c[live], rot[live], lam[live], L[live], taut[live]
        r, u, rho = _cable_terms(robot, cl, rl)
        g = _wrench_rows(r, u)
        res = np.concatenate([weight[live] - np.einsum("mn,mnk->mk", laml, g),
                              np.where(tl, rho - Ll, laml)], axis=1)
        # Converged on the KKT residual, not on the step: at a neutral equilibrium (the EE
        # free to spin about a line through its centre of mass) the step never vanishes.
        size = np.maximum(np.abs(res[:, :6]).max(axis=1) / robot.weight,
                          np.abs(np.where(tl, res[:, 6:], 0.0)).max(axis=1) / _LENGTH_TOL_SCALE)
        done = size < _NEWTON_TOL
        ok[live[done]] = True
        keep = ~done & np.all(np.isfinite(res), axis=1)
        live, cl, rl, laml, tl, r, u, rho, g, res = (
            a[keep] for a in (live, cl, rl, laml, tl, r, u, rho, g, res))
        if live.size == 0 or _ == _NEWTON_ITERS:
            break
        kkt = np.zeros((live.size, 6 + n, 6 + n))
        # Tiny Levenberg term: keeps directions of zero curvature (a point mass's free
        # rotation, spin about a single cable) from making the system singular.
        kkt[:, :6, :6] = _lagrangian_hessian(r, u, rho, laml) + np.eye(6) * 1e-10 * scale
        kkt[:, :6, 6:] = -np.swapaxes(g, 1, 2)
        kkt[:, 6:, :6] = -g * tl[..., None]
        kkt[:, 6 + idx, 6 + idx] = np.where(tl, 0.0, 1.0)
        try:
            step = np.linalg.solve(kkt, -res[..., None])[..., 0]
        except np.linalg.LinAlgError:
            step = np.einsum("mij,mj->mi", np.linalg.pinv(kkt), -res)
        c[live] = cl + step[:, :3]
        rot[live] = _expm_so3(step[:, 3:6]) @ rl
        lam[live] = laml + step[:, 6:]
    return c, rot, lam, ok


def residual(robot: Robot, poses: ArrayLike, lengths: ArrayLike,
             tensions: ArrayLike) -> FloatArray:
    """Dimensionless equilibrium residual of poses with tensions (see :class:`SettleResult`).

    Args:
        robot: the robot.
        poses: ``(m, 6)`` poses; lengths: ``(m, n)`` cable lengths, m; tensions: ``(m, n)`` N.

    Returns:
        ``(m,)`` the largest of |net force| / (m g), |net torque| / (m g * 1 mm), and the
        length error of a taut cable or overstretch of a slack one / 1 mm.
    """
    p = np.atleast_2d(np.asarray(poses, dtype=float))
    L = np.atleast_2d(np.asarray(lengths, dtype=float))
    t = np.atleast_2d(np.asarray(tensions, dtype=float))
    r, u, rho = _cable_terms(robot, p[:, :3], rotation(p[:, 3:]))
    net = np.einsum("mn,mnk->mk", t, _wrench_rows(r, u))
    net[:, 2] -= robot.weight
    err = np.where(t > 0, np.abs(rho - L), np.maximum(rho - L, 0.0))
    return np.maximum.reduce([
        np.linalg.norm(net[:, :3], axis=1) / robot.weight,
        np.linalg.norm(net[:, 3:], axis=1) / (robot.weight * RESIDUAL_LENGTH),
        err.max(axis=1) / RESIDUAL_LENGTH])


def refine(robot: Robot, poses: ArrayLike, lengths: ArrayLike, taut: ArrayLike,
           params: SimParams | None = None
           ) -> tuple[FloatArray, FloatArray, NDArray, NDArray, NDArray]:
    """Exact equilibria of eq. 5 near rest poses (Newton on KKT with active-set updates).

    Args:
        robot: the robot.
        poses: ``(m, 6)`` approximate rest poses (for instance from MuJoCo), m and rad.
        lengths: ``(m, n)`` cable lengths, m.
        taut: ``(m, n)`` bool initial guess of the taut cables.
        params: for ``refine_max_shift`` and ``refine_max_shift_deg``.

    Returns:
        ``(poses, tensions, taut, ok, neutral)``: refined ``(m, 6)`` poses, ``(m, n)`` tensions
        (N), ``(m, n)`` taut flags, ``(m,)`` ok: Newton converged to a local minimum of eq. 5
        (tensions >= 0, slack cables within their lengths, reduced Hessian positive
        semi-definite) within the allowed shift of the input pose, and ``(m,)`` neutral: that
        minimum is neutral (reduced Hessian singular), so its angles are not unique and the
        rotation shift is not checked.
    """
    p = params or SimParams()
    p0 = np.atleast_2d(np.asarray(poses, dtype=float))
    L = np.atleast_2d(np.asarray(lengths, dtype=float))
    active = np.atleast_2d(np.asarray(taut, dtype=bool)).copy()
    m, n = L.shape
    rot0 = rotation(p0[:, 3:])
    c_out, rot_out = p0[:, :3].copy(), rot0.copy()
    lam_out = np.zeros((m, n))
    ok = np.zeros(m, dtype=bool)
    todo = np.all(np.isfinite(p0), axis=1) & active.any(axis=1)
    tol_t = 1e-9 * robot.weight
    for _ in range(_ACTIVE_SET_ROUNDS):
        rows = np.flatnonzero(todo)
        if rows.size == 0:
            break
        c, rot, lam, newton_ok = _newton(robot, p0[rows, :3], rot0[rows], L[rows], active[rows])
        r, u, rho = _cable_terms(robot, c, rot)
        drop = active[rows] & (lam < -tol_t)
        add = ~active[rows] & (rho > L[rows] + 1e-10)
        changed = (drop | add).any(axis=1)
        # Drop the most negative tension (or add the most overlong cable) one at a time.
        new = active[rows].copy()
        worst_drop = np.argmin(np.where(drop, lam, np.inf), axis=1)
        worst_add = np.argmax(np.where(add, rho - L[rows], -np.inf), axis=1)
        has_drop = drop.any(axis=1)
        new[has_drop, worst_drop[has_drop]] = False
        only_add = ~has_drop & add.any(axis=1)
        new[only_add, worst_add[only_add]] = True
        active[rows] = new
        done = newton_ok & ~changed
        c_out[rows[done]], rot_out[rows[done]] = c[done], rot[done]
        lam_out[rows[done]] = np.where(active[rows[done]], np.maximum(lam[done], 0.0), 0.0)
        ok[rows[done]] = True
        todo[rows[done]] = False
        todo[rows[~newton_ok]] = False
        todo &= active.any(axis=1)
    second, _ = _second_order(robot, c_out, rot_out, lam_out, active)
    # Strictness on the loaded cables only: a cable at its length without tension does not
    # fix the angles (the end of a neutral segment of minima is itself neutral).
    loaded = active & (lam_out > tol_t)
    _, strict = _second_order(robot, c_out, rot_out, lam_out, loaded)
    ok &= second
    shift = np.linalg.norm(c_out - p0[:, :3], axis=1)
    turn = np.degrees(_rotation_angle(np.swapaxes(rot0, 1, 2) @ rot_out))
    # At a neutral equilibrium the angles are not set by the lengths (the EE can spin about a
    # line through its centre of mass), so only the move of the centre of mass is checked.
    ok &= (shift <= p.refine_max_shift) & ((turn <= p.refine_max_shift_deg) | ~strict)
    out = np.concatenate([c_out, angles_from_rotation(rot_out)], axis=1)
    # Taut means carrying load: a cable at its length with zero tension counts as slack.
    loaded &= ok[:, None]
    return out, np.where(loaded, lam_out, 0.0), loaded, ok, ~strict & ok


def _rotation_angle(rot: FloatArray) -> FloatArray:
    """Rotation angles (rad) of ``(m, 3, 3)`` matrices."""
    return np.arccos(np.clip((np.trace(rot, axis1=1, axis2=2) - 1) / 2, -1.0, 1.0))


def _second_order(robot: Robot, c, rot, lam, active) -> tuple[NDArray, NDArray]:
    """Second-order test of KKT points: ``(ok, strict)``, each ``(m,)`` bool.

    ``ok``: the reduced Hessian of the Lagrangian on the taut cables' tangent space is
    positive semi-definite (a local minimum). ``strict``: it is positive definite; otherwise
    the EE can turn (or move) without changing its height, a neutral equilibrium.
    """
    r, u, rho = _cable_terms(robot, c, rot)
    g = _wrench_rows(r, u) * active[..., None]
    h = _lagrangian_hessian(r, u, rho, lam)
    _, sv, vh = np.linalg.svd(g, full_matrices=True)  # rows of vh beyond the rank: null space
    rank = np.sum(sv > 1e-9, axis=1)
    ok = np.ones(len(c), dtype=bool)
    strict = np.ones(len(c), dtype=bool)
    for k in np.unique(rank):
        rows = np.flatnonzero(rank == k)
        if k >= 6:
            continue
        z = vh[rows, k:]
        eig = np.linalg.eigvalsh(z @ h[rows] @ np.swapaxes(z, 1, 2))
        big = np.maximum(np.abs(eig).max(axis=1), 1e-300)
        ok[rows] = eig.min(axis=1) >= -1e-8 * np.maximum(big, robot.weight)
        strict[rows] = eig.min(axis=1) > 1e-6 * big
    return ok, strict


# ----------------------------------------------------------------------------------------------
# Settling
# ----------------------------------------------------------------------------------------------
def _qpos(pose: FloatArray) -> FloatArray:
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, rotation(pose[3:]).ravel())
    return np.concatenate([pose[:3], quat])


def _pose_of(data: mujoco.MjData) -> FloatArray:
    return np.concatenate([data.xpos[1], angles_from_rotation(data.xmat[1].reshape(3, 3))])


def swing_frequencies(robot: Robot, pose: ArrayLike, tension: ArrayLike,
                      taut: ArrayLike) -> FloatArray:
    """Natural frequencies (rad/s) of small swings about an equilibrium, ascending.

    Linearised on the tangent space of the taut cables: the reduced Hessian of the
    Lagrangian (tensions as multipliers) against the reduced mass matrix (mass, inertia).

    Args:
        robot: the robot; pose: ``(6,)`` equilibrium; tension: ``(n,)`` N; taut: ``(n,)``.

    Returns:
        ``(6 - rank,)`` frequencies; zero for neutral directions.
    """
    p = np.asarray(pose, dtype=float)
    active = np.asarray(taut, dtype=bool)[None]
    rot = rotation(p[3:])[None]
    r, u, rho = _cable_terms(robot, p[None, :3], rot)
    g = (_wrench_rows(r, u) * active[..., None])[0]
    h = _lagrangian_hessian(r, u, rho, np.asarray(tension, dtype=float)[None])[0]
    _, sv, vh = np.linalg.svd(g, full_matrices=True)
    z = vh[int(np.sum(sv > 1e-9)):]
    if z.size == 0:
        return np.zeros(0)
    mass = np.zeros((6, 6))
    mass[:3, :3] = np.eye(3) * robot.mass
    mass[3:, 3:] = rot[0] @ np.diag(robot.inertia) @ rot[0].T
    chol = np.linalg.cholesky(z @ mass @ z.T)
    inv = np.linalg.inv(chol)
    eig = np.linalg.eigvalsh(inv @ (z @ h @ z.T) @ inv.T)
    return np.sqrt(np.clip(eig, 0.0, None))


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
    extent = float(np.ptp(robot.anchors, axis=0).max()) or 1.0
    start = robot.anchors.mean(axis=0) - [0.0, 0.0, 0.5 * extent]
    lengths = robot.ik(np.concatenate([start, np.zeros(3)]))
    probe = Settler(robot, p, speedup=gentle).settle(lengths)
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
        # A soft tendon limit that carries load is stretched past L_i; slack ones are shorter.
        return self.data.ten_length >= lengths - 1e-7

    def _limit_forces(self) -> FloatArray:
        """Tendon-limit forces (N) of the current MuJoCo state, one per cable."""
        d = self.data
        rows = d.efc_type == mujoco.mjtConstraint.mjCNSTR_LIMIT_TENDON
        out = np.zeros(self.robot.n_cables)
        np.add.at(out, d.efc_id[rows], d.efc_force[rows])
        return out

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
                q0 = _qpos(starts[j])
            elif continuation and prev >= 0 and (ten[prev] - L[j]).max() <= p.max_start_overstretch:
                q0 = raw_q[prev]
            elif has_start[j]:
                q0 = _qpos(default[j])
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
                forces[j] = self._limit_forces()
            prev = j
        raw = np.concatenate([raw_x[:, :3], angles_from_rotation(raw_x[:, 3:].reshape(m, 3, 3))],
                             axis=1)
        taut = ten >= L - 1e-7  # a limit that carries load is stretched past L_i
        good = status == "ok"
        pose, tension = np.full((m, 6), np.nan), np.full((m, n), np.nan)
        neutral = np.zeros(m, dtype=bool)
        if p.refine and good.any():
            rows = np.flatnonzero(good)
            fine, lam, tt, ok, neu = refine(self.robot, raw[rows], L[rows], taut[rows], p)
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
                                        self._taut_guess(lengths)[None], self.params)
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
