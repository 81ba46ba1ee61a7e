"""Contracts of cablefk.physics.exact not pinned elsewhere.

- ``taut_guess``: a cable whose length at the pose is within ``TAUT_GUESS`` of its own
  (inclusive) starts taut; where none is, every cable does;
- ``FKSolution.solved``: exact or neutral, per query of a batch (a bool for one query);
- ``solve_exact`` refuses an unknown ``backend`` and an estimate of the wrong shape, naming
  the argument, before any work;
- ``solve_exact`` on infeasible lengths (the outer balls of eq. 6 miss) says "infeasible"
  with a NaN pose on both back-ends.
"""

from __future__ import annotations

import numpy as np
import pytest

from cablefk.physics import exact

from .conftest import paper_robot

POSE = np.array([0.01, -0.01, 0.08, 0.05, -0.04, 0.02])


def test_taut_guess_is_inclusive_and_all_taut_when_none_is():
    robot = paper_robot()
    at = robot.ik(POSE[None])  # (1, 4) lengths at the pose
    # Lengths longer than at the pose by: 0 (taut), TAUT_GUESS/2 (taut), a bit over (slack).
    L = at + np.array([[0.0, exact.TAUT_GUESS / 2, 2 * exact.TAUT_GUESS, 0.5]])
    assert exact.taut_guess(robot, POSE[None], L).tolist() == [[True, True, False, False]]
    slack = at + 0.1
    assert exact.taut_guess(robot, POSE[None], slack).tolist() == [[True] * 4]


def test_taut_guess_takes_the_bound_itself_as_taut():
    robot = paper_robot()
    pose = POSE[None]
    at = robot.ik(pose)
    # Shift the lengths so that L - TAUT_GUESS equals the length at the pose exactly.
    L = at + exact.TAUT_GUESS
    L[0, 1:] += 0.1
    exact_bound = (L[0, 0] - exact.TAUT_GUESS) == at[0, 0]
    if not exact_bound:
        pytest.skip("rounding moved the bound; the inclusive test needs an exact tie")
    assert exact.taut_guess(robot, pose, L)[0].tolist() == [True, False, False, False]


def _solution(status):
    m = len(status) if isinstance(status, list) else None
    shape = (m,) if m else ()
    return exact.FKSolution(pose=np.zeros(shape + (6,)), tension=np.zeros(shape + (4,)),
                            taut=np.zeros(shape + (4,), bool), residual=np.zeros(shape),
                            status=np.array(status) if m else status,
                            estimate=np.zeros(shape + (6,)), extrapolated=False)


def test_solved_is_exact_or_neutral_per_query():
    statuses = list(exact.STATUSES)
    assert _solution(statuses).solved.tolist() == [True, True, False, False]
    for status, want in zip(statuses, [True, True, False, False], strict=True):
        assert _solution(status).solved is want


def test_solve_exact_refuses_a_bad_backend_and_estimate_shape():
    robot = paper_robot()
    L = robot.ik(POSE[None])
    with pytest.raises(ValueError, match="backend: expected 'c' or 'numpy', got 'fortran'"):
        exact.solve_exact(robot, L, POSE[None], backend="fortran")
    with pytest.raises(ValueError, match=r"estimate: expected shape \(1, 6\), got \(1, 5\)"):
        exact.solve_exact(robot, L, POSE[None, :5])
    with pytest.raises(ValueError, match=r"estimate: expected shape \(2, 6\)"):
        exact.solve_exact(robot, np.vstack([L, L]), POSE[None])


@pytest.mark.parametrize("backend", ["numpy", "c"])
def test_lengths_whose_outer_balls_miss_are_infeasible(backend):
    if backend == "c" and exact.BACKEND != "c":
        pytest.skip("compiled extension not built")
    robot = paper_robot()
    L = 0.05 * robot.ik(POSE[None])
    out = exact.solve_exact(robot, L, POSE[None], backend=backend)
    assert out["status"].tolist() == ["infeasible"]
    assert np.all(np.isnan(out["pose"])) and np.all(np.isnan(out["tension"]))
    assert not out["taut"].any() and np.isnan(out["residual"][0])


#: The module constants the compiled path takes, each with another value.
_CHANGED = {"STEP_LIMIT": (0.04, 0.9), "ITERS": exact.ITERS + 1, "ROUNDS": exact.ROUNDS + 1,
            "HEIGHT_TIE": exact.HEIGHT_TIE * 2, "GUARD_ITERS": exact.GUARD_ITERS + 1,
            "TAUT_GUESS": exact.TAUT_GUESS * 2, "TRUST_RADIUS": (0.0, 0.0),
            "AGREE": (exact.AGREE[0] * 2, exact.AGREE[1] * 2),
            "RETRY_ITERS": exact.RETRY_ITERS + 1,
            "TILTED_STARTS": tuple(exact.TILTED_STARTS)[:1]}


@pytest.mark.skipif(exact.BACKEND != "c", reason="the compiled extension is not built")
@pytest.mark.parametrize("name", sorted(_CHANGED))
def test_the_compiled_setup_is_rebuilt_when_any_solver_constant_changes(name, monkeypatch):
    """``compiled_setup``: cached per robot and rebuilt when a module constant changed (tests
    change them, e.g. ``TRUST_RADIUS = (0, 0)`` to force the guards): a stale setup would
    run the old constants in C while the numpy path runs the new ones."""
    assert len(_CHANGED) == len(exact.settings_key())  # every constant the key holds
    robot = paper_robot()
    before = exact.compiled_setup(robot)
    monkeypatch.setattr(exact, name, _CHANGED[name])
    assert exact.compiled_setup(robot) is not before
    monkeypatch.undo()
    assert exact.compiled_setup(robot) is not None
