"""The README lists every figure and table the pipeline builds, and its commands exist."""

from __future__ import annotations

import re

import yaml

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
    # Our own figures are named ext_*, so they cannot be taken for one of the paper's.
    names = {t.split("/")[-1][:5] for t in pipeline_targets() if t.startswith("figures/fig")}
    assert names == {f"fig{k:02d}" for k in range(1, 17)}


def test_makefile_has_the_documented_commands():
    makefile = (REPO / "Makefile").read_text()
    for target in ("reproduce:", "test:", "test-slurm:", "lint:"):
        assert target in makefile
    ci = (REPO / ".ci" / "run").read_text()
    assert "make test\n" in ci and "make test-slurm" in ci


def rules_and_localrules() -> tuple[set[str], set[str]]:
    text = "\n".join(p.read_text() for p in (REPO / "workflow" / "rules").glob("*.smk"))
    text += (REPO / "Snakefile").read_text()
    rules = set(re.findall(r"^rule (\w+):", text, re.MULTILINE))
    rules |= set(re.findall(r"^use rule \w+ as (\w+) with:", text, re.MULTILINE))
    local = {name.strip() for line in re.findall(r"^localrules:(.*)$", text, re.MULTILINE)
             for name in line.split(",")}
    return rules, local


def cluster_section() -> str:
    readme = (REPO / "README.md").read_text()
    return readme.split("## On a cluster\n", 1)[1].split("\n## ", 1)[0]


def test_readme_says_which_rules_go_to_the_queue():
    rules, local = rules_and_localrules()
    assert local <= rules
    section = cluster_section()
    queued_text = section.split("- **queued**", 1)[1].split("- **login node**", 1)[0]
    login_text = section.split("- **login node**", 1)[1].split("\n\n", 1)[0]
    listed_queued = set(re.findall(r"`(\w+)`", queued_text)) & rules
    listed_login = set(re.findall(r"`(\w+)`", login_text)) & rules
    assert listed_queued == rules - local - {"all"}
    assert listed_login == local | {"all"}


def test_readme_explains_every_setting_of_the_slurm_profile():
    profile = yaml.safe_load((REPO / "workflow/profiles/slurm/config.yaml").read_text())
    section = cluster_section()
    for key in set(profile) - {"executor", "default-resources"}:
        assert f"`{key}: {str(profile[key]).lower()}`" in section, key
    for resource in profile["default-resources"]:
        assert resource in section, resource
