"""Contracts of cablefk.report.verify (``make verify``) from its docstrings, the README's
"Did my rebuild reproduce?" section and the comments of workflow/data/tolerances.yaml.

Written from the survivors of mutmut's round 4 on verify.py; each test was seen to fail on
the mutants it was written for. What they state:

- the spec file: an empty file needs ``default``; leaving out ``timing``, ``files``,
  ``units``, ``ignore``, ``compare_text``, ``sensitive`` or a file's entry is allowed
  (nothing of that kind: the regular expressions match nothing); a file's ``key`` is a
  column name or a list; a bad tolerance or a bad regular expression is refused naming its
  key;
- the order of a cell's tolerance (file column, file row, counts, the file's units, units,
  default), that a tolerance is inclusive at its bound; ``exact`` and the text of a
  tolerance;
- cells: only an empty cell is missing ("NA", "None" are text); booleans and numbers
  compare as numbers, text exactly; undecodable bytes of a text file on either side;
- rows: matched by the declared key (joined by '/') when both tables have it, else by a
  unique text first column, else by position; a duplicated key is named with its row
  counts; the rows after a missing or a timing row are still compared;
- trees: the files under each named folder, sorted, folders themselves not listed, a
  missing folder empty; git's ``ls-tree`` / ``cat-file --batch`` read (git itself stood in
  for: no subprocess) and its failure message;
- the printed report: the README's example, line for line; notes and the 20-line default;
- the command line: ``--refresh`` copies and says how many, ``--rev`` and the default folders
  ``reports`` and ``figures``, the help (program name, description, every option described).
"""

from __future__ import annotations

import dataclasses
import math
import re

import pandas as pd
import pytest

from cablefk.report import verify

from .conftest import REPO
from .test_verify import diffs, table

T = verify.Tolerance


#: A small spec for the command line (the pipeline's takes ~50 ms to parse each time).
SMALL_SPEC = """\
default: {rtol: 1.0e-5}
exact_columns: '^n$'
timing: {files: ["reports/performance*"]}
ignore: ["reports/*.md"]
"""


def _small_spec(tmp_path) -> str:
    path = tmp_path / "small_spec.yaml"
    path.write_text(SMALL_SPEC)
    return str(path)


def _spec_file(tmp_path, text: str) -> verify.Spec:
    path = tmp_path / "spec.yaml"
    path.write_text(text)
    return verify.load_spec(path)


# --------------------------------------------------------------------------- the spec file
def test_an_empty_spec_file_is_refused_for_its_missing_default(tmp_path):
    path = tmp_path / "empty.yaml"
    path.write_text("")
    with pytest.raises(ValueError, match=r"empty\.yaml: needs a 'default' tolerance"):
        verify.load_spec(path)


def test_a_spec_of_only_a_default_has_nothing_else(tmp_path):
    """Every key but ``default`` may be left out: no units, no timing, nothing ignored, no
    file entries; the regular expressions then match nothing."""
    spec = _spec_file(tmp_path, "default: {rtol: 1.0e-3, atol: 2.0e-3}\n")
    assert spec.default == T(rtol=1e-3, atol=2e-3)
    assert dict(spec.units) == {} and dict(spec.files) == {} and dict(spec.sensitive) == {}
    assert spec.timing_files == () and spec.ignore == () and spec.compare_text == ()
    for pattern in (spec.exact_columns, spec.timing_columns, spec.timing_rows):
        assert not any(pattern.search(s) for s in ("", "n", "count", "train_s", "x", "None"))
    assert not spec.is_timing_file("reports/performance.csv")
    assert not spec.is_ignored("reports/a.md")
    assert spec.file_spec("reports/a.csv") == verify.FileSpec()
    # so a count is compared with the default tolerance, not exactly
    assert spec.tolerance(verify.FileSpec(), "n", "0", None) == T(rtol=1e-3, atol=2e-3)


def test_empty_sections_of_a_spec_are_allowed(tmp_path):
    spec = _spec_file(tmp_path, "default: exact\nunits:\ntiming:\nfiles:\n  reports/a.csv:\n"
                                "sensitive:\n")
    assert spec.default == T(exact=True) and dict(spec.units) == {}
    assert spec.timing_files == ()
    assert spec.files["reports/a.csv"] == verify.FileSpec()
    assert dict(spec.sensitive) == {}


def test_every_section_of_a_spec_is_read(tmp_path):
    spec = _spec_file(tmp_path, """\
default: {rtol: 1.0e-5}
units:
  mm: {atol: 1.0e-4}
  samples: exact
exact_columns: '^(n|count)$'
timing:
  files: ["reports/perf*", "figures/perf*"]
  columns: '_s$'
  rows: '^slow'
ignore: ["reports/*.md"]
compare_text: ["reports/headline.md"]
sensitive:
  figures/f.png: reports/t.csv
files:
  reports/one.csv:
    key: id
  reports/many.csv:
    key: [a, b]
    rows: {'_mm$': {atol: 1.0}, '.': exact}
    columns: {v: {rtol: 0.5}}
    units: {mm: {atol: 3.0}}
""")
    assert spec.default == T(rtol=1e-5)
    assert dict(spec.units) == {"mm": T(atol=1e-4), "samples": T(exact=True)}
    assert spec.exact_columns.search("count") and not spec.exact_columns.search("counts")
    assert spec.timing_files == ("reports/perf*", "figures/perf*")
    assert spec.timing_columns.search("train_s") and spec.timing_rows.search("slow_claim")
    assert spec.ignore == ("reports/*.md",) and spec.compare_text == ("reports/headline.md",)
    assert dict(spec.sensitive) == {"figures/f.png": "reports/t.csv"}
    assert spec.files["reports/one.csv"].key == ("id",)
    many = spec.files["reports/many.csv"]
    assert many.key == ("a", "b")
    assert [(p.pattern, t) for p, t in many.rows] == [("_mm$", T(atol=1.0)), (".", T(exact=True))]
    assert dict(many.columns) == {"v": T(rtol=0.5)}
    assert dict(many.units) == {"mm": T(atol=3.0)}


@pytest.mark.parametrize(("section", "where"), [
    ("default: {rtol: 1.0e-5}\nunits: {mm: {rel: 1}}\n", "units.mm"),
    ("default: {rtol: -1}\n", "default"),
    ("default: exact\nfiles: {reports/a.csv: {rows: {'x$': loose}}}\n",
     "files.reports/a.csv.rows.x$"),
    ("default: exact\nfiles: {reports/a.csv: {columns: {v: {atol: -1}}}}\n",
     "files.reports/a.csv.columns.v"),
    ("default: exact\nfiles: {reports/a.csv: {units: {mm: 0.1}}}\n",
     "files.reports/a.csv.units.mm")])
def test_a_bad_tolerance_is_refused_naming_its_key(tmp_path, section, where):
    with pytest.raises(ValueError, match="^" + re.escape(where) + ": "):
        _spec_file(tmp_path, section)


@pytest.mark.parametrize("key", ["exact_columns", "timing.columns", "timing.rows"])
def test_a_bad_regular_expression_is_refused_naming_its_key(tmp_path, key):
    if key.startswith("timing."):
        text = f"default: exact\ntiming: {{{key.split('.')[1]}: '(unclosed'}}\n"
    else:
        text = f"default: exact\n{key}: '(unclosed'\n"
    name = key.split(".")[-1]
    with pytest.raises(ValueError, match=rf"^tolerance spec: {name} is not a regular "
                                         r"expression \(missing \), unterminated subpattern"):
        _spec_file(tmp_path, text)


# --------------------------------------------------------------------------- tolerances
def test_a_tolerance_is_inclusive_at_its_bound():
    """``|ours - committed| <= atol + rtol * |committed|``: at the bound itself they agree."""
    assert T(atol=0.5).allows(2.5, 2.0) and T(atol=0.5).allows(1.5, 2.0)
    assert not T(atol=0.5).allows(2.5000001, 2.0)
    assert T(rtol=0.25).allows(5.0, 4.0) and T(rtol=0.25).allows(-5.0, -4.0)
    assert T(rtol=0.25, atol=0.5).allows(5.5, 4.0)
    assert not T(rtol=0.25, atol=0.5).allows(5.5000001, 4.0)
    assert T().allows(3.0, 3.0) and not T().allows(3.0, 3.0000001)


def test_exact_is_equality_whatever_the_bounds():
    assert T(exact=True).allows(1.0, 1.0) and not T(exact=True).allows(1.0 + 1e-15, 1.0)
    assert not T(rtol=1.0, atol=1.0, exact=True).allows(1.5, 1.0)
    assert T(exact=True).allows(math.nan, math.nan)
    assert not T(exact=True).allows(math.nan, 1.0) and not T(exact=True).allows(1.0, math.nan)


def test_the_text_of_a_tolerance():
    """As a difference prints it: ``exact`` or ``atol a + rtol r``."""
    assert str(T(exact=True)) == "exact"
    assert str(T(rtol=1e-5, atol=1e-4)) == "atol 0.0001 + rtol 1e-05"
    assert str(T(rtol=0.25)) == "atol 0 + rtol 0.25"


def _ordered_spec() -> verify.Spec:
    """A tolerance per level of the documented order, each telling which level gave it."""
    fspec = verify.FileSpec(rows=((re.compile("^row_"), T(atol=2.0)),),
                            columns={"col_mm": T(atol=1.0)},
                            units={"mm": T(atol=4.0), "deg": T(atol=4.5)})
    return verify.Spec(default=T(atol=6.0), units={"mm": T(atol=5.0), "deg": T(atol=5.5),
                                                   "n": T(atol=5.7)},
                       exact_columns=re.compile("^count$"), timing_files=(),
                       timing_columns=re.compile("(?!)"), timing_rows=re.compile("(?!)"),
                       files={"reports/t*.csv": fspec})


def test_the_tolerance_of_a_cell_is_the_first_that_applies():
    """file column, file row, counts (exact_columns), the file's units, the units, default."""
    spec = _ordered_spec()
    fspec = spec.file_spec("reports/t.csv")
    tol = spec.tolerance
    assert tol(fspec, "col_mm", "row_1", "deg") == T(atol=1.0)
    assert tol(fspec, "count", "row_1", "deg") == T(atol=2.0)
    assert tol(fspec, "count", "other", "deg") == T(exact=True)
    assert tol(fspec, "x_mm", "other", "deg") == T(atol=4.0)     # the name's unit first
    assert tol(fspec, "x", "other", "deg") == T(atol=4.5)        # else the row's unit
    assert tol(fspec, "x_n", "other", "deg") == T(atol=4.5)      # the file's units first
    assert tol(fspec, "x_n", "other", None) == T(atol=5.7)
    assert tol(fspec, "x", "other", "n") == T(atol=5.7)
    assert tol(fspec, "x", "other", None) == T(atol=6.0)
    assert tol(fspec, "x", "other", "furlong") == T(atol=6.0)
    none = verify.FileSpec()
    assert tol(none, "col_mm", "row_1", None) == T(atol=5.0)
    assert tol(none, "count", "row_1", None) == T(exact=True)


def test_the_first_matching_file_glob_gives_the_file_spec():
    first, second = verify.FileSpec(key=("a",)), verify.FileSpec(key=("b",))
    spec = verify.Spec(default=T(), units={}, exact_columns=re.compile("(?!)"),
                       timing_files=("reports/perf*",), timing_columns=re.compile("(?!)"),
                       timing_rows=re.compile("(?!)"), ignore=("reports/*.md", "figures/.*"),
                       compare_text=("reports/head*.md",),
                       files={"reports/x*.csv": first, "reports/*.csv": second})
    assert spec.file_spec("reports/x1.csv") is first
    assert spec.file_spec("reports/y.csv") is second
    assert spec.file_spec("figures/y.png") == verify.FileSpec()
    assert spec.is_timing_file("reports/performance.csv")
    assert not spec.is_timing_file("reports/x.csv")
    assert spec.is_ignored("reports/notes.md") and spec.is_ignored("figures/.hidden")
    assert not spec.is_ignored("reports/headline.md") and not spec.is_ignored("reports/a.csv")


# --------------------------------------------------------------------------- cells and rows
def test_only_an_empty_cell_is_missing():
    """tolerances.yaml: "NaN equals NaN only"; an empty cell is NaN, but the text "NA" or
    "None" in a table is text, compared exactly."""
    spec = verify.Spec(default=T(), units={}, exact_columns=re.compile("(?!)"),
                       timing_files=(), timing_columns=re.compile("(?!)"),
                       timing_rows=re.compile("(?!)"))
    committed = b"id,v,w\na,NA,\nb,None,x\n"
    assert verify.compare_file("reports/t.csv", committed, committed, spec).status == \
        verify.REPRODUCED
    res = verify.compare_file("reports/t.csv", b"id,v,w\na,,\nb,None,x\n", committed, spec)
    (d,) = res.differences
    assert (d.row, d.column, d.ours, d.committed, d.tolerance) == \
        ("a", "v", "(empty)", "NA", "exact (text)")
    res = verify.compare_file("reports/t.csv", b"id,v,w\na,NA,NA\nb,None,x\n", committed, spec)
    (d,) = res.differences
    assert (d.column, d.ours, d.committed) == ("w", "NA", "(empty)")


def test_cells_compare_as_numbers_when_both_are_numbers():
    tol = T(atol=0.5)
    assert verify._cell_difference(1, 1.25, tol) == ""
    assert verify._cell_difference(True, 1.0, T(exact=True)) == ""
    assert verify._cell_difference(False, 0, T(exact=True)) == ""
    assert verify._cell_difference(True, False, T(exact=True)) == "exact"
    assert verify._cell_difference(2, 1.25, tol) == "atol 0.5 + rtol 0"
    assert verify._cell_difference(None, math.nan, T(exact=True)) == ""
    assert verify._cell_difference("1.0", 1.0, tol) == ""       # text against a number: as text
    assert verify._cell_difference("1", 1.0, tol) == "exact (text)"
    assert verify._cell_difference("a", "a", tol) == ""
    assert verify._cell_difference("a", "b", tol) == "exact (text)"
    assert verify._text(None) == "(empty)" and verify._text(math.nan) == "(empty)"
    assert verify._text(1.5) == "1.5" and verify._text("x") == "x" and verify._text(True) == "True"


def test_rows_are_labelled_by_their_key_columns_joined_by_a_slash(spec):
    """A declared key (several columns: joined by '/') matches rows; a declared key one
    table lacks falls back to the first column or the row position."""
    committed = table(a=["x", "x"], b=[1, 2], v=[1.0, 2.0])
    ours = committed.assign(v=[1.0, 3.0])
    keyed = dataclasses.replace(spec, files={"reports/k.csv": verify.FileSpec(key=("a", "b"))})
    (d,) = diffs(ours, committed, keyed, "reports/k.csv")
    assert (d.row, d.column) == ("x/2", "v")
    assert diffs(ours.iloc[::-1].reset_index(drop=True), committed, keyed, "reports/k.csv") \
        == [verify.Difference("x/2", "v", "3.0", "2.0", str(spec.default))]
    got = diffs(ours.drop(columns="b"), committed.drop(columns="b"), keyed, "reports/k.csv")
    assert [(d.row, d.column) for d in got] == [("1", "v")]


def test_a_unique_text_first_column_is_the_key_a_numeric_or_repeated_one_is_not(
        spec):
    committed = table(case=["a", "b"], v=[1.0, 2.0])
    swapped = table(case=["b", "a"], v=[2.0, 1.0])
    assert diffs(swapped, committed, spec) == []            # matched by case
    numbers = table(k=[1.0, 2.0], v=[1.0, 2.0])
    rows = {d.row for d in diffs(numbers.iloc[::-1].reset_index(drop=True), numbers, spec)}
    assert rows == {"0", "1"}                              # by position
    repeated = table(case=["a", "a"], v=[1.0, 2.0])
    (d,) = diffs(repeated.assign(v=[1.0, 2.5]), repeated, spec)
    assert d.row == "1"                                    # by position, not a duplicate key
    ours_repeated = table(case=["a", "a"], v=[1.0, 2.0])
    got = diffs(ours_repeated, table(case=["a", "b"], v=[1.0, 2.0]), spec)
    assert {(d.row, d.column) for d in got} == {("1", "case")}


def test_duplicated_keys_are_named_with_their_row_counts():
    D = verify.Difference
    assert verify._duplicated_keys(["a", "b", "b", "b"], ["b", "a", "c", "c"]) == [
        D("b", "-", "3 rows", "1 row", "key must be unique"),
        D("c", "-", "0 rows", "2 rows", "key must be unique")]
    assert verify._duplicated_keys(["a", "b"], ["b", "a"]) == []


# --------------------------------------------------------------------------- trees
def test_a_folder_tree_lists_the_files_under_each_named_folder(tmp_path):
    for name in ("reports/b.csv", "reports/sub/a.csv", "figures/f.png", "other/x.csv"):
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_bytes(name.encode())
    (tmp_path / "reports" / "empty_dir").mkdir()
    tree = verify.DirTree(tmp_path, ["reports", "figures", "absent"])
    assert tree.names() == ["figures/f.png", "reports/b.csv", "reports/sub/a.csv"]
    assert tree.read("reports/sub/a.csv") == b"reports/sub/a.csv"
    assert verify.DirTree(tmp_path, ["figures"]).names() == ["figures/f.png"]
    assert verify.DirTree(tmp_path / "nowhere", ["reports"]).names() == []


# --------------------------------------------------------------------------- the report
#: The example output of `make verify` in the README ("Did my rebuild reproduce?").
README_EXAMPLE = """\
reproduced  reports/tracking.csv
timing      reports/performance_settle.csv  (timing file: not compared)
differs     reports/uniqueness.csv
    row releases_at_lowest, column value: ours 4908.0, committed 4918.0, tolerance exact
verify: 1 file(s) differ: reports/uniqueness.csv
"""


@pytest.mark.skipif(not (REPO / "README.md").is_file(), reason="no README (mutmut's copy)")
def test_the_readme_shows_this_example():
    text = (REPO / "README.md").read_text()
    section = text.split("## Did my rebuild reproduce?", 1)[1]
    assert section.split("```text\n", 1)[1].split("```", 1)[0] == README_EXAMPLE


def test_the_report_prints_the_readmes_example():
    results = [
        verify.FileResult("reports/tracking.csv", verify.REPRODUCED),
        verify.FileResult("reports/performance_settle.csv", verify.TIMING),
        verify.FileResult("reports/uniqueness.csv", verify.DIFFERS, (verify.Difference(
            "releases_at_lowest", "value", "4908.0", "4918.0", "exact"),))]
    assert verify.report(results) + "\n" == README_EXAMPLE


def test_the_report_notes_missing_new_and_sensitive_files():
    results = [verify.FileResult("reports/a.csv", verify.MISSING),
               verify.FileResult("reports/b.csv", verify.NEW),
               verify.FileResult("figures/c.png", verify.SENSITIVE)]
    lines = verify.report(results).splitlines()
    assert lines[0] == "missing     reports/a.csv  (committed, not in ours)"
    assert lines[1] == "new         reports/b.csv  (in ours, not committed)"
    assert lines[2].startswith("sensitive   figures/c.png  (pixels differ: drawn from a "
                               "simulated trajectory")
    assert lines[3] == "verify: 2 file(s) differ: reports/a.csv, reports/b.csv"
    assert verify.report([]) == "verify: all 0 compared files reproduced"


def test_the_report_shows_twenty_differences_per_file_by_default():
    many = tuple(verify.Difference(str(i), "v", "1", "2", "exact") for i in range(25))
    lines = verify.report([verify.FileResult("reports/a.csv", verify.DIFFERS, many)]).splitlines()
    assert lines[1] == "    row 0, column v: ours 1, committed 2, tolerance exact"
    assert lines[20] == "    row 19, column v: ours 1, committed 2, tolerance exact"
    assert lines[21] == "    ... and 5 more"
    assert len(lines) == 23


# --------------------------------------------------------------------------- command line
def test_refresh_from_the_command_line_says_how_many_files_it_wrote(tmp_path, capsys):
    ours = tmp_path / "ours"
    for name, data in (("reports/t.csv", b"a,b\n1,2\n"), ("figures/f.png", b"png"),
                       ("reports/performance_x.csv", b"t_s\n1\n"), ("other/o.csv", b"a\n1\n")):
        (ours / name).parent.mkdir(parents=True, exist_ok=True)
        (ours / name).write_bytes(data)
    dest = tmp_path / "refs"
    spec_path = _small_spec(tmp_path)
    status = verify.main(["--spec", spec_path, "--ours", str(ours), "--refresh", str(dest)])
    assert status == 0
    assert capsys.readouterr().out == f"verify: wrote 2 reference files to {dest}\n"
    assert (dest / "reports/t.csv").read_bytes() == b"a,b\n1,2\n"
    assert (dest / "figures/f.png").read_bytes() == b"png"
    assert not (dest / "other").exists()
    status = verify.main(["--spec", spec_path, "--ours", str(ours), "--refresh", str(dest),
                          "reports"])
    assert status == 0 and "wrote 1 reference files" in capsys.readouterr().out


class _FakeGit:
    """Stands for GitTree (no git run): records what the command line asked for."""

    made: list = []

    def __init__(self, repo, rev, dirs):
        self.args = (repo, rev, tuple(dirs))
        _FakeGit.made.append(self.args)

    def names(self):
        return ["reports/t.csv"]

    def read(self, name):
        return b"id,v\na,1\n"


def test_the_command_line_compares_reports_and_figures_at_the_named_revision(
        tmp_path, monkeypatch, capsys):
    """``make verify`` compares ``reports/`` and ``figures/`` of ``--ours`` with git ``HEAD``
    of the same repository, or ``--rev REV``, or the folders given."""
    (tmp_path / "reports").mkdir()
    (tmp_path / "reports/t.csv").write_bytes(b"id,v\na,1\n")
    monkeypatch.setattr(verify, "GitTree", _FakeGit)
    _FakeGit.made = []
    args = ["--spec", _small_spec(tmp_path), "--ours", str(tmp_path)]
    assert verify.main(args) == 0
    assert capsys.readouterr().out == ("reproduced  reports/t.csv\n"
                                       "verify: all 1 compared files reproduced\n")
    assert verify.main([*args, "--rev", "v1"]) == 0
    assert verify.main([*args, "--rev", "v1", "reports"]) == 0
    assert _FakeGit.made == [(tmp_path, "HEAD", ("reports", "figures")),
                             (tmp_path, "v1", ("reports", "figures")),
                             (tmp_path, "v1", ("reports",))]
    (tmp_path / "reports/t.csv").write_bytes(b"id,v\na,2\n")
    assert verify.main(args) == 1


def test_a_git_tree_reads_the_blobs_of_one_cat_file_batch(monkeypatch):
    """GitTree reads ``git ls-tree -r REV -- DIRS`` and the blobs' bytes from one
    ``git cat-file --batch`` (``<sha> blob <size>\\n<bytes>\\n`` per blob)."""
    blobs = {"figures/f.png": b"\x89PNG\n\x00 ends with a newline\n",
             "reports/a b.csv": b"x\n1\n", "reports/e.txt": b""}
    shas = {name: f"{i:040x}" for i, name in enumerate(blobs, start=1)}
    calls = []

    def git(self, *args, data=None):
        calls.append((args, data))
        if args[0] == "ls-tree":
            return "".join(f"100644 blob {shas[n]}\t{n}\n" for n in blobs).encode()
        out = b""
        for sha in data.decode().split():
            name = next(n for n, s in shas.items() if s == sha)
            out += f"{sha} blob {len(blobs[name])}\n".encode() + blobs[name] + b"\n"
        return out

    monkeypatch.setattr(verify.GitTree, "_git", git)
    tree = verify.GitTree(REPO, "v2", ["reports", "figures"])
    assert tree.names() == sorted(blobs)
    for name, data in blobs.items():
        assert tree.read(name) == data, name
    assert calls[0] == (("ls-tree", "-r", "v2", "--", "reports", "figures"), None)
    assert calls[1] == (("cat-file", "--batch"), "".join(s + "\n" for s in shas.values()).encode())
    assert len(calls) == 2  # read once


def test_a_failed_git_command_names_the_revision_and_the_command(monkeypatch):
    class Proc:
        returncode, stdout, stderr = 128, b"", b"fatal: not a valid object name v9\n"

    seen = {}

    def run(cmd, **kwargs):
        seen.update(cmd=cmd, **kwargs)
        return Proc()

    monkeypatch.setattr(verify.subprocess, "run", run)
    tree = verify.GitTree(REPO / "x", "v9", ["reports"])
    with pytest.raises(ValueError) as err:
        tree.names()
    assert str(err.value) == "--rev v9: git ls-tree -r failed: fatal: not a valid object name v9"
    assert seen["cmd"] == ["git", "-C", str(REPO / "x"), "ls-tree", "-r", "v9", "--", "reports"]
    assert seen["capture_output"] is True and seen["input"] is None


def test_tables_read_back_with_every_cell(tmp_path):
    frame = verify._read_csv(b"id,v,w\na,1.5,\nNA,None,x\n")
    assert list(frame.columns) == ["id", "v", "w"]
    assert frame["id"].tolist() == ["a", "NA"]
    assert math.isnan(frame.loc[0, "w"]) and frame.loc[1, "w"] == "x"
    assert isinstance(frame, pd.DataFrame)


def test_the_help_names_the_command_and_describes_every_option(capsys):
    """The module docstring: run as ``python -m cablefk.report.verify --spec SPEC ...``,
    ``--refresh DEST``; the help opens with the docstring's first paragraph and gives each
    option a description."""
    with pytest.raises(SystemExit) as done:
        verify.main(["--help"])
    assert done.value.code == 0
    text = capsys.readouterr().out
    usage, description = text.split("\n\n")[:2]
    assert usage.startswith("usage: python -m cablefk.report.verify [-h] --spec SPEC ")
    assert "[--refresh DEST]" in usage and "[dirs ...]" in usage
    assert " ".join(description.split()) == " ".join(verify.__doc__.split("\n\n")[0].split())
    lines = text.split("positional arguments:\n", 1)[1].splitlines() + [""]
    described = {}
    for i, line in enumerate(lines[:-1]):
        m = re.match(r"^  (dirs|-h, --help|--\w+)( [A-Z]+(?: \[[A-Z .]+\])?)?(.*)$", line)
        if m:  # the option's description: on its line, or the next when the option is long
            described[m.group(1)] = (m.group(2) or "").strip(), \
                m.group(3).strip() or lines[i + 1].strip()
    assert set(described) == {"dirs", "-h, --help", "--spec", "--ours", "--against", "--rev",
                              "--only", "--refresh"}
    for option, (_, help_text) in described.items():
        assert help_text and not re.match(r"^(--|-h|dirs)", help_text), option
    assert described["--refresh"][0] == "DEST"


def test_rows_after_a_missing_or_a_timing_row_are_still_compared(spec):
    """A committed row that ours lacks, or a timing row, is skipped, not the end of the
    table: the rows after it are compared."""
    committed = table(id=["a", "claim_optimisation_slow", "b", "c"], v=[1.0, 2.0, 3.0, 4.0])
    ours = table(id=["claim_optimisation_slow", "b", "c"], v=[9.0, 3.0, 5.0])
    got = diffs(ours, committed, spec, "reports/comparison.csv")
    assert sorted((d.row, d.column) for d in got) == [("a", "-"), ("c", "v")]


def test_a_declared_key_one_table_lacks_is_not_used(spec):
    """Declared key columns are used only if both tables have them: a rebuild that lost a
    key column is told so (and rows are matched otherwise), it does not crash."""
    keyed = dataclasses.replace(spec,
                                files={"reports/k.csv": verify.FileSpec(key=("case", "b"))})
    committed = table(case=["x", "y"], b=[1, 2], v=[1.0, 2.0])
    for ours, theirs, missing in ((committed.drop(columns="b"), committed, "absent"),
                                  (committed, committed.drop(columns="b"), "present")):
        got = diffs(ours, theirs, keyed, "reports/k.csv")
        assert [(d.row, d.column, d.ours) for d in got] == [("-", "b", missing)]


def test_a_text_file_with_undecodable_bytes_on_either_side_is_compared(spec):
    for ours, committed, side in ((b"ok \xff\n", b"ok\n", "ours"), (b"ok\n", b"ok \xff\n",
                                                                    "committed")):
        res = verify.compare_file("reports/x.txt", ours, committed, spec)
        (d,) = res.differences
        assert getattr(d, side) == "ok \ufffd" and res.status == verify.DIFFERS
