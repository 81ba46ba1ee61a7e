"""Outputs that must not change bytes under solver noise (issue 13): values written at their
quantity's resolution, classifications with a margin, near-ties reported as near-ties."""


import numpy as np
import pandas as pd
import pytest

from cablefk import files
from cablefk.physics import statics, uniqueness
from cablefk.report import exact_fk, validation, verify

from .conftest import TOLERANCES, paper_robot

SPEC = verify.load_spec(TOLERANCES)


# --------------------------------------------------------------------------- resolutions
def test_every_table_resolution_has_a_tolerance_of_two_steps():
    """A noise-driven flip at a rounding boundary moves a written value by one step: the
    tolerance ``make verify`` allows for it must be at least two."""
    for table, steps in files.TABLE_RESOLUTION.items():
        fspec = SPEC.file_spec(f"reports/{table}")
        for key, step in steps.items():
            if key in files.UNIT_RESOLUTION:  # a unit: as a column's unit, a row's, a key's
                cells = [(f"x_{key}", "", None), ("mae", "", key)]
                if fspec.rows:  # a long table keyed by id (the key's unit: file rows)
                    cells.append(("value", f"x_{key}", None))
            else:
                cells = [(key, "", None)]
            for column, row, unit in cells:
                tol = SPEC.tolerance(fspec, column, row, unit)
                assert not tol.exact, (table, key)
                assert tol.atol >= 2 * step * (1 - 1e-9), (table, key, column, str(tol))
            assert step >= files.UNIT_RESOLUTION.get(key, 0), (table, key)  # coarser only


def test_a_value_is_written_at_its_tables_resolution(tmp_path):
    frame = pd.DataFrame({"domain": ["a"], "exact_position_mm_max": [2.6e-5],
                          "learned_position_mm_max": [5.944241], "learned_angle_deg_max": [4.4666],
                          "exact_angle_deg_max": [7.48e-4], "x_mm": [2.6e-5]})
    files.write_table(frame, tmp_path / "fk_exact.csv")
    back = pd.read_csv(tmp_path / "fk_exact.csv").iloc[0]
    assert back["exact_position_mm_max"] == 0.0  # the reference's noise: below 1 um
    assert back["learned_position_mm_max"] == pytest.approx(5.94)
    assert back["learned_angle_deg_max"] == pytest.approx(4.5)
    assert back["exact_angle_deg_max"] == 0.0
    md = (tmp_path / "fk_exact.md").read_text()
    assert "5.94 |" in md and "4.5 |" in md
    # The same frame under another name keeps the unit's default step.
    files.write_csv(frame, tmp_path / "other.csv")
    assert pd.read_csv(tmp_path / "other.csv")["x_mm"].item() == pytest.approx(2.6e-5)


def test_noise_below_a_tables_resolution_writes_the_same_bytes(tmp_path):
    rng = np.random.default_rng(5)
    frame = pd.DataFrame({"samples": ["all", "kept"], "position_max_mm": [0.001896, 0.001628],
                          "tension_max_n": [8e-5, 7.9e-5], "tension_max_pct_of_weight":
                          [0.001291, 0.00129]})
    noisy = frame.copy()
    noisy["position_max_mm"] = [0.004263, 0.004263]  # measured on another CPU
    noisy["tension_max_n"] *= 1 + 0.2 * rng.standard_normal(2)
    noisy["tension_max_pct_of_weight"] = [0.001172, 0.001172]
    files.write_csv(frame, tmp_path / "a" / "validation_equilibrium.csv")
    files.write_csv(noisy, tmp_path / "b" / "validation_equilibrium.csv")
    assert ((tmp_path / "a" / "validation_equilibrium.csv").read_bytes()
            == (tmp_path / "b" / "validation_equilibrium.csv").read_bytes())


def test_a_long_table_takes_the_unit_of_its_row_key(tmp_path):
    summary = pd.DataFrame({"id": ["median_gap_mm", "largest_rest_distance_mm", "sets"],
                            "quantity": ["g", "d", "n"], "value": [4.0e-9, 0.6881908, 500.0],
                            "share_pct": [np.nan, np.nan, 98.311143]})
    files.write_csv(summary, tmp_path / "uniqueness.csv")
    back = pd.read_csv(tmp_path / "uniqueness.csv").set_index("id")
    assert back.loc["median_gap_mm", "value"] == 0.0
    assert back.loc["largest_rest_distance_mm", "value"] == pytest.approx(0.688)
    assert back.loc["sets", "value"] == 500.0


# --------------------------------------------------------------------------- exact FK
def test_a_neutral_case_is_left_out_of_the_angle_statistics():
    ref = np.zeros((3, 6))
    estimate = ref.copy()
    estimate[:, 5] = np.radians([1.0, 2.0, 40.0])  # the neutral case's angle is arbitrary
    cases = exact_fk.case_frame("d", ref, ["optimal"] * 3, estimate, ref,
                                ["exact", "exact", "neutral"], [1e-5] * 3)
    assert cases["orientation_unique"].tolist() == [True, True, False]
    assert np.isnan(cases["learned_angle_deg"].iloc[2])
    row = exact_fk.domain_row(cases)
    assert row["n_angle_compared"] == 2
    assert row["learned_angle_deg_max"] == pytest.approx(2.0)
    assert row["learned_position_mm_max"] == 0.0  # positions stay compared: unique COM


def test_a_reference_tie_alone_is_recorded_not_excluded():
    """The reference's tie flag flips with summation order in nearly flat valleys; the exact
    FK's classification decides, the flag is kept for inspection."""
    ref = np.zeros((2, 6))
    estimate = ref.copy()
    estimate[:, 3] = np.radians([1.0, 30.0])
    cases = exact_fk.case_frame("d", ref, ["optimal"] * 2, estimate, ref, ["exact", "exact"],
                                [1e-5] * 2, ref_unique=[True, False])
    assert cases["reference_unique"].tolist() == [True, False]
    row = exact_fk.domain_row(cases)
    assert row["n_angle_compared"] == 2
    assert row["learned_angle_deg_max"] == pytest.approx(30.0)


# --------------------------------------------------------------------------- validation
def _validate(socp_tension, sim_tension, socp_taut):
    res = {"status": np.array(["optimal"]), "position_error_m": np.array([1e-6]),
           "tension_error_n": np.array([1e-5]), "n_taut_socp": np.array([2]),
           "taut": np.array([socp_taut]), "tension": np.array([socp_tension], float)}
    return validation.sample_errors(np.array([1]), res, np.array([sim_tension], float),
                                    np.array([True]), 5.0, 5e-5, 0.01)


def test_a_taut_state_is_disputed_only_above_the_margin():
    margin = validation.DISPUTE_N
    # The SOCP calls a cable taut (at its length within 1 um) that the simulator left slack:
    # below the margin a near-tie, above it a dispute.
    near = _validate([1.0, 0.5 * margin], [1.0, 0.0], [True, True])
    assert near["taut_agrees"].item()
    assert near["disputed_tension_n"].item() == pytest.approx(0.5 * margin)
    assert not _validate([1.0, 2 * margin], [1.0, 0.0], [True, True])["taut_agrees"].item()
    # The simulator loads a cable the SOCP calls slack.
    assert _validate([1.0, 0.0], [1.0, 0.5 * margin], [True, False])["taut_agrees"].item()
    assert not _validate([1.0, 0.0], [1.0, 2 * margin], [True, False])["taut_agrees"].item()


# --------------------------------------------------------------------------- uniqueness
def _study_table(gaps, tied, share):
    n = len(gaps)
    return pd.DataFrame({
        "status": [statics.OPTIMAL] * n, "n_local_minima": [2] * n,
        "n_minima_in_workspace": [2] * n, "unique_lowest": [not t for t in tied],
        "lowest_position_unique": [True] * n, "n_tied_lowest": [2 if t else 1 for t in tied],
        "height_gap_m": gaps, "basin_share_lowest": share, "shell_lowest_gap_m": [1e-3] * n,
        "n_releases": [1] * n, "n_release_converged": [1] * n, "n_release_at_lowest": [1] * n,
        "n_release_near_match_tol": [0] * n, "n_release_at_lowest_position": [1] * n,
        "n_release_at_other_minimum": [0] * n, "release_max_distance_m": [1e-6] * n,
        "release_max_com_distance_m": [1e-7] * n})


def test_a_tied_gap_is_reported_as_a_tie_not_as_noise():
    table = _study_table([4e-12, 7e-11, 2e-4], [True, True, False], [1.0, 1.0, 0.5])
    summary = uniqueness.summarise_uniqueness(table, uniqueness.UniquenessSettings())
    value = summary.set_index("id")["value"]
    assert value["median_gap_mm"] == 0.0 and value["smallest_gap_mm"] == 0.0
    assert value["smallest_untied_gap_mm"] == pytest.approx(0.2)


def test_a_start_at_a_minimum_tied_with_the_lowest_counts_as_at_the_lowest(monkeypatch):
    robot = paper_robot()
    lengths = robot.ik(np.array([0.0, 0.05, 0.1, 0, 0, 0]))
    eq = statics.lowest_equilibrium(robot, lengths, starts=2, seed=0)
    other = eq.pose + np.array([0, 0, 1e-11, 0, 0, 0.3])  # tied in height, turned
    higher = eq.pose + np.array([0, 0, 1e-3, 0, 0, 0.6])
    fake = eq.__class__(**{**eq.__dict__, "minima": np.array([eq.pose, other, higher]),
                           "minima_counts": np.array([3, 5, 2]), "n_converged": 10,
                           "n_local_minima": 3, "unique_lowest": False})
    monkeypatch.setattr(statics, "lowest_equilibrium", lambda *a, **k: fake)
    row = uniqueness.study_length_set(robot, lengths, np.random.SeedSequence(0),
                                      uniqueness.UniquenessSettings(releases=0),
                                      statics.StaticsParams(), None)
    assert row["n_tied_lowest"] == 2
    assert row["basin_share_lowest"] == pytest.approx(0.8)  # 3 + 5 of 10, whichever sorts first


# --------------------------------------------------------------------------- figures
def test_a_trajectory_figure_that_differs_is_a_known_limit_with_its_table_named():
    name = "figures/fig03_ee_size.png"
    assert SPEC.sensitive[name] == "reports/ee_size.csv"
    res = verify.compare_file(name, b"png-amd", b"png-intel", SPEC)
    assert res.status == verify.SENSITIVE and not res.failed
    assert "known limit" in verify.report([res])
    assert verify.compare_file(name, b"same", b"same", SPEC).status == verify.REPRODUCED
    other = verify.compare_file("figures/fig05_workspace_intersection.png", b"a", b"b", SPEC)
    assert other.failed  # every other figure must reproduce its pixels


def test_a_marker_is_placed_at_the_drawing_resolution():
    from cablefk.report import plots, shell_figures

    fig, ax = plots.figure()
    base = {k: np.array([0.0123456, -0.0786, 0.0891234]) for k in shell_figures.MARKS}
    noisy = {k: v + 1e-7 for k, v in base.items()}  # the SOCP's noise
    shell_figures.mark(ax, base, [0, 2])
    shell_figures.mark(ax, noisy, [0, 2])
    offsets = [c.get_offsets() for c in ax.collections]
    half = len(offsets) // 2
    for a, b in zip(offsets[:half], offsets[half:], strict=True):
        np.testing.assert_array_equal(a, b)
    plots.close(fig)


def test_a_rest_on_a_family_of_tied_minima_is_judged_by_its_com():
    """Tied minima sharing the COM are samples of one family; a rest on the family between
    two samples (0.15 mm from each) is at the lowest, and no near-tie."""
    from .test_workspace import _FixedSettler

    robot = paper_robot()
    lengths = robot.ik(np.array([0.0, 0.05, 0.1, 0, 0, 0]))
    low = statics.lowest_equilibrium(robot, lengths, starts=2, seed=0).pose
    turned = low + np.array([0, 0, 1e-12, 0, 0, 0.02])  # 0.28 mm of attachment motion
    eq = type("Eq", (), {"status": statics.OPTIMAL, "pose": low,
                         "minima": np.array([low, turned])})()
    between = low + np.array([0, 0, 0, 0, 0, 0.01])
    cfg = uniqueness.UniquenessSettings(releases=2, match_tol=1e-4, match_margin=2.0)
    tied = np.array([True, True])
    args = (robot, lengths, eq, tied, np.random.default_rng(0), cfg, _FixedSettler(between))
    as_points = uniqueness._releases(*args)
    assert as_points["n_release_at_lowest"] == 0  # 0.14 mm from either sample
    assert as_points["n_release_near_match_tol"] == 2
    on_family = uniqueness._releases(*args, family=True)
    assert on_family["n_release_at_lowest"] == 2
    assert on_family["n_release_near_match_tol"] == 0
