"""The README lists every figure and table the pipeline builds, and its commands exist."""

from __future__ import annotations

import re

from .conftest import REPO


def pipeline_targets() -> set[str]:
    """The figures/ and reports/ files the stages append to ALL_TARGETS."""
    targets: set[str] = set()
    for smk in (REPO / "workflow" / "rules").glob("*.smk"):
        for block in re.findall(r"ALL_TARGETS \+= \[(.*?)\]", smk.read_text(), re.DOTALL):
            targets.update(re.findall(r'"((?:figures|reports)/[^"]+)"', block))
    return targets


def test_readme_lists_every_figure_and_csv_table():
    readme = (REPO / "README.md").read_text()
    listed = {t for t in pipeline_targets() if not t.endswith((".md",))}
    missing = sorted(t for t in listed - {"reports/headline.md"} if f"`{t}`" not in readme)
    assert not missing, f"README does not list: {missing}"


def test_every_paper_figure_has_a_target():
    # Our own figures are named ext_* so that nobody takes them for the paper's.
    names = {t.split("/")[-1][:5] for t in pipeline_targets() if t.startswith("figures/fig")}
    assert names == {f"fig{k:02d}" for k in range(1, 17)}


def test_makefile_has_the_documented_commands():
    makefile = (REPO / "Makefile").read_text()
    for target in ("reproduce:", "test:", "lint:"):
        assert target in makefile
    assert "make test" in (REPO / ".ci" / "run").read_text()
