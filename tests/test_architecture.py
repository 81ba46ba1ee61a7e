"""The package's shape: stages import only the stages above them, no cycles, no shadowed names."""

from __future__ import annotations

import ast
import sys
from pathlib import Path

import pytest

from .conftest import REPO

PACKAGE = REPO / "src" / "cablefk"
#: Stages in data-flow order; a module may import its own stage and the ones before it.
STAGES = ["layout", "files", "streams", "extensions", "determinism", "model", "physics", "data",
          "learn", "control", "checks", "report", "cli"]


def module_name(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imports_of(path: Path) -> set[str]:
    """cablefk modules imported by ``path`` at any level (type-checking blocks included)."""
    tree = ast.parse(path.read_text())
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("cablefk")}
        elif isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("cablefk"):
            found.add(node.module)
            found |= {f"{node.module}.{a.name}" for a in node.names}
    # The top-level package only re-exports lazily; importing it ties no stage to another.
    return {m for m in found if m in MODULES} - {module_name(path), "cablefk"}


def stage_of(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "cablefk"


# The package's files, listed once (collection runs in every test worker).
FILES = sorted(PACKAGE.rglob("*.py"))
MODULES = frozenset(module_name(p) for p in FILES)
GRAPH = {module_name(p): imports_of(p) for p in FILES}


def test_there_is_a_package_to_check():
    assert len(GRAPH) > 20 and "cablefk.learn.fk" in GRAPH


def test_no_import_cycles():
    state: dict[str, int] = {}

    def visit(node: str, stack: list[str]) -> None:
        state[node] = 1
        for nxt in sorted(GRAPH.get(node, ())):
            if state.get(nxt) == 1:
                cycle = stack[stack.index(nxt):] + [nxt] if nxt in stack else [node, nxt]
                pytest.fail("import cycle: " + " -> ".join(cycle))
            if nxt not in state:
                visit(nxt, stack + [nxt])
        state[node] = 2

    for node in GRAPH:
        if node not in state:
            visit(node, [node])


@pytest.mark.parametrize("module", sorted(m for m in GRAPH if stage_of(m) in STAGES))
def test_stages_import_only_stages_above(module):
    rank = STAGES.index(stage_of(module))
    for dep in GRAPH[module]:
        dep_stage = stage_of(dep)
        assert dep_stage in STAGES and STAGES.index(dep_stage) <= rank, (
            f"{module} (stage {stage_of(module)}) imports {dep} (stage {dep_stage}), "
            "a later stage")


def test_no_module_shadows_the_standard_library():
    clashes = [m for m in GRAPH if m.split(".")[-1] in sys.stdlib_module_names]
    assert clashes == []
