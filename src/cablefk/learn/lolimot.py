"""LoLiMoT: the local linear model tree of Nelles, as a scikit-learn regressor.

It follows scikit-learn's estimator protocol without importing scikit-learn until its
code runs (:mod:`cablefk.learn.estimator`): loading and querying a model stays fast.

The model (docs/PAPER.md eqs. 7-11) is a sum of ``M`` local linear models (LLMs, "neurons")
weighted by normalised Gaussian validity functions::

    y_hat(u) = sum_i phi_i(u) * (w_i0 + w_i . u)            (7, 8)
    phi_i(u) = mu_i(u) / sum_j mu_j(u)                       (9, 10)
    mu_i(u)  = prod_k exp(-(u_k - c_ik)^2 / (2 sigma_ik^2))  (11)

Training follows Nelles (Nonlinear System Identification, 2001, sec. 13.3): the first LLM
covers the bounding box of the training inputs; every LLM owns a hyper-rectangle with the
centre ``c_i`` at the rectangle's centre and ``sigma_i = k_sigma * extent_i``; each
iteration takes the LLM with the largest validity-weighted squared error
``I_i = sum_j phi_i(u_j) e_j^2``, tries halving its rectangle along every input, estimates
the two new LLMs by validity-weighted least squares (local estimation; the other LLMs keep
their parameters, as in Nelles), and keeps the split that lowers the global sum of squared
errors most. One split adds one neuron.

Speed: a split trial only changes the two new LLMs and the normalising sum, so the global
prediction is updated as ``(num - mu_p y_p + mu_a y_a + mu_b y_b) / (den - mu_p + mu_a +
mu_b)`` in O(N) instead of being recomputed. Prediction folds the input normalisation and
the Gaussians into one quadratic form: ``log mu = Q @ [u^2, 1, u]``, so any number of
models sharing one input (the six outputs of the FK model) is evaluated with a handful of
fused numpy operations (:class:`FusedLoLiMoT`). Where the C extension is built, the same
sums run compiled instead (:mod:`cablefk.learn.kernel`: centred Gaussians, each output shifted by
its largest log-validity), about ten times faster.
"""

from __future__ import annotations

import functools
import json
import math
import time
from collections.abc import Callable, Iterator, Sequence
from numbers import Integral, Real
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from threadpoolctl import ThreadpoolController

from cablefk.learn import kernel as _kernel
from cablefk.learn.estimator import RegressorBase, validate_data
from cablefk.learn.estimator import check_is_fitted as _check_is_fitted

FloatArray = NDArray[np.float64]

#: Version tag of the JSON layout written by :meth:`LoLiMoTRegressor.to_dict`.
FORMAT = "cablefk.lolimot/1"

#: Rows per block in batch prediction: keeps the (rows, neurons) temporaries in cache.
_CHUNK = 4096

#: Normalising sums below this are treated as underflow and recomputed with a shift.
_TINY = 1e-280


@functools.lru_cache(maxsize=1)
def _blas_controller() -> ThreadpoolController:
    """The process's BLAS thread pools, found once: a fresh ``threadpool_limits`` scans every
    loaded library again (~6 ms, more than a small fit)."""
    return ThreadpoolController()


class LoLiMoTRegressor(RegressorBase):
    """Local linear model tree (LoLiMoT) regressor, one output.

    Args:
        n_neurons: maximum number of local linear models (neurons) to grow. Growth stops
            earlier only if no LLM can be split (see ``min_samples_leaf``).
        k_sigma: validity width factor: ``sigma = k_sigma * extent`` of each rectangle,
            per input. Default 0.4 (sigma = extent / 2.5) is the default ("smoothness 1")
            of Nelles's own LMN toolbox; his book and other implementations use 1/3.
            Larger values give smoother, more overlapping validities.
        min_samples_leaf: fewest training samples a new rectangle must contain for a
            split to be admissible. ``None`` means ``n_features + 1``, the number of
            parameters of one LLM, the least that determines a local fit.
        ridge: Tikhonov factor on the local slopes (in the inputs normalised to the
            unit box), relative to the LLM's total validity weight. Only guards against
            singular local fits; the default changes no fit measurably.

    Attributes (after ``fit``):
        n_features_in_: number of inputs ``p``.
        n_neurons_: number of neurons of the fitted model.
        input_offset_, input_scale_: ``(p,)`` the inputs are normalised to the unit box
            as ``u = (x - offset) / scale`` (scale 1 for a constant input).
        node_lo_, node_hi_: ``(n_nodes, p)`` corners of every rectangle created, in
            normalised inputs; node 0 is the root and split ``s`` creates nodes
            ``2s + 1`` (lower half) and ``2s + 2`` (upper half).
        node_coef_: ``(n_nodes, p + 1)`` LLM parameters ``[b, a_1..a_p]`` with the LLM
            ``b + a . (u - centre)``.
        splits_: ``(n_neurons_ - 1, 2)`` int, ``[node split, input index]`` in order.
        history_: dict of lists over the growth, one entry per neuron count:
            ``neurons``, ``train_rmse`` and ``val_rmse`` (NaN without validation data),
            in the units of ``y``.
        stop_reason_: why growth ended: ``"rule"`` (the ``stop`` callable of :meth:`fit`),
            ``"cap"`` (``n_neurons`` reached), ``"no split"`` (no admissible split left) or
            ``"truncated"`` (a :meth:`truncated` copy).
    """

    def __init__(self, n_neurons: int = 10, k_sigma: float = 0.4,
                 min_samples_leaf: int | None = None, ridge: float = 1e-10) -> None:
        self.n_neurons = n_neurons
        self.k_sigma = k_sigma
        self.min_samples_leaf = min_samples_leaf
        self.ridge = ridge

    # ------------------------------------------------------------------ fitting
    def _check_params(self) -> None:
        if isinstance(self.n_neurons, bool) or not isinstance(self.n_neurons, Integral) \
                or self.n_neurons < 1:
            raise ValueError(f"n_neurons: expected an integer >= 1, got {self.n_neurons!r}")
        if not isinstance(self.k_sigma, Real) or not math.isfinite(self.k_sigma) \
                or self.k_sigma <= 0:
            raise ValueError(f"k_sigma: expected a positive number, got {self.k_sigma!r}")
        if self.min_samples_leaf is not None and (
                isinstance(self.min_samples_leaf, bool)
                or not isinstance(self.min_samples_leaf, Integral)
                or self.min_samples_leaf < 1):
            raise ValueError("min_samples_leaf: expected None or an integer >= 1, got "
                             f"{self.min_samples_leaf!r}")
        if not isinstance(self.ridge, Real) or not math.isfinite(self.ridge) or self.ridge < 0:
            raise ValueError(f"ridge: expected a number >= 0, got {self.ridge!r}")

    def fit(self, X: ArrayLike, y: ArrayLike, X_val: ArrayLike | None = None,
            y_val: ArrayLike | None = None,
            stop: Callable[[list[float]], bool] | None = None) -> LoLiMoTRegressor:
        """Grow the tree on ``X`` (N, p), ``y`` (N,) up to ``n_neurons`` neurons.

        ``X_val``, ``y_val`` (optional, never used to fit a neuron) give the validation
        error after every added neuron in ``history_["val_rmse"]``, so choosing the neuron
        count needs one fit (then :meth:`truncated`). ``stop`` (needs validation data, e.g.
        :meth:`cablefk.learn.selection.StoppingRule.done`) is called with that list after
        every neuron; growth ends when it returns True. ``stop_reason_`` says why growth
        ended: ``"rule"`` (``stop``), ``"cap"`` (``n_neurons`` reached) or ``"no split"``.
        """
        self._check_params()
        X, y = validate_data(self, X, y, y_numeric=True, dtype=np.float64)
        if (X_val is None) != (y_val is None):
            raise ValueError("X_val, y_val: give both or neither")
        val = None
        if X_val is not None:
            Xv, yv = validate_data(self, X_val, y_val, y_numeric=True, dtype=np.float64,
                                   reset=False)
            val = (Xv, yv)
        if stop is not None and val is None:
            raise ValueError("stop: a stopping rule needs validation data (X_val, y_val)")
        lo, hi = X.min(axis=0), X.max(axis=0)
        extent = hi - lo
        self.input_offset_ = lo
        self.input_scale_ = np.where(extent > 0, extent, 1.0)
        min_leaf = (X.shape[1] + 1) if self.min_samples_leaf is None else self.min_samples_leaf
        grower = _Grower(self._normalise(X), y, extent > 0, float(self.k_sigma),
                         int(min_leaf), float(self.ridge))
        if val is not None:
            grower.add_validation(self._normalise(val[0]), val[1])
        t0 = time.perf_counter()
        # Growth makes many small BLAS calls ((N, p + 1) products): threads only add
        # contention there (measured ~8x slower on a shared 2-core machine), so one thread.
        with _blas_controller().limit(limits=1, user_api="blas"):
            self.stop_reason_ = grower.grow(int(self.n_neurons), stop)
        # Wall time to reach each count (s), in memory only: never saved (bytes must repeat).
        self.growth_seconds_ = [t - t0 for t in grower.clock]
        self.node_lo_ = np.array(grower.lo)
        self.node_hi_ = np.array(grower.hi)
        self.node_coef_ = np.array(grower.coef)
        self.splits_ = np.array(grower.splits, dtype=np.int64).reshape(-1, 2)
        self.n_neurons_ = len(grower.splits) + 1
        self.history_ = {"neurons": list(range(1, self.n_neurons_ + 1)),
                         "train_rmse": grower.train_rmse, "val_rmse": grower.val_rmse}
        self._fused = FusedLoLiMoT([self])  # built here: predict must not change state
        return self

    def _normalise(self, X: FloatArray) -> FloatArray:
        return (X - self.input_offset_) / self.input_scale_

    # --------------------------------------------------------------- structure
    def leaves(self) -> list[int]:
        """Indices (into ``node_*_``) of the active LLMs, in creation order."""
        check_is_fitted(self)
        active = [0]
        for s, (parent, _dim) in enumerate(self.splits_):
            active.remove(int(parent))
            active += [2 * s + 1, 2 * s + 2]
        return active

    def local_models(self) -> dict[str, FloatArray]:
        """The active LLMs in the original input units.

        Returns a dict of arrays over the ``M`` neurons: ``centre`` (M, p), ``sigma``
        (M, p) (``inf`` along a constant input), ``lo``, ``hi`` (M, p) rectangle corners,
        ``intercept`` (M,) and ``slope`` (M, p) with the LLM
        ``intercept + slope . x`` (eq. 7).
        """
        idx = self.leaves()
        lo_n, hi_n, coef = self.node_lo_[idx], self.node_hi_[idx], self.node_coef_[idx]
        centre_n = 0.5 * (lo_n + hi_n)
        width_n = self.k_sigma * (hi_n - lo_n)
        off, scale = self.input_offset_, self.input_scale_
        slope = coef[:, 1:] / scale
        intercept = coef[:, 0] - np.sum(coef[:, 1:] * (centre_n + off / scale), axis=1)
        with np.errstate(divide="ignore"):
            sigma = np.where(width_n > 0, width_n * scale, np.inf)
        return {"centre": off + centre_n * scale, "sigma": sigma, "lo": off + lo_n * scale,
                "hi": off + hi_n * scale, "intercept": intercept, "slope": slope}

    def truncated(self, n_neurons: int) -> LoLiMoTRegressor:
        """The fitted model as it was after growing to ``n_neurons`` neurons.

        Growth is greedy and deterministic, so this equals a fresh fit with
        ``n_neurons=n_neurons`` on the same training data.
        """
        check_is_fitted(self)
        if not 1 <= n_neurons <= self.n_neurons_:
            raise ValueError(f"n_neurons: expected 1..{self.n_neurons_}, got {n_neurons}")
        new = LoLiMoTRegressor(**self.get_params())
        new.n_neurons = int(n_neurons)
        n_nodes = 2 * n_neurons - 1
        new.n_features_in_ = self.n_features_in_
        new.input_offset_ = self.input_offset_.copy()
        new.input_scale_ = self.input_scale_.copy()
        new.node_lo_ = self.node_lo_[:n_nodes].copy()
        new.node_hi_ = self.node_hi_[:n_nodes].copy()
        new.node_coef_ = self.node_coef_[:n_nodes].copy()
        new.splits_ = self.splits_[:n_neurons - 1].copy()
        new.n_neurons_ = int(n_neurons)
        new.history_ = {k: list(v[:n_neurons]) for k, v in self.history_.items()}
        new.stop_reason_ = self.stop_reason_ if n_neurons == self.n_neurons_ else "truncated"
        new._fused = FusedLoLiMoT([new])
        return new

    # -------------------------------------------------------------- prediction
    def _fused_model(self) -> FusedLoLiMoT:
        check_is_fitted(self)
        return self._fused

    def predict(self, X: ArrayLike) -> FloatArray:
        """Predictions ``(m,)`` for inputs ``X`` (m, p) (vectorised batch path)."""
        fused = self._fused_model()
        X = validate_data(self, X, reset=False, dtype=np.float64)
        return fused.predict(X)[:, 0]

    def predict_one(self, x: ArrayLike) -> float:
        """Prediction for one input ``x`` (p,): the fast path for control loops."""
        return float(self._fused_model().predict_one(x)[0])

    def staged_predict(self, X: ArrayLike) -> Iterator[FloatArray]:
        """Predictions ``(m,)`` after 1, 2, ..., ``n_neurons_`` neurons (for error curves)."""
        check_is_fitted(self)
        for m in range(1, self.n_neurons_ + 1):
            yield self.truncated(m).predict(X)

    # ---------------------------------------------------------------- storage
    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict of parameters and fitted state (floats round-trip exactly)."""
        check_is_fitted(self)
        return {
            "format": FORMAT,
            "params": self.get_params(),
            "n_features_in": int(self.n_features_in_),
            "input_offset": self.input_offset_.tolist(),
            "input_scale": self.input_scale_.tolist(),
            "node_lo": self.node_lo_.tolist(),
            "node_hi": self.node_hi_.tolist(),
            "node_coef": self.node_coef_.tolist(),
            "splits": self.splits_.tolist(),
            "stop_reason": self.stop_reason_,
            # NaN (no validation data) is stored as null: strict JSON has no NaN.
            "history": {k: [None if v != v else v for v in vals]
                        for k, vals in self.history_.items()},
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> LoLiMoTRegressor:
        """Rebuild a fitted regressor from :meth:`to_dict` output."""
        if not isinstance(data, dict) or data.get("format") != FORMAT:
            raise ValueError(f"data: not a LoLiMoT model (expected format {FORMAT!r})")
        model = cls(**data["params"])
        p = int(data["n_features_in"])
        model.n_features_in_ = p
        model.input_offset_ = np.array(data["input_offset"], dtype=float)
        model.input_scale_ = np.array(data["input_scale"], dtype=float)
        model.node_lo_ = np.array(data["node_lo"], dtype=float).reshape(-1, p)
        model.node_hi_ = np.array(data["node_hi"], dtype=float).reshape(-1, p)
        model.node_coef_ = np.array(data["node_coef"], dtype=float).reshape(-1, p + 1)
        model.splits_ = np.array(data["splits"], dtype=np.int64).reshape(-1, 2)
        model.n_neurons_ = len(model.splits_) + 1
        model.stop_reason_ = str(data.get("stop_reason", "cap"))  # older files: grown to cap
        if model.node_lo_.shape[0] != 2 * model.n_neurons_ - 1:
            raise ValueError("data: node count does not match the split count")
        hist = data["history"]
        model.history_ = {"neurons": [int(v) for v in hist["neurons"]],
                          "train_rmse": [float(v) for v in hist["train_rmse"]],
                          "val_rmse": [float("nan") if v is None else float(v)
                                       for v in hist["val_rmse"]]}
        model._fused = FusedLoLiMoT([model])
        return model

    def save(self, path: str | Path) -> None:
        """Write the fitted model as JSON (atomically)."""
        from cablefk.files import write_json

        write_json(self.to_dict(), path)

    @classmethod
    def load(cls, path: str | Path) -> LoLiMoTRegressor:
        """Read a model written by :meth:`save`."""
        return cls.from_dict(json.loads(Path(path).read_text()))


#: Relative margin within which two leaf losses or two split errors count as tied; a tie goes
#: to the lower leaf index or input, so rounding noise (1e-12 of an input) cannot flip it.
TIE_RTOL = 1e-9


def _order_with_ties(loss: dict[int, float], rtol: float = TIE_RTOL) -> list[int]:
    """Leaves by decreasing loss; losses within ``rtol`` of a group's largest tie, by index."""
    ranked = sorted(loss, key=lambda i: (-loss[i], i))
    order: list[int] = []
    group: list[int] = []
    for i in ranked:
        if group and loss[i] < loss[group[0]] - rtol * abs(loss[group[0]]):
            order += sorted(group)
            group = []
        group.append(i)
    return order + sorted(group)


class _Grower:
    """The LoLiMoT growth loop on inputs normalised to the unit box (see module doc)."""

    def __init__(self, U: FloatArray, y: FloatArray, splittable: NDArray[np.bool_],
                 k_sigma: float, min_leaf: int, ridge: float) -> None:
        self.U, self.y = U, y
        self.Ue = np.hstack([np.ones((U.shape[0], 1)), U])  # regressors [1, u]
        self.splittable = splittable
        self.k, self.min_leaf, self.ridge = k_sigma, min_leaf, ridge
        p = U.shape[1]
        # A sample's own leaf has q <= p (0.5 / k)^2 (it lies in the rectangle), so its
        # normaliser is >= exp(-p (0.5 / k)^2 / 2); where a leaf's q exceeds that bound plus
        # (0.5 / k)^2 (a child's q can be that much below its parent's) plus 2 ln(1e14),
        # the leaf's and its children's normalised validities are below 1e-14.
        self.near_q = (p + 1) * (0.5 / k_sigma) ** 2 + 2.0 * math.log(1e14)
        self.lo: list[FloatArray] = [np.zeros(p)]
        self.hi: list[FloatArray] = [splittable.astype(float)]
        self.coef: list[FloatArray] = []
        self.splits: list[tuple[int, int]] = []
        self.owner = np.zeros(U.shape[0], dtype=np.int64)  # leaf whose rectangle holds u_j
        self.val: tuple[FloatArray, FloatArray] | None = None
        self.train_rmse: list[float] = []
        self.val_rmse: list[float] = []
        self.clock: list[float] = []  # perf_counter after each neuron, s

    def add_validation(self, Uv: FloatArray, yv: FloatArray) -> None:
        self.val = (Uv, yv)

    # Per-node geometry.
    def _centre_inv_sigma(self, lo: FloatArray, hi: FloatArray) -> tuple[FloatArray, FloatArray]:
        width = self.k * (hi - lo)
        inv = np.divide(1.0, width, out=np.zeros_like(width), where=width > 0)
        return 0.5 * (lo + hi), inv

    def _q(self, U: FloatArray, lo: FloatArray, hi: FloatArray) -> FloatArray:
        """Squared normalised distance ``sum_k ((u_k - c_k) / sigma_k)^2``, (N,)."""
        c, inv = self._centre_inv_sigma(lo, hi)
        return np.sum(((U - c) * inv) ** 2, axis=1)

    def _local_fit(self, phi: FloatArray, lo: FloatArray, hi: FloatArray,
                   rows: tuple[FloatArray, FloatArray] | None = None) -> FloatArray:
        """Validity-weighted least squares of one LLM; returns ``[b, a]`` about the centre.

        ``phi`` (N,) the weights of all samples or, with ``rows = (Ue, y)`` (the regressors
        and targets of some samples), of those samples only.
        """
        Ue, y = (self.Ue, self.y) if rows is None else rows
        wx = Ue * phi[:, None]
        gram = wx.T @ Ue
        rhs = wx.T @ y
        total = max(float(phi.sum()), 1e-300)
        gram[1:, 1:] += self.ridge * total * np.eye(gram.shape[0] - 1)
        try:
            theta = np.linalg.solve(gram, rhs)
        except np.linalg.LinAlgError:
            theta = np.linalg.lstsq(gram, rhs, rcond=None)[0]
        centre = 0.5 * (lo + hi)
        return np.concatenate([[theta[0] + theta[1:] @ centre], theta[1:]])

    def _llm(self, Ue: FloatArray, coef: FloatArray, lo: FloatArray, hi: FloatArray) -> FloatArray:
        centre = 0.5 * (lo + hi)
        return Ue[:, 1:] @ coef[1:] + (coef[0] - coef[1:] @ centre)

    def grow(self, n_neurons: int, stop: Callable[[list[float]], bool] | None = None) -> str:
        """Split until ``n_neurons`` LLMs, ``stop(val_rmse)`` or no admissible split.

        Returns why growth ended: ``"cap"``, ``"rule"`` or ``"no split"``. The normalising
        sum ``den`` and the numerator ``num`` are updated per split (only the parent and
        its two children change), so a neuron costs O(N) beyond its split trials.
        """
        U, y = self.U, self.y
        self.coef.append(self._local_fit(np.ones(len(y)), self.lo[0], self.hi[0]))
        q = {0: self._q(U, self.lo[0], self.hi[0])}
        mu = {0: np.exp(-0.5 * q[0])}
        yh = {0: self._llm(self.Ue, self.coef[0], self.lo[0], self.hi[0])}
        den, num = mu[0].copy(), mu[0] * yh[0]
        self._val_init()
        self._record(den, num)
        blocked: set[int] = set()
        while len(mu) < n_neurons:
            if stop is not None and stop(self.val_rmse):
                return "rule"
            w = (y - num / den) ** 2 / den  # loss I_i = mu_i . w (validity-weighted SSE)
            loss = {i: float(mu[i] @ w) for i in mu if i not in blocked}
            best = None
            for leaf in _order_with_ties(loss):
                best = self._best_split(leaf, q[leaf], mu[leaf], yh[leaf], den, num)
                if best is not None:
                    break
                blocked.add(leaf)  # no admissible split: never try it again
            if best is None:
                return "no split"
            leaf, dim, children = best
            s = len(self.splits)
            self.splits.append((leaf, dim))
            den = den - mu[leaf]
            num = num - mu[leaf] * yh[leaf]
            for j, (lo, hi, coef, qc, muc, yc, inside) in enumerate(children):
                node = 2 * s + 1 + j
                self.lo.append(lo)
                self.hi.append(hi)
                self.coef.append(coef)
                q[node], mu[node], yh[node] = qc, muc, yc
                den += muc
                num += muc * yc
                self.owner[inside] = node
            for d in (q, mu, yh):
                del d[leaf]
            self._val_split(leaf, s)
            self._record(den, num)
        return "rule" if stop is not None and stop(self.val_rmse) else "cap"

    def _best_split(self, leaf: int, q_p: FloatArray, mu_p: FloatArray, yh_p: FloatArray,
                    den: FloatArray, num: FloatArray):
        """Try halving ``leaf`` along every input; the best admissible split or None.

        Approximation: the trials see only the samples near the leaf, those with
        ``q_p < near_q``; elsewhere the parent's and both children's normalised validities
        are below ~1e-14 (see ``near_q`` in ``__init__``), so the local fits and the change
        of the global squared error are those of all samples to that relative accuracy.
        This makes a split cost O(samples near the leaf) instead of O(N).
        """
        U, y = self.U, self.y
        lo, hi = self.lo[leaf], self.hi[leaf]
        c_p, inv_p = self._centre_inv_sigma(lo, hi)
        members = np.flatnonzero(self.owner == leaf)
        near = np.flatnonzero(q_p < self.near_q)
        Un, qn, rows = U[near], q_p[near], (self.Ue[near], y[near])
        den0 = den[near] - mu_p[near]
        num0 = num[near] - mu_p[near] * yh_p[near]
        best, best_sse = None, np.inf
        for dim in np.flatnonzero(self.splittable):
            mid = 0.5 * (lo[dim] + hi[dim])
            # Samples on the midpoint (grid data hit it exactly) go to the upper half even when
            # noise far below the margin moves them: their side sets the admissible splits.
            lower = U[members, dim] < mid - TIE_RTOL * (hi[dim] - lo[dim])
            if min(lower.sum(), (~lower).sum()) < self.min_leaf:
                continue
            q_rest = qn - ((Un[:, dim] - c_p[dim]) * inv_p[dim]) ** 2
            parts = []
            for lo_c, hi_c in ((lo, _with(hi, dim, mid)), (_with(lo, dim, mid), hi)):
                c, inv = self._centre_inv_sigma(lo_c, hi_c)
                parts.append((lo_c, hi_c, np.exp(-0.5 * (q_rest + ((Un[:, dim] - c[dim])
                                                                  * inv[dim]) ** 2))))
            den1 = den0 + parts[0][2] + parts[1][2]
            num1 = num0.copy()
            coefs = []
            for lo_c, hi_c, muc in parts:
                coef = self._local_fit(muc / den1, lo_c, hi_c, rows)
                num1 += muc * self._llm(rows[0], coef, lo_c, hi_c)
                coefs.append(coef)
            sse = float(np.sum((rows[1] - num1 / den1) ** 2))  # the rest is common to all dims
            # A later input must be clearly better: near-ties (symmetric data) keep the first
            # input, so noise far below any physical tolerance cannot change the tree.
            if sse < best_sse * (1.0 - TIE_RTOL):
                best, best_sse = (int(dim), coefs, lower), sse
        if best is None:
            return None
        dim, coefs, lower = best
        mid = 0.5 * (lo[dim] + hi[dim])
        q_rest = q_p - ((U[:, dim] - c_p[dim]) * inv_p[dim]) ** 2
        children = []
        halves = ((lo, _with(hi, dim, mid)), (_with(lo, dim, mid), hi))
        for (lo_c, hi_c), coef, inside in zip(halves, coefs, (members[lower], members[~lower]),
                                              strict=True):
            c, inv = self._centre_inv_sigma(lo_c, hi_c)
            qc = q_rest + ((U[:, dim] - c[dim]) * inv[dim]) ** 2
            children.append((lo_c, hi_c, coef, qc, np.exp(-0.5 * qc),
                             self._llm(self.Ue, coef, lo_c, hi_c), inside))
        return leaf, dim, children

    # Bookkeeping of errors after each neuron.
    def _record(self, den: FloatArray, num: FloatArray) -> None:
        self.clock.append(time.perf_counter())
        self.train_rmse.append(float(np.sqrt(np.mean((self.y - num / den) ** 2))))
        if self.val is None:
            self.val_rmse.append(float("nan"))
            return
        Uv, yv = self.val
        with np.errstate(invalid="ignore", divide="ignore"):
            pred = np.where(self.vden > _TINY, self.vnum / np.maximum(self.vden, _TINY), np.nan)
        bad = ~np.isfinite(pred)
        if bad.any():  # validation points far outside the box: shifted recomputation
            pred[bad] = self._shifted(Uv[bad])
        self.val_rmse.append(float(np.sqrt(np.mean((yv - pred) ** 2))))

    def _val_init(self) -> None:
        if self.val is None:
            return
        Uv = self.val[0]
        Ue = np.hstack([np.ones((Uv.shape[0], 1)), Uv])
        self.vUe = Ue
        self.vmu = {0: np.exp(-0.5 * self._q(Uv, self.lo[0], self.hi[0]))}
        self.vyh = {0: self._llm(Ue, self.coef[0], self.lo[0], self.hi[0])}
        self.vden, self.vnum = self.vmu[0].copy(), self.vmu[0] * self.vyh[0]

    def _val_split(self, leaf: int, s: int) -> None:
        if self.val is None:
            return
        mu_p, yh_p = self.vmu.pop(leaf), self.vyh.pop(leaf)
        self.vden = self.vden - mu_p
        self.vnum = self.vnum - mu_p * yh_p
        for node in (2 * s + 1, 2 * s + 2):
            lo, hi = self.lo[node], self.hi[node]
            self.vmu[node] = np.exp(-0.5 * self._q(self.val[0], lo, hi))
            self.vyh[node] = self._llm(self.vUe, self.coef[node], lo, hi)
            self.vden += self.vmu[node]
            self.vnum += self.vmu[node] * self.vyh[node]

    def _shifted(self, Uv: FloatArray) -> FloatArray:
        leaves = list(self.vmu)
        logmu = np.stack([-0.5 * self._q(Uv, self.lo[i], self.hi[i]) for i in leaves], axis=1)
        Ue = np.hstack([np.ones((Uv.shape[0], 1)), Uv])
        yl = np.stack([self._llm(Ue, self.coef[i], self.lo[i], self.hi[i]) for i in leaves],
                      axis=1)
        w = np.exp(logmu - logmu.max(axis=1, keepdims=True))
        return np.sum(w * yl, axis=1) / np.sum(w, axis=1)


def _with(arr: FloatArray, index: int, value: float) -> FloatArray:
    out = arr.copy()
    out[index] = value
    return out


class FusedLoLiMoT:
    """Several fitted LoLiMoT regressors on one input, evaluated together.

    All neurons of all models are stacked (``K`` in total) and the Gaussians are written
    as a quadratic form in ``z = [x^2, 1, x]`` (original input units, normalisation
    folded in), so one sample costs a few numpy calls whatever the number of models:
    ``e = exp(Q @ z)``, ``t = BT @ e`` (per-model sums of ``mu`` and ``mu * w``), and
    ``y = ([1, x] @ S) / den``. Where the C extension is built, :meth:`predict_one` and
    :meth:`predict` use the compiled kernel of :mod:`cablefk.learn.kernel` instead (built from
    ``centre``, ``inv2``, ``W`` and ``offsets``); :meth:`predict_numpy` stays the numpy path.

    Args:
        models: fitted :class:`LoLiMoTRegressor` instances with the same ``n_features_in_``.
    """

    def __init__(self, models: Sequence[LoLiMoTRegressor]) -> None:
        if not models:
            raise ValueError("models: need at least one fitted LoLiMoTRegressor")
        p = models[0].n_features_in_
        if any(m.n_features_in_ != p for m in models):
            raise ValueError("models: all models must have the same number of inputs")
        self.n_features = p
        self.n_outputs = len(models)
        quad, lin, blocks, centres, inv2s = [], [], [], [], []
        for j, m in enumerate(models):
            loc = m.local_models()
            inv2 = np.where(np.isfinite(loc["sigma"]), 1.0 / loc["sigma"] ** 2, 0.0)
            c = np.where(np.isfinite(loc["sigma"]), loc["centre"], 0.0)
            centres.append(c)
            inv2s.append(inv2)
            # log mu = sum_k -0.5 s2 x^2 + s2 c x - 0.5 s2 c^2
            quad.append(np.hstack([-0.5 * inv2, -0.5 * np.sum(inv2 * c * c, axis=1,
                                                               keepdims=True), inv2 * c]))
            lin.append(np.hstack([loc["intercept"][:, None], loc["slope"]]))
            blocks.append(np.full(len(loc["intercept"]), j))
        self.Q = np.ascontiguousarray(np.vstack(quad))  # (K, 2p + 1)
        self.W = np.vstack(lin)  # (K, p + 1): LLM on [1, x]
        self.owner = np.concatenate(blocks)  # (K,) model of each neuron
        self.centre = np.vstack(centres)  # (K, p) Gaussian centres (0 along constant inputs)
        self.inv2 = np.vstack(inv2s)  # (K, p) 1 / sigma^2 (0 along constant inputs)
        self.offsets = np.concatenate([[0], np.cumsum(np.bincount(self.owner))])  # (n_out + 1,)
        K = self.Q.shape[0]
        n_out = self.n_outputs
        # BT (n_out * (p + 2), K): t = BT @ e stacks den_j = sum_{i in j} e_i (first n_out
        # rows), then S[k, j] = sum_{i in j} e_i W_ik, so that num = [1, x] @ S.
        BT = np.zeros((p + 2, n_out, K))
        BT[0, self.owner, np.arange(K)] = 1.0
        BT[1:, self.owner, np.arange(K)] = self.W.T
        self.BT = np.ascontiguousarray(BT.reshape(-1, K))
        # Batch path: contiguous transposes (BLAS is slow on strided views) and the 0/1
        # matrix G (K, n_out) that sums each model's neurons.
        self._QT = np.ascontiguousarray(self.Q.T)
        self._WT = np.ascontiguousarray(self.W.T)
        self._G = np.zeros((K, n_out))
        self._G[np.arange(K), self.owner] = 1.0
        # the compiled path (None without the extension)
        self._kernel = _kernel.build(self.centre, self.inv2, self.W, self.offsets)

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        state["_kernel"] = None  # a C object; rebuilt on unpickling
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._kernel = _kernel.build(self.centre, self.inv2, self.W, self.offsets)

    def predict_one(self, x: ArrayLike) -> FloatArray:
        """Outputs ``(n_outputs,)`` for one input ``x`` (p,).

        Compiled (:mod:`cablefk.learn.kernel`) where the extension is built, else about ten numpy
        calls whatever the number of models (see class doc).
        """
        if self._kernel is not None:
            return self._kernel.one(x)
        x = np.asarray(x, dtype=np.float64)
        p, n_out = self.n_features, self.n_outputs
        if x.shape != (p,):
            raise ValueError(f"x: expected shape ({p},), got {x.shape}")
        z = np.empty(2 * p + 1)
        z[:p] = x * x
        z[p] = 1.0
        z[p + 1:] = x
        t = self.BT.dot(np.exp(self.Q.dot(z)))
        den = t[:n_out]
        # NaN/inf input makes every sum NaN; far outside the data every validity may
        # underflow to 0. Both fail this one test and go to the careful path.
        if not min(den.tolist()) > _TINY:
            return self._check_and_shift(x[None, :])[0]
        return z[p:].dot(t[n_out:].reshape(p + 1, n_out)) / den

    def predict_values(self, values: Sequence[float]) -> FloatArray:
        """:meth:`predict_one` for an input given as ``p`` Python floats (no array checks
        beyond the count): the cheapest path when the caller computes the input in floats.
        """
        if len(values) != self.n_features:
            raise ValueError(f"x: expected {self.n_features} values, got {len(values)}")
        z = np.array([*[v * v for v in values], 1.0, *values])
        t = self.BT.dot(np.exp(self.Q.dot(z)))
        n_out = self.n_outputs
        den = t[:n_out]
        if not min(den.tolist()) > _TINY:
            return self._check_and_shift(np.array([values], dtype=float))[0]
        return z[self.n_features:].dot(t[n_out:].reshape(-1, n_out)) / den

    def predict(self, X: ArrayLike, threads: int | None = None) -> FloatArray:
        """Outputs ``(m, n_outputs)`` for inputs ``X`` (m, p).

        Compiled and split over ``threads`` (default :func:`cablefk.learn.kernel.default_threads`)
        where the extension is built; else numpy in blocks of rows, on one thread.
        """
        X = np.asarray(X, dtype=np.float64)
        if X.ndim != 2 or X.shape[1] != self.n_features:
            raise ValueError(f"X: expected shape (m, {self.n_features}), got {X.shape}")
        if self._kernel is not None:
            return _kernel.batch(self._kernel, X, threads)
        return self.predict_numpy(X)

    def predict_numpy(self, X: FloatArray) -> FloatArray:
        """:meth:`predict` on the numpy path (``X`` (m, p) float64, checked by the caller)."""
        out = np.empty((X.shape[0], self.n_outputs))
        p = self.n_features
        for start in range(0, X.shape[0], _CHUNK):
            x = X[start:start + _CHUNK]
            z = np.hstack([x * x, np.ones((x.shape[0], 1)), x])
            e = np.exp(z @ self._QT)  # (rows, K) validities before normalisation
            ey = z[:, p:] @ self._WT  # (rows, K) local model outputs
            ey *= e
            den = e @ self._G  # (rows, n_outputs)
            with np.errstate(invalid="ignore", divide="ignore"):
                block = (ey @ self._G) / den
            bad = ~(den.min(axis=1) > _TINY)  # underflow far outside, or NaN input
            if bad.any():
                block[bad] = self._check_and_shift(x[bad])
            out[start:start + x.shape[0]] = block
        return out

    def _check_and_shift(self, X: FloatArray) -> FloatArray:
        """Slow, safe path: reject non-finite inputs, else normalise with a max shift."""
        if not np.all(np.isfinite(X)):
            raise ValueError("input contains NaN or infinite values")
        z = np.hstack([X * X, np.ones((X.shape[0], 1)), X])
        logmu = z @ self.Q.T  # (m, K)
        yl = z[:, self.n_features:] @ self.W.T  # (m, K)
        out = np.empty((X.shape[0], self.n_outputs))
        for j in range(self.n_outputs):
            sel = self.owner == j
            lm = logmu[:, sel]
            w = np.exp(lm - lm.max(axis=1, keepdims=True))
            out[:, j] = np.sum(w * yl[:, sel], axis=1) / np.sum(w, axis=1)
        return out


def check_is_fitted(model: LoLiMoTRegressor) -> None:
    """Raise scikit-learn's ``NotFittedError`` unless ``model`` was fitted or loaded."""
    _check_is_fitted(model, "n_neurons_")
