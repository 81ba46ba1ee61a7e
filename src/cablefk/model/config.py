"""Loading and validating ``config.yaml`` against the project's JSON schema.

The schema ships inside the package (``cablefk/model/config.schema.json``) so that the
library validates a robot without knowing where the pipeline lives; the workflow's
``workflow/schemas/config.schema.json`` is a link to the same file.

Two rules JSON Schema cannot state are added here, for every key: a number must be finite
(YAML's ``.nan`` and ``.inf`` are floats that pass ``"type": "number"`` and every bound), and an
``"integer"`` must be written as a whole number without a decimal point (JSON Schema counts
``2.0`` as an integer, Python's ``range`` does not). Checks that need more than one key live in
:mod:`cablefk.checks`.
"""

from __future__ import annotations

import difflib
import json
import math
from collections.abc import Iterator
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Any

import jsonschema
import yaml

#: Most problems listed in one error message.
MAX_LISTED = 20


class ConfigError(ValueError):
    """A configuration that does not satisfy the schema; the message names the key."""


@cache
def schema() -> dict[str, Any]:
    """The full config schema as a dict (JSON Schema draft 2020-12)."""
    text = resources.files("cablefk").joinpath("model/config.schema.json").read_text()
    return json.loads(text)


def key_path(parts: Any) -> str:
    """``robot.anchors[2][0]`` from the path parts ``["robot", "anchors", 2, 0]``."""
    out = ""
    for part in parts:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or "<top level>"


def _is_integer(_checker: Any, value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


#: Draft 2020-12 with integers that are Python ints (``2.0`` is refused for a count).
_Validator = jsonschema.validators.extend(
    jsonschema.Draft202012Validator,
    type_checker=jsonschema.Draft202012Validator.TYPE_CHECKER.redefine("integer", _is_integer))


def _from_nested_override(parts: tuple[Any, ...], overrides: Any) -> bool:
    """The key path ``parts`` lies inside a mapping given on the command line as
    ``--config "section={key: value}"`` (whose inner values Snakemake keeps as text)."""
    node, depth = overrides, 0
    for part in parts:
        if not isinstance(node, dict) or part not in node:
            return False
        node, depth = node[part], depth + 1
    return depth >= 2


def _override_hint(key: str) -> str:
    section, _, rest = key.partition(".")
    inner = "..."  # the file's YAML, nested as deep as the key: 'figures: {a: {b: ...}}'
    for part in reversed(rest.split(".")):
        inner = f"{{{part}: {inner}}}"
    return (f"; Snakemake reads the values inside a nested --config override "
            f"(--config \"{section}={{...}}\") as text, so a number given there arrives as a "
            f"string: write the override in a file instead (--configfile over.yaml with "
            f"'{section}: {inner}')")


def _hint(error: jsonschema.ValidationError) -> str:
    """The fix for a schema error, where the bare message does not say it."""
    value = error.instance
    if error.validator == "type" and isinstance(value, str):
        try:
            float(value)
        except ValueError:
            return ""
        # YAML 1.1 reads 1e-10 and 1.5e3 (no decimal point or no exponent sign) as text;
        # a number YAML would read (1.5e-3) was quoted
        if "e" in value.lower() and not isinstance(yaml.safe_load(value), float):
            return (f"; YAML reads {value} as a string: write the number with a decimal point "
                    "and a signed exponent (e.g. 1.0e-10 for 1e-10)")
        return "; a quoted number is a string: remove the quotes"
    if error.validator == "type" and isinstance(value, float) and "integer" in str(
            error.validator_value):
        if math.isfinite(value) and abs(value) >= 2.0**53:
            return (f"; {value:g} is beyond any count this config can use (YAML reads a "
                    "number with an exponent as a float): write a whole number")
        return "; a count is written as a whole number without a decimal point (e.g. 2, not 2.0)"
    if error.validator == "additionalProperties" and isinstance(value, dict):
        known = sorted(error.schema.get("properties", {}))
        extra = sorted(set(value) - set(known))
        close = {k: difflib.get_close_matches(str(k), known, n=1) for k in extra}
        guesses = ", ".join(f"{c[0]!r} for {k!r}" for k, c in close.items() if c)
        return (f"; remove it or fix its name (did you mean {guesses}?)" if guesses
                else f"; remove it; known keys: {', '.join(known)}")
    if error.validator == "required":
        return "; add it (config.yaml shows its meaning and unit)"
    description = error.schema.get("description")
    return f" (expected: {description})" if description else ""


def non_finite(value: Any, parts: tuple[Any, ...] = ()) -> Iterator[str]:
    """A problem line for every NaN or infinite number in ``value``, naming its key path."""
    if isinstance(value, float) and not math.isfinite(value):
        yield (f"{key_path(parts)}: {value} is not a finite number; every number in the config "
               "must be finite (write the value itself, not .nan or .inf)")
    elif isinstance(value, dict):
        for key, item in value.items():
            yield from non_finite(item, (*parts, key))
    elif isinstance(value, list | tuple):
        for i, item in enumerate(value):
            yield from non_finite(item, (*parts, i))


def problems(config: Any, section: str | None = None, overrides: Any = None) -> list[str]:
    """Every schema problem of ``config`` (or of one top-level ``section``), one line each.

    ``overrides``: the command line's ``--config`` values (Snakemake's
    ``workflow.config_settings.overwrite_config``), so a hint can say where a value came from.
    """
    full = schema()
    if section is None:
        sub = full
    else:
        sub = dict(full["properties"][section])
        sub["$defs"] = full.get("$defs", {})
    prefix = (section,) if section else ()
    errors = sorted(_Validator(sub).iter_errors(config),
                    key=lambda e: list(map(str, e.absolute_path)))
    lines = []
    for e in errors:
        parts = (*prefix, *e.absolute_path)
        hint = (_override_hint(key_path(parts))
                if e.validator == "type" and isinstance(e.instance, str)
                and _from_nested_override(parts, overrides) else _hint(e))
        lines.append(f"{key_path(parts)}: {e.message}{hint}")
    return lines + list(non_finite(config, prefix))


def raise_problems(lines: list[str]) -> None:
    """Raise :class:`ConfigError` listing ``lines`` (at most :data:`MAX_LISTED`), if any."""
    if lines:
        more = len(lines) - MAX_LISTED
        shown = lines[:MAX_LISTED] + ([f"... and {more} more"] if more > 0 else [])
        raise ConfigError("invalid config:\n" + "\n".join(f"  {line}" for line in shown))


def validate(config: dict[str, Any], section: str | None = None) -> None:
    """Validate ``config`` (or one top-level ``section`` of it) against the schema.

    Raises :class:`ConfigError` naming each offending key, its value and what was expected.
    """
    raise_problems(problems(config, section))


class _UniqueKeyLoader(yaml.SafeLoader):
    """PyYAML's safe loader, refusing a mapping that holds a key twice (PyYAML keeps the last
    value silently: a pasted block would override the intended one)."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict:
        seen: dict[Any, tuple[int, int]] = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            # Where the key is written (line and column): two keys of one flow mapping
            # ({mass: 1, mass: 2}) share a line.
            at = (key_node.start_mark.line + 1, key_node.start_mark.column)
            try:
                first = seen.setdefault(key, at)
            except TypeError:  # an unhashable key: PyYAML's own error follows
                continue
            if first != at:
                raise ConfigError(f"{self.name}:{at[0]}: duplicate key {key!r} (first at line "
                                  f"{first[0]}); YAML keeps only the last value: remove one "
                                  "of them")
        return super().construct_mapping(node, deep=deep)


def read_yaml(path: str | Path) -> Any:
    """The YAML document in ``path``, duplicate keys refused (:class:`ConfigError` naming the
    file, the key and the line); a YAML syntax error names the file and the line too."""
    try:
        with open(path, encoding="utf-8") as fh:
            return yaml.load(fh, Loader=_UniqueKeyLoader)  # noqa: S506 (a SafeLoader)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"{path}:{mark.line + 1}" if mark is not None else str(path)
        problem = getattr(exc, "problem", None) or str(exc)
        raise ConfigError(f"{where}: not valid YAML ({problem})") from None
    except UnicodeDecodeError:
        raise ConfigError(f"{path}: not a text file (a config is YAML text)") from None


def read_config_file(path: str | Path) -> dict[str, Any]:
    """A config file's mapping (not validated): refused naming the file if it cannot be read,
    holds duplicate keys, or is empty, comments only, or not a mapping."""
    try:
        data = read_yaml(path)
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such config file (check the path given to "
                          "--configfile)") from None
    except IsADirectoryError:
        raise ConfigError(f"{path}: is a directory, not a config file") from None
    except PermissionError:
        raise ConfigError(f"{path}: cannot be read (permission denied)") from None
    if data is None:
        raise ConfigError(f"{path}: the config file is empty (or holds only comments); "
                          "it must hold a mapping of sections, as config.yaml does")
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping of sections at the top level, got a "
                          f"{type(data).__name__}")
    return data


def load(path: str | Path) -> dict[str, Any]:
    """Read and validate a YAML config file; returns the parsed dict."""
    config = read_config_file(path)
    validate(config)
    return config
