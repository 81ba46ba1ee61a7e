"""The uniqueness verdict (reports/uniqueness.md notes) on small hand-made study tables."""

import pandas as pd

from cablefk.report.uniqueness_verdict import pct, verdict

CFG = {"starts": 6, "start_angle_deg": 30.0, "releases": 2, "release_angle_deg": 20.0,
       "match_tol_m": 1e-4}


def study(**changes) -> pd.DataFrame:
    """Three length sets with one minimum each, every release at the lowest pose."""
    base = {"status": ["optimal"] * 3, "n_local_minima": [1, 1, 1],
            "n_minima_in_workspace": [1, 1, 1], "unique_lowest": [True] * 3,
            "lowest_position_unique": [True] * 3, "n_release_converged": [2, 2, 2],
            "n_release_at_lowest": [2, 2, 2], "n_release_at_lowest_position": [2, 2, 2],
            "shell_lowest_gap_m": [0.001, 0.002, 0.004]}
    return pd.DataFrame({**base, **changes})


def test_pct_words_a_share_and_survives_zero():
    assert pct(1, 4) == "1 of 4 (25.0 %)"
    assert pct(0, 0) == "0 of 0 (0.0 %)"


def test_all_sets_unique_is_evidence_for_the_claim():
    text = verdict(study(), CFG, 35.0)
    assert "**COM position: evidence for the paper's claim**" in text
    assert "**Full pose: evidence for the claim**" in text
    assert "3 of 3 (100.0 %) sets have exactly one" in text
    assert "6 of 6 (100.0 %) settled releases" in text
    assert "2 mm (median; at most 4 mm)" in text
    assert "not convex" not in text


def test_a_tie_and_a_stray_release_are_evidence_against_the_full_pose():
    table = study(unique_lowest=[True, False, True], n_local_minima=[1, 2, 1],
                  n_release_at_lowest=[2, 1, 2])
    text = verdict(table, CFG, 35.0)
    assert "**COM position: evidence for the paper's claim**" in text
    assert "**Full pose: evidence against the claim**: 0 sets have two or more" in text
    assert "1 have a lowest pose tied in height" in text and "1 releases came to rest" in text
    assert "not convex" in text  # a set with a second minimum outside the angle limit


def test_two_lowest_positions_are_evidence_against_the_position_claim():
    text = verdict(study(lowest_position_unique=[True, True, False]), CFG, 35.0)
    assert "**COM position: evidence against the paper's claim**" in text
    assert "some sets have two lowest COM positions" in text


def test_failed_solves_are_left_out_of_the_shares():
    table = study(status=["optimal", "optimal", "max_iter"], n_release_converged=[0, 0, 0],
                  n_release_at_lowest=[0, 0, 0], n_release_at_lowest_position=[0, 0, 0])
    text = verdict(table, CFG, 35.0)
    assert text.startswith("3 length sets drawn")
    assert "2 of 2 (100.0 %) sets have exactly one" in text
    assert "- Releases:" not in text
