"""The ``cablefk fk`` command line."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from cablefk.cli import format_pose, main
from cablefk.learn.fk import FKModel

from .test_fk import synthetic_dataset


@pytest.fixture(scope="module")
def model_file(tmp_path_factory) -> tuple[Path, FKModel, np.ndarray]:
    robot, L, pose = synthetic_dataset(600)
    model = FKModel(3, "trilateration", robot).fit(L, pose)
    path = tmp_path_factory.mktemp("cli") / "fk_model.json"
    model.save(path)
    return path, model, L[7]


def test_prints_the_pose_in_mm_and_deg(model_file, capsys):
    path, model, lengths = model_file
    assert main(["fk", str(path), *map(str, lengths)]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    expect = model.predict(lengths)
    assert [ln.split()[0] for ln in lines] == ["x", "y", "z", "alpha", "beta", "gamma"]
    assert [ln.split()[-1] for ln in lines] == ["mm"] * 3 + ["deg"] * 3
    values = [float(ln.split()[2]) for ln in lines]
    np.testing.assert_allclose(values[:3], expect[:3] * 1e3, atol=1e-6)
    np.testing.assert_allclose(values[3:], np.rad2deg(expect[3:]), atol=1e-6)


def test_json_output_is_si(model_file, capsys):
    path, model, lengths = model_file
    assert main(["fk", str(path), *map(str, lengths), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out.pop("domain")["extrapolated"] is False
    np.testing.assert_allclose(list(out.values()), model.predict(lengths), rtol=1e-15)


def test_errors_exit_2_with_a_message(model_file, capsys, tmp_path):
    path, _, lengths = model_file
    assert main(["fk", str(path), *map(str, lengths[:3])]) == 2
    assert "expected cable lengths" in capsys.readouterr().err
    assert main(["fk", str(tmp_path / "none.json"), "0.3", "0.3", "0.3", "0.3"]) == 2
    assert "no FK model file" in capsys.readouterr().err


def test_format_pose_si():
    text = format_pose([0.001, 0, 0, np.pi, 0, 0], si=True)
    assert "0.001000 m" in text and "3.141593 rad" in text


@pytest.mark.slow  # a process of its own (main() is tested in-process)
def test_console_script_runs(model_file):
    path, model, lengths = model_file
    exe = Path(sys.executable).with_name("cablefk")
    proc = subprocess.run([str(exe), "fk", str(path), *map(str, lengths)], capture_output=True,
                          text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines()[0].endswith("mm")


@pytest.mark.slow  # two processes of their own
def test_console_script_errors_are_one_line_exit_2(model_file, tmp_path):
    path, _, _ = model_file
    truncated = tmp_path / "truncated.json"
    truncated.write_text(path.read_text()[:200])
    exe = Path(sys.executable).with_name("cablefk")
    for args in ([str(path), "-0.30", "0.31", "0.29", "0.30"], [str(truncated), "0.3"]):
        proc = subprocess.run([str(exe), "fk", *args], capture_output=True, text=True,
                              timeout=60)
        assert proc.returncode == 2 and proc.stdout == ""
        assert len(proc.stderr.strip().splitlines()) == 1 and "Traceback" not in proc.stderr
    assert str(truncated) in proc.stderr and "truncated" in proc.stderr


def test_negative_lengths_are_refused_on_the_fast_path(model_file, capsys):
    path, _, lengths = model_file
    assert main(["fk", str(path), *map(str, -lengths)]) == 2
    assert "lengths: cable lengths must be positive" in capsys.readouterr().err


@pytest.mark.parametrize("argv", [["--help"], ["fk", "--help"]])
def test_help_is_plain_text(argv, capsys):
    with pytest.raises(SystemExit):
        main(argv)
    out = capsys.readouterr().out
    assert "cablefk" in out and "``" not in out
