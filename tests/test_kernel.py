"""The compiled FK query (cablefk.learn.kernel, learn/_fastfk.c) against the numpy path."""

from __future__ import annotations

import functools
import importlib.util
import os
import pickle
import subprocess
import sys

import numpy as np
import pytest

from cablefk.learn import kernel
from cablefk.learn.features import FEATURE_SETS
from cablefk.learn.fk import FKModel
from cablefk.learn.lolimot import LoLiMoTRegressor

from .conftest import ROBOTS, ROBOTS_FAST_UNEVEN

#: The tests of the compiled path run where it is loaded: not where the extension did not
#: build, nor where CABLEFK_NO_EXTENSION=1 asks for the numpy path on purpose.
needs_kernel = pytest.mark.skipif(
    kernel.BACKEND != "c", reason="the compiled kernel is not loaded (not built, or "
                                  "CABLEFK_NO_EXTENSION is set)")


def _flag(name: str) -> bool:
    return os.environ.get(name, "0") not in ("", "0")


@pytest.mark.skipif(not _flag("CABLEFK_REQUIRE_EXTENSION"),
                    reason="CABLEFK_REQUIRE_EXTENSION is not set (make test and .ci/run set it)")
def test_the_extension_is_built():
    # The speed goals of reports/performance.csv depend on it: `make venv` compiles it. Only
    # environments that promise a C compiler require it; elsewhere the numpy path is correct.
    built = importlib.util.find_spec("cablefk.learn._fastfk") is not None
    assert built, "cablefk.learn._fastfk did not build: reinstall with a C compiler"
    assert kernel.BACKEND == "c" or _flag("CABLEFK_NO_EXTENSION")


def _dataset(robot, n: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Lengths of zero-angle positions below the anchors and a smooth pose map of them."""
    rng = np.random.default_rng(seed)
    a = robot.anchors
    lo, hi = a[:, :2].min(axis=0), a[:, :2].max(axis=0)
    mid, half = (lo + hi) / 2, 0.25 * (hi - lo) / 2
    xy = mid + rng.uniform(-1, 1, (n, 2)) * half
    z = a[:, 2].min() - 0.15 - 0.15 * rng.uniform(0, 1, n)
    c = np.c_[xy, z]
    L = robot.ik(np.c_[c, np.zeros((n, 3))])
    pose = np.c_[c + 0.01 * np.sin(7 * c), 0.5 * np.tanh(4 * c[:, [1, 0, 2]])]
    return L, pose


@functools.cache
def _model(robot_name: str, features: str, neurons: int = 9) -> tuple[FKModel, np.ndarray]:
    robot = ROBOTS[robot_name]()
    L, pose = _dataset(robot, 1200)
    return FKModel(neurons, features, robot).fit(L, pose), L


def _numpy_predict(model: FKModel, L: np.ndarray) -> np.ndarray:
    return model._fused.predict_numpy(model._transform(np.atleast_2d(L)))


@needs_kernel
@pytest.mark.parametrize("features", FEATURE_SETS)
@pytest.mark.parametrize("robot_name", ROBOTS_FAST_UNEVEN)
def test_compiled_query_equals_the_numpy_path(robot_name, features):
    model, L = _model(robot_name, features)
    assert model._query is not None
    compiled = model.predict(L)
    np.testing.assert_allclose(compiled, _numpy_predict(model, L), rtol=1e-12, atol=1e-14)


@needs_kernel
@pytest.mark.parametrize("features", FEATURE_SETS)
def test_single_sample_equals_batch_bit_for_bit(features):
    model, L = _model("paper", features)
    batch = model.predict(L[:50])
    single = np.array([model.predict(x) for x in L[:50]])
    assert np.array_equal(single, batch)
    # Lists, views with strides and float32 take the converting path, same answer.
    assert np.array_equal(model.predict(L[3].tolist()), batch[3])
    strided = np.asfortranarray(L[:50])[7]
    assert not strided.flags.c_contiguous
    assert np.array_equal(model.predict(strided), batch[7])


@needs_kernel
def test_threads_do_not_change_the_result():
    model, L = _model("uneven", "trilateration+lengths")
    X = np.tile(L, (12, 1))  # 14,400 rows: split into 2 and 3 blocks
    one = model.predict(X, threads=1)
    assert np.array_equal(model.predict(X, threads=2), one)
    assert np.array_equal(model.predict(X, threads=3), one)


@needs_kernel
def test_far_from_the_data_the_normalisation_stays_exact():
    # 3 m away every raw validity underflows: the numpy path needs its shifted fallback,
    # the kernel shifts always. Both give the nearest neuron's local model.
    model, L = _model("paper", "lengths")
    far = L[:5] + 3.0
    compiled = model.predict(far)
    assert np.all(np.isfinite(compiled))
    np.testing.assert_allclose(compiled, model._fused._check_and_shift(far), rtol=1e-11)


@needs_kernel
def test_non_finite_lengths_are_refused_with_the_row():
    model, L = _model("paper", "trilateration")
    bad = L[:3].copy()
    bad[1, 2] = np.nan
    with pytest.raises(ValueError, match="NaN or infinite"):
        model.predict(bad[1])
    X = np.tile(L, (10, 1))
    X[9000, 0] = np.inf
    with pytest.raises(ValueError, match="L: contains NaN"):
        model.predict(X, threads=2)  # FKModel checks the lengths before the kernel runs
    with pytest.raises(ValueError, match="L: row 9000"):
        kernel.batch(model._query, X, threads=2)  # the second block's row, numbered globally


@needs_kernel
def test_single_regressor_uses_the_kernel_too():
    rng = np.random.default_rng(3)
    X = rng.uniform(-1, 1, (400, 2))
    y = 1.0 / (X[:, 0] + 1.2) + X[:, 1] ** 2
    reg = LoLiMoTRegressor(n_neurons=8).fit(X, y)
    fused = reg._fused
    assert fused._kernel is not None
    np.testing.assert_allclose(reg.predict(X), fused.predict_numpy(X)[:, 0], rtol=1e-12)
    assert reg.predict_one(X[4]) == reg.predict(X[4:5])[0]
    with pytest.raises(ValueError, match=r"x: expected shape \(2,\)"):
        reg.predict_one(X[0, :1])


@needs_kernel
def test_pickling_keeps_the_compiled_path():
    model, L = _model("three_cable", "trilateration+lengths")
    copy = pickle.loads(pickle.dumps(model))
    assert copy._query is not None
    assert np.array_equal(copy.predict(L[:20]), model.predict(L[:20]))
    reg = pickle.loads(pickle.dumps(model.models[0]))
    assert reg._fused._kernel is not None


@pytest.mark.slow  # a process of its own, ~2 s
def test_numpy_fallback_gives_the_same_poses(tmp_path):
    model, L = _model("paper", "trilateration+lengths")
    path = tmp_path / "fk.json"
    model.save(path)
    np.save(tmp_path / "L.npy", L[:100])
    code = ("import numpy as np; from cablefk.learn import kernel; "
            "from cablefk.learn.fk import FKModel; "
            f"m = FKModel.load({str(path)!r}); L = np.load({str(tmp_path / 'L.npy')!r}); "
            "assert kernel.BACKEND == 'numpy' and m._query is None; "
            f"np.save({str(tmp_path / 'out.npy')!r}, np.array([m.predict(x) for x in L]))")
    env = {**os.environ, "CABLEFK_NO_EXTENSION": "1"}
    subprocess.run([sys.executable, "-c", code], check=True, env=env)
    np.testing.assert_allclose(np.load(tmp_path / "out.npy"), model.predict(L[:100]),
                               rtol=1e-12, atol=1e-14)


@needs_kernel
def test_bad_thread_counts_and_kernel_arrays_are_refused(monkeypatch):
    model, L = _model("paper", "lengths")
    with pytest.raises(ValueError, match="threads"):
        model.predict(L, threads=0)
    monkeypatch.setenv("CABLEFK_THREADS", "two")
    with pytest.raises(ValueError, match="CABLEFK_THREADS"):
        model.predict(L)
    fused = model._fused
    with pytest.raises(ValueError, match="centre"):
        kernel._fastfk.Kernel(0, 4, np.zeros(0), fused.offsets.astype(np.intc),
                              np.zeros((3, fused.centre.shape[0])), fused.inv2.T, fused.W.T)
    with pytest.raises(ValueError, match="offset"):
        kernel._fastfk.Kernel(0, 4, np.zeros(0), np.array([0, 5, 5], dtype=np.intc),
                              fused.centre.T, fused.inv2.T, fused.W.T)


def test_kernel_matches_a_direct_evaluation_of_eqs_7_to_11():
    # eqs. 7-11 written out in numpy with the centred Gaussians and np.exp, inside the data
    # and 3 extents beyond it (where the validities span hundreds of orders of magnitude).
    rng = np.random.default_rng(0)
    X = rng.uniform(0, 1, (2000, 1))
    reg = LoLiMoTRegressor(n_neurons=12).fit(X, np.sin(6 * X[:, 0]))
    fused = reg._fused
    Z = np.linspace(-3, 4, 5001)[:, None]
    logmu = -0.5 * np.sum(fused.inv2[None] * (Z[:, None, :] - fused.centre[None]) ** 2, axis=2)
    mu = np.exp(logmu - logmu.max(axis=1, keepdims=True))
    local = fused.W[:, 0] + Z @ fused.W[:, 1:].T
    direct = np.sum(mu * local, axis=1) / np.sum(mu, axis=1)
    np.testing.assert_allclose(reg.predict(Z), direct, rtol=1e-12, atol=1e-12)
