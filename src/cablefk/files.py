"""Writing tables and figures the way every rule does: atomically, CSV with a Markdown twin.

Atomic writes (to a temporary file in the same folder, then ``os.replace``) mean a job killed
half-way never leaves a partial file that a rerun would trust.
"""

from __future__ import annotations

import contextlib
import errno
import json
import os
import secrets
import textwrap
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from cablefk import layout


def _create_beside(target: Path) -> Path:
    """Create a new empty file beside ``target`` with the mode the umask gives.

    ``tempfile.mkstemp`` makes its file mode 0600 whatever the umask, so an output moved into
    place from it would be unreadable by group and others on a shared file system; ``os.open``
    with 0666 lets the kernel apply the umask (0644 under umask 022), as a plain ``open`` does.
    """
    while True:
        tmp = target.parent / f".{target.name}.{secrets.token_hex(6)}{target.suffix}"
        try:
            os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
        except FileExistsError:  # another writer's temporary file: draw another name
            continue
        return tmp


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; move it into place only if the block succeeds.

    The file gets the mode a plain ``open`` would give it (0666 minus the umask).
    """
    target = Path(path)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = _create_beside(target)
    except OSError as exc:
        raise DiskError.of(exc, target) from None
    try:
        yield tmp
        os.replace(tmp, target)
    except OSError as exc:
        raise DiskError.of(exc, target) from None
    finally:
        with contextlib.suppress(OSError):
            if os.path.exists(tmp):
                os.remove(tmp)


class DiskError(OSError):
    """A file that cannot be written (read-only file system, no permission, full disk); the
    message names the path and the fix instead of a bare ``OSError`` traceback."""

    #: The fix per errno.
    FIXES = {errno.EROFS: "the file system is read-only: run in a writable checkout (or give "
                          "snakemake --directory on a writable disk)",
             errno.EACCES: "no permission to write there: fix the folder's permissions or run "
                           "elsewhere",
             errno.EPERM: "no permission to write there: fix the folder's permissions or run "
                          "elsewhere",
             errno.ENOSPC: "the disk is full: free some space and rerun",
             errno.EDQUOT: "the disk quota is exhausted: free some space and rerun"}

    @classmethod
    def of(cls, exc: OSError, path: Path) -> DiskError:
        """The error of ``exc`` raised while writing ``path``."""
        fix = cls.FIXES.get(exc.errno or 0, "check the disk and the path")
        return cls(exc.errno, f"cannot write {path}: {exc.strerror or exc}; {fix}")


#: Significant digits of every float a table is written with (CSV and Markdown). With 7 digits
#: a float-order difference of 1e-13 relative (another CPU) changes a written digit about once
#: in a million values, and the written value is still 200 times finer than the relative
#: tolerance ``make verify`` allows (1e-5, workflow/data/tolerances.yaml).
SIGNIFICANT_DIGITS = 7

#: Finest step written per unit, read off a column's name (:func:`column_unit`) or, in a long
#: table, the row's ``unit`` column. Values that are zero up to solver noise (the height gap
#: of two tied minima, 1e-11 mm; a tension error of 1e-6 N) are written as 0 instead of as
#: noise. Each step is 100 times finer than the unit's tolerance in
#: workflow/data/tolerances.yaml, except ``steps``: an iteration count (a mean of counts) is
#: written in whole steps. ``rel``: a ratio to a reference value (``mae_rel_paper``); ``-``:
#: a dimensionless residual; ``n``: newton.
UNIT_RESOLUTION: dict[str, float] = {
    "mm": 1e-6, "m": 1e-9, "um": 1e-3, "deg": 1e-6, "rad": 1e-8, "pct": 1e-6, "%": 1e-6,
    "n": 1e-5, "rel": 1e-7, "-": 1e-9, "steps": 1.0}


def column_unit(column: str, units: Iterable[str]) -> str | None:
    """The unit a column's name states: its last ``_``-separated word that is one of ``units``,
    never its first (``max_error_mm`` -> mm, ``tension_max_pct_of_weight`` -> pct,
    ``position_mae_rel_paper`` -> rel, ``n_taut`` -> None)."""
    known = {u.lower() for u in units}
    for word in reversed(str(column).lower().split("_")[1:]):
        if word in known:
            return word
    return None


def stable_float(value: float, resolution: float | None = None) -> float:
    """``value`` rounded to ``resolution`` (if given) and to :data:`SIGNIFICANT_DIGITS`.

    The result's shortest ``repr`` (what pandas writes) has at most that many digits, so the
    written text is the same wherever the last bits of ``value`` came out differently. -0.0
    becomes 0.0; NaN and infinities pass through.
    """
    if not np.isfinite(value):
        return float(value)
    if resolution:
        value = round(value / resolution) * resolution
    value = float(f"{value:.{SIGNIFICANT_DIGITS}g}")
    return value if value != 0 else 0.0


#: Per table (by file name), resolutions coarser than :data:`UNIT_RESOLUTION` for quantities
#: whose solver is noisier than the unit's step: each value is written at a step well above
#: the noise of the solver that produced it (so noise that differs between CPUs flips a written
#: digit rarely: with noise ``e`` and step ``r``, in about ``e / r`` of the values), and well
#: below the physical goal the table is judged against. A key is a column name, or a unit:
#: then it applies to the columns whose name states the unit, to the rows whose ``unit``
#: column states it, and to the rows whose key (the first column, ``id``) ends in it. The
#: tolerance ``make verify`` allows for such a quantity (workflow/data/tolerances.yaml,
#: ``files.<table>``) is at least two steps (tests/test_verify.py checks it): a noise-driven
#: flip at a rounding boundary moves the written value by one step. This is the ONE place the
#: resolution of a quantity is decided; reports/assumptions.md (entry
#: ``written_resolution``) gives the reasons.
TABLE_RESOLUTION: dict[str, dict[str, float]] = {
    # The eq. 5 multi-start reference (SLSQP, ftol 1e-12 on the height) differs between CPUs
    # by about 1e-5 mm in position and up to 1e-3 deg in angle (measured: an AMD EPYC against
    # an Intel Xeon). The exact answer's errors are that noise: written in 1 um and 0.01 deg steps
    # (the exact FK's own goal is 1 um). The learned estimate's errors (0.3 to 60 mm, 1 to 60
    # deg) carry the same noise: written in 10 um and 0.1 deg steps.
    "fk_exact.csv": {"mm": 1e-3, "deg": 1e-2,
                     "learned_position_mm_median": 1e-2, "learned_position_mm_p99": 1e-2,
                     "learned_position_mm_max": 1e-2, "learned_angle_deg_median": 1e-1,
                     "learned_angle_deg_p99": 1e-1, "learned_angle_deg_max": 1e-1},
    # The SOCP (cvxpy + Clarabel) is accurate to about 1e-6 m: its distance to the simulator's
    # rest position moved by 2.4 um at the maximum between CPUs, its tensions by 1e-5 N.
    # Written in 10 um (goal 50 um) and 1 mN (goal 1 % of the weight, 59 mN) steps, the
    # largest tension error in 0.01 % of the weight.
    "validation_equilibrium.csv": {"mm": 1e-2, "n": 1e-3,
                                   "tension_max_pct_of_weight": 1e-2},
    # The eq. 5 row: SLSQP against the simulator, errors at solver noise (1e-6 mm, 6e-5 deg,
    # moving by 0.5 % between CPUs, i.e. 5e-9 mm and 3e-7 deg); the learned rows' errors are
    # 0.05 to 10 mm / deg, and reports/comparison.csv divides them, so no coarser.
    "baselines.csv": {"mm": 1e-5, "deg": 1e-4, "rel": 1e-4},
    # Learned models against settled MuJoCo poses, whose settling noise between CPUs is about
    # 1e-6 deg (7th digit of a 6 deg error).
    "offmanifold.csv": {"mm": 1e-4, "deg": 1e-3},
    # Distances of simulated rest poses (settling noise 1e-7 mm) and height gaps of eq. 5
    # minima (SLSQP, 1e-8 mm): written in 1 um steps (minima are distinct above 0.1 mm, a
    # release is at a minimum within 0.5 mm). A gap below the height tolerance is a tie, 0.
    "uniqueness.csv": {"mm": 1e-3},
    # Certificate gaps are interior-point noise (1e-10 to 1e-9 m, the solver's tolerance):
    # written in 10 nm steps; a local minimum rests tens of um or more above the bound.
    "certificates.csv": {"um": 1e-2},
}


def _resolution(unit: Any, table: dict[str, float] | None = None) -> float | None:
    if not isinstance(unit, str):
        return None
    unit = unit.lower()
    if table and unit in table:
        return table[unit]
    return UNIT_RESOLUTION.get(unit)


def table_resolution(name: str | Path | None) -> dict[str, float]:
    """The :data:`TABLE_RESOLUTION` entry of a table file (by its name; empty if none)."""
    return dict(TABLE_RESOLUTION.get(Path(name).name, {})) if name else {}


def stable_frame(df: pd.DataFrame, table: str | Path | None = None) -> pd.DataFrame:
    """A copy of ``df`` with every float column rounded by :func:`stable_float` at its
    resolution: the column's own (``table``'s :data:`TABLE_RESOLUTION` entry), else the
    resolution of the unit its name states, else of the row's unit (``unit`` column, or for a
    table with an entry, the unit its row key ends in)."""
    special = table_resolution(table)
    out = df.copy()
    if "unit" in df.columns:
        units = df["unit"]
    elif special and len(df.columns) and not pd.api.types.is_numeric_dtype(df[df.columns[0]]):
        units = pd.Series([column_unit(str(k), UNIT_RESOLUTION) for k in df[df.columns[0]]],
                          index=df.index)
    else:
        units = pd.Series([None] * len(df), index=df.index)
    for col in df.columns:
        if not pd.api.types.is_float_dtype(df[col]):
            continue
        if col in special:
            out[col] = [stable_float(v, special[col]) for v in df[col]]
            continue
        named = _resolution(column_unit(col, UNIT_RESOLUTION), special)
        out[col] = [stable_float(v, named if named is not None else _resolution(u, special))
                    for v, u in zip(df[col], units, strict=True)]
    return out


def markdown_table(df: pd.DataFrame, floatfmt: str = ".4g",
                   table: str | Path | None = None) -> str:
    """A GitHub Markdown table of ``df`` (no index), numbers formatted with ``floatfmt``.

    Floats are first rounded as in the CSV (:func:`stable_frame`, ``table``: the CSV's name),
    so both twins show the same number.
    """
    df = stable_frame(df, table)

    def fmt(value: Any) -> str:
        if isinstance(value, float):
            if pd.isna(value):
                return ""
            if value.is_integer() and abs(value) < 1e15:
                return str(int(value))  # counts stay readable: 35000, not 3.5e+04
            return format(value, floatfmt)
        return str(value).replace("|", "\\|")

    header = "| " + " | ".join(str(c) for c in df.columns) + " |"
    rule = "|" + "|".join("---" for _ in df.columns) + "|"
    rows = ["| " + " | ".join(fmt(v) for v in row) + " |" for row in df.itertuples(index=False)]
    return "\n".join([header, rule, *rows]) + "\n"


class EmptyTable(ValueError):
    """A report table with no rows (or no columns): the rule fails instead of writing it."""


def write_table(df: pd.DataFrame, csv_path: str | Path, title: str = "", notes: str = "",
                md_path: str | Path | None = None, floatfmt: str = ".4g",
                why_empty: str = "") -> None:
    """Write ``df`` as CSV and its Markdown twin (same stem, ``.md``), both atomically.

    ``title`` becomes the Markdown heading and ``notes`` a paragraph under the table.

    Raises:
        EmptyTable: ``df`` has no rows or no columns (a 1-byte CSV, an empty report, exit 0
            before); the message names the file and ``why_empty``, the rule's own guess at
            the cause.
    """
    csv_path = Path(csv_path)
    if df.shape[0] == 0 or df.shape[1] == 0:
        raise EmptyTable(f"{csv_path}: the table has no {'rows' if df.shape[1] else 'columns'}"
                         f"; {why_empty or 'the inputs of its rule hold nothing to report'} "
                         "(nothing was written: fix the config or the inputs and rerun)")
    md_path = Path(md_path) if md_path is not None else csv_path.with_suffix(".md")
    write_csv(df, csv_path)
    parts = [f"# {title}\n" if title else "", markdown_table(df, floatfmt, csv_path.name)]
    if notes:
        parts.append("\n" + textwrap.dedent(notes).strip() + "\n")
    write_text("\n".join(p for p in parts if p), md_path)


def write_csv(df: pd.DataFrame, path: str | Path) -> None:
    """Write ``df`` as CSV (no index) atomically, floats at a stated precision
    (:func:`stable_frame`, with the resolutions :data:`TABLE_RESOLUTION` gives the file's
    name), so a rebuild elsewhere writes the same bytes."""
    with atomic_path(path) as tmp:
        stable_frame(df, Path(path).name).to_csv(tmp, index=False, lineterminator="\n")


def write_text(text: str, path: str | Path) -> None:
    """Write text atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text)


def write_parquet(df: pd.DataFrame, path: str | Path,
                  metadata: dict[str, str] | None = None) -> None:
    """Write a table as Parquet (no index) atomically.

    ``metadata``: extra key/value strings stored in the file's schema metadata (read back with
    :func:`parquet_metadata`), e.g. where the table came from.
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pa.Table.from_pandas(df, preserve_index=False)
    if metadata:
        extra = {k.encode(): v.encode() for k, v in metadata.items()}
        table = table.replace_schema_metadata({**(table.schema.metadata or {}), **extra})
    with atomic_path(path) as tmp:
        pq.write_table(table, tmp)


def parquet_metadata(path: str | Path) -> dict[str, str]:
    """The key/value strings of a Parquet file's schema metadata (without pandas' own)."""
    import pyarrow.parquet as pq

    raw = pq.read_schema(path).metadata or {}
    return {k.decode(): v.decode() for k, v in raw.items() if k != b"pandas"}


def write_json(obj: Any, path: str | Path) -> None:
    """Write JSON atomically, keys sorted and indented so files diff well and are byte-stable."""
    write_text(json.dumps(obj, indent=1, sort_keys=True) + "\n", path)


def _round_out(low: float, high: float) -> tuple[float, float]:
    """``(low, high)`` widened to multiples of a thousandth of the span's decade."""
    span = high - low
    if not (np.isfinite(span) and span > 0):
        return low, high
    step = 10.0 ** (np.floor(np.log10(span)) - 3)
    return float(np.floor(low / step) * step), float(np.ceil(high / step) * step)


def _round_grid(values: Any) -> Any:
    """``values`` rounded to 1e-9 of their largest magnitude (non-numbers unchanged)."""
    try:
        data = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        return values
    finite = np.abs(data[np.isfinite(data)])
    if not finite.size or finite.max() == 0:
        return values
    step = 10.0 ** (np.floor(np.log10(finite.max())) - 9)
    return np.round(data / step) * step


def _round_line(line: Any) -> None:
    if hasattr(line, "get_data_3d"):
        line.set_data_3d(*(_round_grid(v) for v in line.get_data_3d()))
    else:
        line.set_data(_round_grid(line.get_xdata()), _round_grid(line.get_ydata()))


def stable_drawing(fig) -> None:
    """Make ``fig`` draw the same pixels under noise-level data changes: 3-D axis limits
    rounded outward (by at most 0.1 % of their span), line vertices rounded.

    A 3-D axes projects everything from its autoscaled data limits, so floating-point noise
    in the data (1e-13 relative, another CPU) moves the whole projection; rounded limits are
    the same for noise-level changes.

    Every line's vertices are also rounded to 1e-9 of their magnitude: where a path holds
    still (the EE at rest at the end of a run), noise-level steps between its vertices
    otherwise turn the line's end cap and dash pattern at random.
    """
    for ax in fig.axes:
        for line in ax.get_lines():
            _round_line(line)
        if getattr(ax, "name", "") != "3d":
            continue
        for get, put in ((ax.get_xlim3d, ax.set_xlim3d), (ax.get_ylim3d, ax.set_ylim3d),
                         (ax.get_zlim3d, ax.set_zlim3d)):
            put(*_round_out(*get()))


def save_figure(fig: Any, path: str | Path, dpi: int = 150) -> None:
    """Save a matplotlib figure as PNG atomically, without a timestamp in its metadata, drawn
    so that noise-level changes of its data do not change its bytes (:func:`stable_drawing`)."""
    stable_drawing(fig)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=dpi, format="png", metadata={"Software": None})
    folder = os.environ.get(layout.ENV)
    if folder:  # the layout faults, for tests/test_figure_layout.py (cablefk.layout)
        fig.set_dpi(dpi)
        Path(folder).mkdir(parents=True, exist_ok=True)
        write_json({"figure": Path(path).name, "problems": layout.problems(fig)},
                   Path(folder) / f"{Path(path).stem}.json")


def progress_lines(items: Iterable[Any], total: int, label: str, every_s: float = 10.0,
                   stream: Any = None) -> Iterator[Any]:
    """``items`` passed through, with a line ``label: k/total (elapsed s)`` written to
    ``stream`` (stderr) at most every ``every_s`` seconds and after the last item: whole lines a
    log file shows as they come (a progress bar's carriage returns make one line of them)."""
    import sys
    import time

    out = sys.stderr if stream is None else stream
    start = last = time.perf_counter()
    done = 0
    for done, item in enumerate(items, 1):
        yield item
        now = time.perf_counter()
        if now - last >= every_s or done == total:
            print(f"{label}: {done}/{total} ({now - start:.0f} s)", file=out, flush=True)
            last = now


@contextmanager
def rule_log(sm: Any) -> Iterator[None]:
    """Send a rule script's stderr (warnings, progress bars, tracebacks) to its ``log:`` file.

    On a cluster the job's terminal is gone; the log keeps what the job said. A rule without a
    log directive runs unchanged.
    """
    import sys
    import traceback

    logs = list(getattr(sm, "log", []) or [])
    if not logs:
        yield
        return
    Path(logs[0]).parent.mkdir(parents=True, exist_ok=True)
    saved = sys.stderr
    with open(logs[0], "w") as fh:
        sys.stderr = fh
        try:
            yield
        except BaseException as exc:
            traceback.print_exc(file=fh)
            if isinstance(exc, ValueError | OSError):  # a fault the user can fix: say it
                print(f"Error: {' '.join(str(exc).split())} (log: {logs[0]})", file=saved)
            raise
        finally:
            sys.stderr = saved
