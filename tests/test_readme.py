"""The README's generated blocks match what the pipeline wrote; splicing is exact; its library
examples run."""

from __future__ import annotations

import re
import shutil

import numpy as np
import pytest

from cablefk import FKModel, Robot, settle_many
from cablefk.report import readme

from .conftest import REPO, load_repo_config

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


def library_examples() -> list[str]:
    """The python blocks of the README's section "The library", in order."""
    text = (REPO / "README.md").read_text()
    section = text.split("\n## The library\n", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.*?)```", section, flags=re.S)


def tiny_fk_model(robot, path) -> None:
    """A small FK model fitted to settled poses, saved where the README loads it from."""
    rng = np.random.default_rng(0)
    commanded = np.c_[rng.uniform(-0.04, 0.04, (120, 2)), rng.uniform(0.05, 0.11, 120),
                      np.zeros((120, 3))]
    rest = settle_many(robot, robot.ik(commanded), continuation=False)
    ok = rest.converged
    FKModel(3, "trilateration+lengths", robot).fit(robot.ik(commanded)[ok],
                                                   rest.pose[ok]).save(path)


# The README's examples end to end (~0.4 s): in make test.
@pytest.mark.extended
def test_the_library_examples_run(tmp_path, monkeypatch):
    blocks = library_examples()
    assert len(blocks) >= 2 and "from cablefk import" in blocks[0]
    shutil.copy(REPO / "config.yaml", tmp_path / "config.yaml")
    (tmp_path / "results").mkdir()
    tiny_fk_model(Robot.from_config(load_repo_config()["robot"]),
                  tmp_path / "results" / "fk_model.json")
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    for code in blocks:
        exec(compile(code, "README.md", "exec"), namespace)  # noqa: S102
    assert namespace["lengths"].shape == (4,) and namespace["J"].shape == (4, 6)
    assert np.allclose(namespace["rest"].pose[:3], namespace["eq5"].pose[:3], atol=1e-3)
    assert namespace["poses"].shape == (1000, 6)
    assert np.allclose(namespace["poses"][0], namespace["pose"])


#: A timing quoted in prose: microseconds, queries or samples per second, an "N x" speed-up.
TIMING = re.compile(r"\b\d[\d,.]*\s?(?:us|µs|ms)\b|queries/s|samples per second|"
                    r"\b\d[\d,.]*\s?x (?:less|faster|slower)")


def _prose(text: str) -> str:
    """The README without its generated blocks (those are checked against their reports)."""
    return re.sub(r"<!-- begin:(\w+) -->.*?<!-- end:\1 -->", "", text, flags=re.DOTALL)


def test_readme_prose_quotes_no_timing():
    """Timings follow the machine and live only in reports/performance_*.md: the prose points
    at those tables instead of quoting numbers that the next run changes."""
    found = TIMING.findall(_prose((REPO / "README.md").read_text()))
    assert not found, f"README prose quotes timings {found}: point at reports/performance_*.md"


def test_the_timing_pattern_catches_what_it_names():
    for text in ("about 1.5 us per sample", "~3,400x less than eq. 5", "1.1e5 queries/s",
                 "a million samples per second"):
        assert TIMING.search(text), text
    assert not TIMING.search("a 1e-12 m change moves the path after 20 s")
