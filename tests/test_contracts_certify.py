"""Contracts of cablefk.physics.certify's wrappers not pinned elsewhere.

- the top-level ``certify(robot, lengths, params)`` certifies with *those* params, also after
  a call with other params on the same robot (its cache of certifiers is keyed by them);
- ``certify(..., spread=False)`` leaves ``unique_position`` None and ``position_spread``
  NaN;
- ``certify_batch`` passes ``params`` on to its certifier, cuts the rows into chunks of
  ``chunk`` and calls ``progress(done, total)`` after each;
- a certificate's ``gap`` is ``upper_bound - lower_bound``.

The params are told apart by ``rank_tol``: a rank tolerance of 1e-300 calls any numerically
rank-one optimum of the paper robot's root relaxation "more than one rotation" (tied), the
default calls it certified.
"""

from __future__ import annotations

import numpy as np
import pytest

from cablefk.physics import certify as cm

from .conftest import paper_robot
from .test_certify import random_lengths

STRICT = cm.CertifyParams(rank_tol=1e-300)


def _lengths(seeds=(1,)):
    robot = paper_robot()
    return robot, np.array([random_lengths(robot, np.random.default_rng(s), 0.0, 5.0)
                            for s in seeds])


def test_top_level_certify_uses_the_params_it_is_given_each_call():
    robot, L = _lengths()
    assert cm.certify(robot, L[0], spread=False).status == "certified"
    assert cm.certify(robot, L[0], STRICT, spread=False).status == "tied"
    assert cm.certify(robot, L[0], cm.CertifyParams(), spread=False).status == "certified"


def test_top_level_certify_without_spread_leaves_the_position_unasked():
    robot, L = _lengths()
    bare = cm.certify(robot, L[0], spread=False)
    assert bare.unique_position is None and np.isnan(bare.position_spread)
    full = cm.certify(robot, L[0])
    assert full.unique_position is True and 0.0 <= full.position_spread <= 1e-4
    assert bare.gap == bare.upper_bound - bare.lower_bound
    assert bare.upper_bound == bare.pose[2]


def test_certify_batch_passes_params_chunks_and_reports_progress():
    robot, L = _lengths((1, 2, 3))
    calls = []
    out = cm.certify_batch(robot, L, params=STRICT, chunk=2,
                           progress=lambda done, total: calls.append((done, total)))
    assert [c.status for c in out] == ["tied"] * 3
    assert calls == [(2, 3), (3, 3)]
    default = cm.certify_batch(robot, L)
    assert [c.status for c in default] == ["certified"] * 3


def test_certify_batch_refuses_bad_lengths_naming_them():
    robot, L = _lengths()
    with pytest.raises(ValueError, match="lengths"):
        cm.certify_batch(robot, np.c_[L, L])
    with pytest.raises(ValueError, match="lengths"):
        cm.certify_batch(robot, -L)
