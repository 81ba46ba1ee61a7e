"""Exact equilibria of eq. 5 near a rest pose: Newton on the KKT conditions, batched.

The settler of :mod:`cablefk.physics.sim` leaves the EE within a fraction of a millimetre of rest,
with the soft tendon limits stretched by micrometres; :func:`refine` makes the pose exact for
the taut cables MuJoCo found. Unknowns per sample: the centre of mass ``c``, a rotation
increment ``w`` (``R <- exp(w) R``) and the tensions ``lam``; equations: force and torque
balance, ``||a_i - c - R b_i|| = L_i`` for taut cables, ``lam_i = 0`` for slack ones. An
active-set loop drops a cable whose tension goes negative and adds a slack cable that is too
long. A result is accepted only if it passes the second-order test (:func:`_second_order`):
the reduced Hessian of the Lagrangian on the taut cables' tangent space is positive
semi-definite. The same linearisation gives the swing frequencies
(:func:`swing_frequencies`) the settler uses to choose its fictitious masses.

:func:`residual` is the dimensionless equilibrium residual every settled sample reports.

Units SI; poses ``[x, y, z, alpha, beta, gamma]`` with the angles read off the rotation (eq. 2).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cablefk.model.robot import Robot, angles_from_rotation, rotation, rotation_angle

FloatArray = NDArray[np.float64]

#: Reference length (m) that makes torque and length errors dimensionless in ``residual``.
RESIDUAL_LENGTH = 1e-3
#: Newton iterations of the refinement, and its tolerance on the KKT residual (relative to the
#: weight for forces and torques, to _LENGTH_TOL_SCALE for lengths).
_NEWTON_ITERS = 25
_NEWTON_TOL = 1e-11
_LENGTH_TOL_SCALE = 1.0  # m
#: Active-set rounds of the refinement.
_ACTIVE_SET_ROUNDS = 6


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


def _newton(robot: Robot, c: FloatArray, rot: FloatArray, L: FloatArray, taut: NDArray,
            step_limit: tuple[float, float] | None = None, iters: int = _NEWTON_ITERS):
    """Newton iterations on the KKT system for fixed active sets; returns c, R, lam, ok.

    ``step_limit``: optional ``(m, rad)`` largest move of the centre of mass and turn per
    iteration; a longer Newton step is shortened (a damped Newton method, for starts far
    from the solution). ``iters``: iteration limit.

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
    for _ in range(iters + 1):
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
        if live.size == 0 or _ == iters:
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
        if step_limit is not None:
            over = np.maximum(np.linalg.norm(step[:, :3], axis=1) / step_limit[0],
                              np.linalg.norm(step[:, 3:6], axis=1) / step_limit[1])
            step /= np.maximum(over, 1.0)[:, None]
        c[live] = cl + step[:, :3]
        rot[live] = _expm_so3(step[:, 3:6]) @ rl
        lam[live] = laml + step[:, 6:]
    return c, rot, lam, ok


def residual(robot: Robot, poses: ArrayLike, lengths: ArrayLike,
             tensions: ArrayLike) -> FloatArray:
    """Dimensionless equilibrium residual of poses with tensions (as in
    :class:`cablefk.physics.sim.SettleResult`).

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
           max_shift: float = 1e-3, max_shift_deg: float = 1.0,
           step_limit: tuple[float, float] | None = None, iters: int = _NEWTON_ITERS,
           rounds: int = _ACTIVE_SET_ROUNDS
           ) -> tuple[FloatArray, FloatArray, NDArray, NDArray, NDArray]:
    """Exact equilibria of eq. 5 near rest poses (Newton on KKT with active-set updates).

    Args:
        robot: the robot.
        poses: ``(m, 6)`` approximate rest poses (for instance from MuJoCo), m and rad.
        lengths: ``(m, n)`` cable lengths, m.
        taut: ``(m, n)`` bool initial guess of the taut cables.
        max_shift: largest accepted move of the centre of mass, m (the settler passes
            ``SimParams.refine_max_shift``).
        max_shift_deg: largest accepted rotation, deg (``SimParams.refine_max_shift_deg``).
        step_limit: optional ``(m, rad)`` cap on each Newton step (damped Newton, for
            starts millimetres and degrees away; :mod:`cablefk.physics.exact`); None: full steps.
        iters: Newton iterations per active set; rounds: active-set rounds.

    Returns:
        ``(poses, tensions, taut, ok, neutral)``: refined ``(m, 6)`` poses, ``(m, n)`` tensions
        (N), ``(m, n)`` taut flags, ``(m,)`` ok: Newton converged to a local minimum of eq. 5
        (tensions >= 0, slack cables within their lengths, reduced Hessian positive
        semi-definite) within the allowed shift of the input pose, and ``(m,)`` neutral: that
        minimum is neutral (reduced Hessian singular), so its angles are not unique and the
        rotation shift is not checked.
    """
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
    for _ in range(rounds):
        rows = np.flatnonzero(todo)
        if rows.size == 0:
            break
        c, rot, lam, newton_ok = _newton(robot, p0[rows, :3], rot0[rows], L[rows], active[rows],
                                       step_limit, iters)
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
    # Rows with a non-finite input pose were never refined (not ok): the test, an SVD,
    # would fail on them.
    fin = np.all(np.isfinite(c_out), axis=1) & np.all(np.isfinite(rot_out), axis=(1, 2))
    second, strict = np.zeros(m, dtype=bool), np.zeros(m, dtype=bool)
    second[fin] = _second_order(robot, c_out[fin], rot_out[fin], lam_out[fin], active[fin])[0]
    # Strictness on the loaded cables only: a cable at its length without tension does not
    # fix the angles (the end of a neutral segment of minima is itself neutral).
    loaded = active & (lam_out > tol_t)
    strict[fin] = _second_order(robot, c_out[fin], rot_out[fin], lam_out[fin], loaded[fin])[1]
    ok &= second
    shift = np.linalg.norm(c_out - p0[:, :3], axis=1)
    turn = np.degrees(rotation_angle(np.swapaxes(rot0, 1, 2) @ rot_out))
    # At a neutral equilibrium the angles are not set by the lengths (the EE can spin about a
    # line through its centre of mass), so only the move of the centre of mass is checked.
    ok &= (shift <= max_shift) & ((turn <= max_shift_deg) | ~strict)
    out = np.concatenate([c_out, angles_from_rotation(rot_out)], axis=1)
    # Taut means carrying load: a cable at its length with zero tension counts as slack.
    loaded &= ok[:, None]
    return out, np.where(loaded, lam_out, 0.0), loaded, ok, ~strict & ok


def _tangent_space(robot: Robot, c: FloatArray, rot: FloatArray, lam: FloatArray,
                   active: NDArray) -> tuple[FloatArray, FloatArray, NDArray]:
    """Hessian of the Lagrangian and the taut cables' tangent space at ``m`` poses.

    Args:
        c: ``(m, 3)`` centres of mass, m; rot: ``(m, 3, 3)`` rotations; lam: ``(m, n)``
            tensions, N (the multipliers); active: ``(m, n)`` bool, the taut cables.

    Returns:
        ``(h, vh, rank)``: ``(m, 6, 6)`` Hessians, ``(m, 6, 6)`` right singular vectors of the
        taut cables' wrench rows and ``(m,)`` their rank; rows ``rank:`` of ``vh`` span the
        moves that keep every taut cable at its length (the null space).
    """
    r, u, rho = _cable_terms(robot, c, rot)
    g = _wrench_rows(r, u) * active[..., None]
    h = _lagrangian_hessian(r, u, rho, lam)
    _, sv, vh = np.linalg.svd(g, full_matrices=True)
    return h, vh, np.sum(sv > 1e-9, axis=1)


def _second_order(robot: Robot, c, rot, lam, active) -> tuple[NDArray, NDArray]:
    """Second-order test of KKT points: ``(ok, strict)``, each ``(m,)`` bool.

    ``ok``: the reduced Hessian of the Lagrangian on the taut cables' tangent space is
    positive semi-definite (a local minimum). ``strict``: it is positive definite; otherwise
    the EE can turn (or move) without changing its height, a neutral equilibrium.
    """
    h, vh, rank = _tangent_space(robot, c, rot, lam, active)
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
    hs, vh, rank = _tangent_space(robot, p[None, :3], rot,
                                  np.asarray(tension, dtype=float)[None], active)
    h, z = hs[0], vh[0, int(rank[0]):]
    if z.size == 0:
        return np.zeros(0)
    mass = np.zeros((6, 6))
    mass[:3, :3] = np.eye(3) * robot.mass
    mass[3:, 3:] = rot[0] @ np.diag(robot.inertia) @ rot[0].T
    chol = np.linalg.cholesky(z @ mass @ z.T)
    inv = np.linalg.inv(chol)
    eig = np.linalg.eigvalsh(inv @ (z @ h @ z.T) @ inv.T)
    return np.sqrt(np.clip(eig, 0.0, None))
