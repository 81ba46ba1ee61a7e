"""Shared fixtures: the paper's robot and other robots, so every test can run on several."""

from __future__ import annotations

import os

# An offscreen OpenGL context for MuJoCo's renderer (Fig. 2) without a display: EGL, set
# before mujoco is first imported. Without it mujoco tries GLFW, which warns "The DISPLAY
# environment variable is missing" and then falls back anyway (cablefk.report.mujoco_view).
os.environ.setdefault("MUJOCO_GL", "egl")

import copy
import functools
import shutil
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from cablefk.model.robot import Robot

REPO = Path(__file__).resolve().parents[1]
#: The tolerance spec of `make verify`.
TOLERANCES = REPO / "workflow" / "data" / "tolerances.yaml"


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
    """The committed config.yaml (the paper's setup): a fresh copy each call, so a test may
    change it."""
    return copy.deepcopy(_parsed_repo_config())


@functools.lru_cache(maxsize=1)
def _parsed_repo_config() -> dict:
    # Parsed once per process: some 470 tests read the config, and PyYAML's pure-Python
    # parser takes ~25 ms a read (a third of the unit tests' CPU before this cache).
    with open(REPO / "config.yaml") as fh:
        return yaml.safe_load(fh)


@pytest.fixture(scope="module")
def spec():
    """The pipeline's tolerance spec (workflow/data/tolerances.yaml), as `make verify` reads it
    (tests/test_verify.py, tests/test_verify_contracts.py)."""
    from cablefk.report import verify

    return verify.load_spec(TOLERANCES)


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


def fast_tier_runs(fast, values):
    """Parameters ``values`` of a costly test (>= ~0.1 s a case) of which ``fast`` alone runs
    in the fast tier (`make test-fast`); the others, the same check on other cases, are marked
    ``extended``: `make test` and `make mutation` run them, the fast tier leaves them out (it
    keeps every test function once and stays within its 20 s)."""
    values = list(values)
    if fast not in values:
        raise ValueError(f"fast_tier_runs: {fast!r} is not among {values!r}")
    return [v if v == fast else pytest.param(v, marks=pytest.mark.extended) for v in values]


#: The robots, the uneven one alone in the fast tier (it breaks the paper robot's symmetries:
#: anchors at four heights, attachments above and below the COM).
ROBOTS_FAST_UNEVEN = fast_tier_runs("uneven", sorted(ROBOTS))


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


# ---------------------------------------------------------------- the smoke pipeline runs
# Four runs of the smoke pipeline, each in its own working directory: the shared local run,
# the cluster-executor rerun (the determinism check), the 1e-12 perturbation rerun and the
# 3-cable run. They do not depend on one another until their tests compare them, so they
# start together, in threads (each waits on its snakemake process), as soon as collection
# knows which of them the selected tests need; the unit tests run meanwhile. On 2 cores one
# run alone leaves a core idle much of the time (job start-up, chains of the DAG, the
# timing rules' two threads). Their timings are therefore contended; no test compares one.
_RUNS: dict[str, object] = {}
_POOL = None


def _smoke_runners() -> dict:
    """fixture name -> function(workdir) that builds that run (tests/test_pipeline.py)."""
    from . import test_pipeline as tp

    return {"smoke_run": tp.local_run, "smoke_cluster_run": tp.cluster_run_after_interrupt,
            "smoke_perturbed_run": tp.perturbed_run, "smoke_3cable_run": tp.three_cable_run}


def _start_run(name: str, factory) -> object:
    """The future of the run ``name``, started at the first call."""
    global _POOL
    if name not in _RUNS:
        from concurrent.futures import ThreadPoolExecutor

        if _POOL is None:
            _POOL = ThreadPoolExecutor(max_workers=len(_smoke_runners()),
                                       thread_name_prefix="smoke")
        workdir = factory.mktemp(name)
        _RUNS[name] = _POOL.submit(_smoke_runners()[name], workdir)
    return _RUNS[name]


def _whole_suite_with_slow_tests(config) -> bool:
    """Whether this session runs the whole suite, slow tests included (as `make test` does):
    then every smoke run is needed, and they can start before collection (~7 s here)."""
    from _pytest.mark.expression import Expression

    option = config.option
    if (config.args_source != pytest.Config.ArgsSource.TESTPATHS or option.keyword
            or option.collectonly or getattr(option, "lf", False)
            or hasattr(config, "workerinput") or getattr(option, "numprocesses", None)):
        return False
    markexpr = option.markexpr
    return not markexpr or Expression.compile(markexpr).evaluate(lambda name: name == "slow")


def pytest_sessionstart(session):
    """Start every smoke run at once when the whole suite runs (see above)."""
    factory = getattr(session.config, "_tmp_path_factory", None)
    if factory is not None and _whole_suite_with_slow_tests(session.config):
        for name in sorted(_smoke_runners()):
            _start_run(name, factory)


def pytest_collection_modifyitems(session, config, items):
    """Tests that read a smoke run go last, grouped by the run they wait for, in the order
    the runs finish; the unit tests keep a core busy meanwhile instead of a smoke test
    blocking them early."""
    rank = {"smoke_run": 1, "smoke_layout": 1, "smoke_cluster_run": 2, "smoke_3cable_run": 3,
            "smoke_perturbed_run": 4}  # the order the runs finish in (tests/test_pipeline.py)
    items.sort(key=lambda item: max((rank.get(f, 0) for f in getattr(item, "fixturenames", ())),
                                    default=0))


def pytest_collection_finish(session):
    """Start every smoke run that a selected test needs (none under ``-m "not slow"``)."""
    factory = getattr(session.config, "_tmp_path_factory", None)
    # Under pytest-xdist each worker collects every test: there a run starts only when a
    # test of that worker needs it (`make test` runs in one process).
    if (factory is None or session.config.option.collectonly
            or hasattr(session.config, "workerinput")):
        return
    needed = {f for item in session.items for f in getattr(item, "fixturenames", ())}
    if "smoke_layout" in needed:
        needed.add("smoke_run")
    for name in sorted(set(_smoke_runners()) & needed):
        _start_run(name, factory)


def pytest_sessionfinish(session):
    if _POOL is not None:
        _POOL.shutdown(wait=True, cancel_futures=True)


def _smoke_result(name: str, tmp_path_factory) -> Path:
    started = time.perf_counter()
    workdir = _start_run(name, tmp_path_factory).result()
    print(f"{name}: waited {time.perf_counter() - started:.1f} s")
    return workdir


def _smoke_fixture(name: str, doc: str):
    """A session fixture: the working directory of the smoke run ``name``, once it is built."""
    def fixture(tmp_path_factory) -> Path:
        return _smoke_result(name, tmp_path_factory)

    fixture.__doc__ = doc
    return pytest.fixture(scope="session", name=name)(fixture)


smoke_run = _smoke_fixture("smoke_run", """One local run of the smoke pipeline, shared by every
    test that reads it; the repository's outputs must stay untouched. Every figure's layout
    faults go to :func:`smoke_layout_dir`.""")
smoke_cluster_run = _smoke_fixture("smoke_cluster_run", """The smoke pipeline under the
    cluster-generic executor, killed part-way and resumed.""")
smoke_perturbed_run = _smoke_fixture("smoke_perturbed_run", """The smoke pipeline's tables
    with one anchor coordinate moved by 1e-12 m.""")
smoke_3cable_run = _smoke_fixture("smoke_3cable_run", """Every target of the smoke pipeline
    on a 3-cable robot, built once.""")


@pytest.fixture(scope="session")
def smoke_layout(smoke_run) -> Path:
    """The folder of the smoke run's figure layout records (``<stem>.json``)."""
    return smoke_layout_dir(smoke_run)
