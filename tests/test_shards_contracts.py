"""Contracts of :mod:`cablefk.data.shards` that mutation testing showed untested (issue 24,
round 4): the bounds of ``dataset.reach_far_m`` and ``dataset.reach_max_share`` with their
messages, ``DatasetParams.from_config`` on unknown or missing keys alone, ``check_shards`` on
an empty set and on shards that hold no sweep, and ``settle_sweeps`` settling with the
``sim`` it is given, continuing within a sweep."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd
import pytest

from cablefk.data import dataset, shards
from cablefk.data.sweeps import SweepParams, sweep_lengths
from cablefk.physics.sim import Settler, SimParams

from .conftest import paper_robot
from .test_shards import DIGEST, in_memory

FIX = "delete it and rerun the workflow"


def _params(**kw: Any) -> shards.DatasetParams:
    return shards.DatasetParams(shards=1, n_train=1, n_test=1, **kw)


# ------------------------------------------------------------------ DatasetParams
@pytest.mark.parametrize("far", [1e-9, 0.05, 2, 1e6])
def test_reach_far_accepts_any_positive_finite_number(far: float) -> None:
    assert _params(reach_far_m=far).reach_far_m == far


@pytest.mark.parametrize("far", [0, 0.0, -0.01, math.inf, math.nan, True, "0.05", None])
def test_reach_far_refuses_what_is_not_a_positive_finite_number_naming_it(far: Any) -> None:
    with pytest.raises(ValueError) as err:
        _params(reach_far_m=far)
    assert str(err.value) == f"dataset.reach_far_m: must be a positive number (m), got {far!r}"


@pytest.mark.parametrize("share", [0, 0.0, 0.5, 1, 1.0])
def test_reach_share_accepts_the_closed_unit_interval(share: float) -> None:
    assert _params(reach_max_share=share).reach_max_share == share


@pytest.mark.parametrize("share", [-0.01, 1.0001, 1.5, 2, math.nan, True, "0.1", None])
def test_reach_share_refuses_what_is_not_a_fraction_naming_it(share: Any) -> None:
    with pytest.raises(ValueError) as err:
        _params(reach_max_share=share)
    assert str(err.value) == (f"dataset.reach_max_share: must be a fraction in [0, 1], got "
                              f"{share!r}")


@pytest.mark.parametrize("section, message", [
    ({"shards": 1, "n_train": 1, "n_test": 1, "shard": 2},
     "dataset: unknown keys ['shard'], missing keys []"),
    ({"shards": 1, "n_train": 1},
     "dataset: unknown keys [], missing keys ['n_test']"),
    ({"shards": 1, "n_train": 1, "ntest": 1},
     "dataset: unknown keys ['ntest'], missing keys ['n_test']"),
])
def test_from_config_names_an_unknown_or_a_missing_key_even_alone(section: dict,
                                                                  message: str) -> None:
    with pytest.raises(ValueError) as err:
        shards.DatasetParams.from_config(section)
    assert str(err.value) == message


# ------------------------------------------------------------------ assign_split
def test_too_few_kept_samples_are_refused_with_the_counts_and_the_fixes() -> None:
    frame = pd.DataFrame({c: np.zeros(6) for c in dataset.columns(4)})
    frame["converged"] = np.arange(6) < 4
    frame["status"], frame["split"] = "ok", ""
    with pytest.raises(ValueError) as err:
        shards.assign_split(frame, shards.DatasetParams(shards=1, n_train=3, n_test=2), seed=1,
                            angle_limit_deg=45.0)
    assert str(err.value) == (
        "dataset: only 4 kept samples (converged, angles within 45.0 deg) but dataset.n_train "
        "+ dataset.n_test = 5; widen the sweeps bounds, refine sweeps.spacing, or lower the "
        "split sizes")


@pytest.mark.parametrize("dropped", [[0, 1, 2, 3, 4], [5, 6, 7, 8, 9], [0, 2, 4, 6, 8], [9]])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_split_draws_train_and_test_from_the_kept_rows_only(dropped: list[int],
                                                               seed: int) -> None:
    """Wherever the rows that are not kept sit, they are exactly the ``dropped`` rows; train
    and test are ``n_train`` and ``n_test`` of the kept rows, the rest of them ``spare``."""
    frame = pd.DataFrame({c: np.zeros(10) for c in dataset.columns(4)})
    frame[[f"l{i}" for i in range(1, 5)]] = 0.5
    frame["converged"] = ~np.isin(np.arange(10), dropped)
    frame["status"], frame["split"] = "ok", ""
    out = shards.assign_split(frame, shards.DatasetParams(shards=1, n_train=3, n_test=1),
                              seed=seed, angle_limit_deg=45.0)
    split = out["split"].to_numpy()
    assert sorted(np.flatnonzero(split == "dropped")) == dropped
    kept = ~np.isin(np.arange(10), dropped)
    assert (split[kept] != "dropped").all()
    assert ((split == "train").sum(), (split == "test").sum()) == (3, 1)
    assert (split == "spare").sum() == kept.sum() - 4


# ------------------------------------------------------------------ check_shards
@pytest.mark.parametrize("n_sweeps", [1, 3])
def test_no_shards_at_all_are_refused_naming_every_missing_sweep(n_sweeps: int) -> None:
    """Every sweep must be held by one shard: an empty set holds none of them."""
    with pytest.raises(ValueError) as err:
        shards.check_shards([], DIGEST, n_sweeps, 2)
    assert str(err.value) == (f"shards: sweeps missing {list(range(n_sweeps))}, repeated []; "
                              f"{FIX}")


@pytest.mark.parametrize("n_sweeps, count", [(1, 2), (2, 3), (3, 7)])
def test_shards_that_hold_no_sweep_are_accepted_when_the_rest_hold_every_sweep(
        n_sweeps: int, count: int) -> None:
    """More shards than sweeps: ``shard_sweeps`` gives the last shards no sweep, and such a
    set holds every sweep once."""
    parts = in_memory(n_sweeps, count)
    assert any(not rec.sweeps for _, _, rec in parts)
    shards.check_shards(parts, DIGEST, n_sweeps, 2)


# ------------------------------------------------------------------ settle_sweeps
@pytest.fixture(scope="module")
def tiny_sweep() -> tuple[Any, SweepParams, SimParams, pd.DataFrame]:
    """One line of 5 points 5 mm apart (close enough for each sample to start from the
    previous rest), settled without the Newton refinement (not the default sim), so that
    where a sample starts shows in where it stops."""
    robot = paper_robot()
    sweeps = SweepParams(x=(0.0, 0.0), y=(-0.01, 0.01), z=(0.05, 0.05),
                         spacing=(0.05, 0.005, 0.05))
    sim = SimParams(refine=False)
    return robot, sweeps, sim, shards.settle_sweeps(robot, sweeps, sim, [0])


def test_settle_sweeps_settles_with_the_given_sim_continuing_within_the_sweep(
        tiny_sweep: tuple[Any, SweepParams, SimParams, pd.DataFrame]) -> None:
    """Each row is the sample of :meth:`Settler.settle_many` with the ``sim`` passed, each
    sample starting from the previous one's rest (continuation within a sweep)."""
    robot, sweeps, sim, frame = tiny_sweep
    lengths, _, _ = sweep_lengths(robot, sweeps, [0])
    res = Settler(robot, sim).settle_many(lengths, continuation=True)
    assert len(frame) == len(lengths) == 5
    np.testing.assert_array_equal(frame[list(dataset.POSE_COLUMNS)].to_numpy(), res.pose)
    np.testing.assert_array_equal(frame[[f"tension{i + 1}" for i in range(robot.n_cables)]]
                                  .to_numpy(), res.tension)
    np.testing.assert_array_equal(frame["steps"], res.steps)
    # the contract is observable here: fresh starts take other step counts
    fresh = Settler(robot, sim).settle_many(lengths, continuation=False)
    assert not np.array_equal(fresh.steps, res.steps)
