"""Contracts of cablefk.report.certificates not pinned elsewhere (hand-made certificates).

- ``sample_table``: ``local_minimum`` only for a certified or tied sample, and only when the
  settled height *exceeds* the bound by more than ``tol`` (at exactly ``tol``: not one);
- ``summary``: the gap quantiles are over the certified-or-tied samples only, in um, and
  ``gap max`` is the largest gap;
- ``notes``: at most 20 local-minimum ids listed, then "...";
- ``uniqueness_sets``: per set the certificate's fields and ``z`` minus the lower bound;
- ``uniqueness_notes``: counts of solved certificates and of multi-start minima strictly
  below the bound;
- ``timing``: medians (not means) and the p99 of the per-sample times in ms, the root and
  branch-and-bound medians apart, NaN where a kind has no sample.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from cablefk.physics.certify import CertifyParams
from cablefk.report import certificates

from .test_certificates_report import cert


def test_an_uncertified_sample_is_never_a_local_minimum():
    """An uncertified bound is not the lowest height: a settled pose far above it says
    nothing about a local minimum."""
    params = CertifyParams(tol=1e-7)
    certs = [cert("uncertified", -0.2, -0.1, nodes=2000), cert("certified", -0.2, -0.2)]
    table = certificates.sample_table([1, 2], certs, np.array([-0.1, -0.1]), params)
    assert table["settled_above_bound_m"].tolist() == pytest.approx([0.1, 0.1])
    assert table["local_minimum"].tolist() == [False, True]


def test_local_minimum_needs_more_than_tol_above_the_bound():
    params = CertifyParams(tol=2.0 ** -20)
    certs = [cert("certified", 0.0, 0.0), cert("tied", 0.0, 0.0)]
    above = np.array([params.tol, np.nextafter(params.tol, 1.0)])
    table = certificates.sample_table([1, 2], certs, above, params)
    assert table["settled_above_bound_m"].tolist() == above.tolist()
    assert table["local_minimum"].tolist() == [False, True]


def test_gap_quantiles_are_over_solved_samples_only():
    gaps = [1e-8, 2e-8, 3e-8, 4e-8]  # m
    certs = [cert("certified", -0.1 - g, -0.1) for g in gaps[:2]]
    certs += [cert("tied", -0.1 - g, -0.1) for g in gaps[2:]]
    certs += [cert("uncertified", -0.2, -0.1, nodes=2000)]  # a 0.1 m gap, not counted
    table = certificates.sample_table(range(5), certs, np.full(5, -0.1), CertifyParams())
    summary = certificates.summary(table).set_index("quantity")
    um = np.array(gaps) * 1e6
    assert summary.loc["gap max", "value_um"] == pytest.approx(um.max(), abs=1e-4)
    assert summary.loc["gap p50", "value_um"] == pytest.approx(np.median(um), abs=1e-4)
    assert summary.loc["gap p99", "value_um"] == pytest.approx(np.percentile(um, 99), abs=1e-4)
    assert summary.loc["gap max", "count"] == 4


@pytest.mark.parametrize("n_local, listed", [(20, 20), (21, 20)])
def test_notes_list_at_most_twenty_local_minima(n_local, listed):
    params = CertifyParams(tol=1e-7)
    certs = [cert("certified", 0.0, 0.0) for _ in range(n_local)]
    ids = list(range(100, 100 + n_local))
    table = certificates.sample_table(ids, certs, np.full(n_local, 1e-3), params)
    line = certificates.notes(table, params, 50)[-1]
    assert line.startswith(f"local minima (dataset rest pose more than certify.tol_m above "
                           f"the certified lower bound): {n_local}, sample ids ")
    shown = line.split("sample ids ")[1]
    assert shown.removesuffix(" ...").split(", ") == [str(i) for i in ids[:listed]]
    assert shown.endswith(" ...") == (n_local > 20)


def test_uniqueness_sets_join_the_certificate_fields():
    sets = pd.DataFrame({"sample_id": [7, 9], "z": [-0.1, -0.3]})
    certs = [cert("certified", -0.1 - 2e-9, -0.1, spread=3e-6),
             cert("uncertified", -0.35, -0.3, unique_position=None)]
    out = certificates.uniqueness_sets(sets, certs)
    assert out["sample_id"].tolist() == [7, 9]
    assert out["certificate"].tolist() == ["certified", "uncertified"]
    assert out["certified_unique_position"].tolist() == [True, None]
    assert out["position_spread_m"].iloc[0] == 3e-6 and np.isnan(out["position_spread_m"].iloc[1])
    assert out["lower_bound_m"].tolist() == [-0.1 - 2e-9, -0.35]
    np.testing.assert_allclose(out["multistart_minus_bound_m"], [2e-9, 0.05])


def test_uniqueness_notes_count_solved_and_strictly_lower_minima():
    sets = pd.DataFrame({"unique_lowest": [True, True, False],
                         "lowest_position_unique": [True, False, False],
                         "z": [-0.1, -0.2 - 5e-13, -0.3 - 1e-9]})
    certs = [cert("certified", -0.1, -0.1), cert("tied", -0.2, -0.2, unique_position=False),
             cert("uncertified", -0.3, -0.29, unique_position=None)]
    notes = certificates.uniqueness_notes(sets, certs, CertifyParams())
    # 2 solved; pose verdicts agree in sets 0 and 2; position verdicts in all 3.
    assert notes[0] == ("3 length sets; 2 certified or tied; the pose verdicts agree in 2, "
                        "the COM-position verdicts in 3.")
    # 5e-13 below the bound is rounding (not counted); 1e-9 below is.
    assert notes[-1].endswith(": 1.")


def test_timing_reports_medians_and_p99_of_each_kind():
    times_s = [0.001, 0.002, 0.010, 0.100, 0.300]
    nodes = [1, 1, 1, 40, 7]
    certs = [cert("certified", 0.0, 0.0, nodes=k, seconds=t) for k, t in zip(nodes, times_s,
                                                                               strict=True)]
    table = certificates.sample_table(range(5), certs, np.zeros(5), CertifyParams())
    rows = certificates.timing(table, wall_s=1.5, workers=3).set_index("quantity")
    ms = np.array(times_s) * 1e3
    assert rows.loc["samples", "value"] == 5 and rows.loc["workers", "value"] == 3
    assert rows.loc["wall time", "value"] == 1.5 and rows.loc["wall time", "unit"] == "s"
    assert rows.loc["per sample, median", "value"] == pytest.approx(10.0)
    assert rows.loc["per sample, p99", "value"] == pytest.approx(np.percentile(ms, 99))
    assert rows.loc["root-certified sample, median", "value"] == pytest.approx(2.0)
    assert rows.loc["branch-and-bound sample, median", "value"] == pytest.approx(200.0)
    assert (rows["unit"] == "ms").sum() == 4
    root_only = certificates.timing(table.iloc[:3], 1.0, 1).set_index("quantity")
    assert np.isnan(root_only.loc["branch-and-bound sample, median", "value"])
    tree_only = certificates.timing(table.iloc[3:], 1.0, 1).set_index("quantity")
    assert np.isnan(tree_only.loc["root-certified sample, median", "value"])
