"""The smoke pipeline through workflow/profiles/slurm on a real SLURM, killed and resumed.

Runs only where a SLURM cluster is up and says so (``CABLEFK_SLURM=1``): ``make test-slurm``
brings up a single-node one (tests/slurm/single_node.sh) and runs this module against it;
``make test`` skips it. The profile is used as committed; only the account and partition
(from ``CABLEFK_SLURM_ACCOUNT`` / ``CABLEFK_SLURM_PARTITION``) are passed on the command line,
and the first status check comes after 2 s instead of the plugin's 40 (test speed only).

What a cluster user does: start the run, stop or lose it part-way, and rerun. SIGTERM:
snakemake submits nothing more and exits once its running jobs have finished. (Ctrl-C is
not tested: in one run snakemake 9.27.1 cancelled its jobs on SIGINT, in another it went on
to the end.) SIGKILL (a lost login session): the jobs stay in the
queue; they are cancelled by hand and the directory unlocked. The final rerun's outputs must
equal an uninterrupted local run's, and no job may be left in the queue.
"""

from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path

import pytest
import yaml

from .conftest import REPO
from .test_pipeline import (
    SMOKE,
    SNAKEMAKE,
    assert_same_outputs,
    expected_targets,
    run_pipeline,
    snakemake_cmd,
)

pytestmark = [
    pytest.mark.slurm,
    pytest.mark.slow,
    pytest.mark.skipif(os.environ.get("CABLEFK_SLURM") != "1",
                       reason="needs a SLURM cluster: `make test-slurm` brings one up"),
]

PROFILE = REPO / "workflow" / "profiles" / "slurm"
#: Job states that still hold or will hold resources.
ACTIVE = "pending,running,configuring,completing,suspended,requeued,resizing"


def slurm_cmd(workdir: Path, *extra: str) -> list[str]:
    """The smoke pipeline with ``--profile workflow/profiles/slurm``, account and partition
    filled in on the command line (the profile's other default resources kept)."""
    profile = yaml.safe_load((PROFILE / "config.yaml").read_text())
    resources = dict(profile["default-resources"])
    resources["slurm_account"] = os.environ.get("CABLEFK_SLURM_ACCOUNT", "cablefk")
    resources["slurm_partition"] = os.environ.get("CABLEFK_SLURM_PARTITION", "cablefk")
    return [SNAKEMAKE, "-s", str(REPO / "Snakefile"), "--directory", str(workdir),
            "--configfile", str(SMOKE), "--profile", str(PROFILE),
            "--default-resources", *(f"{k}={v}" for k, v in resources.items()),
            "--slurm-init-seconds-before-status-checks", "2", *extra]


def squeue(states: str = "all") -> dict[str, str]:
    """SLURM job id -> state, for every job the controller still knows."""
    out = subprocess.run(["squeue", "-h", "-t", states, "-o", "%i|%T"], capture_output=True,
                         text=True, timeout=30, check=True).stdout
    return dict(line.split("|", 1) for line in out.split())


def wait_for_empty_queue(timeout: float = 60) -> dict[str, str]:
    deadline = time.monotonic() + timeout
    while (active := squeue(ACTIVE)) and time.monotonic() < deadline:
        time.sleep(0.5)
    return active


#: Every snakemake this module started (each in its own session, as from a login shell).
STARTED: list[subprocess.Popen] = []


def start(workdir: Path, log: Path) -> subprocess.Popen:
    with open(log, "w") as fh:
        proc = subprocess.Popen(slurm_cmd(workdir), cwd=workdir, stdout=fh,
                                stderr=subprocess.STDOUT, start_new_session=True)
    STARTED.append(proc)
    return proc


def kill_after_jobs_finish(proc: subprocess.Popen, log: Path, n_jobs: int,
                           sig: signal.Signals, timeout: float = 300) -> tuple[list, list]:
    """Send ``sig`` to the run's process group once ``n_jobs`` of the SLURM jobs it submitted
    have completed and another one is running; return (completed, running) job ids."""
    known = set(squeue())          # jobs of earlier runs (SLURM job ids are never reused)
    deadline = time.monotonic() + timeout
    done: list[str] = []
    running: list[str] = []
    while time.monotonic() < deadline and proc.poll() is None:
        jobs = {j: s for j, s in squeue().items() if j not in known}
        done = sorted((j for j, s in jobs.items() if s == "COMPLETED"), key=int)
        running = sorted((j for j, s in jobs.items() if s == "RUNNING"), key=int)
        if len(done) >= n_jobs and running:
            break
        time.sleep(0.3)
    assert proc.poll() is None, "the run ended before it could be killed:\n" + tail(log)
    assert len(done) >= n_jobs and running, f"no kill point in {timeout} s:\n" + tail(log)
    os.killpg(proc.pid, sig)
    proc.wait(timeout=600)      # SIGTERM: until the running jobs have finished
    return done, running


def tail(log: Path, n: int = 4000) -> str:
    return log.read_text()[-n:] if log.exists() else ""


@pytest.fixture(scope="module")
def local_run(tmp_path_factory) -> Path:
    workdir = tmp_path_factory.mktemp("smoke_local")
    run_pipeline(workdir)
    return workdir


@pytest.fixture
def clean_queue():
    """Whatever happens in the test (a failure, Ctrl-C), stop the snakemake runs it started
    and cancel what it leaves in the queue (and fail on that)."""
    yield
    for proc in STARTED:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=60)
    left = squeue(ACTIVE)
    if left:
        subprocess.run(["scancel", *left], timeout=30, check=False)
    assert not left, f"jobs left in the queue: {left}"


def test_slurm_profile_after_interrupts_gives_the_same_outputs(local_run, tmp_path,
                                                               clean_queue):
    workdir = tmp_path / "smoke_slurm"
    workdir.mkdir()
    started = time.perf_counter()

    # 1. SIGTERM part-way: snakemake submits nothing more, waits for its running jobs to
    # finish, and exits.
    log1 = tmp_path / "run1_sigterm.log"
    done1, running1 = kill_after_jobs_finish(start(workdir, log1), log1, 2, signal.SIGTERM)
    assert not wait_for_empty_queue(), "SIGTERM left jobs in the queue:\n" + tail(log1)
    states = squeue()
    assert {states.get(j) for j in running1} == {"COMPLETED"}, (states, running1, tail(log1))
    assert "Will exit after finishing currently running jobs" in log1.read_text()

    # 2. SIGKILL part-way (a lost login session): the submitted jobs stay in the queue.
    log2 = tmp_path / "run2_sigkill.log"
    done2, running2 = kill_after_jobs_finish(start(workdir, log2), log2, 2, signal.SIGKILL)
    states = squeue()
    assert all(states.get(j) in {"RUNNING", "COMPLETING", "COMPLETED"} for j in running2), (
        states, running2)
    orphans = squeue(ACTIVE)
    # What the user does on logging back in: cancel the old run's jobs, unlock, rerun.
    if orphans:
        subprocess.run(["scancel", *orphans], timeout=30, check=True)
    assert not wait_for_empty_queue(), "scancel left jobs in the queue"
    unlock = subprocess.run(slurm_cmd(workdir, "--unlock"), cwd=workdir, capture_output=True,
                            text=True, timeout=120)
    assert unlock.returncode == 0, unlock.stderr[-3000:]

    # 3. The rerun completes.
    log3 = tmp_path / "run3_rerun.log"
    proc = start(workdir, log3)
    assert proc.wait(timeout=900) == 0, tail(log3)
    elapsed = time.perf_counter() - started
    text = log3.read_text()
    submitted = text.count("has been submitted with SLURM jobid")
    local = len([ln for ln in text.splitlines() if ln.startswith("localrule ")])
    assert submitted > 0, text[-3000:]
    # The profile's status command is used as is (no silent fallback to sacct, which never
    # sees a job finish where accounting is off); the account is not validated (README).
    assert "Falling back to 'sacct'" not in text
    assert "Proceeding without account validation" in text

    # Every target built, nothing left to do, and the outputs equal the local run's.
    for target in expected_targets(workdir):
        assert (workdir / target).is_file() and (workdir / target).stat().st_size > 0, target
    dry = subprocess.run([*snakemake_cmd(workdir)[:-2], "-n"], cwd=workdir,
                         capture_output=True, text=True, timeout=120)
    assert "Nothing to be done" in dry.stdout + dry.stderr
    assert_same_outputs(local_run, workdir)
    print(f"\n[slurm] {os.environ.get('CABLEFK_SLURM_VERSION', 'SLURM')}: SIGTERM "
          f"after {len(done1)} jobs done ({len(running1)} running, waited for), SIGKILL after "
          f"{len(done2)} more ({len(orphans)} left in the queue, cancelled by hand), "
          f"rerun submitted {submitted} jobs and ran {local} local rules; "
          f"{elapsed:.0f} s for the three runs")
