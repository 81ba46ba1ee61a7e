"""Table 1 of the paper for whatever robot the config holds.

For the paper's robot (as many cables as printed anchors) each printed value stands beside
the value used, with a note on every difference (the erratum on the anchors, or a change made
in config.yaml). For any other robot the table lists the geometry used, since the print does
not describe it.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

#: Columns of the table, in order (the same for the paper's robot and any other).
COLUMNS = ("parameter", "printed", "printed_unit", "used", "unit", "config_key", "note")
#: Columns the printed table (workflow/data/table1_printed.csv) must have.
PRINTED_COLUMNS = ("parameter", "printed", "unit_printed", "scale_to_si", "si_unit",
                   "config_key", "erratum")

AS_PRINTED = "as printed"
ERRATUM = "differs from print: see erratum in reports/assumptions.md"
CHANGED = "differs from print and erratum: set in config.yaml"
NOT_PRINTED = "not printed: the config's robot is not the paper's"

PAPER_NOTES = ("`printed` is Table 1 of the paper as extracted; `used` is config.yaml in SI "
               "units. Printed a3 = a4 leaves a corner missing and a2 has the sign pattern of "
               "b3; the erratum gives each anchor the xy sign pattern of its attachment "
               "(docs/PAPER.md section 4).")


def used_value(robot_cfg: Mapping[str, Any], key: str) -> Any:
    """The config value behind a key like ``robot.anchors[2]``."""
    name, _, index = key.removeprefix("robot.").partition("[")
    if name not in robot_cfg:
        raise ValueError(f"table 1 key {key!r}: robot.{name} is not in the config")
    value = robot_cfg[name]
    return value[int(index.rstrip("]"))] if index else value


def _si(text: str, scale: float) -> np.ndarray:
    """A printed value (a number or a JSON list, printed units) in SI units."""
    return np.asarray(json.loads(text) if text.startswith("[") else float(text)) * scale


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and np.allclose(a, b, atol=1e-12)


def _used_text(value: Any) -> str:
    return json.dumps(np.round(np.asarray(value, dtype=float), 6).tolist())


def is_paper_robot(printed: pd.DataFrame, robot_cfg: Mapping[str, Any]) -> bool:
    """True when the config's robot has as many cables as the print has anchors."""
    n_printed = int(printed["config_key"].str.startswith("robot.anchors[").sum())
    return len(robot_cfg["anchors"]) == n_printed


def printed_rows(printed: pd.DataFrame, robot_cfg: Mapping[str, Any]) -> pd.DataFrame:
    """Each printed value beside the value used and a note on the difference."""
    rows = []
    for rec in printed.itertuples(index=False):
        used = np.asarray(used_value(robot_cfg, rec.config_key), dtype=float)
        erratum = rec.erratum if isinstance(rec.erratum, str) and rec.erratum else None
        if _same(_si(rec.printed, rec.scale_to_si), used):
            note = AS_PRINTED
        elif erratum is not None and _same(_si(erratum, rec.scale_to_si), used):
            note = ERRATUM
        else:
            note = CHANGED
        rows.append({"parameter": rec.parameter, "printed": rec.printed,
                     "printed_unit": rec.unit_printed, "used": _used_text(used),
                     "unit": rec.si_unit, "config_key": rec.config_key, "note": note})
    return pd.DataFrame(rows, columns=list(COLUMNS))


def geometry_rows(robot_cfg: Mapping[str, Any]) -> pd.DataFrame:
    """The geometry and mass used, one row per anchor a_i, attachment b_i, mass and inertia."""
    rows = []
    for name, key, unit in (("a", "anchors", "m"), ("b", "attachments", "m")):
        for i, value in enumerate(robot_cfg[key]):
            rows.append((f"{name}{i + 1}", value, unit, f"robot.{key}[{i}]"))
    rows += [("m", robot_cfg["mass"], "kg", "robot.mass"),
             ("Ixx, Iyy, Izz", robot_cfg["inertia"], "kg m^2", "robot.inertia")]
    return pd.DataFrame([{"parameter": p, "printed": "", "printed_unit": "",
                          "used": _used_text(v), "unit": u, "config_key": k,
                          "note": NOT_PRINTED} for p, v, u, k in rows], columns=list(COLUMNS))


def table1(printed: pd.DataFrame, robot_cfg: Mapping[str, Any]) -> tuple[pd.DataFrame, str]:
    """Table 1 for the config's robot and the notes under it.

    Args:
        printed: the printed table, columns :data:`PRINTED_COLUMNS`.
        robot_cfg: the ``robot`` config section (SI units).
    """
    missing = [c for c in PRINTED_COLUMNS if c not in printed]
    if missing:
        raise ValueError(f"printed table 1: missing columns {missing}")
    if is_paper_robot(printed, robot_cfg):
        return printed_rows(printed, robot_cfg), PAPER_NOTES
    n = len(robot_cfg["anchors"])
    return geometry_rows(robot_cfg), (
        f"The config's robot has {n} cables, the paper's 4: Table 1 does not describe it, so "
        f"`used` lists its geometry and mass from config.yaml in SI units (anchors a_i in the "
        f"world frame, attachments b_i in the EE frame relative to the centre of mass).")
