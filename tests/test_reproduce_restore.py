"""``make reproduce`` leaves every committed output in place however it ends (issue 23): run on
a local clone with a fake snakemake that deletes committed outputs, as --forceall and an
interrupted job do."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from .conftest import REPO, in_git_checkout

pytestmark = pytest.mark.skipif(not in_git_checkout() or shutil.which("make") is None
                                or shutil.which("tar") is None,
                                reason="needs a git checkout, make and tar")

FAKE = """#!/bin/sh
rm -f reports/uniqueness.csv figures/fig13_tracking_errors.png
echo "fake snakemake: removed two outputs" >&2
{tail}
"""


def clone(tmp_path: Path, tail: str) -> tuple[Path, Path]:
    repo = tmp_path / "repo"
    subprocess.run(["git", "clone", "--quiet", "--local", "--no-checkout", str(REPO), str(repo)],
                   check=True)
    subprocess.run(["git", "-C", str(repo), "checkout", "--quiet", "HEAD", "--", "figures",
                    "reports", "Makefile"], check=True)
    shutil.copy(REPO / "Makefile", repo / "Makefile")  # the recipe under test, not HEAD's
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    (bin_dir / "snakemake").write_text(FAKE.format(tail=tail))
    (bin_dir / "snakemake").chmod(0o755)
    os.symlink(sys.executable, bin_dir / "python")
    return repo, bin_dir


def deleted(repo: Path) -> list[str]:
    out = subprocess.run(["git", "-C", str(repo), "ls-files", "--deleted", "--", "figures",
                          "reports"], capture_output=True, text=True, check=True).stdout
    return out.split()


# Runs make (~0.15 s): in make test; the fast tier has the interrupted run.
@pytest.mark.extended
def test_a_failed_run_puts_back_what_it_removed(tmp_path):
    repo, bin_dir = clone(tmp_path, "exit 1")
    proc = subprocess.run(["make", "-C", str(repo), "reproduce", f"BIN={bin_dir}", "STAMP="],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode != 0
    assert "put back 2 committed output(s)" in proc.stderr, proc.stderr
    assert deleted(repo) == []


def test_an_interrupted_run_puts_back_what_it_removed(tmp_path):
    repo, bin_dir = clone(tmp_path, "sleep 60")
    proc = subprocess.Popen(["make", "-C", str(repo), "reproduce", f"BIN={bin_dir}", "STAMP="],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    for _ in range(100):  # until the fake has removed its outputs
        if len(deleted(repo)) == 2:
            break
        time.sleep(0.1)
    assert len(deleted(repo)) == 2
    os.killpg(proc.pid, signal.SIGINT)  # Ctrl-C
    _, err = proc.communicate(timeout=60)
    assert proc.returncode != 0
    assert "put back 2 committed output(s)" in err, err
    assert deleted(repo) == []
