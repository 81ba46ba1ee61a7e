"""The forward-kinematics model: cable lengths -> pose, one LoLiMoT per pose coordinate.

The paper trains one LoLiMoT per output (x, y, z, alpha, beta, gamma) on the cable lengths.
:class:`FKModel` does the same and adds an optional input transform computed from the
lengths alone (:mod:`cablefk.learn.features`), e.g. the zero-angle trilaterated position, which
the ``improved`` model uses. All six regressors share the input, so one query evaluates
them together (:class:`cablefk.learn.lolimot.FusedLoLiMoT`).

Units: lengths in m; pose ``[x, y, z]`` in m and ``[alpha, beta, gamma]`` in rad.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cablefk.data.dataset import POSE_COLUMNS
from cablefk.files import write_json
from cablefk.learn import features as _features
from cablefk.learn import kernel as _kernel
from cablefk.learn.lolimot import FusedLoLiMoT, LoLiMoTRegressor
from cablefk.model.robot import Robot, check_lengths

FloatArray = NDArray[np.float64]

#: Output order and units of every FK model.
#: The model's outputs, in order: the dataset's pose columns.
OUTPUTS = POSE_COLUMNS
UNITS = ("m", "m", "m", "rad", "rad", "rad")
FORMAT = "cablefk.fk/1"


def validation_split(n: int, fraction: float, rng: np.random.Generator
                     ) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Indices ``(fit, validation)`` of a seeded random split of ``n`` training samples."""
    if not 0.0 < fraction < 1.0:
        raise ValueError(f"validation_fraction: expected a number in (0, 1), got {fraction}")
    order = rng.permutation(n)
    n_val = max(1, int(round(fraction * n)))
    if n_val >= n:
        raise ValueError(f"validation_fraction: {fraction} of {n} samples leaves none to fit")
    return np.sort(order[n_val:]), np.sort(order[:n_val])


class FKModel:
    """Six LoLiMoT regressors mapping cable lengths (n,) to the pose (6,).

    Args:
        n_neurons: maximum neurons per output, one int for all or six (x..gamma).
        features: input set, one of :data:`cablefk.learn.features.FEATURE_SETS`
            (``"lengths"`` is the paper's).
        robot: the robot, needed by every feature set except ``"lengths"`` (stored in the
            model file so that it loads alone).
        k_sigma: validity width factor of each :class:`LoLiMoTRegressor`, one value for all
            outputs or six.
        min_samples_leaf, ridge: passed to each :class:`LoLiMoTRegressor`.
        label: free text saved with the model (e.g. ``"paper"``).
    """

    def __init__(self, n_neurons: int | Sequence[int] = 10, features: str = "lengths",
                 robot: Robot | None = None, k_sigma: float | Sequence[float] = 0.4,
                 min_samples_leaf: int | None = None, ridge: float = 1e-10,
                 label: str = "") -> None:
        counts = [n_neurons] * 6 if np.isscalar(n_neurons) else list(n_neurons)
        if len(counts) != 6:
            raise ValueError(f"n_neurons: expected one count or six, got {n_neurons!r}")
        self.n_neurons = [int(c) for c in counts]
        ks = [k_sigma] * 6 if np.isscalar(k_sigma) else list(k_sigma)
        if len(ks) != 6:
            raise ValueError(f"k_sigma: expected one value or six, got {k_sigma!r}")
        self.features = features
        self.robot = robot
        self._transform = _features.make_features(robot, features)
        self.regressor_params = {"k_sigma": k_sigma if np.isscalar(k_sigma) else
                                 [float(k) for k in ks], "min_samples_leaf": min_samples_leaf,
                                 "ridge": ridge}
        self.label = label
        self._k_sigma = [float(k) for k in ks]
        self.models: list[LoLiMoTRegressor] = []
        self._fused: FusedLoLiMoT | None = None
        self._query = None  # the compiled query (cablefk.learn.kernel), None on the numpy path
        self._n_lengths = None if robot is None else robot.n_cables

    def _set_models(self, models: list[LoLiMoTRegressor]) -> None:
        """Install the six fitted regressors and build their fused and compiled queries."""
        self.models = models
        self._fused = FusedLoLiMoT(models)
        self._build_query()

    def _build_query(self) -> None:
        f, tr = self._fused, self._transform
        self._query = _kernel.build(
            f.centre, f.inv2, f.W, f.offsets, kind="lengths" if tr is None else tr.kind,
            tri=None if tr is None or tr.tri is None else tr.tri.packed(),
            n_in=self._n_lengths, name="L")

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        state["_query"] = None  # a C object; rebuilt on unpickling
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        if self.models:
            self._build_query()

    @property
    def n_cables(self) -> int | None:
        """Number of cable lengths per query (None before fit/load without a robot)."""
        if self.robot is not None:
            return self.robot.n_cables
        return self._n_lengths

    # ---------------------------------------------------------------- fitting
    def _lengths(self, L: ArrayLike, name: str) -> FloatArray:
        """Lengths of shape (n,) or (m, n), checked (:func:`cablefk.model.robot.check_lengths`)."""
        return check_lengths(L, self.n_cables, name, max_ndim=2)

    def _poses(self, poses: ArrayLike, m: int, name: str) -> FloatArray:
        arr = np.asarray(poses, dtype=float)
        if arr.shape != (m, 6):
            raise ValueError(f"{name}: expected shape ({m}, 6) [x, y, z, alpha, beta, gamma], "
                             f"got {arr.shape}")
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"{name}: contains NaN or infinite values")
        return arr

    def fit(self, L: ArrayLike, poses: ArrayLike, L_val: ArrayLike | None = None,
            poses_val: ArrayLike | None = None) -> FKModel:
        """Fit one LoLiMoT per output on lengths ``L`` (m, n) and poses (m, 6).

        With ``L_val``, ``poses_val`` each regressor's history holds the validation RMSE
        after every neuron (see :meth:`select_by_validation`).
        """
        L = self._lengths(L, "L")
        if L.ndim != 2:
            raise ValueError(f"L: expected shape (m, n), got {L.shape}")
        self._n_lengths = L.shape[1]
        poses = self._poses(poses, L.shape[0], "poses")
        F = self._transform(L)
        Fv = pv = None
        if (L_val is None) != (poses_val is None):
            raise ValueError("L_val, poses_val: give both or neither")
        if L_val is not None:
            Lv = self._lengths(L_val, "L_val")
            pv = self._poses(poses_val, Lv.shape[0], "poses_val")
            Fv = self._transform(Lv)
        models = []
        params = {k: v for k, v in self.regressor_params.items() if k != "k_sigma"}
        for j, count in enumerate(self.n_neurons):
            reg = LoLiMoTRegressor(n_neurons=count, k_sigma=self._k_sigma[j], **params)
            reg.fit(F, poses[:, j], *(() if Fv is None else (Fv, pv[:, j])))
            models.append(reg)
        self._set_models(models)
        return self

    def _check_fitted(self) -> None:
        if not self.models:
            raise ValueError("FKModel: not fitted; call fit() or FKModel.load() first")

    # -------------------------------------------------------------- selection
    def select(self, counts: Sequence[int] | Mapping[str, int], label: str | None = None
               ) -> FKModel:
        """A copy with each output truncated to its neuron count (x..gamma or by name)."""
        self._check_fitted()
        if isinstance(counts, Mapping):
            counts = [counts[o] for o in OUTPUTS]
        counts = [int(c) for c in counts]
        if len(counts) != 6:
            raise ValueError(f"counts: expected six neuron counts, got {counts}")
        new = self._empty_copy(counts, self.label if label is None else label)
        new._set_models([m.truncated(min(c, m.n_neurons_))
                         for m, c in zip(self.models, counts, strict=True)])
        return new

    def validation_counts(self) -> list[int]:
        """Per output, the neuron count with the lowest validation RMSE (ties: fewer)."""
        self._check_fitted()
        counts = []
        for m in self.models:
            val = np.asarray(m.history_["val_rmse"], dtype=float)
            if np.all(np.isnan(val)):
                raise ValueError("FKModel: fitted without validation data (L_val, poses_val)")
            counts.append(int(np.nanargmin(val)) + 1)
        return counts

    def select_by_validation(self, label: str | None = None) -> FKModel:
        """A copy truncated to :meth:`validation_counts` (one fit, no test data)."""
        return self.select(self.validation_counts(), label)

    def _empty_copy(self, counts: list[int], label: str) -> FKModel:
        new = FKModel(counts, self.features, self.robot, label=label, **self.regressor_params)
        new._n_lengths = self._n_lengths
        return new

    @classmethod
    def combine(cls, parts: Sequence[FKModel], label: str = "") -> FKModel:
        """Output ``j`` taken from ``parts[j]`` (six fitted models with the same inputs)."""
        if len(parts) != 6:
            raise ValueError(f"parts: expected six FK models, got {len(parts)}")
        first = parts[0]
        if any(p.features != first.features for p in parts):
            raise ValueError("parts: all models must use the same feature set")
        models = [p.models[j] for j, p in enumerate(parts)]
        params = dict(first.regressor_params)
        params["k_sigma"] = [float(m.k_sigma) for m in models]
        new = cls([m.n_neurons_ for m in models], first.features, first.robot, label=label,
                  **params)
        new._n_lengths = first._n_lengths
        new._set_models(models)
        return new

    @property
    def neurons(self) -> dict[str, int]:
        """Neurons of each fitted output."""
        self._check_fitted()
        return {o: int(m.n_neurons_) for o, m in zip(OUTPUTS, self.models, strict=True)}

    # -------------------------------------------------------------- prediction
    def predict(self, L: ArrayLike, threads: int | None = None) -> FloatArray:
        """Pose ``(6,)`` for lengths ``(n,)``, or poses ``(m, 6)`` for lengths ``(m, n)``.

        Units: m and rad. Compiled where the extension is built (:mod:`cablefk.learn.kernel`):
        one sample in about 2 us, a batch split over ``threads`` (default
        :func:`cablefk.learn.kernel.default_threads`). Else numpy, one thread.
        """
        fused = self._fused
        if fused is None:
            self._check_fitted()
        # Fast path (control loop): one float64 sample of the right length, few checks
        # (the kernel itself rejects NaN and infinite lengths).
        if type(L) is np.ndarray and L.shape == (self._n_lengths,) and L.dtype == np.float64:
            if self._query is not None:
                return self._query.one(L)
            return fused.predict_values(self._transform.one(L))
        arr = self._lengths(np.asarray(L, dtype=float), "L")
        if self._query is not None:
            out = _kernel.batch(self._query, np.atleast_2d(arr), threads)
        else:
            out = fused.predict(self._transform(np.atleast_2d(arr)))
        return out[0] if arr.ndim == 1 else out

    def solve(self, L: ArrayLike, threads: int | None = None) -> Any:
        """Exact FK: :meth:`predict` refined to the lowest equilibrium of eq. 5.

        Returns a :class:`cablefk.learn.exact.FKSolution` (pose, tensions, taut cables,
        residual and a status ``"exact"``, ``"neutral"``, ``"infeasible"`` or ``"failed"``);
        see :mod:`cablefk.learn.exact` for what each status guarantees.
        """
        from cablefk.learn import exact  # exact imports this module's neighbours only

        return exact.solve(self, L, threads)

    # ----------------------------------------------------------------- storage
    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict: feature set, robot (if needed), and the six regressors."""
        self._check_fitted()
        return {"format": FORMAT, "label": self.label, "outputs": list(OUTPUTS),
                "units": list(UNITS), "features": self.features,
                "n_lengths": int(self._n_lengths),
                "robot": None if self.robot is None else self.robot.to_config(),
                "regressor_params": self.regressor_params,
                "models": [m.to_dict() for m in self.models]}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> FKModel:
        """Rebuild a model from :meth:`to_dict` output."""
        if not isinstance(data, Mapping) or data.get("format") != FORMAT:
            raise ValueError(f"data: not an FK model file (expected format {FORMAT!r})")
        robot = None if data["robot"] is None else Robot(**data["robot"])
        models = [LoLiMoTRegressor.from_dict(m) for m in data["models"]]
        model = cls([m.n_neurons_ for m in models], data["features"], robot,
                    label=data.get("label", ""), **data["regressor_params"])
        model._n_lengths = int(data["n_lengths"])
        model._set_models(models)
        return model

    def save(self, path: str | Path) -> None:
        """Write the model as JSON (atomically; floats round-trip exactly)."""
        write_json(self.to_dict(), path)

    @classmethod
    def load(cls, path: str | Path) -> FKModel:
        """Read a model written by :meth:`save`."""
        path = Path(path)
        if not path.is_file():
            raise ValueError(f"path: no FK model file at {path}")
        return cls.from_dict(json.loads(path.read_text()))


# ------------------------------------------------------------------ datasets and errors
#: Display units of the error tables: positions in mm, angles in deg.
DISPLAY = {"x": ("mm", 1e3), "y": ("mm", 1e3), "z": ("mm", 1e3),
           "alpha": ("deg", 180 / np.pi), "beta": ("deg", 180 / np.pi),
           "gamma": ("deg", 180 / np.pi)}


def error_stats(pred: ArrayLike, true: ArrayLike) -> list[dict[str, Any]]:
    """Per output: MAE, RMSE, max and 99th percentile of ``|pred - true|`` in mm / deg.

    ``pred``, ``true``: ``(m, 6)`` poses (m, rad).
    """
    err = np.abs(np.asarray(pred, dtype=float) - np.asarray(true, dtype=float))
    rows = []
    for j, name in enumerate(OUTPUTS):
        unit, k = DISPLAY[name]
        e = err[:, j] * k
        rows.append({"output": name, "mae": float(e.mean()), "rmse": float(np.sqrt(np.mean(e**2))),
                     "max": float(e.max()), "p99": float(np.percentile(e, 99)), "unit": unit})
    return rows


# ------------------------------------------------------------------------- training
def train_models(L: ArrayLike, poses: ArrayLike, robot: Robot, settings: Mapping[str, Any],
                 rng: np.random.Generator,
                 extra: tuple[ArrayLike, ArrayLike] | None = None) -> dict[str, Any]:
    """Fit the three FK models of the paper replication on one training split.

    - ``paper``: raw lengths, the paper's neuron counts, fitted on the whole split.
    - ``validation``: raw lengths grown to ``max_neurons`` on the split minus a held-out
      ``validation_fraction``; each output truncated where the held-out RMSE is lowest.
    - ``improved``: the same selection on the ``improved_features`` inputs, with each
      output's ``k_sigma`` also chosen on the held-out part from ``improved_k_sigma``.

    Args:
        L, poses: ``(m, n)`` lengths (m) and ``(m, 6)`` poses (m, rad) of the training split.
        robot: the robot (for the feature transform).
        settings: the ``lolimot`` config section.
        rng: seeded generator of the validation split.
        extra: optional ``(lengths, poses)`` added to the improved model's data only (split
            the same way), e.g. samples off the zero-angle IK manifold; the paper-faithful
            models keep the paper's data.

    Returns:
        dict with the models (``paper``, ``validation``, ``validation_full``, ``improved``,
        ``improved_full``), ``controller`` (the name of the selected model with the lower
        position RMSE on the held-out part of ``L``: the controller feeds back positions),
        ``seconds`` (fit wall times, s) and ``n_fit`` / ``n_val`` / ``n_extra`` counts.
    """
    import time

    L = np.asarray(L, dtype=float)
    poses = np.asarray(poses, dtype=float)
    common = {"k_sigma": float(settings["k_sigma"]),
              "min_samples_leaf": settings.get("min_samples_leaf"),
              "ridge": float(settings.get("ridge", 1e-10))}
    fit_idx, val_idx = validation_split(len(L), float(settings["validation_fraction"]), rng)
    out: dict[str, Any] = {"seconds": {}, "n_fit": int(len(fit_idx)), "n_val": int(len(val_idx))}
    counts = [int(settings["paper_neurons"][o]) for o in OUTPUTS]
    t0 = time.perf_counter()
    out["paper"] = FKModel(counts, "lengths", robot, label="paper", **common).fit(L, poses)
    out["seconds"]["paper"] = time.perf_counter() - t0
    Lf, Pf, Lv, Pv = L[fit_idx], poses[fit_idx], L[val_idx], poses[val_idx]
    t0 = time.perf_counter()
    full = FKModel(int(settings["max_neurons"]), "lengths", robot, label="validation_full",
                   **common).fit(Lf, Pf, Lv, Pv)
    out["seconds"]["validation"] = time.perf_counter() - t0
    out["validation_full"] = full
    out["validation"] = full.select_by_validation(label="validation")
    out["n_extra"] = 0
    if extra is not None:
        La, Pa = (np.asarray(a, dtype=float) for a in extra)
        fa, va = validation_split(len(La), float(settings["validation_fraction"]), rng)
        Lf, Pf = np.vstack([Lf, La[fa]]), np.vstack([Pf, Pa[fa]])
        Lv_i, Pv_i = np.vstack([Lv, La[va]]), np.vstack([Pv, Pa[va]])
        out["n_extra"] = int(len(La))
    else:
        Lv_i, Pv_i = Lv, Pv
    # Improved: per output, the (k_sigma, neuron count) with the lowest held-out RMSE.
    grid = [float(k) for k in settings.get("improved_k_sigma", [settings["k_sigma"]])]
    fits = []
    for k in grid:
        t0 = time.perf_counter()
        fits.append(FKModel(int(settings["improved_max_neurons"]), settings["improved_features"],
                            robot, label="improved_full", **{**common, "k_sigma": k}
                            ).fit(Lf, Pf, Lv_i, Pv_i))
        out["seconds"][f"improved_k{k:g}"] = time.perf_counter() - t0
    best = [min(fits, key=lambda f, j=j: np.nanmin(f.models[j].history_["val_rmse"]))
            for j in range(6)]
    out["improved_full"] = FKModel.combine(best, label="improved_full")
    out["improved"] = out["improved_full"].select_by_validation(label="improved")
    # Both compared on the same held-out samples of L (Euclidean position RMSE, m).
    pos_rmse = {name: float(np.sqrt(np.mean(np.sum(
        (out[name].predict(Lv)[:, :3] - Pv[:, :3]) ** 2, axis=1))))
        for name in ("validation", "improved")}
    out["controller"] = min(pos_rmse, key=lambda k: (pos_rmse[k], k))
    out["position_val_rmse"] = pos_rmse
    return out
