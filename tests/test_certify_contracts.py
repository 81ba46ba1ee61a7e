"""Contracts of cablefk.physics.certify from its mutation survivors (round 4).

Stated against the docstrings of :class:`CertifyParams`, of the branching rule ``_split`` and
of :class:`cablefk.physics.equilibrium.Certificate`:

- ``CertifyParams``: every tolerance and the time budget must be a positive finite number
  (zero, negative, NaN, infinite and bool refused, naming ``certify.<field>`` and the value);
  ``max_nodes`` a positive integer (1 allowed: the root relaxation only); ``from_config``
  names the unknown keys and every known one, and an empty section gives the defaults;
- ``_split``: the coordinate of the largest lifting gap ``Q_uu - q_u^2`` (the widest without
  one, or when every gap is negligible), cut at the relaxed quaternion when it lies well
  inside the box, else at the middle;
- an infeasible certificate: NaN pose, tension, residual, bounds and gap, no taut cable,
  ``unique_position`` None, one node.
"""

from __future__ import annotations

import numpy as np
import pytest

from cablefk.physics import certify as cm

from .conftest import ROBOTS, paper_robot

POSITIVE = ("tol", "rank_tol", "fit_tol", "max_seconds", "position_tol")


@pytest.mark.parametrize("name", POSITIVE)
@pytest.mark.parametrize("value", [0.0, -1e-3, float("nan"), float("inf"), True])
def test_params_refuse_a_tolerance_that_is_not_a_positive_number(name, value):
    with pytest.raises(ValueError) as err:
        cm.CertifyParams(**{name: value})
    assert str(err.value) == f"certify.{name}: must be a positive number, got {value!r}"


@pytest.mark.parametrize("name", POSITIVE)
def test_params_accept_any_small_positive_tolerance(name):
    assert getattr(cm.CertifyParams(**{name: 1e-300}), name) == 1e-300


@pytest.mark.parametrize("value", [0, -3, True, False, 1.5, 2.0, float("nan")])
def test_params_refuse_a_node_budget_below_one(value):
    with pytest.raises(ValueError) as err:
        cm.CertifyParams(max_nodes=value)
    assert str(err.value) == f"certify.max_nodes: must be a positive integer, got {value!r}"


def test_a_node_budget_of_one_is_the_root_only():
    assert cm.CertifyParams(max_nodes=1).max_nodes == 1


def test_from_config_names_unknown_and_known_keys():
    with pytest.raises(ValueError) as err:
        cm.CertifyParams.from_config({"tol_m": 1e-7, "zeta": 1, "alpha": 2})
    known = sorted(["tol_m", "rank_tol", "fit_tol_m", "max_nodes", "max_seconds",
                    "position_tol_m", "clarabel"])
    assert str(err.value) == (f"certify: unknown keys ['alpha', 'zeta']; known keys are "
                              f"{known}")


def test_from_config_of_an_empty_section_gives_the_defaults():
    assert cm.CertifyParams.from_config({}) == cm.CertifyParams()


LO, HI = np.array([0.0, -1.0, -0.5, -0.2]), np.array([1.0, 1.0, 0.5, 0.2])


def _cut(children):
    (l1, h1), (l2, h2) = children
    u = int(np.flatnonzero(h1 != HI)[0])
    assert h1[u] == l2[u]
    return u, float(h1[u])


def test_split_without_a_relaxed_optimum_halves_the_widest_coordinate():
    assert _cut(cm._split(LO, HI, None)) == (1, 0.0)


def test_split_with_no_lifting_gap_halves_the_widest_coordinate():
    q = np.array([0.5, 0.3, 0.2, 0.1])
    for tiny in (0.0, 1e-12):
        assert _cut(cm._split(LO, HI, (q, np.array([tiny, 0, tiny, 0])))) == (1, 0.0)


def test_split_cuts_the_loosest_coordinate_at_the_relaxed_quaternion_when_well_inside():
    q = np.array([0.5, 0.3, 0.1, 0.05])
    gap = np.array([0.0, 1e-3, 2e-3, 1e-8])       # coordinate 2 is loosest
    assert _cut(cm._split(LO, HI, (q, gap))) == (2, 0.1)
    gap_w = np.array([0.05, 1e-3, 2e-3, 1e-8])    # coordinate 0, q_0 = 0.5 inside [0, 1]
    assert _cut(cm._split(LO, HI, (np.array([0.4, 0.3, 0.1, 0.05]), gap_w))) == (0, 0.4)


@pytest.mark.parametrize("q2", [0.49, -0.49, 0.5])
def test_split_cuts_at_the_middle_when_the_quaternion_is_near_an_edge(q2):
    q = np.array([0.5, 0.3, q2, 0.05])
    gap = np.array([0.0, 1e-3, 2e-3, 1e-8])
    assert _cut(cm._split(LO, HI, (q, gap))) == (2, 0.0)


def test_an_infeasible_certificate_holds_no_pose():
    robot = paper_robot()
    cert = cm.Certifier(robot).certify(np.full(robot.n_cables, 0.01))
    assert cert.status == "infeasible" and cert.reason
    for field in (cert.pose, cert.tension):
        assert field.shape in ((6,), (robot.n_cables,)) and np.all(np.isnan(field))
    assert cert.tension.shape == (robot.n_cables,) and cert.pose.shape == (6,)
    assert cert.taut.shape == (robot.n_cables,) and not cert.taut.any()
    assert cert.taut.dtype == bool
    for value in (cert.residual, cert.lower_bound, cert.upper_bound, cert.gap):
        assert np.isnan(value)
    assert cert.unique_position is None and cert.nodes == 1 and not cert.solved


@pytest.mark.parametrize("u3", [0.05, -0.05])
def test_split_well_inside_is_relative_to_the_boxs_width(u3):
    """A coordinate 0.4 wide: a relaxed quaternion 0.05 from its middle lies well inside
    and is the cut."""
    q = np.array([0.5, 0.3, 0.1, u3])
    gap = np.array([0.0, 1e-3, 2e-3, 5e-3])       # coordinate 3, [-0.2, 0.2]
    assert _cut(cm._split(LO, HI, (q, gap))) == (3, u3)


def test_a_certified_certificate_carries_its_equilibrium():
    """``tension`` ``(n,)`` N, ``taut`` ``(n,)`` bool, ``residual`` the KKT residual of the
    pose: the polished minimum's, carried into the certificate."""
    from cablefk.physics import kkt

    robot = paper_robot()
    L = robot.ik(np.array([[0.01, 0.02, -0.1, 0.0, 0.0, 0.0]]))[0]
    cert = cm.Certifier(robot).certify(L)
    assert cert.status == "certified"
    assert cert.tension.shape == (robot.n_cables,) and np.all(np.isfinite(cert.tension))
    assert cert.taut.dtype == bool and cert.taut.shape == (robot.n_cables,)
    assert cert.taut.any() and np.all(cert.tension[cert.taut] > 0)
    assert isinstance(cert.residual, float) and 0.0 <= cert.residual < 1e-6
    assert cert.residual == pytest.approx(
        float(kkt.residual(robot, cert.pose[None], L[None], cert.tension[None])[0]), abs=1e-12)


class _Spy:
    """Stands in for ``cm.Certifier``: counts the certifiers built (the real ones)."""

    def __init__(self, monkeypatch):
        self.built = 0
        real = cm.Certifier
        spy = self

        class Counting(real):
            def __init__(self, *args, **kwargs):
                spy.built += 1
                super().__init__(*args, **kwargs)

        monkeypatch.setattr(cm, "Certifier", Counting)


@pytest.mark.parametrize("entry, bad, shape", [
    ("certify", np.full(5, 0.3), (5,)), ("certify", np.full((1, 4), 0.3), (1, 4)),
    ("certify_batch", np.full((2, 5), 0.3), (2, 5)),
    ("certify_batch", np.full((1, 1, 4), 0.3), (1, 1, 4))])
def test_top_level_entries_refuse_bad_lengths_before_any_work(monkeypatch, entry, bad, shape):
    """``certify`` (one length set) and ``certify_batch`` (rows) refuse lengths of the wrong
    shape before a certifier is built."""
    spy = _Spy(monkeypatch)
    with pytest.raises(ValueError) as err:
        getattr(cm, entry)(paper_robot(), bad)
    assert str(err.value) == (f"lengths: expected cable lengths, 4 per sample, got shape "
                              f"{shape}")
    assert spy.built == 0


def test_top_level_certify_compiles_one_certifier_per_robot_and_params(monkeypatch):
    """The root program is compiled once: repeated calls on the same robot and params reuse
    one certifier; other params or another robot get their own."""
    spy = _Spy(monkeypatch)
    robot, other = paper_robot(), paper_robot()
    L = robot.ik(np.array([[0.01, 0.02, -0.1, 0.0, 0.0, 0.0]]))[0]
    for _ in range(3):
        cm.certify(robot, L, spread=False)
    assert spy.built == 1
    cm.certify(robot, L, cm.CertifyParams(max_nodes=3), spread=False)
    assert spy.built == 2
    cm.certify(other, L, cm.CertifyParams(max_nodes=3), spread=False)
    assert spy.built == 3


@pytest.mark.parametrize("bad, shape", [(np.full((2, 5), 0.3), (2, 5)),
                                        (np.full((1, 1, 4), 0.3), (1, 1, 4))])
def test_certify_many_refuses_bad_lengths_as_a_whole(bad, shape):
    with pytest.raises(ValueError) as err:
        cm.Certifier(paper_robot()).certify_many(bad)
    assert str(err.value) == (f"lengths: expected cable lengths, 4 per sample, got shape "
                              f"{shape}")


class _Rows:
    """A stand-in certifier: answers each row with its first length (no solve)."""

    calls: list = []

    def __init__(self, robot, params):
        pass

    def certify_many(self, lengths):
        _Rows.calls.append(len(lengths))
        return [float(row[0]) for row in lengths]


def test_certify_batch_runs_in_this_process_with_one_worker(monkeypatch):
    """``workers=1`` (the default): every chunk certified here, in row order, progress after
    each chunk of ``chunk`` rows (500 by default)."""
    monkeypatch.setattr(cm, "Certifier", _Rows)
    _Rows.calls = []
    L = np.c_[np.arange(1.0, 1002.0), np.ones((1001, 3))]
    seen = []
    out = cm.certify_batch(paper_robot(), L, progress=lambda d, t: seen.append((d, t)))
    assert out == list(L[:, 0])
    assert _Rows.calls == [500, 500, 1] and seen == [(500, 1001), (1000, 1001), (1001, 1001)]
    _Rows.calls = []
    assert cm.certify_batch(paper_robot(), L[:5], workers=1, chunk=2) == [1.0, 2, 3, 4, 5]
    assert _Rows.calls == [2, 2, 1]


class _Pool:
    """An in-process stand-in for ``concurrent.futures.ProcessPoolExecutor`` (no process
    started): runs the initializer once, then maps in order."""

    made: list = []

    def __init__(self, max_workers=None, mp_context=None, initializer=None, initargs=()):
        _Pool.made.append(max_workers)
        initializer(*initargs)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False

    def map(self, fn, iterable):
        return map(fn, iterable)


class _Args(_Rows):
    """``_Rows`` that keeps what each certifier was built with."""

    built: list = []

    def __init__(self, robot, params):
        _Args.built.append((robot, params))


def test_certify_batch_on_several_workers_uses_a_pool_of_that_many(monkeypatch):
    """``workers`` processes (one certifier each, built from the robot and params), rows in
    order, progress after each chunk: the pool path with the pool stood in for."""
    import concurrent.futures

    monkeypatch.setattr(concurrent.futures, "ProcessPoolExecutor", _Pool)
    monkeypatch.setattr(cm, "Certifier", _Args)
    monkeypatch.setattr(cm, "_WORKER", {})
    _Pool.made, _Args.built, _Rows.calls = [], [], []
    robot, params = paper_robot(), cm.CertifyParams(max_nodes=7)
    L = np.c_[np.arange(1.0, 5.0), np.ones((4, 3))]
    seen = []
    out = cm.certify_batch(robot, L, params, workers=2, chunk=2,
                           progress=lambda d, t: seen.append((d, t)))
    assert out == [1.0, 2.0, 3.0, 4.0]
    assert _Pool.made == [2] and _Rows.calls == [2, 2]
    assert len(_Args.built) == 1 and _Args.built[0][0] is robot and _Args.built[0][1] == params
    assert seen == [(2, 4), (4, 4)]
    out3 = cm.certify_batch(robot, np.r_[L, L[:1]], params, workers=3, chunk=2)
    assert out3 == [1.0, 2.0, 3.0, 4.0, 1.0] and _Pool.made == [2, 3]


# The paper robot's lengths of a pose 2 cm off centre, turned: the root gap is ~2e-9 m, so a
# tolerance of 1e-9 needs branching and one of 1e-3 settles it at the root.
_OFF_CENTRE = [0.5346721933205915, 0.5289345100249303, 0.5259377153706076, 0.5322223230959854]


@pytest.mark.parametrize("tol, fit_tol", [(1e-9, 1e-3), (1e-3, 1e-10), (1e-9, 1e-9)])
def test_a_certified_height_is_within_tol_of_its_bound_whatever_fit_tol_is(tol, fit_tol):
    """``tol`` alone decides when the bounds meet (``fit_tol`` judges the fit of a pose to its
    lengths): a certified or tied answer's gap is at most ``tol``, and the same lengths give
    the same decision (the root or branching) at any ``fit_tol`` that lets the pose fit."""
    robot = paper_robot()
    params = cm.CertifyParams(tol=tol, fit_tol=fit_tol)
    cert = cm.certify(robot, _OFF_CENTRE, params, spread=False)
    assert cert.status in ("certified", "tied"), cert.reason
    assert cert.gap <= tol, (cert.gap, tol, cert.reason)
    same_fit = cm.certify(robot, _OFF_CENTRE, cm.CertifyParams(tol=tol, fit_tol=1e-7),
                          spread=False)
    assert (cert.status, cert.nodes, cert.reason) == (same_fit.status, same_fit.nodes,
                                                      same_fit.reason)



@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_the_com_box_holds_every_pose_that_fits_its_lengths(name):
    """``x_box``'s COM part bounds every feasible COM: a pose with its lengths ``ik(pose)``
    has its COM within ``L_i + |b_i|`` of each anchor (eq. 6's outer balls), and a hanging EE
    with its attachments above the COM lies beyond ``L_i`` (about 1 pose in 8 here)."""
    robot = ROBOTS[name]()
    rng = np.random.default_rng(11)
    a = robot.anchors
    m = 300
    pos = np.c_[rng.uniform(a[:, :2].min(0), a[:, :2].max(0), (m, 2)),
                rng.uniform(a[:, 2].min() - 0.4, a[:, 2].min() - 0.02, m)]
    poses = np.c_[pos, rng.uniform(-0.6, 0.6, (m, 3))]
    program = cm._Program(robot)
    for pose, L in zip(poses, robot.ik(poses), strict=True):
        lo, hi = program.x_box(L)
        assert (lo[:3] <= pose[:3]).all() and (pose[:3] <= hi[:3]).all(), (pose, L)
