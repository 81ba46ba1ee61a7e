"""The workflow's conda environment is the lock (cablefk.report.conda_env)."""

from pathlib import Path

import pytest

from cablefk.report import conda_env

ROOT = Path(__file__).resolve().parents[1]


def test_committed_environment_is_the_lock():
    lock = (ROOT / "requirements.lock").read_text()
    env = (ROOT / "workflow/envs/cablefk.yaml").read_text()
    assert env == conda_env.render(lock), (
        "workflow/envs/cablefk.yaml differs from requirements.lock: run "
        "python -m cablefk.report.conda_env requirements.lock workflow/envs/cablefk.yaml")


def test_render_pins_every_package_exactly():
    text = conda_env.render("# header\nnumpy==2.3.1\n\nmujoco==4.0.1  # the fixed one\n")
    assert "    - numpy==2.3.1\n    - mujoco==4.0.1\n" in text
    assert "  - python=3.11\n" in text and "  - c-compiler\n" in text


@pytest.mark.parametrize("line", ["numpy>=2", "numpy", "numpy==2.*,<3", "==1.0"])
def test_a_range_is_refused(line):
    with pytest.raises(ValueError, match="exact pin"):
        conda_env.pins(line)


def test_check_mode_reports_a_stale_file(tmp_path):
    lock = tmp_path / "requirements.lock"
    lock.write_text("numpy==2.3.1\n")
    env = tmp_path / "env.yaml"
    assert conda_env.main([str(lock), str(env), "--check"]) == 1
    assert conda_env.main([str(lock), str(env)]) == 0
    assert conda_env.main([str(lock), str(env), "--check"]) == 0
    lock.write_text("numpy==2.3.2\n")
    assert conda_env.main([str(lock), str(env), "--check"]) == 1


def test_every_rule_names_the_environment():
    rules = sorted((ROOT / "workflow/rules").glob("*.smk"))
    for path in rules:
        text = path.read_text()
        assert text.count("    script:\n") == text.count(
            '    conda:\n        "../envs/cablefk.yaml"\n    script:\n'), path.name
