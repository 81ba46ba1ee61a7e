"""The config schema refuses missing or mistyped keys with a message naming them."""

from __future__ import annotations

import copy

import pytest
import yaml

from cablefk.model import config
from cablefk.model.robot import Robot

from .conftest import REPO, load_repo_config


def test_repo_config_is_valid():
    cfg = config.load(REPO / "config.yaml")
    assert Robot.from_config(cfg["robot"]).n_cables == 4


def deep_merge(base: dict, over: dict) -> dict:
    """``over`` merged into ``base`` key by key, as Snakemake merges --configfile files."""
    out = dict(base)
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = deep_merge(out[key], value)
        else:
            out[key] = value
    return out


def test_smoke_config_merged_over_repo_config_is_valid():
    with open(REPO / "tests" / "smoke_config.yaml") as fh:
        smoke = yaml.safe_load(fh) or {}
    config.validate(deep_merge(load_repo_config(), smoke))


def test_missing_robot_key_is_named():
    cfg = load_repo_config()
    del cfg["robot"]["mass"]
    with pytest.raises(config.ConfigError, match=r"robot.*'mass' is a required property"):
        config.validate(cfg)


def test_mistyped_robot_key_is_named():
    cfg = load_repo_config()
    cfg["robot"]["mass"] = "heavy"
    with pytest.raises(config.ConfigError, match=r"robot\.mass: 'heavy' is not of type"):
        config.validate(cfg)


def test_unknown_robot_key_is_named():
    cfg = load_repo_config()
    cfg["robot"]["masss"] = 0.6
    with pytest.raises(config.ConfigError, match="masss"):
        Robot.from_config(cfg["robot"])


def test_robot_from_config_validates_its_section():
    cfg = copy.deepcopy(load_repo_config()["robot"])
    cfg["inertia"] = [0.008, 0.008]
    with pytest.raises(config.ConfigError, match=r"robot\.inertia"):
        Robot.from_config(cfg)


def test_missing_top_level_key_is_named(tmp_path):
    cfg = load_repo_config()
    del cfg["seed"]
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(cfg))
    with pytest.raises(config.ConfigError, match="'seed' is a required property"):
        config.load(path)
