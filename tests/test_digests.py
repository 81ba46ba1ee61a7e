"""No silent corruption (issue 23): content digests of shards and model files, duplicate YAML
keys, booleans written for counts."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from cablefk import files
from cablefk.checks import check_config, check_config_files
from cablefk.data import shards
from cablefk.learn.fk import FKModel
from cablefk.model import config as cfgmod
from cablefk.model.config import ConfigError

from .conftest import load_repo_config
from .test_fk import synthetic_dataset

DIGEST = shards.config_digest({"mass": 0.6}, {"x": [0, 1]}, {"timestep": 0.004})


def shard_file(folder: Path, k: int = 0, count: int = 3, n_sweeps: int = 6, per: int = 4):
    ids = shards.shard_sweeps(n_sweeps, count, k)
    df = pd.DataFrame({"sweep": np.repeat(ids, per),
                       "z": np.linspace(-0.04, 0.2, len(ids) * per)})
    path = folder / f"shard_{k:03d}.parquet"
    shards.write_shard(df, path, shards.ShardRecord(k, count, tuple(ids.tolist()), DIGEST))
    return path


def check_one(path: Path) -> None:
    """The merge's checks of a 1-shard run of 2 sweeps of 4 rows."""
    shards.check_shards([(str(path), *shards.read_shard(path))], DIGEST, 2, 4)


def test_data_digest_is_stable_through_parquet_and_sees_one_bit(tmp_path):
    path = shard_file(tmp_path, 0, 1, 2)
    df, rec = shards.read_shard(path)
    assert shards.data_digest(df) == rec.data_sha256
    z = df["z"].to_numpy().copy()
    z.view(np.int64)[3] ^= 1 << 40  # one bit of the mantissa: z moves by ~0.1 mm
    assert 1e-6 < abs(z[3] - df["z"][3]) < 1e-3
    flipped = df.assign(z=z)
    assert shards.data_digest(flipped) != rec.data_sha256
    check_one(path)  # the untouched shard passes


def test_a_flipped_bit_in_a_shard_is_refused_naming_it(tmp_path):
    path = shard_file(tmp_path, 0, 1, 2)
    df, rec = shards.read_shard(path)
    z = df["z"].to_numpy().copy()
    z.view(np.int64)[3] ^= 1 << 40
    files.write_parquet(df.assign(z=z), path, metadata=rec.to_metadata())  # valid Parquet
    with pytest.raises(ValueError, match=r"shard_000\.parquet: its rows changed after it was "
                                         r"written"):
        check_one(path)


def test_a_shard_record_without_a_data_digest_is_refused(tmp_path):
    path = shard_file(tmp_path, 0, 1, 2)
    df, rec = shards.read_shard(path)
    meta = json.loads(rec.to_metadata()[shards.SHARD_KEY])
    del meta["data_sha256"]
    files.write_parquet(df, path, metadata={shards.SHARD_KEY: json.dumps(meta)})
    with pytest.raises(ValueError, match=r"shard_000\.parquet: malformed"):
        shards.read_shard(path)


def test_a_shard_naming_two_sweeps_but_holding_one_is_refused(tmp_path):
    path = shard_file(tmp_path, 0, 1, 2)  # sweeps (0, 1)
    df, rec = shards.read_shard(path)
    assert rec.sweeps == (0, 1)
    only0 = df[df["sweep"] == 0]
    shards.write_shard(only0, path, rec)  # a fresh, matching digest
    with pytest.raises(ValueError, match=r"shard_000\.parquet: rows per sweep \{0: 4\} do not "
                                         r"match its record \(sweeps \[0, 1\]"):
        check_one(path)
    # Sweep 0 twice (as many rows as the record expects) is refused too.
    shards.write_shard(pd.concat([only0, only0]), path, rec)
    with pytest.raises(ValueError, match=r"rows per sweep \{0: 8\}"):
        check_one(path)


# ------------------------------------------------------------------ model files
@pytest.fixture(scope="module")
def model_file(tmp_path_factory):
    robot, L, pose = synthetic_dataset(300)
    path = tmp_path_factory.mktemp("digest") / "fk_model.json"
    FKModel(2, "trilateration", robot).fit(L, pose).save(path)
    return path


def test_a_saved_model_carries_its_digest_and_loads(model_file):
    data = json.loads(model_file.read_text())
    assert len(data["sha256"]) == 64
    FKModel.load(model_file)


def test_garbage_appended_to_a_model_file_is_refused_naming_it(model_file, tmp_path):
    bad = tmp_path / "appended.json"
    bad.write_text(model_file.read_text() + "garbage\n")
    with pytest.raises(ValueError, match=r"appended\.json: not valid JSON \(Extra data.*"
                                         r"something was appended"):
        FKModel.load(bad)


def test_an_edited_number_in_a_model_file_is_refused_naming_it(model_file, tmp_path):
    data = json.loads(model_file.read_text())
    data["models"][2]["node_coef"][0][0] += 1e-9  # still a valid model
    FKModel.from_dict(data)
    bad = tmp_path / "edited.json"
    bad.write_text(json.dumps(data, indent=1, sort_keys=True))
    with pytest.raises(ValueError, match=r"edited\.json: the FK model file changed after it "
                                         r"was written \(content digest"):
        FKModel.load(bad)
    del data["sha256"]
    bad.write_text(json.dumps(data))
    with pytest.raises(ValueError, match=r"edited\.json: the FK model file has no content "
                                         r"digest"):
        FKModel.load(bad)


def test_reformatting_a_model_file_keeps_its_digest(model_file, tmp_path):
    data = json.loads(model_file.read_text())
    other = tmp_path / "compact.json"
    other.write_text(json.dumps(data, separators=(",", ":")))
    FKModel.load(other)


# ------------------------------------------------------------------ YAML and counts
@pytest.mark.parametrize("text, line, key", [
    ("robot:\n  mass: 0.6\n  mass: 5.0\n", 3, "mass"),
    ("seed: 1\nrobot: {mass: 0.6}\nseed: 2\n", 3, "seed"),
    ("control:\n  helix:\n    t_end: 2.4\n    t_end: 3.0\n", 4, "t_end"),
])
def test_duplicate_yaml_keys_are_refused_naming_the_key_and_line(tmp_path, text, line, key):
    path = tmp_path / "over.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=rf"over\.yaml:{line}: duplicate key '{key}'"):
        check_config_files([path])
    with pytest.raises(ConfigError, match="duplicate key"):
        cfgmod.load(path)


def test_the_same_key_in_two_mappings_is_not_a_duplicate(tmp_path):
    path = tmp_path / "ok.yaml"
    path.write_text("a: {mass: 1.0}\nb: {mass: 2.0}\n")
    check_config_files([path])


@pytest.mark.parametrize("text, says", [
    ("", "the config file is empty"),
    ("# only a comment\n", "the config file is empty"),
    ("- 1\n- 2\n", "expected a mapping"),
    ("robot: [\n", "not valid YAML"),
])
def test_empty_or_broken_config_files_name_the_file(tmp_path, text, says):
    path = tmp_path / "mine.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=rf"mine\.yaml.*{says}"):
        check_config_files([path])
    with pytest.raises(ConfigError, match=r"nothere\.yaml: no such config file"):
        check_config_files([tmp_path / "nothere.yaml"])


def _count_keys(node, path=()):
    """Every key path whose schema type is integer (lists: item 0; maps: each property)."""
    if not isinstance(node, dict):
        return
    types = node.get("type")
    if types == "integer" or (isinstance(types, list) and "integer" in types):
        yield path
    for name, sub in node.get("properties", {}).items():
        yield from _count_keys(sub, (*path, name))
    if isinstance(node.get("items"), dict):
        yield from _count_keys(node["items"], (*path, 0))
    for key in ("anyOf", "oneOf"):
        for sub in node.get(key, []):
            yield from _count_keys(sub, path)


def _set(cfg, path, value):
    node = cfg
    for part in path[:-1]:
        if isinstance(part, int):
            node = node[part]
        else:
            node = node.setdefault(part, [{}] if isinstance(path[path.index(part) + 1], int)
                                   else {})
    last = path[-1]
    if isinstance(last, int):
        if not node:
            node.append(value)
        node[last] = value
    else:
        node[last] = value


COUNT_KEYS = sorted(set(_count_keys(cfgmod.schema())), key=str)


def test_the_schema_has_count_keys():
    names = {".".join(map(str, p)) for p in COUNT_KEYS}
    assert {"dataset.n_train", "dataset.shards", "seed"} <= names and len(names) > 20


@pytest.mark.parametrize("path", COUNT_KEYS, ids=lambda p: cfgmod.key_path(p))
def test_every_count_refuses_a_boolean(path):
    cfg = copy.deepcopy(load_repo_config())
    try:
        _set(cfg, path, True)
    except (TypeError, IndexError, KeyError):
        pytest.skip(f"{path}: not reachable in config.yaml's layout")
    with pytest.raises(ConfigError) as err:
        check_config(cfg)
    assert f"{cfgmod.key_path(path)}: True is not of type 'integer'" in str(err.value)


def test_dataset_params_refuse_a_boolean_count():
    with pytest.raises(ValueError, match=r"dataset.n_train: must be a positive integer, got "
                                         r"True"):
        shards.DatasetParams(shards=1, n_train=True, n_test=1)


def test_a_yaml_syntax_error_names_the_file_the_line_and_the_problem(tmp_path):
    """read_yaml's contract: "a YAML syntax error names the file and the line too"."""
    path = tmp_path / "mine.yaml"
    path.write_text("robot:\n  mass: 0.2\n  anchors: [[1, 2, 3]\nseed: 1\n")
    with pytest.raises(ConfigError) as err:
        check_config_files([path])
    # PyYAML marks the problem where it found it: line 4, where the list should have closed.
    assert str(err.value).splitlines()[0] == (
        f"{path}:4: not valid YAML (expected ',' or ']', but got '<scalar>')")
    assert "problem_mark" not in str(err.value) and "Traceback" not in str(err.value)


def test_a_binary_or_unreadable_config_file_is_named(tmp_path):
    binary = tmp_path / "model.yaml"
    binary.write_bytes(b"robot:\n  mass: 0.2 # \xe9\xff\xfe\n")
    with pytest.raises(ConfigError, match=r"model\.yaml: not a text file"):
        check_config_files([binary])
    with pytest.raises(ConfigError, match=r"is a directory, not a config file"):
        check_config_files([tmp_path])
    utf8 = tmp_path / "accents.yaml"
    utf8.write_text("# réglage d'un robot, 0.2 kg\nseed: 1\n", encoding="utf-8")
    assert cfgmod.read_config_file(utf8) == {"seed": 1}


def _documented_data_digest(df: pd.DataFrame) -> str:
    """data_digest written out from its docstring: column names in order, the row count,
    then each column (numbers and booleans as little-endian bytes after their kind, anything
    else as UTF-8 text after b"s")."""
    import hashlib

    h = hashlib.sha256(json.dumps([str(c) for c in df.columns]).encode())
    h.update(str(len(df)).encode())
    for name in df.columns:
        v = df[name].to_numpy()
        if v.dtype.kind in "biuf":
            h.update(v.dtype.kind.encode() + v.astype(v.dtype.newbyteorder("<")).tobytes())
        else:
            h.update(b"s" + "\0".join(str(x) for x in v.tolist()).encode())
    return h.hexdigest()


def test_data_digest_is_the_documented_hash_of_names_count_and_values():
    """Shards on disk carry this digest: a change of recipe would make every stored shard
    "damaged", so the recipe itself is the contract (and a big-endian column hashes as its
    little-endian bytes, the same on any CPU)."""
    df = pd.DataFrame({"l1": np.array([0.5, 1.25, -3.0]), "ok": [True, False, True],
                       "n": np.array([3, 1, 2], dtype=np.int64),
                       "be": np.array([1.0, 2.0, 3.0], dtype=">f8"), "status": ["a", "b", "c"]})
    assert shards.data_digest(df) == _documented_data_digest(df)
    little = df.assign(be=df["be"].astype("<f8"))
    assert shards.data_digest(little) == shards.data_digest(df)
    changed = [df.rename(columns={"n": "m"}), df.iloc[:2], df.assign(status=["a", "b", "d"]),
               df.assign(ok=[True, True, True]), df[["ok", "l1", "n", "be", "status"]],
               df.assign(n=df["n"].astype(np.int32))]
    digests = {shards.data_digest(d) for d in changed}
    assert len(digests) == len(changed) and shards.data_digest(df) not in digests


def test_config_digest_is_the_documented_hash_of_robot_sweeps_and_sim():
    import hashlib

    cfg = load_repo_config()
    text = json.dumps({"robot": cfg["robot"], "sweeps": cfg["sweeps"], "sim": cfg["sim"]},
                      sort_keys=True)
    assert shards.config_digest(cfg["robot"], cfg["sweeps"], cfg["sim"]) == \
        hashlib.sha256(text.encode()).hexdigest()
    # Each section is in it under its own name: swapping two sections changes it.
    assert shards.config_digest(cfg["sweeps"], cfg["robot"], cfg["sim"]) != \
        shards.config_digest(cfg["robot"], cfg["sweeps"], cfg["sim"])


@pytest.mark.parametrize("meta, says", [
    ({}, "has no 'cablefk.shard' record (written by an older version or another program); "
         "delete it and rerun"),
    ({"cablefk.shard": "{"}, "malformed 'cablefk.shard' record (JSONDecodeError("),
    ({"cablefk.shard": json.dumps({"shard": 0, "shards": 1, "sweeps": [0],
                                   "config_sha256": "0" * 64, "data_sha256": ""})},
     "its 'cablefk.shard' record has no data digest; delete it and rerun"),
])
def test_a_bad_shard_record_says_what_is_wrong_and_what_to_do(meta, says):
    with pytest.raises(ValueError) as err:
        shards.ShardRecord.from_metadata(meta, "results/dataset/shard_003.parquet")
    message = str(err.value)
    assert message.startswith("shard results/dataset/shard_003.parquet: " + says)
    assert message.endswith("delete it and rerun")


def test_every_refused_shard_set_says_what_it_holds_what_was_expected_and_the_fix(tmp_path):
    """check_shards' messages, whole: the file, what it holds, what was expected (digests
    as their first 12 hex digits), and the fix."""
    fix = "; delete it and rerun the workflow"
    path = shard_file(tmp_path, 0, 1, 2)
    df, rec = shards.read_shard(path)
    other = shards.config_digest({"mass": 0.7}, {"x": [0, 1]}, {"timestep": 0.004})
    edited = df.assign(z=df["z"] + 1e-3)
    cases = [
        ([(str(path), edited, rec)], DIGEST, 2, 4,
         f"shard {path}: its rows changed after it was written (data digest "
         f"{shards.data_digest(edited)[:12]} != {rec.data_sha256[:12]} of its record: a "
         f"flipped bit or an edit){fix}"),
        ([(str(path), df, rec)], other, 2, 4,
         f"shard {path}: made from another config (robot, sweeps or sim differ: digest "
         f"{DIGEST[:12]} != {other[:12]}){fix}"),
        ([(str(path), df, rec)], DIGEST, 3, 4,
         f"shard {path}: holds shard 0 of 1 (sweeps [0, 1]), expected shard 0 of 1 (sweeps "
         f"[0, 1, 2]){fix}"),
        ([(str(path), df, rec)], DIGEST, 2, 5,
         f"shard {path}: rows per sweep {{0: 4, 1: 4}} do not match its record (sweeps "
         f"[0, 1], 5 rows each){fix}"),
    ]
    for found, digest, n_sweeps, per, message in cases:
        with pytest.raises(ValueError) as err:
            shards.check_shards(found, digest, n_sweeps, per)
        assert str(err.value) == message
    shards.check_shards([(str(path), df, rec)], DIGEST, 2, 4)  # and the good set passes
