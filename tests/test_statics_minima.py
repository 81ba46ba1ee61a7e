"""Several minima, failed solves and the result fields of eq. 5 (statics.lowest_equilibrium).

Written against mutants that survived the fast suite (docs/mutation.md): the tests' other
length sets have one minimum, so which of several is "lowest", how the starts are counted
per minimum, ``unique_lowest``, the SLSQP multipliers (``dual_tension``) and the ``"failed"``
result (no start converged) were never compared with an expectation.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from cablefk.model.robot import rotation
from cablefk.physics import statics

from .conftest import paper_robot, uneven_robot

# Lengths of tests.conftest.uneven_robot with two local minima of eq. 5, 2.66 mm apart in
# height, both with all four cables taut. Found with the library: random poses (COM 0.1-0.4 m
# below the lowest anchor, angles within 0.8 rad) through robot.ik, then
# lowest_equilibrium(starts=20, seed=k, params=StaticsParams(start_angle=pi)) until
# n_local_minima > 1 with a height gap above the tolerance (rng seed 3, sample k=47; the
# uniqueness study, cablefk.physics.uniqueness, counts such sets). The minima below are that
# run's, rounded to 0.1 mm / 0.1 mrad; SLSQP started at each converges to it.
LENGTHS = np.array([0.38278665151140806, 0.43588926775153686, 0.3009748992541869,
                    0.27634683119563375])
LOWER = np.array([-0.0532, -0.0858, 0.1379, 0.4986, 0.7588, 0.1639])
HIGHER = np.array([-0.0563, -0.0800, 0.1406, -1.0588, -0.3394, 0.1985])
GAP = 0.1406 - 0.1379  # m, about


def _solve(starts, params=None):
    return statics.lowest_equilibrium(uneven_robot(), LENGTHS, starts=np.array(starts),
                                      params=params)


def test_two_minima_are_reported_lowest_first_with_their_start_counts():
    robot = uneven_robot()
    # The higher minimum is reached from the first and the third start, the lower from the
    # second: the result must not depend on the order of the starts.
    starts = [HIGHER, LOWER, HIGHER + [0.002, 0.0, 0.001, 0.02, 0.0, 0.0]]
    t0 = time.perf_counter()
    res = _solve(starts)
    elapsed = time.perf_counter() - t0
    assert res.status == statics.OPTIMAL
    assert res.n_converged == 3
    assert res.n_local_minima == 2
    assert res.minima.shape == (2, 6)
    np.testing.assert_allclose(res.minima[0], LOWER, atol=2e-4)
    np.testing.assert_allclose(res.minima[1], HIGHER, atol=2e-4)
    assert res.minima[1, 2] - res.minima[0, 2] == pytest.approx(GAP, abs=1e-4)
    np.testing.assert_array_equal(res.minima_counts, [1, 2])
    assert res.minima_counts.dtype.kind == "i"
    assert res.unique_lowest
    # The reported pose, taut set and tensions are the lower minimum's.
    np.testing.assert_array_equal(res.pose, res.minima[0])
    np.testing.assert_array_equal(res.taut, [True] * 4)
    expected = statics.static_tensions(robot, res.pose[:3], rotation(res.pose[3:]), res.taut)
    np.testing.assert_allclose(res.tension, expected, rtol=1e-9)
    assert res.residual < 1e-5
    assert 0.0 < res.seconds <= elapsed


def test_tensions_and_multipliers_are_the_lowest_minimums_own():
    """``tension`` (wrench balance) and ``dual_tension`` (``m g mu``) agree, in Newtons.

    The higher minimum's tensions differ (cable 1: 0.01 N there, 0.52 N at the lower one),
    so a result mixing up the two minima, or multipliers not scaled by the weight, shows.
    """
    robot = uneven_robot()
    res = _solve([HIGHER, LOWER])
    lower_only = _solve([LOWER])
    higher_only = _solve([HIGHER])
    np.testing.assert_allclose(res.tension, [0.5197, 6.3699, 2.4868, 8.6370], atol=2e-3)
    np.testing.assert_allclose(res.dual_tension, res.tension, rtol=1e-4, atol=1e-5)
    np.testing.assert_allclose(res.dual_tension, lower_only.dual_tension, rtol=1e-5)
    np.testing.assert_allclose(higher_only.tension, [0.0112, 7.1254, 2.1587, 9.0627], atol=2e-3)
    np.testing.assert_allclose(higher_only.dual_tension, higher_only.tension, rtol=1e-3,
                               atol=1e-5)
    # The tensions carry the weight: their vertical components sum to m g.
    u = robot.anchors - (res.pose[:3] + robot.attachments @ rotation(res.pose[3:]).T)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    assert res.dual_tension @ u[:, 2] == pytest.approx(robot.weight, rel=1e-4)


def test_a_second_minimum_within_the_height_tolerance_is_a_tie():
    res = _solve([HIGHER, LOWER], statics.StaticsParams(minima_height_tol=0.01))
    assert res.n_local_minima == 2 and not res.unique_lowest
    res = _solve([HIGHER, LOWER], statics.StaticsParams(minima_height_tol=0.002))
    assert res.unique_lowest
    # One minimum only (both starts end in it): unique.
    res = _solve([LOWER, LOWER + [0.001, 0.0, 0.0, 0.01, 0.0, 0.0]],
                 statics.StaticsParams(minima_height_tol=0.01))
    assert res.n_local_minima == 1 and res.unique_lowest
    np.testing.assert_array_equal(res.minima_counts, [2])


def test_no_converged_start_gives_the_failed_result():
    """One SLSQP iteration cannot converge: every start fails, the result says so."""
    robot = uneven_robot()
    t0 = time.perf_counter()
    res = statics.lowest_equilibrium(robot, LENGTHS, starts=3, seed=0,
                                     params=statics.StaticsParams(maxiter=1))
    elapsed = time.perf_counter() - t0
    assert res.status == "failed"
    assert res.n_converged == 0 and res.n_local_minima == 0
    assert res.pose.shape == (6,) and np.all(np.isnan(res.pose))
    assert res.taut.shape == (4,) and not res.taut.any()
    assert res.tension.shape == (4,) and np.all(np.isnan(res.tension))
    assert res.dual_tension.shape == (4,) and np.all(np.isnan(res.dual_tension))
    assert np.isnan(res.residual)
    assert res.minima.shape == (0, 6) and res.minima_counts.shape == (0,)
    assert not res.unique_lowest
    assert 0.0 < res.seconds <= elapsed


def test_infeasible_lengths_report_their_solve_time():
    t0 = time.perf_counter()
    res = statics.lowest_equilibrium(paper_robot(), np.full(4, 0.05), starts=3)
    elapsed = time.perf_counter() - t0
    assert res.status == statics.INFEASIBLE
    assert res.taut.shape == (4,) and res.minima.shape == (0, 6)
    assert 0.0 < res.seconds <= elapsed


def test_start_orientations_without_a_position_fall_back_to_the_bound_point():
    """Level lengths 6 cm below the anchors: several random start orientations admit no
    position (the SOCP is infeasible); those starts begin at the outer balls' lowest point,
    from where SLSQP converges too: all eight starts end in the level pose."""
    robot = paper_robot()
    level = np.array([0.0, 0.0, 0.2, 0.0, 0.0, 0.0])
    t0 = time.perf_counter()
    res = statics.lowest_equilibrium(robot, robot.ik(level), starts=8, seed=0)
    elapsed = time.perf_counter() - t0
    assert res.status == statics.OPTIMAL
    assert res.pose[2] == pytest.approx(0.2, abs=1e-6)
    np.testing.assert_allclose(res.pose[:3], level[:3], atol=1e-6)
    assert res.n_converged == 8 and res.n_local_minima == 1
    np.testing.assert_array_equal(res.minima_counts, [8])
    assert 0.0 < res.seconds <= elapsed
