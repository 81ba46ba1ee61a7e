"""Contracts of cablefk.report.certificates from its mutation survivors (round 4).

Hand-made certificates, stated against the docstrings of the module and of its functions:

- ``sample_table``: exactly the documented columns; a stable schema (the module's tables are
  byte-stable, and the table is written as Parquet): heights and seconds float and ``nodes``
  integer whatever Python numbers the certificates hold, an empty table included; ``status``
  always over every status of :data:`cablefk.physics.certify.STATUSES`;
- ``summary``: exactly ``quantity, count, share_pct, value_um``; each status's share is of
  every sample; a solved sample with more than one node needed branch and bound; gaps and the
  local minima's height in um; no gap quantile without a solved sample;
- ``notes``: the tolerances in um, no ids listed when there is no local minimum;
- ``uniqueness_agreement``: refuses sets and certificates of different lengths;
- ``uniqueness_notes``: the position tolerance in mm, ``tol`` in um;
- ``timing``: counts in ``count``; the branch-and-bound median with no root sample.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from cablefk.physics.certify import STATUSES, CertifyParams
from cablefk.report import certificates

from .test_certificates_report import cert

SAMPLE_COLUMNS = ["sample_id", "status", "nodes", "lower_bound_m", "upper_bound_m", "gap_m",
                  "settled_above_bound_m", "local_minimum", "seconds"]
FLOAT_COLUMNS = ["lower_bound_m", "upper_bound_m", "gap_m", "settled_above_bound_m", "seconds"]



def test_sample_table_has_the_documented_columns():
    table = certificates.sample_table([1], [cert("certified", -0.1, -0.1)], np.array([-0.1]),
                                      CertifyParams())
    assert table.columns.tolist() == SAMPLE_COLUMNS


def test_sample_table_schema_does_not_depend_on_the_numbers_given():
    """Whole-number heights and times (Python ints) still make float columns, so the
    Parquet schema is the same for every dataset."""
    certs = [cert("certified", 0, 0, nodes=1, seconds=0), cert("tied", -1, -1, nodes=3,
                                                               seconds=2)]
    table = certificates.sample_table([1, 2], certs, np.array([0, -1]), CertifyParams())
    for col in FLOAT_COLUMNS:
        assert table[col].dtype == np.float64, col
    assert table["nodes"].dtype.kind == "i"


def test_an_empty_sample_table_has_the_same_schema():
    empty = certificates.sample_table([], [], np.array([]), CertifyParams())
    full = certificates.sample_table([1], [cert("certified", -0.1, -0.1)], np.array([-0.1]),
                                     CertifyParams())
    assert empty.columns.tolist() == SAMPLE_COLUMNS
    assert (empty.dtypes.drop("sample_id") == full.dtypes.drop("sample_id")).all()


def test_status_ranges_over_every_status_whatever_occurs():
    table = certificates.sample_table([1], [cert("certified", -0.1, -0.1)], np.array([-0.1]),
                                      CertifyParams())
    assert list(table["status"].cat.categories) == list(STATUSES)
    assert table["status"].value_counts().to_dict() == {
        s: int(s == "certified") for s in STATUSES}


def test_summary_has_the_documented_columns():
    table = certificates.sample_table([1], [cert("certified", -0.1, -0.1)], np.array([-0.1]),
                                      CertifyParams())
    assert certificates.summary(table).columns.tolist() == [
        "quantity", "count", "share_pct", "value_um"]


def test_summary_shares_are_of_every_sample():
    certs = [cert("certified", -0.1, -0.1), cert("certified", -0.1, -0.1, nodes=5),
             cert("tied", -0.1, -0.1), cert("infeasible", np.nan, np.nan)]
    table = certificates.sample_table(range(4), certs, np.array([-0.1, -0.1, -0.1 + 1e-3,
                                                                 np.nan]), CertifyParams())
    out = certificates.summary(table).set_index("quantity")
    assert out.loc["status certified", "share_pct"] == 50.0
    assert out.loc["status tied", "share_pct"] == 25.0
    assert out.loc["status uncertified", "share_pct"] == 0.0
    assert out.loc["needed branch and bound", "share_pct"] == 25.0
    local = "settled above the certified lowest (local minima)"
    assert out.loc[local, "count"] == 1 and out.loc[local, "share_pct"] == 25.0


def test_a_solved_sample_of_two_nodes_needed_branch_and_bound():
    """``nodes``: 1 means the root relaxation settled it; any more is the tree."""
    certs = [cert("certified", -0.1, -0.1, nodes=2), cert("tied", -0.1, -0.1, nodes=1)]
    table = certificates.sample_table([1, 2], certs, np.full(2, -0.1), CertifyParams())
    out = certificates.summary(table).set_index("quantity")
    assert out.loc["needed branch and bound", "count"] == 1
    assert out.loc["certified or tied at the root relaxation", "count"] == 1


def test_summary_heights_are_in_micrometres():
    """A 1 mm gap (a certificate at ``tol`` = 1 cm) is 1000 um; a rest pose 2 cm above the
    bound is 20000 um above it."""
    params = CertifyParams(tol=1e-2)
    certs = [cert("certified", -0.101, -0.1), cert("certified", -0.3, -0.3)]
    table = certificates.sample_table([1, 2], certs, np.array([-0.1, -0.28]), params)
    out = certificates.summary(table).set_index("quantity")
    assert out.loc["gap max", "value_um"] == pytest.approx(1000.0, abs=1e-6)
    local = "settled above the certified lowest (local minima)"
    assert out.loc[local, "value_um"] == pytest.approx(20000.0, abs=1e-6)


def test_no_gap_quantile_without_a_solved_sample():
    certs = [cert("uncertified", -0.2, -0.1, nodes=2000), cert("infeasible", np.nan, np.nan)]
    table = certificates.sample_table([1, 2], certs, np.array([-0.1, np.nan]), CertifyParams())
    out = certificates.summary(table).set_index("quantity")
    for q in ("gap p50", "gap p99", "gap max"):
        assert out.loc[q, "count"] == 0 and np.isnan(out.loc[q, "value_um"])


def test_notes_state_the_tolerances_in_micrometres():
    params = CertifyParams(tol=1e-7, fit_tol=2e-6)
    table = certificates.sample_table([1], [cert("certified", -0.1, -0.1)], np.array([-0.1]),
                                      params)
    text = "\n".join(certificates.notes(table, params, 1))
    assert "within 2 um and its COM height lies within 0.1 um (certify.tol_m)" in text


def test_notes_list_no_ids_without_a_local_minimum():
    params = CertifyParams()
    table = certificates.sample_table([1], [cert("certified", -0.1, -0.1)], np.array([-0.1]),
                                      params)
    assert certificates.notes(table, params, 1)[-1] == (
        "local minima (dataset rest pose more than certify.tol_m above the certified lower "
        "bound): 0")


def test_agreement_refuses_sets_and_certificates_of_different_lengths():
    sets = pd.DataFrame({"unique_lowest": [True, True], "lowest_position_unique": [True, True]})
    with pytest.raises(ValueError, match="differ in length"):
        certificates.uniqueness_agreement(sets, [cert("certified", -0.1, -0.1)])


def test_uniqueness_notes_state_the_position_tolerance_in_mm_and_tol_in_um():
    params = CertifyParams(tol=1e-7, position_tol=1e-3)
    sets = pd.DataFrame({"unique_lowest": [True], "lowest_position_unique": [True],
                         "z": [-0.1]})
    notes = certificates.uniqueness_notes(sets, [cert("certified", -0.1, -0.1)], params)
    assert "is proved within 0.1 um;" in notes[1]
    assert "has its COM within 1 mm of it" in notes[2]


def test_timing_counts_are_counts_and_a_tree_only_table_has_its_median():
    certs = [cert("certified", 0.0, 0.0, nodes=k, seconds=t)
             for k, t in ((40, 0.1), (7, 0.3))]
    table = certificates.sample_table([1, 2], certs, np.zeros(2), CertifyParams())
    rows = certificates.timing(table, 1.0, 2).set_index("quantity")
    assert rows.loc["samples", "unit"] == "count" and rows.loc["workers", "unit"] == "count"
    assert rows.loc["branch-and-bound sample, median", "value"] == pytest.approx(200.0)
    assert np.isnan(rows.loc["root-certified sample, median", "value"])


def test_sample_table_carries_each_certificates_bounds():
    certs = [cert("certified", -0.1, -0.1), cert("uncertified", -0.25, -0.2, nodes=2000)]
    table = certificates.sample_table([1, 2], certs, np.array([-0.1, -0.2]), CertifyParams())
    assert table["lower_bound_m"].tolist() == [-0.1, -0.25]
    assert table["upper_bound_m"].tolist() == [-0.1, -0.2]
    assert table["gap_m"].tolist() == pytest.approx([0.0, 0.05])


def test_notes_name_the_module_and_define_the_statuses_by_their_names():
    """The notes say where the certificates come from (a module path, spelled as imported)
    and define the ``status`` values ``certified`` and ``tied`` under those names."""
    params = CertifyParams()
    table = certificates.sample_table([1], [cert("certified", -0.1, -0.1)], np.array([-0.1]),
                                      params)
    text = "\n".join(certificates.notes(table, params, 1))
    assert "(cablefk.physics.certify:" in text
    for status in ("certified", "tied"):
        assert f"{status}: " in text


def test_uniqueness_notes_define_the_agreement_tables_certificate_words():
    """The agreement table's ``certificate`` column holds 'unique' and 'not proved unique';
    the notes define those words, quoted, for the pose and the COM position verdicts."""
    sets = pd.DataFrame({"unique_lowest": [True], "lowest_position_unique": [True],
                         "z": [-0.1]})
    certs = [cert("certified", -0.1, -0.1)]
    words = set(certificates.uniqueness_agreement(sets, certs)["certificate"])
    assert words == {"unique", "not proved unique"}
    notes = certificates.uniqueness_notes(sets, certs, CertifyParams())
    assert "certificate 'unique' (pose)" in notes[1] and "'not proved unique'" in notes[1]
    assert "certificate 'unique' (COM position)" in notes[2]
