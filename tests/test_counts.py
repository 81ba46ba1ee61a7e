"""Counts of the parameter classes (starts, iterations, steps, node budgets, shard counts):
positive integers, Python's or NumPy's; a bool, a decimal point or NaN is refused naming the
field and the value, never rounded by ``int()``."""

from __future__ import annotations

import numpy as np
import pytest

from cablefk.data.shards import DatasetParams
from cablefk.model.counts import is_count
from cablefk.physics.certify import CertifyParams
from cablefk.physics.sim import SimParams
from cablefk.physics.statics import StaticsParams
from cablefk.physics.uniqueness import UniquenessSettings

BAD = [0, -1, 1.5, 2.0, float("nan"), True, np.bool_(True), "3", None]


@pytest.mark.parametrize("value", [1, 7, np.int64(3), np.uint8(2)])
def test_a_positive_integer_is_a_count(value):
    assert is_count(value, 1)


@pytest.mark.parametrize("value", BAD)
def test_anything_else_is_not_a_count(value):
    assert not is_count(value, 1)


@pytest.mark.parametrize("cls, section, name", [
    (StaticsParams, "statics", "starts"), (StaticsParams, "statics", "maxiter"),
    (StaticsParams, "statics", "batch_size"), (SimParams, "sim", "check_every"),
    (SimParams, "sim", "max_steps"), (CertifyParams, "certify", "max_nodes")])
@pytest.mark.parametrize("value", [1.5, True, 0])
def test_each_count_refuses_what_is_not_a_positive_integer(cls, section, name, value):
    with pytest.raises(ValueError) as err:
        cls(**{name: value})
    assert str(err.value) == f"{section}.{name}: must be a positive integer, got {value!r}"


def test_numpy_integers_are_accepted_as_counts():
    assert StaticsParams(starts=np.int64(4)).starts == 4
    assert DatasetParams(shards=np.int32(2), n_train=1, n_test=1).shards == 2


@pytest.mark.parametrize("kwargs", [{"starts": 2.5}, {"starts": True}, {"starts": 0},
                                    {"releases": 1.5}, {"releases": -1}, {"releases": False}])
def test_the_uniqueness_study_counts_refuse_what_is_not_a_count(kwargs):
    with pytest.raises(ValueError, match="uniqueness.starts must be an integer >= 1"):
        UniquenessSettings(**kwargs)


def test_the_uniqueness_study_counts_accept_their_bounds():
    s = UniquenessSettings(starts=np.int64(1), releases=0)
    assert (s.starts, s.releases) == (1, 0)
