"""The README's generated blocks match what the pipeline wrote; splicing is exact."""

from __future__ import annotations

import pytest

from cablefk.report import readme

from .conftest import REPO

BLOCKS = {"headline": "reports/headline.md"}


def test_splice_replaces_only_the_block():
    text = "a\n<!-- begin:t -->\nold\n<!-- end:t -->\nb\n"
    out = readme.splice(text, "t", "new")
    assert out == "a\n<!-- begin:t -->\nnew\n<!-- end:t -->\nb\n"
    assert readme.block(out, "t") == "new\n"
    with pytest.raises(KeyError, match="missing"):
        readme.splice(text, "missing", "x")


@pytest.mark.parametrize("name", sorted(BLOCKS))
def test_committed_readme_matches_committed_reports(name):
    source = REPO / BLOCKS[name]
    assert source.exists(), f"{BLOCKS[name]} is committed from the full run (make reproduce)"
    text = (REPO / "README.md").read_text()
    assert readme.block(text, name).strip() == source.read_text().strip()
