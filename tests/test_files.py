"""Outputs are written atomically with the mode the umask gives, by every rule script."""

from __future__ import annotations

import os
import re
import stat

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402

from cablefk import files  # noqa: E402

from .conftest import REPO  # noqa: E402

SCRIPTS = sorted((REPO / "workflow" / "scripts").glob("*.py"))


@pytest.fixture
def umask_022():
    old = os.umask(0o022)
    yield
    os.umask(old)


def mode(path) -> int:
    return stat.S_IMODE(os.stat(path).st_mode)


def test_every_writer_gives_the_umask_mode(tmp_path, umask_022):
    df = pd.DataFrame({"a": [1.5, 2.0], "b": ["x", "y"]})
    files.write_table(df, tmp_path / "t.csv")
    files.write_csv(df, tmp_path / "c.csv")
    files.write_json({"a": 1}, tmp_path / "j.json")
    files.write_parquet(df, tmp_path / "p.parquet", metadata={"k": "v"})
    fig = plt.figure()
    files.save_figure(fig, tmp_path / "f.png")
    plt.close(fig)
    written = sorted(p.name for p in tmp_path.iterdir())
    assert written == ["c.csv", "f.png", "j.json", "p.parquet", "t.csv", "t.md"]
    assert {p.name: oct(mode(p)) for p in tmp_path.iterdir()} == {n: "0o644" for n in written}


def test_the_mode_follows_another_umask(tmp_path):
    old = os.umask(0o077)
    try:
        files.write_text("x", tmp_path / "private.txt")
    finally:
        os.umask(old)
    assert mode(tmp_path / "private.txt") == 0o600


def test_parquet_metadata_round_trips(tmp_path):
    files.write_parquet(pd.DataFrame({"a": [1]}), tmp_path / "p.parquet", metadata={"k": "v"})
    assert files.parquet_metadata(tmp_path / "p.parquet") == {"k": "v"}


def test_a_failed_write_leaves_no_file(tmp_path):
    with pytest.raises(RuntimeError), files.atomic_path(tmp_path / "out.txt") as tmp:
        tmp.write_text("half")
        raise RuntimeError("killed")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("script", SCRIPTS, ids=[s.name for s in SCRIPTS])
def test_every_script_logs_through_the_rule_logger(script):
    assert re.search(r"with (files\.)?rule_log\((sm|snakemake)\)", script.read_text())


#: Ways of writing a rule's output that bypass cablefk.files' atomic writers.
DIRECT = re.compile(r"\.to_(parquet|csv)\(\s*sm\.output|open\(\s*sm\.(output|log)|"
                    r"savefig\(\s*sm\.output|(?<!files)\.write_(text|bytes)\(")


@pytest.mark.parametrize("script", SCRIPTS, ids=[s.name for s in SCRIPTS])
def test_no_script_writes_an_output_directly(script):
    assert not DIRECT.findall(script.read_text())


def test_progress_lines_pass_items_and_write_whole_lines():
    import io

    out = io.StringIO()
    items = list(files.progress_lines(iter(range(5)), 5, "sets", every_s=0.0, stream=out))
    assert items == [0, 1, 2, 3, 4]
    lines = out.getvalue().splitlines()
    assert lines[-1].startswith("sets: 5/5 (") and "\r" not in out.getvalue()
    assert len(lines) == 5
    quiet = io.StringIO()
    list(files.progress_lines(range(3), 3, "sets", every_s=1e9, stream=quiet))
    assert quiet.getvalue().splitlines() == [quiet.getvalue().splitlines()[-1]]
    assert quiet.getvalue().startswith("sets: 3/3")
