"""Contracts of the uniqueness study (cablefk.physics.uniqueness), from its docstrings.

Ties are judged on **height**: a second minimum ties with the lowest when it lies within
``StaticsParams.minima_height_tol`` of it in height (``study_length_set``: "Minima tied in
height with the lowest"; ``_releases``: "within the statics height tolerance"), whatever the
pose tolerance ``minima_tol`` that makes two minima one. Checked on the uneven robot's
length set with two all-taut minima 2.66 mm apart in height (tests/test_statics_minima.py).
"""

from __future__ import annotations

import numpy as np
import pytest

from cablefk.physics import statics, uniqueness

from .conftest import uneven_robot
from .test_statics_minima import GAP, LENGTHS

SETTINGS = uniqueness.UniquenessSettings(starts=24, releases=0)


def _row(**params) -> dict:
    p = statics.StaticsParams(start_angle=np.pi, **params)
    return uniqueness.study_length_set(uneven_robot(), LENGTHS, np.random.SeedSequence(3),
                                       SETTINGS, p, settler=None)


@pytest.fixture(scope="module")
def reference() -> statics.EquilibriumResult:
    """The multi-start the study runs (same seed stream), for the counts per minimum."""
    start_seed, _ = np.random.SeedSequence(3).spawn(2)
    return statics.lowest_equilibrium(
        uneven_robot(), LENGTHS, starts=SETTINGS.starts, seed=np.random.default_rng(start_seed),
        params=statics.StaticsParams(start_angle=np.pi, minima_tol=5e-3))


@pytest.mark.parametrize("minima_tol", [1e-4, 5e-3])
def test_a_minimum_higher_than_the_height_tolerance_is_not_tied(reference, minima_tol):
    """Pose tolerance below and above the 2.66 mm height gap: neither makes it a tie."""
    assert reference.n_local_minima == 2 and min(reference.minima_counts) >= 1
    row = _row(minima_tol=minima_tol)
    assert row["n_local_minima"] == 2
    assert row["height_gap_m"] == pytest.approx(GAP, abs=1e-4)
    assert row["n_tied_lowest"] == 1
    share = reference.minima_counts[0] / reference.n_converged
    assert 0 < share < 1
    assert row["basin_share_lowest"] == pytest.approx(share)
    assert row["lowest_position_unique"]


def test_a_minimum_within_the_height_tolerance_is_tied():
    """Height tolerance above the gap, pose tolerance far below it: a tie, both basins count."""
    row = _row(minima_tol=1e-5, minima_height_tol=5e-3)
    assert row["n_local_minima"] == 2
    assert row["n_tied_lowest"] == 2
    assert row["basin_share_lowest"] == pytest.approx(1.0)
    # The tied minima have different COMs: the position is not unique.
    assert not row["lowest_position_unique"]


def test_a_rest_at_the_higher_minimum_is_at_another_minimum_not_at_the_lowest(reference):
    """``_releases``: a rest is at the lowest when it is at a minimum *tied with* the lowest;
    at the higher minimum (2.66 mm above, not tied) it is 'at another minimum'."""
    from .test_workspace import _FixedSettler

    robot = uneven_robot()
    higher = reference.minima[1]
    tied = np.array([True, False])
    cfg = uniqueness.UniquenessSettings(releases=3, match_tol=5e-4)
    out = uniqueness._releases(robot, LENGTHS, reference, tied, np.random.default_rng(0), cfg,
                               _FixedSettler(higher))
    assert out["n_release_converged"] == 3
    assert out["n_release_at_lowest"] == 0
    assert out["n_release_at_other_minimum"] == 3
    assert out["n_release_at_lowest_position"] == 0
    # the distance to the lowest (the tied minima), not to the nearest minimum
    far = statics.pose_distance(robot, higher, reference.minima[:1])[0]
    assert out["release_max_distance_m"] == pytest.approx(far)
    assert far > 10 * cfg.match_tol
    at_lowest = uniqueness._releases(robot, LENGTHS, reference, tied, np.random.default_rng(0),
                                     cfg, _FixedSettler(reference.minima[0]))
    assert at_lowest["n_release_at_lowest"] == 3 and at_lowest["n_release_at_other_minimum"] == 0
