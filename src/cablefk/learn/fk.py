"""The forward-kinematics model: cable lengths -> pose, one LoLiMoT per pose coordinate.

The paper trains one LoLiMoT per output (x, y, z, alpha, beta, gamma) on the cable lengths.
:class:`FKModel` does the same and adds an optional input transform computed from the
lengths alone (:mod:`cablefk.learn.features`), e.g. the zero-angle trilaterated position, which
the ``improved`` model uses. All six regressors share the input, so one query evaluates
them together (:class:`cablefk.learn.lolimot.FusedLoLiMoT`).

Units: lengths in m; pose ``[x, y, z]`` in m and ``[alpha, beta, gamma]`` in rad.
"""

from __future__ import annotations

import functools
import hashlib
import json
import timeit
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cablefk.data.dataset import POSE_COLUMNS
from cablefk.files import write_json
from cablefk.learn import features as _features
from cablefk.learn import kernel as _kernel
from cablefk.learn.domain import (
    RESIDUAL_FLOOR,
    RESIDUAL_MARGIN,
    Domain,
    _extrapolated,
    _infeasible,
    ik_residual,
)
from cablefk.learn.lolimot import FusedLoLiMoT, LoLiMoTRegressor
from cablefk.learn.selection import StoppingRule, paper_rule_count, trim_to_budget
from cablefk.model.robot import Robot, check_lengths


@functools.cache
def _exact_module():
    """:mod:`cablefk.learn.exact`, imported on first use (it loads the statics stack), then
    looked up for the price of a cached call (the control loop's solve)."""
    from cablefk.learn import exact

    return exact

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
        self.domain_threshold_: float | None = None  # m; set by calibrate_domain (fit does)
        self.domain_calibration_: dict[str, Any] = {}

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
            n_in=self._n_lengths, name="L", positive=True)

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        state["_query"] = None  # a C object; rebuilt on unpickling
        state.pop("_exact_setup", None)  # cablefk.learn.exact's cache (a C capsule)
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
            poses_val: ArrayLike | None = None, rule: StoppingRule | None = None) -> FKModel:
        """Fit one LoLiMoT per output on lengths ``L`` (m, n) and poses (m, 6).

        With ``L_val``, ``poses_val`` each regressor's history holds the validation RMSE
        after every neuron (see :meth:`select_by_validation`); with ``rule`` too, each
        output grows only until the rule says its held-out RMSE stopped falling (at most
        ``n_neurons``; see :func:`select_by_rule`).

        Raises:
            ValueError: fewer samples than ``n_neurons x (inputs + 1)`` for some output (each
                local linear model has ``inputs + 1`` parameters): such a fit would stop at a
                neuron or two and pass for a result.
        """
        L = self._lengths(L, "L")
        if L.ndim != 2:
            raise ValueError(f"L: expected shape (m, n), got {L.shape}")
        self._n_lengths = L.shape[1]
        poses = self._poses(poses, L.shape[0], "poses")
        F = self._transform(L)
        per = F.shape[1] + 1  # parameters of one local linear model
        if L.shape[0] < max(self.n_neurons) * per:
            j = int(np.argmax(self.n_neurons))
            raise ValueError(f"n_neurons: {self.n_neurons[j]} neurons of output {OUTPUTS[j]} "
                             f"have {per} parameters each and need at least "
                             f"{self.n_neurons[j] * per} training samples, got {L.shape[0]}; "
                             "fit on more samples or ask for fewer neurons")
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
            reg.fit(F, poses[:, j], *(() if Fv is None else (Fv, pv[:, j])),
                    stop=None if rule is None else rule.done)
            models.append(reg)
        self._set_models(models)
        return self.calibrate_domain(L)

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
        # Fast path (control loop): one float64 sample of the right length, few checks. The
        # compiled query refuses NaN, infinite and non-positive lengths itself (one compare
        # per length, built with positive=True); the numpy path tests min(L.tolist()) > 0
        # (a NaN min fails it too) and leaves the message to check_lengths below.
        if type(L) is np.ndarray and L.shape == (self._n_lengths,) and L.dtype == np.float64:
            if self._query is not None:
                return self._query.one(L)
            if min(L.tolist()) > 0.0:
                return fused.predict_values(self._transform.one(L))
        arr = self._lengths(np.asarray(L, dtype=float), "L")
        if self._query is not None:
            out = _kernel.batch(self._query, np.atleast_2d(arr), threads)
        else:
            out = fused.predict(self._transform(np.atleast_2d(arr)))
        return out[0] if arr.ndim == 1 else out

    def domain(self, L: ArrayLike, poses: ArrayLike | None = None) -> Domain:
        """The :class:`Domain` flags of lengths ``(n,)`` or ``(m, n)`` (m).

        ``poses``: the model's answers for ``L`` if already computed (else predicted here).
        Costs a prediction, an IK and the ball test: ~0.1 ms for one query, use it per answer
        shown to a person or logged, not inside a tight loop (batch it afterwards).
        """
        self._check_fitted()
        arr = self._lengths(L, "L")
        L2 = np.atleast_2d(arr)
        P = self.predict(L2) if poses is None else np.atleast_2d(np.asarray(poses, float))
        outside = _extrapolated(self, L2)
        threshold = self.domain_threshold_
        if self.robot is None:
            infeasible = np.zeros(len(L2), dtype=bool)
            resid = np.full(len(L2), np.nan)
        else:
            infeasible = _infeasible(self.robot, L2)
            resid = ik_residual(self.robot, L2, P)
        with np.errstate(invalid="ignore"):
            far = (np.zeros(len(L2), dtype=bool) if threshold is None or self.robot is None
                   else resid > threshold)
        far |= ~np.all(np.isfinite(P), axis=1)  # no pose at all: as far as it gets
        if arr.ndim == 1:
            return Domain(bool(outside[0]), bool(infeasible[0]), float(resid[0]),
                          bool(far[0]), threshold, self.robot is not None)
        return Domain(outside, infeasible, resid, far, threshold, self.robot is not None)

    def predict_checked(self, L: ArrayLike) -> tuple[FloatArray, Domain]:
        """:meth:`predict` with its :class:`Domain`: ``(pose(s), domain)``.

        The pose is the raw learned answer whatever the flags say; read
        ``domain.extrapolated`` (and ``domain.reasons()``) before trusting it.
        """
        arr = self._lengths(L, "L")
        try:
            pose = self.predict(arr)
        except ValueError:
            # Finite lengths whose features overflow (1e200 m): no number to give, but a
            # flagged answer, not a message blaming NaN lengths.
            pose = np.full(arr.shape[:-1] + (6,), np.nan)
        return pose, self.domain(arr, pose)

    def extrapolated(self, L: ArrayLike) -> Any:
        """``domain(L).extrapolated``: bool, or ``(m,)`` bools for ``(m, n)`` lengths."""
        return self.domain(L).extrapolated

    def calibrate_domain(self, L: ArrayLike) -> FKModel:
        """Set the ``far`` threshold from training lengths ``(m, n)``: :data:`RESIDUAL_MARGIN`
        times the largest :func:`ik_residual` of the model's own answers on them (at least
        :data:`RESIDUAL_FLOOR`). Needs the
        robot (without one the model has no threshold). Returns self."""
        self._check_fitted()
        if self.robot is None:
            self.domain_threshold_ = None
            return self
        L2 = np.atleast_2d(self._lengths(L, "L"))
        resid = ik_residual(self.robot, L2, self.predict(L2))
        worst = float(np.nanmax(resid)) if np.any(np.isfinite(resid)) else float("nan")
        self.domain_threshold_ = (None if not np.isfinite(worst)
                                  else max(RESIDUAL_MARGIN * worst, RESIDUAL_FLOOR))
        self.domain_calibration_ = {"n_samples": int(len(L2)), "ik_residual_max_m": worst}
        return self

    def solve(self, L: ArrayLike, threads: int | None = None, certify: Any = False) -> Any:
        """Exact FK: :meth:`predict` refined to the lowest equilibrium of eq. 5.

        Returns a :class:`cablefk.physics.exact.FKSolution` (pose, tensions, taut cables,
        residual and a status ``"exact"``, ``"neutral"``, ``"infeasible"`` or ``"failed"``);
        see :mod:`cablefk.physics.exact` for what each status guarantees. With
        ``certify=True`` (or a :class:`cablefk.physics.certify.CertifyParams`) each answer is
        also certified globally lowest (:mod:`cablefk.physics.certify`): the fields
        ``certificate`` and ``certified`` are then set.
        """
        return _exact_module().solve(self, L, threads, certify)

    # ----------------------------------------------------------------- storage
    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict: feature set, robot (if needed), the six regressors, the domain's
        calibration and ``sha256``, the :func:`model_digest` of all the rest (checked by
        :meth:`load`)."""
        self._check_fitted()
        data = {"format": FORMAT, "label": self.label, "outputs": list(OUTPUTS),
                "units": list(UNITS), "features": self.features,
                "n_lengths": int(self._n_lengths),
                "robot": None if self.robot is None else self.robot.to_config(),
                "regressor_params": self.regressor_params,
                "models": [m.to_dict() for m in self.models],
                "domain": {"ik_residual_threshold_m": self.domain_threshold_,
                           **self.domain_calibration_}}
        data[DIGEST_KEY] = model_digest(data)
        return data

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], source: str = "data") -> FKModel:
        """Rebuild a model from :meth:`to_dict` output.

        Raises:
            ValueError: starting with ``source`` (e.g. the file name) and saying what is wrong:
                not a model, another format version, a missing or malformed part, an input
                scale of zero (every prediction would be NaN).
        """
        _check_model_file(data, source)
        try:
            robot = None if data["robot"] is None else Robot(**data["robot"])
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{source}: malformed part 'robot' ({exc})") from None
        models = [_regressor_from_dict(m, j, source) for j, m in enumerate(data["models"])]
        try:
            model = cls([m.n_neurons_ for m in models], data["features"], robot,
                        label=str(data.get("label", "")), **data["regressor_params"])
            model._n_lengths = int(data["n_lengths"])
            model._set_models(models)
        except (TypeError, ValueError, KeyError) as exc:
            raise ValueError(f"{source}: malformed model parts 'features', 'n_lengths' or "
                             f"'regressor_params' ({exc}); write the model again with "
                             "FKModel.save") from None
        dom = data.get("domain") or {}
        thr = dom.get("ik_residual_threshold_m") if isinstance(dom, Mapping) else "?"
        if thr is not None and not (isinstance(thr, int | float) and not isinstance(thr, bool)
                                    and np.isfinite(thr) and thr >= 0):
            raise ValueError(f"{source}: malformed part 'domain': ik_residual_threshold_m "
                             f"{thr!r} is not a non-negative number (m); write the model again "
                             "with FKModel.save")
        model.domain_threshold_ = None if thr is None else float(thr)
        model.domain_calibration_ = {k: v for k, v in dom.items()
                                     if k != "ik_residual_threshold_m"}
        return model

    def save(self, path: str | Path) -> None:
        """Write the model as JSON (atomically; floats round-trip exactly)."""
        write_json(self.to_dict(), path)

    @classmethod
    def load(cls, path: str | Path) -> FKModel:
        """Read a model written by :meth:`save`; a ValueError names the file and the fault."""
        path = Path(path)
        if not path.is_file():
            raise ValueError(f"path: no FK model file at {path}")
        try:
            data = json.loads(path.read_text())
        except UnicodeDecodeError:
            raise ValueError(f"{path}: not an FK model file (not a text file)") from None
        except RecursionError:
            raise ValueError(f"{path}: not an FK model file (JSON nested too deeply to read; "
                             "a model file is a few levels deep)") from None
        except json.JSONDecodeError as exc:
            what = ("data follows the model's JSON (something was appended)"
                    if exc.msg == "Extra data" else "the file is truncated or not an FK model")
            raise ValueError(f"{path}: not valid JSON ({exc.msg} at line {exc.lineno} column "
                             f"{exc.colno}): {what}; write it again (FKModel.save, or rerun the "
                             "rule that made it)") from None
        model = cls.from_dict(data, source=str(path))
        # After the structural checks, which name what an edit broke; this catches the rest.
        stored = data.get(DIGEST_KEY)
        if not isinstance(stored, str):
            raise ValueError(f"{path}: the FK model file has no content digest ({DIGEST_KEY!r}; "
                             "written by an older cablefk or edited); write the model again "
                             "with FKModel.save, or rerun the rule that made it")
        actual = model_digest(data)
        if actual != stored:
            raise ValueError(f"{path}: the FK model file changed after it was written (content "
                             f"digest {actual[:12]} != {stored[:12]} stored in it: a flipped "
                             "bit or an edit); write the model again with FKModel.save, or "
                             "rerun the rule that made it")
        return model


#: Key of a model file's content digest (:func:`model_digest`).
DIGEST_KEY = "sha256"


def model_digest(data: Mapping[str, Any]) -> str:
    """SHA-256 (hex) of a model dict without its :data:`DIGEST_KEY`: compact JSON, keys
    sorted, so a file parsed back gives the digest it was written with."""
    body = {k: v for k, v in data.items() if k != DIGEST_KEY}
    return hashlib.sha256(json.dumps(body, sort_keys=True, separators=(",", ":"))
                          .encode()).hexdigest()


#: Keys every model file holds besides ``format`` (``label`` is optional).
MODEL_FILE_KEYS = ("features", "n_lengths", "robot", "regressor_params", "models")


def _check_model_file(data: Any, source: str) -> None:
    """Refuse what is not a whole FK model file of this :data:`FORMAT` (see from_dict)."""
    if not isinstance(data, Mapping) or "format" not in data:
        raise ValueError(f"{source}: not an FK model file (no 'format' key; expected a JSON "
                         f"object with format {FORMAT!r}, written by FKModel.save)")
    if data["format"] != FORMAT:
        kind = ("another format version" if str(data["format"]).startswith("cablefk.fk/")
                else "not an FK model file")
        raise ValueError(f"{source}: {kind}: format {data['format']!r}, this cablefk reads "
                         f"{FORMAT!r}; train the model again with this version")
    missing = [k for k in MODEL_FILE_KEYS if k not in data]
    if missing:
        raise ValueError(f"{source}: missing parts {missing} of an FK model file (damaged or "
                         "edited); write the model again with FKModel.save")
    robot = data["robot"]
    if isinstance(robot, Mapping) and isinstance(robot.get("anchors"), list) and len(
            robot["anchors"]) != data["n_lengths"]:
        raise ValueError(f"{source}: malformed part 'n_lengths': {data['n_lengths']!r} lengths "
                         f"for a robot of {len(robot['anchors'])} cables")
    if not isinstance(data["models"], list) or len(data["models"]) != len(OUTPUTS):
        raise ValueError(f"{source}: malformed part 'models': expected a list of "
                         f"{len(OUTPUTS)} regressors ({', '.join(OUTPUTS)})")


def _regressor_from_dict(part: Any, j: int, source: str) -> LoLiMoTRegressor:
    """Regressor ``j`` of a model file, its numbers checked first (finite, nonzero scale)."""
    where = f"{source}: malformed part 'models[{j}]' (output {OUTPUTS[j]})"
    try:
        arrays = {name: np.asarray(part[name], dtype=float) for name in
                  ("input_offset", "input_scale", "node_lo", "node_hi", "node_coef")}
        bad = [name for name, arr in arrays.items() if not np.all(np.isfinite(arr))]
        if bad:
            raise ValueError(f"non-finite numbers in {bad}")
        scale = arrays["input_scale"]
        if np.any(scale == 0) or scale.shape != (int(part["n_features_in"]),):
            raise ValueError(f"input_scale {scale.tolist()} must hold {part['n_features_in']} "
                             "nonzero values (the inputs are divided by it)")
        return LoLiMoTRegressor.from_dict(part)
    except (TypeError, ValueError, KeyError, AttributeError) as exc:
        kind = {KeyError: "missing key ", ValueError: ""}.get(type(exc), f"{type(exc).__name__} ")
        raise ValueError(f"{where}: {kind}{exc}; write the model again with FKModel.save"
                         ) from None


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


def fast_path_costs(model: FKModel, samples: ArrayLike, repeats: int) -> dict[str, Any]:
    """What the length check costs a one-sample :meth:`FKModel.predict` (the control loop's
    call), median us over ``repeats`` calls on ``(k, n)`` ``samples``
    (:func:`cablefk.learn.baselines.time_single_queries`):

    - ``kernel_only_us``: the compiled query built without the check (NaN on the numpy path);
    - ``length_check_us``: what the check adds: the model's own (checking) compiled query
      minus ``kernel_only_us``; on the numpy path the test ``min(L.tolist()) > 0`` timed
      inline (:mod:`timeit`, median of 5 runs of ``repeats``);
    - ``length_check_pct``: that cost as a share of a whole ``predict`` (goal <= 10 %);
    - ``predict_checked_us``: :meth:`FKModel.predict_checked` (prediction and
      :class:`Domain`), the CLI's call.
    """
    from cablefk.learn.baselines import time_single_queries

    predict_us = time_single_queries(model.predict, samples, repeats)
    if model._query is None:
        kernel_us = float("nan")
        x = np.asarray(samples, dtype=float)[0].copy()
        timer = timeit.Timer("min(x.tolist()) > 0.0", globals={"x": x})
        number = max(1, int(repeats))
        check_us = float(np.median([timer.timeit(number) / number * 1e6 for _ in range(5)]))
    else:
        f, tr = model._fused, model._transform
        bare = _kernel.build(f.centre, f.inv2, f.W, f.offsets,
                             kind="lengths" if tr is None else tr.kind,
                             tri=None if tr is None or tr.tri is None else tr.tri.packed(),
                             n_in=model._n_lengths, name="L", positive=False)
        # Interleaved, so that a change of machine load hits both alike.
        pairs = [(time_single_queries(bare.one, samples, repeats),
                  time_single_queries(model._query.one, samples, repeats)) for _ in range(3)]
        kernel_us = float(np.median([p[0] for p in pairs]))
        check_us = float(np.median([p[1] - p[0] for p in pairs]))
    checked_us = time_single_queries(model.predict_checked, samples, max(1, repeats // 100))
    return {"predict_us": predict_us, "kernel_only_us": kernel_us,
            "length_check_us": check_us, "length_check_pct": 100.0 * check_us / predict_us,
            "predict_checked_us": checked_us}


# ------------------------------------------------------------------------- training
def select_by_rule(full: FKModel, rule: StoppingRule, budget: int | None, label: str
                   ) -> tuple[FKModel, dict[str, dict[str, Any]]]:
    """The rule's count per output of a model grown with validation data, trimmed to a
    total of ``budget`` neurons (:func:`cablefk.learn.selection.trim_to_budget`).

    Returns the truncated model and, per output, a record: ``grown`` (neurons grown),
    ``cap`` (the search cap), ``stop_reason``, ``cap_binds`` (growth reached the cap before
    the rule stopped it), ``rule`` (the rule's count), ``paper_rule`` (what the paper's
    "lowest and closest" rule picks on the same curves), ``chosen`` (after the budget) and
    the held-out RMSE ``val_rmse_rule`` / ``val_rmse_chosen`` (m or rad).
    """
    full._check_fitted()
    curves = [m.history_["val_rmse"] for m in full.models]
    rule_counts = [rule.choice(c) for c in curves]
    chosen = trim_to_budget(curves, rule_counts, budget)
    records = {}
    for o, m, r, c in zip(OUTPUTS, full.models, rule_counts, chosen, strict=True):
        records[o] = {"grown": int(m.n_neurons_), "cap": int(m.n_neurons),
                      "stop_reason": m.stop_reason_, "cap_binds": m.stop_reason_ == "cap",
                      "rule": int(r), "paper_rule": paper_rule_count(m.history_["train_rmse"],
                                                                     m.history_["val_rmse"]),
                      "chosen": int(c), "val_rmse_rule": float(m.history_["val_rmse"][r - 1]),
                      "val_rmse_chosen": float(m.history_["val_rmse"][c - 1])}
    return full.select(chosen, label=label), records


def _split_extra(extra, fit_rows, val_rows, fraction, rng):
    """Training and held-out arrays with the off-manifold ``extra`` samples split in."""
    La, Pa = (np.asarray(a, dtype=float) for a in extra)
    fa, va = validation_split(len(La), fraction, rng)
    return ((np.vstack([fit_rows[0], La[fa]]), np.vstack([fit_rows[1], Pa[fa]])),
            (np.vstack([val_rows[0], La[va]]), np.vstack([val_rows[1], Pa[va]])), len(La))


#: Relative margin by which a later ``improved_k_sigma`` value must beat an earlier one's
#: held-out RMSE to be chosen; a near-tie keeps the earlier value, so noise far below any
#: physical tolerance (a 1e-12 m change of an anchor) cannot flip the choice.
K_SIGMA_TIE_RTOL = 1e-6


def _first_clearly_best(fits: Sequence[FKModel], j: int) -> FKModel:
    """The fit whose output ``j`` reaches the lowest held-out RMSE, near-ties to the first."""
    best, best_val = fits[0], float(np.nanmin(fits[0].models[j].history_["val_rmse"]))
    for fit in fits[1:]:
        val = float(np.nanmin(fit.models[j].history_["val_rmse"]))
        if val < best_val * (1.0 - K_SIGMA_TIE_RTOL):
            best, best_val = fit, val
    return best


def train_models(L: ArrayLike, poses: ArrayLike, robot: Robot, settings: Mapping[str, Any],
                 rng: np.random.Generator,
                 extra: tuple[ArrayLike, ArrayLike] | None = None) -> dict[str, Any]:
    """Fit the three FK models of the paper replication on one training split.

    - ``paper``: raw lengths, the paper's neuron counts, fitted on the whole split.
    - ``validation``: raw lengths, grown on the split minus a held-out
      ``validation_fraction`` until the stopping rule (``stop_window``,
      ``stop_min_rel_gain``) says the held-out RMSE stopped falling (``max_neurons`` at
      most); each output keeps the rule's count, the total trimmed to
      ``query_neuron_budget``.
    - ``improved``: the same on the ``improved_features`` inputs, with each output's
      ``k_sigma`` also chosen on the held-out part from ``improved_k_sigma``.
    - ``augmented`` (only with ``extra``): the improved recipe fitted on the training part
      plus the fitting share of ``extra``; growth is stopped and trimmed on the same
      on-manifold held-out part as the others, so the off-manifold samples widen what it
      knows without letting their larger error end the growth early.

    Args:
        L, poses: ``(m, n)`` lengths (m) and ``(m, 6)`` poses (m, rad) of the training split.
        robot: the robot (for the feature transform).
        settings: the ``lolimot`` config section.
        rng: seeded generator of the validation split.
        extra: optional ``(lengths, poses)``, e.g. samples off the zero-angle IK manifold,
            for the ``augmented`` model only; the other models keep the paper's data.

    Returns:
        dict with the models (``paper``, ``validation``, ``validation_full``, ``improved``,
        ``improved_full``; with ``extra`` also ``augmented``, ``augmented_full``),
        ``selection`` (per selected model and output, the record of
        :func:`select_by_rule`), ``controller`` (the name of the selected model with the
        lower position RMSE on the held-out part of ``L``: the controller feeds back
        positions), ``seconds`` (fit wall times, s) and ``n_fit`` / ``n_val`` / ``n_extra``.
    """
    import time

    L = np.asarray(L, dtype=float)
    poses = np.asarray(poses, dtype=float)
    common = {"k_sigma": float(settings["k_sigma"]),
              "min_samples_leaf": settings.get("min_samples_leaf"),
              "ridge": float(settings.get("ridge", 1e-10))}
    rule = StoppingRule.from_config(settings)
    budget = settings.get("query_neuron_budget")
    fraction = float(settings["validation_fraction"])
    fit_idx, val_idx = validation_split(len(L), fraction, rng)
    out: dict[str, Any] = {"seconds": {}, "n_fit": int(len(fit_idx)), "n_val": int(len(val_idx)),
                           "selection": {}}
    counts = [int(settings["paper_neurons"][o]) for o in OUTPUTS]
    t0 = time.perf_counter()
    out["paper"] = FKModel(counts, "lengths", robot, label="paper", **common).fit(L, poses)
    out["seconds"]["paper"] = time.perf_counter() - t0
    fit_rows, val_rows = (L[fit_idx], poses[fit_idx]), (L[val_idx], poses[val_idx])
    t0 = time.perf_counter()
    full = FKModel(int(settings["max_neurons"]), "lengths", robot, label="validation_full",
                   **common).fit(*fit_rows, *val_rows, rule=rule)
    out["seconds"]["validation"] = time.perf_counter() - t0
    out["validation_full"] = full
    out["validation"], out["selection"]["validation"] = select_by_rule(full, rule, budget,
                                                                       "validation")
    out["n_extra"] = 0

    def grow_improved(name: str, fit_part, val_part) -> None:
        # Per output, the k_sigma whose grown curve reaches the lowest held-out RMSE.
        grid = [float(k) for k in settings.get("improved_k_sigma", [settings["k_sigma"]])]
        fits = []
        for k in grid:
            t0 = time.perf_counter()
            fits.append(FKModel(int(settings["improved_max_neurons"]),
                                settings["improved_features"], robot, label=f"{name}_full",
                                **{**common, "k_sigma": k}).fit(*fit_part, *val_part, rule=rule))
            out["seconds"][f"{name}_k{k:g}"] = time.perf_counter() - t0
        best = [_first_clearly_best(fits, j) for j in range(6)]
        out[f"{name}_full"] = FKModel.combine(best, label=f"{name}_full")
        out[name], out["selection"][name] = select_by_rule(out[f"{name}_full"], rule, budget,
                                                           name)

    grow_improved("improved", fit_rows, val_rows)
    if extra is not None:
        fit_aug, _, out["n_extra"] = _split_extra(extra, fit_rows, val_rows, fraction, rng)
        grow_improved("augmented", fit_aug, val_rows)
    # Both compared on the same held-out samples of L (Euclidean position RMSE, m).
    Lv, Pv = val_rows
    pos_rmse = {name: float(np.sqrt(np.mean(np.sum(
        (out[name].predict(Lv)[:, :3] - Pv[:, :3]) ** 2, axis=1))))
        for name in ("validation", "improved")}
    out["controller"] = min(pos_rmse, key=lambda k: (pos_rmse[k], k))
    out["position_val_rmse"] = pos_rmse
    # The ``far`` threshold of every returned model from the lengths it was trained on (the
    # whole split; with the off-manifold samples for the augmented ones): select() and
    # combine() copies start uncalibrated.
    L_aug = None if extra is None else np.vstack([L, np.asarray(extra[0], dtype=float)])
    for name, value in out.items():
        if isinstance(value, FKModel):
            value.calibrate_domain(L_aug if name.startswith("augmented") else L)
    return out
