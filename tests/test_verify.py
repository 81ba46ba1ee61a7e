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
from hypothesis import given, settings
from hypothesis import strategies as st

from cablefk import files
from cablefk.report import verify

from .conftest import TOLERANCES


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


# The command line against git (~0.15 s): in make test.
@pytest.mark.extended
def test_cli_against_git_head_and_a_folder(tmp_path):
    repo = tmp_path / "repo"
    write_tree(repo, {"reports/t.csv": base()}, {"figures/f.png": b"\x89PNG\n\x00binary"})
    git = ["git", "-C", str(repo), "-c", "user.name=t", "-c", "user.email=t@t"]
    subprocess.run([*git, "init", "-q"], check=True)
    subprocess.run([*git, "add", "-A"], check=True)
    subprocess.run([*git, "commit", "-qm", "outputs"], check=True)
    args = ["--spec", str(TOLERANCES), "--ours", str(repo)]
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
    status = verify.main(["--spec", str(TOLERANCES), "--ours", str(repo), "--against", str(ref)])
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


# --------------------------------------------------------------------------- properties
# Properties of a verifier that must not become lenient (issue 24): each change below must
# make verify fail, whatever the values.

_finite = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False, allow_infinity=False)
_rtol = st.floats(min_value=1e-6, max_value=0.5)


def _keyed_spec(spec: verify.Spec, key=("case",), **tol) -> verify.Spec:
    """The committed spec plus reports/k.csv keyed by ``key`` (and a column tolerance)."""
    fspec = verify.FileSpec(key=tuple(key), columns={"v": verify.Tolerance(**tol)} if tol else {})
    return dataclasses.replace(spec, files={"reports/k.csv": fspec, **spec.files})


@given(committed=_finite, rtol=_rtol, inside=st.floats(0.0, 0.99), outside=st.floats(1.01, 3.0))
def test_relative_tolerance_scales_by_the_committed_value(committed, rtol, inside, outside):
    """``|ours - committed| <= rtol |committed|``: the bound is the committed value's, so a
    rebuild that grew by more than rtol of it fails even though rtol of *ours* would allow it
    (and one that shrank by less passes though rtol of ours would not)."""
    tol = verify.Tolerance(rtol=rtol)
    bound = rtol * abs(committed)
    for sign in (1.0, -1.0):
        assert tol.allows(committed + sign * inside * bound, committed)
        if bound > 1e-9 * max(1.0, abs(committed)):
            assert not tol.allows(committed + sign * outside * bound, committed)


@pytest.mark.parametrize(("ours", "committed", "ok"), [
    (110.5, 100.0, False),   # within 10 % of ours (11.05), not of the committed value (10)
    (90.5, 100.0, True),     # within 10 % of the committed value (10), not of ours (9.05)
    (-110.5, -100.0, False), (-90.5, -100.0, True), (0.05, 0.0, False)])
def test_relative_tolerance_is_asymmetric_in_ours_and_committed(spec, ours, committed, ok):
    spec = _keyed_spec(spec, rtol=0.1)
    theirs = table(case=["a"], v=[committed])
    mine = table(case=["a"], v=[ours])
    assert (diffs(mine, theirs, spec, "reports/k.csv") == []) is ok


@given(n=st.integers(1, 6), data=st.data())
@settings(max_examples=6, deadline=None)
def test_key_rows_extra_missing_or_duplicated_fail(spec, n, data):
    """Rows are matched by key: a row added, dropped or duplicated (in either table, with
    equal or other values) must each be a difference."""
    _key_rows_fail(spec, n, data)


# The same property on more examples (~0.5 s): in make test.
@pytest.mark.extended
@given(n=st.integers(1, 6), data=st.data())
@settings(max_examples=20, deadline=None)
def test_key_rows_extra_missing_or_duplicated_fail_more_examples(spec, n, data):
    _key_rows_fail(spec, n, data)


def _key_rows_fail(spec, n, data) -> None:
    values = data.draw(st.lists(_finite, min_size=n, max_size=n))
    committed = table(case=[f"r{i}" for i in range(n)], v=values)
    kspec = _keyed_spec(spec)
    assert diffs(committed.copy(), committed, kspec, "reports/k.csv") == []
    j = data.draw(st.integers(0, n - 1))
    dup = pd.concat([committed, committed.iloc[[j]]], ignore_index=True)
    extra = pd.concat([committed, table(case=["new"], v=[1.0])], ignore_index=True)
    missing = committed.drop(index=j).reset_index(drop=True)
    for ours, theirs in ((dup, committed), (committed, dup), (extra, committed),
                         (missing, committed), (committed, extra)):
        assert diffs(ours, theirs, kspec, "reports/k.csv"), (ours, theirs)
        # the same without a declared key (the first text column, or row positions)
        assert diffs(ours, theirs, spec, "reports/other.csv"), (ours, theirs)


def test_a_duplicated_key_row_is_named(spec):
    kspec = _keyed_spec(spec)
    committed = table(case=["a", "b"], v=[1.0, 2.0])
    ours = table(case=["a", "b", "b"], v=[1.0, 2.0, 2.0])
    (d,) = diffs(ours, committed, kspec, "reports/k.csv")
    assert (d.row, d.ours, d.committed) == ("b", "2 rows", "1 row")
    (d,) = diffs(committed, ours, kspec, "reports/k.csv")
    assert (d.row, d.ours, d.committed) == ("b", "1 row", "2 rows")


@given(column=st.sampled_from(["case", "max_error_mm", "n", "rms"]),
       change=st.sampled_from(["drop", "rename", "add"]))
@settings(max_examples=20, deadline=None)
def test_changed_columns_fail(spec, column, change):
    committed = base()
    if change == "drop":
        ours = committed.drop(columns=[column])
    elif change == "rename":
        ours = committed.rename(columns={column: column + "_2"})
    else:
        ours = committed.assign(**{column + "_extra": 1.0})
    assert diffs(ours, committed, spec)
    assert diffs(committed, ours, spec)


@pytest.mark.parametrize("which", ["new", "missing"])
def test_an_extra_or_a_missing_file_fails_verify(tmp_path, which):
    """A file only in ours (new) or only in the committed tree (missing) is a failure, of
    every kind (table, figure, text), and makes the command exit 1."""
    for name, data in (("reports/extra.csv", b"a,b\n1,2\n"), ("figures/extra.png", b"png"),
                       ("reports/extra.json", b"{}")):
        root = tmp_path / which / name.replace("/", "_")
        ours, ref = root / "ours", root / "ref"
        write_tree(ours, {"reports/t.csv": base()}, {})
        write_tree(ref, {"reports/t.csv": base()}, {})
        write_tree(ours if which == "new" else ref, {}, {name: data})
        spec = verify.load_spec(TOLERANCES)
        results = verify.compare_trees(verify.DirTree(ours, ["reports", "figures"]),
                                       verify.DirTree(ref, ["reports", "figures"]), spec)
        (res,) = [r for r in results if r.name == name]
        assert res.status == which and res.failed
        args = ["--spec", str(TOLERANCES), "--ours", str(ours), "--against", str(ref)]
        assert verify.main(args) == 1


@pytest.mark.parametrize("name", ["reports/notes.txt", "reports/x.json", "reports/headline.md"])
def test_a_text_file_with_lines_added_or_removed_differs(spec, name):
    """Text files are compared line by line; a line appended or dropped at the end (where the
    pairwise comparison of lines sees nothing) must still be a difference."""
    committed = b"line one\nline two\n"
    for ours in (committed + b"line three\n", b"line one\n"):
        res = verify.compare_file(name, ours, committed, spec)
        assert res.status == "differs" and res.failed, ours
        assert any(d.column == "lines" for d in res.differences)


def test_compare_text_overrides_ignore(spec):
    """reports/*.md are ignored but the spec's compare_text files (reports/headline.md) are
    compared: a changed headline fails verify."""
    assert spec.is_ignored("reports/other.md")
    assert not spec.is_ignored("reports/headline.md")
    trees = {}
    for side, text in (("ours", "| a | 1 |\n"), ("committed", "| a | 2 |\n")):
        trees[side] = type("T", (), {"names": lambda self: ["reports/headline.md"],
                                     "read": lambda self, name, t=text: t.encode()})()
    (res,) = verify.compare_trees(trees["ours"], trees["committed"], spec)
    assert res.name == "reports/headline.md" and res.status == "differs"


def test_text_differences_name_the_line_both_texts_and_the_line_counts(spec):
    res = verify.compare_file("reports/x.json", b"a\nB\nc\n", b"a\nb\n", spec)
    assert res.differences == (verify.Difference("line 2", "-", "B", "b", "exact"),
                               verify.Difference("-", "lines", "3", "2", "exact"))
    fig = verify.compare_file("figures/f.png", b"one", b"two", spec)
    (d,) = fig.differences
    assert (d.ours, d.committed) == (verify._digest(b"one"), verify._digest(b"two"))
    assert len(d.ours) == 16 and d.ours == __import__("hashlib").sha256(b"one").hexdigest()[:16]


def test_git_tree_reads_every_blob_of_the_named_folders_byte_for_byte(tmp_path):
    repo = tmp_path / "repo"
    blobs = {"reports/a.csv": b"x,y\n1,2\n", "reports/sub/b.bin": b"\x00\x01\n\n\xff",
             "figures/c.png": b"no newline at the end", "figures/empty.txt": b"",
             "other/d.txt": b"outside the folders\n"}
    write_tree(repo, {}, blobs)
    git = ["git", "-C", str(repo), "-c", "user.name=t", "-c", "user.email=t@t"]
    subprocess.run([*git, "init", "-q"], check=True)
    subprocess.run([*git, "add", "-A"], check=True)
    subprocess.run([*git, "commit", "-qm", "outputs"], check=True)
    tree = verify.GitTree(repo, "HEAD", ["reports", "figures"])
    assert tree.names() == sorted(n for n in blobs if not n.startswith("other/"))
    for name in tree.names():
        assert tree.read(name) == blobs[name], name
    with pytest.raises(ValueError, match=r"^--rev nosuchrev: git ls-tree -r failed: "):
        verify.GitTree(repo, "nosuchrev", ["reports"]).names()


def test_refresh_creates_nested_folders_and_replaces_what_was_there(tmp_path, spec):
    ours = verify.DirTree(write_tree(tmp_path / "ours", {"reports/deep/t.csv": base()}, {}),
                          ["reports"])
    dest = tmp_path / "new" / "refs"
    assert verify.refresh(ours, dest, spec) == ["reports/deep/t.csv"]
    assert (dest / "reports/deep/t.csv").is_file()
    (dest / "reports/stale.csv").write_text("a\n1\n")
    verify.refresh(ours, dest, spec)
    assert sorted(p.relative_to(dest).as_posix() for p in dest.rglob("*") if p.is_file()) == \
        ["reports/deep/t.csv"]


def test_cli_defaults_to_the_current_folder_and_needs_a_spec(tmp_path, monkeypatch, capsys):
    write_tree(tmp_path / "ours", {"reports/t.csv": base()}, {})
    write_tree(tmp_path / "ref", {"reports/t.csv": base()}, {})
    monkeypatch.chdir(tmp_path / "ours")
    assert verify.main(["--spec", str(TOLERANCES), "--against", str(tmp_path / "ref")]) == 0
    assert "all 1 compared files reproduced" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        verify.main(["--against", str(tmp_path / "ref")])


def test_tolerance_parse_reads_exact_and_either_bound_and_refuses_the_rest():
    parse = verify.Tolerance.parse
    assert parse("exact", "w") == verify.Tolerance(exact=True)
    assert parse({"rtol": 0.1, "atol": 0.2}, "w") == verify.Tolerance(rtol=0.1, atol=0.2)
    assert parse({"rtol": 0.1}, "w") == verify.Tolerance(rtol=0.1, atol=0.0)
    assert parse({"atol": 0.2}, "w") == verify.Tolerance(rtol=0.0, atol=0.2)
    assert parse({}, "w") == verify.Tolerance()
    assert not parse({"rtol": 0.1}, "w").exact
    for bad in ({"rtol": -0.1}, {"atol": -1.0}, {"rtol": -1.0, "atol": -1.0}):
        with pytest.raises(ValueError, match=r"^files\.x: rtol and atol must be >= 0$"):
            parse(bad, "files.x")
    for bad in ({"rel": 1}, "loose", 0.1, None):
        with pytest.raises(ValueError, match=r"^units\.mm: expected 'exact' or \{rtol: r"):
            parse(bad, "units.mm")


def test_compare_file_by_kind(spec):
    timing = verify.compare_file("reports/performance_x.csv", b"a\n1\n", b"a\n2\n", spec)
    assert (timing.name, timing.status, timing.differences) == ("reports/performance_x.csv",
                                                                 "timing", ())
    bad = verify.compare_file("reports/t.csv", b"", b"a,b\n1,2\n", spec)
    assert bad.status == "differs" and bad.name == "reports/t.csv"
    (d,) = bad.differences
    assert (d.row, d.column, d.committed, d.tolerance) == ("-", "-", "a table", "a CSV table")
    assert d.ours.startswith("unreadable (")
    yaml_diff = verify.compare_file("reports/x.yaml", b"a: 1\n", b"a: 2\n", spec)
    assert yaml_diff.differences == (verify.Difference("line 1", "-", "a: 1", "a: 2", "exact"),)
    broken = verify.compare_file("reports/x.txt", b"ok \xff\n", b"ok\n", spec)
    assert broken.differences[0].ours == "ok \ufffd"
    fig = verify.compare_file("figures/f.png", b"1", b"2", spec)
    (d,) = fig.differences
    assert (fig.status, d.row, d.column, d.tolerance) == ("differs", "-", "sha256", "exact")
    name = next(iter(spec.sensitive))
    sens = verify.compare_file(name, b"1", b"2", spec)
    assert (sens.name, sens.status, len(sens.differences)) == (name, "sensitive", 1)
    assert not sens.failed


def test_every_missing_or_extra_row_and_column_is_listed_with_its_reason(spec):
    committed = table(case=["a", "b", "c", "d"], v=[1.0, 2.0, 3.0, 4.0], w=[0.0] * 4)
    ours = table(case=["a", "b", "e", "f"], v=[1.0, 2.0, 5.0, 6.0], x=[0.0] * 4)
    D = verify.Difference
    got = diffs(ours, committed, _keyed_spec(spec), "reports/k.csv")
    assert sorted(got, key=str) == sorted([
        D("-", "w", "absent", "present", "column must exist"),
        D("-", "x", "present", "absent", "no extra columns"),
        D("c", "-", "absent", "present", "row must exist"),
        D("d", "-", "absent", "present", "row must exist"),
        D("e", "-", "present", "absent", "no extra rows"),
        D("f", "-", "present", "absent", "no extra rows")], key=str)


def test_a_files_own_unit_tolerance_comes_before_the_global_one():
    """tolerances.yaml: `units` under a file give tolerances "for this file only", ahead of
    the global units (offmanifold.csv is written in 0.1 um steps: 2e-4 mm, not 1e-4)."""
    spec = verify.load_spec(TOLERANCES)
    own = spec.file_spec("reports/offmanifold.csv")
    assert spec.tolerance(own, "mae_mm", "x", None) == verify.Tolerance(rtol=1e-5, atol=2e-4)
    assert spec.tolerance(verify.FileSpec(), "mae_mm", "x", None) == \
        verify.Tolerance(rtol=1e-5, atol=1e-4)
    assert spec.tolerance(own, "error", "x", "mm") == verify.Tolerance(rtol=1e-5, atol=2e-4)
    ours = pd.DataFrame({"selection": ["a"], "inputs": ["L"], "output": ["x"],
                         "mae_mm": [1.00015]})
    committed = ours.assign(mae_mm=[1.0])
    assert verify.compare_tables(ours, committed, "reports/offmanifold.csv", spec) == []
    assert verify.compare_tables(ours, committed, "reports/other.csv", spec) != []


def test_only_names_a_file_our_tree_lacks_as_missing(tmp_path):
    """make verify ONLY=...: a named file the partial rebuild did not write is missing."""
    spec = verify.load_spec(TOLERANCES)
    ours, committed = tmp_path / "ours", tmp_path / "committed"
    for root in (ours, committed):
        (root / "reports").mkdir(parents=True)
        (root / "reports" / "a.csv").write_text("x\n1\n")
    (committed / "reports" / "b.csv").write_text("x\n2\n")
    results = verify.compare_trees(verify.DirTree(ours, ["reports"]),
                                   verify.DirTree(committed, ["reports"]), spec,
                                   only=["reports/b.csv", "reports/a.csv"])
    assert [(r.name, r.status) for r in results] == [("reports/a.csv", verify.REPRODUCED),
                                                     ("reports/b.csv", verify.MISSING)]
