"""Loading and validating ``config.yaml`` against the project's JSON schema.

The schema ships inside the package (``cablefk/model/config.schema.json``) so that the
library validates a robot without knowing where the pipeline lives; the workflow's
``workflow/schemas/config.schema.json`` is a link to the same file.
"""

from __future__ import annotations

import json
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Any

import jsonschema
import yaml


class ConfigError(ValueError):
    """A configuration that does not satisfy the schema; the message names the key."""


@cache
def schema() -> dict[str, Any]:
    """The full config schema as a dict (JSON Schema draft 2020-12)."""
    text = resources.files("cablefk").joinpath("model/config.schema.json").read_text()
    return json.loads(text)


def _key_path(error: jsonschema.ValidationError) -> str:
    return ".".join(str(p) for p in error.absolute_path) or "<top level>"


def validate(config: dict[str, Any], section: str | None = None) -> None:
    """Validate ``config`` (or one top-level ``section`` of it) against the schema.

    Raises :class:`ConfigError` naming the offending key and what was expected.
    """
    full = schema()
    if section is None:
        sub = full
    else:
        sub = dict(full["properties"][section])
        sub["$defs"] = full.get("$defs", {})
    validator = jsonschema.Draft202012Validator(sub)
    errors = sorted(validator.iter_errors(config), key=lambda e: list(e.absolute_path))
    if errors:
        prefix = f"{section}." if section else ""
        lines = [f"  {prefix}{_key_path(e)}: {e.message}" for e in errors[:10]]
        raise ConfigError("invalid config:\n" + "\n".join(lines))


def load(path: str | Path) -> dict[str, Any]:
    """Read and validate a YAML config file; returns the parsed dict."""
    with open(path) as fh:
        config = yaml.safe_load(fh)
    if not isinstance(config, dict):
        raise ConfigError(f"{path}: expected a mapping at the top level")
    validate(config)
    return config
