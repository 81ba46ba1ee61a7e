"""Contracts of cablefk.learn.lolimot not pinned elsewhere: its refusals and bounds.

- ``truncated(n)`` accepts ``1 .. n_neurons_`` inclusive and refuses 0 and
  ``n_neurons_ + 1``; its ``stop_reason_`` is ``"truncated"`` below the full count and the
  fit's own at it;
- ``fit`` refuses ``y_val`` without ``X_val`` and a ``stop`` rule without validation data;
- ``from_dict`` refuses a node count that does not match the split count;
- ``FusedLoLiMoT`` refuses no models and models with different input counts;
  ``predict_values`` refuses the wrong number of values.
"""

from __future__ import annotations

import numpy as np
import pytest

from cablefk.learn.lolimot import FusedLoLiMoT, LoLiMoTRegressor


def _data(n=200, p=2, seed=0):
    rng = np.random.default_rng(seed)
    X = rng.uniform(0.0, 1.0, (n, p))
    return X, np.sin(3 * X[:, 0]) + X[:, -1] ** 2


@pytest.fixture(scope="module")
def model():
    X, y = _data()
    return LoLiMoTRegressor(n_neurons=4).fit(X, y)


def test_truncated_accepts_one_to_the_grown_count_inclusive(model):
    assert model.n_neurons_ == 4 and model.stop_reason_ == "cap"
    assert model.truncated(1).n_neurons_ == 1
    full = model.truncated(4)
    assert full.n_neurons_ == 4 and full.stop_reason_ == "cap"
    assert model.truncated(3).stop_reason_ == "truncated"
    for bad in (0, 5):
        with pytest.raises(ValueError, match=r"n_neurons: expected 1\.\.4"):
            model.truncated(bad)


def test_fit_refuses_half_a_validation_set_and_a_rule_without_one():
    X, y = _data()
    with pytest.raises(ValueError, match="X_val, y_val: give both or neither"):
        LoLiMoTRegressor(n_neurons=2).fit(X, y, y_val=y)
    with pytest.raises(ValueError, match="stop: a stopping rule needs validation data"):
        LoLiMoTRegressor(n_neurons=2).fit(X, y, stop=lambda history: False)


def test_from_dict_refuses_a_node_count_that_does_not_match_the_splits(model):
    data = model.to_dict()
    data["splits"] = data["splits"][:-1]
    with pytest.raises(ValueError, match="node count does not match the split count"):
        LoLiMoTRegressor.from_dict(data)


def test_fused_models_refuse_none_and_mixed_input_counts(model):
    with pytest.raises(ValueError, match="at least one fitted"):
        FusedLoLiMoT([])
    X3, y3 = _data(p=3)
    other = LoLiMoTRegressor(n_neurons=2).fit(X3, y3)
    with pytest.raises(ValueError, match="same number of inputs"):
        FusedLoLiMoT([model, other])
    fused = FusedLoLiMoT([model])
    with pytest.raises(ValueError, match="expected 2 values, got 3"):
        fused.predict_values([0.1, 0.2, 0.3])
    assert fused.predict_values([0.1, 0.2])[0] == pytest.approx(model.predict_one([0.1, 0.2]))
