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
