"""Models the paper dismissed or did not compare, fitted and timed the same way as LoLiMoT.

- :func:`commanded_pose`: no statics at all, the IK-commanded pose taken as the answer.
- :func:`fit_mlp`: scikit-learn ``MLPRegressor`` on standardised inputs and outputs, the
  architecture and L2 penalty chosen on held-out training data.
- :func:`fit_rbf`: an RBF kernel model (kernel ridge regression with a Gaussian kernel on a
  subset of the training data), width and penalty chosen the same way.
- :func:`time_single_queries`: median wall time of one-sample queries, us.
- :func:`eq5_on_subset`: the eq. 5 multi-start on a random subset of test rows.

All models map cable lengths ``(m, n)`` in m to poses ``(m, 6)`` in m and rad.

scikit-learn is imported by the two fits that use it, not with this module (its import costs
~1 s: the timing helpers and ``eq5_on_subset`` do not need it).
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]


def commanded_pose(commanded_xyz: ArrayLike) -> FloatArray:
    """The pose that ignoring gravity predicts: commanded position, zero angles, ``(m, 6)``."""
    c = np.asarray(commanded_xyz, dtype=float)
    if c.ndim != 2 or c.shape[1] != 3:
        raise ValueError(f"commanded_xyz: expected shape (m, 3), got {c.shape}")
    return np.hstack([c, np.zeros((len(c), 3))])


def scaled_rmse(pred: ArrayLike, true: ArrayLike, scale: ArrayLike) -> float:
    """RMSE of each output divided by ``scale`` (its spread), averaged over outputs.

    The selection score of the tuned baselines: positions (m) and angles (rad) count alike.
    """
    err = (np.asarray(pred) - np.asarray(true)) / np.asarray(scale)
    return float(np.mean(np.sqrt(np.mean(err**2, axis=0))))


class _Standardised:
    """A regressor on standardised outputs (inputs are standardised inside ``model``)."""

    def __init__(self, model: Any, y_mean: FloatArray, y_std: FloatArray) -> None:
        self.model, self.y_mean, self.y_std = model, y_mean, y_std

    def predict(self, L: ArrayLike) -> FloatArray:
        X = np.atleast_2d(np.asarray(L, dtype=float))
        return self.model.predict(X) * self.y_std + self.y_mean


def _tune(make: Callable[[dict], Any], grid: Sequence[dict], X: FloatArray, Y: FloatArray,
          Xv: FloatArray, Yv: FloatArray) -> tuple[_Standardised, dict[str, Any]]:
    y_mean, y_std = Y.mean(axis=0), Y.std(axis=0)
    y_std = np.where(y_std > 0, y_std, 1.0)
    best, best_score, best_setting, scores = None, np.inf, None, []
    t0 = time.perf_counter()
    for setting in grid:
        model = make(setting).fit(X, (Y - y_mean) / y_std)
        wrapped = _Standardised(model, y_mean, y_std)
        score = scaled_rmse(wrapped.predict(Xv), Yv, y_std)
        scores.append({**setting, "score": score})
        if best is None or score < best_score:
            best, best_score, best_setting = wrapped, score, setting
    return best, {"best": best_setting, "score": best_score, "tried": scores,
                  "tuning_s": time.perf_counter() - t0}


def fit_mlp(L: ArrayLike, poses: ArrayLike, L_val: ArrayLike, poses_val: ArrayLike,
            hidden: Sequence[Sequence[int]], alphas: Sequence[float], max_iter: int,
            seed: int) -> tuple[_Standardised, dict[str, Any]]:
    """MLP (Adam, early stopping) for all six outputs, tuned on ``(L_val, poses_val)``.

    Returns the best model (``.predict(L) -> (m, 6)``) and a dict with the chosen setting,
    every setting's score (:func:`scaled_rmse`) and the tuning wall time (s).
    """
    grid = [{"hidden": tuple(int(h) for h in hs), "alpha": float(a)}
            for hs in hidden for a in alphas]
    arrays = _arrays(L, poses, L_val, poses_val)
    from sklearn.exceptions import ConvergenceWarning
    from sklearn.neural_network import MLPRegressor
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import StandardScaler

    def make(s: dict) -> Any:
        return make_pipeline(StandardScaler(), MLPRegressor(
            hidden_layer_sizes=s["hidden"], alpha=s["alpha"], max_iter=int(max_iter),
            batch_size=min(256, len(arrays[0])), learning_rate_init=1e-3, early_stopping=True,
            validation_fraction=0.1, n_iter_no_change=25, tol=1e-7, random_state=seed))

    # Hitting max_iter is recorded per setting (``epochs``), not warned about per fit.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        model, info = _tune(make, grid, *arrays)
    info["epochs"] = int(model.model[-1].n_iter_)
    return model, info


def fit_rbf(L: ArrayLike, poses: ArrayLike, L_val: ArrayLike, poses_val: ArrayLike,
            subset: int, gammas: Sequence[float], alphas: Sequence[float],
            rng: np.random.Generator) -> tuple[_Standardised, dict[str, Any]]:
    """Gaussian-kernel ridge regression on ``subset`` random training samples, tuned.

    ``gamma`` multiplies squared distances of standardised inputs; the cost grows as
    ``subset^3`` to fit and ``subset`` per query.
    """
    X, Y, Xv, Yv = _arrays(L, poses, L_val, poses_val)
    from sklearn.kernel_ridge import KernelRidge
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import StandardScaler
    pick = np.sort(rng.choice(len(X), size=min(int(subset), len(X)), replace=False))
    grid = [{"gamma": float(g), "alpha": float(a)} for g in gammas for a in alphas]

    def make(s: dict) -> Any:
        return make_pipeline(StandardScaler(), KernelRidge(kernel="rbf", gamma=s["gamma"],
                                                           alpha=s["alpha"]))

    model, info = _tune(make, grid, X[pick], Y[pick], Xv, Yv)
    info["subset"] = int(len(pick))
    return model, info


def _arrays(*arrays: ArrayLike) -> list[FloatArray]:
    out = [np.asarray(a, dtype=float) for a in arrays]
    for name, a in zip(("L", "poses", "L_val", "poses_val"), out, strict=True):
        if a.ndim != 2 or not np.all(np.isfinite(a)):
            raise ValueError(f"{name}: expected a finite 2-D array, got shape {a.shape}")
    return out


def time_single_queries(predict: Callable[[FloatArray], Any], samples: ArrayLike,
                        repeats: int) -> float:
    """Median wall time (us) of ``predict(sample)`` over ``repeats`` one-sample calls.

    ``samples`` (k, n) are cycled through so that no single input is cached.
    """
    S = np.asarray(samples, dtype=float)
    if S.ndim != 2 or len(S) == 0:
        raise ValueError(f"samples: expected shape (k, n) with k >= 1, got {S.shape}")
    if repeats < 1:
        raise ValueError(f"repeats: expected >= 1, got {repeats}")
    rows = [S[i % len(S)].copy() for i in range(int(repeats))]
    predict(rows[0])  # warm-up
    times = np.empty(len(rows))
    clock = time.perf_counter
    for i, x in enumerate(rows):
        t0 = clock()
        predict(x)
        times[i] = clock() - t0
    return float(np.median(times) * 1e6)


def time_batch(predict: Callable[[FloatArray], Any], samples: ArrayLike,
               min_rows: int = 200_000) -> float:
    """Throughput (samples/s) of ``predict`` on ``samples`` tiled to at least ``min_rows``."""
    S = np.asarray(samples, dtype=float)
    X = np.tile(S, (max(1, -(-int(min_rows) // len(S))), 1))
    predict(X[:1000])
    t0 = time.perf_counter()
    predict(X)
    return float(len(X) / (time.perf_counter() - t0))


def eq5_on_subset(robot, lengths: ArrayLike, n: int, rng: np.random.Generator, params
                  ) -> tuple[NDArray[np.int64], NDArray[np.bool_], FloatArray, float]:
    """Eq. 5 multi-start (:func:`cablefk.physics.statics.lowest_equilibrium` with ``params``)
    on ``n`` rows of ``lengths`` ``(m, n_cables)`` m drawn with ``rng`` (the exact reference,
    no training): the rows picked (sorted), which of them were solved (finite pose), the
    solved poses ``(k, 6)`` m, rad, and the median solve time (us)."""
    from cablefk.physics.statics import lowest_equilibrium

    L = np.asarray(lengths, dtype=float)
    pick = np.sort(rng.choice(len(L), size=min(int(n), len(L)), replace=False))
    res = [lowest_equilibrium(robot, L[i], seed=int(rng.integers(2**31)), params=params)
           for i in pick]
    ok = np.array([np.all(np.isfinite(r.pose)) for r in res])
    poses = np.array([r.pose for r in res])
    return pick, ok, poses[ok], float(np.median([r.seconds for r in res]) * 1e6)
