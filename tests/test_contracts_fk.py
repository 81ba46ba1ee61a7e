"""Contracts of cablefk.learn.fk not pinned elsewhere.

- ``FKModel.fit`` needs at least ``n_neurons x (inputs + 1)`` samples for the output with
  the most neurons: exactly that many are accepted, one fewer refused (naming the output);
- ``validation_split``: the fraction lies in the open interval (0, 1); at least one sample
  is held out and at least one left to fit; the two index sets are sorted, disjoint and
  cover every sample;
- ``select``: counts by name equal counts in output order; a count above what an output
  grew keeps what it grew; six counts or a refusal;
- ``validation_counts``: the count with the lowest validation RMSE, a tie to the fewer
  neurons, NaN entries ignored.
"""

from __future__ import annotations

import numpy as np
import pytest

from cablefk.learn.fk import OUTPUTS, FKModel, validation_split

from .test_fk import synthetic_dataset


@pytest.mark.parametrize("features, inputs", [("lengths", 4), ("trilateration+lengths", 7)])
def test_fit_needs_neurons_times_parameters_samples_for_the_largest_output(features, inputs):
    robot, L, pose = synthetic_dataset(200)
    counts = [1, 1, 3, 1, 2, 1]  # z has the most
    need = 3 * (inputs + 1)
    FKModel(counts, features, robot).fit(L[:need], pose[:need])
    with pytest.raises(ValueError, match=rf"^n_neurons: 3 neurons of output z have "
                                         rf"{inputs + 1} parameters each and need at least "
                                         rf"{need} training samples, got {need - 1}"):
        FKModel(counts, features, robot).fit(L[:need - 1], pose[:need - 1])


def test_validation_split_bounds_and_partition():
    rng = np.random.default_rng(0)
    for bad in (0.0, 1.0, -0.1):
        with pytest.raises(ValueError, match="validation_fraction: expected a number in"):
            validation_split(10, bad, rng)
    with pytest.raises(ValueError, match="leaves none to fit"):
        validation_split(2, 0.9, rng)  # rounds to 2 held out of 2
    fit, val = validation_split(10, 0.01, np.random.default_rng(3))
    assert len(val) == 1 and len(fit) == 9  # 0.1 rounds to 0: still one held out
    fit, val = validation_split(20, 0.25, np.random.default_rng(3))
    assert len(val) == 5
    assert np.all(np.diff(fit) > 0) and np.all(np.diff(val) > 0)
    assert sorted(np.r_[fit, val].tolist()) == list(range(20))


@pytest.fixture(scope="module")
def grown():
    robot, L, pose = synthetic_dataset(300)
    return FKModel([2, 3, 4, 2, 3, 4], "lengths", robot).fit(L, pose), L


def test_select_by_name_equals_in_order_and_clips_to_what_grew(grown):
    model, L = grown
    by_list = model.select([1, 2, 9, 1, 2, 3])
    by_name = model.select(dict(zip(OUTPUTS, [1, 2, 9, 1, 2, 3], strict=True)))
    assert list(by_list.neurons.values()) == [1, 2, 4, 1, 2, 3]  # z grew 4 of the 9 asked
    assert by_name.neurons == by_list.neurons
    np.testing.assert_array_equal(by_name.predict(L[:5]), by_list.predict(L[:5]))
    np.testing.assert_array_equal(by_list.predict(L[:5])[:, 2], model.predict(L[:5])[:, 2])
    with pytest.raises(ValueError, match="counts: expected six neuron counts"):
        model.select([1, 2, 3])


def test_validation_counts_take_the_lowest_and_ties_go_to_fewer_neurons(grown):
    model, _ = grown
    curves = [[3.0, 1.0], [2.0, 1.0, 1.0], [np.nan, 5.0, 4.0, 4.0], [1.0, 1.0],
              [0.5, 0.7, 0.2], [9.0, 8.0, 7.0, 8.0]]
    saved = [m.history_["val_rmse"] for m in model.models]
    try:
        for m, curve in zip(model.models, curves, strict=True):
            m.history_["val_rmse"] = curve
        assert model.validation_counts() == [2, 2, 3, 1, 3, 3]
    finally:
        for m, curve in zip(model.models, saved, strict=True):
            m.history_["val_rmse"] = curve
