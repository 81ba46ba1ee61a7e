"""LoLiMoT growth follows Nelles's algorithm: which leaf is split, and how.

Written against planted bugs (docs/mutation.md): the worst leaf chosen by the
membership-weighted instead of the validity-weighted error, the split kept by something
other than the lowest global error, local estimation without the validity weights.
Everything is checked through the public API (``local_models``, ``truncated``, ``splits_``),
so the tests hold whatever the growth loop's private helpers look like.
"""

from __future__ import annotations

import numpy as np
import pytest

from cablefk.learn.lolimot import LoLiMoTRegressor


def validities(model: LoLiMoTRegressor, X: np.ndarray) -> np.ndarray:
    """``(N, M)`` normalised validities phi_i(x_j) of the active LLMs (eqs. 9-11)."""
    loc = model.local_models()
    with np.errstate(invalid="ignore"):
        z = np.where(np.isfinite(loc["sigma"])[None],
                     (X[:, None, :] - loc["centre"][None]) / loc["sigma"][None], 0.0)
    log_mu = -0.5 * np.sum(z**2, axis=2)
    mu = np.exp(log_mu - log_mu.max(axis=1, keepdims=True))
    return mu / mu.sum(axis=1, keepdims=True)


def local_losses(model: LoLiMoTRegressor, X: np.ndarray, y: np.ndarray) -> np.ndarray:
    """``(M,)`` the validity-weighted squared error ``I_i = sum_j phi_i(x_j) e_j^2``."""
    err2 = (y - model.predict(X)) ** 2
    return validities(model, X).T @ err2


def problem(seed: int = 11, n: int = 500):
    """A 2-D function whose error is uneven across the box (a bump near one corner)."""
    X = np.random.default_rng(seed).uniform(0.0, 1.0, (n, 2))
    y = np.exp(-((X[:, 0] - 0.85) ** 2 + (X[:, 1] - 0.2) ** 2) / 0.02) + 0.3 * X[:, 1] ** 2
    return X, y


@pytest.mark.parametrize("seed", [11, 12, 13])
def test_the_split_leaf_has_the_largest_validity_weighted_error(seed):
    X, y = problem(seed)
    model = LoLiMoTRegressor(n_neurons=10, min_samples_leaf=3).fit(X, y)
    assert model.n_neurons_ == 10
    for k in range(1, model.n_neurons_):
        stage = model.truncated(k)
        split_node = int(model.splits_[k - 1, 0])
        loss = local_losses(stage, X, y)
        worst = stage.leaves()[int(np.argmax(loss))]
        assert split_node == worst, f"after {k} neurons"


def test_growth_does_not_depend_on_the_order_of_the_inputs():
    """Swapping the inputs swaps the split inputs and changes nothing else."""
    X, y = problem(11)
    model = LoLiMoTRegressor(n_neurons=6, min_samples_leaf=3).fit(X, y)
    rmse = model.history_["train_rmse"]
    assert np.all(np.diff(rmse) < 0)
    mirrored = LoLiMoTRegressor(n_neurons=6, min_samples_leaf=3).fit(X[:, ::-1], y)
    np.testing.assert_array_equal(mirrored.splits_[:, 0], model.splits_[:, 0])
    np.testing.assert_array_equal(mirrored.splits_[:, 1], 1 - model.splits_[:, 1])
    np.testing.assert_allclose(mirrored.history_["train_rmse"], rmse, rtol=1e-9)


def test_split_sequence_of_a_fixed_problem():
    """On a step along input 0 the first split is at the step, the next ones beside it."""
    X = np.random.default_rng(3).uniform(0.0, 1.0, (800, 2))
    y = np.where(X[:, 0] < 0.5, 0.0, 1.0) + 0.05 * X[:, 1]
    model = LoLiMoTRegressor(n_neurons=3, min_samples_leaf=3).fit(X, y)
    assert model.splits_[0].tolist() == [0, 0]
    # Both halves touch the step, equally: the next split halves one of them along input 0.
    assert model.splits_[1, 1] == 0 and model.splits_[1, 0] in (1, 2)
    lo, hi = model.node_lo_, model.node_hi_
    np.testing.assert_allclose(lo[1], [0.0, 0.0]) and np.testing.assert_allclose(hi[1], [0.5, 1])
    np.testing.assert_allclose(lo[2], [0.5, 0.0]) and np.testing.assert_allclose(hi[2], [1, 1])


def test_local_models_are_validity_weighted_least_squares():
    """Each LLM minimises sum_j phi_i(x_j) (y_j - y_i(x_j))^2 (local estimation)."""
    X, y = problem(12)
    model = LoLiMoTRegressor(n_neurons=4, min_samples_leaf=3, ridge=0.0).fit(X, y)
    loc = model.local_models()
    # Nelles's local estimation uses the validities at the time the LLM was made; the last
    # two LLMs were fitted with the final validities, so they must be the weighted fits.
    phi = validities(model, X)
    A = np.c_[np.ones(len(X)), X]
    for i in (-2, -1):
        w = phi[:, i]
        theta = np.linalg.lstsq(A * np.sqrt(w)[:, None], y * np.sqrt(w), rcond=None)[0]
        np.testing.assert_allclose([loc["intercept"][i], *loc["slope"][i]], theta,
                                   rtol=1e-7, atol=1e-9)


def test_a_halving_with_too_few_samples_on_either_side_is_not_admissible():
    """Two samples above the middle of input 0: with min_samples_leaf=3 only input 1 splits."""
    rng = np.random.default_rng(8)
    X = np.c_[np.r_[rng.uniform(0.0, 0.4, 200), 1.0, 0.9], rng.uniform(0.0, 1.0, 202)]
    y = X[:, 0] ** 2
    model = LoLiMoTRegressor(n_neurons=2, min_samples_leaf=3).fit(X, y)
    assert model.splits_.tolist() == [[0, 1]]
    assert LoLiMoTRegressor(n_neurons=2, min_samples_leaf=2).fit(X, y).splits_.tolist() == [
        [0, 0]]


def trial_sse(model: LoLiMoTRegressor, X: np.ndarray, y: np.ndarray, leaf: int,
              dim: int) -> float:
    """Training SSE after halving ``leaf`` along ``dim`` (eqs. 7-11, Nelles's local estimation).

    Written from the documented algorithm, on the public fitted state: the other LLMs keep
    their parameters; the two new ones are validity-weighted least-squares fits.
    """
    U = (X - model.input_offset_) / model.input_scale_
    k = model.k_sigma

    def mu(lo, hi):
        width = k * (hi - lo)
        inv = np.divide(1.0, width, out=np.zeros_like(width), where=width > 0)
        return np.exp(-0.5 * np.sum(((U - 0.5 * (lo + hi)) * inv) ** 2, axis=1))

    def llm(coef, lo, hi):
        return coef[0] + (U - 0.5 * (lo + hi)) @ coef[1:]

    leaves = [i for i in model.leaves() if i != leaf]
    lo, hi = model.node_lo_[leaf], model.node_hi_[leaf]
    mid = 0.5 * (lo[dim] + hi[dim])
    lo_b, hi_a = lo.copy(), hi.copy()
    hi_a[dim], lo_b[dim] = mid, mid
    kids = [(lo, hi_a), (lo_b, hi)]
    mus = [mu(model.node_lo_[i], model.node_hi_[i]) for i in leaves] + [mu(a, b) for a, b in kids]
    den = np.sum(mus, axis=0)
    num = sum(m * llm(model.node_coef_[i], model.node_lo_[i], model.node_hi_[i])
              for m, i in zip(mus, leaves, strict=False))
    A = np.c_[np.ones(len(U)), U]
    for m in mus[-2:]:
        w = m / den
        theta = np.linalg.solve((A * w[:, None]).T @ A, (A * w[:, None]).T @ y)
        num = num + m * (A @ theta)
    return float(np.sum((y - num / den) ** 2))


@pytest.mark.parametrize("seed", [11, 13])
def test_the_kept_halving_lowers_the_global_error_most(seed):
    X, y = problem(seed)
    model = LoLiMoTRegressor(n_neurons=6, min_samples_leaf=3, ridge=0.0).fit(X, y)
    for k in range(1, model.n_neurons_):
        stage = model.truncated(k)
        leaf, dim = (int(v) for v in model.splits_[k - 1])
        sse = [trial_sse(stage, X, y, leaf, d) for d in range(X.shape[1])]
        assert int(np.argmin(sse)) == dim, f"split {k}: {sse}"
        # ... and that SSE is the one recorded after the split.
        assert model.history_["train_rmse"][k] == pytest.approx(np.sqrt(sse[dim] / len(y)),
                                                               rel=1e-6)


def test_tied_leaf_losses_go_to_the_lower_index_whatever_the_noise():
    """Mirror-image leaves of symmetric data tie; noise far below the margin cannot reorder them."""
    from cablefk.learn.lolimot import TIE_RTOL, _order_with_ties

    assert _order_with_ties({0: 1.0, 3: 5.0, 7: 5.0 * (1 + 1e-12), 2: 0.5}) == [3, 7, 0, 2]
    assert _order_with_ties({0: 1.0, 3: 5.0 * (1 + 1e-12), 7: 5.0, 2: 0.5}) == [3, 7, 0, 2]
    # A real difference (above the margin) still decides.
    assert _order_with_ties({3: 5.0, 7: 5.0 * (1 + 100 * TIE_RTOL)}) == [7, 3]


def test_stop_reasons_no_split_and_rule_at_the_cap():
    """``stop_reason_``: "no split" when no leaf has an admissible halving; "rule" when the
    rule is satisfied with the last neuron the cap allows (growth ended by both)."""
    X, y = problem()
    stuck = LoLiMoTRegressor(n_neurons=5, min_samples_leaf=len(X)).fit(X, y)
    assert stuck.stop_reason_ == "no split" and stuck.n_neurons_ == 1
    from cablefk.learn.selection import StoppingRule

    rule = StoppingRule(window=1, min_rel_gain=0.99)  # satisfied by any two-point curve
    Xv, yv = problem(seed=5, n=200)
    at_cap = LoLiMoTRegressor(n_neurons=2).fit(X, y, Xv, yv, stop=rule.done)
    assert at_cap.n_neurons_ == 2 and at_cap.stop_reason_ == "rule"
    assert LoLiMoTRegressor(n_neurons=2).fit(X, y, Xv, yv).stop_reason_ == "cap"


def test_a_sample_on_the_midpoint_counts_in_the_upper_half():
    """Grid data: the sample at 0.5 lies on the midpoint of [0, 1] and belongs to the upper
    half, so with two extra samples up there the halves hold 5 and 8 samples: admissible for
    min_samples_leaf=5, not for 6 (had the midpoint sample gone down, 6 and 7 would be)."""
    x = np.r_[np.linspace(0.0, 1.0, 11), 0.75, 0.85]
    X = np.c_[x, np.zeros_like(x)]
    y = (x - 0.3) ** 2
    for leaf, splits in ((5, 2), (6, 1)):
        model = LoLiMoTRegressor(n_neurons=2, min_samples_leaf=leaf).fit(X, y)
        assert model.n_neurons_ == splits
    assert LoLiMoTRegressor(n_neurons=2, min_samples_leaf=6).fit(X, y).stop_reason_ == \
        "no split"


def test_tied_split_errors_keep_the_first_input():
    """Data symmetric in its two inputs: halving either gives the same error (up to rounding);
    the first input wins, however the rounding falls."""
    g = np.linspace(0.0, 1.0, 21)
    X = np.array([(a, b) for a in g for b in g])
    y = np.exp(-((X[:, 0] - 0.7) ** 2 + (X[:, 1] - 0.7) ** 2) / 0.05)
    for noise in (0.0, 1e-13, -1e-13):
        model = LoLiMoTRegressor(n_neurons=2).fit(X, y + noise * X[:, 1])
        assert model.splits_.tolist() == [[0, 0]]
        model = LoLiMoTRegressor(n_neurons=2).fit(X[:, ::-1], y + noise * X[:, 0])
        assert model.splits_.tolist() == [[0, 0]]
