"""LoLiMoT regressor: analytic functions, exactness, invariances, storage, estimator checks."""

from __future__ import annotations

import json
import subprocess
import sys
import warnings

import numpy as np
import pytest

from cablefk.learn.lolimot import FusedLoLiMoT, LoLiMoTRegressor

# Tests that use scikit-learn import it themselves: at collection its import (~1 s) would hold
# up every test worker before the first test starts.


def _rng(seed: int = 0) -> np.random.Generator:
    return np.random.default_rng(seed)


def _hyperbola(n: int = 800):
    u = _rng(1).uniform(0.0, 1.0, (n, 1))
    return u, 1.0 / (u[:, 0] + 0.1)


def _sum2d(n: int = 1500):
    X = _rng(2).uniform(-1.0, 1.0, (n, 2))
    return X, np.sin(2.0 * X[:, 0]) + X[:, 1] ** 2


def _distance4d(n: int = 2000):
    X = _rng(3).uniform(0.0, 1.0, (n, 4))
    return X, np.linalg.norm(X - [0.2, 0.3, 0.4, 0.5], axis=1)


def reference_predict(model: LoLiMoTRegressor, X: np.ndarray) -> np.ndarray:
    """Eqs. 7-11 written out directly from the learned rectangles (independent oracle)."""
    loc = model.local_models()
    out = np.empty(len(X))
    for j, x in enumerate(X):
        with np.errstate(invalid="ignore"):
            z = np.where(np.isfinite(loc["sigma"]), (x - loc["centre"]) / loc["sigma"], 0.0)
        log_mu = -0.5 * np.sum(z**2, axis=1)  # eq. 11, as a log
        mu = np.exp(log_mu - log_mu.max())  # common factor: cancels in eq. 10
        phi = mu / mu.sum()  # eq. 10
        y_loc = loc["intercept"] + loc["slope"] @ x  # eq. 7
        out[j] = phi @ y_loc  # eq. 8
    return out


@pytest.mark.parametrize("data, ratio", [(_hyperbola, 0.05), (_sum2d, 0.25), (_distance4d, 0.5)],
                         ids=["hyperbola1d", "sum2d", "distance4d"])
def test_error_falls_as_neurons_are_added(data, ratio):
    X, y = data()
    model = LoLiMoTRegressor(n_neurons=12).fit(X, y)
    rmse = np.array(model.history_["train_rmse"])
    assert len(rmse) == model.n_neurons_ == 12
    # Each accepted split lowers the global error (local estimation may add tiny bumps).
    assert np.all(np.diff(rmse) <= 1e-9 * rmse[0])
    assert rmse[-1] < ratio * rmse[0]


def test_hyperbola_reaches_a_small_error():
    X, y = _hyperbola()
    model = LoLiMoTRegressor(n_neurons=15).fit(X, y)
    assert np.sqrt(np.mean((model.predict(X) - y) ** 2)) < 0.02  # y spans 0.9..10


def test_linear_function_fitted_exactly_by_one_neuron():
    X = _rng(4).normal(size=(200, 3))
    y = 0.7 - 2.0 * X[:, 0] + 0.5 * X[:, 1] + 3.0 * X[:, 2]
    model = LoLiMoTRegressor(n_neurons=1).fit(X, y)
    np.testing.assert_allclose(model.predict(X), y, atol=1e-9)
    loc = model.local_models()
    np.testing.assert_allclose(loc["slope"][0], [-2.0, 0.5, 3.0], atol=1e-9)
    np.testing.assert_allclose(loc["intercept"][0], 0.7, atol=1e-9)


def test_first_split_halves_the_box_along_the_nonlinear_input():
    X = _rng(5).uniform(0.0, 2.0, (600, 2))
    y = np.abs(X[:, 1] - 1.0)  # kink along input 1 at its mid-point
    model = LoLiMoTRegressor(n_neurons=2).fit(X, y)
    assert model.splits_.tolist() == [[0, 1]]
    loc = model.local_models()
    lo, ext = X[:, 1].min(), np.ptp(X[:, 1])
    np.testing.assert_allclose(sorted(loc["centre"][:, 1]), [lo + 0.25 * ext, lo + 0.75 * ext])
    np.testing.assert_allclose(loc["sigma"][:, 0], 0.4 * np.ptp(X[:, 0]))
    np.testing.assert_allclose(loc["sigma"][:, 1], 0.4 * 0.5 * np.ptp(X[:, 1]))


def test_predict_matches_the_equations():
    X, y = _distance4d()
    model = LoLiMoTRegressor(n_neurons=8).fit(X, y)
    Xq = _rng(6).uniform(-0.2, 1.2, (50, 4))  # inside and a little outside the box
    np.testing.assert_allclose(model.predict(Xq), reference_predict(model, Xq), rtol=1e-10,
                               atol=1e-12)


@pytest.mark.parametrize("scale", [1e-3, 7.0, 1e4])
def test_predict_invariant_to_input_scaling(scale):
    X, y = _sum2d()
    factors = np.array([scale, 1.0 / scale])
    a = LoLiMoTRegressor(n_neurons=10).fit(X, y)
    b = LoLiMoTRegressor(n_neurons=10).fit(X * factors, y)
    assert a.splits_.tolist() == b.splits_.tolist()
    np.testing.assert_allclose(b.predict(X * factors), a.predict(X), rtol=1e-9, atol=1e-11)


def test_single_sample_path_equals_batch_path():
    X, y = _distance4d()
    model = LoLiMoTRegressor(n_neurons=10).fit(X, y)
    Xq = _rng(7).uniform(0.0, 1.0, (30, 4))
    batch = model.predict(Xq)
    single = np.array([model.predict_one(x) for x in Xq])
    np.testing.assert_allclose(single, batch, rtol=1e-13, atol=1e-14)


def test_fused_models_equal_their_parts():
    X, y = _distance4d()
    models = [LoLiMoTRegressor(n_neurons=n).fit(X, y * k) for n, k in ((3, 1.0), (7, -2.0),
                                                                         (1, 0.5))]
    fused = FusedLoLiMoT(models)
    Xq = _rng(8).uniform(0.0, 1.0, (20, 4))
    expect = np.column_stack([m.predict(Xq) for m in models])
    np.testing.assert_allclose(fused.predict(Xq), expect, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(fused.predict_one(Xq[3]), expect[3], rtol=1e-12, atol=1e-14)


def test_far_outside_the_box_the_prediction_stays_finite():
    X, y = _distance4d()
    model = LoLiMoTRegressor(n_neurons=10).fit(X, y)
    far = np.array([[60.0, -40.0, 30.0, 50.0]])  # every validity underflows in plain exp
    np.testing.assert_allclose(model.predict(far), reference_predict(model, far), rtol=1e-9)
    assert np.isfinite(model.predict_one(far[0]))


def test_truncated_equals_a_fresh_fit_with_fewer_neurons():
    X, y = _sum2d()
    full = LoLiMoTRegressor(n_neurons=12).fit(X, y)
    fresh = LoLiMoTRegressor(n_neurons=5).fit(X, y)
    cut = full.truncated(5)
    assert cut.n_neurons_ == 5
    np.testing.assert_array_equal(cut.predict(X), fresh.predict(X))
    staged = list(full.staged_predict(X[:10]))
    assert len(staged) == 12
    np.testing.assert_array_equal(staged[4], fresh.predict(X[:10]))


def test_validation_history_is_the_error_of_each_stage():
    X, y = _sum2d()
    Xv, yv = X[:300], y[:300]
    model = LoLiMoTRegressor(n_neurons=8).fit(X[300:], y[300:], X_val=Xv, y_val=yv)
    for m in (1, 4, 8):
        rmse = np.sqrt(np.mean((model.truncated(m).predict(Xv) - yv) ** 2))
        assert model.history_["val_rmse"][m - 1] == pytest.approx(rmse, rel=1e-10)
    # Validation data does not change the growth.
    plain = LoLiMoTRegressor(n_neurons=8).fit(X[300:], y[300:])
    assert plain.splits_.tolist() == model.splits_.tolist()
    assert np.all(np.isnan(plain.history_["val_rmse"]))


def test_json_round_trip_is_exact(tmp_path):
    X, y = _distance4d()
    model = LoLiMoTRegressor(n_neurons=9, k_sigma=1 / 3).fit(X, y)
    path = tmp_path / "m.json"
    model.save(path)
    back = LoLiMoTRegressor.load(path)
    np.testing.assert_array_equal(back.predict(X), model.predict(X))
    assert back.get_params() == model.get_params()
    np.testing.assert_equal(back.history_, model.history_)  # NaN == NaN here
    json.loads(path.read_text(), parse_constant=lambda c: pytest.fail(f"non-JSON {c}"))
    back.save(tmp_path / "again.json")
    assert (tmp_path / "again.json").read_bytes() == path.read_bytes()


def test_constant_input_is_never_split_and_ignored():
    X = _rng(9).uniform(0.0, 1.0, (400, 2))
    X[:, 1] = 3.0
    y = np.sin(3 * X[:, 0])
    model = LoLiMoTRegressor(n_neurons=6).fit(X, y)
    assert set(model.splits_[:, 1].tolist()) == {0}
    Xq = X[:5].copy()
    Xq[:, 1] = 100.0  # the constant input has no influence
    np.testing.assert_allclose(model.predict(Xq), model.predict(X[:5]), rtol=1e-12)


def test_growth_stops_when_no_split_is_admissible():
    X = np.linspace(0.0, 1.0, 8)[:, None]
    model = LoLiMoTRegressor(n_neurons=20, min_samples_leaf=2).fit(X, X[:, 0] ** 2)
    assert model.n_neurons_ < 20
    assert len(model.history_["train_rmse"]) == model.n_neurons_


def test_clone_and_params():
    from sklearn.base import clone

    model = LoLiMoTRegressor(n_neurons=7, k_sigma=0.25)
    copy = clone(model)
    assert copy.get_params() == {"n_neurons": 7, "k_sigma": 0.25, "min_samples_leaf": None,
                                 "ridge": 1e-10}
    copy.set_params(n_neurons=3)
    assert copy.n_neurons == 3 and model.n_neurons == 7


@pytest.mark.parametrize("kwargs, word", [({"n_neurons": 0}, "n_neurons"),
                                          ({"n_neurons": 2.5}, "n_neurons"),
                                          ({"k_sigma": -1.0}, "k_sigma"),
                                          ({"min_samples_leaf": 0}, "min_samples_leaf"),
                                          ({"ridge": float("nan")}, "ridge")])
def test_bad_parameters_name_the_parameter(kwargs, word):
    X, y = _sum2d(50)
    with pytest.raises(ValueError, match=word):
        LoLiMoTRegressor(**kwargs).fit(X, y)


def test_bad_input_gives_a_clear_error():
    from sklearn.exceptions import NotFittedError

    X, y = _sum2d(200)
    with pytest.raises(NotFittedError):
        LoLiMoTRegressor().predict(X)
    with pytest.raises(NotFittedError):
        LoLiMoTRegressor().predict_one(X[0])
    bad = X.copy()
    bad[3, 1] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        LoLiMoTRegressor().fit(bad, y)
    model = LoLiMoTRegressor(n_neurons=3).fit(X, y)
    with pytest.raises(ValueError, match="NaN"):
        model.predict(bad)
    with pytest.raises(ValueError, match="NaN"):
        model.predict_one(bad[3])
    with pytest.raises(ValueError, match="features"):
        model.predict(np.ones((4, 3)))
    with pytest.raises(ValueError, match="shape"):
        model.predict_one(np.ones(3))
    with pytest.raises(ValueError, match="X_val"):
        LoLiMoTRegressor().fit(X, y, X_val=X)
    with pytest.raises(ValueError, match="format"):
        LoLiMoTRegressor.from_dict(json.loads('{"format": "other"}'))


def test_sklearn_estimator_checks():
    """scikit-learn's estimator checks, every one (``check_estimator`` raises naming the first
    that fails). It warns that the estimator does not inherit from its BaseEstimator: by design
    (cablefk.learn.estimator), and this suite is what shows that the protocol is complete."""
    from sklearn.utils.estimator_checks import check_estimator

    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="Estimator LoLiMoTRegressor does not inherit")
        results = check_estimator(LoLiMoTRegressor(n_neurons=4), on_fail="raise",
                                  on_skip=None)
    assert len(results) > 20  # the checks ran (52 in scikit-learn 1.9.1)


def test_scikit_learn_sees_a_regressor_and_clones_it():
    from sklearn.base import clone, is_regressor

    model = LoLiMoTRegressor(n_neurons=3, k_sigma=0.5)
    assert is_regressor(model)
    copy = clone(model)
    assert copy is not model and copy.get_params() == model.get_params()
    assert repr(model) == "LoLiMoTRegressor(k_sigma=0.5, n_neurons=3)"
    with pytest.raises(ValueError, match="Invalid parameter 'width'"):
        model.set_params(width=1.0)
    X, y = _sum2d(300)
    fitted = model.fit(X, y)
    assert fitted.score(X, y) == pytest.approx(
        1 - np.sum((y - fitted.predict(X)) ** 2) / np.sum((y - y.mean()) ** 2))


# A fresh interpreter (~0.6 s): in make test.
@pytest.mark.extended
def test_loading_and_querying_a_model_does_not_import_scikit_learn(tmp_path):
    """scikit-learn costs ~1.4 s to import: a job that only loads a model must not pay it."""
    X, y = _sum2d(300)
    LoLiMoTRegressor(n_neurons=3).fit(X, y).save(tmp_path / "m.json")
    code = ("import sys; from cablefk.learn.lolimot import LoLiMoTRegressor; "
            "import cablefk.learn.fk; "
            f"m = LoLiMoTRegressor.load({str(tmp_path / 'm.json')!r}); "
            "m.predict_one([0.1, 0.2]); m.local_models(); m.truncated(2).to_dict(); "
            "print(sorted(k for k in sys.modules if k.split('.')[0] == 'sklearn'))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"


def test_grid_search_and_pipelines_take_it_like_any_regressor():
    from sklearn.model_selection import GridSearchCV
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import StandardScaler

    X, y = _sum2d(400)
    search = GridSearchCV(LoLiMoTRegressor(), {"n_neurons": [2, 6]}, cv=2).fit(X, y)
    assert search.best_params_ == {"n_neurons": 6}
    pipe = make_pipeline(StandardScaler(), LoLiMoTRegressor(n_neurons=4)).fit(X, y)
    assert pipe.score(X, y) > 0.5
    assert pipe.get_params()["lolimotregressor__n_neurons"] == 4


def test_min_samples_leaf_none_means_inputs_plus_one():
    """``min_samples_leaf=None`` is ``n_features + 1`` (the parameters of one local model):
    on 1-D data whose only split would leave one sample in a half, growth stops there, as
    with an explicit 2; an explicit 1 splits."""
    X, y = np.array([[0.0], [0.1], [0.2], [1.0]]), np.array([0.0, 0.0, 0.0, 5.0])
    default = LoLiMoTRegressor(n_neurons=2).fit(X, y)
    two = LoLiMoTRegressor(n_neurons=2, min_samples_leaf=2).fit(X, y)
    one = LoLiMoTRegressor(n_neurons=2, min_samples_leaf=1).fit(X, y)
    assert (default.n_neurons_, default.stop_reason_) == (two.n_neurons_, two.stop_reason_)
    assert (default.n_neurons_, default.stop_reason_) == (1, "no split")
    assert one.n_neurons_ == 2
    np.testing.assert_array_equal(default.predict(X), two.predict(X))
