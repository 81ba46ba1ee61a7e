"""Provenance of a pipeline run: commit, config hash, package versions, machine, rule wall times.

``collect`` builds the record a rule writes to ``reports/provenance.json``. The wall time of a
whole rebuild from nothing can only be known once the run is over, so ``make reproduce`` adds
it afterwards with ``python -m cablefk.report.provenance stamp`` (and keeps the last full rebuild's
value when a partial rerun rewrites the file).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import platform
import subprocess
import time
from collections.abc import Iterable, Mapping
from importlib import metadata
from pathlib import Path
from typing import Any

import pandas as pd

from cablefk import files
from cablefk.determinism import cpuinfo_field, current_pins

PACKAGES = ("cablefk", "numpy", "scipy", "pandas", "pyarrow", "matplotlib", "mujoco", "cvxpy",
            "clarabel", "scikit-learn", "snakemake", "jsonschema", "pyyaml")


def config_hash(config: Mapping[str, Any]) -> str:
    """sha256 of the config as canonical JSON (key order and formatting do not matter)."""
    return hashlib.sha256(json.dumps(config, sort_keys=True).encode()).hexdigest()


#: The pipeline's own committed outputs (and the README, whose headline block `make
#: reproduce` splices in): a run rewrites them, so they do not make it dirty.
OUTPUT_PATHS = ("figures", "reports", "README.md")


def git_commit(repo: str | Path) -> dict[str, Any]:
    """The commit of ``repo`` and whether its tracked files, outside the pipeline's own
    outputs (:data:`OUTPUT_PATHS`), differ from it: ``dirty`` false means the code and config
    that made the outputs are exactly that commit."""
    def git(*args: str) -> str:
        return subprocess.run(["git", "-C", str(repo), *args], capture_output=True, text=True,
                              check=True).stdout.strip()
    try:
        return {"commit": git("rev-parse", "HEAD"),
                "dirty": bool(git("status", "--porcelain", "--untracked-files=no", "--", ".",
                                  *(f":(exclude){d}" for d in OUTPUT_PATHS)))}
    except (subprocess.CalledProcessError, FileNotFoundError):
        return {"commit": None, "dirty": None}


def package_versions(names: Iterable[str] = PACKAGES) -> dict[str, str | None]:
    out: dict[str, str | None] = {}
    for name in names:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = None
    return out


def machine() -> dict[str, Any]:
    mem = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") if hasattr(os, "sysconf") \
        else None
    return {"platform": platform.platform(), "python": platform.python_version(),
            "processor": platform.machine(), "cpu_model": cpuinfo_field("model name"),
            "cpus": os.cpu_count(),
            "memory_gib": round(mem / 2**30, 1) if mem else None,
            # The kernel pins this run's jobs saw (cablefk.determinism; empty: none).
            "kernel_pins": current_pins()}


def rule_wall_times(benchmark_files: Iterable[str | Path]) -> dict[str, dict[str, float]]:
    """Wall time (s) and peak memory (MB) per benchmark file, keyed by the file's stem."""
    out = {}
    for path in sorted(map(Path, benchmark_files)):
        row = pd.read_csv(path, sep="\t").iloc[-1]
        out[path.stem] = {"wall_s": round(float(row["s"]), 3),
                          "max_rss_mb": _number(row.get("max_rss"))}
    return out


def _number(value: Any) -> float | None:
    try:
        return round(float(value), 1)
    except (TypeError, ValueError):
        return None


def collect(config: Mapping[str, Any], benchmark_files: Iterable[str | Path],
            repo: str | Path) -> dict[str, Any]:
    """The provenance record of a run (see module docstring)."""
    walls = rule_wall_times(benchmark_files)
    return {
        "git": git_commit(repo),
        "config_sha256": config_hash(config),
        "packages": package_versions(),
        "machine": machine(),
        "rules": walls,
        "sum_of_rule_wall_s": round(sum(v["wall_s"] for v in walls.values()), 3),
    }


def record_full_rebuild(path: str | Path, started: float, repo: str | Path = ".") -> None:
    """Write the wall time of a run that started from nothing (no ``results/``) to ``path``.

    ``make reproduce`` calls this after a full rebuild only; it is a file of its own
    (``reports/full_rebuild.json``), not part of the Snakemake output ``provenance.json``,
    so rebuilding one target with ``snakemake`` never loses it.

    Args:
        path: the JSON file to write (``full_rebuild_wall_s``, ``date``, ``git``, ``cpus``).
        started: the run's start, seconds since the epoch.
        repo: the repository whose commit is recorded.
    """
    wall = time.time() - started
    if not 0 < wall < 30 * 86400:
        raise ValueError(f"started: {started} is not a start time of this run (epoch seconds)")
    files.write_json({"full_rebuild_wall_s": round(wall, 1),
                   "date": time.strftime("%Y-%m-%d", time.gmtime()), "git": git_commit(repo),
                   "cpus": os.cpu_count()}, path)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m cablefk.report.provenance")
    sub = parser.add_subparsers(dest="command", required=True)
    st = sub.add_parser("full-rebuild", help="record the wall time of a run from nothing")
    st.add_argument("path")
    st.add_argument("--started", type=float, required=True, help="start time, epoch seconds")
    args = parser.parse_args(argv)
    record_full_rebuild(args.path, args.started)


if __name__ == "__main__":
    main()
