"""Static equilibrium of a hanging cable robot: the convex fixed-orientation programs and eq. 5.

The end-effector (EE) of an under-constrained cable robot rests at the lowest position of its
centre of mass (COM) that keeps every cable no longer than its length (docs/PAPER.md eq. 5):

    min_{c, R}  z(c)   s.t.  || c + R b_i - a_i || <= L_i,   i = 1..n.

At a fixed orientation ``R`` this is a second-order cone program (SOCP) in ``c`` alone: its
optimum is unique and, by the KKT conditions ``e_z = sum_i lambda_i u_i`` (``u_i`` the unit
vector from the attachment to the anchor), the duals scaled by the weight are the cable
tensions: ``T_i = m g lambda_i`` (N). With 4 or more taut cables the duals are not unique;
the moment balance about the COM then picks the physical ones (:func:`static_tensions`).
Over orientations the problem is not convex; it is
solved here by multi-start SLSQP (:func:`lowest_equilibrium`), the slow reference method the
paper replaces with a neural network.

Two interchangeable SOCP back-ends, one interface (``.solve``, ``.solve_many``):

- :class:`FixedOrientationSOCP`: the documented path, a cvxpy problem compiled once with
  Parameters (``batch_size`` samples stacked into one problem to amortise cvxpy's overhead),
  solved by Clarabel.
- :class:`ClarabelSOCP`: the same program handed to Clarabel directly. The constraint matrix
  does not depend on the sample, so a re-solve only updates the right-hand side.

Units SI: m, rad, N. ``R`` maps EE-frame vectors to the world frame, ``R = Rz Ry Rx`` (eq. 2).
"""

from __future__ import annotations

import dataclasses
import time
import warnings
import weakref
from collections.abc import Mapping
from typing import Any

import clarabel
import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import minimize, nnls

from cablefk.model.counts import is_count
from cablefk.model.robot import Robot, angles_from_rotation, rotation
from cablefk.physics.balls import outer_radii

FloatArray = NDArray[np.float64]

#: SOCP status strings. ``"error"`` means the solver stopped without a certificate either way.
OPTIMAL, INFEASIBLE, ERROR = "optimal", "infeasible", "error"

_CLARABEL_OPTIMAL = {"Solved", "AlmostSolved"}
_CLARABEL_INFEASIBLE = {"PrimalInfeasible", "AlmostPrimalInfeasible"}
# cvxpy's status strings ("optimal", ...), spelled out: cvxpy takes ~1 s to import, so it is
# imported only where the cvxpy back-end builds its program (FixedOrientationSOCP._problem).
_CVXPY_STATUS = {"optimal": OPTIMAL, "optimal_inaccurate": OPTIMAL,
                 "infeasible": INFEASIBLE, "infeasible_inaccurate": INFEASIBLE}


@dataclasses.dataclass(frozen=True)
class StaticsParams:
    """Numerical settings of the equilibrium solvers (the ``statics`` config section).

    Attributes:
        starts: number of SLSQP starts of :func:`lowest_equilibrium`.
        start_angle: start orientations are drawn with each angle uniform in
            ``[-start_angle, start_angle]``, rad (within ``angle_bound`` too when it is set:
            a start outside the bounds would begin outside eq. 5's feasible box).
        angle_bound: bound on ``|alpha|, |beta|, |gamma|`` in eq. 5, rad; ``None`` = unbounded.
        ftol: SLSQP tolerance on the objective (height, m).
        maxiter: SLSQP iteration limit per start.
        feasibility_tol: a local solution may exceed a cable length by at most this, m.
        taut_tol: a cable whose end-to-end distance is within this of its length is taut, m.
        minima_tol: two local minima whose COMs and attachment points all lie within this
            distance of each other are one minimum, m (comparing points, not angles, makes
            statically identical poses one minimum: a point mass at any orientation, or one
            cable's EE turned about the vertical).
        minima_height_tol: a second minimum within this height of the lowest ties with it, m.
        clarabel: Clarabel settings (tolerances, iteration limit).
        batch_size: samples stacked into one cvxpy problem by ``solve_many``.
    """

    starts: int = 16
    start_angle: float = np.pi / 4
    angle_bound: float | None = None
    ftol: float = 1e-12
    maxiter: int = 300
    feasibility_tol: float = 1e-9
    taut_tol: float = 1e-6
    minima_tol: float = 1e-4
    minima_height_tol: float = 1e-7
    clarabel: Mapping[str, Any] = dataclasses.field(default_factory=lambda: {
        "tol_gap_abs": 1e-12, "tol_gap_rel": 1e-12, "tol_feas": 1e-12, "max_iter": 200})
    batch_size: int = 256

    def __post_init__(self) -> None:
        for name in ("starts", "maxiter", "batch_size"):
            value = getattr(self, name)
            if not is_count(value, 1):
                raise ValueError(f"statics.{name}: must be a positive integer, got {value!r}")
        for name in ("ftol", "feasibility_tol", "taut_tol", "minima_tol", "minima_height_tol"):
            if not float(getattr(self, name)) > 0:
                raise ValueError(f"statics.{name}: must be positive")
        if not 0 <= self.start_angle <= np.pi:
            raise ValueError("statics.start_angle_deg: must lie in [0, 180] deg")
        if self.angle_bound is not None and not 0 < self.angle_bound <= np.pi:
            raise ValueError("statics.angle_bound_deg: must lie in (0, 180] deg or be null")

    @classmethod
    def from_config(cls, section: Mapping[str, Any]) -> StaticsParams:
        """Build from the ``statics`` config section (angles there are in degrees).

        Missing keys keep their defaults (a rule may pass only the keys it depends on);
        unknown keys are refused.
        """
        known = {"starts": ("starts", int), "start_angle_deg": ("start_angle", _deg),
                 "angle_bound_deg": ("angle_bound", _deg_or_none),
                 "slsqp_ftol": ("ftol", float), "slsqp_maxiter": ("maxiter", int),
                 "feasibility_tol_m": ("feasibility_tol", float),
                 "taut_tol_m": ("taut_tol", float), "minima_tol_m": ("minima_tol", float),
                 "minima_height_tol_m": ("minima_height_tol", float),
                 "clarabel": ("clarabel", dict), "socp_batch_size": ("batch_size", int)}
        unknown = sorted(set(section) - set(known))
        if unknown:
            raise ValueError(f"statics: unknown keys {unknown}; known keys are {sorted(known)}")
        return cls(**{known[k][0]: known[k][1](v) for k, v in section.items()})


def _deg(value: float) -> float:
    return float(np.deg2rad(value))


def _deg_or_none(value: float | None) -> float | None:
    return None if value is None else _deg(value)


# --------------------------------------------------------------------------- SOCP results
@dataclasses.dataclass(frozen=True)
class SOCPResult:
    """Lowest COM position at a fixed orientation.

    Attributes:
        position: ``(3,)`` COM position, m (NaN unless ``status == "optimal"``).
        tension: ``(n,)`` cable tensions, N (NaN unless optimal): the duals made unique by
            the moment balance, see :func:`static_tensions`.
        dual_tension: ``(n,)`` the raw duals scaled to Newtons, ``m g lambda_i`` (they balance
            the weight; not unique with 4 or more taut cables).
        taut: ``(n,)`` cables at their length (within ``taut_tol``).
        status: ``"optimal"``, ``"infeasible"`` (the cable balls do not intersect) or
            ``"error"`` (the solver stopped without an answer).
        seconds: wall time of the solve (amortised share when solved in a batch), s.
    """

    position: FloatArray
    tension: FloatArray
    dual_tension: FloatArray
    taut: NDArray[np.bool_]
    status: str
    seconds: float


@dataclasses.dataclass(frozen=True)
class SOCPBatchResult:
    """Many fixed-orientation SOCPs: ``position (m, 3)``, ``tension (m, n)``,
    ``dual_tension (m, n)``, ``taut (m, n)``, ``status (m,)`` strings, ``seconds`` the total
    wall time, s."""

    position: FloatArray
    tension: FloatArray
    dual_tension: FloatArray
    taut: NDArray[np.bool_]
    status: NDArray[np.str_]
    seconds: float

    def __getitem__(self, k: int) -> SOCPResult:
        return SOCPResult(self.position[k], self.tension[k], self.dual_tension[k], self.taut[k],
                          str(self.status[k]), self.seconds / len(self.status))


def _check_rotations(rot: ArrayLike, count: int | None, name: str = "R") -> FloatArray:
    """Validate rotation matrices ``(3, 3)`` or ``(m, 3, 3)``; returns ``(m, 3, 3)``."""
    r = np.asarray(rot, dtype=float)
    if r.shape == (3, 3):
        r = np.broadcast_to(r, (1 if count is None else count, 3, 3))
    if r.ndim != 3 or r.shape[1:] != (3, 3) or (count is not None and r.shape[0] != count):
        raise ValueError(f"{name}: expected rotation matrices of shape (3, 3) or "
                         f"({count or 'm'}, 3, 3), got {np.shape(rot)}")
    if not np.all(np.isfinite(r)):
        raise ValueError(f"{name}: contains NaN or infinite values")
    err = np.abs(np.einsum("kji,kjl->kil", r, r) - np.eye(3)).max()
    if err > 1e-6 or np.any(np.linalg.det(r) < 0):
        raise ValueError(f"{name}: not a rotation matrix (R^T R - I off by {err:.2g}); build it "
                         "with cablefk.model.robot.rotation(angles)")
    return r


def _centres(robot: Robot, rot: FloatArray) -> FloatArray:
    """Ball centres ``p_i = a_i - R b_i`` of the COM for each cable, ``(m, n, 3)``, m."""
    return robot.anchors[None] - np.einsum("kij,nj->kni", rot, robot.attachments)


#: Weight of the force rows against the moment rows in :func:`static_tensions`: the force
#: balance is the SOCP's own optimality condition and must hold; the moment rows pick the
#: physical tensions out of the duals' null space.
_FORCE_WEIGHT = 1e6


def _wrench_matrices(robot: Robot, position: FloatArray, rot: FloatArray) -> FloatArray:
    """``(m, 6, n)`` weighted wrench columns ``[w u_i; (R b_i) x u_i / arm]`` per sample."""
    rb = np.einsum("kij,nj->kni", rot, robot.attachments)
    d = robot.anchors[None] - position[:, None, :] - rb
    u = d / np.linalg.norm(d, axis=-1, keepdims=True)
    arm = float(np.linalg.norm(robot.attachments, axis=1).max())
    # A point mass has no moment balance: its moment rows are zero and drop out.
    moment = np.cross(rb, u) / arm if arm > 0 else np.zeros_like(u)
    return np.concatenate([_FORCE_WEIGHT * u, moment], axis=-1).transpose(0, 2, 1)


def static_tensions(robot: Robot, position: ArrayLike, R: ArrayLike,
                    taut: ArrayLike) -> FloatArray:
    """Cable tensions (N) that hold the EE at rest at ``(position, R)`` with the ``taut`` cables.

    Non-negative least squares on the wrench balance ``sum_i T_i u_i = m g e_z`` (enforced,
    weighted) and ``sum_i T_i (R b_i) x u_i = 0`` (about the COM, in least squares), ``u_i``
    the unit vector from the attachment to the anchor; slack cables carry 0.

    Why not the SOCP duals alone: with 4 or more taut cables the fixed-orientation SOCP has
    3 stationarity equations for >= 4 multipliers, so its duals are not unique (Clarabel
    returns one of a family). The moment balance, which holds at an equilibrium orientation,
    makes them unique. With at most 3 independent taut cables both agree.

    Args:
        position: ``(m, 3)`` or ``(3,)`` COM, m.
        R: ``(m, 3, 3)`` or ``(3, 3)`` rotations.
        taut: ``(m, n)`` or ``(n,)`` bool.

    Returns:
        ``(m, n)`` or ``(n,)`` tensions, N.
    """
    single = np.ndim(position) == 1
    pos = np.atleast_2d(np.asarray(position, dtype=float))
    rot = np.asarray(R, dtype=float).reshape(-1, 3, 3)
    taut = np.atleast_2d(np.asarray(taut, dtype=bool))
    mats = _wrench_matrices(robot, pos, rot)
    target = np.zeros(6)
    target[2] = _FORCE_WEIGHT * robot.weight
    tension = np.zeros(taut.shape)
    # Unconstrained least squares per taut pattern (batched), NNLS only where it goes negative.
    for pattern in np.unique(taut, axis=0):
        if not pattern.any():
            continue
        rows = np.flatnonzero((taut == pattern).all(axis=1))
        sub = mats[rows][:, :, pattern]
        # Minimum-norm solution: unique tensions when the taut cables' wrenches are
        # independent; when not (e.g. 4 concurrent cable lines of a symmetric pose) the
        # rigid-cable tensions are indeterminate and this picks the equal-compliance one.
        sol = np.einsum("kij,j->ki", np.linalg.pinv(sub, rcond=1e-10), target)
        for r_i in np.flatnonzero(sol.min(axis=1) < 0):
            sol[r_i] = nnls(sub[r_i], target)[0]
        tension[np.ix_(rows, np.flatnonzero(pattern))] = sol
    return tension[0] if single else tension


def _finish(robot: Robot, params: StaticsParams, centres: FloatArray, rot: FloatArray,
            lengths: FloatArray, position: FloatArray, lam: FloatArray,
            ok: NDArray[np.bool_], tensions: bool) -> tuple:
    """Positions, tensions (N), dual tensions (N), taut flags; NaN where not ``ok``.

    ``tensions=False`` skips the moment-balanced tensions (left NaN): a caller that needs
    only the position saves most of the post-processing time.
    """
    position = np.where(ok[:, None], position, np.nan)
    dual = np.where(ok[:, None], robot.weight * np.maximum(lam, 0.0), np.nan)
    dist = np.linalg.norm(position[:, None, :] - centres, axis=-1)
    taut = np.where(ok[:, None], dist >= lengths - params.taut_tol, False)
    tension = np.full_like(dual, np.nan)
    if tensions and ok.any():
        tension[ok] = static_tensions(robot, position[ok], rot[ok], taut[ok])
    return position, tension, dual, taut


class _SOCPBase:
    """Shared input checks and batching of the two SOCP back-ends."""

    def __init__(self, robot: Robot, params: StaticsParams | None = None) -> None:
        if not isinstance(robot, Robot):
            raise ValueError("robot: expected a cablefk.model.robot.Robot, "
                             f"got {type(robot).__name__}")
        self.robot = robot
        self.params = params or StaticsParams()

    def solve(self, lengths: ArrayLike, R: ArrayLike, tensions: bool = True) -> SOCPResult:
        """Lowest COM position for ``(n,)`` lengths (m) at rotation ``R`` ``(3, 3)``.

        ``tensions=False`` leaves ``.tension`` NaN (faster; ``.dual_tension`` is kept).
        """
        lengths = self.robot.check_lengths(lengths)
        if lengths.shape != (self.robot.n_cables,):
            raise ValueError(f"lengths: expected shape ({self.robot.n_cables},), got "
                             f"{lengths.shape}; use solve_many for several samples")
        return self._run(lengths[None], _check_rotations(R, 1), tensions)[0]

    def solve_many(self, lengths: ArrayLike, R: ArrayLike,
                   tensions: bool = True) -> SOCPBatchResult:
        """Lowest COM positions for ``(m, n)`` lengths (m) at ``(m, 3, 3)`` or one ``(3, 3)`` R."""
        lengths = self.robot.check_lengths(np.atleast_2d(lengths))
        if lengths.ndim != 2:
            raise ValueError(f"lengths: expected shape (m, n), got {lengths.shape}")
        return self._run(lengths, _check_rotations(R, lengths.shape[0]), tensions)

    def _run(self, lengths: FloatArray, rot: FloatArray, tensions: bool) -> SOCPBatchResult:
        """Solve checked ``(m, n)`` lengths at checked ``(m, 3, 3)`` rotations."""
        start = time.perf_counter()
        centres = _centres(self.robot, rot)
        pos, lam, status = self._solve_centres(centres, lengths)
        ok = status == OPTIMAL
        pos, tension, dual, taut = _finish(self.robot, self.params, centres, rot, lengths, pos,
                                           lam, ok, tensions)
        return SOCPBatchResult(pos, tension, dual, taut, status, time.perf_counter() - start)

    def _solve_centres(self, centres: FloatArray, lengths: FloatArray) -> tuple:
        raise NotImplementedError


class FixedOrientationSOCP(_SOCPBase):
    """``min z s.t. ||c - p_i|| <= L_i`` with cvxpy Parameters, compiled once, solved by Clarabel.

    ``batch_size`` samples are stacked into one block-diagonal problem (cvxpy's per-solve
    overhead, about 2 ms here, then spreads over the batch). A batch whose stacked problem is
    not optimal (one infeasible sample makes all of it infeasible) is re-solved one sample at a
    time, so each sample gets its own status.
    """

    def __init__(self, robot: Robot, params: StaticsParams | None = None,
                 batch_size: int | None = None) -> None:
        super().__init__(robot, params)
        self.batch_size = int(batch_size or self.params.batch_size)
        if self.batch_size < 1:
            raise ValueError("batch_size: must be a positive integer")
        self._problems: dict[int, tuple] = {}

    def _problem(self, k: int) -> tuple:
        """The compiled problem for ``k`` stacked samples: (problem, C, P, L, constraint)."""
        if k not in self._problems:
            import cvxpy as cp

            n = self.robot.n_cables
            c = cp.Variable((3, k))
            centres = cp.Parameter((3, n * k))
            lengths = cp.Parameter(n * k, nonneg=True)
            # Column j of c @ spread is the COM of the sample that cable column j belongs to.
            spread = sp.kron(sp.eye(k), np.ones((1, n)), format="csc")
            cone = cp.SOC(lengths, c @ spread - centres, axis=0)
            problem = cp.Problem(cp.Minimize(cp.sum(c[2])), [cone])
            self._problems[k] = (problem, c, centres, lengths, cone)
        return self._problems[k]

    def _solve_block(self, centres: FloatArray, lengths: FloatArray) -> tuple:
        k, n = lengths.shape
        problem, c, p_par, l_par, cone = self._problem(k)
        import cvxpy as cp  # already loaded by _problem: a dictionary look-up

        p_par.value = centres.reshape(k * n, 3).T
        l_par.value = lengths.reshape(-1)
        try:
            with warnings.catch_warnings():  # "may be inaccurate" on infeasible: status says it
                warnings.simplefilter("ignore", UserWarning)
                problem.solve(solver=cp.CLARABEL, **self.params.clarabel)
            status = _CVXPY_STATUS.get(problem.status, ERROR)
        except cp.error.SolverError:
            status = ERROR
        if status != OPTIMAL:
            return np.full((k, 3), np.nan), np.full((k, n), np.nan), status
        return c.value.T.copy(), np.asarray(cone.dual_value[0]).reshape(k, n), status

    def _solve_centres(self, centres: FloatArray, lengths: FloatArray) -> tuple:
        m, n = lengths.shape
        pos, lam = np.full((m, 3), np.nan), np.full((m, n), np.nan)
        status = np.full(m, ERROR, dtype=object)
        for lo in range(0, m, self.batch_size):
            sl = slice(lo, min(lo + self.batch_size, m))
            size = sl.stop - sl.start
            block = self._solve_block(centres[sl], lengths[sl]) if size > 1 else None
            if block is not None and block[2] == OPTIMAL:
                pos[sl], lam[sl], status[sl] = block
                continue
            for j in range(sl.start, sl.stop):  # one by one: each sample its own status
                p1, l1, status[j] = self._solve_block(centres[j:j + 1], lengths[j:j + 1])
                pos[j], lam[j] = p1[0], l1[0]
        return pos, lam, status.astype(str)


class ClarabelSOCP(_SOCPBase):
    """The same SOCP handed to Clarabel directly (no cvxpy), re-solved by updating ``b``.

    Clarabel's form is ``min q^T x s.t. b - A x in K``; with ``x = c`` and one 4-D second-order
    cone per cable, ``s_i = [L_i; p_i - c]``, so ``A`` is constant and only ``b`` changes.
    """

    def __init__(self, robot: Robot, params: StaticsParams | None = None) -> None:
        super().__init__(robot, params)
        n = robot.n_cables
        block = np.vstack([np.zeros((1, 3)), np.eye(3)])
        self._a = sp.csc_matrix(np.vstack([block] * n))
        self._q = np.array([0.0, 0.0, 1.0])
        self._p = sp.csc_matrix((3, 3))
        self._cones = [clarabel.SecondOrderConeT(4)] * n
        self._settings = clarabel.DefaultSettings()
        self._settings.verbose = False
        for key, value in self.params.clarabel.items():
            setattr(self._settings, key, value)
        self._solver: Any = None

    def _solve_one(self, centres: FloatArray, lengths: FloatArray) -> tuple:
        b = np.column_stack([lengths, centres]).reshape(-1)
        if self._solver is None:
            self._solver = clarabel.DefaultSolver(self._p, self._q, self._a, b, self._cones,
                                                  self._settings)
        else:
            self._solver.update(b=b)
        sol = self._solver.solve()
        name = str(sol.status).split(".")[-1]
        status = OPTIMAL if name in _CLARABEL_OPTIMAL else (
            INFEASIBLE if name in _CLARABEL_INFEASIBLE else ERROR)
        if status != OPTIMAL:
            return np.full(3, np.nan), np.full(len(lengths), np.nan), status
        return np.array(sol.x), np.array(sol.z)[0::4], status

    def _solve_centres(self, centres: FloatArray, lengths: FloatArray) -> tuple:
        m, n = lengths.shape
        pos, lam = np.empty((m, 3)), np.empty((m, n))
        status = np.empty(m, dtype=object)
        for j in range(m):
            pos[j], lam[j], status[j] = self._solve_one(centres[j], lengths[j])
        return pos, lam, status.astype(str)


# One compiled program per robot and back-end, reused by the module-level conveniences.
_CACHE: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def socp_solver(robot: Robot, backend: str = "cvxpy",
                params: StaticsParams | None = None) -> _SOCPBase:
    """A cached SOCP solver for ``robot``: ``backend`` ``"cvxpy"`` or ``"clarabel"``."""
    if backend not in ("cvxpy", "clarabel"):
        raise ValueError(f"backend: expected 'cvxpy' or 'clarabel', got {backend!r}")
    if params is not None:
        return (FixedOrientationSOCP if backend == "cvxpy" else ClarabelSOCP)(robot, params)
    per_robot = _CACHE.setdefault(robot, {})
    if backend not in per_robot:
        per_robot[backend] = (FixedOrientationSOCP if backend == "cvxpy" else ClarabelSOCP)(robot)
    return per_robot[backend]


def lowest_point_fixed_orientation(robot: Robot, lengths: ArrayLike, R: ArrayLike,
                                   backend: str = "cvxpy") -> SOCPResult:
    """Lowest COM position (m) and tensions (N) for ``(n,)`` lengths at rotation ``R (3, 3)``."""
    return socp_solver(robot, backend).solve(lengths, R)


def point_mass(robot: Robot) -> Robot:
    """The robot with every attachment at the COM (``b_i = 0``): the controller's model."""
    return robot.replace(attachments=np.zeros_like(robot.attachments))


def lowest_point_point_mass(robot: Robot, lengths: ArrayLike, backend: str = "cvxpy",
                            tensions: bool = True) -> SOCPResult:
    """Lowest point of the intersection of the balls ``||c - a_i|| <= L_i`` (``b_i = 0``)."""
    per_robot = _CACHE.setdefault(robot, {})
    if "point_mass" not in per_robot:
        per_robot["point_mass"] = point_mass(robot)
    return socp_solver(per_robot["point_mass"], backend).solve(lengths, np.eye(3), tensions)


def outer_ball_lowest_point(robot: Robot, lengths: ArrayLike, backend: str = "clarabel",
                            tensions: bool = True) -> SOCPResult:
    """Lowest point of the balls ``||c - a_i|| <= L_i + |b_i|`` (the outer shells of eq. 6).

    Every reachable COM lies in these balls, so ``"infeasible"`` here proves the lengths admit
    no pose at all, and the height found is a lower bound on the equilibrium height.
    """
    lengths = robot.check_lengths(lengths)
    return lowest_point_point_mass(robot, outer_radii(robot, lengths), backend, tensions)


# --------------------------------------------------------------------------- eq. 5, SLSQP
@dataclasses.dataclass(frozen=True)
class EquilibriumResult:
    """Lowest equilibrium found by multi-start eq. 5.

    Attributes:
        pose: ``(6,)`` ``[x, y, z, alpha, beta, gamma]`` (m, rad; canonical angles), NaN if
            no start converged.
        taut: ``(n,)`` cables at their length.
        tension: ``(n,)`` cable tensions at the optimum, N, from the wrench balance
            (:func:`static_tensions`); equal to the multipliers when those are unique.
        dual_tension: ``(n,)`` the SLSQP multipliers scaled to Newtons, ``m g mu_i``.
        residual: norm of the static wrench imbalance ``sum_i T_i [u_i; R b_i x u_i] - [m g
            e_z; 0]`` at the optimum, N (N m for the moment part).
        n_local_minima: distinct local minima found across the starts (see ``minima``).
        minima: ``(k, 6)`` distinct local minima, lowest first.
        minima_counts: ``(k,)`` how many starts ended in each minimum.
        unique_lowest: no other minimum lies within ``minima_height_tol`` of the lowest.
        n_converged: starts that ended in a feasible local minimum.
        status: ``"optimal"``, ``"infeasible"`` (no pose fits the lengths) or ``"failed"``.
        seconds: wall time of the whole multi-start solve, s.
    """

    pose: FloatArray
    taut: NDArray[np.bool_]
    tension: FloatArray
    dual_tension: FloatArray
    residual: float
    n_local_minima: int
    minima: FloatArray
    minima_counts: NDArray[np.int_]
    unique_lowest: bool
    n_converged: int
    status: str
    seconds: float

    @property
    def solved(self) -> bool:
        """An optimal pose was found (the lowest of the starts; one member of the family of
        :class:`cablefk.physics.equilibrium.Equilibrium`)."""
        return self.status == OPTIMAL


def euler_rate_matrix(angles: ArrayLike) -> FloatArray:
    """``E (3, 3)`` with ``omega = E @ [alpha', beta', gamma']`` for ``R = Rz Ry Rx``.

    ``omega = gamma' e_z + beta' Rz e_y + alpha' Rz Ry e_x`` (world frame).
    """
    _, b, g = np.asarray(angles, dtype=float)
    cb, sb, cg, sg = np.cos(b), np.sin(b), np.cos(g), np.sin(g)
    return np.array([[cg * cb, -sg, 0.0], [sg * cb, cg, 0.0], [-sb, 0.0, 1.0]])


class _Eq5:
    """Constraint values ``L_i - d_i(v)`` and their Jacobian for SLSQP (``v`` the pose)."""

    def __init__(self, robot: Robot, lengths: FloatArray) -> None:
        self.a, self.b, self.lengths = robot.anchors, robot.attachments, lengths

    # SLSQP calls these a few thousand times a solve. np.linalg.norm and np.cross spend most
    # of their time checking and moving axes; the expressions below are theirs, operation for
    # operation (the same floating-point results), without that overhead.
    def _geometry(self, v: FloatArray) -> tuple:
        rb = self.b @ rotation(v[3:]).T
        d = v[:3] + rb - self.a  # (n, 3) anchor -> attachment
        return rb, d, np.sqrt(np.add.reduce(d * d, axis=1))

    def fun(self, v: FloatArray) -> FloatArray:
        return self.lengths - self._geometry(v)[2]

    def jac(self, v: FloatArray) -> FloatArray:
        rb, d, dist = self._geometry(v)
        u = d / dist[:, None]
        return -np.hstack([u, _cross_rows(rb, u) @ euler_rate_matrix(v[3:])])


def _cross_rows(a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise cross products of two ``(n, 3)`` arrays, as ``np.cross`` computes them."""
    out = np.empty_like(a)
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


_GRAD_Z = np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])


def wrench_residual(robot: Robot, pose: FloatArray, tension: FloatArray) -> float:
    """Norm of ``sum_i T_i [u_i; (R b_i) x u_i] - [0, 0, m g, 0, 0, 0]`` at ``pose``, N.

    ``u_i`` is the unit vector from the attachment to the anchor; the moment is about the COM.
    """
    rb = robot.attachments @ rotation(pose[3:]).T
    d = robot.anchors - pose[:3] - rb
    u = d / np.linalg.norm(d, axis=1, keepdims=True)
    wrench = np.concatenate([tension @ u, tension @ np.cross(rb, u)])
    wrench[2] -= robot.weight
    return float(np.linalg.norm(wrench))


def _start_poses(robot: Robot, lengths: FloatArray, starts: int | ArrayLike,
                 rng: np.random.Generator, params: StaticsParams,
                 fallback: FloatArray) -> FloatArray:
    """``(m, 6)`` start poses: level first, then random angles, each at its SOCP lowest point.

    Each random angle is uniform in ``[-lim, lim]``, ``lim = min(start_angle, angle_bound)``
    (``start_angle`` when ``angle_bound`` is None).

    A start whose orientation admits no position falls back to the outer-ball lowest point
    (infeasible for the rigid EE, SLSQP copes).
    """
    if not isinstance(starts, int | np.integer):
        arr = np.asarray(starts, dtype=float)
        if arr.ndim != 2 or arr.shape[1] != 6 or not np.all(np.isfinite(arr)):
            raise ValueError(f"starts: expected an int or finite (m, 6) poses, got {arr.shape}")
        return arr
    if starts < 1:
        raise ValueError(f"starts: need at least one start, got {starts}")
    lim = params.start_angle if params.angle_bound is None else min(params.start_angle,
                                                                     params.angle_bound)
    angles = np.vstack([np.zeros((1, 3)), rng.uniform(-lim, lim, (starts - 1, 3))])
    socp = socp_solver(robot, "clarabel").solve_many(
        np.broadcast_to(lengths, (starts, len(lengths))), rotation(angles), tensions=False)
    pos = np.where(np.isfinite(socp.position), socp.position, fallback)
    return np.hstack([pos, angles])


def _local_minimum(problem: _Eq5, v0: FloatArray, bounds: list | None,
                   params: StaticsParams) -> tuple[FloatArray, FloatArray] | None:
    """One SLSQP run; ``(pose, multipliers)`` if it ends feasible and converged, else None."""
    res = minimize(lambda v: v[2], v0, jac=lambda v: _GRAD_Z, method="SLSQP", bounds=bounds,
                   constraints=[{"type": "ineq", "fun": problem.fun, "jac": problem.jac}],
                   options={"ftol": params.ftol, "maxiter": params.maxiter})
    if not res.success or problem.fun(res.x).min() < -params.feasibility_tol:
        return None
    pose = res.x.copy()
    pose[3:] = angles_from_rotation(rotation(pose[3:]))
    return pose, np.asarray(res.multipliers, dtype=float)[: len(problem.lengths)]


def pose_distance(robot: Robot, pose1: ArrayLike, pose2: ArrayLike) -> FloatArray:
    """Largest distance (m) between the COMs and between matching attachment points.

    Broadcasts over leading axes of ``(..., 6)`` poses.
    """
    pts1 = np.concatenate([np.asarray(pose1)[..., None, :3],
                           robot.attachment_points(pose1)], axis=-2)
    pts2 = np.concatenate([np.asarray(pose2)[..., None, :3],
                           robot.attachment_points(pose2)], axis=-2)
    return np.linalg.norm(pts1 - pts2, axis=-1).max(axis=-1)


def _cluster(robot: Robot, poses: FloatArray,
             params: StaticsParams) -> tuple[list[int], list[int]]:
    """Group poses (sorted by height) into distinct minima: (representative indices, counts)."""
    reps: list[int] = []
    counts: list[int] = []
    for k in range(len(poses)):
        for j, r in enumerate(reps):
            if pose_distance(robot, poses[k], poses[r]) < params.minima_tol:
                counts[j] += 1
                break
        else:
            reps.append(k)
            counts.append(1)
    return reps, counts


def _empty_result(robot: Robot, status: str, seconds: float) -> EquilibriumResult:
    n = robot.n_cables
    return EquilibriumResult(np.full(6, np.nan), np.zeros(n, bool), np.full(n, np.nan),
                             np.full(n, np.nan), np.nan, 0, np.empty((0, 6)), np.empty(0, int),
                             False, 0, status, seconds)


def _as_rng(seed: int | np.random.Generator | np.random.SeedSequence) -> np.random.Generator:
    return seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)


def lowest_equilibrium(robot: Robot, lengths: ArrayLike, starts: int | ArrayLike | None = None,
                       seed: int | np.random.Generator | np.random.SeedSequence = 0,
                       angle_limit: float | None = None,
                       params: StaticsParams | None = None) -> EquilibriumResult:
    """Eq. 5 by multi-start SLSQP: the lowest COM over all poses with cables within length.

    Args:
        robot: the robot.
        lengths: ``(n,)`` cable lengths, m.
        starts: number of starts (default ``params.starts``; the first is level, the others
            have random angles within ``params.start_angle``, each placed at its fixed-
            orientation SOCP optimum, so every start is feasible), or ``(m, 6)`` start poses.
        seed: seed or Generator of the random start angles.
        angle_limit: bound on ``|alpha|, |beta|, |gamma|``, rad (eq. 5 prints pi/4); ``None``
            falls back to ``params.angle_bound`` (``None`` = unbounded: the physical
            equilibrium).
        params: numerical settings (:class:`StaticsParams`).

    Returns:
        :class:`EquilibriumResult`. Lengths for which even the outer balls of eq. 6 do not
        intersect come back with ``status="infeasible"`` and a NaN pose.
    """
    params = params or StaticsParams()
    if angle_limit is not None:
        if not 0 < angle_limit <= np.pi:
            raise ValueError(f"angle_limit: expected a bound in (0, pi] rad, got {angle_limit}")
        params = dataclasses.replace(params, angle_bound=float(angle_limit))
    lengths = robot.check_lengths(lengths)
    if lengths.shape != (robot.n_cables,):
        raise ValueError(f"lengths: expected shape ({robot.n_cables},), got {lengths.shape}")
    t0 = time.perf_counter()
    bound_point = outer_ball_lowest_point(robot, lengths, tensions=False)
    if bound_point.status == INFEASIBLE:
        return _empty_result(robot, INFEASIBLE, time.perf_counter() - t0)
    starts = params.starts if starts is None else starts
    v0s = _start_poses(robot, lengths, starts, _as_rng(seed), params, bound_point.position)
    bound = params.angle_bound
    bounds = None if bound is None else [(None, None)] * 3 + [(-bound, bound)] * 3
    problem = _Eq5(robot, lengths)
    found = [m for m in (_local_minimum(problem, v0, bounds, params) for v0 in v0s) if m]
    if not found:
        return _empty_result(robot, "failed", time.perf_counter() - t0)
    order = np.argsort([p[2] for p, _ in found], kind="stable")
    poses = np.array([found[k][0] for k in order])
    reps, counts = _cluster(robot, poses, params)
    best_pose, mult = found[order[0]]
    taut = problem.fun(best_pose) <= params.taut_tol
    tension = static_tensions(robot, best_pose[:3], rotation(best_pose[3:]), taut)
    minima = poses[reps]
    unique = len(reps) == 1 or minima[1, 2] - minima[0, 2] > params.minima_height_tol
    return EquilibriumResult(
        pose=best_pose, taut=taut, tension=tension,
        dual_tension=robot.weight * np.maximum(mult, 0.0),
        residual=wrench_residual(robot, best_pose, tension), n_local_minima=len(reps),
        minima=minima, minima_counts=np.array(counts), unique_lowest=bool(unique),
        n_converged=len(found), status=OPTIMAL, seconds=time.perf_counter() - t0)


# --------------------------------------------------------------------------- validation
def lowest_points(robot: Robot, lengths: ArrayLike, pose: ArrayLike,
                  params: StaticsParams | None = None) -> dict[str, FloatArray]:
    """The lowest point of one length set four ways (the paper's Fig. 5), each ``(3,)`` m.

    ``shells``: the outer shells' lowest point (a lower bound); ``socp``: the
    fixed-orientation SOCP at ``pose``'s orientation; ``eq5``: multi-start eq. 5;
    ``mujoco``: ``pose[:3]``, the simulator's rest position (``pose`` is ``(6,)``, m and rad).
    """
    pose = np.asarray(pose, dtype=float)
    socp = lowest_point_fixed_orientation(robot, lengths, rotation(pose[3:]))
    eq5 = lowest_equilibrium(robot, lengths, params=params)
    shells = outer_ball_lowest_point(robot, lengths)
    return {"shells": shells.position, "socp": socp.position, "eq5": eq5.pose[:3],
            "mujoco": pose[:3]}


def validate_rest_poses(robot: Robot, lengths: ArrayLike, poses: ArrayLike, tensions: ArrayLike,
                        solver: _SOCPBase | None = None) -> dict[str, FloatArray]:
    """Re-solve the fixed-orientation SOCP at each rest orientation and compare.

    A rest pose of the simulator is the lowest point at its own orientation, so the convex
    program must return the same position; its tensions (:func:`static_tensions`) must match
    the simulator's.

    Args:
        lengths: ``(m, n)`` cable lengths, m.
        poses: ``(m, 6)`` rest poses (m, rad).
        tensions: ``(m, n)`` simulator tensions, N.
        solver: SOCP back-end (default: the cached cvxpy one, batched).

    Returns:
        Arrays of length ``m``: ``position_error_m`` (distance), ``tension_error_n`` (largest
        per-cable difference), ``status``, ``n_taut_socp``, and the SOCP ``taut (m, n)``,
        ``position (m, 3)``
        and ``tension (m, n)``.
    """
    lengths = robot.check_lengths(np.atleast_2d(lengths))
    poses = np.atleast_2d(np.asarray(poses, dtype=float))
    tensions = np.atleast_2d(np.asarray(tensions, dtype=float))
    if poses.shape != (len(lengths), 6) or tensions.shape != lengths.shape:
        raise ValueError(f"poses, tensions: expected shapes ({len(lengths)}, 6) and "
                         f"{lengths.shape}, got {poses.shape} and {tensions.shape}")
    if not np.all(np.isfinite(poses)):
        raise ValueError("poses: contains NaN (drop samples that did not converge first)")
    solver = solver or socp_solver(robot, "cvxpy")
    res = solver.solve_many(lengths, rotation(poses[:, 3:]))
    return {
        "position_error_m": np.linalg.norm(res.position - poses[:, :3], axis=1),
        "tension_error_n": np.abs(res.tension - tensions).max(axis=1),
        "status": res.status,
        "n_taut_socp": res.taut.sum(axis=1),
        "taut": res.taut,
        "position": res.position,
        "tension": res.tension,
        "seconds": np.full(len(lengths), res.seconds / max(len(lengths), 1)),
    }
