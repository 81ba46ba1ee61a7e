"""Values in the assumptions log are written as JSON, so the committed log never drifts."""

from __future__ import annotations

from cablefk.report.assumptions import render

ENTRY = {"id": "e", "question": "q?", "decision": "d", "reason": "r"}


def test_bool_none_and_lists_are_rendered_as_json():
    config = {"a": {"flag": True, "off": False, "none": None, "list": [1.5, None, True],
                    "name": "clarabel"}}
    keys = ["a.flag", "a.off", "a.none", "a.list", "a.name"]
    text = render([{**ENTRY, "keys": keys}], config)
    assert ("**Config (value this run used):** `a.flag` = `true`; `a.off` = `false`; "
            "`a.none` = `null`; `a.list` = `[1.5, null, true]`; `a.name` = `clarabel`") in text


def test_long_values_are_cut_at_120_characters():
    text = render([{**ENTRY, "keys": ["v"]}], {"v": list(range(100))})
    value = text.split("`v` = `")[1].split("`")[0]
    assert len(value) == 120 and value.endswith("...")
    short = render([{**ENTRY, "keys": ["v"]}], {"v": "x" * 120})
    assert "`v` = `" + "x" * 120 + "`" in short


def test_entry_layout():
    text = render([{**ENTRY, "question": "a | b", "paper": "sec. 2"}], {}, intro="Intro.\n")
    assert text.startswith("# Assumptions and decisions\n\nIntro.\n\n| id | paper | question |")
    assert "| [e](#e) | sec. 2 | a \\| b |" in text
    assert "## e\n\n**Paper:** sec. 2. a | b\n\n**Decision:** d\n\n**Why:** r\n" in text
    assert text.endswith("**Effect measured in:** -\n")
