"""The assumptions log names real config keys and shows the values the run used."""

from __future__ import annotations

import pytest
import yaml

from cablefk.report import assumptions

from .conftest import REPO, load_repo_config


def test_every_logged_key_exists_in_the_config():
    doc = yaml.safe_load((REPO / "workflow" / "data" / "assumptions.yaml").read_text())
    text = assumptions.render(doc["entries"], load_repo_config(), intro=doc["intro"])
    for entry in doc["entries"]:
        assert f"## {entry['id']}" in text


def test_current_value_is_shown_and_stale_key_refused():
    entries = [{"id": "g", "question": "q", "decision": "d", "reason": "r",
                "keys": ["robot.gravity", "robot.anchors.0"]}]
    text = assumptions.render(entries, {"robot": {"gravity": 9.5, "anchors": [[1, 2, 3]]}})
    assert "`robot.gravity` = `9.5`" in text and "`robot.anchors.0` = `[1, 2, 3]`" in text
    with pytest.raises(KeyError, match="robot.mass"):
        assumptions.render([{**entries[0], "keys": ["robot.mass"]}], {"robot": {}})
