"""Every stage refuses what it cannot answer (issue 23): empty tables, too few samples for a
model's neurons, a robot that cannot hold the EE where the sweeps command it, and the checks
across keys that run at parse time."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import yaml

from cablefk import files
from cablefk.checks import check_config
from cablefk.data import dataset
from cablefk.learn.fk import FKModel
from cablefk.model.config import ConfigError

from .conftest import REPO, load_repo_config
from .test_config import deep_merge
from .test_fk import synthetic_dataset


def test_an_empty_table_is_refused_naming_the_file_and_the_cause(tmp_path):
    path = tmp_path / "ee_size.csv"
    with pytest.raises(files.EmptyTable, match=r"ee_size\.csv: the table has no rows; every "
                                                r"run stopped"):
        files.write_table(pd.DataFrame({"a": []}), path, why_empty="every run stopped")
    with pytest.raises(files.EmptyTable, match="no columns"):
        files.write_table(pd.DataFrame(), path)
    assert not path.exists() and not path.with_suffix(".md").exists()
    files.write_table(pd.DataFrame({"a": [1.0]}), path)
    assert path.read_text().startswith("a\n")


def test_a_fit_with_too_few_samples_for_its_neurons_is_refused():
    robot, L, pose = synthetic_dataset(60)
    FKModel(12, "lengths", robot).fit(L, pose)  # 12 x 5 = 60: enough
    with pytest.raises(ValueError, match=r"n_neurons: 10 neurons of output x have 8 "
                                         r"parameters each and need at least 80"):
        FKModel([10, 3, 3, 3, 3, 3], "trilateration+lengths", robot).fit(L, pose)


def _frame(offsets):
    cmd = np.zeros((len(offsets), 3))
    rest = cmd + np.c_[np.zeros(len(offsets)), np.zeros(len(offsets)), offsets]
    return pd.DataFrame({"x": rest[:, 0], "y": rest[:, 1], "z": rest[:, 2],
                         "commanded_x": cmd[:, 0], "commanded_y": cmd[:, 1],
                         "commanded_z": cmd[:, 2], "converged": True, "status": "converged",
                         "alpha": 0.0, "beta": 0.0, "gamma": 0.0,
                         "l1": 0.3, "l2": 0.3, "l3": 0.3, "l4": 0.3})


def test_reach_is_reported_and_a_far_resting_run_is_stopped():
    near = _frame(np.full(20, -0.01))
    dataset.check_reach(near, far_m=0.05, max_share=0.1)
    np.testing.assert_allclose(dataset.rest_distances(near), 0.01)
    mirrored = _frame(np.r_[np.full(17, -0.01), np.full(3, -0.2)])  # 15 % rest 200 mm away
    with pytest.raises(ValueError, match=r"^robot, sweeps: 3 of 20 converged samples \(15\.0 %\) "
                                         r"rest farther than dataset\.reach_far_m = 50 mm"):
        dataset.check_reach(mirrored, far_m=0.05, max_share=0.1)
    dataset.check_reach(mirrored, far_m=0.05, max_share=0.15)  # the share is a key


def test_the_summary_reports_the_rest_distances():
    from cablefk.data.dataset import columns

    df = pd.DataFrame({c: np.zeros(4) for c in columns(4)})
    df["converged"] = True
    df["status"] = "converged"
    df["split"] = "train"
    df["z"] = [-0.01, -0.02, -0.03, -0.2]
    rows = dict(zip(*dataset.summary(df, 45.0, 4, far_m=0.05)[["quantity", "value"]]
                    .to_numpy().T, strict=True))
    assert rows["rest-to-commanded distance, converged: max"] == pytest.approx(200.0)
    assert rows["rest-to-commanded distance, converged: median"] == pytest.approx(25.0)
    assert rows["converged resting farther than 50 mm (dataset.reach_far_m)"] == 1
    assert rows["converged resting farther than dataset.reach_far_m: share"] == 25.0


@pytest.mark.parametrize("overlay", ["smoke_config.yaml", "smoke_config_3cable.yaml",
                                     "smoke_config_uneven.yaml"])
def test_the_repos_configs_pass_the_new_checks(overlay):
    cfg = load_repo_config()
    check_config(cfg)
    smoke = deep_merge(cfg, yaml.safe_load((REPO / "tests/smoke_config.yaml").read_text()))
    check_config(deep_merge(smoke, yaml.safe_load((REPO / "tests" / overlay).read_text())))


@pytest.mark.parametrize("rate, ok", [(125.0, True), (250.0, True), (50.0, True),
                                      (333.0, False), (1000.0, False), (100.0, False)])
def test_control_rate_against_the_time_step(rate, ok):
    cfg = deep_merge(load_repo_config(), {"control": {"rate": rate}})
    if ok:
        check_config(cfg)
    else:
        with pytest.raises(ConfigError, match="control.rate"):
            check_config(cfg)


def _rate_problems(rate: float, dt: float) -> list[str]:
    from cablefk import checks

    return list(checks.control_rate_fits_the_time_step(
        {"control": {"rate": rate}, "sim": {"timestep": dt}}))


def test_a_control_rate_off_the_time_step_is_refused_with_rates_that_fit():
    assert _rate_problems(333.0, 0.004) == [
        "control.rate: 333 Hz gives a control period of 3.003 ms, not a whole number of "
        "sim.timestep = 4 ms steps; the plant advances in whole steps: choose a rate of "
        "1 / (k x timestep), e.g. [250.0, 125.0, 50.0, 25.0] Hz, or change sim.timestep"]
    # The suggestions are 1 / (k dt) for k = 1, 2, 5, 10, up to 1 MHz inclusive.
    assert "e.g. [1000000.0, 400000.0, 200000.0] Hz" in _rate_problems(3e5, 5e-7)[0]


@pytest.mark.parametrize("period, error, ok", [
    (0.5, 0.9e-9, True), (0.5, 1.1e-9, False),      # below 1 s: 1e-9 s of slack
    (1.5, 1.4e-9, True), (1.5, 1.6e-9, False),      # above: 1e-9 of the period
    (3.0, 2.9e-9, True), (3.0, 3.1e-9, False)])
def test_the_rate_check_allows_rounding_of_one_part_in_a_billion(period, error, ok):
    assert (_rate_problems(1.0 / (period + error), 0.004) == []) is ok


def _helix_problems(**helix) -> list[str]:
    from cablefk import checks

    spec = {"coefficient": 0.0625, "t_start": 0.0, "t_end": 2.0, "offset": [0.0, 0.0, 0.125],
            "duration": 20.0, "time_law": "linear", **helix}
    sweeps = {"x": [-0.5, 0.5], "y": [-0.5, 0.5], "z": [0.125, 0.25],
              "spacing": [0.005, 0.005, 0.01], "line_axis": "y"}
    return list(checks.helix_inside_sweeps({"control": {"helix": spec}, "sweeps": sweeps}))


def test_a_helix_touching_the_sweeps_is_inside_and_one_leaving_them_is_named_where():
    """z = c t + z0 runs from exactly 0.125 to exactly 0.25 m: the sweeps' own bounds."""
    assert _helix_problems() == []
    late = _helix_problems(t_end=2.0 + 1 / 2048)  # leaves only at the very end
    assert late == ["control.helix: the path leaves the sweeps at t = 2 rad: z = 0.25 m "
                    "outside sweeps.z = [0.125, 0.25] (the FK model knows only the sweeps); "
                    "change control.helix.t_end, coefficient or offset, or widen sweeps.z"]
    early = _helix_problems(offset=[0.0, 0.0, 0.1240234375])  # below from t = 0 to 0.016
    assert early[0].startswith("control.helix: the path leaves the sweeps at t = 0 rad: "
                               "z = 0.124 m outside sweeps.z")


def test_a_helix_is_tested_finely_enough_to_see_it_graze_the_sweeps():
    """y = c t cos t peaks inside the path (t = 0.86 rad): a bound 0.1 um below that peak is
    left between the samples of a coarse grid (50 points: 0.65 um below the peak) but not
    between HELIX_SAMPLES points (at most 0.02 um below)."""
    t = np.linspace(0.84, 0.88, 400_001)
    peak = float(np.max(0.0625 * t * np.cos(t)))
    from cablefk import checks

    spec = {"coefficient": 0.0625, "t_start": 0.0, "t_end": 2.0, "offset": [0.0, 0.0, 0.125],
            "duration": 20.0, "time_law": "linear"}
    sweeps = {"x": [-0.5, 0.5], "y": [-0.5, peak - 1e-7], "z": [0.125, 0.25],
              "spacing": [0.005, 0.005, 0.01], "line_axis": "y"}
    problems = list(checks.helix_inside_sweeps({"control": {"helix": spec}, "sweeps": sweeps}))
    assert len(problems) == 1 and "y = 0.03507 m outside sweeps.y" in problems[0]


def test_the_sweeps_are_judged_against_the_highest_anchor():
    """Anchors at uneven heights: only the highest anchor, plus the attachment reach, bounds
    where a hanging EE can rest."""
    from cablefk import checks

    cfg = load_repo_config()
    anchors = [list(map(float, a)) for a in cfg["robot"]["anchors"]]
    anchors[0][2] = 0.10  # one anchor lowered by 16 cm: the others stay at 0.26 m
    robot_cfg = {**cfg["robot"], "anchors": anchors}
    inside = {"robot": robot_cfg, "sweeps": {**cfg["sweeps"], "z": [-0.04, 0.22]}}
    assert list(checks.sweeps_below_the_anchors(inside)) == []
    reach = float(np.linalg.norm(np.asarray(cfg["robot"]["attachments"], float), axis=1).max())
    above = {"robot": robot_cfg, "sweeps": {**cfg["sweeps"], "z": [-0.04, 0.26 + reach]}}
    (problem,) = checks.sweeps_below_the_anchors(above)
    assert problem.startswith(f"sweeps.z: the highest layer, z = {0.26 + reach:g} m, is not "
                              "below the anchors (robot.anchors: highest z 0.26 m, plus ")


def test_the_neuron_caps_are_judged_against_the_samples_that_fit():
    """lolimot.max_neurons fits on n_train minus the validation part: a cap that n_train
    alone would allow but the fitting part does not is refused."""
    from cablefk import checks

    cfg = load_repo_config()
    n = len(cfg["robot"]["anchors"])
    n_train, frac = 1000, 0.25
    n_fit = n_train - round(frac * n_train)  # 750
    cap = n_fit // (n + 1) + 1  # 151 neurons x 5 parameters = 755 > 750, but <= 1000
    lo = {**cfg["lolimot"], "validation_fraction": frac, "max_neurons": cap,
          "improved_max_neurons": 1, "paper_neurons": dict.fromkeys(cfg["lolimot"]
                                                                    ["paper_neurons"], 1)}
    problems = list(checks.split_can_fit_the_neurons(
        {"lolimot": lo, "robot": cfg["robot"], "dataset": {**cfg["dataset"], "n_train": n_train}}))
    assert problems == [f"lolimot.max_neurons: {cap} neurons of {n + 1} parameters each need at "
                        f"least {cap * (n + 1)} training samples, but dataset.n_train = "
                        f"{n_train} gives {n_fit}; raise dataset.n_train or lower "
                        "lolimot.max_neurons"]
    lo["max_neurons"] = cap - 1
    assert list(checks.split_can_fit_the_neurons(
        {"lolimot": lo, "robot": cfg["robot"], "dataset": {**cfg["dataset"], "n_train": n_train}}
    )) == []


def test_a_settle_budget_of_exactly_the_least_time_is_enough():
    """sim.max_steps x sim.timestep "at least" MIN_SETTLE_TIME_S: the bound itself passes."""
    from cablefk import checks

    def problems(dt, steps):
        return list(checks.settle_budget_covers_a_swing(
            {"sim": {"timestep": dt, "max_steps": steps}}))

    assert problems(checks.MIN_SETTLE_TIME_S, 1) == []
    assert problems(0.004, 24) == [
        "sim.timestep, sim.max_steps: 24 steps of 0.004 s simulate 0.096 s per settle, under "
        "0.1 s: no swing settles in that; use a step of a few ms (config.yaml: 0.004) or raise "
        "sim.max_steps"]


def _planned_samples(cfg) -> tuple[int, int]:
    from cablefk.data.sweeps import SweepParams

    params = SweepParams.from_config(cfg["sweeps"])
    return params.n_samples, params.n_sweeps


def test_every_documented_bound_of_the_cross_key_checks_is_inclusive():
    """Each check says "at most" or "between": the bound itself passes, one past it fails."""
    from cablefk import checks

    cfg = load_repo_config()
    n_samples, n_sweeps = _planned_samples(cfg)

    def refused(check, **sections):
        merged = {k: ({**cfg[k], **v} if isinstance(v, dict) else v) for k, v in sections.items()}
        return list(check({**cfg, **merged}))

    assert refused(checks.sample_cap, dataset={"max_samples": n_samples}) == []
    assert refused(checks.sample_cap, dataset={"max_samples": n_samples - 1}) != []
    half = n_samples // 2
    assert refused(checks.split_fits_the_sweeps,
                   dataset={"n_train": half, "n_test": n_samples - half}) == []
    assert refused(checks.split_fits_the_sweeps,
                   dataset={"n_train": half, "n_test": n_samples - half + 1}) != []
    for shards, ok in [(1, True), (n_sweeps, True), (0, False), (n_sweeps + 1, False)]:
        assert (refused(checks.shards_fit_the_layers, dataset={"shards": shards}) == []) is ok
    room = n_samples - int(cfg["dataset"]["n_test"])
    for size, ok in [(room, True), (room + 1, False)]:
        assert (refused(checks.learning_curve_sizes_fit_the_split,
                        learning_curves={"sizes": [10, size]}) == []) is ok
    n = len(cfg["robot"]["anchors"])
    for k, ok in [(1, True), (n, True), (0, False), (n + 1, False)]:
        assert (refused(checks.shell_cable_exists, workspace={"shell_cable": k}) == []) is ok
    for ticks, ok in [(checks.MAX_CONTROL_TICKS, True), (checks.MAX_CONTROL_TICKS + 1, False)]:
        assert (refused(checks.control_ticks_are_bounded,
                        benchmarks={"control_ticks": ticks}) == []) is ok
    dt = checks.MAX_TIMESTEP_S
    assert refused(checks.time_step_and_gravity_can_settle, sim={"timestep": dt}) == []
    assert refused(checks.time_step_and_gravity_can_settle, sim={"timestep": dt * 1.01}) != []
    g = checks.MAX_STEP_FALL_M / 0.004 ** 2  # the fall in one step exactly at the bound
    assert refused(checks.time_step_and_gravity_can_settle, sim={"timestep": 0.004},
                   robot={"gravity": g}) == []
    (line,) = refused(checks.time_step_and_gravity_can_settle, sim={"timestep": 0.004},
                      robot={"gravity": g * 1.5})
    assert line.startswith("robot.gravity, sim.timestep: the EE falls g x timestep^2 = 1.5 m "
                           "in one step")


@pytest.mark.parametrize("kind, count", [("lengths", 4), ("trilateration", 3),
                                         ("trilateration+lengths", 7)])
def test_the_improved_models_inputs_are_counted_per_feature_kind(kind, count):
    """An improved model of ``lolimot.improved_max_neurons`` neurons needs neurons x (inputs +
    1) samples, the inputs being its feature kind's (cablefk.learn.features)."""
    from cablefk import checks
    from cablefk.learn import features
    from cablefk.model.robot import Robot

    cfg = load_repo_config()
    rng = np.random.default_rng(0)
    robot = Robot.from_config(cfg["robot"])
    L = robot.ik(np.c_[rng.uniform(-0.05, 0.05, (3, 2)), rng.uniform(0, 0.1, 3), np.zeros((3, 3))])
    assert features.make_features(robot, kind)(L).shape[1] == count
    assert checks._feature_count(kind, robot.n_cables) == count
