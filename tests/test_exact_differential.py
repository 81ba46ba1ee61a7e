"""Differential test: the compiled exact FK (physics/_exactfk.c) against its numpy path.

``solve_exact(robot, L, estimate, "c")`` and ``solve_exact(..., "numpy")`` run the same
algorithm (module doc of :mod:`cablefk.physics.exact`): the estimate's and the settler's
starts, the tilted guards unless the first two *corroborate* each other within
``exact.TRUST_RADIUS`` of the estimate, the retry and the safety net. On every query they
must give the same answer. Seeded random queries on the robots of ``tests/conftest.py`` (the
paper's robot of config.yaml, the 3-cable and the uneven 4-cable robot, the robots of the
smoke configs): lengths from random poses (angles up to 0.8 rad, so the uneven robot has
several minima) with up to 3 mm of noise, estimates 1-5 cm and 10-30 deg off, and lengths
near infeasibility (every cable shortened to within 0.5 mm of where the outer balls of eq. 6
stop meeting).

How the comparison decides (:func:`assert_same_answers`), where the paths may legitimately
differ:

- statuses must be equal;
- **heights** of every solved answer within :data:`Z_TOL` (1e-9 m, about
  ``exact.HEIGHT_TIE``): the answer is the *lowest* minimum reached, so a path that stops in
  a higher one differs here;
- when the heights tie but the positions differ by more than ``exact.AGREE`` (two distinct
  minima tied in height within ``HEIGHT_TIE``: which is kept depends on noise-level height
  differences) only the heights are compared; such ties are counted and must stay rare;
- **neutral** answers (a family of minima: the angles are not set by the lengths): the paths
  may land on different members of the family, so the landed pose is not compared; the
  returned representative (the family's most level pose) is a function of the family alone,
  and is compared like an exact pose (position, rotation within :data:`ANGLE_TOL`; measured
  3e-8 rad apart at most);
- exact answers of the same minimum: position within :data:`POS_TOL`, the rotation within
  :data:`ANGLE_TOL`, tensions within :data:`TENSION_TOL` of the weight, taut sets equal;
- infeasible: both NaN poses; failed: the compiled path hands those to the numpy path, so
  they are equal by construction; hence also: the compiled loop itself (``_exactfk.solve``,
  before that hand-over) may leave at most :data:`RESCUED` of the queries failed, or a
  compiled bug that fails every query would pass as "equal".

Catching a wrong corroboration (the planted bug of issue 24: the trust radius tested on the
wrong distance, so the compiled path skipped the guards for an estimate > 2 cm off and
answered "exact" at a minimum 1.16 mm higher; it showed once in 12,000 plain random queries).
Plain random queries rarely hit it, since it needs lengths with two minima, an estimate in
the basin of the higher one, and a settler start that agrees with it. :data:`TRAPS` are such
length sets of the uneven robot with their higher minimum; the fast tier draws estimates
around that higher minimum, most of them beyond the trust radius in position (1-5 cm, 10-30
deg) or in angle (0.2-1.8 cm, 50-80 deg): about 40 % of them expose the planted bug (measured
with it emulated by a huge position trust radius), 36 % a trust angle that is not tested.
The full sweep (marker ``sweep``: ``make test-sweep``, which ``.ci/run`` and ``make mutation-c``
run; ``make test`` does not) runs thousands of plain random queries per robot.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from cablefk.model.robot import Robot, rotation, rotation_angle
from cablefk.physics import exact
from cablefk.physics.balls import lowest_point_in_balls, outer_radii
from tests.conftest import ROBOTS, ROBOTS_FAST_UNEVEN, fast_tier_runs

pytestmark = pytest.mark.skipif(exact.BACKEND != "c", reason="the compiled extension is not built")

#: Height agreement of two solved answers, m (the tie tolerance of the solver, exact.HEIGHT_TIE,
#: plus float noise of two implementations of one Newton iteration).
Z_TOL = 1e-9
#: Position, rotation (rad) and tension (fraction of the weight) agreement of one minimum.
POS_TOL, ANGLE_TOL, TENSION_TOL = 1e-8, 1e-6, 1e-6
#: Largest share of queries the compiled loop may leave to the numpy path (``"failed"`` there,
#: solved by the numpy path).
RESCUED = 0.02

#: Length sets (m) of ``tests.conftest.uneven_robot`` with two strict minima, and the higher
#: one (pose, m and rad), whose basin holds both the estimate and the settler's start. Found
#: with the compiled path: 10,000 random poses (COM as :func:`_positions`, angles uniform in
#: +-1.2 rad, seed 7) through ``robot.ik``, each solved from the IK pose with the guards
#: forced (``exact.TRUST_RADIUS = (0, 0)``) and with corroboration always accepted
#: (``(1e3, pi)``); these are the 6 sets where the two answers differed (the second's is the
#: higher minimum, 0.002-1.5 mm above the lowest), rounded to 0.1 nm / 0.1 nrad.
TRAPS = [
    ([0.3485565927, 0.4551861411, 0.3386501044, 0.2835843077],
     [-0.0898017011, -0.0548755608, 0.1194278336, -0.4467996553, 0.0951630778, -0.0146013722]),
    ([0.4555599275, 0.3646996272, 0.404634485, 0.5757023805],
     [0.1197509074, 0.0747109985, 0.0027448578, 0.8197204434, -0.6212083871, -0.1948292284]),
    ([0.3706489074, 0.498004578, 0.3630119476, 0.2877078734],
     [-0.1112688057, -0.0662891818, 0.0896099974, -0.7105016854, 0.1754603206, -0.0087267384]),
    ([0.4268617174, 0.4097578828, 0.3394715484, 0.4574335938],
     [0.0465296356, -0.0128099878, 0.0295401491, 0.1198194324, -0.2700879408, -0.0079749194]),
    ([0.4376284964, 0.5354799475, 0.3464842011, 0.276299721],
     [-0.1006357323, -0.1277975278, 0.0801988249, -0.3458178836, 0.9039733063, -0.3075144289]),
    ([0.3406292436, 0.4741156023, 0.3503466098, 0.2393141657],
     [-0.1239802071, -0.0664741152, 0.1457183624, -0.680467736, 0.1005792614, 0.0086645173]),
]


def _positions(robot: Robot, count: int, rng: np.random.Generator) -> np.ndarray:
    """``(count, 3)`` COM positions in the middle of the space below the anchors."""
    lo, hi = robot.anchors.min(axis=0), robot.anchors.max(axis=0)
    centre, half = 0.5 * (lo + hi), 0.3 * (hi - lo)
    z = lo[2] - 0.2 + 0.08 * rng.uniform(-1, 1, count)
    return np.c_[centre[:2] + half[:2] * rng.uniform(-1, 1, (count, 2)), z]


def _off(poses: np.ndarray, rng: np.random.Generator, cm: tuple[float, float] = (1.0, 5.0),
         deg: tuple[float, float] = (10.0, 30.0)) -> np.ndarray:
    """Estimates ``cm`` cm away in a random direction, turned ``deg`` about a random axis."""
    m = len(poses)
    d = rng.normal(size=(m, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    axis = rng.normal(size=(m, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    out = poses.copy()
    out[:, :3] += d * rng.uniform(*cm, (m, 1)) / 100
    out[:, 3:] += axis * np.radians(rng.uniform(*deg, (m, 1)))
    return out


def _near_infeasible(robot: Robot, L: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Each row shortened by a common amount to within 0.5 mm (either side) of the shift
    where the outer balls of eq. 6 stop meeting (bisection): just feasible for the balls
    (the rigid EE may still not fit) or just infeasible."""
    lo, hi = np.zeros(len(L)), L.min(axis=1) - 1e-3
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        _, meets = lowest_point_in_balls(robot.anchors, outer_radii(robot, L - mid[:, None]))
        lo, hi = np.where(meets, mid, lo), np.where(meets, hi, mid)
    return L - (lo + rng.uniform(-5e-4, 5e-4, len(L)))[:, None]


def random_queries(robot: Robot, count: int, seed: int, tight: int
                   ) -> tuple[np.ndarray, np.ndarray]:
    """``count`` seeded queries ``(L, estimate)``: lengths of random poses (angles up to 0.8
    rad) plus 0-3 mm noise per cable, estimates 1-5 cm and 10-30 deg off the pose (3 in 4 of
    them beyond the trust radius of 2 cm); ``tight`` of them shortened to near infeasibility
    (each of those that the balls do not prove infeasible costs ~0.5 s per path: the
    covering proof of ``balls.no_pose_fits``, on the numpy path for both)."""
    rng = np.random.default_rng(seed)
    poses = np.c_[_positions(robot, count, rng), rng.uniform(-0.8, 0.8, (count, 3))]
    L = robot.ik(poses) + rng.uniform(-0.003, 0.003, (count, robot.n_cables))
    est = _off(poses, rng)
    rows = rng.choice(count, tight, replace=False)
    L[rows] = _near_infeasible(robot, L[rows], rng)
    return L, est


def trap_queries(per_trap: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Queries of :data:`TRAPS` around the higher minimum: two in three estimates 1-5 cm and
    10-30 deg off (mostly beyond the position part of the trust radius), one in three 0.2-1.8
    cm and 50-80 deg off (within the position part, beyond the angle part, 45 deg); every
    other query's lengths perturbed by up to 0.2 mm (a neighbourhood of the trap)."""
    rng = np.random.default_rng(seed)
    L = np.repeat(np.array([t[0] for t in TRAPS]), per_trap, axis=0)
    high = np.repeat(np.array([t[1] for t in TRAPS]), per_trap, axis=0)
    jitter = rng.uniform(-2e-4, 2e-4, L.shape) * (np.arange(len(L)) % 2 == 1)[:, None]
    est = _off(high, rng)
    turned = np.arange(len(L)) % 3 == 2
    est[turned] = _off(high[turned], rng, cm=(0.2, 1.8), deg=(50.0, 80.0))
    return L + jitter, est


def assert_same_answers(robot: Robot, c: dict, py: dict, max_ties: float = 0.01) -> dict:
    """The decision rule of the module doc; returns counts per case (for the report)."""
    status = c["status"]
    bad = np.flatnonzero(status != py["status"])
    assert bad.size == 0, f"statuses differ at rows {bad[:10]}: {status[bad[:10]]} (compiled) " \
        f"vs {py['status'][bad[:10]]} (numpy)"
    solved = np.isin(status, ("exact", "neutral"))
    dz = np.abs(c["pose"][:, 2] - py["pose"][:, 2])
    worst = np.flatnonzero(solved & ~(dz <= Z_TOL))
    assert worst.size == 0, (f"heights differ at rows {worst[:10]}: compiled - numpy = "
                             f"{(c['pose'][worst[:10], 2] - py['pose'][worst[:10], 2])} m")
    dpos = np.linalg.norm(c["pose"][:, :3] - py["pose"][:, :3], axis=1)
    tied = solved & (dpos > exact.AGREE[0])  # other minimum of the same height (Z_TOL)
    assert tied.sum() <= max_ties * max(1, solved.sum()), f"{tied.sum()} tied answers"
    same = solved & ~tied
    far = np.flatnonzero(same & ~(dpos <= POS_TOL))
    assert far.size == 0, f"positions differ at rows {far[:10]}: {dpos[far[:10]]} m"
    # Exact: one rotation. Neutral: the representative of the family (its most level pose, a
    # function of the family, not of the member a path landed on: measured within 3e-8 rad).
    turn = rotation_angle(np.swapaxes(rotation(c["pose"][same, 3:]), 1, 2)
                          @ rotation(py["pose"][same, 3:]))
    assert np.all(turn <= ANGLE_TOL), f"rotations differ by up to {turn.max()} rad"
    np.testing.assert_allclose(c["tension"][same], py["tension"][same],
                               atol=TENSION_TOL * robot.weight)
    np.testing.assert_array_equal(c["taut"][same], py["taut"][same])
    gone = ~solved
    np.testing.assert_array_equal(np.isnan(c["pose"][gone]), np.isnan(py["pose"][gone]))
    np.testing.assert_array_equal(c["pose"][status == "failed"], py["pose"][status == "failed"])
    return {"solved": int(solved.sum()), "tied": int(tied.sum()),
            "neutral": int((status == "neutral").sum()),
            "infeasible": int((status == "infeasible").sum()),
            "failed": int((status == "failed").sum())}


def raw_compiled_failures(robot: Robot, L: np.ndarray, est: np.ndarray) -> np.ndarray:
    """``(m,)`` bool: rows the compiled loop itself leaves failed (``solve_exact`` then hands
    them to the numpy path, which hides a compiled bug that makes every query fail)."""
    m, n = L.shape
    pose, ten, taut, res, code = (np.empty((m, 6)), np.empty((m, n)), np.empty((m, n)),
                                  np.empty(m), np.empty(m))
    exact._exactfk.solve(exact.compiled_setup(robot), np.ascontiguousarray(L, dtype=float),
                         np.ascontiguousarray(est, dtype=float), pose, ten, taut, res, code)
    return code == exact.STATUSES.index("failed")


def _both(robot: Robot, L: np.ndarray, est: np.ndarray) -> tuple[dict, dict]:
    c, py = exact.solve_exact(robot, L, est, "c"), exact.solve_exact(robot, L, est, "numpy")
    # The compiled loop answers nearly every query itself: rows it leaves failed where the
    # numpy path does not are at most RESCUED of them (measured: 1 in 1,500).
    rescued = raw_compiled_failures(robot, L, est) & (py["status"] != "failed")
    assert rescued.sum() <= RESCUED * len(L), f"{rescued.sum()} of {len(L)} rescued"
    return c, py


def test_trap_queries_reach_the_lower_minimum_on_both_paths():
    """Estimates in the higher minimum's basin; the guards must find the lower one."""
    robot = ROBOTS["uneven"]()
    L, est = trap_queries(20, seed=24)
    c, py = _both(robot, L, est)
    assert_same_answers(robot, c, py, max_ties=0.0)
    high = np.repeat(np.array([t[1] for t in TRAPS]), 20, axis=0)
    # Not vacuous: most answers lie below the higher minimum (the guards ran and won).
    assert np.mean(c["pose"][:, 2] < high[:, 2] - 1e-9) > 0.5


# ~1 s a robot (near-infeasible queries fall back to the numpy covering proof): every robot
# in make test; the fast tier compares the paths in the tests around this one.
@pytest.mark.extended
@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_random_queries_agree_seeded_subset(name):
    robot = ROBOTS[name]()
    L, est = random_queries(robot, 200, seed=2400 + sorted(ROBOTS).index(name), tight=4)
    counts = assert_same_answers(robot, *_both(robot, L, est))
    # The distribution reaches every case it is meant to.
    assert counts["solved"] > 0.6 * len(L) and counts["infeasible"] > 0


def _light(robot: Robot, mass: float = 1e-6) -> Robot:
    """The same robot at another mass (1 mg): its equilibria are the same poses, tensions
    scale with the weight, so every tolerance on tensions or curvature must scale too."""
    return Robot(anchors=robot.anchors, attachments=robot.attachments, mass=mass,
                 inertia=np.asarray(robot.inertia) * mass / robot.mass, gravity=robot.gravity)


@pytest.mark.parametrize("name", fast_tier_runs("uneven", ["paper", "uneven"]))
def test_a_1_mg_robot_has_the_answers_of_the_heavy_one_on_both_paths(name):
    heavy = ROBOTS[name]()
    light = _light(heavy)
    L, est = random_queries(heavy, 80, seed=2450 + sorted(ROBOTS).index(name), tight=0)
    c, py = _both(light, L, est)
    assert_same_answers(light, c, py)
    ref = exact.solve_exact(heavy, L, est, "c")
    np.testing.assert_array_equal(c["status"], ref["status"])
    solved = np.isin(ref["status"], ("exact", "neutral"))
    np.testing.assert_allclose(c["pose"][solved], ref["pose"][solved], atol=1e-7)
    np.testing.assert_array_equal(c["taut"][solved], ref["taut"][solved])
    np.testing.assert_allclose(c["tension"][solved] * heavy.weight / light.weight,
                               ref["tension"][solved], atol=1e-6 * heavy.weight)


def test_estimates_beyond_the_trust_radius_run_the_guards():
    """Beyond the trust radius the answer is that of the guarded solve (corroboration may
    only skip guards near the estimate): compiled and numpy with the guards forced."""
    robot = ROBOTS["uneven"]()
    L, est = trap_queries(6, seed=25)
    c = exact.solve_exact(robot, L, est, "c")
    trust = exact.TRUST_RADIUS
    try:
        exact.TRUST_RADIUS = (0.0, 0.0)
        forced = exact.solve_exact(robot, L, est, "c")
    finally:
        exact.TRUST_RADIUS = trust
    turn = rotation_angle(np.swapaxes(rotation(c["pose"][:, 3:]), 1, 2) @ rotation(est[:, 3:]))
    found = (np.linalg.norm(c["pose"][:, :3] - est[:, :3], axis=1) > trust[0]) | (
        (turn > trust[1]) & (c["status"] == "exact"))
    assert found.sum() > 10
    np.testing.assert_allclose(c["pose"][found, 2], forced["pose"][found, 2], atol=Z_TOL)


@pytest.mark.slow
@pytest.mark.sweep
@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_random_queries_agree_full_sweep(name):
    """Thousands of queries per robot (about 10 s per robot on the numpy path)."""
    robot = ROBOTS[name]()
    t0 = time.perf_counter()
    L, est = random_queries(robot, 4000, seed=7100 + sorted(ROBOTS).index(name), tight=40)
    if name == "uneven":
        Lt, et = trap_queries(100, seed=7200)
        L, est = np.vstack([L, Lt]), np.vstack([est, et])
    counts = assert_same_answers(robot, *_both(robot, L, est))
    print(name, len(L), counts, f"{time.perf_counter() - t0:.1f} s")
    assert math.isfinite(time.perf_counter() - t0)


def refine_one_each(robot: Robot, starts: np.ndarray, L: np.ndarray, guess: np.ndarray,
                    iters: int) -> dict:
    """The compiled refinement of each start alone (``_exactfk.refine``): ``kkt``, ``ok``
    (a KKT point that passed the second-order test), ``neutral``, ``c``, ``R``, ``lam``,
    ``taut`` (active and loaded) stacked over the rows."""
    setup = exact.compiled_setup(robot)
    rows = [exact._exactfk.refine(setup, np.ascontiguousarray(p, dtype=float),
                                  np.ascontiguousarray(lengths, dtype=float),
                                  np.ascontiguousarray(g, dtype=float), iters)
            for p, lengths, g in zip(starts, L, guess, strict=True)]
    kkt, ok, strict, c, R, lam, active = (np.array(v) for v in zip(*rows, strict=True))
    # Taut means carrying load (as kkt.refine returns it): an active cable without tension
    # is slack.
    return {"kkt": kkt.astype(bool), "ok": ok.astype(bool), "neutral": ok.astype(bool)
            & ~strict.astype(bool), "c": c, "R": R, "lam": lam,
            "taut": active & (lam > 1e-9 * robot.weight)}


@pytest.mark.parametrize("name", ROBOTS_FAST_UNEVEN)
def test_one_start_refinement_agrees_with_kkt_refine(name):
    """Each start refined alone, compiled (``_exactfk.refine``, what ``solve_one`` runs per
    start) against :func:`cablefk.physics.kkt.refine` with the same settings: the same
    verdict, and where both reach a minimum the same pose, tensions and taut set. The
    answer of the whole solve is the lowest over several starts, so a wrong active-set
    order or tolerance in one start's refinement can hide there (docs/mutation.md, round 2:
    ``drop_least_negative``, ``add_tolerance_sign``); here it cannot. Starts: the estimates
    of :func:`random_queries` (1-5 cm, 10-30 deg off) with :func:`exact.taut_guess` at them,
    and the same starts with every cable taut."""
    from cablefk.physics import kkt

    robot = ROBOTS[name]()
    L, est = random_queries(robot, 120, seed=2500 + sorted(ROBOTS).index(name), tight=0)
    if name == "uneven":
        tL, test = trap_queries(6, seed=25)
        L, est = np.vstack([L, tL]), np.vstack([est, test])
    starts, L = np.vstack([est, est]), np.vstack([L, L])
    guess = np.vstack([exact.taut_guess(robot, est, L[: len(est)]),
                       np.ones((len(est), robot.n_cables), bool)])
    c = refine_one_each(robot, starts, L, guess, exact.ITERS)
    poses, ten, taut, ok, neutral = kkt.refine(
        robot, starts, L, guess, max_shift=np.inf, max_shift_deg=np.inf,
        step_limit=exact.STEP_LIMIT, iters=exact.ITERS, rounds=exact.ROUNDS)
    differ = np.flatnonzero(c["ok"] != ok)
    assert differ.size == 0, f"verdicts differ at rows {differ[:10]}: {c['ok'][differ[:10]]}"
    assert ok.mean() > 0.3  # not vacuous: many starts reach a minimum
    both = ok
    np.testing.assert_array_equal(c["neutral"][both], neutral[both])
    assert np.max(np.linalg.norm(c["c"][both] - poses[both, :3], axis=1)) <= POS_TOL
    turn = rotation_angle(np.swapaxes(c["R"][both], 1, 2) @ rotation(poses[both, 3:]))
    assert np.all(turn[~neutral[both]] <= ANGLE_TOL), turn.max()
    np.testing.assert_allclose(c["lam"][both], ten[both], atol=TENSION_TOL * robot.weight)
    np.testing.assert_array_equal(c["taut"][both], taut[both])
