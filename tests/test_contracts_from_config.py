"""``from_config`` of the parameter dataclasses reads each config key into its own field.

One key given alone changes exactly one field from its default, and no two keys change the
same field: a key read into another field (``minima_height_tol_m`` into ``minima_tol``, say)
would silently set the wrong tolerance while the intended one kept its default. The values
are config.yaml's own, moved so they differ from the defaults (numbers x1.5, counts + 1).
"""

from __future__ import annotations

import dataclasses
from typing import Any

import pytest

from cablefk.physics.certify import CertifyParams
from cablefk.physics.sim import SimParams
from cablefk.physics.statics import StaticsParams

from .conftest import load_repo_config


def _moved(value: Any, factor: float = 1.5) -> Any:
    if isinstance(value, bool) or value is None:
        return value
    if isinstance(value, int):
        return value + 1
    if isinstance(value, float):
        return value * factor
    return value


def _from_one_key(cls: type, key: str, value: Any) -> dict[str, Any]:
    """The fields of ``cls.from_config({key: moved value})``; a value the class's own checks
    refuse once moved up (a time step above twice the tendon's time constant) moves down."""
    try:
        return dataclasses.asdict(cls.from_config({key: _moved(value)}))
    except ValueError:
        return dataclasses.asdict(cls.from_config({key: _moved(value, 0.9)}))


@pytest.mark.parametrize("cls, section", [(StaticsParams, "statics"),
                                          (CertifyParams, "certify"), (SimParams, "sim")])
def test_each_key_sets_its_own_field(cls, section):
    default = dataclasses.asdict(cls())
    changed_by: dict[str, str] = {}
    for key, value in load_repo_config()[section].items():
        if isinstance(value, dict | list | str | bool) or value is None:
            continue  # option maps, names, switches and "no bound": not a number to move
        fields = _from_one_key(cls, key, value)
        moved = [f for f in fields if fields[f] != default[f]]
        assert len(moved) == 1, f"{section}.{key} changed {moved}"
        assert moved[0] not in changed_by, (
            f"{section}.{key} and {section}.{changed_by[moved[0]]} both set {moved[0]}")
        changed_by[moved[0]] = key
    assert len(changed_by) >= 5
