"""The front door (issue 23): config files, overrides, model files and disk faults a user can
cause get one clear line naming the file, the key or the path, never a traceback."""

from __future__ import annotations

import errno
import os

import pandas as pd
import pytest

from cablefk import files
from cablefk.cli import main, snakemake_arg_problems
from cablefk.model import config as cfgmod

from .conftest import load_repo_config
from .test_config import deep_merge


@pytest.fixture
def folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "empty.yaml").write_text("")
    (tmp_path / "dup.yaml").write_text("robot:\n  mass: 0.6\n  mass: 5.0\n")
    (tmp_path / "ok.yaml").write_text("seed: 3\n")
    return tmp_path


@pytest.mark.parametrize("argv, says", [
    (["--configfile", "empty.yaml"], "empty.yaml: the config file is empty"),
    (["--configfile", "missing.yaml"], "missing.yaml: no such config file"),
    (["--configfile=dup.yaml"], "dup.yaml:3: duplicate key 'mass'"),
    (["--configfile", "ok.yaml", "figures/fig13_tracking_errors.png"],
     "figures/fig13_tracking_errors.png: not a config file"),
    (["--config", "robot.mass=5"], "only top-level keys"),
    (["--config", "seed"], "--config seed: expected name=value"),
    (["-C", "2x=1"], "'2x' is not a config key"),
])
def test_what_snakemake_would_refuse_with_a_traceback_is_named(folder, argv, says):
    problems = snakemake_arg_problems(["-n", *argv, "--cores", "1"])
    assert len(problems) == 1 and says in problems[0], problems


def test_good_arguments_pass(folder):
    assert snakemake_arg_problems(["figures/x.png", "--cores", "2", "--configfile", "ok.yaml",
                                   "--config", "seed=3", "robot={mass: 5}", "-n"]) == []


def test_run_prints_one_line_per_problem_and_exits_2(folder, capsys):
    assert main(["run", "--configfile", "empty.yaml", "--config", "seed"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all(line.startswith("cablefk run: error: ") for line in err)
    assert "Traceback" not in "".join(err)


def test_the_nested_override_hint_does_not_blame_quotes():
    cfg = deep_merge(load_repo_config(), {"robot": {"mass": "5"}})
    lines = cfgmod.problems(cfg, overrides={"robot": {"mass": "5"}})
    assert len(lines) == 1 and "remove the quotes" not in lines[0]
    assert "nested --config override" in lines[0] and "--configfile" in lines[0]
    # The same string in a file is a quoted number.
    assert "remove the quotes" in cfgmod.problems(cfg)[0]


def test_a_huge_count_is_not_told_about_decimal_points():
    lines = cfgmod.problems(deep_merge(load_repo_config(), {"seed": 1e200}))
    assert "beyond any count" in lines[0] and "NaN" not in lines[0]


@pytest.mark.parametrize("code, says", [(errno.EROFS, "read-only"),
                                        (errno.ENOSPC, "the disk is full"),
                                        (errno.EACCES, "no permission")])
def test_disk_faults_name_the_path(tmp_path, monkeypatch, code, says):
    def refuse(*_args, **_kw):
        raise OSError(code, os.strerror(code))

    target = tmp_path / "reports" / "t.csv"
    monkeypatch.setattr(files.os, "replace", refuse)
    with pytest.raises(files.DiskError, match=rf"cannot write {target}: .*{says}"):
        files.write_table(pd.DataFrame({"a": [1.0]}), target)
    monkeypatch.undo()
    monkeypatch.setattr(files, "_create_beside", refuse)
    with pytest.raises(files.DiskError, match=rf"cannot write {target}"):
        files.write_text("x", target)
    assert not list(tmp_path.rglob(".t.csv*"))  # no temporary file left behind


def test_rule_log_says_a_users_fault_in_one_line(tmp_path, capsys):
    class Job:
        log = [str(tmp_path / "logs" / "x.log")]

    with pytest.raises(ValueError), files.rule_log(Job()):
        raise ValueError("robot, sweeps: far away")
    err = capsys.readouterr().err
    assert err.startswith("Error: robot, sweeps: far away (log: ") and "Traceback" not in err
    assert "Traceback" in (tmp_path / "logs" / "x.log").read_text()


@pytest.mark.slow
@pytest.mark.parametrize("args, says", [
    (["--config", "robot={mass: 5}"], "nested --config override"),
    (["--configfile", "dup.yaml"], "dup.yaml:3: duplicate key 'mass'"),
])
def test_snakemake_itself_names_the_fault_without_a_traceback(folder, args, says):
    import subprocess
    import sys
    from pathlib import Path

    from .conftest import REPO

    snakemake = str(Path(sys.executable).with_name("snakemake"))
    proc = subprocess.run([snakemake, "-s", str(REPO / "Snakefile"), "--directory", str(folder),
                           "-n", "--quiet", "rules", *args], cwd=folder, capture_output=True,
                          text=True, timeout=300)
    said = proc.stdout + proc.stderr
    assert proc.returncode != 0 and says in said, said[-2000:]
    assert "Traceback" not in said and 'File "' not in said
    assert "remove the quotes" not in said
