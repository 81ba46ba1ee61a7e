"""Mutation score per module from mutmut's result files (``mutants/**/*.py.meta``).

Run by ``make mutation`` after ``mutmut run``; prints a Markdown table. Score = killed /
(killed + survived + no tests + timeout-free suspicious); mutants not yet checked (a run
narrowed with ``MUTANTS``, or one stopped by its time budget) are counted apart.
Killed includes timeouts (a mutant that hangs the tests is caught) and type-check kills.
"""

from __future__ import annotations

import json
import sys
from collections import Counter
from pathlib import Path

KILLED = {1, 3, 36, 24, -24, 152, 255, 37}
SURVIVED = {0}
NO_TESTS = {33, 5}


def module_counts(meta: Path) -> Counter:
    """Counts of ``killed, survived, no_tests, unchecked, other`` of one mutated module."""
    codes = json.loads(meta.read_text()).get("exit_code_by_key", {}).values()
    out: Counter = Counter()
    for code in codes:
        key = ("unchecked" if code is None else "killed" if code in KILLED
               else "survived" if code in SURVIVED else "no_tests" if code in NO_TESTS
               else "other")
        out[key] += 1
    return out


def function_table(meta: Path) -> str:
    """Markdown table of one module's mutants per function (mutmut's ``x_<name>`` keys)."""
    codes = json.loads(meta.read_text()).get("exit_code_by_key", {})
    groups: dict[str, Counter] = {}
    for key, code in codes.items():
        name = key.rsplit(".", 1)[-1].split("__mutmut_")[0]
        name = name.removeprefix("x_").removeprefix("x\u01c1")
        kind = ("unchecked" if code is None else "killed" if code in KILLED
                else "survived" if code in SURVIVED else "no_tests" if code in NO_TESTS
                else "other")
        groups.setdefault(name.replace("\u01c1", "."), Counter())[kind] += 1
    lines = ["| function | killed | survived | no tests | unchecked |", "|---|---|---|---|---|"]
    lines += [f"| {n} | {c['killed']} | {c['survived']} | {c['no_tests']} | {c['unchecked']} |"
              for n, c in sorted(groups.items())]
    return "\n".join(lines) + "\n"


def table(root: Path) -> str:
    """Markdown table of every ``*.py.meta`` under ``root`` (mutmut's ``mutants`` folder)."""
    lines = ["| module | mutants | checked | killed | survived | no tests | score |",
             "|---|---|---|---|---|---|---|"]
    for meta in sorted(root.rglob("*.py.meta")):
        c = module_counts(meta)
        judged = c["killed"] + c["survived"] + c["no_tests"] + c["other"]
        score = f"{100 * c['killed'] / judged:.1f} %" if judged else "-"
        name = str(meta.relative_to(root)).removesuffix(".meta")
        lines.append(f"| {name} | {sum(c.values())} | {judged} | {c['killed']} | "
                     f"{c['survived']} | {c['no_tests']} | {score} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    # mutation_score.py [mutants] [path/to/module.py.meta: per-function table of that module]
    root = Path(sys.argv[1] if len(sys.argv) > 1 else "mutants")
    if len(sys.argv) > 2:
        sys.stdout.write(function_table(root / sys.argv[2]))
    else:
        sys.stdout.write(table(root))
