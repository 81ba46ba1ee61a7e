"""FK model: zero-angle trilateration, the six-output LoLiMoT model, selection, storage."""

from __future__ import annotations

import functools

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cablefk.data.dataset import dataset_arrays
from cablefk.learn.features import Trilateration, make_features, zero_angle_position
from cablefk.learn.fk import (
    OUTPUTS,
    FKModel,
    error_stats,
    train_models,
    validation_split,
)
from cablefk.model.robot import Robot

from .conftest import ROBOTS, paper_robot


def _below_anchors(robot: Robot, frac: np.ndarray) -> np.ndarray:
    """Points inside the anchors' horizontal hull, 0.15-0.35 m below the lowest anchor."""
    a = robot.anchors
    centre = a[:, :2].mean(axis=0)
    half = 0.3 * (a[:, :2].max(axis=0) - a[:, :2].min(axis=0)) / 2
    xy = centre + (2 * frac[..., :2] - 1) * half
    z = a[:, 2].min() - 0.15 - 0.2 * frac[..., 2:]
    return np.concatenate([xy, z], axis=-1)


@functools.cache
def _robot_and_trilateration(name: str) -> tuple[Robot, Trilateration]:
    robot = ROBOTS[name]()  # built once: the paper's robot reads and validates config.yaml
    return robot, Trilateration(robot)


@pytest.mark.parametrize("name", sorted(ROBOTS))
@settings(max_examples=40, deadline=None)
@given(frac=st.lists(st.floats(0.0, 1.0), min_size=3, max_size=3))
def test_trilateration_inverts_zero_angle_ik(name, frac):
    robot, tri = _robot_and_trilateration(name)
    c = _below_anchors(robot, np.array(frac))
    lengths = robot.ik(np.r_[c, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(tri(lengths), c, atol=1e-9)
    np.testing.assert_allclose(tri.one(lengths), c, atol=1e-9)


def test_trilateration_is_vectorised_and_matches_single():
    robot = paper_robot()
    frac = np.random.default_rng(0).uniform(size=(5, 7, 3))
    c = _below_anchors(robot, frac)
    L = robot.ik(np.concatenate([c, np.zeros_like(c)], axis=-1))
    out = zero_angle_position(robot, L)
    assert out.shape == (5, 7, 3)
    np.testing.assert_allclose(out, c, atol=1e-9)


def test_one_cable_hangs_straight_below_and_two_cables_at_the_circle_bottom():
    one = Robot(anchors=[[0.1, 0.2, 0.5]], attachments=[[0.01, 0.0, 0.02]], mass=1.0,
                inertia=[1, 1, 1])
    np.testing.assert_allclose(Trilateration(one)([0.3]), [0.09, 0.2, 0.18], atol=1e-12)
    two = Robot(anchors=[[-0.2, 0.0, 0.5], [0.2, 0.0, 0.5]], attachments=[[0, 0, 0]] * 2,
                mass=1.0, inertia=[1, 1, 1])
    # Equal lengths 0.25: the circle's bottom lies midway, 0.15 m below the anchors.
    np.testing.assert_allclose(Trilateration(two)([0.25, 0.25]), [0.0, 0.0, 0.35], atol=1e-12)


def test_trilateration_off_the_manifold_stays_finite():
    robot = paper_robot()
    tri = Trilateration(robot)
    L = robot.ik(np.r_[0.0, 0.0, -0.1, 0, 0, 0]) * np.array([1.0, 1.2, 0.7, 1.0])
    assert np.all(np.isfinite(tri(L)))
    with pytest.raises(ValueError, match="lengths"):
        tri(np.ones(3))
    with pytest.raises(ValueError, match="NaN"):
        tri([0.3, np.nan, 0.3, 0.3])
    with pytest.raises(ValueError, match="features"):
        make_features(robot, "nonsense")
    with pytest.raises(ValueError, match="robot"):
        make_features(None, "trilateration")


def synthetic_dataset(n: int, seed: int = 0):
    """Lengths of commanded positions and a smooth 'gravity' map to a tilted, shifted pose."""
    robot = paper_robot()
    rng = np.random.default_rng(seed)
    c = np.c_[rng.uniform(-0.06, 0.06, n), rng.uniform(-0.12, 0.12, n),
              rng.uniform(-0.12, 0.05, n)]
    L = robot.ik(np.c_[c, np.zeros((n, 3))])
    pose = np.c_[c[:, 0] * (1 + 0.05 * c[:, 2]), c[:, 1] + 0.01 * c[:, 0] ** 2,
                 c[:, 2] - 0.005 - 0.05 * (c[:, 0] ** 2 + c[:, 1] ** 2),
                 0.8 * c[:, 1], -0.8 * c[:, 0], 0.3 * c[:, 0] * c[:, 1] / 0.01]
    return robot, L, pose


def test_fk_model_predicts_shapes_and_single_equals_batch():
    robot, L, pose = synthetic_dataset(1500)
    for features in ("lengths", "trilateration", "trilateration+lengths"):
        model = FKModel(6, features, robot).fit(L, pose)
        batch = model.predict(L[:20])
        assert batch.shape == (20, 6)
        single = np.array([model.predict(x) for x in L[:20]])
        assert single.shape == (20, 6)
        np.testing.assert_allclose(single, batch, rtol=1e-12, atol=1e-15)


# Two fits (~0.15 s): in make test.
@pytest.mark.extended
def test_trilateration_features_beat_raw_lengths():
    robot, L, pose = synthetic_dataset(3000)
    Lt, Pt = L[2000:], pose[2000:]
    raw = FKModel(8, "lengths", robot).fit(L[:2000], pose[:2000])
    tri = FKModel(8, "trilateration", robot).fit(L[:2000], pose[:2000])
    err_raw = np.abs(raw.predict(Lt) - Pt)[:, :3].mean()
    err_tri = np.abs(tri.predict(Lt) - Pt)[:, :3].mean()
    assert err_tri < 0.3 * err_raw
    assert err_tri < 1e-4  # m: the positions are nearly linear in the trilaterated point


def test_json_round_trip_is_exact_and_loads_alone(tmp_path):
    robot, L, pose = synthetic_dataset(800)
    model = FKModel([3, 4, 5, 2, 2, 1], "trilateration", robot, label="demo").fit(L, pose)
    path = tmp_path / "fk.json"
    model.save(path)
    back = FKModel.load(path)
    np.testing.assert_array_equal(back.predict(L), model.predict(L))
    np.testing.assert_array_equal(back.predict(L[3]), model.predict(L[3]))
    assert back.neurons == model.neurons == dict(zip(OUTPUTS, [3, 4, 5, 2, 2, 1], strict=True))
    assert back.label == "demo" and back.features == "trilateration"
    back.save(tmp_path / "again.json")
    assert (tmp_path / "again.json").read_bytes() == path.read_bytes()


def test_selection_by_validation_uses_the_held_out_minimum():
    robot, L, pose = synthetic_dataset(1500)
    fit, val = validation_split(len(L), 0.25, np.random.default_rng(1))
    assert len(set(fit) & set(val)) == 0 and len(fit) + len(val) == len(L)
    full = FKModel(10, "lengths", robot).fit(L[fit], pose[fit], L[val], pose[val])
    counts = full.validation_counts()
    for j, m in enumerate(full.models):
        assert counts[j] == int(np.argmin(m.history_["val_rmse"])) + 1
    chosen = full.select_by_validation(label="validation")
    assert list(chosen.neurons.values()) == counts and chosen.label == "validation"
    rmse = np.sqrt(np.mean((chosen.predict(L[val]) - pose[val]) ** 2, axis=0))
    best = [min(m.history_["val_rmse"]) for m in full.models]
    np.testing.assert_allclose(rmse, best, rtol=1e-9)
    with pytest.raises(ValueError, match="validation"):
        FKModel(3, "lengths", robot).fit(L, pose).validation_counts()


@pytest.mark.slow  # ~1 s quiet
def test_train_models_makes_the_three_models():
    robot, L, pose = synthetic_dataset(1200)
    settings_ = {"k_sigma": 0.4, "min_samples_leaf": None, "ridge": 1e-10,
                 "validation_fraction": 0.2, "max_neurons": 5, "stop_window": 2,
                 "stop_min_rel_gain": 0.01, "query_neuron_budget": 20,
                 "paper_neurons": dict(zip(OUTPUTS, [3, 3, 3, 2, 2, 1], strict=True)),
                 "improved_features": "trilateration", "improved_max_neurons": 5}
    out = train_models(L, pose, robot, settings_, np.random.default_rng(0))
    assert out["paper"].neurons == settings_["paper_neurons"]
    assert all(n <= 5 for n in out["validation"].neurons.values())
    for name in ("validation", "improved"):
        assert sum(out[name].neurons.values()) <= 20  # the query budget
        rec = out["selection"][name]
        assert [rec[o]["chosen"] for o in OUTPUTS] == list(out[name].neurons.values())
        assert all(rec[o]["chosen"] <= rec[o]["rule"] <= rec[o]["grown"] <= 5 for o in OUTPUTS)
    assert out["improved"].features == "trilateration"
    assert out["controller"] in ("validation", "improved")
    assert out["n_fit"] + out["n_val"] == len(L)
    again = train_models(L, pose, robot, settings_, np.random.default_rng(0))
    assert again["improved"].to_dict() == out["improved"].to_dict()  # deterministic
    # Extra (off-manifold) samples make the augmented model and change no other.
    _, L2, pose2 = synthetic_dataset(300, seed=9)
    aug = train_models(L, pose, robot, settings_, np.random.default_rng(0), extra=(L2, pose2))
    assert aug["n_extra"] == 300
    assert aug["paper"].to_dict() == out["paper"].to_dict()
    assert aug["validation"].to_dict() == out["validation"].to_dict()
    assert aug["improved"].to_dict() == out["improved"].to_dict()
    assert "augmented" not in out
    assert aug["augmented"].to_dict() != aug["improved"].to_dict()
    assert aug["selection"]["augmented"]["x"]["grown"] >= 1


def test_dataset_arrays_keeps_converged_samples_within_the_angle_limit():
    df = pd.DataFrame({"l1": [0.3, 0.31, 0.32, 0.33], "l2": [0.4, 0.41, 0.42, 0.43],
                       "x": [0.0, 0.01, 0.02, 0.03], "y": 0.0, "z": -0.1,
                       "alpha": [0.1, 0.2, 1.2, 0.0], "beta": 0.0, "gamma": 0.0,
                       "converged": [True, False, True, True],
                       "split": ["train", "train", "train", "test"]})
    L, P = dataset_arrays(df, "train", angle_limit_deg=45)
    np.testing.assert_array_equal(L, [[0.3, 0.4]])
    np.testing.assert_array_equal(P[:, 0], [0.0])
    assert len(dataset_arrays(df)[0]) == 3


def test_error_stats_reports_mm_and_deg():
    true = np.zeros((4, 6))
    pred = np.zeros((4, 6))
    pred[:, 0] = [0.001, -0.001, 0.002, 0.0]  # m
    pred[:, 3] = np.deg2rad(2.0)
    stats = {s["output"]: s for s in error_stats(pred, true)}
    assert stats["x"]["unit"] == "mm" and stats["x"]["mae"] == pytest.approx(1.0)
    assert stats["x"]["max"] == pytest.approx(2.0)
    assert stats["alpha"]["unit"] == "deg" and stats["alpha"]["rmse"] == pytest.approx(2.0)


def test_bad_input_gives_clear_errors(tmp_path):
    robot, L, pose = synthetic_dataset(300)
    with pytest.raises(ValueError, match="not fitted"):
        FKModel(3, "lengths", robot).predict(L[0])
    model = FKModel(3, "trilateration", robot).fit(L, pose)
    with pytest.raises(ValueError, match="shape"):
        model.predict(L[0, :3])
    with pytest.raises(ValueError, match="NaN"):
        model.predict(np.array([0.3, np.nan, 0.3, 0.3]))
    with pytest.raises(ValueError, match="NaN"):
        model.predict(np.array([[0.3, np.nan, 0.3, 0.3]]))
    with pytest.raises(ValueError, match="positive"):
        model.predict(-L[:2])
    with pytest.raises(ValueError, match="poses"):
        FKModel(3, "lengths").fit(L, pose[:, :5])
    with pytest.raises(ValueError, match="n_neurons"):
        FKModel([1, 2, 3])
    with pytest.raises(ValueError, match="path"):
        FKModel.load(tmp_path / "missing.json")
    (tmp_path / "other.json").write_text('{"format": "x"}')
    with pytest.raises(ValueError, match="format"):
        FKModel.load(tmp_path / "other.json")
    with pytest.raises(ValueError, match="validation_fraction"):
        validation_split(10, 1.5, np.random.default_rng(0))


def test_per_output_k_sigma_and_combine():
    robot, L, pose = synthetic_dataset(600)
    ks = [0.2, 0.25, 0.3, 0.35, 0.4, 0.45]
    model = FKModel(3, "lengths", robot, k_sigma=ks).fit(L, pose)
    assert [m.k_sigma for m in model.models] == ks
    a = FKModel(3, "lengths", robot, k_sigma=0.2).fit(L, pose)
    b = FKModel(3, "lengths", robot, k_sigma=0.4).fit(L, pose)
    mixed = FKModel.combine([a, b, a, b, a, b], label="mixed")
    pa, pb, pm = a.predict(L[:9]), b.predict(L[:9]), mixed.predict(L[:9])
    np.testing.assert_array_equal(pm[:, ::2], pa[:, ::2])
    np.testing.assert_array_equal(pm[:, 1::2], pb[:, 1::2])
    assert mixed.regressor_params["k_sigma"] == [0.2, 0.4] * 3
    with pytest.raises(ValueError, match="k_sigma"):
        FKModel(3, "lengths", robot, k_sigma=[0.2, 0.3])
    with pytest.raises(ValueError, match="same feature set"):
        FKModel.combine([a] * 5 + [FKModel(3, "trilateration", robot).fit(L, pose)])
