"""The config schema refuses missing or mistyped keys with a message naming them."""

from __future__ import annotations

import copy
import re

import pytest
import yaml

from cablefk import checks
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


# ------------------------------------------------------------ rules of the schema file
def object_nodes(node: dict, path: str = "") -> list[tuple[str, dict]]:
    """Every object schema under ``node`` with its key path."""
    found = [(path or "<top level>", node)] if node.get("type") == "object" else []
    for key, sub in node.get("properties", {}).items():
        found += object_nodes(sub, f"{path}.{key}" if path else key)
    return found


#: Objects whose keys are names of another library's settings, checked by cablefk.checks.
OPEN_MAPS = {"statics.clarabel"}


def test_every_object_of_the_schema_refuses_unknown_keys():
    nodes = object_nodes(config.schema())
    assert len(nodes) > 15
    loose = [p for p, node in nodes if node.get("additionalProperties") is not False]
    assert sorted(loose) == sorted(OPEN_MAPS)


def test_every_section_is_required():
    full = config.schema()
    assert full["additionalProperties"] is False
    assert sorted(full["required"]) == sorted(full["properties"])


def leaves(value, path=()):
    """``(path, value)`` of every number, string or bool in a config."""
    if isinstance(value, dict):
        return [leaf for k, v in value.items() for leaf in leaves(v, (*path, k))]
    if isinstance(value, list):
        return [leaf for i, v in enumerate(value) for leaf in leaves(v, (*path, i))]
    return [(path, value)]


def with_values(cfg: dict, paths: list[tuple], value_of) -> dict:
    """``cfg`` with the value at each of ``paths`` replaced by ``value_of(old value)``."""
    out = copy.deepcopy(cfg)
    for path in paths:
        node = out
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value_of(node[path[-1]])
    return out


def with_value(cfg: dict, path: tuple, value) -> dict:
    """``cfg`` with ``value`` at ``path``."""
    return with_values(cfg, [path], lambda _: value)


REPO_LEAVES = leaves(load_repo_config())
NUMBERS = [p for p, v in REPO_LEAVES if isinstance(v, int | float) and not isinstance(v, bool)]


def schema_at(path: tuple) -> dict:
    """The schema of the config value at ``path`` (properties, items and $ref followed)."""
    full = config.schema()
    node = full
    for key in path:
        node = node["items"] if isinstance(key, int) else node["properties"][key]
        while "$ref" in node:
            node = full["$defs"][node["$ref"].split("/")[-1]]
    return node


INTEGERS = [p for p in NUMBERS if p[:2] != ("statics", "clarabel")
            and "integer" in str(schema_at(p).get("type"))]


def test_every_number_refuses_nan_naming_its_key():
    """Every number set to NaN at once (one validation, the fast tier's form of the test
    below): the problems name each key."""
    lines = config.problems(with_values(load_repo_config(), NUMBERS, lambda _: float("nan")))
    named = {line.split(": nan is not a finite")[0] for line in lines
             if ": nan is not a finite" in line}
    assert len(NUMBERS) > 100
    assert sorted(config.key_path(p) for p in NUMBERS if config.key_path(p) not in named) == []


# One key at a time (~1 s for each value: a validation per number) in `make test`.
@pytest.mark.extended
@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf")],
                         ids=["nan", "inf", "-inf"])
def test_every_number_refuses_nan_and_infinity(bad):
    cfg = load_repo_config()
    assert len(NUMBERS) > 100
    for path in NUMBERS:
        name = config.key_path(path)
        with pytest.raises(config.ConfigError, match=re.escape(f"{name}: {bad} is not a finite")):
            config.validate(with_value(cfg, path, bad))


def test_every_count_refuses_a_decimal_point_naming_its_key():
    """Every count written with a decimal point at once (the fast tier's form of the test
    below): the problems name each key."""
    lines = config.problems(with_values(load_repo_config(), INTEGERS, float))
    named = {line.split(": ")[0] for line in lines if "is not of type 'integer'" in line}
    assert len(INTEGERS) > 40
    assert sorted(config.key_path(p) for p in INTEGERS if config.key_path(p) not in named) == []


@pytest.mark.extended
def test_every_count_refuses_a_decimal_point():
    cfg = load_repo_config()
    assert len(INTEGERS) > 40
    for path in INTEGERS:
        value = float(dict(leaves(cfg))[path])
        with pytest.raises(config.ConfigError,
                           match=re.escape(f"{config.key_path(path)}: {value} is not of type")):
            config.validate(with_value(cfg, path, value))


def mappings(value, path=()):
    if isinstance(value, dict):
        yield path
        for key, sub in value.items():
            yield from mappings(sub, (*path, key))


def test_every_mapping_refuses_an_unknown_key():
    cfg = load_repo_config()
    paths = [p for p in mappings(cfg) if p != ("statics", "clarabel")]
    assert len(paths) > 15
    for path in paths:
        bad = copy.deepcopy(cfg)
        node = bad
        for key in path:
            node = node[key]
        node["no_such_key"] = 1
        with pytest.raises(config.ConfigError, match=re.escape(
                f"{config.key_path(path)}: Additional properties are not allowed "
                "('no_such_key' was unexpected)")):
            config.validate(bad)


def test_repo_and_smoke_configs_pass_every_check():
    with open(REPO / "tests" / "smoke_config.yaml") as fh:
        smoke = yaml.safe_load(fh) or {}
    checks.check_config(load_repo_config())
    checks.check_config(deep_merge(load_repo_config(), smoke))


def test_checks_report_every_problem_at_once():
    cfg = load_repo_config()
    cfg["robot"]["inertia"] = [0.001, 0.001, 0.005]
    cfg["dataset"]["shards"] = 500
    with pytest.raises(config.ConfigError) as err:
        checks.check_config(cfg)
    assert "robot.inertia" in str(err.value) and "dataset.shards" in str(err.value)


def test_a_registered_check_runs(monkeypatch):
    monkeypatch.setattr(checks, "CHECKS", list(checks.CHECKS))
    checks.check("seed")(lambda cfg: [f"seed: {cfg['seed']} is unlucky; pick another"])
    with pytest.raises(config.ConfigError, match="seed: 20261213 is unlucky"):
        checks.check_config(load_repo_config())


def test_robot_refuses_an_inertia_no_rigid_body_has():
    cfg = copy.deepcopy(load_repo_config()["robot"])
    cfg["inertia"] = [0.001, 0.004, 0.002]
    with pytest.raises(ValueError, match=r"robot\.inertia: .* Iyy = 0\.004 > 0\.003"):
        Robot.from_config(cfg)
    cfg["inertia"] = [0.1, 0.2, 0.3]  # a flat plate: equality is a rigid body
    assert Robot.from_config(cfg).inertia.tolist() == [0.1, 0.2, 0.3]


def _mass_hint(overrides) -> str:
    from cablefk.model import config as cfgmod

    cfg = load_repo_config()
    cfg["robot"]["mass"] = "1e-10"
    (line,) = cfgmod.problems(cfg, overrides=overrides)
    return line


NESTED = "Snakemake reads the values inside a nested --config override"


@pytest.mark.parametrize("overrides, nested", [
    ({"robot": {"mass": "1e-10"}}, True),                 # --config "robot={mass: 1e-10}"
    ({"robot": {"mass": "1e-10", "x": {"y": 1}}}, True),
    ({"robot": "{mass: 1e-10}"}, False),                   # the section itself as text
    ({"robot.mass": "1e-10"}, False), ({"sim": {"mass": "1e-10"}}, False),
    ({"robot": {"inertia": [1, 2, 3]}}, False), (None, False), ({}, False)])
def test_the_nested_override_hint_is_given_only_for_a_value_inside_a_nested_override(
        overrides, nested):
    """A string where a number belongs gets the nested---config hint only when that very key
    came from a ``--config "section={key: value}"`` override (two levels deep); otherwise
    the YAML-exponent hint."""
    line = _mass_hint(overrides)
    assert (NESTED in line) is nested, line
    if not nested:
        assert line.endswith("YAML reads 1e-10 as a string: write the number with a decimal "
                             "point and a signed exponent (e.g. 1.0e-10 for 1e-10)")


def test_a_top_level_value_given_as_text_is_not_a_nested_override():
    from cablefk.model import config as cfgmod

    cfg = load_repo_config()
    cfg["seed"] = "3"
    (line,) = cfgmod.problems(cfg, overrides={"seed": "3"})
    assert line.startswith("seed: '3' is not of type 'integer'") and NESTED not in line


def test_at_most_max_listed_problems_are_shown_then_how_many_more():
    from cablefk.model import config as cfgmod

    n = cfgmod.MAX_LISTED
    for count, tail in [(n, None), (n + 1, "  ... and 1 more"), (n + 5, "  ... and 5 more")]:
        lines = [f"key{i:02d}: bad" for i in range(count)]
        with pytest.raises(cfgmod.ConfigError) as err:
            cfgmod.raise_problems(lines)
        shown = str(err.value).splitlines()
        assert shown[0] == "invalid config:" and shown[1:n + 1] == [f"  {x}" for x in lines[:n]]
        assert (shown[n + 1:] == [tail]) if tail else len(shown) == n + 1
    cfgmod.raise_problems([])  # nothing to say: no error


def test_problems_come_sorted_by_key_path_with_the_hints_for_counts_and_unknown_keys():
    from cablefk.model import config as cfgmod

    cfg = load_repo_config()
    cfg["seed"] = 2.0 ** 53  # a count written with an exponent: beyond any count
    cfg["dataset"]["n_train"] = 100.0
    cfg["robot"]["zzzz"] = 1  # nothing close to it: the known keys are listed
    lines = cfgmod.problems(cfg)
    assert [ln.split(":")[0] for ln in lines] == ["dataset.n_train", "robot", "seed"]
    assert lines[0].endswith("; a count is written as a whole number without a decimal point "
                             "(e.g. 2, not 2.0)")
    known = ", ".join(sorted(cfgmod.schema()["properties"]["robot"]["properties"]))
    assert lines[1].endswith(f"; remove it; known keys: {known}")
    assert lines[2] == ("seed: 9007199254740992.0 is not of type 'integer'; 9.0072e+15 is beyond "
                        "any count this config can use (YAML reads a number with an exponent as a "
                        "float): write a whole number")
    cfg["seed"] = 2.0 ** 53 - 1
    assert cfgmod.problems(cfg)[2].endswith("without a decimal point (e.g. 2, not 2.0)")
