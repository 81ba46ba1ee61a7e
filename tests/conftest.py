"""Shared fixtures: the paper's robot and other robots, so every test can run on several."""

from __future__ import annotations

import os

# An offscreen OpenGL context for MuJoCo's renderer (Fig. 2) without a display: EGL, set
# before mujoco is first imported. Without it mujoco tries GLFW, which warns "The DISPLAY
# environment variable is missing" and then falls back anyway (cablefk.report.mujoco_view).
os.environ.setdefault("MUJOCO_GL", "egl")

import shutil
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from cablefk.model.robot import Robot

REPO = Path(__file__).resolve().parents[1]


def in_git_checkout(path: Path = REPO) -> bool:
    """True when ``path`` is inside a git work tree and git is on PATH."""
    if shutil.which("git") is None:
        return False
    proc = subprocess.run(["git", "-C", str(path), "rev-parse", "--is-inside-work-tree"],
                          capture_output=True, text=True, check=False)
    return proc.returncode == 0 and proc.stdout.strip() == "true"


#: Mark of the tests that read git metadata (skipped in an unpacked source tree).
needs_git = pytest.mark.skipif(not in_git_checkout(), reason="not a git checkout")


def load_repo_config() -> dict:
    """The committed config.yaml (the paper's setup)."""
    with open(REPO / "config.yaml") as fh:
        return yaml.safe_load(fh)


def paper_robot() -> Robot:
    return Robot.from_config(load_repo_config()["robot"])


def three_cable_robot() -> Robot:
    """Three anchors on a triangle, attachments on a smaller triangle, off the COM plane."""
    ang = np.deg2rad([90.0, 210.0, 330.0])
    anchors = np.c_[0.3 * np.cos(ang), 0.3 * np.sin(ang), np.full(3, 0.4)]
    attachments = np.c_[0.03 * np.cos(ang), 0.03 * np.sin(ang), np.full(3, 0.01)]
    return Robot(anchors=anchors, attachments=attachments, mass=0.4,
                 inertia=[0.002, 0.002, 0.003])


def uneven_robot() -> Robot:
    """Four anchors at different heights, attachments above and below the COM."""
    anchors = [[-0.2, 0.25, 0.30], [0.22, 0.2, 0.36], [0.18, -0.24, 0.28], [-0.25, -0.2, 0.33]]
    attachments = [[-0.02, 0.015, 0.01], [0.02, 0.02, -0.005], [0.015, -0.02, 0.008],
                   [-0.02, -0.015, -0.01]]
    return Robot(anchors=anchors, attachments=attachments, mass=1.1,
                 inertia=[0.01, 0.012, 0.008], gravity=9.80665)


ROBOTS = {"paper": paper_robot, "three_cable": three_cable_robot, "uneven": uneven_robot}


@pytest.fixture(params=sorted(ROBOTS), ids=sorted(ROBOTS))
def any_robot(request) -> Robot:
    """The paper's robot and two others (a 3-cable one, one with anchors at different heights)."""
    return ROBOTS[request.param]()


@pytest.fixture
def robot() -> Robot:
    """The paper's robot (Table 1 with the erratum corrected)."""
    return paper_robot()


def smoke_layout_dir(workdir: Path) -> Path:
    """Where the smoke run at ``workdir`` records each figure's layout faults (cablefk.layout)."""
    return workdir.with_name(workdir.name + "_layout")


@pytest.fixture(scope="session")
def smoke_run(tmp_path_factory) -> Path:
    """One local run of the smoke pipeline, shared by every test that reads it (session
    scope, defined here so that test modules share it); the repository's outputs must stay
    untouched. Every figure's layout faults go to :func:`smoke_layout_dir`."""
    from .test_pipeline import run_pipeline, tree_digest

    before = {d: tree_digest(REPO / d) for d in ("figures", "reports")}
    workdir = tmp_path_factory.mktemp("smoke_local")
    started = time.perf_counter()
    saved = os.environ.get("CABLEFK_FIGURE_LAYOUT")
    os.environ["CABLEFK_FIGURE_LAYOUT"] = str(smoke_layout_dir(workdir))
    try:
        run_pipeline(workdir)
    finally:
        if saved is None:
            os.environ.pop("CABLEFK_FIGURE_LAYOUT")
        else:
            os.environ["CABLEFK_FIGURE_LAYOUT"] = saved
    print(f"smoke pipeline wall time: {time.perf_counter() - started:.1f} s")
    assert {d: tree_digest(REPO / d) for d in ("figures", "reports")} == before
    return workdir


@pytest.fixture(scope="session")
def smoke_layout(smoke_run) -> Path:
    """The folder of the smoke run's figure layout records (``<stem>.json``)."""
    return smoke_layout_dir(smoke_run)
