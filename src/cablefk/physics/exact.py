"""Exact FK: a learned pose estimate refined to the lowest equilibrium of eq. 5.

The learned FK (:class:`cablefk.learn.fk.FKModel`) is a regression: a fraction of a
millimetre off on the zero-angle IK manifold it was trained on, more off it. The exact
answer is a warm-started Newton solve away (:func:`cablefk.physics.kkt.refine`: Newton on the
KKT conditions of eq. 5 with an active set and a second-order test). :func:`solve_exact` runs
that refinement from a few starts per query and keeps the lowest strict local minimum.

Statuses (:data:`STATUSES`):

- ``"exact"``: a strict local minimum of eq. 5 (KKT residual below
  :data:`cablefk.physics.kkt.NEWTON_TOL`, reduced Hessian positive definite), the lowest of the
  minima reached from the starts. Guaranteed: it is an equilibrium and a strict local minimum
  of the height. *Lowest* is guaranteed only over the basins of the starts, which is what
  guards against the wrong basin: the learned estimate and the zero-angle lowest point of the
  balls the settler starts from always; the estimate's position at the four tilts of
  :data:`TILTED_STARTS` unless the first two *corroborate* each other (both reach the same
  accepted minimum, :data:`AGREE`, within :data:`TRUST_RADIUS` of the estimate; the guards
  would then almost always confirm it, and skipping them is what makes a query fast). No
  cheap certificate of global optimality exists for eq. 5 (it is not convex over
  orientations).
- ``"neutral"``: the same, but the reduced Hessian is singular: the end-effector can turn
  without raising its centre of mass (e.g. two taut diagonal cables whose attachment line
  passes through the centre of mass). The position is exact, the angles are not set by the
  lengths; the representative returned is the most level pose of the neutral family
  (largest ``R[2, 2]``) that keeps every cable within its length.
- ``"infeasible"``: no pose satisfies the lengths, proved: the outer balls of eq. 6 (radius
  ``L_i + |b_i|`` about ``a_i``) do not meet (closed form,
  :func:`cablefk.physics.balls.lowest_point_in_balls`), or, where they meet but no start
  reached a minimum, a covering of the rotations shows that no rotation leaves room for the
  centre of mass (:func:`cablefk.physics.balls.no_pose_fits`, tens of milliseconds). The
  pose is NaN.
- ``"failed"``: no start converged to a local minimum, no proof of infeasibility was found,
  nor did the refinement of an SLSQP solve of eq. 5 from the same starts succeed (the safety
  net, rare and slow); the pose is the learned estimate, flagged, never passed off as exact.

Units SI: lengths m, poses ``[x, y, z, alpha, beta, gamma]`` in m and rad, tensions N.
"""

from __future__ import annotations

import math
import weakref
from concurrent.futures import ThreadPoolExecutor
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cablefk import extensions
from cablefk.model.robot import Robot, angles_from_rotation, check_lengths, rotation, rotation_angle
from cablefk.physics import kkt
from cablefk.physics.balls import lowest_point_in_balls, no_pose_fits, outer_radii

FloatArray = NDArray[np.float64]

# None without a C compiler at install time, or with CABLEFK_NO_EXTENSION=1.
_exactfk = extensions.load("cablefk.physics._exactfk")
#: Which path :func:`solve_exact` takes by default: ``"c"`` (compiled) or ``"numpy"``.
BACKEND = "numpy" if _exactfk is None else "c"

#: The statuses of an exact FK answer, in order of trust.
STATUSES = ("exact", "neutral", "infeasible", "failed")
#: Two minima within this height of each other (m) are tied; the earlier start wins, so the
#: answer does not jump between statically identical poses.
HEIGHT_TIE = 1e-9
#: Damped Newton of the refinement: the largest move (m) and turn (rad) per iteration, the
#: iterations per active set and the active-set rounds. A full Newton step on the KKT system
#: far from the answer can leave the workspace; capped at 5 cm and 1 rad it cannot, and still
#: reaches the lowest minimum from estimates tens of millimetres and degrees off in a few
#: steps (paper robot, 10 mm off the manifold: 94 of 94 estimates converge, 78 with a cap of
#: 5 mm and 0.1 rad, which also needed 9 steps from the settler's zero-angle start).
STEP_LIMIT = (0.05, 1.0)
ITERS = 40
ROUNDS = 8
#: Newton iterations per active set of a second try of the estimate's and the settler's
#: starts where no start reached a minimum (slow, linear convergence near a singular KKT
#: matrix; 2 of 600 test queries), before the SLSQP safety net (a thousand times slower).
RETRY_ITERS = 200
#: Newton iterations per active set of the tilted guard starts (they only look for a lower
#: basin; one that does not converge quickly is dropped).
GUARD_ITERS = 12
#: A cable whose length at the estimate is within this of its own (m) starts taut.
TAUT_GUESS = 1e-3
#: Start orientations (deg) tried at the estimate's position besides the estimate itself:
#: a robot with attachments off the centre-of-mass plane can have two minima far apart in
#: angle (the uneven robot of the tests: 60 deg about x vs 60 deg about y), and the estimate
#: of a model trained near one of them lands in its basin.
TILTED_STARTS = ((50.0, 0.0, 0.0), (-50.0, 0.0, 0.0), (0.0, 50.0, 0.0), (0.0, -50.0, 0.0))
#: Trust radius (m, rad) of the estimate: its refined minimum is corroborated when it lies
#: this close to the estimate (the angle only for a strict minimum) and the settler's start
#: reaches the same minimum; the tilted guards run otherwise. About the controller's model
#: error 10 mm off the manifold it was trained near (p99 26 mm and 56 deg on the paper's
#: robot), so that only an estimate that is plainly wrong (a model used far outside its
#: domain) forces the guards although both starts agree.
TRUST_RADIUS = (0.02, math.radians(45.0))
#: Two refinements reached the same minimum when their positions (m) and, for a strict
#: minimum, rotations (rad) agree this closely (Newton stops at a 1e-11 residual).
AGREE = (1e-8, 1e-6)
#: Bisection steps of the neutral representative (the feasible turn about the neutral axis).
_NEUTRAL_BISECTIONS = 40
#: A neutral direction whose translation exceeds this (m per rad of turn) is not a turn
#: about the centre of mass; its pose is returned as found.
_PURE_TURN = 1e-6


class FKSolution(NamedTuple):
    """Answer of the exact FK for one query or a batch (an immutable named tuple: a control
    loop builds one per tick, and a tuple is the cheapest immutable record).

    Attributes:
        pose: ``(6,)`` or ``(m, 6)`` poses, m and rad (NaN where infeasible; the learned
            estimate where failed).
        tension: ``(n,)`` or ``(m, n)`` cable tensions, N (NaN unless exact or neutral).
        taut: ``(n,)`` or ``(m, n)`` bool, cables carrying load.
        residual: scalar or ``(m,)`` dimensionless equilibrium residual
            (:func:`cablefk.physics.kkt.residual`; NaN unless exact or neutral).
        status: ``str`` or ``(m,)`` array of :data:`STATUSES`.
        estimate: ``(6,)`` or ``(m, 6)`` the learned estimate the refinement started from.
        extrapolated: bool or ``(m,)``: the lengths lie outside the model's training domain
            (the estimate is an extrapolation; the refinement does not care).
        certificate: None, or (``FKModel.solve(..., certify=True)``) the
            :class:`cablefk.physics.equilibrium.Certificate` of the lengths (a list for a
            batch).
        certified: None, or bool / ``(m,)``: the answer is exact or neutral and its height
            lies within the certificate's tolerance of the proved lowest (the global lowest,
            not only the lowest of the starts).
    """

    pose: FloatArray
    tension: FloatArray
    taut: NDArray[np.bool_]
    residual: FloatArray | float
    status: NDArray[np.str_] | str
    estimate: FloatArray
    extrapolated: NDArray[np.bool_] | bool
    certificate: Any = None
    certified: NDArray[np.bool_] | bool | None = None

    @property
    def solved(self) -> NDArray[np.bool_] | bool:
        """Exact or neutral: the position is the equilibrium's."""
        ok = np.isin(np.asarray(self.status), ("exact", "neutral"))
        return bool(ok) if ok.ndim == 0 else ok


def _starts(robot: Robot, L: FloatArray, estimate: FloatArray) -> FloatArray:
    """``(k, m, 6)`` start poses: the estimate, the balls' level start of the settler, and
    the estimate's position tilted by :data:`TILTED_STARTS` (the guards)."""
    balls, has = lowest_point_in_balls(robot.anchors - robot.attachments, L)
    settler = np.zeros_like(estimate)
    settler[:, :3] = np.where(has[:, None], balls, estimate[:, :3])
    tilted = [np.c_[estimate[:, :3], np.broadcast_to(np.radians(a), (len(L), 3))]
              for a in TILTED_STARTS]
    return np.stack([estimate, settler, *tilted])


def taut_guess(robot: Robot, poses: FloatArray, L: FloatArray) -> NDArray:
    """``(m, n)`` cables within :data:`TAUT_GUESS` of their length at ``poses`` (all where
    none is): the first active set of the estimate's and the settler's refinements."""
    guess = robot.ik(poses) >= L - TAUT_GUESS
    return guess | ~guess.any(axis=1, keepdims=True)


def _lowest(poses: FloatArray, ok: NDArray) -> tuple[NDArray, NDArray]:
    """Per sample ``(best start, found)``: the earliest start within :data:`HEIGHT_TIE` of
    the lowest accepted minimum; ``poses`` ``(k, m, 6)``, ``ok`` ``(k, m)``."""
    z = np.where(ok, poses[..., 2], np.inf)
    z_best = z.min(axis=0)
    return np.argmax(z <= z_best + HEIGHT_TIE, axis=0), np.isfinite(z_best)


def _refine_lowest(robot: Robot, L: FloatArray, starts: FloatArray) -> tuple[NDArray, ...]:
    """Refine ``(k, m, 6)`` starts of ``(m, n)`` lengths; per sample the lowest minimum.

    The estimate and the settler's start begin with :func:`taut_guess` at their own pose (at
    the settler's start, the cables that hold the lowest point of the balls: all taut there,
    30 of 94 paper-robot queries 10 mm off the manifold failed, with the guess 3) and may take
    :data:`ITERS` Newton iterations per active set (steps capped by :data:`STEP_LIMIT`); the
    tilted guards start with every cable taut, take :data:`GUARD_ITERS` (a guard that does not
    converge quickly is dropped) and run only where the first two are not
    :func:`_corroborated`. Where no start reached a minimum, the first two once more with
    :data:`RETRY_ITERS`.

    Returns ``(pose, tension, taut, neutral, found)`` with ``(m, ...)`` arrays.
    """
    k, m, _ = starts.shape
    n = L.shape[1]

    def refine(poses: FloatArray, lengths: FloatArray, taut: NDArray, iters: int) -> tuple:
        return kkt.refine(robot, poses, lengths, taut, max_shift=np.inf, max_shift_deg=np.inf,
                          step_limit=STEP_LIMIT, iters=iters, rounds=ROUNDS)

    def run(first: int, rows: NDArray | slice, iters: int) -> tuple:
        poses = starts[first, rows]
        return refine(poses, L[rows], taut_guess(robot, poses, L[rows]), iters)

    every = slice(None)
    parts = [run(0, every, ITERS)]
    if k > 1:
        parts.append(run(1, every, ITERS))
    if k > 2:
        guard = np.flatnonzero(~_corroborated(parts[0], parts[1], starts[0]))
        out = refine(starts[2:, guard].reshape(-1, 6), np.tile(L[guard], (k - 2, 1)),
                     np.ones(((k - 2) * len(guard), n), dtype=bool), GUARD_ITERS)
        # Rows of the (k - 2) * m guard layout that ran; the others (corroborated) are not ok.
        ran = (np.arange(k - 2)[:, None] * m + guard).ravel()
        full = tuple(np.zeros(((k - 2) * m,) + a.shape[1:], dtype=a.dtype) for a in out)
        for arr, part in zip(full, out, strict=True):
            arr[ran] = part
        parts.append(full)
    refined, ten, taut, ok, neutral = (np.concatenate(a) for a in zip(*parts, strict=True))
    best, found = _lowest(refined.reshape(k, m, 6), ok.reshape(k, m))
    lost = np.flatnonzero(~found)
    if lost.size:  # the first two starts once more, patiently (as the compiled path)
        for first in range(min(k, 2)):
            again = run(first, lost, RETRY_ITERS)
            for arr, part in zip((refined, ten, taut, ok, neutral), again, strict=True):
                arr[first * m + lost] = part
        best, found = _lowest(refined.reshape(k, m, 6), ok.reshape(k, m))
    pick = best * m + np.arange(m)
    return refined[pick], ten[pick], taut[pick], neutral[pick] & found, found


def _corroborated(first: tuple, second: tuple, estimate: FloatArray) -> NDArray:
    """``(m,)`` bool: the estimate's refinement ``first`` and the settler start's ``second``
    (outputs of :func:`cablefk.physics.kkt.refine`) reached the same local minimum
    (:data:`AGREE`), within :data:`TRUST_RADIUS` of the ``(m, 6)`` estimate."""
    pa, _, _, ok_a, neu_a = first
    pb, _, _, ok_b, neu_b = second
    ra, rb, re = rotation(pa[:, 3:]), rotation(pb[:, 3:]), rotation(estimate[:, 3:])
    turn = rotation_angle(np.swapaxes(ra, 1, 2) @ rb)
    same = (np.linalg.norm(pa[:, :3] - pb[:, :3], axis=1) <= AGREE[0]) & (
        neu_a | neu_b | (turn <= AGREE[1]))
    near = (np.linalg.norm(pa[:, :3] - estimate[:, :3], axis=1) <= TRUST_RADIUS[0]) & (
        neu_a | (rotation_angle(np.swapaxes(re, 1, 2) @ ra) <= TRUST_RADIUS[1]))
    return ok_a & ok_b & same & near


def _slsqp_starts(robot: Robot, L: FloatArray, starts: FloatArray) -> FloatArray:
    """``(1, m, 6)`` local minima of eq. 5 by SLSQP from the same starts (NaN if none).

    The safety net for the rare sample where no Newton start converged: SLSQP descends on
    the height, so it reaches a minimum where Newton on the KKT system cycles; its answer is
    only a start, made exact by the refinement.
    """
    from cablefk.physics.statics import lowest_equilibrium

    out = np.full((1, len(L), 6), np.nan)
    for j in range(len(L)):
        res = lowest_equilibrium(robot, L[j], starts=starts[:, j])
        if res.status == "optimal":
            out[0, j] = res.pose
    return out


def solve_exact(robot: Robot, lengths: ArrayLike, estimate: ArrayLike,
                backend: str | None = None, threads: int = 1) -> dict[str, NDArray]:
    """Exact equilibria of ``(m, n)`` lengths from ``(m, 6)`` estimates (see module doc).

    Args:
        robot: the robot; lengths: ``(m, n)`` (or ``(n,)``) cable lengths, m; estimate:
            ``(m, 6)`` start poses (m, rad), e.g. ``FKModel.predict``.
        backend: ``"c"`` (the compiled refinement, ``src/cablefk/physics/_exactfk.c``: the
            same algorithm; a sample it leaves failed goes on to the numpy path and its SLSQP
            safety net) or ``"numpy"``; default :data:`BACKEND`.
        threads: threads of the compiled path for a batch (the numpy path uses one).

    Returns:
        dict of ``(m, ...)`` arrays: ``pose``, ``tension``, ``taut``, ``residual``, ``status``.
    """
    L = np.atleast_2d(check_lengths(lengths, robot.n_cables, "lengths", max_ndim=2))
    est = np.atleast_2d(np.asarray(estimate, dtype=float))
    if est.shape != (len(L), 6):
        raise ValueError(f"estimate: expected shape ({len(L)}, 6), got {est.shape}")
    backend = BACKEND if backend is None else backend
    if backend not in ("c", "numpy"):
        raise ValueError(f"backend: expected 'c' or 'numpy', got {backend!r}")
    if backend == "c":
        if _exactfk is None:
            raise ValueError("backend: 'c' needs the compiled extension (make venv)")
        return _solve_c(robot, L, est, threads)
    return _solve_numpy(robot, L, est)


_SETUPS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
#: Rows below which a batch is not split across threads.
MIN_ROWS_PER_THREAD = 500


def settings_key() -> tuple:
    """The solver constants the compiled path takes (a key: tests change them)."""
    return (STEP_LIMIT, ITERS, ROUNDS, HEIGHT_TIE, TILTED_STARTS, GUARD_ITERS, TAUT_GUESS,
            TRUST_RADIUS, AGREE, RETRY_ITERS)


def compiled_setup(robot: Robot) -> object:
    """The robot and solver constants of the C refinement (a capsule parsed once), cached per
    robot and rebuilt when a module constant changed; None without the compiled extension."""
    if _exactfk is None:
        return None
    key = settings_key()
    hit = _SETUPS.get(robot)
    if hit is not None and hit[0] == key:
        return hit[1]
    settings = np.array([STEP_LIMIT[0], STEP_LIMIT[1], ITERS, ROUNDS, HEIGHT_TIE, GUARD_ITERS,
                         TAUT_GUESS, *TRUST_RADIUS, *AGREE, RETRY_ITERS],
                        dtype=float)
    tilts = np.radians(np.asarray(TILTED_STARTS, dtype=float)).reshape(-1, 3)
    setup = _exactfk.make_setup(np.ascontiguousarray(robot.anchors, dtype=float),
                                np.ascontiguousarray(robot.attachments, dtype=float),
                                float(robot.weight), settings, np.ascontiguousarray(tilts))
    _SETUPS[robot] = (key, setup)
    return setup


_CODES = np.array(STATUSES)


def _solve_c(robot: Robot, L: FloatArray, est: FloatArray, threads: int = 1
             ) -> dict[str, NDArray]:
    """The compiled path; samples it leaves failed are solved again by the numpy path.

    A batch is split into one block of rows per thread; the C loop releases the GIL, so the
    blocks run in parallel and the result does not depend on the thread count.
    """
    m, n = L.shape
    pose, tension, taut = np.empty((m, 6)), np.empty((m, n)), np.empty((m, n))
    res, code = np.empty(m), np.empty(m)
    setup = compiled_setup(robot)
    L = np.ascontiguousarray(L, dtype=float)
    est = np.ascontiguousarray(est, dtype=float)
    threads = max(1, min(int(threads), m // MIN_ROWS_PER_THREAD))
    if threads == 1:
        _exactfk.solve(setup, L, est, pose, tension, taut, res, code)
    else:
        edges = np.linspace(0, m, threads + 1).round().astype(int)
        with ThreadPoolExecutor(max_workers=threads) as pool:
            jobs = [pool.submit(_exactfk.solve, setup, L[a:b], est[a:b], pose[a:b],
                                tension[a:b], taut[a:b], res[a:b], code[a:b])
                    for a, b in zip(edges[:-1], edges[1:], strict=True)]
            for job in jobs:
                job.result()
    out = {"pose": pose, "tension": tension, "taut": taut > 0.5, "residual": res,
           "status": _CODES[code.astype(int)].astype("<U10")}
    failed = np.flatnonzero(out["status"] == "failed")
    if failed.size:
        again = _solve_numpy(robot, L[failed], est[failed])
        for key, value in again.items():
            out[key][failed] = value
    return out


def _solve_numpy(robot: Robot, L: FloatArray, est: FloatArray) -> dict[str, NDArray]:
    """The numpy path of :func:`solve_exact` (checked inputs)."""
    m, n = L.shape
    _, possible = lowest_point_in_balls(robot.anchors, outer_radii(robot, L))
    pose, tension = np.full((m, 6), np.nan), np.full((m, n), np.nan)
    taut, neutral, found = np.zeros((m, n), bool), np.zeros(m, bool), np.zeros(m, bool)
    rows = np.flatnonzero(possible)
    if rows.size:
        starts = _starts(robot, L[rows], np.where(np.isfinite(est[rows]), est[rows], 0.0))
        parts = _refine_lowest(robot, L[rows], starts)
        for arr, part in zip((pose, tension, taut, neutral, found), parts, strict=True):
            arr[rows] = part
        lost = rows[~found[rows]]
        if lost.size:  # no start reached a minimum: lengths too short for the rigid EE?
            proved = no_pose_fits(robot, L[lost])
            possible[lost[proved]] = False
            starts = starts[:, ~found[rows]][:, ~proved]
            lost = lost[~proved]
        if lost.size:
            back = _slsqp_starts(robot, L[lost], starts)
            again = np.all(np.isfinite(back[0]), axis=1)
            if again.any():
                parts = _refine_lowest(robot, L[lost[again]], back[:, again])
                for arr, part in zip((pose, tension, taut, neutral, found), parts, strict=True):
                    arr[lost[again]] = part
    if neutral.any():
        pose[neutral] = neutral_representative(robot, pose[neutral], L[neutral],
                                               tension[neutral], taut[neutral])
    status = np.where(found, np.where(neutral, "neutral", "exact"),
                      np.where(possible, "failed", "infeasible")).astype("<U10")
    pose = np.where(found[:, None], pose, np.where(possible[:, None], est, np.nan))
    tension = np.where(found[:, None], tension, np.nan)
    taut = taut & found[:, None]
    res = np.full(m, np.nan)
    if found.any():
        res[found] = kkt.residual(robot, pose[found], L[found], tension[found])
    return {"pose": pose, "tension": tension, "taut": taut, "residual": res, "status": status}


def _turn(rot: FloatArray, axis: FloatArray, theta: FloatArray) -> FloatArray:
    """``(m, 3, 3)`` rotations turned by ``theta`` (m,) about world ``axis`` (m, 3) unit."""
    return kkt._expm_so3(axis * theta[:, None]) @ rot


def _feasible(robot: Robot, c: FloatArray, rot: FloatArray, L: FloatArray,
              taut: NDArray) -> NDArray:
    """Poses keep every cable within its length and the taut ones at it (1e-9 m)."""
    _, _, rho = kkt._cable_terms(robot, c, rot)
    return np.all(rho <= L + 1e-9, axis=1) & np.all(~taut | (np.abs(rho - L) <= 1e-9), axis=1)


def neutral_representative(robot: Robot, poses: FloatArray, L: FloatArray, tension: FloatArray,
                           taut: NDArray) -> FloatArray:
    """The most level feasible pose of each neutral family, ``(m, 6)``.

    The neutral direction (the null vector of the reduced Hessian) of a family of minima that
    turns the EE about an axis through its centre of mass keeps the centre of mass and the
    taut cables' attachment points fixed; the representative is the turn about that axis that
    maximises ``R[2, 2]`` (the EE's z axis closest to vertical), clipped by bisection to the
    turns that keep every slack cable within its length. Families of another kind keep the
    pose found.
    """
    c, rot = poses[:, :3], rotation(poses[:, 3:])
    h, vh, rank = kkt._tangent_space(robot, c, rot, tension, taut)
    out = poses.copy()
    for j in range(len(poses)):
        z = vh[j, int(rank[j]):]
        if z.size == 0:
            continue
        _, vec = np.linalg.eigh(z @ h[j] @ z.T)
        d = z.T @ vec[:, 0]
        w = np.linalg.norm(d[3:])
        if w < 1e-12 or np.linalg.norm(d[:3]) > _PURE_TURN * w:
            continue
        axis = (d[3:] / w)[None]
        v = rot[j, :, 2]
        kv = np.cross(axis[0], v)
        theta = np.arctan2(kv[2], v[2] - axis[0, 2] * (axis[0] @ v))
        lo, hi = 0.0, float(theta)
        cj, rj, Lj, tj = c[j:j + 1], rot[j:j + 1], L[j:j + 1], taut[j:j + 1]
        if not _feasible(robot, cj, _turn(rj, axis, np.array([hi])), Lj, tj)[0]:
            for _ in range(_NEUTRAL_BISECTIONS):
                mid = 0.5 * (lo + hi)
                if _feasible(robot, cj, _turn(rj, axis, np.array([mid])), Lj, tj)[0]:
                    lo = mid
                else:
                    hi = mid
            hi = lo
        out[j, 3:] = angles_from_rotation(_turn(rj, axis, np.array([hi]))[0])
    return out


def solve_one(setup: object, robot: Robot, lengths: FloatArray, estimate: FloatArray,
              lo: FloatArray | None = None, hi: FloatArray | None = None,
              fallback: bool = True) -> FKSolution | None:
    """One query on the compiled path with as little Python around it as possible (the
    control loop's call): the same answer as :func:`solve_exact`.

    Args:
        setup: :func:`compiled_setup` of ``robot`` (the caller caches it).
        robot: the robot; lengths: ``(n,)`` C-contiguous float64 lengths, m; estimate: ``(6,)``
            float64 start pose, m and rad.
        lo, hi: ``(n,)`` box of lengths (m) outside which the answer is flagged
            ``extrapolated``; None: not checked (the field is then None).
        fallback: a query the compiled path leaves ``"failed"`` goes on to the numpy path and
            its SLSQP safety net (milliseconds to tens of them); False: returned failed.

    Returns:
        :class:`FKSolution`, or None when a length is not finite and positive (the caller's
        checks then raise the error naming it).
    """
    out = _exactfk.solve_one(setup, lengths, estimate, lo, hi)
    if out is None:
        return None
    pose, ten, taut, res, code, extra = out
    status = STATUSES[code]
    if code == 3 and fallback:  # failed: the numpy path's SLSQP safety net
        again = _solve_numpy(robot, lengths[None], estimate[None])
        pose, ten, taut = again["pose"][0], again["tension"][0], again["taut"][0]
        res, status = float(again["residual"][0]), str(again["status"][0])
    return FKSolution(pose, ten, taut, res, status, estimate, extra)
