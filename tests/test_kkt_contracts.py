"""The contracts of the KKT refinement (cablefk.physics.kkt) that decide what a rest pose is.

Each test here was written against a bug planted by hand (docs/mutation.md): the second-order
test that must reject an unstable equilibrium, the sign of the equilibrium residual, the
active-set order, and the shift limits.
"""

from __future__ import annotations

import numpy as np
import pytest

from cablefk.model.robot import Robot
from cablefk.physics.kkt import refine, residual, swing_frequencies
from cablefk.physics.statics import lowest_equilibrium

from .conftest import paper_robot

ANCHOR_Z = 1.0
LENGTH = 0.5
ARM = 0.05  # attachment above the centre of mass, m


def pendulum(arm: float = ARM) -> Robot:
    """One cable whose attachment is ``arm`` m above the centre of mass."""
    return Robot(anchors=[[0.0, 0.0, ANCHOR_Z]], attachments=[[0.0, 0.0, arm]], mass=0.5,
                 inertia=[0.001, 0.001, 0.002])


def upright_pose() -> np.ndarray:
    """Rest pose of :func:`pendulum`: centre of mass L + arm below the anchor, level."""
    return np.array([0.0, 0.0, ANCHOR_Z - LENGTH - ARM, 0.0, 0.0, 0.0])


def inverted_pose() -> np.ndarray:
    """The same cable length upside down: balanced (force and torque) but unstable."""
    return np.array([0.0, 0.0, ANCHOR_Z - LENGTH + ARM, np.pi, 0.0, 0.0])


def test_upright_pendulum_is_accepted_with_the_weight_as_tension():
    robot = pendulum()
    pose, tension, taut, ok, neutral = refine(robot, upright_pose(), [[LENGTH]], [[True]])
    assert ok[0] and taut[0, 0]
    np.testing.assert_allclose(pose[0, :3], upright_pose()[:3], atol=1e-9)
    assert tension[0, 0] == pytest.approx(robot.weight, rel=1e-9)
    # Spin about the cable leaves the height unchanged: a neutral minimum.
    assert neutral[0]


def test_inverted_pendulum_is_rejected_by_the_second_order_test():
    """Balanced but a maximum of the height along both tilts: not a rest pose."""
    robot = pendulum()
    start = inverted_pose()
    # It is an equilibrium (zero residual with tension m g) ...
    assert residual(robot, start, [LENGTH], [robot.weight])[0] < 1e-9
    # ... that the refinement must not accept.
    _, tension, taut, ok, neutral = refine(robot, start, [[LENGTH]], [[True]])
    assert not ok[0] and not neutral[0]
    assert not taut[0].any() and np.all(tension[0] == 0.0)


@pytest.mark.parametrize("tilt_deg", [0.0, 0.2])
def test_inverted_pendulum_rejected_from_a_slightly_tilted_start(tilt_deg):
    start = inverted_pose()
    start[4] = np.radians(tilt_deg)
    ok = refine(pendulum(), start, [[LENGTH]], [[True]], max_shift_deg=5.0)[3]
    assert not ok[0]


def test_saddle_of_the_papers_robot_is_rejected():
    """Upside down the paper's EE has its attachments below the centre of mass: unstable."""
    robot = paper_robot()
    pose = np.array([0.0, 0.0, 0.1, 0.0, 0.0, 0.0])
    flipped = pose.copy()
    flipped[3] = np.pi
    good = refine(robot, pose, robot.ik(pose)[None], np.ones((1, robot.n_cables), bool))
    bad = refine(robot, flipped, robot.ik(flipped)[None], np.ones((1, robot.n_cables), bool))
    assert good[3][0]
    # Either the flipped lengths have no balanced pose near the start or it is not a minimum.
    assert not bad[3][0]


def test_residual_is_zero_at_a_known_equilibrium_and_one_without_tension():
    robot = pendulum()
    assert residual(robot, upright_pose(), [LENGTH], [robot.weight])[0] < 1e-12
    # No tension: the whole weight is unbalanced, residual exactly 1 (|net force| / m g).
    assert residual(robot, upright_pose(), [LENGTH], [0.0])[0] == pytest.approx(1.0)
    # Twice the weight pulls up as much as the weight pulls down.
    assert residual(robot, upright_pose(), [LENGTH], [2 * robot.weight])[0] == pytest.approx(1.0)


def test_residual_measures_length_errors_in_millimetres():
    robot = pendulum()
    short = upright_pose()
    short[2] += 2e-4  # taut cable 0.2 mm shorter than its length
    assert residual(robot, short, [LENGTH], [robot.weight])[0] == pytest.approx(0.2, rel=1e-6)
    # A slack cable may be shorter than its length, never longer.
    assert residual(robot, short, [LENGTH], [0.0])[0] == pytest.approx(1.0)
    long = upright_pose()
    long[2] -= 3e-4
    assert residual(robot, long, [LENGTH], [robot.weight])[0] == pytest.approx(0.3, rel=1e-6)


def test_refined_poses_of_the_papers_robot_balance_exactly():
    robot = paper_robot()
    rng = np.random.default_rng(5)
    poses = np.c_[rng.uniform(-0.05, 0.05, (6, 2)), rng.uniform(0.05, 0.15, 6),
                  np.zeros((6, 3))]
    lengths = robot.ik(poses)
    out, tension, taut, ok, _ = refine(robot, poses, lengths, np.ones_like(lengths, bool),
                                       max_shift=0.05, max_shift_deg=30.0)
    assert ok.all()
    assert np.all(tension >= 0) and np.all(tension[~taut] == 0)
    assert residual(robot, out, lengths, tension).max() < 1e-8
    # Slack cables are no longer than their lengths; taut ones exactly at them.
    rho = robot.ik(out)
    assert np.all(rho <= lengths + 1e-9)
    np.testing.assert_allclose(rho[taut], lengths[taut], atol=1e-9)


def test_shift_limits_bound_the_accepted_move():
    """A start 3 mm off the rest pose is accepted with a 5 mm limit, refused with 1 mm."""
    robot = pendulum(arm=0.0)  # point-like: the angles do not matter
    start = np.array([0.003, 0.0, ANCHOR_Z - np.sqrt(LENGTH**2 - 0.003**2), 0.0, 0.0, 0.0])
    near = refine(robot, start, [[LENGTH]], [[True]], max_shift=0.005)
    far = refine(robot, start, [[LENGTH]], [[True]], max_shift=0.001)
    assert near[3][0] and not far[3][0]
    np.testing.assert_allclose(near[0][0, :3], [0, 0, ANCHOR_Z - LENGTH], atol=1e-9)


def test_swing_frequency_of_the_upright_pendulum():
    """Small swings of a point mass on a cable of length l: omega = sqrt(g / l)."""
    robot = Robot(anchors=[[0.0, 0.0, ANCHOR_Z]], attachments=[[0.0, 0.0, 0.0]], mass=0.5,
                  inertia=[1e-9, 1e-9, 1e-9])
    pose = np.array([0.0, 0.0, ANCHOR_Z - LENGTH, 0.0, 0.0, 0.0])
    omega = swing_frequencies(robot, pose, [robot.weight], [True])
    assert omega[-1] == pytest.approx(np.sqrt(robot.gravity / LENGTH), rel=1e-6)


# Starts of the paper's robot, every cable guessed taut, from which the all-taut Newton
# solution has more than one negative tension: dropping the most negative one first (the
# active-set rule) ends at the lowest equilibrium; dropping another first does not.
# Found by search over random poses and lengths (docs/mutation.md).
ACTIVE_SET_CASES = [
    ([0.056201, -0.054382, 0.131728, -0.291614, 0.048649, -0.174459],
     [0.372739, 0.320607, 0.226353, 0.254187], [False, True, True, True]),
    ([0.073891, -0.064619, 0.13203, -0.006308, 0.259495, 0.018617],
     [0.3588, 0.319508, 0.195568, 0.287851], [True, True, True, False]),
    ([-0.044314, 0.063232, 0.134858, 0.297444, 0.193753, 0.273328],
     [0.229519, 0.251889, 0.329435, 0.336316], [True, True, True, False]),
]


@pytest.mark.parametrize("start, lengths, taut", ACTIVE_SET_CASES)
def test_active_set_drops_the_most_negative_tension_first(start, lengths, taut):
    from cablefk.physics.statics import lowest_equilibrium

    robot = paper_robot()
    pose, tension, got_taut, ok, neutral = refine(
        robot, start, [lengths], np.ones((1, 4), bool), max_shift=1.0, max_shift_deg=180.0)
    assert ok[0] and not neutral[0]
    assert got_taut[0].tolist() == taut
    lowest = lowest_equilibrium(robot, lengths, seed=0)
    assert lowest.taut.tolist() == taut
    np.testing.assert_allclose(pose[0], lowest.pose, atol=1e-4)
    assert residual(robot, pose, [lengths], tension)[0] < 1e-8


def six_cable_robot() -> Robot:
    """Six cables whose wrenches span all six directions at the level pose at the origin."""
    ang = np.radians([0, 60, 120, 180, 240, 300])
    anchors = np.c_[0.4 * np.cos(ang), 0.4 * np.sin(ang), np.full(6, 0.5)]
    att_ang = ang + np.radians([20, -20, 20, -20, 20, -20])
    attachments = np.c_[0.05 * np.cos(att_ang), 0.05 * np.sin(att_ang), np.zeros(6)]
    return Robot(anchors=anchors, attachments=attachments, mass=1.0, inertia=[0.01] * 3)


def test_a_fully_constrained_pose_is_a_strict_minimum():
    """Rank 6: no tangent space left, nothing to test, the pose is accepted and not neutral."""
    robot = six_cable_robot()
    rest = np.zeros(6)
    pose, tension, taut, ok, neutral = refine(robot, rest, robot.ik(rest)[None],
                                              np.ones((1, 6), bool))
    assert ok[0] and not neutral[0] and taut[0].all() and np.all(tension > 0)
    np.testing.assert_allclose(pose[0], rest, atol=1e-12)


def test_stable_and_unstable_samples_in_one_batch_are_judged_apart():
    robot = pendulum()
    out = refine(robot, np.vstack([upright_pose(), inverted_pose(), upright_pose()]),
                 np.full((3, 1), LENGTH), np.ones((3, 1), bool))
    assert out[3].tolist() == [True, False, True]
    assert out[4].tolist() == [True, False, True]


def test_six_independent_taut_cables_leave_no_swing():
    robot = six_cable_robot()
    omega = swing_frequencies(robot, np.zeros(6), np.ones(6), np.ones(6, bool))
    assert omega.shape == (0,)
    assert swing_frequencies(robot, np.zeros(6), np.ones(6), np.ones(6, bool)[::-1]).size == 0


def test_residual_counts_the_length_error_of_a_lightly_loaded_taut_cable():
    """Taut means any positive tension, however small (here 0.05 kg hangs from it)."""
    robot = Robot(anchors=[[0.0, 0.0, ANCHOR_Z]], attachments=[[0.0, 0.0, 0.0]], mass=0.05,
                  inertia=[1e-6] * 3)
    short = np.array([0.0, 0.0, ANCHOR_Z - LENGTH + 2e-4, 0.0, 0.0, 0.0])
    assert robot.weight < 1.0
    assert residual(robot, short, [LENGTH], [robot.weight])[0] == pytest.approx(0.2, rel=1e-6)


@pytest.mark.parametrize("arm", [[0.0, 1e-3, 0.0], [1e-3, 0.0, 0.0]])
def test_residual_scales_torques_by_weight_times_a_millimetre(arm):
    """A vertical cable 1 mm beside the centre of mass carrying the weight: torque m g 1 mm."""
    robot = Robot(anchors=[[arm[0], arm[1], ANCHOR_Z]], attachments=[arm], mass=0.5,
                  inertia=[0.001] * 3)
    pose = np.array([0.0, 0.0, ANCHOR_Z - LENGTH, 0.0, 0.0, 0.0])
    assert residual(robot, pose, [LENGTH], [robot.weight])[0] == pytest.approx(1.0, rel=1e-9)


def strict_start(turn_deg: float = 0.0, move_mm: float = 0.0):
    """All-taut rest pose of the paper's robot (strict minimum) and a start off it."""
    robot = paper_robot()
    rest = np.array([0.0, 0.0, 0.1, 0.0, 0.0, 0.0])
    start = rest.copy()
    start[4] += np.radians(turn_deg)
    start[0] += move_mm * 1e-3
    return robot, rest, start, robot.ik(rest)[None]


@pytest.mark.parametrize("turn_deg, move_mm, accepted", [
    (0.6, 0.0, True), (1.5, 0.0, False), (0.0, 0.6, True), (0.0, 1.5, False)])
def test_default_shift_limits_are_one_millimetre_and_one_degree(turn_deg, move_mm, accepted):
    robot, rest, start, lengths = strict_start(turn_deg, move_mm)
    pose, _, taut, ok, neutral = refine(robot, start, lengths, np.ones_like(lengths, bool))
    assert ok[0] == accepted
    if accepted:
        assert not neutral[0] and taut[0].all()
        np.testing.assert_allclose(pose[0], rest, atol=1e-9)


def test_taut_flags_as_integers_and_a_bad_row_leave_the_others_alone():
    robot, rest, start, lengths = strict_start(0.3)
    starts = np.vstack([start, np.full(6, np.nan), start, [np.nan, *start[1:]]])
    L = np.repeat(lengths, 4, axis=0)
    as_bool = refine(robot, starts, L, np.ones((4, 4), bool))
    as_int = refine(robot, starts, L, np.ones((4, 4), int))
    assert as_bool[3].tolist() == [True, False, True, False]
    for a, b in zip(as_bool, as_int, strict=True):
        np.testing.assert_array_equal(a, b)


def test_a_start_without_taut_cables_is_not_refined_and_not_ok():
    """Nothing to solve for: the input pose comes back, not accepted, with no tension."""
    robot, rest, start, lengths = strict_start(0.3)
    pose, tension, taut, ok, neutral = refine(robot, start, lengths, np.zeros((1, 4), bool))
    assert not ok[0] and not neutral[0] and not taut.any() and np.all(tension == 0)
    np.testing.assert_allclose(pose[0], start, atol=1e-12)


def _paper_rest(taut_idx, mass=None):
    """Rest pose of the paper's robot hanging from the cables ``taut_idx`` (the others 1 m
    longer, slack), from eq. 5; the robot itself (its mass optionally replaced)."""
    robot = paper_robot()
    lengths = robot.ik([0.0, 0.0, 0.1, 0.0, 0.0, 0.0])
    lengths[[i for i in range(4) if i not in taut_idx]] += 1.0
    eq = lowest_equilibrium(robot, lengths, starts=8, seed=0)
    if mass is not None:
        robot = Robot(anchors=robot.anchors, attachments=robot.attachments, mass=mass,
                      inertia=np.asarray(robot.inertia) * mass / robot.mass)
    return robot, eq.pose, lengths, eq.taut


def test_neutral_and_strict_minima_of_one_rank_in_one_batch_are_judged_apart():
    """Two taut cables each. On the diagonal pair (0, 2) the attachment line passes through
    the centre of mass: the EE turns about it without changing height (neutral). On the
    adjacent pair (0, 1) it hangs 1 cm below that line, a pendulum (strict). The strictness
    of a row must not depend on the other rows of the batch with the same rank."""
    robot, diag, l_diag, t_diag = _paper_rest([0, 2])
    _, adj, l_adj, t_adj = _paper_rest([0, 1])
    assert t_diag.tolist() == [True, False, True, False]
    assert t_adj.tolist() == [True, True, False, False]
    alone = [refine(robot, p[None], lv[None], t[None])[4][0]
             for p, lv, t in ((diag, l_diag, t_diag), (adj, l_adj, t_adj))]
    assert alone == [True, False]
    pose, tension, taut, ok, neutral = refine(robot, np.array([diag, adj, diag]),
                                              np.array([l_diag, l_adj, l_diag]),
                                              np.array([t_diag, t_adj, t_diag]))
    assert ok.tolist() == [True, True, True]
    assert neutral.tolist() == [True, False, True]
    assert taut.tolist() == [t_diag.tolist(), t_adj.tolist(), t_diag.tolist()]


@pytest.mark.parametrize("mass", [1e-5, 1e-7])
def test_the_neutral_flag_does_not_depend_on_the_unit_of_mass(mass):
    """The same geometry 10 mg / 0.1 mg light: every eigenvalue of the reduced Hessian scales
    with the weight, so the second-order verdicts must stay those of the 0.6 kg robot (all
    four taut: strict; two diagonal cables: neutral; two adjacent: strict)."""
    cases = [_paper_rest(idx) for idx in ([0, 1, 2, 3], [0, 2], [0, 1])]
    poses = np.array([c[1] for c in cases])
    lengths = np.array([c[2] for c in cases])
    taut = np.array([c[3] for c in cases])
    heavy = refine(cases[0][0], poses, lengths, taut)
    light_robot = _paper_rest([0, 1, 2, 3], mass)[0]
    light = refine(light_robot, poses, lengths, taut)
    assert heavy[3].tolist() == [True] * 3 and heavy[4].tolist() == [False, True, False]
    assert light[3].tolist() == heavy[3].tolist()
    assert light[4].tolist() == heavy[4].tolist()
    np.testing.assert_allclose(light[0], heavy[0], atol=1e-9)
    np.testing.assert_allclose(light[1], heavy[1] * mass / cases[0][0].mass, rtol=1e-6)


# Starts of the paper's robot with one cable guessed taut, from which the one-cable Newton
# solution leaves two or more slack cables overlong: adding the most overlong one first
# (the active-set rule) ends at the lowest equilibrium; picking another (e.g. by rho + L
# instead of rho - L) does not converge to an accepted pose. Found by search over random
# poses, lengths up to 3 cm longer than their IK lengths and perturbed starts, comparing the
# refinement with and without the changed rule (docs/mutation.md).
ADD_ORDER_CASES = [
    ([0.058733, -0.057785, 0.100664, 0.006152, -0.222855, 0.163865],
     [0.38081, 0.350961, 0.237806, 0.302203], [True, False, False, False]),
    ([0.075824, -0.083814, 0.108773, -0.099912, -0.127236, 0.264176],
     [0.4105, 0.369989, 0.235692, 0.305335], [True, False, False, False]),
    ([-0.043417, 0.058372, 0.105004, 0.416742, 0.379619, 0.157973],
     [0.234004, 0.307772, 0.396119, 0.354655], [False, False, True, False]),
]


@pytest.mark.parametrize("start, lengths, guess", ADD_ORDER_CASES)
def test_active_set_adds_the_most_overlong_cable_first(start, lengths, guess):
    robot = paper_robot()
    pose, tension, taut, ok, neutral = refine(robot, start, [lengths], [guess],
                                              max_shift=1.0, max_shift_deg=180.0)
    assert ok[0] and not neutral[0]
    lowest = lowest_equilibrium(robot, lengths, seed=0)
    assert taut[0].tolist() == lowest.taut.tolist() and taut[0].sum() == 3
    np.testing.assert_allclose(pose[0], lowest.pose, atol=1e-4)
    assert residual(robot, pose, [lengths], tension)[0] < 1e-8


def test_iteration_count_and_step_limit_reach_newton():
    """``iters`` and ``step_limit`` are the caller's: one Newton step from 0.6 deg off, or
    25 steps of at most 10 um from 0.6 mm off, cannot reach the rest pose; the defaults do."""
    robot, rest, start, lengths = strict_start(0.6)
    taut = np.ones_like(lengths, bool)
    assert refine(robot, start, lengths, taut)[3][0]
    assert not refine(robot, start, lengths, taut, iters=1)[3][0]
    assert refine(robot, start, lengths, taut, iters=2)[3][0]  # quadratic: two steps do
    robot, rest, start, lengths = strict_start(move_mm=0.6)
    assert not refine(robot, start, lengths, taut, step_limit=(1e-5, 1e-5))[3][0]
    pose, _, _, ok, _ = refine(robot, start, lengths, taut, step_limit=(1e-3, 0.1))
    assert ok[0]
    np.testing.assert_allclose(pose[0], rest, atol=1e-9)


def test_a_row_newton_cannot_solve_leaves_the_others_converged():
    """Lengths halved (no pose has all four cables taut and balanced) do not converge; the
    good rows beside them must converge as alone (each row's own residual decides)."""
    robot, rest, start, lengths = strict_start(0.6)
    pose, _, taut, ok, _ = refine(robot, np.vstack([start, start, start]),
                                  np.vstack([lengths, 0.5 * lengths, lengths]),
                                  np.ones((3, 4), bool))
    assert ok.tolist() == [True, False, True]
    np.testing.assert_allclose(pose[[0, 2]], [rest, rest], atol=1e-9)


def balanced_on_a_line(mass: float = 0.5) -> tuple[Robot, np.ndarray, np.ndarray]:
    """Cables 1 and 2 hold the EE at attachments 3 cm below its centre of mass, so it is
    balanced on that line (level, at rest in force and torque) but tips over about it: a
    saddle of eq. 5. Cable 0, vertical above a third attachment, is 5 cm slack; were it at
    its length it would block the tipping (this is what makes it a saddle, not a minimum,
    only while cable 0 stays out of the active set)."""
    robot = Robot(anchors=[[0.0, 0.05, 1.0], [-0.3, 0.0, 1.0], [0.3, 0.0, 1.0]],
                  attachments=[[0.0, 0.05, 0.0], [-0.05, 0.0, -0.03], [0.05, 0.0, -0.03]],
                  mass=mass, inertia=np.array([0.001, 0.001, 0.002]) * mass / 0.5)
    pose = np.array([0.0, 0.0, 0.5, 0.0, 0.0, 0.0])
    lengths = robot.ik(pose)
    lengths[0] += 0.05
    return robot, pose, lengths


def test_a_saddle_beside_a_slack_cable_is_rejected():
    robot, pose, lengths = balanced_on_a_line()
    assert residual(robot, pose, [lengths], [0.0, 2.711648, 2.711648])[0] < 1e-5
    _, tension, taut, ok, neutral = refine(robot, pose, [lengths], [[False, True, True]])
    assert not ok[0] and not neutral[0] and not taut.any()
    # Next to a row of the same robot whose active set grows (from cable 1 alone, cable 2
    # comes out overlong and is added) the verdict is the same.
    out = refine(robot, np.vstack([pose, pose]), np.vstack([lengths, lengths]),
                 [[False, True, True], [False, True, False]])
    assert not out[3][0] and not out[2][0].any()


@pytest.mark.parametrize("mass", [1e-3, 1e-5])
def test_a_light_saddle_is_rejected_too(mass):
    """The same saddle 1 g / 10 mg light: its negative curvature scales with the weight, and
    so must the tolerance of the second-order test."""
    robot, pose, lengths = balanced_on_a_line(mass)
    _, _, taut, ok, neutral = refine(robot, pose, [lengths], [[False, True, True]])
    assert not ok[0] and not neutral[0] and not taut.any()


@pytest.mark.parametrize("start, lengths, taut", ACTIVE_SET_CASES[:1])
def test_the_active_set_of_a_light_robot_is_that_of_the_heavy_one(start, lengths, taut):
    """1 mg instead of 0.6 kg: tensions scale with the weight, so the tolerance below which a
    tension counts as negative (and its cable is dropped) must scale with it too."""
    heavy = paper_robot()
    light = Robot(anchors=heavy.anchors, attachments=heavy.attachments, mass=1e-6,
                  inertia=np.asarray(heavy.inertia) * 1e-6 / heavy.mass)
    args = (start, [lengths], np.ones((1, 4), bool))
    ref = refine(heavy, *args, max_shift=1.0, max_shift_deg=180.0)
    pose, tension, got_taut, ok, neutral = refine(light, *args, max_shift=1.0,
                                                  max_shift_deg=180.0)
    assert ok[0] and not neutral[0]
    assert got_taut[0].tolist() == taut == ref[2][0].tolist()
    np.testing.assert_allclose(pose[0], ref[0][0], atol=1e-9)
    np.testing.assert_allclose(tension[0], ref[1][0] * light.mass / heavy.mass, rtol=1e-6,
                               atol=1e-18)


def test_step_limit_caps_moves_and_turns_separately_per_row():
    """Damped Newton: ``step_limit=(m, rad)`` caps each row's move by the first and its turn
    (about all three axes) by the second. Of a start 0.6 mm off (row 0) and two 0.6 deg off
    (row 1 about y, row 2 about x), 25 steps of 10 um cannot bring back row 0 but the others
    (which barely move); 25 turns of 1e-5 rad cannot bring back rows 1 and 2 but row 0."""
    robot, rest, moved, lengths = strict_start(move_mm=0.6)
    _, _, turned, _ = strict_start(turn_deg=0.6)
    tilted = rest + [0.0, 0.0, 0.0, np.radians(0.6), 0.0, 0.0]
    starts, L = np.vstack([moved, turned, tilted]), np.repeat(lengths, 3, axis=0)
    taut = np.ones((3, 4), bool)
    assert refine(robot, starts, L, taut, step_limit=(1e-5, 1.0))[3].tolist() == [
        False, True, True]
    assert refine(robot, starts, L, taut, step_limit=(1.0, 1e-5))[3].tolist() == [
        True, False, False]
    # Undamped, and row 0 damped for its first three steps: ten iterations are plenty (a
    # step is shortened only where it exceeds the cap, never elsewhere).
    for limit in ((1e-3, 0.1), (2e-4, 1.0)):
        pose, _, _, ok, _ = refine(robot, starts, L, taut, step_limit=limit, iters=10)
        assert ok.tolist() == [True, True, True]
        np.testing.assert_allclose(pose, [rest, rest, rest], atol=1e-9)


def test_a_neutral_minimum_is_accepted_whatever_it_turned():
    """``refine``: at a neutral minimum the angles are not set by the lengths, so the rotation
    shift is not checked (only the COM's). Two attachments on a line through the COM: the EE
    spins freely about that line. From a start turned 5 deg (the limit is 1 deg) the refined
    pose is accepted, flagged neutral, both cables loaded."""
    robot = Robot(anchors=[[-0.3, 0, 0.5], [0.3, 0, 0.5]],
                  attachments=[[-0.05, 0, 0], [0.05, 0, 0]], mass=1.0,
                  inertia=[0.001, 0.002, 0.002])
    rest = np.array([0.0, 0.0, 0.1, 0.0, 0.0, 0.0])
    start = rest + [0, 0, 0, 0, 0, np.radians(5.0)]
    pose, ten, taut, ok, neutral = refine(robot, start[None], robot.ik(rest[None]),
                                          np.ones((1, 2), bool))
    assert ok[0] and neutral[0]
    assert taut[0].all() and np.all(ten[0] > 0)
    np.testing.assert_allclose(pose[0, :3], rest[:3], atol=1e-9)


@pytest.mark.parametrize("phi", [0.7, -1.9])
def test_swing_frequencies_do_not_depend_on_where_the_world_is_turned(phi):
    """Turning the whole robot (its anchors) about the vertical turns its rest pose with it
    and changes no frequency: the rotational mass matrix is the inertia in the world frame,
    ``R I R^T``. Anisotropic inertia and a rest pose turned about z, so a body-frame
    inertia would show."""
    from cablefk.model.robot import angles_from_rotation, rotation

    base = paper_robot()
    robot = base.replace(inertia=[1e-4, 2e-4, 2.5e-4])
    lengths = robot.ik(np.array([0.0, 0.0, 0.05, 0.0, 0.0, 0.6]))
    eq = lowest_equilibrium(robot, lengths, starts=4, seed=0)
    turn = rotation(np.array([0.0, 0.0, phi]))
    turned = robot.replace(anchors=robot.anchors @ turn.T)
    pose = np.r_[turn @ eq.pose[:3], angles_from_rotation(turn @ rotation(eq.pose[3:]))]
    np.testing.assert_allclose(turned.ik(pose), robot.ik(eq.pose), atol=1e-12)
    np.testing.assert_allclose(swing_frequencies(turned, pose, eq.tension, eq.taut),
                               swing_frequencies(robot, eq.pose, eq.tension, eq.taut),
                               rtol=1e-9, atol=1e-9)
