"""The whole pipeline on the smoke config: outputs, determinism, a cluster executor, resume.

The smoke config (tests/smoke_config.yaml) is merged over config.yaml and shrinks every size.
Runs go into temporary working directories (``--directory``), never into the repository's
figures/ and reports/.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml

from cablefk.determinism import pin
from cablefk.report import verify

from .conftest import REPO, TOLERANCES

SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))
SMOKE = REPO / "tests" / "smoke_config.yaml"
#: Merged over the smoke config: the same run on a 3-cable robot (not the paper's).
SMOKE_3CABLE = REPO / "tests" / "smoke_config_3cable.yaml"
#: Which files, columns and rows are timings, and every tolerance: the one spec `make verify`
#: uses. Everything that is not a timing must be byte-stable between two runs.
SPEC = verify.load_spec(TOLERANCES)
#: The smoke run's tables as committed (`make smoke-reference` refreshes them).
SMOKE_REFERENCE = REPO / "tests" / "data" / "smoke_reference"


def snakemake_cmd(workdir: Path, *extra: str, configs: tuple[Path, ...] = (SMOKE,),
                  targets: tuple[str, ...] = ()) -> list[str]:
    """The smoke run's snakemake command (``targets`` first: ``--quiet`` takes a list)."""
    return [SNAKEMAKE, *targets, "-s", str(REPO / "Snakefile"), "--directory", str(workdir),
            "--configfile", *map(str, configs), "--cores", "2", "--rerun-incomplete",
            "--quiet", "rules", *extra]


#: Scheduling priority (nice) of the smoke runs that few, quick tests read (the 3-cable run
#: and the perturbation rerun): the local run and the cluster rerun, whose tests take longer,
#: get the cores first, so those tests overlap the other runs instead of trailing them.
BACKGROUND_NICE = 5


def run_pipeline(workdir: Path, *extra: str, timeout: float = 1800,
                 configs: tuple[Path, ...] = (SMOKE,), env: dict | None = None,
                 targets: tuple[str, ...] = (), nice: int = 0) -> None:
    """Build the smoke pipeline in ``workdir`` (``extra``: more snakemake arguments;
    ``targets``: what to build, every target by default; ``env``: more environment variables
    for snakemake and its jobs; ``nice``: added to their scheduling niceness). The timeout
    allows for the four smoke runs of `make test` sharing 2 cores (tests/conftest.py)."""
    workdir.mkdir(parents=True, exist_ok=True)
    cmd = snakemake_cmd(workdir, *extra, configs=configs, targets=targets)
    proc = subprocess.run(["nice", "-n", str(nice), *cmd] if nice else cmd,
                          cwd=workdir, capture_output=True, text=True, timeout=timeout,
                          env=None if env is None else {**os.environ, **env})
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-5000:]


def tree_digest(path: Path) -> dict[str, str]:
    """sha256 of every file under ``path`` (relative name -> digest)."""
    if not path.exists():
        return {}
    return {str(p.relative_to(path)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(path.rglob("*")) if p.is_file()}


def comparable_outputs(workdir: Path) -> dict[str, object]:
    """Datasets, models and tables of a run, with timing columns dropped."""
    out: dict[str, object] = {}
    for p in sorted(workdir.glob("results/**/*")) + sorted(workdir.glob("reports/*")):
        rel = str(p.relative_to(workdir))
        if not p.is_file() or SPEC.is_timing_file(rel) or p.name.startswith("."):
            continue
        if p.suffix == ".csv":
            df = pd.read_csv(p)
            df = df.drop(columns=[c for c in df.columns if SPEC.timing_columns.search(str(c))])
            if "id" in df.columns:
                timing = df["id"].astype(str).map(lambda v: bool(SPEC.timing_rows.search(v)))
                df = df[~timing].reset_index(drop=True)
            out[rel] = df
        elif p.suffix in {".parquet", ".json", ".xml"}:
            out[rel] = hashlib.sha256(p.read_bytes()).hexdigest()
    return out


def assert_same_outputs(a: Path, b: Path, only_right: bool = False) -> None:
    """Both runs' :func:`comparable_outputs` are equal (``only_right``: ``b`` built a subset
    of ``a``'s targets, so every output of ``b`` must be in ``a`` and equal there)."""
    left, right = comparable_outputs(a), comparable_outputs(b)
    if only_right:
        assert sorted(set(right) - set(left)) == []
        left = {name: left[name] for name in right}
    assert sorted(left) == sorted(right)
    for name, value in left.items():
        if isinstance(value, pd.DataFrame):
            pd.testing.assert_frame_equal(value, right[name], check_exact=True, obj=name)
        else:
            assert value == right[name], f"{name} differs between runs"


def expected_targets(workdir: Path, configs: tuple[Path, ...] = (SMOKE,)) -> list[str]:
    """The inputs of `rule all` for the smoke config, read from the dry-run summary."""
    proc = subprocess.run([*snakemake_cmd(workdir, configs=configs)[:-2], "--summary"],
                          cwd=workdir,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr[-3000:]
    lines = [ln.split("\t") for ln in proc.stdout.splitlines()[1:] if ln.strip()]
    return [cols[0] for cols in lines if cols[0].startswith(("figures/", "reports/"))]


@pytest.mark.slow
def test_smoke_pipeline_builds_every_target(smoke_run):
    targets = expected_targets(smoke_run)
    assert "figures/fig01_kinematic_model.png" in targets
    for target in targets:
        path = smoke_run / target
        assert path.is_file() and path.stat().st_size > 0, target
    # Nothing left to do: the DAG is complete and consistent.
    proc = subprocess.run([*snakemake_cmd(smoke_run)[:-2], "-n"], cwd=smoke_run,
                          capture_output=True, text=True, timeout=120)
    assert "Nothing to be done" in proc.stdout + proc.stderr


@pytest.mark.slow
def test_every_job_ran_with_the_kernel_pins(smoke_run):
    """The Snakefile pins NumPy's and OpenBLAS's dispatch (cablefk.determinism) for its jobs."""
    record = json.loads((smoke_run / "reports" / "provenance.json").read_text())
    assert record["machine"]["kernel_pins"] == pin(dict(os.environ))


# --------------------------------------------------------------- the runs (tests/conftest.py)
def local_run(workdir: Path) -> Path:
    """The shared local smoke run (fixture ``smoke_run``); every figure's layout faults go to
    ``smoke_layout_dir(workdir)``, and the repository's figures/ and reports/ stay as they
    were."""
    from .conftest import smoke_layout_dir

    before = {d: tree_digest(REPO / d) for d in ("figures", "reports")}
    started = time.perf_counter()
    run_pipeline(workdir, env={"CABLEFK_FIGURE_LAYOUT": str(smoke_layout_dir(workdir))})
    print(f"smoke pipeline wall time: {time.perf_counter() - started:.1f} s")
    assert {d: tree_digest(REPO / d) for d in ("figures", "reports")} == before
    return workdir


#: The cluster-generic executor: a job script started by a submit command (``bash`` stands
#: in for the batch system's), which runs Snakemake again in remote mode, as on a cluster.
#: Status checks every second, not Snakemake's default 10 s: a real batch system needs the
#: pause, but here each link of the DAG's chains waited up to 10 s for it.
CLUSTER = ("--executor", "cluster-generic", "--cluster-generic-submit-cmd", "bash",
           "--jobs", "2", "--seconds-between-status-checks", "1")


def one_group() -> tuple[str, ...]:
    """Snakemake arguments putting every rule in one job group, so the cluster executor
    submits the rerun as a single group job. Each job of its own would start Snakemake again
    (~2 s of CPU to import it and parse the workflow, a third of the rerun's CPU); one rule a
    job under a real batch system is what `make test-slurm` runs (in .ci/run)."""
    rules = sorted({m for f in (REPO / "workflow" / "rules").glob("*.smk")
                    for m in re.findall(r"^rule (\w+):", f.read_text(), flags=re.M)})
    return ("--groups", *(f"{r}=smoke" for r in rules), "--group-components", "smoke=1000")


def compared_tables(workdir: Path, configs: tuple[Path, ...] = (SMOKE,)) -> list[str]:
    """Every table of reports/ that is not a timing: what the reruns below are compared on."""
    return [t for t in expected_targets(workdir, configs)
            if t.startswith("reports/") and not SPEC.is_timing_file(t)]


def cluster_run_after_interrupt(workdir: Path) -> Path:
    """Start the smoke pipeline under :data:`CLUSTER` as one group job (:func:`one_group`),
    kill it once a first result is written, and resume it (fixture ``smoke_cluster_run``).
    It builds what its test compares: the
    tables of :func:`compared_tables` and the results they need. The figures and the timing
    rules, which no comparison reads, are left to the local run (and to `make test-slurm`,
    which runs every target under a real cluster's executor)."""
    workdir.mkdir(parents=True, exist_ok=True)
    targets = tuple(compared_tables(workdir))
    proc = subprocess.Popen(snakemake_cmd(workdir, *CLUSTER, *one_group(), targets=targets),
                            cwd=workdir,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and proc.poll() is None:
        if any(p.suffix != ".tsv" for p in (workdir / "results").rglob("*") if p.is_file()):
            break
        time.sleep(0.2)
    interrupted = proc.poll() is None
    if interrupted:
        os.killpg(proc.pid, signal.SIGTERM)
        proc.wait(timeout=60)
    (workdir / ".interrupted").write_text(str(interrupted))
    (workdir / ".targets").write_text("\n".join(targets))  # what was asked, for its test
    shutil.rmtree(workdir / ".snakemake" / "locks", ignore_errors=True)
    run_pipeline(workdir, *CLUSTER, *one_group(), targets=targets)
    return workdir


@pytest.mark.slow
def test_cluster_executor_after_interrupt_gives_the_same_bytes(smoke_run, smoke_cluster_run):
    """The determinism check: a second run of the smoke config, under the cluster executor,
    killed part-way and resumed, gives the local run's datasets, models and tables, byte for
    byte (timings aside)."""
    assert (smoke_cluster_run / ".interrupted").read_text() == "True"
    tables = (smoke_cluster_run / ".targets").read_text().splitlines()
    assert "reports/comparison.csv" in tables and "figures/" not in " ".join(tables)
    assert all((smoke_cluster_run / t).is_file() for t in tables)
    assert_same_outputs(smoke_run, smoke_cluster_run, only_right=True)


def three_cable_run(workdir: Path) -> Path:
    """Every target on a 3-cable robot (fixture ``smoke_3cable_run``)."""
    run_pipeline(workdir, configs=(SMOKE, SMOKE_3CABLE), nice=BACKGROUND_NICE)
    return workdir


@pytest.mark.slow
def test_smoke_pipeline_on_a_3_cable_robot_builds_every_target(smoke_3cable_run):
    """Every rule on a robot that is not the paper's (built once: no determinism rerun)."""
    workdir = smoke_3cable_run
    targets = expected_targets(workdir, (SMOKE, SMOKE_3CABLE))
    assert "reports/table01_geometry.csv" in targets
    for target in targets:
        path = workdir / target
        assert path.is_file() and path.stat().st_size > 0, target
    table1 = pd.read_csv(workdir / "reports" / "table01_geometry.csv")
    assert table1["parameter"].tolist()[:4] == ["a1", "a2", "a3", "b1"]
    data = pd.read_parquet(workdir / "results" / "dataset.parquet")
    assert {"l3"} <= set(data.columns) and "l4" not in data.columns and data["converged"].any()


def planned_rules(workdir: Path, override: Path) -> set[str]:
    """Rules a dry run would execute after merging ``override`` over the smoke config."""
    cmd = [*snakemake_cmd(workdir)[:-2], "--configfile", str(SMOKE), str(override), "-n"]
    proc = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return set(re.findall(r"^(?:local)?rule (\w+):", proc.stdout + proc.stderr, re.MULTILINE))


@pytest.mark.slow
def test_changing_one_key_reruns_only_what_depends_on_it(smoke_run, tmp_path):
    figure_key = tmp_path / "figure.yaml"
    figure_key.write_text("figures:\n  home_position: [0.0, 0.0, 0.12]\n")
    rules = planned_rules(smoke_run, figure_key)
    assert "fig08_robot_structure" in rules
    assert not rules & {"dataset_shard", "train_fk", "simulate_tracking", "uniqueness"}
    gain = tmp_path / "gain.yaml"
    gain.write_text("control:\n  kp: 3.0\n")
    rules = planned_rules(smoke_run, gain)
    assert {"simulate_tracking", "tracking"} <= rules
    assert not rules & {"dataset_shard", "train_fk", "validation_equilibrium",
                        "fig08_robot_structure"}


def verify_tables(ours: Path, reference: Path) -> list[verify.FileResult]:
    """The `make verify` comparison of two runs' reports/ (tables and text verdicts)."""
    return verify.compare_trees(verify.DirTree(ours, ["reports"]),
                                verify.DirTree(reference, ["reports"]), SPEC)


@pytest.mark.slow
def test_smoke_numbers_match_the_committed_references(smoke_run):
    """A change that moves a smoke number beyond its tolerance fails here, with the table
    `make verify` prints; `make smoke-reference` refreshes the references when it is meant."""
    results = verify_tables(smoke_run, SMOKE_REFERENCE)
    assert not any(r.failed for r in results), verify.report(results)


def counts(workdir: Path) -> dict[tuple[str, str, int], float]:
    """Every integer-valued number of every compared table (file, column, row) -> value."""
    found = {}
    for p in sorted((workdir / "reports").glob("*.csv")):
        rel = f"reports/{p.name}"
        if SPEC.is_timing_file(rel):
            continue
        frame = pd.read_csv(p)
        for col in frame.select_dtypes("number").columns:
            if SPEC.timing_columns.search(str(col)):
                continue
            for i, v in enumerate(frame[col]):
                if pd.notna(v) and float(v).is_integer() and v != 0:
                    found[(rel, str(col), i)] = float(v)
    return found


#: Outputs that a 1e-12 perturbation of an input must not change by a single byte.
BYTE_STABLE_UNDER_NOISE = [
    f"reports/{t}.{ext}" for t in ("fk_exact", "uniqueness", "validation_equilibrium",
                                   "baselines", "offmanifold", "nn_errors", "dataset_summary")
    for ext in ("csv", "md")] + [
    "figures/ext_fk_exact.png", "figures/fig05_workspace_intersection.png",
    "figures/ext_learning_curves.png"]


def perturbed_run(workdir: Path) -> Path:
    """The smoke config with one anchor coordinate moved by 1e-12 m (fixture
    ``smoke_perturbed_run``). Only what its test reads is built: every table of reports/
    that is not a timing (so no performance_* rule, no provenance) and the figures of
    :data:`BYTE_STABLE_UNDER_NOISE`; the other figures' rules are left out."""
    config = yaml.safe_load((REPO / "config.yaml").read_text())
    smoke = yaml.safe_load(SMOKE.read_text())
    anchors = (smoke.get("robot") or {}).get("anchors", config["robot"]["anchors"])
    anchors = [list(map(float, a)) for a in anchors]
    anchors[0][0] += 1e-12
    workdir.mkdir(parents=True, exist_ok=True)
    override = workdir.with_name(workdir.name + "_perturbed.yaml")
    override.write_text(yaml.safe_dump({"robot": {"anchors": anchors}}))
    configs = (SMOKE, override)
    targets = compared_tables(workdir, configs)
    targets += [t for t in BYTE_STABLE_UNDER_NOISE if t.startswith("figures/")]
    assert "reports/comparison.csv" in targets
    run_pipeline(workdir, configs=configs, targets=tuple(targets), nice=BACKGROUND_NICE)
    return workdir


@pytest.mark.slow
def test_a_1e12_perturbation_reproduces_and_changes_no_count(smoke_run, smoke_perturbed_run):
    """One anchor coordinate moved by 1e-12 m, far below any physical tolerance: every table
    passes the comparison with the unperturbed run and no count changes."""
    workdir = smoke_perturbed_run
    # assumptions.md echoes the config this run used, perturbed anchor included, on purpose.
    results = [r for r in verify_tables(workdir, smoke_run) if r.name != "reports/assumptions.md"]
    assert not any(r.failed for r in results), verify.report(results)
    before, after = counts(smoke_run), counts(workdir)
    assert {k: v for k, v in before.items() if after.get(k) != v} == {}
    # Outputs of solvers whose noise is far below their written resolution, and whose counts
    # have margins (issue 13): not a byte changes. The simulated trajectories (tracking,
    # ee_size, emulated and their figures) amplify a 1e-12 m change to 1e-7 m over a run and
    # are compared within tolerance only (README, "Did my rebuild reproduce?").
    changed = [name for name in BYTE_STABLE_UNDER_NOISE
               if (smoke_run / name).read_bytes() != (workdir / name).read_bytes()]
    assert changed == []
