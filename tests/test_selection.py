"""Neuron selection: the stopping rule, the paper's rule, the query budget, no test data."""

from __future__ import annotations

import numpy as np
import pytest

from cablefk.learn.fk import OUTPUTS, FKModel, select_by_rule, train_models, validation_split
from cablefk.learn.lolimot import LoLiMoTRegressor
from cablefk.learn.selection import StoppingRule, paper_rule_count, trim_to_budget

from .test_fk import synthetic_dataset


def _piecewise_linear(k: int, n: int = 6000, noise: float = 0.02, seed: int = 0):
    """A zig-zag of ``k`` linear pieces on [0, 1] (breaks at i / k) plus Gaussian noise."""
    rng = np.random.default_rng(seed)
    u = rng.uniform(0.0, 1.0, n)
    slopes = 3.0 * np.where(np.arange(k) % 2 == 0, 1.0, -1.0)
    idx = np.minimum((u * k).astype(int), k - 1)
    base = np.concatenate([[0.0], np.cumsum(slopes / k)])
    y = base[idx] + slopes[idx] * (u - idx / k) + rng.normal(0.0, noise, n)
    return u[:, None], y


@pytest.mark.parametrize("k", [2, 4, 8])
def test_piecewise_linear_function_of_k_pieces_gets_about_k_neurons(k):
    X, y = _piecewise_linear(k)
    rule = StoppingRule(window=5, min_rel_gain=0.01)
    # Narrow validities (k_sigma 0.1): the kinks are sharp, so k LLMs can fit k pieces.
    model = LoLiMoTRegressor(n_neurons=60, k_sigma=0.1).fit(X[:4000], y[:4000], X[4000:],
                                                             y[4000:], stop=rule.done)
    assert model.stop_reason_ == "rule"
    assert model.n_neurons_ < 20  # stopped near the answer, far below the cap of 60
    assert k <= rule.choice(model.history_["val_rmse"]) <= k + 1
    # The rule's count fits to the noise level.
    assert model.history_["val_rmse"][rule.choice(model.history_["val_rmse"]) - 1] < 0.03


def test_cap_binding_is_flagged():
    X, y = _piecewise_linear(8)
    rule = StoppingRule(window=5, min_rel_gain=0.01)
    capped = LoLiMoTRegressor(n_neurons=4, k_sigma=0.1).fit(X[:4000], y[:4000], X[4000:],
                                                            y[4000:], stop=rule.done)
    assert capped.n_neurons_ == 4 and capped.stop_reason_ == "cap"
    full = FKModel(4, "lengths").fit(*_fk_data(), rule=rule)
    _, records = select_by_rule(full, rule, None, "v")
    assert all(r["cap_binds"] == (r["stop_reason"] == "cap") for r in records.values())
    assert any(r["cap_binds"] for r in records.values())  # 4 neurons cannot fit this map
    plain = LoLiMoTRegressor(n_neurons=4).fit(X, y)
    assert plain.stop_reason_ == "cap"
    assert plain.truncated(2).stop_reason_ == "truncated"


def _fk_data():
    _, L, pose = synthetic_dataset(1200)
    return L[:900], pose[:900], L[900:], pose[900:]


def test_rule_on_curves():
    rule = StoppingRule(window=3, min_rel_gain=0.1)
    assert not rule.done([1.0, 0.5, 0.4])  # too short to judge
    assert not rule.done([1.0, 0.5, 0.4, 0.3])  # 0.3 vs 1.0: still falling
    assert rule.done([1.0, 0.5, 0.5, 0.49, 0.48])  # 0.48 vs 0.5: < 10 % over 3 neurons
    assert rule.choice([1.0, 0.5, 0.46, 0.45]) == 3  # within 10 % of the minimum 0.45
    with pytest.raises(ValueError, match="stop_window"):
        StoppingRule(0, 0.1)
    with pytest.raises(ValueError, match="stop_min_rel_gain"):
        StoppingRule(3, 1.5)
    with pytest.raises(ValueError, match="val_rmse"):
        rule.choice([float("nan")])
    with pytest.raises(ValueError, match="stop_window"):
        StoppingRule.from_config({"stop_min_rel_gain": 0.1})


def test_paper_rule_wants_low_and_close_errors():
    train = [1.0, 0.5, 0.2, 0.1]
    val = [1.0, 0.52, 0.45, 0.44]  # the last is lowest but far from its train error
    assert paper_rule_count(train, val) == 2  # 0.52 + 0.02 < 0.45 + 0.25 < 0.44 + 0.34
    with pytest.raises(ValueError, match="equal lengths"):
        paper_rule_count(train, val[:3])


def test_budget_drops_the_cheapest_neurons_first():
    flat = [3.0, 2.0, 1.0, 1.0, 1.0]  # the last two neurons buy nothing
    steep = [3.0, 2.0, 1.5, 1.0, 0.5]
    assert trim_to_budget([flat, steep], [5, 5], None) == [5, 5]
    assert trim_to_budget([flat, steep], [5, 5], 8) == [3, 5]
    assert sum(trim_to_budget([flat, steep], [5, 5], 4)) == 4
    with pytest.raises(ValueError, match="query_neuron_budget"):
        trim_to_budget([flat, steep], [5, 5], 1)
    with pytest.raises(ValueError, match="counts"):
        trim_to_budget([flat], [9], 4)


@pytest.mark.slow  # > 1 s
def test_selection_reads_only_the_held_out_share_of_the_training_split():
    robot, L, pose = synthetic_dataset(1200)
    settings_ = {"k_sigma": 0.4, "validation_fraction": 0.25, "max_neurons": 30,
                 "stop_window": 3, "stop_min_rel_gain": 0.01, "query_neuron_budget": None,
                 "paper_neurons": dict.fromkeys(OUTPUTS, 2),
                 "improved_features": "trilateration", "improved_max_neurons": 30}
    out = train_models(L, pose, robot, settings_, np.random.default_rng(4))
    _, val = validation_split(len(L), 0.25, np.random.default_rng(4))
    for name in ("validation", "improved"):
        rmse = np.sqrt(np.mean((out[name].predict(L[val]) - pose[val]) ** 2, axis=0))
        rec = out["selection"][name]
        np.testing.assert_allclose(rmse, [rec[o]["val_rmse_chosen"] for o in OUTPUTS],
                                   rtol=1e-9, atol=1e-15)
    # A stopping rule without held-out data is refused.
    with pytest.raises(ValueError, match="validation data"):
        LoLiMoTRegressor(n_neurons=3).fit(L, pose[:, 0], stop=StoppingRule(2, 0.1).done)
