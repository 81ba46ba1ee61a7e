"""Every bad input of docs/bad_inputs.md is refused with a message naming its key, and the
table is current (rewrite it with ``python -m tests.bad_inputs``)."""

from __future__ import annotations

import pytest

from . import bad_inputs

CONFIG_CASES = bad_inputs.config_cases()
OTHER_CASES = bad_inputs.other_cases()
DOC_LINES = set(bad_inputs.DOC.read_text().splitlines())


@pytest.mark.parametrize("case", OTHER_CASES, ids=[c.case for c in OTHER_CASES])
def test_bad_input_is_refused_naming_its_key(case, tmp_path):
    assert case.key in case.run(tmp_path)  # the command-line cases also check: exit 2, one line


@pytest.mark.slow  # > 1 s
def test_the_table_of_bad_inputs_is_current(tmp_path):
    assert bad_inputs.DOC.read_text() == bad_inputs.render(tmp_path), (
        "docs/bad_inputs.md is out of date: run `.venv/bin/python -m tests.bad_inputs`")


@pytest.mark.parametrize("case", CONFIG_CASES, ids=[c["case"] for c in CONFIG_CASES])
def test_bad_config_gets_exactly_the_documented_message(case):
    """Each config case is refused naming its key, and its whole message is the row
    docs/bad_inputs.md shows (the fast, per-case form of the table test: a changed word of a
    check fails here, naming it). One validation a case serves both checks."""
    message = bad_inputs.config_message(case)
    assert case["key"] in message
    change = case.get("yaml", f"delete {case.get('delete')}").strip().replace("\n", " ")
    row = (f"| {bad_inputs._cell(case['case'])} | `{bad_inputs._cell(change)}` | "
           f"{bad_inputs._cell(message)} |")
    assert row in DOC_LINES, row

