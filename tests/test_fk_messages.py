"""FKModel.fit / predict: errors name the argument at fault, settings reach the regressors.

Written against mutants that survived the fast suite (docs/mutation.md): the errors were
raised, but their text naming ``L``, ``poses``, ``L_val``, ``poses_val`` was not matched;
``min_samples_leaf``, ``ridge`` and the stopping rule were only left at their defaults;
``threads`` and the numpy query (builds without the compiled kernel) were reached only by
tests outside the mutation run's selection.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

from cablefk.learn.fk import FKModel
from cablefk.learn.selection import StoppingRule

from .test_fk import synthetic_dataset


@functools.cache
def _data(n: int = 600):
    return synthetic_dataset(n)


@functools.cache
def _fitted() -> FKModel:
    robot, L, pose = _data()
    return FKModel(4, "trilateration", robot).fit(L, pose)


def test_fit_errors_name_the_training_arrays():
    robot, L, pose = _data()
    model = FKModel(3, "lengths")
    bad = L.copy()
    bad[5, 2] = np.nan
    with pytest.raises(ValueError, match=r"^L: contains NaN or infinite values$"):
        model.fit(bad, pose)
    with pytest.raises(ValueError, match=r"^L: expected shape \(m, n\), got \(4,\)$"):
        model.fit(L[0], pose[0])
    with pytest.raises(ValueError, match=r"^poses: expected shape \(600, 6\) "):
        model.fit(L, pose[:-1])
    with pytest.raises(ValueError, match=r"^poses: contains NaN"):
        model.fit(L, np.where(np.arange(6) == 3, np.nan, pose))


def test_fit_errors_name_the_validation_arrays():
    robot, L, pose = _data()
    model = FKModel(3, "lengths")
    with pytest.raises(ValueError, match=r"^L_val, poses_val: give both or neither$"):
        model.fit(L, pose, L_val=L[:50])
    with pytest.raises(ValueError, match=r"^L_val, poses_val: give both or neither$"):
        model.fit(L, pose, poses_val=pose[:50])
    bad = L[:50].copy()
    bad[0, 0] = np.inf
    with pytest.raises(ValueError, match=r"^L_val: contains NaN or infinite values$"):
        model.fit(L, pose, L_val=bad, poses_val=pose[:50])
    with pytest.raises(ValueError, match=r"^L_val: expected cable lengths, 4 per sample"):
        model.fit(L, pose, L_val=L[:50, :3], poses_val=pose[:50])
    with pytest.raises(ValueError, match=r"^poses_val: expected shape \(50, 6\) "):
        model.fit(L, pose, L_val=L[:50], poses_val=pose[:49])


def test_predict_errors_name_the_lengths():
    model = _fitted()
    with pytest.raises(ValueError, match=r"^L: contains NaN or infinite values$"):
        model.predict([0.3, np.nan, 0.3, 0.3])
    with pytest.raises(ValueError, match=r"^L: cable lengths must be positive"):
        model.predict(np.array([[0.3, 0.3, -0.3, 0.3]]))
    with pytest.raises(ValueError, match=r"^L: expected cable lengths, 4 per sample"):
        model.predict([0.3, 0.3, 0.3])


def test_min_samples_leaf_and_ridge_reach_every_regressor():
    robot, L, pose = _data()
    model = FKModel(5, "lengths", min_samples_leaf=40, ridge=1e-3).fit(L, pose)
    assert [m.min_samples_leaf for m in model.models] == [40] * 6
    assert [m.ridge for m in model.models] == [1e-3] * 6
    # Behaviour, not only storage: no halving of 600 samples leaves 400 on both sides, so
    # with min_samples_leaf=400 every output keeps its single (global linear) model.
    stiff = FKModel(5, "lengths", min_samples_leaf=400).fit(L, pose)
    assert [m.n_neurons_ for m in stiff.models] == [1] * 6
    free = FKModel(5, "lengths").fit(L, pose)
    assert [m.n_neurons_ for m in free.models] == [5] * 6
    # A strong ridge shrinks the local slopes, so the fit gets worse.
    shrunk = FKModel(5, "lengths", ridge=10.0).fit(L, pose)
    err_free = np.abs(free.predict(L) - pose).mean()
    err_shrunk = np.abs(shrunk.predict(L) - pose).mean()
    assert err_shrunk > 2 * err_free


def test_the_stopping_rule_reaches_every_regressor():
    """A rule that is satisfied at once (any gain below 90 % over one neuron counts as no
    longer improving) stops each output at two neurons; without it they grow to the cap."""
    robot, L, pose = _data()
    args = (L[:450], pose[:450], L[450:], pose[450:])
    ruled = FKModel(6, "lengths").fit(*args, rule=StoppingRule(window=1, min_rel_gain=0.9))
    assert [m.stop_reason_ for m in ruled.models] == ["rule"] * 6
    assert [m.n_neurons_ for m in ruled.models] == [2] * 6
    plain = FKModel(6, "lengths").fit(*args)
    assert [m.stop_reason_ for m in plain.models] == ["cap"] * 6
    assert [m.n_neurons_ for m in plain.models] == [6] * 6
    assert all(len(m.history_["val_rmse"]) == 6 for m in plain.models)


def test_predict_passes_threads_to_the_kernel():
    model = _fitted()
    _, L, _ = _data()
    if model._query is None:
        pytest.skip("the compiled query is not built here")
    with pytest.raises(ValueError, match=r"^threads: expected >= 1, got 0$"):
        model.predict(L, threads=0)
    np.testing.assert_array_equal(model.predict(L, threads=2), model.predict(L, threads=1))


def test_the_numpy_query_gives_the_compiled_poses():
    """Where the extension is missing the model has no compiled query; ``predict`` then runs
    the fused numpy evaluation: one sample (fast path and list input) and a batch must match
    the compiled answers."""
    model = _fitted()
    _, L, _ = _data()
    ref_batch = model.predict(L[:50])
    ref_one = model.predict(L[3])
    model_np = FKModel(4, "trilateration", model.robot)
    model_np.__setstate__({**model.__getstate__()})
    model_np._query = None  # as on a build without cablefk.learn._fastfk
    np.testing.assert_allclose(model_np.predict(L[:50]), ref_batch, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(model_np.predict(L[3]), ref_one, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(model_np.predict(list(L[3])), ref_one, rtol=1e-12, atol=1e-14)
    assert model_np.predict(L[3]).shape == (6,) and model_np.predict(L[:1]).shape == (1, 6)
