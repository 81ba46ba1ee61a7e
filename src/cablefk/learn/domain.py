"""The domain of a learned FK model: where its answers can be vouched for.

:class:`Domain` holds the flags :meth:`cablefk.learn.fk.FKModel.domain` raises on a query
(outside the training box, geometrically infeasible, far from the training set); the helpers
compute them from plain arrays and a :class:`cablefk.model.robot.Robot`. Units SI (m, rad).
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from cablefk.model.robot import Robot
from cablefk.physics.balls import lowest_point_in_balls, outer_radii

FloatArray = NDArray[np.float64]
#: Share by which the largest training residual is widened into the threshold of ``far``:
#: the residual of a query the model saw in training is at most the calibration maximum, and
#: 50 % covers the tail a fresh sample of the same manifold may reach (tests/test_domain.py).
RESIDUAL_MARGIN = 1.5
#: Lowest threshold of ``far`` (m): a model that fits its data almost exactly must not flag
#: a length read 0.1 mm off (about a cable encoder's resolution) as far from its data.
RESIDUAL_FLOOR = 1e-4


@dataclass(frozen=True)
class Domain:
    """Where a learned answer stands against what the model was fitted on.

    Fields are ``(m,)`` arrays for a batch (scalars for one length set):

    - ``outside_box``: some input lies outside the range it took over the training data (the
      lengths for the feature sets that hold them, else the trilaterated position): the
      regressors extrapolate.
    - ``infeasible``: the outer balls of eq. 6 (radius ``L_i + |b_i|`` about ``a_i``) do not
      meet, so no pose at all has these lengths; the learned pose cannot be right. False for
      a model without a robot (not checked, ``geometry_checked`` False).
    - ``ik_residual``: ``max_i |L_i - IK_i(pose)|`` (m), the lengths against the IK of the
      predicted pose: how far the answer is from being consistent with its own question. It
      is our distance to the training set: on training data it stays at the model error (a
      taut cable's IK length is its length); off the data it grows with the distance from the
      manifold of lengths the model was fitted on, even inside the box (e.g. one cable 5 mm
      short of its neighbours' pose). NaN without a robot.
    - ``far``: ``ik_residual`` above ``threshold`` (m), :data:`RESIDUAL_MARGIN` times the
      largest residual over the training data (``FKModel.calibrate_domain``); False
      when the model is not calibrated (``threshold`` None).
    """

    outside_box: Any
    infeasible: Any
    ik_residual: Any
    far: Any
    threshold: float | None
    geometry_checked: bool

    @property
    def extrapolated(self) -> Any:
        """Any flag raised: the answer is not one the model can vouch for."""
        return self.outside_box | self.infeasible | self.far

    def reasons(self, i: int | None = None) -> list[str]:
        """The raised flags of query ``i`` (or of the single query) in words."""
        pick = (lambda v: bool(v)) if i is None else (lambda v: bool(np.asarray(v)[i]))
        out = []
        if pick(self.infeasible):
            out.append("infeasible: the outer balls of eq. 6 (radius L_i + |b_i| about "
                       "anchor a_i) do not meet, so no pose has these lengths")
        if pick(self.outside_box):
            out.append("outside the training box: some length (or feature) lies outside the "
                       "range the model was fitted on (lengths are in m)")
        if pick(self.far):
            r = float(self.ik_residual if i is None else np.asarray(self.ik_residual)[i])
            if not np.isfinite(r):
                out.append("far from the training set: the model gives no finite pose for "
                           "these lengths")
                return out
            out.append(f"far from the training set: the IK of the answer misses the lengths by "
                       f"{r * 1e3:.3g} mm, above the {self.threshold * 1e3:.3g} mm the "
                       "training data reach")
        return out

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready fields of a single query (SI)."""
        r = float(self.ik_residual)
        return {"extrapolated": bool(self.extrapolated), "outside_box": bool(self.outside_box),
                "infeasible": bool(self.infeasible), "far": bool(self.far),
                "ik_residual_m": r if np.isfinite(r) else None,
                "threshold_m": self.threshold}


def _training_box(model) -> tuple[FloatArray, FloatArray]:
    """``(lo, hi)`` of the model's inputs over its training data (cached per model)."""
    hit = _BOXES.get(model)
    if hit is not None and hit[0] is model.models[0]:
        return hit[1]
    reg = model.models[0]  # the six regressors share their inputs
    lo, scale = reg.input_offset_, reg.input_scale_
    hi = lo + np.where(scale == 1.0, 0.0, scale)  # a constant input has scale 1 (lolimot)
    tol = 1e-12 * np.maximum(np.abs(lo), 1.0)
    box = (lo - tol, hi + tol)
    _BOXES[model] = (reg, box)
    return box


def _extrapolated(model, L: FloatArray) -> NDArray:
    """``(m,)`` bool: some model input lies outside the range it was fitted on.

    Feature sets that hold the lengths are checked on them (cheap, and what a user can read
    off a command); the ``trilateration`` set on its features.
    """
    lo, hi = _training_box(model)
    n = L.shape[1]
    if model.features in ("lengths", "trilateration+lengths"):
        feats, lo, hi = L, lo[-n:], hi[-n:]
    else:
        with np.errstate(all="ignore"):
            feats = model._transform(L)
    return np.any((feats < lo) | (feats > hi) | ~np.isfinite(feats), axis=1)


_BOXES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()

#: Rows of one vectorised feasibility test (the ball candidates take ~2 kB per row).
_BALL_CHUNK = 20_000


def _infeasible(robot: Robot, L: FloatArray) -> NDArray:
    """``(m,)`` bool: the outer balls of eq. 6 of lengths ``(m, n)`` do not intersect.

    Two exact reductions first, so that absurd radii (1e200 m) cannot overflow the closed-form
    candidates: a set where some anchor lies in every ball intersects; and a ball that
    contains another (``r_i >= |a_i - a_j| + r_j``) does not change the intersection, so its
    radius is lowered to that bound (then every radius is below twice the anchors' span).
    """
    a = robot.anchors
    dist = np.linalg.norm(a[:, None, :] - a[None, :, :], axis=-1)  # (n, n)
    r = outer_radii(robot, L)  # (m, n)
    common = np.any(np.all(r[:, :, None] >= dist[None, :, :], axis=1), axis=1)
    bound = np.min(dist[None, :, :] + r[:, None, :]
                   + np.where(np.eye(len(a), dtype=bool), np.inf, 0.0)[None], axis=2)
    r = np.minimum(r, bound) if len(a) > 1 else r
    out = np.zeros(len(L), dtype=bool)
    rest = np.flatnonzero(~common)
    for s in range(0, len(rest), _BALL_CHUNK):
        rows = rest[s:s + _BALL_CHUNK]
        with np.errstate(all="ignore"):
            _, feasible = lowest_point_in_balls(a, r[rows])
        out[rows] = ~np.asarray(feasible, dtype=bool)
    return out


def ik_residual(robot: Robot, L: FloatArray, poses: FloatArray) -> FloatArray:
    """``(m,)`` ``max_i |L_i - IK_i(pose)|`` (m) of lengths ``(m, n)`` and poses ``(m, 6)``;
    NaN where a pose is not finite."""
    with np.errstate(all="ignore"):
        finite = np.all(np.isfinite(poses), axis=1)
        safe = np.where(finite[:, None], poses, 0.0)
        r = np.max(np.abs(L - robot.ik(safe)), axis=1)
    return np.where(finite, r, np.nan)
