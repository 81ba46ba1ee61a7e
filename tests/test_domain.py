"""The learned FK's domain (issue 23): flags on every answer it cannot vouch for."""

from __future__ import annotations

import json

import numpy as np
import pytest

from cablefk.cli import EXIT_EXTRAPOLATED, EXIT_INFEASIBLE, main
from cablefk.learn.domain import RESIDUAL_FLOOR, RESIDUAL_MARGIN, ik_residual
from cablefk.learn.fk import FKModel

from .conftest import paper_robot
from .test_fk import synthetic_dataset


def physical_dataset(n: int, seed: int = 0):
    """Poses tilting smoothly with their position and their IK lengths (every cable taut, as
    at a settled rest pose: the IK of the pose is its lengths)."""
    robot = paper_robot()
    rng = np.random.default_rng(seed)
    c = np.c_[rng.uniform(-0.06, 0.06, n), rng.uniform(-0.12, 0.12, n),
              rng.uniform(-0.12, 0.05, n)]
    pose = np.c_[c, 1.5 * c[:, 1] ** 2 + 0.3 * c[:, 1], -0.3 * c[:, 0], 5 * c[:, 0] * c[:, 1]]
    return robot, robot.ik(pose), pose


@pytest.fixture(scope="module")
def fitted():
    robot, L, pose = physical_dataset(800)
    return FKModel(6, "trilateration+lengths", robot).fit(L, pose), L


@pytest.fixture(scope="module")
def model_path(fitted, tmp_path_factory):
    path = tmp_path_factory.mktemp("domain") / "fk_model.json"
    fitted[0].save(path)
    return path


def test_fit_calibrates_the_threshold_on_its_training_residuals(fitted):
    model, L = fitted
    worst = ik_residual(model.robot, L, model.predict(L)).max()
    assert model.domain_threshold_ == pytest.approx(max(RESIDUAL_MARGIN * worst,
                                                        RESIDUAL_FLOOR))
    assert model.domain_threshold_ < 5e-3  # the model error, mm-sized
    rough = FKModel(1, "lengths", model.robot).fit(L, model.predict(L))
    worst = ik_residual(model.robot, L, rough.predict(L)).max()
    assert RESIDUAL_MARGIN * worst > RESIDUAL_FLOOR
    assert rough.domain_threshold_ == pytest.approx(RESIDUAL_MARGIN * worst)


def test_fresh_samples_of_the_training_manifold_are_not_flagged(fitted):
    model, _ = fitted
    _, L, _ = physical_dataset(400, seed=3)
    inner = L[~model.domain(L).outside_box]
    assert len(inner) > 300
    assert not model.domain(inner).extrapolated.any()


@pytest.mark.parametrize("lengths, infeasible", [
    ([300.0, 310.0, 290.0, 300.0], False),  # mm instead of m
    ([0.1, 0.3, 0.1, 0.3], True),  # the outer balls of eq. 6 do not meet
    ([1e6] * 4, False),
    ([0.05, 0.05, 0.05, 0.05], True),
])
def test_out_of_domain_lengths_are_flagged(fitted, lengths, infeasible):
    model, _ = fitted
    pose, dom = model.predict_checked(np.array(lengths))
    assert pose.shape == (6,)
    assert dom.extrapolated and dom.outside_box
    assert dom.infeasible is infeasible
    assert dom.reasons()


def test_lengths_off_the_manifold_inside_the_box_are_far(fitted):
    model, L = fitted
    base = L[np.argsort(np.abs(L - L.mean(axis=0)).max(axis=1))[0]]  # well inside the box
    off = base + np.array([0.02, -0.02, 0.02, -0.02])
    dom = model.domain(off)
    assert not dom.outside_box and not dom.infeasible
    assert dom.far and dom.ik_residual > dom.threshold
    assert not model.domain(base).extrapolated


def test_batch_and_single_agree(fitted):
    model, L = fitted
    queries = np.vstack([L[:5], [[0.1, 0.3, 0.1, 0.3]], L[:2] * 1000])
    batch = model.domain(queries)
    single = [model.domain(q).extrapolated for q in queries]
    assert list(batch.extrapolated) == single == [False] * 5 + [True] * 3


def test_threshold_survives_save_and_load(fitted, model_path):
    loaded = FKModel.load(model_path)
    assert loaded.domain_threshold_ == fitted[0].domain_threshold_


def test_select_copies_are_uncalibrated_until_calibrated(fitted):
    model, L = fitted
    small = model.select([1] * 6)
    assert small.domain_threshold_ is None
    assert not small.domain(L[0] + 0.02).far  # no threshold: not judged
    assert small.calibrate_domain(L).domain_threshold_ > model.domain_threshold_


def test_train_models_calibrates_every_model():
    from cablefk.learn.fk import train_models

    robot, L, pose = synthetic_dataset(500)
    settings = {"k_sigma": 0.4, "paper_neurons": dict.fromkeys("x y z alpha beta gamma"
                                                                .split(), 2),
                "max_neurons": 3, "improved_max_neurons": 3, "improved_features":
                "trilateration", "validation_fraction": 0.2, "stop_window": 2,
                "stop_min_rel_gain": 0.0, "query_neuron_budget": None}
    out = train_models(L, pose, robot, settings, np.random.default_rng(0))
    for name in ("paper", "validation", "validation_full", "improved", "improved_full"):
        assert out[name].domain_threshold_ is not None, name


def test_fast_path_refuses_non_positive_lengths(fitted):
    model, L = fitted
    for bad in (-L[0], np.r_[0.0, L[0][1:]]):
        with pytest.raises(ValueError, match="must be positive"):
            model.predict(np.ascontiguousarray(bad))
    assert model.predict(L[0]).shape == (6,)


@pytest.mark.parametrize("lengths, status", [
    (["300", "310", "290", "300"], EXIT_EXTRAPOLATED),
    (["0.1", "0.3", "0.1", "0.3"], EXIT_INFEASIBLE),
    (["1e6", "1e6", "1e6", "1e6"], EXIT_EXTRAPOLATED),
])
def test_cli_prints_the_flag_and_exits_non_zero(model_path, lengths, status, capsys):
    assert main(["fk", str(model_path), *lengths]) == status
    out = capsys.readouterr().out
    assert "domain = extrapolated" in out
    assert main(["fk", str(model_path), *lengths, "--json"]) == status
    data = json.loads(capsys.readouterr().out)
    assert data["domain"]["extrapolated"] is True
    assert data["domain"]["infeasible"] is (status == EXIT_INFEASIBLE)


def test_cli_in_domain_exits_zero_without_a_flag(fitted, model_path, capsys):
    _, L = fitted
    assert main(["fk", str(model_path), *map(str, L[3])]) == 0
    assert "domain" not in capsys.readouterr().out


def test_deeply_nested_model_file_is_refused_naming_it(tmp_path, capsys):
    path = tmp_path / "deep.json"
    path.write_text("[" * 100_000 + "]" * 100_000)
    with pytest.raises(ValueError, match="deep.json.*nested too deeply"):
        FKModel.load(path)
    assert main(["fk", str(path), "0.4", "0.4", "0.4", "0.4"]) == 2
    assert "deep.json" in capsys.readouterr().err


class _Estimator:
    """An estimator object like FKModel: predict (the true-ish pose) and extrapolated."""

    def __init__(self, robot, limit: float) -> None:
        self.robot, self.limit, self.calls = robot, limit, []

    def predict(self, lengths):
        return np.r_[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]

    def extrapolated(self, lengths):
        self.calls.append(len(lengths))
        return np.asarray(lengths)[:, 0] > self.limit


def test_loop_records_per_tick_whether_its_feedback_was_extrapolated():
    from cablefk.control.loop import ControlParams, track

    from .test_control import QuasiStaticPlant, StepPath

    robot = paper_robot()
    start, target = np.zeros(3), np.array([0.03, 0.0, 0.0])
    params = ControlParams(rate=10.0, feedforward=False)
    est = _Estimator(robot, limit=float(robot.ik(np.r_[0.015, 0, 0, 0, 0, 0])[0]))
    run = track(robot, QuasiStaticPlant(robot, point_mass=False),
                StepPath(start, target, 2.0), params, feedback="true", estimator=est.predict)
    assert run.frame["extrapolated"].isna().all()  # true feedback: the estimate is not used
    run = track(robot, QuasiStaticPlant(robot, point_mass=False),
                StepPath(start, target, 2.0), params, feedback="true", estimator=est.predict,
                domain=est.extrapolated)
    assert run.frame["extrapolated"].isna().all()
    # Estimate feedback: the bound method's object judges every logged tick, in one call.
    est.calls.clear()
    plant = QuasiStaticPlant(robot, point_mass=False)
    run = track(robot, plant, StepPath(start, target, 2.0), params, feedback="estimate",
                estimator=est.predict)
    flags = run.frame["extrapolated"]
    assert est.calls == [len(run.frame)]
    expected = run.frame["lm1"].to_numpy() > est.limit
    assert flags.dtype == "boolean" and list(flags) == list(expected)
    assert expected.any() and not expected.all()


@pytest.mark.parametrize("lengths", [["1e200"] * 4, ["1e300", "0.3", "0.3", "0.3"],
                                     ["1e155"] * 4])
def test_absurd_finite_lengths_are_flagged_not_called_nan(model_path, lengths, capsys):
    status = main(["fk", str(model_path), *lengths])
    captured = capsys.readouterr()
    assert "NaN or infinite" not in captured.err + captured.out
    assert status == EXIT_EXTRAPOLATED and "domain = extrapolated" in captured.out


def test_huge_balls_are_feasible_and_one_huge_ball_does_not_hide_infeasibility(fitted):
    from cablefk.learn.domain import _infeasible

    model, _ = fitted
    L = np.array([[1e200] * 4, [1e300, 0.1, 0.3, 0.1], [0.4, 0.4, 0.4, 0.4], [0.1, 0.3, 0.1, 0.3]])
    assert _infeasible(model.robot, L).tolist() == [False, True, False, True]


def test_the_compiled_query_refuses_non_positive_lengths_itself(fitted):
    from cablefk.learn import kernel

    model, L = fitted
    if model._query is None:
        pytest.skip("no compiled kernel (CABLEFK_NO_EXTENSION or no compiler)")
    bad = np.ascontiguousarray(np.r_[L[0][:2], 0.0, L[0][3:]])
    with pytest.raises(ValueError, match=r"^L: cable lengths must be positive \(m\)$"):
        model._query.one(bad)
    with pytest.raises(ValueError, match="NaN or infinite"):
        model._query.one(np.r_[L[0][:3], np.nan])
    f = model._fused
    bare = kernel.build(f.centre, f.inv2, f.W, f.offsets, kind=model._transform.kind,
                        tri=model._transform.tri.packed(), n_in=4, name="L")
    assert bare.one(bad).shape == (6,)  # the check is the model's, not every kernel's


def test_fast_path_costs_reports_the_checks_share(fitted):
    from cablefk.learn.fk import fast_path_costs

    model, L = fitted
    costs = fast_path_costs(model, L[:50], 200)
    assert set(costs) == {"predict_us", "kernel_only_us", "length_check_us",
                          "length_check_pct", "predict_checked_us"}
    assert costs["predict_us"] > 0 and np.isfinite(costs["length_check_pct"])
