"""Every bad input tried and the message it gets: the source of ``docs/bad_inputs.md``.

``python -m tests.bad_inputs`` rewrites ``docs/bad_inputs.md``; ``tests/test_bad_inputs.py``
runs every case (each must be refused, naming its key) and checks that the file is current.
Config cases live in ``tests/data/bad_configs.yaml``; the command-line, model-file, library and
shard cases are the functions below.
"""

from __future__ import annotations

import contextlib
import copy
import dataclasses
import io
import json
import re
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import yaml

from cablefk import files
from cablefk.checks import check_config, check_config_files
from cablefk.cli import main as cli_main
from cablefk.cli import snakemake_arg_problems
from cablefk.data import shards, sweeps
from cablefk.learn.fk import FKModel
from cablefk.model.config import ConfigError
from cablefk.model.robot import Robot

from .conftest import REPO, load_repo_config, paper_robot
from .test_config import deep_merge

CONFIG_CASES = REPO / "tests" / "data" / "bad_configs.yaml"
DOC = REPO / "docs" / "bad_inputs.md"


# ------------------------------------------------------------------------- configs
def config_cases() -> list[dict[str, Any]]:
    """The cases of ``tests/data/bad_configs.yaml``."""
    with open(CONFIG_CASES) as fh:
        return yaml.safe_load(fh)


def bad_config(case: dict[str, Any]) -> dict[str, Any]:
    """config.yaml with the case's ``yaml`` merged over it and its ``delete`` key removed."""
    cfg = copy.deepcopy(load_repo_config())
    if "yaml" in case:
        cfg = deep_merge(cfg, yaml.safe_load(case["yaml"]))
    if "delete" in case:
        *parents, last = case["delete"].split(".")
        section = cfg
        for key in parents:
            section = section[key]
        del section[last]
    return cfg


def config_message(case: dict[str, Any]) -> str:
    """The problem lines ``check_config`` gives the case's config (AssertionError if none)."""
    try:
        check_config(bad_config(case))
    except ConfigError as exc:
        return str(exc).removeprefix("invalid config:\n").replace("\n  ", " / ").strip()
    raise AssertionError(f"config case {case['case']!r} was accepted")


# ---------------------------------------------------------------- other bad inputs
@dataclasses.dataclass(frozen=True)
class Case:
    """A bad input outside the config: ``run(folder)`` returns the message it gets."""

    group: str
    case: str
    key: str  # text the message must contain (the argument, file part or shard named)
    run: Callable[[Path], str]


def refusal(call: Callable[[], Any]) -> str:
    """The ValueError message of ``call()`` (AssertionError if it is accepted)."""
    try:
        call()
    except ValueError as exc:
        return str(exc)
    raise AssertionError("accepted")


def cli(*args: str) -> str:
    """What ``cablefk fk ARGS`` prints on stderr; it must exit 2 with one line."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        status = cli_main(["fk", *args])
    text = err.getvalue().strip()
    assert status == 2 and len(text.splitlines()) == 1, (status, text)
    return text


def model_file(folder: Path, edit: Callable[[dict], Any] | None = None,
               name: str = "fk_model.json") -> str:
    """A small fitted FK model saved in ``folder`` (its JSON changed by ``edit``), its path."""
    good = folder / "good_fk_model.json"
    if not good.exists():
        robot = paper_robot()
        rng = np.random.default_rng(0)
        c = np.c_[rng.uniform(-0.06, 0.06, 300), rng.uniform(-0.1, 0.1, 300),
                  rng.uniform(-0.1, 0.05, 300)]
        poses = np.c_[c, 0.5 * c]
        FKModel(2, "lengths", robot).fit(robot.ik(np.c_[c, np.zeros_like(c)]), poses).save(good)
    if edit is None:
        return str(good)
    data = json.loads(good.read_text())
    data = edit(data) or data
    path = folder / name
    path.write_text(json.dumps(data))
    return str(path)


def _raw_file(folder: Path, name: str, content: bytes) -> str:
    path = folder / name
    path.write_bytes(content)
    return str(path)


def _truncated(folder: Path) -> str:
    text = Path(model_file(folder)).read_text()
    cut = text.index('"models"') + len('"models": [')  # a place that does not move with the fit
    return _raw_file(folder, "truncated.json", text[:cut].encode())


def _set(path: list[Any], value: Any) -> Callable[[dict], None]:
    def edit(data: dict) -> None:
        for key in path[:-1]:
            data = data[key]
        data[path[-1]] = value
    return edit


def _drop(path: list[Any]) -> Callable[[dict], None]:
    def edit(data: dict) -> None:
        for key in path[:-1]:
            data = data[key]
        del data[path[-1]]
    return edit


LENGTHS = ("0.30", "0.31", "0.29", "0.30")
#: Table 1 of the paper as printed, in m: a3 = a4.
TABLE1_ANCHORS = [[-0.13, 0.24, 0.26], [0.13, -0.24, 0.26], [-0.13, -0.24, 0.26],
                  [-0.13, -0.24, 0.26]]
NAN = float("nan")


def _masked(message: str) -> str:
    """``message`` with its digests (12 hex digits) shown as ``<digest>``: they follow the
    fitted numbers' last bits, which differ between CPUs."""
    return re.sub(r"\b[0-9a-f]{12}\b", "<digest>", message)


def cli_cases() -> list[Case]:
    """``cablefk fk`` with bad lengths and bad model files."""
    def on(edit: Callable[[dict], Any] | None, *lengths: str) -> Callable[[Path], str]:
        return lambda d: cli(model_file(d, edit), *(lengths or LENGTHS))

    g = "Command line: `cablefk fk MODEL L1 L2 L3 L4` (exit 2, one line)"
    return [
        Case(g, "a negative length `-0.30 0.31 0.29 0.30`", "lengths",
             on(None, "-0.30", "0.31", "0.29", "0.30")),
        Case(g, "three lengths for four cables", "lengths", on(None, "0.3", "0.3", "0.3")),
        Case(g, "a NaN length", "lengths", on(None, "0.3", "nan", "0.3", "0.3")),
        Case(g, "no model file", "no FK model file", lambda d: cli(str(d / "none.json"), *LENGTHS)),
        Case(g, "a truncated model file", "truncated.json", lambda d: cli(_truncated(d), *LENGTHS)),
        Case(g, "a binary file", "not a text file",
             lambda d: cli(_raw_file(d, "model.bin", b"\x89PNG\xff\xfe"), *LENGTHS)),
        Case(g, "JSON that is not a model (a list)", "not an FK model file",
             on(lambda _: [1, 2])),
        Case(g, "another format version", "format 'cablefk.fk/2'",
             on(_set(["format"], "cablefk.fk/2"))),
        Case(g, "a model file without its robot", "missing parts ['robot']",
             on(_drop(["robot"]))),
        Case(g, "a regressor without node_lo", "models[0]",
             on(_drop(["models", 0, "node_lo"]))),
        Case(g, "five regressors", "'models'", on(_drop(["models", 5]))),
        Case(g, "zero input_scale", "input_scale",
             on(_set(["models", 2, "input_scale"], [0.0, 0.0, 0.0, 0.0]))),
        Case(g, "NaN in a local model", "non-finite numbers in ['node_coef']",
             on(_set(["models", 1, "node_coef", 0, 0], NAN))),
        Case(g, "a robot with negative mass", "'robot'", on(_set(["robot", "mass"], -1.0))),
        Case(g, "an unknown feature set", "'features'", on(_set(["features"], "magic"))),
        Case(g, "n_lengths that does not match the robot", "'n_lengths'",
             on(_set(["n_lengths"], 3))),
        Case(g, "garbage appended to a model file", "appended",
             lambda d: cli(_raw_file(d, "appended.json", Path(model_file(d)).read_bytes()
                                     + b"garbage\n"), *LENGTHS)),
        Case(g, "one number of a local model edited (still a valid model)", "content digest",
             lambda d: _masked(on(_set(["models", 1, "node_coef", 0, 0], 0.125))(d))),
        Case(g, "a model file without its digest", "no content digest", on(_drop(["sha256"]))),
        Case(g, "JSON nested 100,000 deep", "nested too deeply",
             lambda d: cli(_raw_file(d, "deep.json", b"[" * 100_000 + b"]" * 100_000),
                           *LENGTHS)),
    ]


def library_cases() -> list[Case]:
    """Library calls with bad arguments (safe without the pipeline)."""
    g = "Library calls"
    robot = load_repo_config()["robot"]
    return [
        Case(g, "`Robot.from_config` with NaN mass", "robot.mass",
             lambda _: refusal(lambda: Robot.from_config({**robot, "mass": NAN}))),
        Case(g, "`Robot.from_config` with Table 1 as printed", "robot.anchors",
             lambda _: refusal(lambda: Robot.from_config({**robot, "anchors": TABLE1_ANCHORS}))),
        Case(g, "`SweepParams` with reversed bounds", "sweeps.z",
             lambda _: refusal(lambda: sweeps.SweepParams((-0.1, 0.1), (-0.2, 0.2), (0.2, 0.0),
                                                          (0.01, 0.01, 0.01)))),
        Case(g, "`DatasetParams(shards=2.0)`", "dataset.shards",
             lambda _: refusal(lambda: shards.DatasetParams(shards=2.0, n_train=1, n_test=1))),
        Case(g, "`FKModel.from_dict({})`", "not an FK model file",
             lambda _: refusal(lambda: FKModel.from_dict({}))),
    ]


# A small config of its own, so these messages do not change with config.yaml.
SHARD_SWEEPS = {"x": [0.0, 0.01], "y": [0.0, 0.01], "z": [0.0, 0.05], "spacing": [0.01, 0.01, 0.01]}
SHARD_DIGEST = shards.config_digest({"mass": 0.6}, SHARD_SWEEPS, {})


def shard_files(folder: Path, count: int = 3, digest: str = SHARD_DIGEST) -> list[str]:
    """``count`` shard files of :data:`SHARD_SWEEPS` (a ``sweep`` column only), their paths."""
    params = sweeps.SweepParams.from_config(SHARD_SWEEPS)
    per = params.n_samples // params.n_sweeps
    paths = []
    for k in range(count):
        ids = shards.shard_sweeps(params.n_sweeps, count, k)
        df = pd.DataFrame({"sweep": np.repeat(ids, per)})
        df["z"] = np.linspace(0.0, 0.05, len(df))
        path = folder / f"shard_{k:03d}.parquet"
        shards.write_shard(df, path, shards.ShardRecord(k, count, tuple(ids.tolist()), digest))
        paths.append(str(path))
    return paths


def merge(paths: list[str]) -> str:
    """The merge's refusal of ``paths`` (as rule dataset_merge checks them)."""
    params = sweeps.SweepParams.from_config(SHARD_SWEEPS)
    return refusal(lambda: shards.check_shards(
        [(p, *shards.read_shard(p)) for p in paths], SHARD_DIGEST, params.n_sweeps,
        params.n_samples // params.n_sweeps))


def _copied(folder: Path) -> str:
    paths = shard_files(folder)
    Path(paths[0]).write_bytes(Path(paths[1]).read_bytes())
    return merge(paths)


def _foreign(folder: Path) -> str:
    paths = shard_files(folder)
    other = shard_files(folder / "other", digest=shards.config_digest({"mass": 0.7},
                                                                      SHARD_SWEEPS, {}))
    paths[2] = other[2]
    return merge(paths)


def _no_record(folder: Path) -> str:
    paths = shard_files(folder)
    pd.read_parquet(paths[1]).to_parquet(paths[1])
    return merge(paths)


def _short(folder: Path) -> str:
    paths = shard_files(folder)
    df, record = shards.read_shard(paths[1])
    shards.write_shard(df.iloc[:-1], paths[1], record)
    return merge(paths)


def _flipped(folder: Path) -> str:
    paths = shard_files(folder)
    df, record = shards.read_shard(paths[1])
    z = df["z"].to_numpy().copy()
    z.view(np.int64)[1] ^= 1 << 40  # z moves by ~0.1 mm; the file stays valid Parquet
    files.write_parquet(df.assign(z=z), paths[1], metadata=record.to_metadata())
    return merge(paths)


def _one_sweep_of_two(folder: Path) -> str:
    paths = shard_files(folder)
    df, record = shards.read_shard(paths[0])
    shards.write_shard(df[df["sweep"] == df["sweep"].min()], paths[0], record)
    return merge(paths)


def _stale_count(folder: Path) -> str:
    paths = shard_files(folder, count=3)
    fresh = shard_files(folder / "four", count=4)
    return merge([*paths, fresh[3]])


def shard_cases() -> list[Case]:
    """Shard files that must not be merged."""
    g = "Shards (refused by rule dataset_merge)"
    return [
        Case(g, "shard 1 copied over shard 0", "shard_000.parquet", _copied),
        Case(g, "a shard made from another config", "shard_002.parquet", _foreign),
        Case(g, "a shard without its record", "shard_001.parquet", _no_record),
        Case(g, "a shard missing a row", "shard_001.parquet", _short),
        Case(g, "shards of a 3-shard run beside one of a 4-shard run", "shard_000.parquet",
             _stale_count),
        Case(g, "one flipped bit in a shard's data (still valid Parquet)",
             "shard_001.parquet", lambda d: _masked(_flipped(d))),
        Case(g, "a shard whose record names sweeps [0, 1] holding only sweep 0's rows",
             "shard_000.parquet", _one_sweep_of_two),
    ]


#: A config file that holds ``robot.mass`` twice (line 3 repeats line 2's key).
DUPLICATE_MASS = "robot:\n  mass: 0.6\n  mass: 5.0\n"


def _config_file(folder: Path, name: str, text: str) -> str:
    path = folder / name
    path.write_text(text)
    return refusal(lambda: check_config_files([path]))


def config_file_cases() -> list[Case]:
    """Config files Snakemake itself would read leniently."""
    g = "Config files (refused at DAG parse time, before the schema)"
    return [
        Case(g, "a duplicate key (YAML keeps the last)", "duplicate key 'mass'",
             lambda d: _config_file(d, "dup.yaml", DUPLICATE_MASS)),
        Case(g, "an empty config file", "empty.yaml",
             lambda d: _config_file(d, "empty.yaml", "")),
        Case(g, "a config file of comments only", "comments.yaml",
             lambda d: _config_file(d, "comments.yaml", "# robot: {mass: 0.6}\n")),
        Case(g, "a config file that is a list", "list.yaml",
             lambda d: _config_file(d, "list.yaml", "- robot\n")),
    ]


def _run(folder: Path, *argv: str) -> str:
    """The one problem ``cablefk run ARGV`` names (in ``folder``, with an empty and a
    duplicate-key config file there)."""
    (folder / "empty.yaml").write_text("")
    (folder / "dup.yaml").write_text(DUPLICATE_MASS)
    (folder / "ok.yaml").write_text("seed: 3\n")
    args = [a.replace("<dir>", str(folder)) for a in argv]
    problems = snakemake_arg_problems(args)
    assert len(problems) == 1, problems
    return "cablefk run: error: " + problems[0]


def run_cases() -> list[Case]:
    """Snakemake command lines it refuses with a traceback (or misreads)."""
    g = "Command line: `cablefk run SNAKEMAKE-ARGS` (exit 2, one line per problem)"
    return [
        Case(g, "`--configfile` of an empty file", "empty.yaml",
             lambda d: _run(d, "--configfile", "<dir>/empty.yaml")),
        Case(g, "`--configfile` of a missing overlay", "missing.yaml",
             lambda d: _run(d, "--configfile", "<dir>/missing.yaml")),
        Case(g, "`--configfile` with a duplicate key", "duplicate key",
             lambda d: _run(d, "--configfile", "<dir>/dup.yaml")),
        Case(g, "a target after `--configfile`", "put the targets first",
             lambda d: _run(d, "--configfile", "<dir>/ok.yaml", "figures/fig13.png")),
        Case(g, "`--config robot.mass=5`", "top-level", lambda d: _run(d, "--config",
                                                                       "robot.mass=5")),
        Case(g, "a bare `--config seed`", "name=value", lambda d: _run(d, "--config", "seed")),
    ]


def other_cases() -> list[Case]:
    """Every case outside the config."""
    return (cli_cases() + library_cases() + shard_cases() + config_file_cases()
            + run_cases())


# ------------------------------------------------------------------------- the doc
def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def render(folder: Path) -> str:
    """The Markdown of docs/bad_inputs.md; ``folder``: scratch space (hidden in messages)."""
    lines = ["# Bad inputs and the messages they get", "",
             "Generated by `python -m tests.bad_inputs` from `tests/data/bad_configs.yaml` and "
             "`tests/bad_inputs.py`; `tests/test_bad_inputs.py` fails when this file is out of "
             "date. Paths of scratch files are shown as `<dir>`.", "",
             "## Configs (refused at DAG parse time: `snakemake -n` stops before any job)", "",
             "| bad input | merged over config.yaml | refused with |", "|---|---|---|"]
    for case in config_cases():
        change = case.get("yaml", f"delete {case.get('delete')}").strip().replace("\n", " ")
        lines.append(f"| {_cell(case['case'])} | `{_cell(change)}` | "
                     f"{_cell(config_message(case))} |")
    group = None
    for case in other_cases():
        if case.group != group:
            group = case.group
            lines += ["", f"## {group}", "", "| bad input | refused with |", "|---|---|"]
        message = case.run(folder).replace(str(folder), "<dir>")
        lines.append(f"| {_cell(case.case)} | {_cell(message)} |")
    return "\n".join(lines) + "\n"


def main() -> None:
    """Rewrite docs/bad_inputs.md."""
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        files.write_text(render(Path(tmp)), DOC)
    sys.stderr.write(f"wrote {DOC}\n")


if __name__ == "__main__":
    main()
