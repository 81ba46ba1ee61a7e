"""Exact FK (cablefk.learn.exact, FKModel.solve) against the independent eq. 5 multi-start.

Every robot of conftest (the paper's, a 3-cable one, one with uneven anchors); lengths on the
zero-angle IK manifold, off it and from tilted poses; infeasible and neutral cases; the
reference equilibria of an independent solver (tests/data/reference_equilibria.csv).
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from cablefk.data.offmanifold import DOMAINS, commanded_lengths, domain_lengths
from cablefk.learn.fk import FKModel
from cablefk.model.robot import Robot
from cablefk.physics import exact
from cablefk.physics.statics import lowest_equilibrium
from cablefk.report import exact_fk
from tests.conftest import ROBOTS, ROBOTS_FAST_UNEVEN, paper_robot

REFERENCE = Path(__file__).parent / "data" / "reference_equilibria.csv"
UM = 1e-6  # m


def _positions(robot: Robot, count: int, rng: np.random.Generator) -> np.ndarray:
    """``(count, 3)`` positions in the middle of the space below the anchors."""
    lo, hi = robot.anchors.min(axis=0), robot.anchors.max(axis=0)
    centre = 0.5 * (lo + hi)
    half = 0.3 * (hi - lo)
    z = lo[2] - 0.2 + 0.08 * rng.uniform(-1, 1, count)
    return np.c_[centre[:2] + half[:2] * rng.uniform(-1, 1, (count, 2)), z]


@cache
def _model(name: str) -> FKModel:
    """A small improved-feature FK model of a conftest robot, trained on exact equilibria.

    Training poses come from solve_exact started at the commanded level pose (its own
    agreement with the independent solver is what the other tests check).
    """
    robot = ROBOTS[name]()
    rng = np.random.default_rng(11)
    pos = _positions(robot, 300, rng)
    L = commanded_lengths(robot, pos, rng, rng.uniform(0, 0.006, len(pos)), 10.0)
    start = np.c_[pos, np.zeros((len(pos), 3))]
    out = exact.solve_exact(robot, L, start)
    keep = out["status"] == "exact"
    return FKModel(8, "trilateration+lengths", robot).fit(L[keep], out["pose"][keep])


@pytest.mark.parametrize("name", ROBOTS_FAST_UNEVEN)
def test_solve_equals_multistart_on_and_off_the_manifold(name):
    model, robot = _model(name), ROBOTS[name]()
    rng = np.random.default_rng(2)
    pos = _positions(robot, 4, rng)
    L = np.vstack([domain_lengths(robot, pos, d, rng) for d in
                   ("on manifold", "5 mm off", "tilted 15 deg")])
    sol = model.solve(L)
    for k, row in enumerate(L):
        ref = lowest_equilibrium(robot, row, starts=8, seed=k)
        assert ref.status == "optimal"
        assert sol.status[k] in ("exact", "neutral"), (k, sol.status[k])
        assert np.linalg.norm(sol.pose[k, :3] - ref.pose[:3]) < UM
        if sol.status[k] == "exact":
            assert exact_fk.angle_error(sol.pose[k:k + 1], ref.pose[None])[0] < 1e-4
        assert sol.residual[k] < 1e-6
        np.testing.assert_allclose(sol.tension[k], ref.tension, atol=1e-4 * robot.weight)


def test_reference_equilibria_of_an_independent_solver():
    robot = paper_robot()
    ref = pd.read_csv(REFERENCE)
    L = ref[["l1", "l2", "l3", "l4"]].to_numpy(float)
    truth = ref[["x", "y", "z", "alpha", "beta", "gamma"]].to_numpy(float)
    rng = np.random.default_rng(0)
    start = truth + np.c_[rng.normal(0, 0.002, (len(L), 3)), rng.normal(0, 0.05, (len(L), 3))]
    out = exact.solve_exact(robot, L, start)
    assert np.all(out["status"] == "exact")
    np.testing.assert_allclose(out["pose"][:, :3], truth[:, :3], atol=UM)
    np.testing.assert_allclose(out["pose"][:, 3:], truth[:, 3:], atol=1e-5)
    np.testing.assert_array_equal(out["taut"].sum(axis=1), ref["n_taut"])


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_infeasible_lengths_are_flagged_never_exact(name):
    model, robot = _model(name), ROBOTS[name]()
    rng = np.random.default_rng(4)
    L = domain_lengths(robot, _positions(robot, 5, rng), "infeasible", rng)
    sol = model.solve(L)
    for row in L:
        assert lowest_equilibrium(robot, row, starts=2).status == "infeasible"
    assert np.all(sol.status == "infeasible")
    assert np.all(np.isnan(sol.pose)) and not np.any(sol.solved)


def test_two_diagonal_cables_taut_is_neutral_with_the_right_position():
    robot = paper_robot()
    L = robot.ik([0.02, -0.03, 0.1, 0, 0, 0]) + np.array([0, 0.02, 0, 0.02])
    ref = lowest_equilibrium(robot, L, starts=16)
    np.testing.assert_array_equal(ref.taut, [True, False, True, False])
    start = ref.pose + np.array([0.002, 0.001, -0.001, 0.05, 0.05, 0.05])
    out = exact.solve_exact(robot, L, start[None])
    assert out["status"][0] == "neutral"
    assert np.linalg.norm(out["pose"][0, :3] - ref.pose[:3]) < UM
    # The representative does not depend on where in the family the refinement landed.
    other = exact.solve_exact(robot, L, (ref.pose + [0, 0, 0, -0.1, 0.2, 0.0])[None])
    np.testing.assert_allclose(other["pose"], out["pose"], atol=1e-7)
    # It keeps every cable within its length.
    assert np.all(robot.ik(out["pose"][0]) <= L + 1e-9)


#: A length set of the uneven robot with two local minima of eq. 5 far apart in angle (eq. 5
#: multi-start, 32 starts: 6 end at the lower, 26 at the higher), and the two minima.
TWO_MINIMA_LENGTHS = [0.4413334943, 0.5347559721, 0.3619263738, 0.3240944558]
TWO_MINIMA = [[-0.0869454408, -0.0999125643, 0.0411370503, -1.2366259401, 0.017787889,
               0.0858036837],
              [-0.0762099301, -0.1167936423, 0.0413203589, -0.0341156957, 1.0084280919,
               -0.1849354917]]


def test_estimate_in_the_wrong_basin_still_returns_the_lower_minimum():
    robot = ROBOTS["uneven"]()
    L = np.array(TWO_MINIMA_LENGTHS)
    low, high = np.array(TWO_MINIMA[0]), np.array(TWO_MINIMA[1])
    assert high[2] > low[2] + 1e-4
    # Started right at the higher minimum (an estimate in the wrong basin).
    out = exact.solve_exact(robot, L, high[None])
    assert out["status"][0] == "exact"
    assert np.linalg.norm(out["pose"][0, :3] - low[:3]) < UM
    assert exact_fk.angle_error(out["pose"], low[None])[0] < 1e-4


@pytest.mark.skipif(exact.BACKEND != "c", reason="the compiled extension is not built")
# Every robot in the fast tier (~0.08 s each): the paper robot's symmetric attachments give
# the neutral minima whose representative the two paths must choose alike.
@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_compiled_path_equals_the_numpy_fallback(name):
    robot = ROBOTS[name]()
    rng = np.random.default_rng(8)
    pos = _positions(robot, 6, rng)
    L = np.vstack([domain_lengths(robot, pos, d[0], rng) for d in DOMAINS])
    est = _model(name).predict(L)
    c, py = exact.solve_exact(robot, L, est, "c"), exact.solve_exact(robot, L, est, "numpy")
    np.testing.assert_array_equal(c["status"], py["status"])
    np.testing.assert_allclose(c["pose"], py["pose"], atol=1e-9, equal_nan=True)
    np.testing.assert_allclose(c["tension"], py["tension"], atol=1e-9, equal_nan=True)
    np.testing.assert_array_equal(c["taut"], py["taut"])
    threaded = exact.solve_exact(robot, np.tile(L, (30, 1)), np.tile(est, (30, 1)), "c",
                                 threads=2)
    np.testing.assert_array_equal(threaded["pose"][:len(L)], c["pose"])


def test_batch_equals_one_at_a_time_and_single_shapes():
    model, robot = _model("paper"), paper_robot()
    rng = np.random.default_rng(5)
    L = np.vstack([domain_lengths(robot, _positions(robot, 2, rng), d[0], rng) for d in DOMAINS])
    batch = model.solve(L)
    assert batch.pose.shape == (len(L), 6) and batch.status.shape == (len(L),)
    for k, row in enumerate(L):
        one = model.solve(row)
        assert isinstance(one.status, str) and one.pose.shape == (6,)
        assert one.status == batch.status[k]
        np.testing.assert_allclose(one.pose, batch.pose[k], atol=1e-12, equal_nan=True)


def test_failed_refinement_returns_the_flagged_estimate(monkeypatch):
    model, robot = _model("paper"), paper_robot()
    monkeypatch.setattr(exact, "ITERS", 0)
    monkeypatch.setattr(exact, "GUARD_ITERS", 0)
    monkeypatch.setattr(exact, "RETRY_ITERS", 0)
    L = robot.ik([0.01, 0.02, 0.1, 0.1, 0.0, 0.0])
    sol = model.solve(L)
    assert sol.status == "failed" and not sol.solved
    np.testing.assert_array_equal(sol.pose, model.predict(L))
    assert np.all(np.isnan(sol.tension))


def test_lengths_far_outside_the_training_domain_are_solved_and_flagged():
    model, robot = _model("paper"), paper_robot()
    inside = robot.ik([0.0, 0.0, 0.06, 0, 0, 0])
    far = robot.ik([0.0, 0.05, -0.15, 0, 0, 0])
    sol = model.solve(np.vstack([inside, far]))
    assert list(sol.extrapolated) == [False, True]
    ref = lowest_equilibrium(robot, far, starts=8)
    assert sol.status[1] == "exact"
    assert np.linalg.norm(sol.pose[1, :3] - ref.pose[:3]) < UM


@pytest.mark.parametrize(("lengths", "match"), [
    ([0.3, np.nan, 0.3, 0.3], "lengths"), ([0.3, np.inf, 0.3, 0.3], "lengths"),
    ([0.3, 0.0, 0.3, 0.3], "lengths"), ([0.3, -0.1, 0.3, 0.3], "lengths"),
    ([0.3, 0.3, 0.3], "lengths"), ([[[0.3] * 4]], "lengths")])
def test_bad_lengths_name_the_argument(lengths, match):
    with pytest.raises(ValueError, match=match):
        _model("paper").solve(lengths)


def test_model_without_robot_says_so():
    robot = paper_robot()
    rng = np.random.default_rng(1)
    pos = _positions(robot, 50, rng)
    L = robot.ik(np.c_[pos, np.zeros((50, 3))])
    model = FKModel(3, "lengths").fit(L, np.c_[pos, np.zeros((50, 3))])
    with pytest.raises(ValueError, match="robot"):
        model.solve(L[0])


def test_commanded_lengths_tilt_and_noise():
    robot = paper_robot()
    rng = np.random.default_rng(0)
    pos = _positions(robot, 200, rng)
    level = robot.ik(np.c_[pos, np.zeros((200, 3))])
    np.testing.assert_allclose(commanded_lengths(robot, pos, rng), level)
    noisy = commanded_lengths(robot, pos, rng, 0.005)
    assert 0.004 < np.std(noisy - level) < 0.006
    with pytest.raises(ValueError, match="positions"):
        commanded_lengths(robot, pos[:, :2], rng)
    with pytest.raises(ValueError, match="domain"):
        domain_lengths(robot, pos, "sideways", rng)


def test_domain_rows_count_statuses_and_wrong_answers():
    ref = np.zeros((4, 6))
    pose = ref.copy()
    pose[1, 0] = 2e-4  # 0.2 mm off, marked exact: wrong
    cases = exact_fk.case_frame("d", ref, ["optimal"] * 3 + ["infeasible"], ref, pose,
                                ["exact", "exact", "neutral", "infeasible"], [1e-5] * 4)
    row = exact_fk.domain_row(cases)
    assert row["exact_pct"] == 50 and row["neutral_pct"] == 25
    assert row["wrong_over_0p1mm"] == 1
    assert row["agree_1um_pct"] == pytest.approx(200 / 3)
    assert row["infeasible_flagged_pct"] == 100
    assert row["median_us"] == pytest.approx(10)
    perf = exact_fk.performance_row([1e-5, 3e-5], [0.1], 5e4, "numpy", 1)
    assert perf["speedup_vs_eq5"] == pytest.approx(0.1 / 2e-5)


def test_cli_exact_prints_pose_status_and_tensions(tmp_path, capsys):
    import json

    from cablefk.cli import main

    model, robot = _model("paper"), paper_robot()
    path = tmp_path / "fk_model.json"
    model.save(path)
    L = robot.ik([0.01, -0.02, 0.08, 0.0, 0.0, 0.0])
    assert main(["fk", "--exact", str(path), *map(str, L)]) == 0
    out = capsys.readouterr().out
    assert "status = exact" in out and "tension = [" in out
    sol = model.solve(L)
    z = float(next(ln for ln in out.splitlines() if ln.startswith("z ")).split()[2])
    assert z == pytest.approx(sol.pose[2] * 1e3, abs=1e-6)
    assert main(["fk", "--exact", "--json", str(path), "0.01", "0.01", "0.01", "0.01"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["status"] == "infeasible" and data["x"] is None


def test_corroboration_needs_both_starts_at_one_minimum_near_the_estimate():
    pose = np.array([[0.01, 0.02, 0.1, 0.1, -0.05, 0.2]])
    yes, no = np.array([True]), np.array([False])

    def refined(p, ok=yes, neutral=no):
        return (np.asarray(p, dtype=float), None, None, ok, neutral)

    assert exact._corroborated(refined(pose), refined(pose), pose)[0]
    # The settler's start at another minimum, or at none: the guards must run.
    other = pose + [[0, 0, 2 * exact.AGREE[0], 0, 0, 0]]
    assert not exact._corroborated(refined(pose), refined(other), pose)[0]
    assert not exact._corroborated(refined(pose), refined(pose, ok=no), pose)[0]
    assert not exact._corroborated(refined(pose, ok=no), refined(pose), pose)[0]
    turned = pose + [[0, 0, 0, 10 * exact.AGREE[1], 0, 0]]
    assert not exact._corroborated(refined(pose), refined(turned), pose)[0]
    # ... unless the minimum is neutral (its angles are not set by the lengths).
    assert exact._corroborated(refined(pose, neutral=yes), refined(turned, neutral=yes), pose)[0]
    # An estimate beyond the trust radius does not corroborate, in position or in angle.
    far = pose + [[1.5 * exact.TRUST_RADIUS[0], 0, 0, 0, 0, 0]]
    assert not exact._corroborated(refined(pose), refined(pose), far)[0]
    tilted = pose + [[0, 0, 0, 0, 0, 1.2 * exact.TRUST_RADIUS[1]]]
    assert not exact._corroborated(refined(pose), refined(pose), tilted)[0]
    assert exact._corroborated(refined(pose, neutral=yes), refined(pose, neutral=yes), tilted)[0]


#: Paper-robot lengths (a 2 mm-off query near the anchors' plane) whose outer balls meet,
#: although no pose fits: no rotation of the rigid EE leaves room for its centre of mass
#: (200,000 random rotations checked by hand; the proof covers them all).
TOO_SHORT_FOR_THE_EE = [0.2406909225, 0.3120883576, 0.3117519369, 0.2230293976]


@pytest.mark.slow  # > 1 s
def test_lengths_too_short_for_the_rigid_ee_are_proved_infeasible():
    from cablefk.physics.balls import lowest_point_in_balls, no_pose_fits, outer_radii

    robot, L = paper_robot(), np.array(TOO_SHORT_FOR_THE_EE)
    assert lowest_point_in_balls(robot.anchors, outer_radii(robot, L))[1]  # eq. 6 cannot tell
    assert lowest_equilibrium(robot, L, starts=4).status != "optimal"
    assert no_pose_fits(robot, L)[0]
    for backend in ("c", "numpy") if exact.BACKEND == "c" else ("numpy",):
        out = exact.solve_exact(robot, L, np.array([[-0.08, -0.01, 0.24, 0, 0, 0]]), backend)
        assert out["status"][0] == "infeasible" and np.all(np.isnan(out["pose"]))
    assert _model("paper").solve(L).status == "infeasible"


@pytest.mark.parametrize("name", ROBOTS_FAST_UNEVEN)
def test_no_pose_fits_never_claims_a_reachable_length_set(name):
    from cablefk.physics.balls import no_pose_fits

    robot = ROBOTS[name]()
    rng = np.random.default_rng(3)
    pos = _positions(robot, 3, rng)
    poses = np.c_[pos, rng.uniform(-0.4, 0.4, (3, 3))]
    # Lengths of real poses, a little longer (slack) or exactly at the pose: a pose fits.
    L = robot.ik(poses) + np.array([[0.0], [1e-4], [0.01]])
    assert not no_pose_fits(robot, L).any()
    # Every cable far too short: outer balls apart, proved at once.
    assert no_pose_fits(robot, 0.2 * L).all()


def test_rotation_vectors_of_the_covering_map_to_their_matrices():
    from scipy.spatial.transform import Rotation

    from cablefk.physics.kkt import _expm_so3  # what no_pose_fits turns its cubes' centres with

    w = np.random.default_rng(0).normal(size=(40, 3)) * 2
    w[0] = 0.0
    np.testing.assert_allclose(_expm_so3(w), Rotation.from_rotvec(w).as_matrix(), atol=1e-12)
