"""Inputs for the FK model computed from the cable lengths alone.

:class:`Trilateration` is the position the end-effector would have at zero angles with every
cable taut: the lowest point ``c`` with ``|c - (a_i - b_i)| = L_i`` for all cables, in closed
form (no iteration), for any number of cables. On the paper's inputs (lengths from IK at
zero angles) it returns the commanded position exactly, so a model that takes it as input
only has to learn the static shift and the tilt caused by gravity, a smooth and small
correction, instead of the whole nonlinear map from lengths to pose.

Closed form, with ``d_i = a_i - b_i`` (the anchors seen by the centre of mass at zero
angles) and their mean ``d``:

1. The sphere equations minus their mean are linear in ``c``:
   ``2 (d_i - d) . c = (|d_i|^2 - mean |d|^2) - (L_i^2 - mean L^2)``. Their least-squares
   solutions form an affine set ``c_p + span(U)`` (``U`` the null space, dimension 0 for
   four or more anchors in general position, 1 for coplanar anchors or three cables, 2 for
   two cables, 3 for one).
2. The mean sphere ``|c - d|^2 = mean L^2 - mean |d|^2 + |d|^2`` cut with that set is a
   sphere of centre ``c_s`` (the projection of ``d`` onto the set) and radius ``r``.
3. Its lowest point is ``c_s - r g`` with ``g`` the unit projection of ``+z`` onto
   ``span(U)`` (``r`` clamped at 0 when the spheres do not meet, off the IK manifold).

Everything but ``r`` is affine in ``L^2``: ``c_s = A L^2 + c0`` with ``A`` (3, n) fixed.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cablefk.model.robot import Robot

FloatArray = NDArray[np.float64]

#: Singular values below this fraction of the largest count as zero (null space of step 1).
_RANK_TOL = 1e-9


class Trilateration:
    """Zero-angle trilateration of a robot, precomputed once.

    Args:
        robot: the cable robot (any number of cables >= 1).
    """

    def __init__(self, robot: Robot) -> None:
        d = robot.anchors - robot.attachments  # (n, 3)
        n = d.shape[0]
        self.n_cables = n
        dbar = d.mean(axis=0)
        dd = np.sum(d * d, axis=1)
        # Step 1: M c = k - (L^2 - mean L^2) / 2 with M = d_i - dbar, k = (|d_i|^2 - mean)/2.
        M = d - dbar
        _, s, vt = np.linalg.svd(M, full_matrices=True)
        rank = int(np.sum(s > _RANK_TOL * max(s.max(initial=0.0), 1e-300)))
        self.null_dim = 3 - rank
        pinv = np.linalg.pinv(M, rcond=_RANK_TOL)
        centring = np.eye(n) - 1.0 / n  # x -> x - mean(x)
        k = 0.5 * (dd - dd.mean())
        # c_p = pinv (k - centring L^2 / 2)
        U = vt[rank:].T  # (3, null_dim) orthonormal
        P = U @ U.T  # projector onto the null space
        # Step 2: c_s = c_p + P (dbar - c_p) = (I - P) c_p + P dbar.
        Iminus = np.eye(3) - P
        self.A = -0.5 * Iminus @ pinv @ centring  # (3, n) acting on L^2
        self.c0 = Iminus @ pinv @ k + P @ dbar  # (3,)
        self.dbar = dbar
        # Mean sphere radius^2 = mean L^2 - mean |d|^2 + |dbar|^2.
        self.r0 = float(dbar @ dbar - dd.mean())
        g = P @ np.array([0.0, 0.0, 1.0])
        norm = np.linalg.norm(g)
        # No vertical freedom left (anchors fix the point): any direction is fine, r ~ 0.
        self.g = g / norm if norm > 1e-12 else (U[:, 0] if self.null_dim else np.zeros(3))

        # Fast single-sample form: [c_s, mean L^2] = A4 @ L^2 + b4, then Python floats.
        self._A4 = np.vstack([self.A, np.full((1, n), 1.0 / n)])
        self._b4 = (*self.c0.tolist(), 0.0)
        self._consts = (*self.dbar.tolist(), self.r0, *self.g.tolist())

    def packed(self) -> FloatArray:
        """The constants of :meth:`one` as one vector ``(4 n + 10,)`` for the C kernel
        (:mod:`cablefk.learn.kernel`): ``A4`` (4, n) row-major, ``c0`` (3), ``dbar`` (3), ``r0``,
        ``g`` (3)."""
        return np.concatenate([self._A4.ravel(), self.c0, self.dbar, [self.r0], self.g])

    def one(self, lengths: FloatArray) -> list[float]:
        """Position ``[x, y, z]`` (m) of one sample ``lengths`` (n,) float array, as floats.

        The control-loop path: one small matrix product, the rest in Python floats. Inputs
        are not checked (NaN gives NaN); use ``__call__`` for checked, vectorised use.
        """
        cx, cy, cz, ml2 = self._A4.dot(lengths * lengths).tolist()
        bx, by, bz, _ = self._b4
        cx, cy, cz = cx + bx, cy + by, cz + bz
        dx, dy, dz, r0, gx, gy, gz = self._consts
        r2 = ml2 + r0 - ((cx - dx) ** 2 + (cy - dy) ** 2 + (cz - dz) ** 2)
        r = math.sqrt(r2) if r2 > 0.0 else 0.0
        return [cx - r * gx, cy - r * gy, cz - r * gz]

    def __call__(self, lengths: ArrayLike) -> FloatArray:
        """Positions ``(..., 3)`` (m) for cable lengths ``(..., n)`` (m)."""
        L = np.asarray(lengths, dtype=float)
        if L.ndim == 0 or L.shape[-1] != self.n_cables:
            raise ValueError(f"lengths: expected {self.n_cables} lengths per sample, got shape "
                             f"{L.shape}")
        if not np.all(np.isfinite(L)):
            raise ValueError("lengths: contains NaN or infinite values")
        L2 = L * L
        cs = L2 @ self.A.T + self.c0
        off = cs - self.dbar
        r2 = L2.mean(axis=-1) + self.r0 - np.sum(off * off, axis=-1)
        return cs - np.sqrt(np.maximum(r2, 0.0))[..., None] * self.g


def zero_angle_position(robot: Robot, lengths: ArrayLike) -> FloatArray:
    """Lowest point with every cable taut at zero angles, ``(..., n) -> (..., 3)``, m.

    Convenience wrapper of :class:`Trilateration` (which precomputes; reuse it in loops).
    """
    return Trilateration(robot)(lengths)


#: Names of the input feature sets an FK model can use (see :func:`make_features`).
FEATURE_SETS = ("lengths", "trilateration", "trilateration+lengths")


class FeatureMap:
    """The input transform of an FK model: ``lengths -> features``, batch and single.

    ``__call__``: ``(..., n) -> (..., p)`` arrays, checked. ``one``: one ``(n,)`` float
    array to ``p`` Python floats, unchecked (the control-loop path).
    """

    def __init__(self, robot: Robot | None, kind: str) -> None:
        if kind not in FEATURE_SETS:
            raise ValueError(f"features: expected one of {FEATURE_SETS}, got {kind!r}")
        if kind != "lengths" and robot is None:
            raise ValueError(f"robot: feature set {kind!r} needs the robot geometry")
        self.kind = kind
        self.tri = None if kind == "lengths" else Trilateration(robot)

    def __call__(self, lengths: ArrayLike) -> FloatArray:
        L = np.asarray(lengths, dtype=float)
        if self.kind == "lengths":
            return L
        if self.kind == "trilateration":
            return self.tri(L)
        return np.concatenate([self.tri(L), L], axis=-1)

    def one(self, lengths: FloatArray) -> list[float]:
        if self.kind == "lengths":
            return lengths.tolist()
        if self.kind == "trilateration":
            return self.tri.one(lengths)
        return self.tri.one(lengths) + lengths.tolist()


def make_features(robot: Robot | None, kind: str) -> FeatureMap:
    """The :class:`FeatureMap` of the named feature set.

    ``lengths`` is the paper's raw input; ``trilateration`` the zero-angle position (3);
    ``trilateration+lengths`` both (3 + n): local linear models in both are linear in the
    position and in the lengths, a richer local basis than either alone.
    """
    return FeatureMap(robot, kind)
