"""Writing tables and figures the way every rule does: atomically, CSV with a Markdown twin.

Atomic writes (to a temporary file in the same folder, then ``os.replace``) mean a job killed
half-way never leaves a partial file that a rerun would trust.
"""

from __future__ import annotations

import json
import os
import secrets
import textwrap
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pandas as pd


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
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = _create_beside(target)
    try:
        yield tmp
        os.replace(tmp, target)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def markdown_table(df: pd.DataFrame, floatfmt: str = ".4g") -> str:
    """A GitHub Markdown table of ``df`` (no index), numbers formatted with ``floatfmt``."""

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


def write_table(df: pd.DataFrame, csv_path: str | Path, title: str = "", notes: str = "",
                md_path: str | Path | None = None, floatfmt: str = ".4g") -> None:
    """Write ``df`` as CSV and its Markdown twin (same stem, ``.md``), both atomically.

    ``title`` becomes the Markdown heading and ``notes`` a paragraph under the table.
    """
    csv_path = Path(csv_path)
    md_path = Path(md_path) if md_path is not None else csv_path.with_suffix(".md")
    with atomic_path(csv_path) as tmp:
        df.to_csv(tmp, index=False, lineterminator="\n")
    parts = [f"# {title}\n" if title else "", markdown_table(df, floatfmt)]
    if notes:
        parts.append("\n" + textwrap.dedent(notes).strip() + "\n")
    write_text("\n".join(p for p in parts if p), md_path)


def write_text(text: str, path: str | Path) -> None:
    """Write text atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text)


def write_csv(df: pd.DataFrame, path: str | Path) -> None:
    """Write a table as CSV (no index, ``\\n`` line ends) atomically."""
    with atomic_path(path) as tmp:
        df.to_csv(tmp, index=False, lineterminator="\n")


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


def save_figure(fig: Any, path: str | Path, dpi: int = 150) -> None:
    """Save a matplotlib figure as PNG atomically, without a timestamp in its metadata."""
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=dpi, format="png", metadata={"Software": None})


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
        except BaseException:
            traceback.print_exc(file=fh)
            raise
        finally:
            sys.stderr = saved
