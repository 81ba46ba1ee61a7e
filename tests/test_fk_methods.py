"""The FK-method timing table's rows, speed-ups and verdict, on small hand-made inputs."""

import numpy as np
import pytest

from cablefk.report import fk_methods

TRUTH = np.array([[0.0, 0.0, 0.1, 0.0, 0.0, 0.0], [0.01, 0.0, 0.1, 0.0, 0.0, 0.0]])


def test_row_measures_position_and_rotation_errors():
    poses = TRUTH.copy()
    poses[0, 0] += 0.002       # 2 mm off
    poses[1, 5] += np.pi / 18  # 10 deg about z
    r = fk_methods.row("x", "method", [0.001, 0.003], poses[:, :3], poses, TRUTH, "note")
    assert r["queries"] == 2 and r["failed"] == 0
    assert r["median_ms"] == pytest.approx(2.0) and r["mean_ms"] == pytest.approx(2.0)
    assert r["position_error_max_mm"] == pytest.approx(2.0)
    assert r["rotation_error_max_deg"] == pytest.approx(10.0)
    assert r["rotation_error_median_deg"] == pytest.approx(5.0)


def test_row_counts_failed_queries_and_leaves_them_out():
    positions = np.array([[np.nan] * 3, TRUTH[1, :3]])
    r = fk_methods.row("x", "m", [1.0, 1.0], positions, None, TRUTH, "")
    assert r["failed"] == 1 and r["position_error_max_mm"] == 0.0
    assert np.isnan(r["rotation_error_median_deg"])  # a position-only method


def test_timed_and_batched_return_one_time_per_item():
    t, out = fk_methods.timed(lambda x: 2 * x, [1, 2, 3])
    assert out == [2, 4, 6] and t.shape == (3,) and (t >= 0).all()
    t, out = fk_methods.batched(lambda: "done", reps=2, m=5)
    assert out == "done" and t.shape == (5,) and np.ptp(t) == 0


def rows(eq5_ms: float, lolimot_ms: float) -> list[dict]:
    return [{"id": key, "method": key, "queries": 4, "failed": 0, "median_ms": ms,
             "mean_ms": ms} for key, ms in (("eq5_multistart", eq5_ms), ("eq5_single", 5.0),
                                            ("mujoco_settle", 8.0),
                                            ("lolimot_single", lolimot_ms))]


def test_table_and_notes_word_the_verdict_from_the_numbers():
    table = fk_methods.method_table(rows(40.0, 0.1))
    assert list(table["eq5_multistart_speedup"]) == pytest.approx([1.0, 8.0, 5.0, 400.0])
    notes = fk_methods.method_notes(table, starts=16, control_rate=100.0)
    assert notes.startswith("4 kept test samples")
    assert "eq. 5, 16 starts) takes 40 ms" in notes and "400 times faster" in notes
    assert "does not fit in it and the network does, as the paper claims" in notes
    fast = fk_methods.method_notes(fk_methods.method_table(rows(2.0, 0.1)), 16, 100.0)
    assert "fits in it here, against the paper's claim" in fast
    assert "neither" in fk_methods.control_verdict(40.0, 20.0, 10.0)
