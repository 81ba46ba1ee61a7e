"""Table 1 for the paper's robot (printed beside used) and for any other (geometry used)."""

import pandas as pd
import pytest

from cablefk.report import geometry_table

from .conftest import REPO, load_repo_config

PRINTED = REPO / "workflow" / "data" / "table1_printed.csv"


def test_paper_robot_shows_the_print_and_the_erratum():
    table, notes = geometry_table.table1(pd.read_csv(PRINTED), load_repo_config()["robot"])
    notes_by = dict(zip(table["parameter"], table["note"], strict=True))
    assert notes_by["a1"] == geometry_table.AS_PRINTED
    assert notes_by["a2"] == notes_by["a3"] == geometry_table.ERRATUM
    assert notes_by["m"] == geometry_table.AS_PRINTED
    assert table.loc[table["parameter"] == "m", "used"].item() == "0.6"
    assert "erratum" in notes


def test_a_changed_value_is_not_blamed_on_the_erratum():
    robot = load_repo_config()["robot"]
    robot = {**robot, "mass": 0.7, "anchors": [list(a) for a in robot["anchors"]]}
    robot["anchors"][1][2] = 0.3
    table, _ = geometry_table.table1(pd.read_csv(PRINTED), robot)
    notes_by = dict(zip(table["parameter"], table["note"], strict=True))
    assert notes_by["m"] == notes_by["a2"] == geometry_table.CHANGED
    assert notes_by["a3"] == geometry_table.ERRATUM


@pytest.mark.parametrize("n", [3, 5, 8])
def test_other_cable_counts_list_the_geometry_used(n):
    robot = {"anchors": [[0.1 * i, 0.0, 0.3] for i in range(n)],
             "attachments": [[0.01 * i, 0.0, 0.0] for i in range(n)],
             "mass": 0.5, "inertia": [1e-3, 1e-3, 2e-3]}
    table, notes = geometry_table.table1(pd.read_csv(PRINTED), robot)
    assert list(table.columns) == list(geometry_table.COLUMNS)
    assert list(table["parameter"][:2]) == ["a1", "a2"] and len(table) == 2 * n + 2
    assert table.loc[n - 1, "config_key"] == f"robot.anchors[{n - 1}]"
    assert (table["note"] == geometry_table.NOT_PRINTED).all() and f"{n} cables" in notes


def test_a_printed_table_without_a_column_is_refused():
    printed = pd.read_csv(PRINTED).drop(columns="erratum")
    with pytest.raises(ValueError, match="erratum"):
        geometry_table.table1(printed, load_repo_config()["robot"])
