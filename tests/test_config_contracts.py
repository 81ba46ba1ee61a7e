"""Contracts of :mod:`cablefk.model.config` that mutation testing showed untested (issue 24,
round 4): the hints of schema errors (a nested ``--config`` override of any depth, strings
that are or are not numbers, several misspelled keys, keys without a description), and the
config-file refusals of ``read_yaml`` / ``read_config_file`` with the whole messages that
``docs/bad_inputs.md`` shows (a duplicate key, a missing, unreadable, empty or non-mapping
file, a character YAML refuses)."""

from __future__ import annotations

import builtins
from pathlib import Path
from typing import Any

import pytest

from cablefk.model import config as cfgmod
from cablefk.model.config import ConfigError

from .conftest import load_repo_config


def _only_line(cfg: dict[str, Any], overrides: Any = None) -> str:
    (line,) = cfgmod.problems(cfg, overrides=overrides)
    return line


def _refusal(path: Path) -> str:
    with pytest.raises(ConfigError) as err:
        cfgmod.read_config_file(path)
    return str(err.value)


# ------------------------------------------------------------------ schema hints
@pytest.mark.parametrize("overrides, key, file_yaml", [
    ({"robot": {"mass": "5"}}, "robot.mass", "robot: {mass: ...}"),
    ({"figures": {"settling": {"releases": "3"}}}, "figures.settling.releases",
     "figures: {settling: {releases: ...}}"),
])
def test_the_nested_override_hint_names_the_section_and_a_file_of_the_same_nesting(
        overrides: dict[str, Any], key: str, file_yaml: str) -> None:
    """``--config "figures={settling: {releases: 3}}"`` hands ``'3'`` to the schema; the hint
    names the override's section and a ``--configfile`` whose YAML sets that very key (a
    dotted key inside braces would be another, unknown key)."""
    cfg = load_repo_config()
    section, *inner = key.split(".")
    node = cfg[section]
    for part in inner[:-1]:
        node = node[part]
    node[inner[-1]] = "5" if key == "robot.mass" else "3"
    line = _only_line(cfg, overrides)
    assert line.startswith(f"{key}: ")
    assert line.endswith(
        f"; Snakemake reads the values inside a nested --config override (--config "
        f"\"{section}={{...}}\") as text, so a number given there arrives as a string: write "
        f"the override in a file instead (--configfile over.yaml with '{file_yaml}')")


def test_a_string_that_is_no_number_gets_the_schemas_message_alone() -> None:
    cfg = load_repo_config()
    cfg["robot"]["mass"] = "heavy"
    assert _only_line(cfg) == "robot.mass: 'heavy' is not of type 'number'"


@pytest.mark.parametrize("text, read_as_text", [
    ("1e-10", True), ("1E5", True), ("1.5e3", True),        # YAML 1.1 reads these as text
    ("1.5e-3", False), ("1.0e-10", False), ("1.0E+3", False), ("2", False),  # quoted numbers
])
def test_a_number_yaml_reads_as_text_gets_the_exponent_hint_a_quoted_one_the_quotes_hint(
        text: str, read_as_text: bool) -> None:
    """A string that YAML would have read as a number was quoted; one YAML reads as a string
    (no decimal point, or an exponent without its sign) was not, and needs rewriting."""
    cfg = load_repo_config()
    cfg["robot"]["mass"] = text
    line = _only_line(cfg)
    assert line.startswith(f"robot.mass: '{text}' is not of type 'number'; ")
    if read_as_text:
        assert line.endswith(f"; YAML reads {text} as a string: write the number with a "
                             "decimal point and a signed exponent (e.g. 1.0e-10 for 1e-10)")
    else:
        assert line.endswith("; a quoted number is a string: remove the quotes")


def test_each_misspelled_key_gets_its_own_guess_in_key_order() -> None:
    cfg = load_repo_config()
    cfg["robot"] |= {"masss": 0.6, "gravty": 9.81}
    assert _only_line(cfg) == (
        "robot: Additional properties are not allowed ('gravty', 'masss' were unexpected); "
        "remove it or fix its name (did you mean 'gravity' for 'gravty', 'mass' for 'masss'?)")


@pytest.mark.parametrize("key, value, line", [
    (("sweeps", "spacing"), [-1.0, 0.005, 0.01],
     "sweeps.spacing[0]: -1.0 is less than or equal to the minimum of 0"),
    (("robot", "inertia"), [0.008, -0.008, 0.008],
     "robot.inertia[1]: -0.008 is less than or equal to the minimum of 0"),
])
def test_a_key_without_a_description_gets_no_expected_clause(key: tuple[str, str],
                                                             value: Any, line: str) -> None:
    """The ``(expected: ...)`` clause quotes the schema's description; an item without one
    gets the bare message."""
    cfg = load_repo_config()
    cfg[key[0]][key[1]] = value
    assert _only_line(cfg) == line


# ------------------------------------------------------------------ config files
def test_a_duplicate_key_is_refused_with_the_documented_message(tmp_path: Path) -> None:
    path = tmp_path / "dup.yaml"
    path.write_text("robot:\n  mass: 0.6\n  mass: 0.7\n")
    assert _refusal(path) == (f"{path}:3: duplicate key 'mass' (first at line 2); YAML keeps "
                              "only the last value: remove one of them")


@pytest.mark.parametrize("text, line, first", [
    ("robot: {mass: 1, mass: 2}\n", 1, 1),                  # one flow mapping, one line
    ("robot:\n  inertia: {a: 1, b: 2, a: 3}\n", 2, 2),
    ("robot: {mass: 1,\n        mass: 2}\n", 2, 1)])        # a flow mapping over two lines
def test_a_duplicate_key_on_one_line_is_refused(tmp_path: Path, text: str, line: int,
                                                first: int) -> None:
    """Keys are told apart by where they are written, not by their line alone."""
    path = tmp_path / "dup.yaml"
    path.write_text(text)
    assert _refusal(path).startswith(f"{path}:{line}: duplicate key ")
    assert f"(first at line {first})" in _refusal(path)


def test_a_duplicate_key_after_an_unhashable_key_is_still_found(tmp_path: Path) -> None:
    """Every key of a mapping is checked, also those after one PyYAML cannot hash."""
    path = tmp_path / "dup.yaml"
    path.write_text("? [a]\n: 1\nmass: 1\nmass: 2\n")
    assert _refusal(path).startswith(f"{path}:4: duplicate key 'mass' (first at line 3)")


def test_a_character_yaml_refuses_names_the_file_and_the_readers_problem(tmp_path: Path) -> None:
    """PyYAML's reader errors carry no line mark and no ``problem``: the message names the
    file and quotes the reader."""
    path = tmp_path / "ctrl.yaml"
    path.write_text("robot:\n  mass: 0.6\x01\n")
    message = _refusal(path)
    assert message.startswith(f"{path}: not valid YAML (unacceptable character #x0001: ")
    assert message.endswith(f'in "{path}", position 18)')


def test_a_missing_config_file_says_to_check_the_configfile_path(tmp_path: Path) -> None:
    path = tmp_path / "missing.yaml"
    assert _refusal(path) == (f"{path}: no such config file (check the path given to "
                              "--configfile)")


def test_an_unreadable_config_file_is_named(tmp_path: Path,
                                            monkeypatch: pytest.MonkeyPatch) -> None:
    """Root reads any file here, so the refusal of ``open`` is simulated."""
    path = tmp_path / "secret.yaml"
    path.write_text("seed: 1\n")

    def refuse(file: Any, *args: Any, **kwargs: Any) -> Any:
        if Path(file) == path:
            raise PermissionError(13, "Permission denied", str(file))
        return builtins.open(file, *args, **kwargs)

    monkeypatch.setattr(cfgmod, "open", refuse, raising=False)
    assert _refusal(path) == f"{path}: cannot be read (permission denied)"


@pytest.mark.parametrize("text", ["", "# only a comment\n"])
def test_an_empty_config_file_is_refused_with_the_documented_message(tmp_path: Path,
                                                                     text: str) -> None:
    path = tmp_path / "empty.yaml"
    path.write_text(text)
    assert _refusal(path) == (f"{path}: the config file is empty (or holds only comments); it "
                              "must hold a mapping of sections, as config.yaml does")


@pytest.mark.parametrize("text, kind", [("- 1\n- 2\n", "list"), ("3\n", "int"),
                                        ("robot\n", "str")])
def test_a_config_file_that_is_not_a_mapping_names_what_it_holds(tmp_path: Path, text: str,
                                                                 kind: str) -> None:
    path = tmp_path / "list.yaml"
    path.write_text(text)
    assert _refusal(path) == (f"{path}: expected a mapping of sections at the top level, got a "
                              f"{kind}")


def test_an_empty_mapping_is_a_valid_config_file(tmp_path):
    """``read_config_file`` refuses a file that is empty or holds only comments; ``{}`` is a
    mapping (an override that changes nothing) and is read as one."""
    path = tmp_path / "nothing.yaml"
    path.write_text("{}\n")
    assert cfgmod.read_config_file(path) == {}
    (tmp_path / "comment.yaml").write_text("# nothing\n")
    with pytest.raises(ConfigError, match="the config file is empty"):
        cfgmod.read_config_file(tmp_path / "comment.yaml")
