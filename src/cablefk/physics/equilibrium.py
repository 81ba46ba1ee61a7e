"""The equilibrium records every solver returns: one family, one set of shared fields.

A user learns five fields once and reads them off any answer (:class:`Equilibrium`):

- ``pose``: ``(6,)`` ``[x, y, z, alpha, beta, gamma]``, m and rad (NaN where there is none);
- ``tension``: ``(n,)`` cable tensions, N;
- ``taut``: ``(n,)`` bool, cables carrying load;
- ``residual``: how far the pose is from an exact equilibrium (each record says in which
  measure);
- ``status``: a string from the solver's own list, and ``solved``: the pose is the
  equilibrium's (the solver's trusted statuses).

The members: :class:`cablefk.physics.statics.EquilibriumResult` (multi-start eq. 5, SLSQP),
:class:`cablefk.physics.exact.FKSolution` (exact from an estimate, Newton on KKT) and
:class:`Certificate` (the certified lowest, :func:`cablefk.physics.certify.certify`).
"""

from __future__ import annotations

import dataclasses
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


@runtime_checkable
class Equilibrium(Protocol):
    """The fields every equilibrium record shares (see the module doc)."""

    pose: FloatArray
    tension: FloatArray
    taut: NDArray[np.bool_]
    residual: FloatArray | float
    status: NDArray[np.str_] | str

    @property
    def solved(self) -> NDArray[np.bool_] | bool: ...


@dataclasses.dataclass(frozen=True)
class Certificate:
    """A certified lowest equilibrium (:func:`cablefk.physics.certify.certify`).

    Attributes:
        pose: ``(6,)`` the lowest pose found, m and rad (NaN when none was found).
        tension: ``(n,)`` its cable tensions, N.
        taut: ``(n,)`` bool, cables carrying load.
        residual: the dimensionless KKT residual of ``pose``
            (:func:`cablefk.physics.kkt.residual`).
        status: ``"certified"``, ``"tied"``, ``"uncertified"`` or ``"infeasible"``
            (:data:`cablefk.physics.certify.STATUSES`).
        lower_bound: proved lower bound on the lowest COM height, m (NaN when infeasible).
        upper_bound: COM height of ``pose``, m (a feasible pose: an upper bound).
        gap: ``upper_bound - lower_bound``, m.
        unique_position: the lowest COM position is unique, certified (every pose within
            the tolerance of the lowest height has its COM within ``position_tol``); None when
            not asked.
        nodes: convex programs in the proof's tree (1: the root relaxation settled it).
        seconds: wall time, s.
        reason: how the status was reached (the solver's word on a failure).
        position_spread: the largest distance (m, per horizontal axis) between the returned
            COM and any relaxed pose within the tolerance of the lowest height; NaN when not
            asked.
    """

    pose: FloatArray
    tension: FloatArray
    taut: NDArray[np.bool_]
    residual: float
    status: str
    lower_bound: float
    upper_bound: float
    gap: float
    unique_position: bool | None
    nodes: int
    seconds: float
    reason: str = ""
    position_spread: float = float("nan")

    @property
    def solved(self) -> bool:
        """The lowest height is proved and ``pose`` attains it (certified or tied)."""
        return self.status in ("certified", "tied")
