"""Render the assumptions log: each open question of the paper, our decision, its config key.

The decisions live in a YAML file (``workflow/data/assumptions.yaml``); this module fills in
the *current* value of each config key, so the log always says what the run actually used,
and refuses an entry whose key does not exist in the config (a stale log is an error).
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from typing import Any


def config_value(config: Mapping[str, Any], dotted: str) -> Any:
    """The value at a dotted key such as ``control.kp`` (list indices allowed: ``a.0``)."""
    node: Any = config
    for part in dotted.split("."):
        if isinstance(node, Mapping) and part in node:
            node = node[part]
        elif isinstance(node, Sequence) and not isinstance(node, str) and part.isdigit():
            node = node[int(part)]
        else:
            raise KeyError(f"assumptions: config key '{dotted}' does not exist (at '{part}')")
    return node


def _fmt(value: Any) -> str:
    text = json.dumps(value) if not isinstance(value, str) else value
    return text if len(text) <= 120 else text[:117] + "..."


def render(entries: Sequence[Mapping[str, Any]], config: Mapping[str, Any],
           intro: str = "") -> str:
    """Markdown for the assumptions log.

    Args:
        entries: each with ``id``, ``question``, ``decision``, ``reason``, optional
            ``keys`` (dotted config keys), ``paper`` (where in docs/PAPER.md), ``measured``
            (where its effect is measured).
        config: the run's config.
    """
    lines = ["# Assumptions and decisions", ""]
    if intro:
        lines += [intro.strip(), ""]
    lines += ["| id | paper | question |", "|---|---|---|"]
    lines += [f"| [{e['id']}](#{e['id']}) | {e.get('paper', '')} | "
              f"{e['question'].replace('|', chr(92) + '|')} |" for e in entries]
    for e in entries:
        keys = e.get("keys", []) or []
        lines += ["", f"## {e['id']}", "", f"**Paper:** {e.get('paper', '-')}. {e['question']}",
                  "", f"**Decision:** {e['decision']}", "", f"**Why:** {e['reason']}", ""]
        if keys:
            lines += ["**Config (value this run used):** "
                      + "; ".join(f"`{k}` = `{_fmt(config_value(config, k))}`" for k in keys), ""]
        lines += [f"**Effect measured in:** {e.get('measured', '-')}"]
    return "\n".join(lines) + "\n"
