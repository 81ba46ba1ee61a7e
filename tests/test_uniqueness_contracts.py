"""Contracts of the uniqueness study (cablefk.physics.uniqueness), from its docstrings.

Ties are judged on **height**: a second minimum ties with the lowest when it lies within
``StaticsParams.minima_height_tol`` of it in height (``study_length_set``: "Minima tied in
height with the lowest"; ``_releases``: "within the statics height tolerance"), whatever the
pose tolerance ``minima_tol`` that makes two minima one. Checked on the uneven robot's
length set with two all-taut minima 2.66 mm apart in height (tests/test_statics_minima.py).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
import pytest

from cablefk.physics import statics, uniqueness

from .conftest import uneven_robot
from .test_statics_minima import GAP, LENGTHS
from .test_workspace import _StandInSettler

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


#: The summary's stable ids (reports/uniqueness.csv; the comparison with the paper reads them).
SUMMARY_IDS = [
    "length_sets", "sets_solved", "starts_per_set", "sets_one_minimum", "sets_several_minima",
    "most_minima", "sets_one_minimum_in_workspace", "sets_unique_lowest",
    "sets_unique_lowest_position", "sets_tied_lowest", "median_gap_mm", "smallest_gap_mm",
    "smallest_untied_gap_mm", "basin_share_lowest_pct", "shell_lowest_gap_median_mm",
    "shell_lowest_gap_max_mm", "releases", "releases_settled", "releases_at_lowest",
    "releases_at_tied_lowest", "releases_near_match_tol", "releases_at_lowest_position",
    "releases_at_other_minimum", "releases_elsewhere", "largest_rest_distance_mm",
    "largest_rest_com_distance_mm"]


def test_the_summary_counts_each_finding_by_its_definition():
    """Five hand-made study rows (one unsolved; one, two, two tied and three minima), each
    summary row checked against its definition, counted by hand."""
    import pandas as pd

    table = pd.DataFrame({
        "status": ["optimal", "optimal", "optimal", "optimal", "failed"],
        "n_local_minima": [1, 2, 2, 3, 0],
        "n_minima_in_workspace": [1, 1, 2, 1, 0],
        "unique_lowest": [True, True, False, True, False],
        "lowest_position_unique": [True, True, False, True, False],
        "n_tied_lowest": [1, 1, 2, 1, 0],
        "height_gap_m": [np.nan, 3e-3, 5e-11, 1e-3, np.nan],
        "basin_share_lowest": [1.0, 0.5, 1.0, 0.25, 0.0],
        "shell_lowest_gap_m": [1e-3, 2e-3, 4e-3, 6e-3, np.nan],
        "n_releases": [2, 2, 2, 2, 0], "n_release_converged": [2, 2, 1, 2, 0],
        "n_release_at_lowest": [2, 1, 1, 0, 0], "n_release_near_match_tol": [0, 1, 0, 0, 0],
        "n_release_at_lowest_position": [2, 1, 1, 0, 0],
        "n_release_at_other_minimum": [0, 1, 0, 1, 0],
        "release_max_distance_m": [1e-6, 2e-2, 1e-6, 3e-2, np.nan],
        "release_max_com_distance_m": [1e-7, 1e-2, 1e-7, 4e-2, np.nan]})
    settings = uniqueness.UniquenessSettings(starts=7)
    summary = uniqueness.summarise_uniqueness(table, settings)
    assert summary["id"].tolist() == SUMMARY_IDS
    value, share = summary.set_index("id")["value"], summary.set_index("id")["share_pct"]
    expected = {  # id: (value, share of what, or None)
        "length_sets": (5, None), "sets_solved": (4, 5), "starts_per_set": (7, None),
        "sets_one_minimum": (1, 4), "sets_several_minima": (3, 4), "most_minima": (3, None),
        "sets_one_minimum_in_workspace": (3, 4), "sets_unique_lowest": (3, 4),
        "sets_unique_lowest_position": (3, 4), "sets_tied_lowest": (1, 4),
        "median_gap_mm": (1.0, None),             # gaps 3, 0 (the tie), 1 mm
        "smallest_gap_mm": (0.0, None), "smallest_untied_gap_mm": (1.0, None),
        "basin_share_lowest_pct": (100 * (1 + 0.5 + 1 + 0.25) / 4, None),
        "shell_lowest_gap_median_mm": (3.0, None), "shell_lowest_gap_max_mm": (6.0, None),
        "releases": (8, None), "releases_settled": (7, 8), "releases_at_lowest": (4, 7),
        "releases_at_tied_lowest": (1, 7), "releases_near_match_tol": (1, 7),
        "releases_at_lowest_position": (4, 7), "releases_at_other_minimum": (2, 7),
        "releases_elsewhere": (1, 7), "largest_rest_distance_mm": (30.0, None),
        "largest_rest_com_distance_mm": (40.0, None)}
    for key, (v, of) in expected.items():
        assert value[key] == pytest.approx(v), key
        if of is None:
            assert np.isnan(share[key]), key
        else:
            assert share[key] == pytest.approx(100 * v / of), key


def test_an_empty_or_unsolved_study_gives_nan_not_an_error():
    import pandas as pd

    table = pd.DataFrame({
        "status": ["failed"], "n_local_minima": [0], "n_minima_in_workspace": [0],
        "unique_lowest": [False], "lowest_position_unique": [False], "n_tied_lowest": [0],
        "height_gap_m": [np.nan], "basin_share_lowest": [0.0], "shell_lowest_gap_m": [np.nan],
        "n_releases": [0], "n_release_converged": [0], "n_release_at_lowest": [0],
        "n_release_near_match_tol": [0], "n_release_at_lowest_position": [0],
        "n_release_at_other_minimum": [0], "release_max_distance_m": [np.nan],
        "release_max_com_distance_m": [np.nan]})
    value = uniqueness.summarise_uniqueness(table, SETTINGS).set_index("id")["value"]
    assert value["length_sets"] == 1 and value["sets_solved"] == 0 and value["most_minima"] == 0
    for key in ("median_gap_mm", "smallest_gap_mm", "smallest_untied_gap_mm",
                "basin_share_lowest_pct", "shell_lowest_gap_median_mm",
                "largest_rest_distance_mm", "largest_rest_com_distance_mm"):
        assert np.isnan(value[key]), key


def test_a_study_row_reports_the_multistart_it_ran_field_by_field():
    """Every field of ``study_length_set``'s row against the eq. 5 multi-start it runs (same
    seed stream, same parameters) and the outer balls' lowest point; the workspace angle
    (0.9 rad) keeps the lower minimum (angles up to 0.76 rad) and not the higher (1.06)."""
    from .test_workspace import _FixedSettler

    robot = uneven_robot()
    params = statics.StaticsParams(start_angle=np.pi)
    settings = uniqueness.UniquenessSettings(starts=24, releases=2, workspace_angle=0.9)
    start_seed, _ = np.random.SeedSequence(3).spawn(2)
    eq = statics.lowest_equilibrium(robot, LENGTHS, starts=24,
                                    seed=np.random.default_rng(start_seed), params=params)
    assert eq.n_local_minima == 2
    row = uniqueness.study_length_set(robot, LENGTHS, np.random.SeedSequence(3), settings,
                                      params, settler=_FixedSettler(eq.minima[0]))
    bound = statics.outer_ball_lowest_point(robot, LENGTHS, tensions=False)
    expected = {
        "status": eq.status, "n_converged": eq.n_converged, "n_local_minima": 2,
        "unique_lowest": True,
        **dict(zip(["x", "y", "z", "alpha", "beta", "gamma"], eq.pose, strict=True)),
        "n_minima_in_workspace": 1, "lowest_in_workspace": True, "n_taut": 4,
        "height_gap_m": eq.minima[1, 2] - eq.minima[0, 2],
        "basin_share_lowest": eq.minima_counts[0] / eq.n_converged,
        "lowest_position_unique": True, "n_tied_lowest": 1, "wrench_residual_n": eq.residual,
        "shell_lowest_gap_m": eq.pose[2] - bound.position[2],
        "shell_lowest_distance_m": float(np.linalg.norm(eq.pose[:3] - bound.position)),
        "n_releases": 2, "n_release_converged": 2, "n_release_at_lowest": 2,
        "n_release_at_lowest_position": 2, "n_release_at_other_minimum": 0,
        "n_release_near_match_tol": 0, "release_max_distance_m": 0.0,
        "release_max_com_distance_m": 0.0}
    assert set(row) == set(expected)
    for key, value in expected.items():
        assert row[key] == pytest.approx(value, abs=1e-12), key
    assert row["shell_lowest_gap_m"] > 0
    wide = uniqueness.study_length_set(
        robot, LENGTHS, np.random.SeedSequence(3),
        uniqueness.UniquenessSettings(starts=24, releases=0, workspace_angle=1.2), params, None)
    assert (wide["n_minima_in_workspace"], wide["lowest_in_workspace"]) == (2, True)
    assert wide["n_releases"] == 0


def test_max_step_reaches_the_boundary_of_the_balls_and_no_further():
    rng = np.random.default_rng(5)
    centres = rng.normal(size=(4, 3)) * 0.05
    radii = np.full(4, 0.3)
    for _ in range(20):
        d = rng.normal(size=3)
        d /= np.linalg.norm(d)
        t = uniqueness._max_step(centres, radii, np.zeros(3), d)
        gap = np.linalg.norm(t * d - centres, axis=1) - radii
        assert t > 0 and gap.max() == pytest.approx(0.0, abs=1e-12)
        assert np.all(np.linalg.norm(0.999 * t * d - centres, axis=1) < radii)


def test_random_poses_inside_keep_every_cable_within_its_length():
    robot = uneven_robot()
    poses = uniqueness.random_poses_inside(robot, LENGTHS, 12, np.random.default_rng(2), 0.5)
    assert poses.shape == (12, 6)
    assert np.all(np.abs(poses[:, 3:]) <= 0.5)
    assert np.all(robot.ik(poses) <= LENGTHS + 1e-7)
    # spread between the lowest point and the boundary: not all at the lowest point
    assert np.ptp(poses[:, 2]) > 1e-3
    with pytest.raises(ValueError, match=r"^lengths: only 0 of 2 random orientations"):
        uniqueness.random_poses_inside(robot, np.full(4, 0.01), 2, np.random.default_rng(0),
                                       0.5, max_tries=2)


class _NeverCalled:
    """A settler that must not be asked: lengths without an equilibrium release nothing."""

    def settle(self, *args, **kwargs):
        raise AssertionError("released an EE that has no equilibrium")


def test_a_length_set_without_an_equilibrium_gives_an_empty_row_not_a_crash():
    """1 cm cables cannot reach the EE: the row says infeasible, counts nothing and leaves
    every measured quantity NaN (the study used to raise IndexError on such a set)."""
    robot = uneven_robot()
    row = uniqueness.study_length_set(robot, np.full(robot.n_cables, 0.01),
                                      np.random.SeedSequence(1),
                                      uniqueness.UniquenessSettings(starts=4, releases=3),
                                      statics.StaticsParams(), settler=_NeverCalled())
    assert row["status"] == statics.INFEASIBLE
    counts = ["n_converged", "n_local_minima", "n_minima_in_workspace", "n_taut",
              "n_tied_lowest", "n_releases", "n_release_converged", "n_release_at_lowest",
              "n_release_at_lowest_position", "n_release_at_other_minimum",
              "n_release_near_match_tol"]
    assert {k: row[k] for k in counts} == dict.fromkeys(counts, 0)
    assert row["unique_lowest"] is False and row["lowest_in_workspace"] is False
    assert row["lowest_position_unique"] is False and row["basin_share_lowest"] == 0.0
    measured = ["x", "y", "z", "alpha", "beta", "gamma", "height_gap_m", "wrench_residual_n",
                "shell_lowest_gap_m", "shell_lowest_distance_m", "release_max_distance_m",
                "release_max_com_distance_m"]
    assert all(np.isnan(row[k]) for k in measured), {k: row[k] for k in measured}


# Two worker processes (~0.4 s) in make test; the fast tier has them in
# test_workspace::test_uniqueness_study_is_independent_of_workers_and_counts_releases.
@pytest.mark.parametrize("workers", [1, pytest.param(2, marks=pytest.mark.extended)])
def test_the_study_table_is_one_study_row_per_set_with_its_child_seed(workers):
    """uniqueness_study's contract: one row per length set, ``set_id`` in input order, the
    lengths ``l1..ln`` after it, then the row of :func:`study_length_set` for that set and
    its own child seed, with the settler the factory builds (in each worker process)."""
    robot = uneven_robot()
    lengths = robot.ik(np.array([[0.0, 0.05, 0.1, 0, 0, 0], [0.03, -0.08, 0.06, 0.1, 0, 0],
                                 [-0.05, 0.1, 0.12, 0, 0.1, 0]]))
    lengths = np.vstack([lengths, np.full(robot.n_cables, 0.01)])  # and one infeasible set
    cfg = uniqueness.UniquenessSettings(starts=4, releases=2)
    params = statics.StaticsParams()
    table = uniqueness.uniqueness_study(robot, lengths, np.random.SeedSequence(5), cfg, params,
                                        _StandInSettler, workers=workers)
    names = [f"l{i + 1}" for i in range(robot.n_cables)]
    assert list(table.columns[:1 + robot.n_cables]) == ["set_id", *names]
    assert table["set_id"].tolist() == list(range(len(lengths)))
    np.testing.assert_array_equal(table[names].to_numpy(), lengths)
    children = np.random.SeedSequence(5).spawn(len(lengths))
    for i, (row_lengths, child) in enumerate(zip(lengths, children, strict=True)):
        expected = uniqueness.study_length_set(robot, row_lengths, child, cfg, params,
                                               _StandInSettler(robot))
        got = table.iloc[i].drop(["set_id", *names]).to_dict()
        assert list(got) == list(expected)
        pd.testing.assert_series_equal(pd.Series(got, dtype=object),
                                       pd.Series(expected, dtype=object), check_exact=True,
                                       check_names=False)
    assert table["n_release_at_lowest"].tolist() == [2, 2, 2, 0]
    with pytest.raises(ValueError, match=r"^length_sets"):
        uniqueness.uniqueness_study(robot, -lengths, np.random.SeedSequence(5), cfg, params,
                                    None)


def test_the_summary_rows_are_those_of_the_committed_tables():
    """`make verify` compares ``id`` and ``quantity`` exactly with the committed tables: the
    summary of any study must give the smoke reference's rows, in order (the wording of a
    row, and the factor of the match margin in it, is part of the table)."""
    from pathlib import Path

    reference = pd.read_csv(Path(__file__).parent / "data" / "smoke_reference" / "reports"
                            / "uniqueness.csv")
    robot = uneven_robot()
    lengths = robot.ik(np.array([[0.0, 0.05, 0.1, 0, 0, 0], [0.03, -0.08, 0.06, 0.1, 0, 0]]))
    cfg = uniqueness.UniquenessSettings(starts=4, releases=1, match_margin=2.0)
    table = uniqueness.uniqueness_study(robot, lengths, np.random.SeedSequence(5), cfg,
                                        statics.StaticsParams(), _StandInSettler)
    summary = uniqueness.summarise_uniqueness(table, cfg)
    assert summary["id"].tolist() == reference["id"].tolist()
    assert summary["quantity"].tolist() == reference["quantity"].tolist()
    wider = uniqueness.summarise_uniqueness(
        table, uniqueness.UniquenessSettings(starts=4, releases=1, match_margin=3.0))
    near = wider.set_index("id").loc["releases_near_match_tol", "quantity"]
    assert near == ("releases at rest within a factor 3 of the match tolerance of a minimum "
                    "(near-ties)")


# ------------------------------------------------ round 4 (fresh planted bugs, 2026-12-22)
def _with_minima(minima: np.ndarray):
    """``statics.lowest_equilibrium`` standing in: the real result for LENGTHS, its minima
    replaced by ``minima`` (k, 6), lowest first."""
    real = statics.lowest_equilibrium

    def stand_in(*args, **kwargs):
        eq = real(*args, **kwargs)
        return dataclasses.replace(eq, pose=minima[0], minima=minima,
                                   n_local_minima=len(minima),
                                   minima_counts=np.ones(len(minima), int))

    return stand_in


def _row_with_minima(monkeypatch, minima: np.ndarray,
                     settings: uniqueness.UniquenessSettings) -> dict:
    """The study row of LENGTHS with eq. 5's minima replaced by ``minima`` (k, 6)."""
    monkeypatch.setattr(uniqueness.statics, "lowest_equilibrium", _with_minima(minima))
    return uniqueness.study_length_set(uneven_robot(), LENGTHS, np.random.SeedSequence(3),
                                       settings, statics.StaticsParams(), settler=None)


def test_lowest_in_workspace_is_about_the_lowest_minimum_only(monkeypatch):
    """``lowest_in_workspace``: the *lowest* minimum has every angle within the workspace
    angle; another minimum inside does not make it so."""
    tilted = np.array([0.0, 0.0, 0.10, 0.7, 0.0, 0.0])  # the lowest, 0.7 rad about x
    level = np.array([0.0, 0.0, 0.11, 0.0, 0.1, 0.0])  # higher, inside
    settings = uniqueness.UniquenessSettings(starts=2, releases=0, workspace_angle=0.5)
    for minima, lowest_inside in ((np.array([tilted, level]), False),
                                  (np.array([level, tilted]), True)):
        row = _row_with_minima(monkeypatch, minima, settings)
        assert row["n_minima_in_workspace"] == 1
        assert row["lowest_in_workspace"] is lowest_inside


def test_a_rest_near_the_match_tolerance_of_the_higher_minimum_is_a_near_tie(reference):
    """A release that rests 0.8 match_tol from the *other* (higher) minimum is classified
    "at another minimum" by comparing that distance with match_tol, so it is a near-tie of
    that classification (``match_margin``: within the factor either side)."""
    from .test_workspace import _FixedSettler

    params = statics.StaticsParams(start_angle=np.pi, minima_tol=5e-3)  # as ``reference``
    settings = uniqueness.UniquenessSettings(starts=SETTINGS.starts, releases=2)
    assert reference.n_local_minima == 2
    rest = reference.minima[1].copy()
    rest[0] += 0.8 * settings.match_tol
    row = uniqueness.study_length_set(uneven_robot(), LENGTHS, np.random.SeedSequence(3),
                                      settings, params, settler=_FixedSettler(rest))
    assert row["n_release_at_other_minimum"] == 2
    assert row["n_release_near_match_tol"] == 2


def test_the_lowest_position_is_unique_when_tied_minima_share_the_com_within_minima_tol(
        monkeypatch):
    """``lowest_position_unique``: the minima tied in height with the lowest all have their
    COM within ``minima_tol`` (the pose tolerance, 0.1 mm) of its COM, however far they turn;
    the height tolerance (1e-7 m) decides only which minima tie."""
    lowest = np.array([0.0, 0.0, 0.10, 0.0, 0.0, 0.0])
    turned = np.array([5e-6, 0.0, 0.10, 0.3, 0.0, 0.0])  # tied, COM 5 um away, turned
    far = np.array([5e-4, 0.0, 0.10, 0.3, 0.0, 0.0])  # tied, COM 0.5 mm away
    settings = uniqueness.UniquenessSettings(starts=2, releases=0)
    for minima, unique in ((np.array([lowest, turned]), True),
                           (np.array([lowest, far]), False)):
        row = _row_with_minima(monkeypatch, minima, settings)
        assert row["n_tied_lowest"] == 2
        assert row["lowest_position_unique"] is unique
