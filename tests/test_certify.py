"""The certified lowest equilibrium (cablefk.physics.certify) against independent searches.

Contracts checked on several robots (the paper's, a 3-cable one, an uneven 4-cable one, a
top-heavy one that needs branch and bound, and rings of 5 to 8 cables):
- a certified pose fits its lengths within ``fit_tol``;
- ``lower_bound <= upper_bound = pose height`` and the gap is within ``tol``;
- it is never higher than an independent multi-start eq. 5 lowest, and that search never
  finds a pose below the lower bound;
- infeasible lengths are flagged, with a NaN pose; bad lengths raise naming ``lengths``;
- the lower bound is a bound for *any* dual point, and a Farkas check never fires on
  feasible lengths (the parts a wrong sign or a dropped projection would break).
"""

from __future__ import annotations

import dataclasses
import zlib

import numpy as np
import pytest

from cablefk import certify as top_level_certify
from cablefk.model.robot import Robot
from cablefk.physics import certify as cm
from cablefk.physics import statics
from cablefk.physics.equilibrium import Certificate, Equilibrium
from tests.conftest import paper_robot, three_cable_robot, uneven_robot

TOL = cm.CertifyParams().tol


def top_heavy_robot() -> Robot:
    """Attachments 4 cm below the centre of mass: the root relaxation is loose here."""
    anchors = [[-0.2, 0.2, 0.3], [0.2, 0.2, 0.3], [0.2, -0.2, 0.3], [-0.2, -0.2, 0.3]]
    attachments = [[-0.03, 0.03, -0.04], [0.03, 0.03, -0.04], [0.03, -0.03, -0.04],
                   [-0.03, -0.03, -0.04]]
    return Robot(anchors=anchors, attachments=attachments, mass=0.5,
                 inertia=[0.002, 0.002, 0.003])


def ring_robot(n: int, seed: int = 3) -> Robot:
    """``n`` anchors at uneven heights on a ring, attachments above and below the COM."""
    rng = np.random.default_rng(seed)
    ang = np.sort(rng.uniform(0, 2 * np.pi, n))
    anchors = np.c_[0.3 * np.cos(ang), 0.3 * np.sin(ang), rng.uniform(0.25, 0.4, n)]
    attachments = np.c_[0.04 * np.cos(ang + rng.normal(0, 0.3, n)), 0.04 * np.sin(ang),
                        rng.uniform(-0.03, 0.03, n)]
    return Robot(anchors=anchors, attachments=attachments, mass=0.5,
                 inertia=[0.002, 0.002, 0.003])


ROBOTS = {"paper": paper_robot, "three_cable": three_cable_robot, "uneven": uneven_robot,
          "top_heavy": top_heavy_robot, "ring5": lambda: ring_robot(5),
          "ring8": lambda: ring_robot(8)}


def random_lengths(robot: Robot, rng: np.random.Generator, off: float, tilt_deg: float
                   ) -> np.ndarray:
    """IK lengths of a random pose below the anchors, ``off`` m of noise per cable."""
    pose = np.r_[rng.uniform(-0.05, 0.05, 2), rng.uniform(-0.15, -0.05),
                 np.radians(rng.uniform(-tilt_deg, tilt_deg, 3))]
    return robot.ik(pose[None])[0] + rng.normal(0.0, off, robot.n_cables)


def cable_excess(robot: Robot, pose: np.ndarray, lengths: np.ndarray) -> float:
    return float(np.max(np.linalg.norm(robot.cable_vectors(pose[None])[0], axis=1) - lengths))


#: The fast tier runs two of the cases (one root-settled, one that branches); the rest, with
#: their independent multi-start references, run in the slow tier of `make test`.
FAST_CASES = {("uneven", 0.002, 15.0), ("top_heavy", 0.0, 0.0)}
CASES = [pytest.param(name, off, tilt, id=f"{name}-{off}-{tilt}",
                      marks=() if (name, off, tilt) in FAST_CASES else pytest.mark.slow)
         for name in sorted(ROBOTS) for off, tilt in [(0.0, 0.0), (0.005, 0.0), (0.002, 15.0)]]


@pytest.mark.parametrize("name, off, tilt", CASES)
def test_certificate_is_feasible_and_no_search_beats_it(name, off, tilt):
    robot = ROBOTS[name]()
    rng = np.random.default_rng(zlib.crc32(f"{name} {off} {tilt}".encode()))
    certifier = cm.Certifier(robot)
    for _ in range(2):
        L = random_lengths(robot, rng, off, tilt)
        cert = certifier.certify(L)
        assert cert.status in ("certified", "tied"), cert.reason
        assert cable_excess(robot, cert.pose, L) <= certifier.params.fit_tol
        assert cert.upper_bound == pytest.approx(cert.pose[2], abs=1e-15)
        assert cert.lower_bound <= cert.upper_bound
        assert cert.gap <= TOL
        ref = statics.lowest_equilibrium(robot, L, starts=24, seed=1)
        assert ref.status == "optimal"
        assert cert.upper_bound <= ref.pose[2] + TOL
        assert cert.lower_bound <= ref.pose[2] + 1e-12
        assert cert.nodes >= 1 and cert.seconds > 0


def test_top_heavy_needs_branch_and_bound_and_closes_the_gap():
    robot = top_heavy_robot()
    rng = np.random.default_rng(7)
    L = random_lengths(robot, rng, 0.005, 10.0)
    cert = cm.Certifier(robot).certify(L)
    assert cert.status == "certified"
    assert cert.nodes > 1, "the root relaxation is loose on a top-heavy EE"
    root = cm.Certifier(robot, cm.CertifyParams(max_nodes=1)).certify(L)
    assert root.status == "uncertified" and root.gap > TOL
    assert root.lower_bound <= cert.lower_bound + 1e-12
    assert "node budget" in root.reason


def test_paper_robot_certified_at_the_root():
    robot = paper_robot()
    rng = np.random.default_rng(11)
    certifier = cm.Certifier(robot)
    nodes = [certifier.certify(random_lengths(robot, rng, 0.002, 5.0)).nodes
             for _ in range(30)]
    assert nodes.count(1) == 30


def test_infeasible_lengths_are_flagged():
    for robot in (paper_robot(), uneven_robot(), top_heavy_robot()):
        certifier = cm.Certifier(robot)
        # Far too short for the anchors' spread: proved by the balls or by Farkas.
        for L in (np.full(robot.n_cables, 0.05), np.full(robot.n_cables, 0.2)):
            cert = certifier.certify(L)
            assert cert.status == "infeasible", (cert.status, cert.reason)
            assert np.all(np.isnan(cert.pose)) and not cert.solved


def test_farkas_check_never_fires_on_feasible_lengths():
    robot = paper_robot()
    prog = cm._Program(robot)
    L = robot.ik(np.array([[0.0, 0.0, -0.1, 0.0, 0.0, 0.0]]))[0]
    b, box = prog.b_for(L), prog.x_box(L)
    rng = np.random.default_rng(0)
    for _ in range(200):
        assert not prog.infeasible_proved(rng.normal(size=len(b)), b, box)


def test_dual_bound_is_a_bound_for_any_dual_point():
    """Weak duality with the projection and the box: for random dual points the bound never
    exceeds the height of a feasible pose (IK lengths of that pose: it fits exactly)."""
    rng = np.random.default_rng(4)
    for robot in (paper_robot(), uneven_robot(), top_heavy_robot()):
        prog = cm._Program(robot)
        for _ in range(40):
            pose = np.r_[rng.uniform(-0.05, 0.05, 2), rng.uniform(-0.15, -0.05),
                         np.radians(rng.uniform(-30, 30, 3))]
            L = robot.ik(pose[None])[0] + 1e-3  # the pose fits with room to spare
            b, box = prog.b_for(L), prog.x_box(L)
            z = rng.normal(size=len(b)) * rng.uniform(0.1, 10)
            assert prog.dual_bound(z, b, box) <= pose[2] + 1e-12
        sol = prog.solve(b, cm.CertifyParams().clarabel)
        # At the solver's own dual point the bound is tight (within the gap tolerance).
        assert prog.dual_bound(np.asarray(sol.z), b, box) == pytest.approx(sol.obj_val,
                                                                            abs=1e-8)


def test_lifted_node_bound_is_a_bound_inside_its_region():
    """A node's bound holds for every pose whose quaternion lies in its box."""
    robot = top_heavy_robot()
    rng = np.random.default_rng(9)
    for _ in range(30):
        q = rng.normal(size=4)
        q = q / np.linalg.norm(q) * (1 if q[0] >= 0 else -1)
        lo = np.clip(q - rng.uniform(0.01, 0.3, 4), [0, -1, -1, -1], 1)
        hi = np.clip(q + rng.uniform(0.01, 0.3, 4), -1, 1)
        R = cm.quaternion_rotation(q)
        from cablefk.model.robot import angles_from_rotation

        pose = np.r_[0.01, -0.02, -0.1, angles_from_rotation(R)]
        L = robot.ik(pose[None])[0] + 1e-4
        bound, *_ = cm.Certifier(robot)._node(L, lo, hi)
        assert bound <= pose[2] + 1e-9


def test_quaternion_map_is_a_rotation():
    rng = np.random.default_rng(1)
    for _ in range(20):
        R = cm.quaternion_rotation(rng.normal(size=4))
        assert np.allclose(R @ R.T, np.eye(3), atol=1e-12)
        assert np.linalg.det(R) == pytest.approx(1.0)
    # q = (cos t/2, 0, 0, sin t/2) turns by t about z
    t = 0.3
    R = cm.quaternion_rotation([np.cos(t / 2), 0, 0, np.sin(t / 2)])
    assert np.allclose(R[:2, :2], [[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]])


def test_point_mass_is_tied_in_pose_but_unique_in_position():
    """With every attachment at the COM any orientation is lowest: the relaxation's optimal
    face is all of conv SO(3), not rank one, so the pose is tied; the position is unique."""
    base = paper_robot()
    robot = base.replace(attachments=np.zeros_like(base.attachments))
    L = np.linalg.norm(robot.anchors - np.array([0.01, -0.02, -0.1]), axis=1)
    cert = cm.certify(robot, L)
    assert cert.status == "tied"
    assert cert.unique_position is True
    assert cert.pose[:3] == pytest.approx([0.01, -0.02, -0.1], abs=1e-7)


def test_rank_test_decides_the_status(monkeypatch):
    robot = paper_robot()
    L = robot.ik(np.array([[0.02, 0.01, -0.12, 0.05, -0.03, 0.02]]))[0]
    strict = cm.certify(robot, L, params=cm.CertifyParams(rank_tol=1e-3))
    assert strict.status == "certified" and strict.unique_position is True
    # Tighten the rank test below the solver's own rank ratio: the same answer is then tied.
    ratio = float(strict.reason.rsplit(" ", 1)[-1])
    tight = cm.certify(robot, L, params=cm.CertifyParams(rank_tol=ratio / 2))
    assert tight.status == "tied"
    assert tight.pose == pytest.approx(strict.pose)


@pytest.mark.parametrize("bad", [[0.3, 0.3, 0.3], [0.3, np.nan, 0.3, 0.3],
                                 [0.3, np.inf, 0.3, 0.3], [0.3, 0.0, 0.3, 0.3],
                                 [0.3, -0.1, 0.3, 0.3]])
def test_bad_lengths_raise_naming_lengths(bad):
    with pytest.raises(ValueError, match="lengths"):
        cm.certify(paper_robot(), bad)


@pytest.mark.slow  # > 1 s
def _certify_with_solver_saying(monkeypatch, status: str, **params) -> Certificate:
    """Certify a reachable pose of the paper's robot while every program "returns" ``status``
    with no solution (NaN primal and dual points)."""
    robot = paper_robot()
    L = robot.ik(np.array([[0.0, 0.0, -0.1, 0.0, 0.0, 0.0]]))[0]
    said = type("Said", (), {"status": status, "x": np.full(17, np.nan),
                             "z": np.full(40, np.nan)})
    monkeypatch.setattr(cm._Program, "solve", lambda self, b, settings: said())
    return cm.Certifier(robot, cm.CertifyParams(**params)).certify(L)


def test_solver_failure_is_never_certified(monkeypatch):
    cert = _certify_with_solver_saying(monkeypatch, "MaxIterations", max_nodes=20)
    assert cert.status == "uncertified"
    assert "MaxIterations" in cert.reason
    assert not cert.solved


def test_time_budget_is_kept():
    robot = top_heavy_robot()
    L = random_lengths(robot, np.random.default_rng(7), 0.005, 10.0)
    cert = cm.Certifier(robot, cm.CertifyParams(max_seconds=1e-4)).certify(L)
    assert cert.status == "uncertified" and "time budget" in cert.reason
    assert cert.lower_bound <= cert.upper_bound


def test_batch_equals_single_and_top_level_name():
    robot = uneven_robot()
    rng = np.random.default_rng(2)
    L = np.array([random_lengths(robot, rng, 0.002, 5.0) for _ in range(3)])
    certifier = cm.Certifier(robot)
    many = certifier.certify_many(L)
    for row, cert in zip(L, many, strict=True):
        one = top_level_certify(robot, row, spread=False)
        assert one.status == cert.status
        assert one.pose == pytest.approx(cert.pose, abs=1e-9)


def test_params_refuse_bad_values():
    with pytest.raises(ValueError, match="certify.tol"):
        cm.CertifyParams(tol=0.0)
    with pytest.raises(ValueError, match="certify.max_nodes"):
        cm.CertifyParams(max_nodes=True)
    with pytest.raises(ValueError, match="unknown keys"):
        cm.CertifyParams.from_config({"tolerance": 1e-7})
    assert cm.CertifyParams.from_config({"tol_m": 1e-8}).tol == 1e-8


def test_records_share_the_equilibrium_fields():
    robot = paper_robot()
    L = robot.ik(np.array([[0.0, 0.0, -0.1, 0.0, 0.0, 0.0]]))[0]
    cert = cm.certify(robot, L)
    eq = statics.lowest_equilibrium(robot, L, starts=2)
    from cablefk.physics import exact

    fk = exact.solve_one(exact.compiled_setup(robot), robot, np.ascontiguousarray(L),
                         np.zeros(6)) if exact.BACKEND == "c" else None
    for record in (cert, eq, fk):
        if record is None:
            continue
        assert isinstance(record, Equilibrium)
        assert record.solved
    assert dataclasses.is_dataclass(cert) and isinstance(cert, Certificate)


def _root_solution(robot: Robot, L: np.ndarray):
    prog = cm._Program(robot)
    b, box = prog.b_for(L), prog.x_box(L)
    sol = prog.solve(b, cm.CertifyParams().clarabel)
    return prog, b, box, np.asarray(sol.z), float(sol.obj_val)


def _segments(prog) -> dict[str, list[slice]]:
    out: dict[str, list[slice]] = {}
    k = 0
    for kind, d in prog.cones:
        size = d * (d + 1) // 2 if kind == "psd" else d
        out.setdefault(kind, []).append(slice(k, k + size))
        k += size
    return out


def test_dual_points_outside_the_cone_still_give_a_bound():
    """Dual points pushed out of their cones, in the directions that would raise an
    unprojected bound above the optimum: the bound must stay below it."""
    robot = paper_robot()
    L = robot.ik(np.array([[0.02, -0.01, -0.1, 0.05, 0.0, -0.03]]))[0] + 0.002
    prog, b, box, z, opt = _root_solution(robot, L)
    seg = _segments(prog)
    t = 0.5
    heads = z.copy()  # a second-order cone's head lowered: -b'y rises by t * l_i
    for s in seg["soc"]:
        heads[s.start] -= t
    psd = z.copy()    # -t I on the PSD block, +t on the trace row: -b'y rises by t
    diag = [s for s in range(4)]
    for k, (i, j) in enumerate(cm._TRI4):
        if i == j:
            psd[seg["psd"][0].start + k] -= t
    psd[seg["zero"][0].start] -= t
    assert len(diag) == 4
    for y in (heads, psd):
        assert prog.dual_bound(y, b, box) <= opt + 1e-8


def test_lifted_dual_points_outside_the_cone_still_give_a_bound():
    robot = top_heavy_robot()
    rng = np.random.default_rng(5)
    L = random_lengths(robot, rng, 0.003, 10.0)
    cert = cm.certify(robot, L, spread=False)
    lo, hi = np.array([0.0, -1, -1, -1]), np.ones(4)
    prog = cm._Program(robot, box=(lo, hi))
    b, box = prog.b_for(L), prog.x_box(L)
    sol = prog.solve(b, cm.CertifyParams().clarabel)
    z = np.asarray(sol.z)
    seg = _segments(prog)
    for _ in range(50):
        y = z.copy()
        cut = seg["nonneg"][0]
        y[cut] -= rng.uniform(0, 1, cut.stop - cut.start)   # negative multipliers
        assert prog.dual_bound(y, b, box) <= cert.upper_bound + 1e-9


def test_a_two_rotation_face_is_tied():
    """Lengths (paper robot) whose relaxed optimum has rank two: two rotations are lowest."""
    robot = paper_robot()
    L = np.array([0.47318601859617854, 0.4420168924131531, 0.3224259042865953,
                  0.36783881183659656])
    prog = cm._Program(robot)
    sol = prog.solve(prog.b_for(L), cm.CertifyParams().clarabel)
    _, ratio = prog.relaxed_q(np.asarray(sol.x))
    assert ratio > 1e-2
    cert = cm.certify(robot, L)
    assert cert.status == "tied"
    ref = statics.lowest_equilibrium(robot, L, starts=24, seed=0)
    assert cert.upper_bound <= ref.pose[2] + TOL


@pytest.mark.slow  # > 1 s
def test_fk_model_solve_certifies_its_answers(tmp_path):
    """FKModel.solve(..., certify=True) on a small model of the uneven robot."""
    from cablefk.learn.fk import FKModel

    robot = uneven_robot()
    rng = np.random.default_rng(3)
    poses, L = [], []
    for _ in range(40):
        Lk = random_lengths(robot, rng, 0.0, 0.0)
        eq = cm.certify(robot, Lk, spread=False)
        if eq.solved:
            poses.append(eq.pose)
            L.append(Lk)
    model = FKModel(n_neurons=3, robot=robot).fit(np.array(L), np.array(poses))
    one = model.solve(L[0], certify=True)
    assert one.certified is True and one.certificate.solved
    many = model.solve(np.array(L[:5]), certify=True)
    assert many.certified.shape == (5,) and many.certified.all()
    assert len(many.certificate) == 5
    plain = model.solve(L[0])
    assert plain.certificate is None and plain.certified is None
    bad = model.solve(np.full(4, 0.05), certify=True)
    assert bad.certified is False and bad.certificate.status == "infeasible"


@pytest.mark.slow  # 2 to 6 s each (branch and bound at the edge): in `make test` only
@pytest.mark.parametrize("name", ["uneven", "paper", "ring5"])
def test_lengths_at_the_edge_of_feasibility_are_decided(name):
    """Lengths scaled to just above where the outer balls meet: the solver can stall there;
    every answer is still a proof (infeasible, or certified and fitting), never a guess."""
    from cablefk.physics.balls import lowest_point_in_balls, outer_radii

    robot = ROBOTS[name]()
    rng = np.random.default_rng(zlib.crc32(name.encode()))
    certifier = cm.Certifier(robot)

    def meets(L):
        return bool(np.asarray(lowest_point_in_balls(robot.anchors[None],
                                                     outer_radii(robot, L)[None])[1]).ravel()[0])

    for k in range(6):
        L0 = random_lengths(robot, rng, 0.003, 10.0)
        lo, hi = 0.1, 1.0
        for _ in range(40):
            lo, hi = (lo, (lo + hi) / 2) if meets(L0 * (lo + hi) / 2) else ((lo + hi) / 2, hi)
        L = L0 * hi * (1 + 10 ** rng.uniform(-5, -1.5))
        cert = certifier.certify(L, spread=False)
        assert cert.status in ("infeasible", "certified", "tied"), cert.reason
        if cert.status == "infeasible":
            # SLSQP spends seconds failing on infeasible lengths: a few starts suffice here.
            assert statics.lowest_equilibrium(robot, L, starts=3, seed=k).status != "optimal"
        else:
            ref = statics.lowest_equilibrium(robot, L, starts=16, seed=k)
            assert cable_excess(robot, cert.pose, L) <= certifier.params.fit_tol
            if ref.status == "optimal":
                assert cert.upper_bound <= ref.pose[2] + TOL


def test_split_children_tile_their_parent():
    """Branching loses no rotation: the two children cover the parent box and meet only on
    the cut, whatever the relaxed quaternion."""
    rng = np.random.default_rng(8)
    for _ in range(200):
        lo = rng.uniform(-1, 0.5, 4)
        hi = lo + rng.uniform(0.01, 0.5, 4)
        info = None if rng.random() < 0.3 else (rng.uniform(lo, hi), rng.uniform(0, 0.1, 4))
        (l1, h1), (l2, h2) = cm._split(lo, hi, info)
        u = int(np.flatnonzero((h1 != hi) | (l2 != lo))[0])
        assert np.all(l1 == lo) and np.all(h2 == hi)
        assert h1[u] == l2[u] and lo[u] < h1[u] < hi[u]
        others = np.arange(4) != u
        assert np.all(h1[others] == hi[others]) and np.all(l2[others] == lo[others])


def test_a_polished_pose_that_does_not_fit_is_never_certified(monkeypatch):
    """A polish that returns a pose overstretching its cables (a broken refinement) gives no
    upper bound: the certificate must not pass it off."""
    from cablefk.physics import exact

    robot = paper_robot()
    L = robot.ik(np.array([[0.01, 0.0, -0.1, 0.0, 0.0, 0.0]]))[0]
    real = exact.solve_one

    def lifted(*args, **kwargs):
        out = real(*args, **kwargs)
        # 1 mm sideways: some cables overstretched, others slack
        return None if out is None else out._replace(pose=out.pose + [1e-3, 0, 0, 0, 0, 0])

    monkeypatch.setattr(exact, "solve_one", lifted)
    monkeypatch.setattr(exact, "solve_exact", lambda *a, **k: {
        "pose": np.full((1, 6), np.nan), "tension": np.full((1, 4), np.nan),
        "taut": np.zeros((1, 4), bool), "residual": np.full(1, np.nan),
        "status": np.array(["failed"])})
    cert = cm.Certifier(robot, cm.CertifyParams(max_nodes=5)).certify(L)
    assert not cert.solved
    assert np.all(np.isnan(cert.pose)) or cable_excess(robot, cert.pose, L) <= 1e-7


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_a_spread_on_either_side_of_the_returned_com_makes_it_not_unique(monkeypatch, side):
    """unique_position: every relaxed COM as low as the answer lies within position_tol of
    the returned one, on both sides. Bounds of the spread programs moved outward by 1 mm on
    one side (min x lower, or max x higher) must make the position not unique."""
    original_init, original_bound = cm._Program.__init__, cm._Program.dual_bound

    def init(self, robot, box=None, objective=None, height_cap=False, _pattern=True):
        original_init(self, robot, box, objective, height_cap, _pattern)
        self.probe_objective = None if objective is None else np.asarray(objective, float)

    def bound(self, z, b, box):
        value = original_bound(self, z, b, box)
        obj = getattr(self, "probe_objective", None)
        if obj is not None and obj[0] == side:  # the program bounding side * x from below
            value -= 1e-3
        return value

    monkeypatch.setattr(cm._Program, "__init__", init)
    monkeypatch.setattr(cm._Program, "dual_bound", bound)
    robot = paper_robot()
    L = robot.ik(np.array([[0.01, 0.02, -0.1, 0, 0, 0]]))[0]
    cert = cm.Certifier(robot).certify(L, spread=True)
    assert cert.status == "certified" and cert.unique_position is False


def test_params_from_config_map_every_key_to_its_field():
    section = {"tol_m": 1e-8, "rank_tol": 2e-3, "fit_tol_m": 3e-7, "max_nodes": 44,
               "max_seconds": 5.5, "position_tol_m": 6e-5, "clarabel": {"max_iter": 77}}
    params = cm.CertifyParams.from_config(section)
    assert (params.tol, params.rank_tol, params.fit_tol, params.max_nodes, params.max_seconds,
            params.position_tol) == (1e-8, 2e-3, 3e-7, 44, 5.5, 6e-5)
    assert params.clarabel["max_iter"] == 77
    from tests.conftest import load_repo_config

    repo = cm.CertifyParams.from_config(load_repo_config()["certify"])
    assert repo.position_tol == load_repo_config()["certify"]["position_tol_m"]


@pytest.mark.parametrize("workers", [1, 2])
def test_a_batch_in_chunks_answers_every_row_in_order(workers):
    robot = uneven_robot()
    rng = np.random.default_rng(8)
    L = np.array([random_lengths(robot, rng, 0.001, 5.0) for _ in range(5)])
    L[3] *= 0.2  # an infeasible row among them
    batch = cm.certify_batch(robot, L, workers=workers, chunk=2)
    assert len(batch) == len(L)
    single = cm.Certifier(robot).certify_many(L)
    assert [c.status for c in batch] == [c.status for c in single]
    assert batch[3].status == "infeasible"
    for a, b in zip(batch, single, strict=True):
        np.testing.assert_allclose(a.pose, b.pose, atol=1e-9)


#: Lengths of the paper's robot whose lowest pose is a neutral family (the exact FK says
#: "neutral": the EE turns about a line through the COM without rising). Found with
#: exact.solve_exact on random poses (angles to 0.8 rad, 3 mm of noise, seed 1).
NEUTRAL_LENGTHS = [[0.308569306, 0.346700839, 0.393773031, 0.373249047],
                   [0.368947312, 0.375100951, 0.375266035, 0.35463269]]


@pytest.mark.parametrize("lengths", NEUTRAL_LENGTHS)
def test_a_neutral_family_is_tied_whatever_the_rank_test_says(lengths):
    """Several lowest poses: "tied", never "certified", even with a rank tolerance so loose
    that the relaxation's optimum would pass as one rotation."""
    robot = paper_robot()
    for rank_tol in (1e-3, 0.5):
        cert = cm.Certifier(robot, cm.CertifyParams(rank_tol=rank_tol)).certify(
            np.array(lengths))
        assert cert.status == "tied", (rank_tol, cert.status, cert.reason)


def test_an_unverified_infeasibility_is_uncertified_not_infeasible(monkeypatch):
    """Clarabel says "PrimalInfeasible" but no proof checks (the lengths fit a pose): the
    answer is uncertified, with the solver's word in the reason, never "infeasible"."""
    cert = _certify_with_solver_saying(monkeypatch, "PrimalInfeasible")
    assert cert.status == "uncertified" and "PrimalInfeasible" in cert.reason
    assert "not verified" in cert.reason


# ------------------------------------------------ round 4 (fresh planted bugs, 2026-12-22)
@pytest.mark.parametrize("max_nodes", [1, 5])
def test_the_node_budget_stops_branching_once_it_is_reached(max_nodes):
    """``max_nodes`` is the node budget (1: the root relaxation only). Branching stops when
    the count reaches it; the last split may add its second child, so never more than one
    node over."""
    robot = top_heavy_robot()
    lengths = random_lengths(robot, np.random.default_rng(7), 0.005, 10.0)
    cert = cm.Certifier(robot, cm.CertifyParams(max_nodes=max_nodes)).certify(lengths)
    assert cert.status == "uncertified"  # the query needs more nodes than the budget
    assert cert.reason == f"node budget ({max_nodes}) spent"
    assert max_nodes <= cert.nodes <= max_nodes + 1
    if max_nodes == 1:
        assert cert.nodes == 1


def test_certify_many_passes_spread_on_to_every_query():
    """``certify_many(..., spread=True)`` answers ``unique_position`` for each row, as
    ``certify(row, spread=True)`` does; without it, None."""
    robot = paper_robot()
    lengths = np.array([random_lengths(robot, np.random.default_rng(s), 0.002, 5.0)
                        for s in (1, 2)])
    certifier = cm.Certifier(robot)
    with_spread = certifier.certify_many(lengths, spread=True)
    assert [c.unique_position for c in with_spread] == [
        certifier.certify(row, spread=True).unique_position for row in lengths]
    assert all(c.unique_position is not None for c in with_spread if c.solved)
    assert any(c.solved for c in with_spread)
    assert [c.unique_position for c in certifier.certify_many(lengths)] == [None, None]


# ------------------------------------------------ round 10 (fresh planted bugs, 2026-12-22)
# The top-heavy robot's lengths on which a 6-node budget stops the tree with regions open.
_BUDGET_LENGTHS = [0.475996, 0.4676795, 0.48013579, 0.49323761]


@pytest.mark.parametrize("max_nodes", [pytest.param(2, marks=pytest.mark.extended), 6,
                                       pytest.param(12, marks=pytest.mark.extended)])
def test_a_budget_stopped_bound_is_the_smallest_bound_of_the_open_regions(monkeypatch,
                                                                          max_nodes):
    """When the node budget stops the tree, the region just taken off the heap (the one of
    smallest bound, best first) is still open: the certificate's lower bound is its bound,
    not that of the next region."""
    popped: list[float] = []
    real_pop = cm.heapq.heappop

    def recording_pop(heap):
        item = real_pop(heap)
        popped.append(item[0])
        return item

    monkeypatch.setattr(cm.heapq, "heappop", recording_pop)
    cert = cm.Certifier(top_heavy_robot(), cm.CertifyParams(max_nodes=max_nodes)).certify(
        np.array(_BUDGET_LENGTHS), spread=False)
    assert cert.status == "uncertified" and cert.reason == f"node budget ({max_nodes}) spent"
    assert cert.lower_bound == popped[-1]
    assert cert.lower_bound <= cert.upper_bound


@pytest.mark.parametrize("lengths", [[0.0, 0.1, 0.1, 0.1], [0.1, 0.1, 0.1, -0.1],
                                     [0.1, 0.1, np.nan, 0.1], [0.1, 0.1, 0.1, np.inf]])
def test_the_certifier_method_refuses_lengths_that_are_not_positive(lengths):
    """``Certifier.certify`` refuses as :func:`certify` does (its fast path included): a
    cable of zero length is not a length set to certify infeasible."""
    with pytest.raises(ValueError, match="lengths"):
        cm.Certifier(paper_robot()).certify(np.array(lengths))
    with pytest.raises(ValueError, match="lengths"):
        cm.certify(paper_robot(), np.array(lengths))
