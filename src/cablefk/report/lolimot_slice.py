"""A fitted LoLiMoT output on a 2-D slice of its input space (Fig. 7): the slice, the validity
functions on it, and which rectangles the slice meets.

The slice goes through the training sample nearest the training median (the slice point),
along the two most-split inputs, the other inputs held at that sample's values. Units: those
of the model's inputs (m for cable lengths); validities are dimensionless.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Slice:
    """``dims`` (2 sorted input indices), ``anchor`` ``(p,)`` the slice point, ``grid`` the
    two axes ``(n,)`` each, ``phi`` ``(n, n, M)`` the normalised validity of each of the
    ``M`` neurons (eq. 10) at each grid point (rows along ``grid[1]``), ``loc`` the model's
    :meth:`~cablefk.learn.lolimot.LoLiMoTRegressor.local_models`."""

    dims: list[int]
    anchor: FloatArray
    grid: list[FloatArray]
    phi: FloatArray
    loc: dict[str, FloatArray]

    def mesh(self) -> tuple[FloatArray, FloatArray]:
        """The grid as ``np.meshgrid`` gives it, ``(n, n)`` each."""
        return np.meshgrid(*self.grid)

    def rectangles(self) -> list[dict]:
        """Per neuron: ``lo``, ``hi`` its rectangle's corners in the slice's two inputs,
        ``holds`` (the rectangle holds the slice point) and ``on_slice`` (the slice cuts it:
        the other inputs of the slice point lie in its range)."""
        lo, hi, a = self.loc["lo"], self.loc["hi"], self.anchor
        others = [d for d in range(len(a)) if d not in self.dims]
        return [{"lo": lo[i, self.dims], "hi": hi[i, self.dims],
                 "holds": bool(np.all((lo[i] <= a) & (a <= hi[i]))),
                 "on_slice": all(lo[i, d] <= a[d] <= hi[i, d] for d in others)}
                for i in range(len(lo))]

    def line(self) -> FloatArray:
        """The validities along ``grid[0]`` through the slice point, ``(n, M)``."""
        row = np.abs(self.grid[1] - self.anchor[self.dims[1]]).argmin()
        return self.phi[row]


def validity_slice(reg, inputs: ArrayLike, n_grid: int = 201) -> Slice:
    """The :class:`Slice` of a fitted ``LoLiMoTRegressor`` ``reg`` through its training
    ``inputs`` ``(m, p)``, ``n_grid`` points per axis over the inputs' range."""
    L = np.asarray(inputs, dtype=float)
    loc = reg.local_models()
    n_in = L.shape[1]
    counts = np.bincount(reg.splits_[:, 1], minlength=n_in) if len(reg.splits_) else np.zeros(n_in)
    dims = sorted(np.argsort(-counts, kind="stable")[:2].tolist())
    anchor = L[np.argmin(np.linalg.norm(L - np.median(L, axis=0), axis=1))]
    grid = [np.linspace(L[:, d].min(), L[:, d].max(), n_grid) for d in dims]
    G0, G1 = np.meshgrid(*grid)
    Xs = np.tile(anchor, (G0.size, 1))
    Xs[:, dims[0]], Xs[:, dims[1]] = G0.ravel(), G1.ravel()
    with np.errstate(invalid="ignore"):
        zsc = np.where(np.isfinite(loc["sigma"]),
                       (Xs[:, None, :] - loc["centre"]) / loc["sigma"], 0)
    logmu = -0.5 * np.sum(zsc**2, axis=2)
    phi = np.exp(logmu - logmu.max(axis=1, keepdims=True))
    phi /= phi.sum(axis=1, keepdims=True)  # eq. 10 on the slice, (grid, M)
    return Slice(dims, anchor, grid, phi.reshape(*G0.shape, -1), loc)
