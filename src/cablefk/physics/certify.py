"""Certified lowest equilibrium of eq. 5: a pose with a proof that no pose sits lower.

Eq. 5 minimises the height ``z`` of the centre of mass (COM) over poses ``(p, R)`` whose
cables fit their lengths, ``||a_i - p - R b_i|| <= l_i``. Each constraint is a second-order
cone in ``(p, R)``; the only non-convex part is ``R in SO(3)``. With ``R`` written as the
quadratic map of a unit quaternion ``q`` and ``q q'`` replaced by a matrix ``Q >= 0`` of trace
one, ``R(Q)`` ranges over exactly the convex hull of SO(3) (Saunderson, Parrilo & Willsky,
SIAM J. Optim. 2015). Minimising ``z`` there is an SOCP with one 4x4 semidefinite block
(the *root relaxation*): its optimum is a lower bound on the lowest height, and whenever its
optimal ``Q`` has rank one the bound is attained by a rotation.

:func:`certify` solves the root relaxation with Clarabel, reads a pose off its optimum (the
top eigenvector of ``Q``, a quaternion), polishes it to an exact local minimum with the exact
FK (:func:`cablefk.physics.exact.solve_exact`), whose height is an *upper* bound, and takes
the *lower* bound from the dual side: for any dual point ``y`` projected onto the dual cone,
``-b'y + min over a box of (c + A'y)'x`` bounds every feasible height from below, whatever
the solver's residuals (the box holds every feasible pose: the COM in the outer balls of
eq. 6, the quaternion entries in [-1, 1]). Where the gap between the bounds exceeds the
tolerance (a top-heavy end-effector, mixed attachment heights), a branch-and-bound over the
hemisphere ``w >= 0`` of unit quaternions closes it: each region adds the lifted
``[1 q'; q Q] >= 0`` with McCormick cuts from the region's box to the relaxation.

Statuses (:data:`STATUSES`):

- ``"certified"``: the pose fits the lengths and its height lies within ``tol`` of the
  proved lower bound; no evidence of a second lowest pose (the root relaxation's optimum is
  rank one, or branch-and-bound closed the gap, and the polished minimum is strict).
- ``"tied"``: the lowest height is proved the same way, but the lowest pose is not unique as
  far as the certificate sees (the relaxation's optimal face holds more than one rotation,
  or the polished minimum is neutral); ``pose`` is one representative.
- ``"uncertified"``: the node or time budget ran out, or the solver stopped without an
  answer (``reason`` says which); ``lower_bound`` and ``gap`` say how far the proof got.
  ``pose`` is the best feasible pose found, or NaN.
- ``"infeasible"``: proved: no pose fits the lengths (the outer balls do not meet, or a
  Farkas certificate of the relaxation, checked the same way as the lower bound).

What the bound guarantees: ``lower_bound`` is a bound on the exact lowest height up to the
floating-point rounding of one dot product (~1e-15 m); it does not rest on the solver's
tolerances. ``upper_bound`` is the height of ``pose``, which exceeds no cable length by
more than ``fit_tol`` (the exact FK fits its taut cables to ~1e-12 m).

Units SI: lengths m, poses ``[x, y, z, alpha, beta, gamma]`` m and rad, heights m, s.
"""

from __future__ import annotations

import dataclasses
import heapq
import math
import time
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import sparse

from cablefk.model.counts import is_count
from cablefk.model.robot import Robot, check_lengths
from cablefk.physics.balls import outer_radii
from cablefk.physics.equilibrium import Certificate

FloatArray = NDArray[np.float64]

#: The statuses of a certificate, most trusted first.
STATUSES = ("certified", "tied", "uncertified", "infeasible")

#: Upper-triangle entries of a symmetric 4x4 matrix in column-major order: Clarabel's PSD
#: triangle cone stores them so (off-diagonals scaled by sqrt 2).
_TRI4 = [(i, j) for j in range(4) for i in range(j + 1)]
_TRI5 = [(i, j) for j in range(5) for i in range(j + 1)]
_SQRT2 = np.sqrt(2.0)
#: Height slack (m) above the upper bound of the programs that bound the COM position of the
#: lowest poses (:meth:`Certifier._position_spread`): 1 nm lets the set have an interior while
#: widening it by only ~sqrt(2 * 0.3 m * 1e-9 m) = 25 um on a 0.3 m pendulum.
SPREAD_SLACK = 1e-9
#: The reason of an infeasibility proved by :func:`cablefk.physics.balls.no_pose_fits`.
_COVERED = "a covering of the rotations leaves no room for the COM (balls.no_pose_fits)"


@dataclasses.dataclass(frozen=True)
class CertifyParams:
    """Settings of :func:`certify` (the ``certify`` config section).

    Attributes:
        tol: gap between the bounds (m of COM height) under which the lowest height is
            certified.
        rank_tol: the relaxation's optimum counts as rank one (a single rotation) when its
            second eigenvalue is below this fraction of the first.
        fit_tol: a pose fits its lengths when no cable is longer than its length by more
            than this, m.
        max_nodes: branch-and-bound node budget per query (1: the root relaxation only).
        max_seconds: time budget per query, s.
        position_tol: the lowest COM position is unique when every pose within ``tol`` of the
            lowest height has its COM within this of the returned one, m.
        clarabel: Clarabel settings.
    """

    tol: float = 1e-7
    rank_tol: float = 1e-3
    fit_tol: float = 1e-7
    max_nodes: int = 2000
    max_seconds: float = 10.0
    position_tol: float = 1e-4
    clarabel: Mapping[str, Any] = dataclasses.field(default_factory=lambda: {
        "tol_gap_abs": 1e-9, "tol_gap_rel": 1e-9, "tol_feas": 1e-9, "max_iter": 100})

    def __post_init__(self) -> None:
        for name in ("tol", "rank_tol", "fit_tol", "max_seconds", "position_tol"):
            value = getattr(self, name)
            if isinstance(value, bool) or not float(value) > 0 or not np.isfinite(value):
                raise ValueError(f"certify.{name}: must be a positive number, got {value!r}")
        if not is_count(self.max_nodes, 1):
            raise ValueError(f"certify.max_nodes: must be a positive integer, got "
                             f"{self.max_nodes!r}")

    @classmethod
    def from_config(cls, section: Mapping[str, Any]) -> CertifyParams:
        """Build from the ``certify`` config section (keys with their units)."""
        known = {"tol_m": "tol", "rank_tol": "rank_tol", "fit_tol_m": "fit_tol",
                 "max_nodes": "max_nodes", "max_seconds": "max_seconds",
                 "position_tol_m": "position_tol", "clarabel": "clarabel"}
        unknown = sorted(set(section) - set(known))
        if unknown:
            raise ValueError(f"certify: unknown keys {unknown}; known keys are {sorted(known)}")
        return cls(**{known[k]: v for k, v in section.items()})


# --------------------------------------------------------------------------- the programs
def _rotation_map() -> FloatArray:
    """``(9, 10)``: ``R(Q).ravel() = M @ Q_tri`` for the quaternion ``(w, x, y, z)`` map,
    ``Q_tri`` the entries of :data:`_TRI4` (unscaled)."""
    def r_of(Q: FloatArray) -> FloatArray:
        w, x, y, z = range(4)
        return np.array([
            [Q[w, w] + Q[x, x] - Q[y, y] - Q[z, z], 2 * (Q[x, y] - Q[w, z]),
             2 * (Q[x, z] + Q[w, y])],
            [2 * (Q[x, y] + Q[w, z]), Q[w, w] - Q[x, x] + Q[y, y] - Q[z, z],
             2 * (Q[y, z] - Q[w, x])],
            [2 * (Q[x, z] - Q[w, y]), 2 * (Q[y, z] + Q[w, x]),
             Q[w, w] - Q[x, x] - Q[y, y] + Q[z, z]]])
    cols = []
    for i, j in _TRI4:
        E = np.zeros((4, 4))
        E[i, j] = E[j, i] = 1.0
        cols.append(r_of(E).ravel())
    return np.array(cols).T


_RMAP = _rotation_map()


def quaternion_rotation(q: ArrayLike) -> FloatArray:
    """``(3, 3)`` rotation of a quaternion ``(w, x, y, z)`` (normalised first)."""
    q = np.asarray(q, dtype=float)
    q = q / np.linalg.norm(q)
    Q = np.outer(q, q)
    return (_RMAP @ np.array([Q[i, j] for i, j in _TRI4])).reshape(3, 3)


def _start_pose(position: FloatArray, q: FloatArray) -> FloatArray:
    """``(6,)`` pose of a COM position and a quaternion ``(w, x, y, z)``, angles as
    :func:`cablefk.model.robot.angles_from_rotation` reads them (scalar maths: this runs once
    per query, where numpy's per-call overhead is most of the cost)."""
    w, x, y, z = (float(v) for v in q / np.linalg.norm(q))
    r20, r21, r22 = 2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z
    r10, r00 = 2 * (x * y + w * z), w * w + x * x - y * y - z * z
    beta = math.asin(min(1.0, max(-1.0, -r20)))
    return np.array([position[0], position[1], position[2], math.atan2(r21, r22), beta,
                     math.atan2(r10, r00)])


def _rotation_one(angles: FloatArray) -> FloatArray:
    """``Rz(gamma) Ry(beta) Rx(alpha)`` of one ``(3,)`` angle set (eq. 2, scalar maths)."""
    ca, cb, cg = (math.cos(float(v)) for v in angles)
    sa, sb, sg = (math.sin(float(v)) for v in angles)
    return np.array([[cg * cb, cg * sb * sa - sg * ca, cg * sb * ca + sg * sa],
                     [sg * cb, sg * sb * sa + cg * ca, sg * sb * ca - cg * sa],
                     [-sb, cb * sa, cb * ca]])


class _Program:
    """One relaxation as Clarabel data: ``min c'x  s.t.  A x + s = b, s in K``.

    The variables are ``p`` (3, the COM), then, for a lifted node, ``q`` (4), then the
    entries ``Q_tri`` (10). Rows: trace one (zero cone); region cuts (nonnegative, lifted
    only); one 4-row second-order cone per cable; the PSD block (``Q``, or ``[1 q'; q Q]``).
    The lengths enter only ``b`` (the first row of each cable cone).
    """

    def __init__(self, robot: Robot, box: tuple[FloatArray, FloatArray] | None = None,
                 objective: FloatArray | None = None, height_cap: bool = False,
                 _pattern: bool = True) -> None:
        self.robot, self.box, self.lifted = robot, box, box is not None
        n = robot.n_cables
        self.iq = 3                      # first q column (lifted only)
        self.iQ = 7 if self.lifted else 3
        self.nx = self.iQ + 10
        rows, b, cones = [], [], []
        # trace Q = 1
        rows.append(self._row({self.iQ + _TRI4.index((k, k)): 1.0 for k in range(4)}))
        b.append(1.0)
        cones.append(("zero", 1))
        if height_cap:   # z <= cap (b set per solve): the optimal face of a position spread
            rows.append(self._row({2: 1.0}))
            b.append(0.0)
            cones.append(("nonneg", 1))
        if self.lifted:
            cut_rows, cut_b = self._region_cuts(*box)
            rows += cut_rows
            b += cut_b
            cones.append(("nonneg", len(cut_rows)))
        self.length_rows = []
        for i in range(n):
            self.length_rows.append(len(rows))
            rows.append(self._row({}))
            b.append(0.0)
            a, bi = robot.anchors[i], robot.attachments[i]
            for k in range(3):
                coef = {k: 1.0}
                rb = bi @ _RMAP[3 * k:3 * k + 3]           # (R b_i)_k as a row over Q_tri
                for t in range(10):
                    if rb[t] != 0.0:
                        coef[self.iQ + t] = rb[t]
                rows.append(self._row(coef))
                b.append(a[k])
            cones.append(("soc", 4))
        self.psd_start = len(rows)
        if self.lifted:
            for i, j in _TRI5:
                scale = 1.0 if i == j else _SQRT2
                if i == 0 and j == 0:
                    rows.append(self._row({}))
                    b.append(1.0)
                elif i == 0:
                    rows.append(self._row({self.iq + j - 1: -scale}))
                    b.append(0.0)
                else:
                    t = _TRI4.index((i - 1, j - 1))
                    rows.append(self._row({self.iQ + t: -scale}))
                    b.append(0.0)
            cones.append(("psd", 5))
        else:
            for t, (i, j) in enumerate(_TRI4):
                rows.append(self._row({self.iQ + t: -(1.0 if i == j else _SQRT2)}))
                b.append(0.0)
            cones.append(("psd", 4))
        dense = np.array(rows)
        self.b = np.array(b)
        if not _pattern:  # a region's values only (set_region)
            self._dense = dense
            return
        if self.lifted:
            # The cut coefficients change per region: the pattern is every slot a region can
            # fill (a generic box), so a node only updates the solver's values.
            generic = _Program._cut_pattern(robot, len(rows))
            mask = (dense != 0) | generic
        else:
            mask = dense != 0
        cols, rws = np.nonzero(mask.T)        # column-major: CSC order
        self._slots = (rws, cols)
        indptr = np.searchsorted(cols, np.arange(self.nx + 1))
        self.A = sparse.csc_matrix((dense[rws, cols], rws, indptr), shape=dense.shape)
        self.AT = np.ascontiguousarray(dense.T)
        self.cones = cones
        self.c = np.zeros(self.nx)
        if objective is None:
            self.c[2] = 1.0
        else:
            self.c[:3] = objective
        self._solver = None

    _PATTERNS: dict = {}

    @staticmethod
    def _cut_pattern(robot: Robot, n_rows: int) -> NDArray[np.bool_]:
        """Slots of a lifted program that some region fills (a box with no zero bound)."""
        key = (robot.n_cables, n_rows)
        if key not in _Program._PATTERNS:
            lo, hi = np.full(4, -0.3), np.full(4, 0.7)
            _Program._PATTERNS[key] = _Program(robot, box=(lo, hi), _pattern=False)._dense != 0
        return _Program._PATTERNS[key]

    def set_region(self, lo: FloatArray, hi: FloatArray) -> None:
        """Move a lifted program to another region (same pattern, new cut values)."""
        other = _Program(self.robot, box=(lo, hi), _pattern=False)
        self.box, self.b = (lo, hi), other.b
        self.AT = np.ascontiguousarray(other._dense.T)
        self.A = sparse.csc_matrix((other._dense[self._slots], self.A.indices, self.A.indptr),
                                   shape=self.A.shape)
        if self._solver is not None:
            self._solver.update(A=self.A.data)

    def _row(self, coef: Mapping[int, float]) -> FloatArray:
        row = np.zeros(self.nx)
        for k, v in coef.items():
            row[k] = v
        return row

    def _region_cuts(self, lo: FloatArray, hi: FloatArray) -> tuple[list, list]:
        """Rows ``g - G x >= 0`` (as ``A x + s = b``: ``A = G``, ``b = g``): the box on q, the
        McCormick envelopes of every ``Q_uv`` and the secants of ``Q_uu <= q_u^2``."""
        rows, b = [], []
        iq, iQ = self.iq, self.iQ
        for u in range(4):
            rows.append(self._row({iq + u: 1.0}))   # q_u <= hi_u
            b.append(hi[u])
            rows.append(self._row({iq + u: -1.0}))  # -q_u <= -lo_u
            b.append(-lo[u])
        for t, (u, v) in enumerate(_TRI4):
            if u == v:  # Q_uu <= (lo + hi) q_u - lo hi
                rows.append(self._row({iQ + t: 1.0, iq + u: -(lo[u] + hi[u])}))
                b.append(-lo[u] * hi[u])
                continue
            # Q_uv >= lo_v q_u + lo_u q_v - lo_u lo_v  and the same with hi
            for x, y in ((lo, lo), (hi, hi)):
                rows.append(self._row({iQ + t: -1.0, iq + u: y[v], iq + v: x[u]}))
                b.append(x[u] * y[v])
            # Q_uv <= hi_v q_u + lo_u q_v - lo_u hi_v  and  lo_v q_u + hi_u q_v - hi_u lo_v
            for x, y in ((lo, hi), (hi, lo)):
                rows.append(self._row({iQ + t: 1.0, iq + u: -y[v], iq + v: -x[u]}))
                b.append(-x[u] * y[v])
        return rows, b

    def _clarabel_cones(self) -> list:
        import clarabel

        kinds = {"zero": clarabel.ZeroConeT, "nonneg": clarabel.NonnegativeConeT,
                 "soc": clarabel.SecondOrderConeT, "psd": clarabel.PSDTriangleConeT}
        return [kinds[k](d) for k, d in self.cones]

    def solve(self, b: FloatArray, settings: Mapping[str, Any]) -> Any:
        """Solve with right-hand side ``b``; the solver is built once and updated after."""
        import clarabel

        if self._solver is None:
            opts = clarabel.DefaultSettings()
            opts.verbose = False
            opts.presolve_enable = False
            opts.input_sparse_dropzeros = False
            opts.chordal_decomposition_enable = False
            for key, value in settings.items():
                setattr(opts, key, value)
            P = sparse.csc_matrix((self.nx, self.nx))
            self._solver = clarabel.DefaultSolver(P, self.c, self.A, b, self._clarabel_cones(),
                                                  opts)
        else:
            self._solver.update(b=b)
        return self._solver.solve()

    def b_for(self, lengths: FloatArray, cap: float | None = None) -> FloatArray:
        b = self.b.copy()
        b[self.length_rows] = lengths
        if cap is not None:
            b[1] = cap
        return b

    # ---------------------------------------------------------------- rigorous bounds
    def _segments(self) -> tuple:
        """Index arrays of the cones (built once): nonnegative rows, ``(k, d)`` rows of the
        second-order cones, and ``(start, side)`` of the PSD block."""
        if not hasattr(self, "_segs"):
            nonneg, soc, psd, k = [], [], None, 0
            for kind, d in self.cones:
                size = d * (d + 1) // 2 if kind == "psd" else d
                if kind == "nonneg":
                    nonneg += range(k, k + size)
                elif kind == "soc":
                    soc.append(range(k, k + size))
                elif kind == "psd":
                    psd = (k, int(d))
                k += size
            self._segs = (np.array(nonneg, dtype=int), np.array(soc, dtype=int), psd)
        return self._segs

    def project_dual(self, z: FloatArray) -> FloatArray:
        """``z`` projected onto the dual cone (all cones here are self-dual; the zero cone's
        dual is free)."""
        y = np.array(z, dtype=float)
        nonneg, soc, (start, side) = self._segments()
        if nonneg.size:
            y[nonneg] = np.maximum(y[nonneg], 0.0)
        seg = y[soc]                                 # (k, d): head, then body
        head, norm = seg[:, 0], np.linalg.norm(seg[:, 1:], axis=1)
        out = head < norm                            # move onto the cone: nearest point or apex
        if out.any():
            t = np.maximum((head + norm) / 2, 0.0)
            scale = np.divide(t, norm, out=np.zeros_like(t), where=norm > 0)
            seg[out, 1:] *= scale[out, None]
            seg[out, 0] = t[out]
            y[soc] = seg
        size = side * (side + 1) // 2
        y[start:start + size] = _svec(_clip_psd(_smat(y[start:start + size], side)))
        return y

    def x_box(self, lengths: FloatArray) -> tuple[FloatArray, FloatArray]:
        """A box holding every feasible ``x``: COM in each outer ball's box, quaternion and
        ``Q`` entries within their ranges on the unit sphere (or the node's box)."""
        if not hasattr(self, "_box0"):
            lo, hi = np.full(self.nx, -1.0), np.full(self.nx, 1.0)
            for t, (i, j) in enumerate(_TRI4):
                lo[self.iQ + t], hi[self.iQ + t] = (0.0, 1.0) if i == j else (-0.5, 0.5)
            self._box0 = (lo, hi, np.linalg.norm(self.robot.attachments, axis=1))
        lo, hi, reach = (v.copy() for v in self._box0)
        radii = np.asarray(lengths, dtype=float) + reach   # the outer balls of eq. 6
        lo[:3] = np.max(self.robot.anchors - radii[:, None], axis=0)
        hi[:3] = np.min(self.robot.anchors + radii[:, None], axis=0)
        if self.lifted:
            lo[self.iq:self.iq + 4], hi[self.iq:self.iq + 4] = self.box
        return lo, hi

    def dual_bound(self, z: FloatArray, b: FloatArray, box: tuple) -> float:
        """``min c'x`` over the feasible set is at least this (any ``z``)."""
        y = self.project_dual(z)
        r = self.c + self.AT @ y
        lo, hi = box
        value = float(-b @ y + np.where(r > 0, r * lo, r * hi).sum())
        # One dot product's rounding: the bound stays a bound in floating point.
        slack = 1e-14 * (float(np.abs(b) @ np.abs(y) + np.abs(r) @ np.maximum(-lo, hi)) + 1.0)
        return value - slack

    def infeasible_proved(self, z: FloatArray, b: FloatArray, box: tuple) -> bool:
        """Farkas: ``y`` in the dual cone with ``b'y < min over the box of (A'y)'x`` proves
        that no ``x`` in the box is feasible."""
        y = self.project_dual(z)
        scale = np.max(np.abs(y))
        if not scale > 0:
            return False
        y = y / scale
        r = self.AT @ y
        lo, hi = box
        margin = np.sum(np.minimum(r * lo, r * hi)) - b @ y
        return bool(margin > 1e-12 * (np.abs(b) @ np.abs(y) + 1.0))

    def relaxed_q(self, x: FloatArray) -> tuple[FloatArray, float]:
        """The top eigenvector of ``Q`` (a quaternion) and the second-to-first eigenvalue
        ratio (0 for rank one)."""
        Q = _unpack(x[self.iQ:self.iQ + 10])
        vals, vecs = np.linalg.eigh(Q)
        top = vecs[:, -1] * (1.0 if vecs[0, -1] >= 0 else -1.0)
        ratio = float(max(vals[-2], 0.0) / vals[-1]) if vals[-1] > 0 else 1.0
        return top, ratio


_TRI4_I, _TRI4_J = (np.array(v) for v in zip(*_TRI4, strict=True))


def _unpack(tri: FloatArray) -> FloatArray:
    Q = np.zeros((4, 4))
    Q[_TRI4_I, _TRI4_J] = tri
    Q[_TRI4_J, _TRI4_I] = tri
    return Q


def _svec_index(d: int) -> tuple:
    """Row and column of each svec entry of a ``d x d`` matrix (upper triangle, column-major)
    and its scale (1 on the diagonal, sqrt 2 off it), cached."""
    if d not in _SVEC:
        ij = [(i, j) for j in range(d) for i in range(j + 1)]
        i, j = (np.array(v) for v in zip(*ij, strict=True))
        _SVEC[d] = (i, j, np.where(i == j, 1.0, _SQRT2))
    return _SVEC[d]


_SVEC: dict[int, tuple] = {}


def _smat(v: FloatArray, d: int) -> FloatArray:
    i, j, scale = _svec_index(d)
    M = np.zeros((d, d))
    M[i, j] = v / scale
    M[j, i] = v / scale
    return M


def _svec(M: FloatArray) -> FloatArray:
    i, j, scale = _svec_index(len(M))
    return M[i, j] * scale


def _clip_psd(M: FloatArray) -> FloatArray:
    """``M`` with its negative eigenvalues set to zero (``M`` itself when it is PSD: a
    Cholesky factor of ``M`` proves that at half the cost of an eigendecomposition)."""
    try:
        np.linalg.cholesky(M)
        return M
    except np.linalg.LinAlgError:
        pass
    vals, vecs = np.linalg.eigh(M)
    if vals[0] >= 0:
        return M
    return (vecs * np.maximum(vals, 0.0)) @ vecs.T


def _solved(sol: Any) -> bool:
    return str(sol.status) in ("Solved", "AlmostSolved")


def _infeasible(sol: Any) -> bool:
    return str(sol.status) in ("PrimalInfeasible", "AlmostPrimalInfeasible")


# --------------------------------------------------------------------------- the certifier
class Certifier:
    """The certified lowest equilibrium of one robot, the root program compiled once.

    Args:
        robot: the robot.
        params: :class:`CertifyParams`.
    """

    def __init__(self, robot: Robot, params: CertifyParams | None = None) -> None:
        self.robot = robot
        self.params = params or CertifyParams()
        self._root = _Program(robot)
        self._spread: dict[int, _Program] = {}
        self._lifted: _Program | None = None
        self._setup: tuple | None = None  # (exact-FK settings key, its compiled setup)

    def certify(self, lengths: ArrayLike, spread: bool = False) -> Certificate:
        """Certificate of one ``(n,)`` length set, m (see the module doc).

        Args:
            lengths: cable lengths, m.
            spread: also bound the COM position over the poses within ``tol`` of the lowest
                height (four more programs) and set ``unique_position``; otherwise it is
                None.
        """
        t0 = time.perf_counter()
        L = lengths
        if not (type(L) is np.ndarray and L.dtype == np.float64
                and L.shape == (self.robot.n_cables,) and 0.0 < L.min() and L.max() < np.inf):
            # Not a plain positive float64 row (a NaN fails both comparisons): the full checks,
            # which name what is wrong.
            L = check_lengths(lengths, self.robot.n_cables, "lengths", max_ndim=1)
        out = self._certify(L, t0)
        if spread and out.status in ("certified", "tied"):
            unique, width = self._position_spread(L, out)
            object.__setattr__(out, "unique_position", unique)  # a record of our own making
            object.__setattr__(out, "position_spread", width)
        object.__setattr__(out, "seconds", time.perf_counter() - t0)
        return out

    def certify_many(self, lengths: ArrayLike, spread: bool = False) -> list[Certificate]:
        """Certificates of ``(m, n)`` length sets, one per row (the root program reused)."""
        L = check_lengths(lengths, self.robot.n_cables, "lengths", max_ndim=2)
        return [self.certify(row, spread=spread) for row in np.atleast_2d(L)]

    # ---------------------------------------------------------------- steps
    def _empty(self, status: str, reason: str, lower: float = np.nan,
               nodes: int = 1) -> Certificate:
        n = self.robot.n_cables
        return Certificate(pose=np.full(6, np.nan), tension=np.full(n, np.nan),
                           taut=np.zeros(n, bool), residual=np.nan, status=status,
                           lower_bound=lower, upper_bound=np.nan, gap=np.nan,
                           unique_position=None, nodes=nodes, seconds=0.0, reason=reason)

    def _certify(self, L: FloatArray, t0: float) -> Certificate:
        prog, settings = self._root, self.params.clarabel
        b = prog.b_for(L)
        box = prog.x_box(L)
        if np.any(box[0][:3] > box[1][:3]):
            return self._empty("infeasible", "the outer balls of eq. 6 do not meet")
        sol = prog.solve(b, settings)
        x, z = np.asarray(sol.x), np.asarray(sol.z)
        if not _solved(sol) or not np.all(np.isfinite(x)):
            # Infeasible, or stopped short (near the boundary of feasibility the solver can
            # lose progress): try each proof of infeasibility, then let the tree go on.
            proof = self._infeasibility_proof(L, prog, z, b, box)
            if proof:
                return self._empty("infeasible", proof)
            if _infeasible(sol):
                return self._empty("uncertified", f"Clarabel: {sol.status}, certificate not "
                                                  "verified")
            lower = prog.dual_bound(z, b, box) if np.all(np.isfinite(z)) else -np.inf
            out = self._branch_and_bound(L, lower, None, t0)
            if out.status == "uncertified":
                out = dataclasses.replace(out, reason=f"root: Clarabel {sol.status}; "
                                                      f"{out.reason}")
            return out
        lower = prog.dual_bound(z, b, box) if np.all(np.isfinite(z)) else -np.inf
        q, ratio = prog.relaxed_q(x)
        best = self._polish(L, x[:3], q)
        if best is not None and best.upper_bound - lower <= self.params.tol:
            tied = ratio > self.params.rank_tol or best.status == "neutral"
            return self._finish(best, lower, 1, "tied" if tied else "certified",
                                f"root relaxation, rank ratio {ratio:.1e}")
        if best is None:
            # The relaxation has a pose but the polish found none: lengths just too short for
            # the rigid EE are the usual reason, and the covering proves them cheaply.
            if self._covered(L):
                return self._empty("infeasible", _COVERED)
        return self._branch_and_bound(L, lower, best, t0)

    def _infeasibility_proof(self, L: FloatArray, prog: _Program, z: FloatArray,
                             b: FloatArray, box: tuple) -> str:
        """The first proof that no pose fits the lengths, or "" (none found)."""
        if np.all(np.isfinite(z)) and prog.infeasible_proved(z, b, box):
            return "Farkas certificate of the relaxation"
        if not self._balls_meet(L):
            return "the outer balls of eq. 6 do not meet"
        return _COVERED if self._covered(L) else ""

    def _covered(self, L: FloatArray) -> bool:
        """A covering of the rotations proves that no pose fits (tens of milliseconds)."""
        from cablefk.physics.balls import no_pose_fits

        return bool(no_pose_fits(self.robot, L[None])[0])

    def _balls_meet(self, L: FloatArray) -> bool:
        from cablefk.physics.balls import lowest_point_in_balls

        _, meets = lowest_point_in_balls(self.robot.anchors[None],
                                         outer_radii(self.robot, L)[None])
        return bool(np.asarray(meets).ravel()[0])

    def _polish(self, L: FloatArray, position: FloatArray, q: FloatArray,
                fallback: bool = True) -> Any:
        """The exact FK from the relaxed pose: a feasible local minimum, or None. Without
        ``fallback`` (inside branch and bound, where most starts are poor) only the compiled
        refinement runs, not the numpy path's slow safety net."""
        from cablefk.physics import exact

        pose = _start_pose(position, q)
        key = exact.settings_key()
        if self._setup is None or self._setup[0] != key:  # the exact FK's constants changed
            self._setup = (key, exact.compiled_setup(self.robot))
        setup = self._setup[1]
        one = None if setup is None else exact.solve_one(
            setup, self.robot, np.ascontiguousarray(L), np.ascontiguousarray(pose),
            fallback=fallback)
        if one is None and (fallback or setup is None):
            out = exact.solve_exact(self.robot, L[None], pose[None])
            one = exact.FKSolution(out["pose"][0], out["tension"][0], out["taut"][0],
                                   float(out["residual"][0]), str(out["status"][0]), pose,
                                   None)
        status = "failed" if one is None else str(one.status)
        if status not in ("exact", "neutral"):
            return None
        pose = one.pose
        chords = self.robot.anchors - pose[:3] - self.robot.attachments @ _rotation_one(pose[3:]).T
        fit = np.sqrt(np.einsum("ij,ij->i", chords, chords)) - L
        if fit.max() > self.params.fit_tol:
            return None
        return _Candidate(pose, one.tension, one.taut, float(one.residual), status,
                          float(pose[2]))

    def _finish(self, best: _Candidate, lower: float, nodes: int, status: str,
                reason: str) -> Certificate:
        lower = min(lower, best.upper_bound)  # never above a feasible height (rounding)
        return Certificate(pose=best.pose, tension=best.tension, taut=best.taut,
                           residual=best.residual, status=status, lower_bound=lower,
                           upper_bound=best.upper_bound, gap=best.upper_bound - lower,
                           unique_position=None, nodes=nodes, seconds=0.0, reason=reason)

    def _branch_and_bound(self, L: FloatArray, root_lower: float, best: _Candidate | None,
                          t0: float) -> Certificate:
        """Best-first branch and bound over boxes of the hemisphere ``w >= 0``."""
        p = self.params
        lo0, hi0 = np.array([0.0, -1, -1, -1]), np.ones(4)
        heap = [(root_lower, 0, lo0, hi0, None)]
        count, nodes, lower = 1, 1, root_lower
        reason = ""
        while heap:
            node_lower, _, lo, hi, info = heapq.heappop(heap)
            lower = node_lower
            if best is not None and best.upper_bound - lower <= p.tol:
                break
            if nodes >= p.max_nodes:
                reason = f"node budget ({p.max_nodes}) spent"
                break
            if time.perf_counter() - t0 > p.max_seconds:
                reason = f"time budget ({p.max_seconds} s) spent"
                break
            for child in _split(lo, hi, info):
                nodes += 1
                bound, q, x, gap = self._node(L, *child)
                bound = max(bound, node_lower)  # a child lies inside its parent
                if q is not None:
                    cand = self._polish(L, x[:3], q, fallback=False)
                    if cand is not None and (best is None
                                             or cand.upper_bound < best.upper_bound):
                        best = cand
                if bound < np.inf and (best is None or bound < best.upper_bound - p.tol):
                    heapq.heappush(heap, (bound, count, *child, None if q is None else (q, gap)))
                    count += 1
        else:
            lower = best.upper_bound if best is not None else np.inf
        if best is None:
            if not heap and np.isinf(lower):
                return self._empty("infeasible", "every region of the quaternion "
                                                 "hemisphere is infeasible", nodes=nodes)
            return self._empty("uncertified", reason or "no feasible pose found", lower, nodes)
        lower = min(lower, heap[0][0]) if heap else lower
        if best.upper_bound - lower <= p.tol:
            status = "tied" if best.status == "neutral" else "certified"
            return self._finish(best, lower, nodes, status, f"branch and bound, {nodes} nodes")
        return self._finish(best, lower, nodes, "uncertified", reason)

    def _node(self, L: FloatArray, lo: FloatArray, hi: FloatArray) -> tuple:
        """``(bound, q, x, gap)`` of one region: its lower bound, the relaxed quaternion and
        solution, and the lifting's gap ``Q_uu - q_u^2`` per coordinate (None where the
        solver gave no solution)."""
        if np.sum(np.maximum(np.abs(lo), np.abs(hi)) ** 2) < 1.0 - 1e-12:
            return np.inf, None, None, None   # the box lies inside the unit ball: no unit q
        prog = self._lifted
        if prog is None:
            prog = self._lifted = _Program(self.robot, box=(lo, hi))
        else:
            prog.set_region(lo, hi)
        b = prog.b_for(L)
        box = prog.x_box(L)
        sol = prog.solve(b, self.params.clarabel)
        z = np.asarray(sol.z)
        if _infeasible(sol) and prog.infeasible_proved(z, b, box):
            return np.inf, None, None, None
        bound = prog.dual_bound(z, b, box) if np.all(np.isfinite(z)) else -np.inf
        x = np.asarray(sol.x)
        if not _solved(sol) or not np.all(np.isfinite(x)):
            return bound, None, None, None
        q = x[prog.iq:prog.iq + 4]
        gap = np.array([x[prog.iQ + _TRI4.index((u, u))] for u in range(4)]) - q ** 2
        if np.linalg.norm(q) < 1e-9:
            q = prog.relaxed_q(x)[0]
        return bound, q / np.linalg.norm(q), x, gap

    def _position_spread(self, L: FloatArray, cert: Certificate) -> tuple[bool, float]:
        """Bound x and y of the COM over the relaxed poses no higher than the upper bound;
        unique when every such COM lies within ``position_tol`` of the returned one. Only
        meaningful (and only asked) at a tight root."""
        # Every lowest pose is no higher than the upper bound; the slack gives the program an
        # interior (at the bound itself the feasible set is a point and the dual degenerates).
        cap = cert.upper_bound + SPREAD_SLACK
        width = 0.0
        for k, axis in enumerate((np.array([1.0, 0, 0]), np.array([0, 1.0, 0]))):
            extent = []
            for sign in (1.0, -1.0):
                key = 2 * k + (sign < 0)
                prog = self._spread.get(key)
                if prog is None:
                    prog = self._spread[key] = _Program(self.robot, objective=sign * axis,
                                                        height_cap=True)
                b = prog.b_for(L, cap=cap)
                sol = prog.solve(b, self.params.clarabel)
                z = np.asarray(sol.z)
                if not _solved(sol) or not np.all(np.isfinite(z)):
                    return False, np.inf
                # min of sign * x_k is at least the bound
                extent.append(sign * prog.dual_bound(z, b, prog.x_box(L)))
            low, high = extent[0], extent[1]
            c = cert.pose[k]
            width = max(width, c - low, high - c)
        return bool(width <= self.params.position_tol), float(width)


@dataclasses.dataclass(frozen=True)
class _Candidate:
    """A feasible polished pose (an upper bound)."""

    pose: FloatArray
    tension: FloatArray
    taut: NDArray[np.bool_]
    residual: float
    status: str
    upper_bound: float


def _split(lo: FloatArray, hi: FloatArray, info: tuple | None
           ) -> tuple[tuple[FloatArray, FloatArray], ...]:
    """Two children of a box: the coordinate whose lifting is loosest at the node's relaxed
    optimum (largest ``Q_uu - q_u^2``; the widest without one), halved at the relaxed
    quaternion when it lies well inside (which cuts the relaxed optimum off), else at the
    middle."""
    q = None
    if info is None or not np.max(info[1]) > 1e-9:
        u = int(np.argmax(hi - lo))
    else:
        q, gap = info
        u = int(np.argmax(gap))
    mid = (lo[u] + hi[u]) / 2
    if q is not None and lo[u] + 0.2 * (hi[u] - lo[u]) < q[u] < hi[u] - 0.2 * (hi[u] - lo[u]):
        mid = float(q[u])
    left_hi, right_lo = hi.copy(), lo.copy()
    left_hi[u], right_lo[u] = mid, mid
    return (lo, left_hi), (right_lo, hi)


_CERTIFIERS: dict[int, tuple[Robot, CertifyParams, Certifier]] = {}


def certify(robot: Robot, lengths: ArrayLike, params: CertifyParams | None = None,
            spread: bool = True) -> Certificate:
    """The certified lowest equilibrium of one length set (see the module doc).

    Args:
        robot: the robot.
        lengths: ``(n,)`` cable lengths, m.
        params: :class:`CertifyParams` (tolerance, budgets).
        spread: also certify whether the lowest COM position is unique
            (``unique_position``, four more convex programs).

    Returns:
        :class:`cablefk.physics.equilibrium.Certificate`.

    Raises:
        ValueError: lengths of the wrong count, not finite or not positive (naming
            ``lengths``), before any work.
    """
    check_lengths(lengths, robot.n_cables, "lengths", max_ndim=1)
    params = params or CertifyParams()
    hit = _CERTIFIERS.get(id(robot))
    if hit is None or hit[0] is not robot or hit[1] != params:
        hit = (robot, params, Certifier(robot, params))
        _CERTIFIERS[id(robot)] = hit
    return hit[2].certify(lengths, spread=spread)


# --------------------------------------------------------------------------- batches
_WORKER: dict[str, Certifier] = {}


def _init_worker(robot: Robot, params: CertifyParams) -> None:
    _WORKER["certifier"] = Certifier(robot, params)


def _work(chunk: FloatArray) -> list[Certificate]:
    return _WORKER["certifier"].certify_many(chunk)


def certify_batch(robot: Robot, lengths: ArrayLike, params: CertifyParams | None = None,
                  workers: int = 1, chunk: int = 500,
                  progress: Any | None = None) -> list[Certificate]:
    """Certificates of ``(m, n)`` length sets (m) on ``workers`` processes, in row order.

    Each process compiles the root program once and updates only its right-hand side per
    row. ``progress(done, total)`` is called after each chunk of rows (for a log line).
    """
    L = np.atleast_2d(check_lengths(lengths, robot.n_cables, "lengths", max_ndim=2))
    params = params or CertifyParams()
    chunks = [L[a:a + chunk] for a in range(0, len(L), chunk)]
    out: list[Certificate] = []
    if workers <= 1 or len(chunks) <= 1:
        certifier = Certifier(robot, params)
        for part in chunks:
            out += certifier.certify_many(part)
            if progress is not None:
                progress(len(out), len(L))
        return out
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    ctx = multiprocessing.get_context("fork")
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=_init_worker,
                             initargs=(robot, params)) as pool:
        for part in pool.map(_work, chunks):
            out += part
            if progress is not None:
                progress(len(out), len(L))
    return out
