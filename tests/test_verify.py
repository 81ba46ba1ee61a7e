"""`make verify`: tolerances, table and file comparison, git and folder trees, stable writing."""

from __future__ import annotations

import dataclasses
import math
import re
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from cablefk import files
from cablefk.report import verify

from .conftest import REPO

SPEC_PATH = REPO / "workflow" / "data" / "tolerances.yaml"


@pytest.fixture(scope="module")
def spec() -> verify.Spec:
    return verify.load_spec(SPEC_PATH)


def table(**columns) -> pd.DataFrame:
    return pd.DataFrame(columns)


def base() -> pd.DataFrame:
    return table(case=["a", "b"], max_error_mm=[1.5, 2.0], n=[10.0, 20.0],
                 rms=[0.25, np.nan], train_s=[1.0, 2.0])


def diffs(ours: pd.DataFrame, committed: pd.DataFrame, spec, name="reports/x.csv"):
    return verify.compare_tables(ours, committed, name, spec)


def test_identical_tables_reproduce(spec):
    assert diffs(base(), base(), spec) == []


def test_within_tolerance_passes_and_just_outside_fails(spec):
    tol = spec.units["mm"]
    limit = tol.atol + tol.rtol * 1.5
    inside, outside = base(), base()
    inside.loc[0, "max_error_mm"] += 0.9 * limit
    outside.loc[0, "max_error_mm"] += 1.1 * limit
    assert diffs(inside, base(), spec) == []
    (d,) = diffs(outside, base(), spec)
    assert (d.row, d.column, d.committed, d.tolerance) == ("a", "max_error_mm", "1.5", str(tol))
    assert float(d.ours) == pytest.approx(1.5 + 1.1 * limit)


def test_default_relative_tolerance_for_unitless_columns(spec):
    ours = base()
    ours.loc[0, "rms"] *= 1 + 2 * spec.default.rtol
    (d,) = diffs(ours, base(), spec)
    assert d.column == "rms"


def test_a_count_is_exact(spec):
    ours = base()
    ours.loc[1, "n"] = 21.0
    (d,) = diffs(ours, base(), spec)
    assert (d.row, d.column, d.tolerance) == ("b", "n", "exact")


def test_missing_row(spec):
    (d,) = diffs(base().iloc[:1], base(), spec)
    assert (d.row, d.ours, d.committed) == ("b", "absent", "present")


def test_extra_column(spec):
    ours = base().assign(p99_mm=[1.0, 2.0])
    (d,) = diffs(ours, base(), spec)
    assert (d.column, d.ours, d.committed) == ("p99_mm", "present", "absent")


def test_nan_on_one_side_differs_nan_on_both_agrees(spec):
    ours = base()
    ours.loc[0, "rms"] = np.nan
    (d,) = diffs(ours, base(), spec)
    assert (d.row, d.column, d.ours) == ("a", "rms", "(empty)")
    filled = base()
    filled.loc[1, "rms"] = 0.5
    (d,) = diffs(filled, base(), spec)
    assert (d.row, d.committed) == ("b", "(empty)")


def test_timing_columns_and_rows_are_not_compared(spec):
    ours = base()
    ours["train_s"] = [9.0, 9.0]
    assert diffs(ours, base(), spec) == []
    committed = table(id=["claim_optimisation_slow", "dataset_total"], ours=[11.76, 5.0])
    rebuilt = table(id=["claim_optimisation_slow", "dataset_total"], ours=[3.63, 5.0])
    # The committed spec lists the timing claim's row: it is not compared ...
    assert diffs(rebuilt, committed, spec, "reports/comparison.csv") == []
    # ... and without that entry the same row is a difference.
    without = dataclasses.replace(spec, timing_rows=re.compile("(?!)"))
    assert len(diffs(rebuilt, committed, without, "reports/comparison.csv")) == 1


def test_text_cells_are_exact(spec):
    ours = base()
    ours.loc[0, "case"] = "c"
    found = {(d.row, d.ours) for d in diffs(ours, base(), spec)}
    assert found == {("a", "absent"), ("c", "present")}


def test_rows_match_by_position_without_a_unique_key(spec):
    committed = table(diameter_mm=[0.0, 20.0], max_error_mm=[0.6, 3.0])
    ours = committed.iloc[::-1].reset_index(drop=True)
    rows = {d.row for d in diffs(ours, committed, spec)}
    assert rows == {"0", "1"}


def test_uniqueness_rows_counts_exact_and_gaps_absolute(spec):
    committed = table(id=["releases_at_lowest", "smallest_gap_mm"], quantity=["r", "g"],
                      value=[4918.0, 0.0], share_pct=[98.36, np.nan])
    noisy = committed.copy()
    noisy.loc[1, "value"] = 5e-5  # noise-level gap, below the 1e-4 mm tolerance
    assert diffs(noisy, committed, spec, "reports/uniqueness.csv") == []
    flipped = committed.copy()
    flipped.loc[0, ["value", "share_pct"]] = [4908.0, 98.16]
    found = {(d.row, d.column) for d in diffs(flipped, committed, spec, "reports/uniqueness.csv")}
    assert found == {("releases_at_lowest", "value"), ("releases_at_lowest", "share_pct")}


def test_row_unit_column_sets_the_tolerance(spec):
    committed = table(id=["a", "b"], ours=[1.0, 1.0], unit=["mm", "samples"])
    ours = committed.assign(ours=[1.00005, 1.0])
    assert diffs(ours, committed, spec) == []
    ours = committed.assign(ours=[1.0, 2.0])
    (d,) = diffs(ours, committed, spec)
    assert (d.row, d.tolerance) == ("b", "exact")


def test_bad_tolerance_names_its_key(tmp_path):
    bad = tmp_path / "tol.yaml"
    bad.write_text("default: {rtol: 1.0e-5}\nunits:\n  mm: {rel: 1}\n")
    with pytest.raises(ValueError, match="units.mm"):
        verify.load_spec(bad)
    bad.write_text("units: {}\n")
    with pytest.raises(ValueError, match="default"):
        verify.load_spec(bad)


# --------------------------------------------------------------------------- trees
def write_tree(root: Path, frames: dict[str, pd.DataFrame], blobs: dict[str, bytes]) -> Path:
    for name, frame in frames.items():
        files.write_table(frame, root / name)
    for name, data in blobs.items():
        (root / name).parent.mkdir(parents=True, exist_ok=True)
        (root / name).write_bytes(data)
    return root


@pytest.fixture
def trees(tmp_path):
    def make(name, frames=None, blobs=None):
        frames = {"reports/t.csv": base()} if frames is None else frames
        blobs = {"figures/f.png": b"png-1", "reports/performance_x.csv": b"a,b\n1,2\n"} \
            if blobs is None else blobs
        return verify.DirTree(write_tree(tmp_path / name, frames, blobs), ["reports", "figures"])
    return make


def statuses(results) -> dict[str, str]:
    return {r.name: r.status for r in results}


def test_same_trees_reproduce_and_timing_files_are_listed(trees, spec):
    results = verify.compare_trees(trees("ours"), trees("committed"), spec)
    assert statuses(results) == {"figures/f.png": "reproduced", "reports/t.csv": "reproduced",
                                 "reports/performance_x.csv": "timing"}
    assert not any(r.failed for r in results)
    assert "all 2 compared files reproduced" in verify.report(results)


def test_figure_digest_changed(trees, spec):
    ours = trees("ours", blobs={"figures/f.png": b"png-2"})
    results = verify.compare_trees(ours, trees("committed"), spec)
    (fig,) = [r for r in results if r.name == "figures/f.png"]
    assert fig.status == "differs" and fig.differences[0].column == "sha256"
    assert verify.report(results).endswith("1 file(s) differ: figures/f.png")


def test_renamed_file_is_missing_and_new(trees, spec):
    ours = trees("ours", frames={"reports/renamed.csv": base()})
    got = statuses(verify.compare_trees(ours, trees("committed"), spec))
    assert got["reports/t.csv"] == "missing" and got["reports/renamed.csv"] == "new"


def test_partial_rebuild_compares_only_the_named_file(trees, spec):
    ours = trees("ours", frames={}, blobs={"figures/f.png": b"png-1"})
    results = verify.compare_trees(ours, trees("committed"), spec, only=["figures/f.png"])
    assert statuses(results) == {"figures/f.png": "reproduced"}


def test_cli_against_git_head_and_a_folder(tmp_path):
    repo = tmp_path / "repo"
    write_tree(repo, {"reports/t.csv": base()}, {"figures/f.png": b"\x89PNG\n\x00binary"})
    git = ["git", "-C", str(repo), "-c", "user.name=t", "-c", "user.email=t@t"]
    subprocess.run([*git, "init", "-q"], check=True)
    subprocess.run([*git, "add", "-A"], check=True)
    subprocess.run([*git, "commit", "-qm", "outputs"], check=True)
    args = ["--spec", str(SPEC_PATH), "--ours", str(repo)]
    assert verify.main(args) == 0
    changed = base()
    changed.loc[0, "max_error_mm"] *= 1.05  # one regenerated number moved by 5 %
    files.write_table(changed, repo / "reports/t.csv")
    assert verify.main(args) == 1
    assert verify.main([*args, "--against", str(repo)]) == 0
    assert verify.main([*args, "--only", "figures/f.png"]) == 0


def test_cli_names_the_file_that_differs(tmp_path, capsys):
    repo = write_tree(tmp_path / "ours", {"reports/t.csv": base()}, {})
    ref = write_tree(tmp_path / "ref", {"reports/t.csv": base().assign(n=[10.0, 21.0])}, {})
    status = verify.main(["--spec", str(SPEC_PATH), "--ours", str(repo), "--against", str(ref)])
    out = capsys.readouterr().out
    assert status == 1
    assert "differs     reports/t.csv" in out
    assert "row b, column n: ours 20.0, committed 21.0, tolerance exact" in out
    assert out.strip().endswith("1 file(s) differ: reports/t.csv")


# --------------------------------------------------------------------------- stable writing
def test_written_precision_is_well_below_every_tolerance(spec):
    written = 10.0 ** -files.SIGNIFICANT_DIGITS
    assert spec.default.rtol >= 100 * written
    for unit, resolution in files.UNIT_RESOLUTION.items():
        tol = spec.units[unit]
        # An iteration count is written in whole steps and may move by one.
        factor = 1 if unit == "steps" else 100
        assert tol.atol / resolution >= factor * (1 - 1e-9), unit
        assert tol.rtol >= 100 * written, unit


def test_the_unit_is_the_last_unit_word_of_a_column_name():
    units = files.UNIT_RESOLUTION
    assert files.column_unit("max_error_mm", units) == "mm"
    assert files.column_unit("tension_max_pct_of_weight", units) == "pct"
    assert files.column_unit("position_mae_rel_paper", units) == "rel"
    assert files.column_unit("n_taut", units) is None
    assert files.column_unit("rms", units) is None


def test_float_noise_does_not_change_the_written_bytes(tmp_path):
    rng = np.random.default_rng(3)
    values = rng.uniform(-1e3, 1e3, 2000)
    frame = table(max_error_mm=values, ratio_r=values / 7, gap_mm=rng.normal(0, 1e-9, 2000))
    noisy = frame * (1 + 1e-13 * rng.standard_normal(frame.shape))
    files.write_csv(frame, tmp_path / "a.csv")
    files.write_csv(noisy, tmp_path / "b.csv")
    a, b = (tmp_path / "a.csv").read_text(), (tmp_path / "b.csv").read_text()
    changed = sum(x != y for x, y in zip(a.splitlines(), b.splitlines(), strict=True))
    assert changed <= 2  # a value on a rounding boundary may still flip: rare
    assert set(pd.read_csv(tmp_path / "a.csv")["gap_mm"]) == {0.0}  # noise written as 0


def test_stable_float_keeps_stated_digits():
    assert files.stable_float(4.62531894997132) == 4.625319
    assert files.stable_float(-3e-9, 1e-6) == 0.0 and math.copysign(1, files.stable_float(-1e-9,
                                                                                         1e-6)) > 0
    assert repr(files.stable_float(500.0)) == "500.0"
    assert math.isnan(files.stable_float(math.nan))


def test_refresh_copies_only_compared_files(trees, spec, tmp_path):
    dest = tmp_path / "reference"
    (dest / "reports").mkdir(parents=True)
    (dest / "reports" / "stale.csv").write_text("a\n1\n")
    names = verify.refresh(trees("ours"), dest, spec)
    assert names == ["figures/f.png", "reports/t.csv"]
    assert sorted(p.relative_to(dest).as_posix() for p in dest.rglob("*") if p.is_file()) \
        == names
    assert "train_s" not in pd.read_csv(dest / "reports/t.csv").columns  # a timing
    again = verify.compare_trees(trees("ours"), verify.DirTree(dest, ["reports", "figures"]),
                                 spec)
    assert not any(r.failed for r in again)


def _path_figure(noise: float, seed: int):
    """A 3-D path and its error line that hold still at the end (as in Fig. 3)."""
    from cablefk.report import plots

    t = np.r_[np.linspace(0, 1, 2000), np.ones(300)]
    xyz = np.c_[0.1 * np.cos(6 * t), 0.1 * np.sin(6 * t), 0.1 + 0.05 * t]
    xyz = xyz * (1 + noise * np.random.default_rng(seed).standard_normal(xyz.shape))
    fig = plots.plt.figure(figsize=(6, 3))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    ax.plot(*xyz.T, "k-", lw=1.1)
    fig.add_subplot(1, 2, 2).plot(np.arange(len(t)), np.linalg.norm(xyz, axis=1), lw=1.0)
    return fig


@pytest.mark.slow  # > 1 s
def test_noise_level_data_changes_do_not_change_a_figure(tmp_path):
    digests = set()
    for k, noise in enumerate((0.0, 1e-13, 1e-13, 1e-13)):
        path = tmp_path / f"f{k}.png"
        files.save_figure(_path_figure(noise, seed=k), path)
        digests.add(path.read_bytes())
    assert len(digests) == 1
