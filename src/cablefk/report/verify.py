"""Did a rebuild reproduce the committed outputs? Compare two trees of outputs within tolerances.

*Ours* is a directory (the working tree after ``make reproduce``, or a smoke run); *committed*
is a git revision of the repository (read with ``git ls-tree`` / ``git cat-file``, nothing is
checked out) or another directory. Tables (CSV) are compared cell by cell within the
tolerances of one spec file (see :func:`load_spec`; the pipeline's is
``workflow/data/tolerances.yaml``), other files by content (figures by their sha256 digest).
Timing files, columns and rows are listed by name in the spec and never compared. Nothing is
recomputed: a comparison of the paper-scale outputs takes a few seconds.

Run as ``python -m cablefk.report.verify --spec SPEC [--against DIR | --rev REV] [DIRS]``;
``--refresh DEST`` copies the compared files instead (to make reference outputs).
"""

from __future__ import annotations

import argparse
import dataclasses
import fnmatch
import hashlib
import io
import math
import re
import subprocess
import sys
from collections import Counter
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Protocol

import pandas as pd
import yaml

from cablefk.files import column_unit

REPRODUCED, DIFFERS, TIMING, MISSING, NEW = "reproduced", "differs", "timing", "missing", "new"
#: A figure drawn from a simulated trajectory whose pixels differ: a known limit, not a failure
#: (the trajectory amplifies noise; its table, compared within tolerance, is the check).
SENSITIVE = "sensitive"


# --------------------------------------------------------------------------- tolerances
@dataclasses.dataclass(frozen=True)
class Tolerance:
    """``|ours - committed| <= atol + rtol * |committed|``, or equality when ``exact``."""

    rtol: float = 0.0
    atol: float = 0.0
    exact: bool = False

    @classmethod
    def parse(cls, value: Any, where: str) -> Tolerance:
        """``exact`` or ``{rtol: r, atol: a}`` (either may be left out: 0)."""
        if value == "exact":
            return cls(exact=True)
        if not isinstance(value, Mapping) or set(value) - {"rtol", "atol"}:
            raise ValueError(f"{where}: expected 'exact' or {{rtol: r, atol: a}}, got {value!r}")
        tol = cls(rtol=float(value.get("rtol", 0.0)), atol=float(value.get("atol", 0.0)))
        if tol.rtol < 0 or tol.atol < 0:
            raise ValueError(f"{where}: rtol and atol must be >= 0")
        return tol

    def allows(self, ours: float, committed: float) -> bool:
        """Whether two finite-or-NaN numbers agree (NaN agrees only with NaN)."""
        if math.isnan(ours) or math.isnan(committed):
            return math.isnan(ours) and math.isnan(committed)
        if self.exact:
            return ours == committed
        return abs(ours - committed) <= self.atol + self.rtol * abs(committed)

    def __str__(self) -> str:
        if self.exact:
            return "exact"
        return f"atol {self.atol:g} + rtol {self.rtol:g}"


@dataclasses.dataclass(frozen=True)
class FileSpec:
    """What one table needs beyond the defaults: row keys, per-row, per-column and per-unit
    tolerances (``units``: for a table written at a coarser resolution than the unit's default,
    cablefk.files.TABLE_RESOLUTION)."""

    key: tuple[str, ...] = ()
    rows: tuple[tuple[re.Pattern[str], Tolerance], ...] = ()
    columns: Mapping[str, Tolerance] = dataclasses.field(default_factory=dict)
    units: Mapping[str, Tolerance] = dataclasses.field(default_factory=dict)


@dataclasses.dataclass(frozen=True)
class Spec:
    """The tolerance spec: see the pipeline's ``workflow/data/tolerances.yaml``."""

    default: Tolerance
    units: Mapping[str, Tolerance]
    exact_columns: re.Pattern[str]
    timing_files: tuple[str, ...]
    timing_columns: re.Pattern[str]
    timing_rows: re.Pattern[str]
    ignore: tuple[str, ...] = ()
    compare_text: tuple[str, ...] = ()
    files: Mapping[str, FileSpec] = dataclasses.field(default_factory=dict)
    #: figure -> the table that checks it (a figure of a simulated trajectory, see SENSITIVE)
    sensitive: Mapping[str, str] = dataclasses.field(default_factory=dict)

    def is_timing_file(self, name: str) -> bool:
        return any(fnmatch.fnmatch(name, pat) for pat in self.timing_files)

    def is_ignored(self, name: str) -> bool:
        if any(fnmatch.fnmatch(name, pat) for pat in self.compare_text):
            return False
        return any(fnmatch.fnmatch(name, pat) for pat in self.ignore)

    def file_spec(self, name: str) -> FileSpec:
        for pattern, spec in self.files.items():
            if fnmatch.fnmatch(name, pattern):
                return spec
        return FileSpec()

    def tolerance(self, fspec: FileSpec, column: str, row_key: str, unit: str | None) -> Tolerance:
        """The tolerance of one cell (first match: file column, file row, counts, the file's
        unit, unit). Of the units, the one the column's name states (``error_mm``) comes
        before the row's ``unit`` column, which may describe another column."""
        if column in fspec.columns:
            return fspec.columns[column]
        for pattern, tol in fspec.rows:
            if pattern.search(row_key):
                return tol
        if self.exact_columns.search(column):
            return Tolerance(exact=True)
        candidates = (column_unit(column, self.units), unit)
        for table in (fspec.units, self.units):
            for candidate in candidates:
                if candidate is not None and candidate in table:
                    return table[candidate]
        return self.default


def _regex(doc: Mapping[str, Any], key: str, default: str = "(?!)") -> re.Pattern[str]:
    try:
        return re.compile(str(doc.get(key, default)))
    except re.error as err:
        raise ValueError(f"tolerance spec: {key} is not a regular expression ({err})") from err


def load_spec(path: str | Path) -> Spec:
    """Read a tolerance spec (YAML); a bad entry raises ValueError naming its key."""
    with open(path) as fh:
        doc = yaml.safe_load(fh) or {}
    if "default" not in doc:
        raise ValueError(f"{path}: needs a 'default' tolerance, e.g. default: {{rtol: 1.0e-5}}")
    timing = doc.get("timing") or {}
    files = {}
    for name, entry in (doc.get("files") or {}).items():
        entry = entry or {}
        key = entry.get("key", [])
        files[name] = FileSpec(
            key=tuple([key] if isinstance(key, str) else key),
            rows=tuple((re.compile(pat), Tolerance.parse(tol, f"files.{name}.rows.{pat}"))
                       for pat, tol in (entry.get("rows") or {}).items()),
            columns={col: Tolerance.parse(tol, f"files.{name}.columns.{col}")
                     for col, tol in (entry.get("columns") or {}).items()},
            units={u: Tolerance.parse(tol, f"files.{name}.units.{u}")
                   for u, tol in (entry.get("units") or {}).items()})
    return Spec(
        default=Tolerance.parse(doc["default"], "default"),
        units={u: Tolerance.parse(t, f"units.{u}") for u, t in (doc.get("units") or {}).items()},
        exact_columns=_regex(doc, "exact_columns"),
        timing_files=tuple(timing.get("files", [])),
        timing_columns=_regex(timing, "columns"),
        timing_rows=_regex(timing, "rows"),
        ignore=tuple(doc.get("ignore", [])),
        compare_text=tuple(doc.get("compare_text", [])),
        sensitive={str(k): str(v) for k, v in (doc.get("sensitive") or {}).items()},
        files=files)


# --------------------------------------------------------------------------- comparing
@dataclasses.dataclass(frozen=True)
class Difference:
    """One disagreement: where (row, column), both values as text, and the tolerance."""

    row: str
    column: str
    ours: str
    committed: str
    tolerance: str

    def __str__(self) -> str:
        return (f"row {self.row}, column {self.column}: ours {self.ours}, "
                f"committed {self.committed}, tolerance {self.tolerance}")


@dataclasses.dataclass(frozen=True)
class FileResult:
    """The verdict on one file: a status and, when it differs, every difference found."""

    name: str
    status: str
    differences: tuple[Difference, ...] = ()

    @property
    def failed(self) -> bool:
        return self.status in (DIFFERS, MISSING, NEW)


def _number(value: Any) -> float | None:
    """A cell as a float, or None when it is text (NaN for an empty cell)."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return math.nan
    if isinstance(value, bool):
        return float(value)
    if isinstance(value, (int, float)):
        return float(value)
    return None


def _text(value: Any) -> str:
    number = _number(value)
    return "(empty)" if number is not None and math.isnan(number) else str(value)


def _keys(frame: pd.DataFrame, key: Sequence[str]) -> list[str]:
    """One label per row: the key columns joined by '/', or the row position."""
    if key:
        return ["/".join(str(v) for v in row) for row in frame[list(key)].itertuples(index=False)]
    return [str(i) for i in range(len(frame))]


def _pick_key(committed: pd.DataFrame, ours: pd.DataFrame, declared: Sequence[str]) -> list[str]:
    """Declared key columns if both tables have them; else a unique text first column."""
    if declared and all(c in committed.columns and c in ours.columns for c in declared):
        return list(declared)
    if len(committed.columns) and committed.columns[0] in ours.columns:
        first = committed.columns[0]
        if not pd.api.types.is_numeric_dtype(committed[first]) and committed[first].is_unique \
                and ours[first].is_unique:
            return [first]
    return []


def compare_tables(ours: pd.DataFrame, committed: pd.DataFrame, name: str,
                   spec: Spec) -> list[Difference]:
    """Every difference between two tables beyond the spec's tolerances (timings dropped)."""
    fspec = spec.file_spec(name)
    drop = [c for c in committed.columns.union(ours.columns, sort=False)
            if spec.timing_columns.search(str(c))]
    ours = ours.drop(columns=[c for c in drop if c in ours.columns])
    committed = committed.drop(columns=[c for c in drop if c in committed.columns])
    out = [Difference("-", str(c), "absent", "present", "column must exist")
           for c in committed.columns if c not in ours.columns]
    out += [Difference("-", str(c), "present", "absent", "no extra columns")
            for c in ours.columns if c not in committed.columns]
    key = _pick_key(committed, ours, fspec.key)
    ours_keys, committed_keys = _keys(ours, key), _keys(committed, key)
    out += _duplicated_keys(ours_keys, committed_keys)
    ours_rows = dict(zip(ours_keys, ours.to_dict("records"), strict=True))
    committed_rows = dict(zip(committed_keys, committed.to_dict("records"), strict=True))
    for label in committed_rows.keys() - ours_rows.keys():
        if not spec.timing_rows.search(label):
            out.append(Difference(label, "-", "absent", "present", "row must exist"))
    for label in ours_rows.keys() - committed_rows.keys():
        if not spec.timing_rows.search(label):
            out.append(Difference(label, "-", "present", "absent", "no extra rows"))
    shared = [c for c in committed.columns if c in ours.columns]
    for label, crow in committed_rows.items():
        if label not in ours_rows or spec.timing_rows.search(label):
            continue
        orow = ours_rows[label]
        unit = crow.get("unit") if isinstance(crow.get("unit"), str) else None
        for col in shared:
            tol = spec.tolerance(fspec, str(col), label, unit)
            diff = _cell_difference(orow[col], crow[col], tol)
            if diff:
                out.append(Difference(label, str(col), _text(orow[col]), _text(crow[col]), diff))
    return out


def _duplicated_keys(ours: Sequence[str], committed: Sequence[str]) -> list[Difference]:
    """A key shared by several rows of either table: rows are matched by key, so a duplicate
    would otherwise hide all but one of its rows (a row duplicated by a rebuild, or a committed
    row that a rebuild lost among duplicates)."""
    mine, theirs = Counter(ours), Counter(committed)

    def rows(n: int) -> str:
        return f"{n} row" if n == 1 else f"{n} rows"

    return [Difference(label, "-", rows(mine[label]), rows(theirs[label]), "key must be unique")
            for label in sorted(mine.keys() | theirs.keys())
            if mine[label] > 1 or theirs[label] > 1]


def _cell_difference(ours: Any, committed: Any, tol: Tolerance) -> str:
    """The tolerance as text when two cells disagree, else ''."""
    a, b = _number(ours), _number(committed)
    if a is not None and b is not None:
        return "" if tol.allows(a, b) else str(tol)
    return "" if str(ours) == str(committed) else "exact (text)"


def _read_csv(data: bytes) -> pd.DataFrame:
    # keep_default_na=False + na_values=[""] : only an empty cell is missing (not "NA", "None").
    return pd.read_csv(io.BytesIO(data), keep_default_na=False, na_values=[""])


def compare_file(name: str, ours: bytes, committed: bytes, spec: Spec) -> FileResult:
    """Compare one file present in both trees."""
    if spec.is_timing_file(name):
        return FileResult(name, TIMING)
    if name.endswith(".csv"):
        try:
            diffs = compare_tables(_read_csv(ours), _read_csv(committed), name, spec)
        except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as err:
            diffs = [Difference("-", "-", f"unreadable ({err})", "a table", "a CSV table")]
    elif ours == committed:
        diffs = []
    elif name.endswith((".md", ".txt", ".json", ".yaml")):
        diffs = _text_differences(ours.decode(errors="replace"), committed.decode(errors="replace"))
    else:
        diffs = [Difference("-", "sha256", _digest(ours), _digest(committed), "exact")]
        if name in spec.sensitive:
            return FileResult(name, SENSITIVE, tuple(diffs))
    return FileResult(name, DIFFERS if diffs else REPRODUCED, tuple(diffs))


def _digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()[:16]


def _text_differences(ours: str, committed: str) -> list[Difference]:
    a, b = ours.splitlines(), committed.splitlines()
    out = [Difference(f"line {i + 1}", "-", x, y, "exact")
           for i, (x, y) in enumerate(zip(a, b, strict=False)) if x != y]
    if len(a) != len(b):
        out.append(Difference("-", "lines", str(len(a)), str(len(b)), "exact"))
    return out


# --------------------------------------------------------------------------- trees of files
class Tree(Protocol):
    """A set of output files: relative names and their bytes."""

    def names(self) -> list[str]: ...

    def read(self, name: str) -> bytes: ...


@dataclasses.dataclass
class DirTree:
    """Files under ``root/<dir>`` for each of ``dirs`` (names relative to ``root``)."""

    root: Path
    dirs: Sequence[str]

    def names(self) -> list[str]:
        found = []
        for d in self.dirs:
            base = self.root / d
            if base.is_dir():
                found += [p.relative_to(self.root).as_posix() for p in base.rglob("*")
                          if p.is_file()]
        return sorted(found)

    def read(self, name: str) -> bytes:
        return (self.root / name).read_bytes()


@dataclasses.dataclass
class GitTree:
    """Files under ``dirs`` at revision ``rev`` of the git repository at ``repo``."""

    repo: Path
    rev: str
    dirs: Sequence[str]

    def __post_init__(self) -> None:
        self._blobs: dict[str, bytes] | None = None

    def _git(self, *args: str, data: bytes | None = None) -> bytes:
        proc = subprocess.run(["git", "-C", str(self.repo), *args], input=data,
                              capture_output=True, check=False)
        if proc.returncode != 0:
            raise ValueError(f"--rev {self.rev}: git {' '.join(args[:2])} failed: "
                             f"{proc.stderr.decode().strip()}")
        return proc.stdout

    def _load(self) -> dict[str, bytes]:
        """Every blob under ``dirs`` in one ``git cat-file --batch`` (fast, nothing checked out)."""
        if self._blobs is None:
            listing = self._git("ls-tree", "-r", self.rev, "--", *self.dirs).decode()
            entries = [ln.split("\t", 1) for ln in listing.splitlines() if ln]
            shas = [meta.split()[2] for meta, _ in entries]
            raw = self._git("cat-file", "--batch", data="".join(s + "\n" for s in shas).encode())
            blobs, pos = {}, 0
            for (_, path), _sha in zip(entries, shas, strict=True):
                header_end = raw.index(b"\n", pos)
                size = int(raw[pos:header_end].split()[2])
                blobs[path] = raw[header_end + 1:header_end + 1 + size]
                pos = header_end + 1 + size + 1  # the blob is followed by a newline
            self._blobs = blobs
        return self._blobs

    def names(self) -> list[str]:
        return sorted(self._load())

    def read(self, name: str) -> bytes:
        return self._load()[name]


def compare_trees(ours: Tree, committed: Tree, spec: Spec,
                  only: Sequence[str] | None = None) -> list[FileResult]:
    """One result per file of either tree (``only``: just these names), sorted by name.

    A file only in ``committed`` is ``missing``, one only in ``ours`` is ``new`` (a renamed
    file is both); timing files are ``timing`` and never read.
    """
    mine, theirs = set(ours.names()), set(committed.names())
    names = sorted(mine | theirs) if only is None else sorted(set(only))
    results = []
    for name in names:
        if spec.is_ignored(name):
            continue
        if spec.is_timing_file(name):
            results.append(FileResult(name, TIMING))
        elif name not in mine:
            results.append(FileResult(name, MISSING))
        elif name not in theirs:
            results.append(FileResult(name, NEW))
        else:
            results.append(compare_file(name, ours.read(name), committed.read(name), spec))
    return results


def refresh(ours: Tree, dest: Path, spec: Spec) -> list[str]:
    """Copy every file of ``ours`` that a comparison reads (not timing, not ignored) to
    ``dest`` (same relative names), after removing what ``dest`` held; returns the names.

    This is how reference outputs (the smoke references of ``make test``) are refreshed.
    Timing columns are left out of the copied tables, so a refresh does not rewrite a
    reference only because a timing moved.
    """
    names = [n for n in ours.names() if not spec.is_ignored(n) and not spec.is_timing_file(n)]
    if dest.exists():
        for old in sorted(dest.rglob("*"), reverse=True):
            if old.is_file():
                old.unlink()
    for name in names:
        target = dest / name
        target.parent.mkdir(parents=True, exist_ok=True)
        data = ours.read(name)
        if name.endswith(".csv"):
            frame = _read_csv(data)
            frame = frame.drop(columns=[c for c in frame.columns
                                        if spec.timing_columns.search(str(c))])
            data = frame.to_csv(index=False, lineterminator="\n").encode()
        target.write_bytes(data)
    return names


def report(results: Sequence[FileResult], max_lines: int = 20) -> str:
    """Per file one status line, each difference indented under its file (at most ``max_lines``
    per file), and a last line that names every file that failed."""
    lines = []
    notes = {TIMING: "  (timing file: not compared)", MISSING: "  (committed, not in ours)",
             NEW: "  (in ours, not committed)"}
    for res in results:
        note = notes.get(res.status, "")
        if res.status == SENSITIVE:
            note = ("  (pixels differ: drawn from a simulated trajectory, which amplifies noise; "
                    "known limit, checked by its table)")
        lines.append(f"{res.status:<10}  {res.name}{note}")
        lines += [f"    {d}" for d in res.differences[:max_lines]]
        if len(res.differences) > max_lines:
            lines.append(f"    ... and {len(res.differences) - max_lines} more")
    failed = [r.name for r in results if r.failed]
    compared = sum(r.status in (REPRODUCED, DIFFERS, SENSITIVE) for r in results)
    lines.append(f"verify: {len(failed)} file(s) differ: {', '.join(failed)}" if failed else
                 f"verify: all {compared} compared files reproduced")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """The ``make verify`` command line; returns the exit status (1 if any file differs)."""
    parser = argparse.ArgumentParser(prog="python -m cablefk.report.verify",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("dirs", nargs="*", default=["reports", "figures"],
                        help="output folders to compare (relative to --ours)")
    parser.add_argument("--spec", required=True, help="tolerance spec (YAML)")
    parser.add_argument("--ours", default=".", help="folder holding the rebuilt outputs")
    parser.add_argument("--against", help="folder of reference outputs (instead of --rev)")
    parser.add_argument("--rev", default="HEAD", help="git revision of the committed outputs")
    parser.add_argument("--only", nargs="+", help="compare just these files (a partial rebuild)")
    parser.add_argument("--refresh", metavar="DEST",
                        help="instead of comparing, copy the compared files of --ours to DEST")
    args = parser.parse_args(argv)
    spec = load_spec(args.spec)
    ours = DirTree(Path(args.ours), args.dirs)
    if args.refresh:
        names = refresh(ours, Path(args.refresh), spec)
        print(f"verify: wrote {len(names)} reference files to {args.refresh}")
        return 0
    committed: Tree = (DirTree(Path(args.against), args.dirs) if args.against
                       else GitTree(Path(args.ours), args.rev, args.dirs))
    results = compare_trees(ours, committed, spec, args.only)
    print(report(results))
    return 1 if any(r.failed for r in results) else 0


if __name__ == "__main__":
    sys.exit(main())
