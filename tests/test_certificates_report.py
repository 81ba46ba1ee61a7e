"""Tables of certificates (cablefk.report.certificates) on hand-made certificates."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from cablefk.physics.certify import CertifyParams
from cablefk.physics.equilibrium import Certificate
from cablefk.report import certificates


def cert(status: str, lower: float, upper: float, nodes: int = 1,
         unique_position: bool | None = True, seconds: float = 1e-3,
         spread: float = float("nan")) -> Certificate:
    """A certificate of a 4-cable robot at height ``upper`` (the tests' stand-in)."""
    return Certificate(pose=np.r_[0.0, 0.0, upper, 0, 0, 0], tension=np.ones(4),
                       taut=np.ones(4, bool), residual=0.0, status=status, lower_bound=lower,
                       upper_bound=upper, gap=upper - lower, unique_position=unique_position,
                       nodes=nodes, seconds=seconds, position_spread=spread)


def test_a_settled_sample_above_the_bound_is_a_local_minimum():
    params = CertifyParams(tol=1e-7)
    certs = [cert("certified", -0.1, -0.1), cert("certified", -0.2, -0.2),
             cert("tied", -0.3, -0.3), cert("infeasible", np.nan, np.nan)]
    settled = np.array([-0.1 + 5e-8, -0.2 + 3e-6, -0.3, np.nan])
    table = certificates.sample_table([10, 11, 12, 13], certs, settled, params)
    assert table["local_minimum"].tolist() == [False, True, False, False]
    summary = certificates.summary(table).set_index("quantity")
    assert summary.loc["status certified", "count"] == 2
    assert summary.loc["status tied", "count"] == 1
    assert summary.loc["status infeasible", "count"] == 1
    assert summary.loc["settled above the certified lowest (local minima)", "count"] == 1
    assert summary.loc["settled above the certified lowest (local minima)",
                       "value_um"] == pytest.approx(3.0, abs=1e-3)
    notes = "\n".join(certificates.notes(table, params, 20))
    assert "sample ids 11" in notes and "4 converged of 20" in notes


def test_branch_and_bound_samples_are_counted_apart():
    params = CertifyParams()
    certs = [cert("certified", -0.1, -0.1, nodes=1), cert("certified", -0.1, -0.1, nodes=40),
             cert("uncertified", -0.2, -0.1, nodes=2000)]
    table = certificates.sample_table([1, 2, 3], certs, np.array([-0.1, -0.1, -0.1]), params)
    summary = certificates.summary(table).set_index("quantity")
    assert summary.loc["certified or tied at the root relaxation", "count"] == 1
    assert summary.loc["needed branch and bound", "count"] == 1
    assert summary.loc["status uncertified", "count"] == 1


def test_an_empty_table_is_refused():
    table = certificates.sample_table([], [], np.array([]), CertifyParams())
    with pytest.raises(ValueError, match="no converged sample"):
        certificates.summary(table)


def test_lengths_must_match():
    with pytest.raises(ValueError, match="differ in length"):
        certificates.sample_table([1, 2], [cert("certified", 0, 0)], np.zeros(2),
                                  CertifyParams())


def test_agreement_counts_each_pair_of_verdicts():
    sets = pd.DataFrame({"sample_id": [1, 2, 3], "unique_lowest": [True, False, True],
                         "lowest_position_unique": [True, True, True],
                         "z": [-0.1, -0.2, -0.3]})
    certs = [cert("certified", -0.1, -0.1), cert("tied", -0.2, -0.2),
             cert("tied", -0.3, -0.3, unique_position=False)]
    table = certificates.uniqueness_agreement(sets, certs).set_index(
        ["verdict", "multistart", "certificate"])["sets"]
    assert table[("unique lowest pose", "unique", "unique")] == 1
    assert table[("unique lowest pose", "not unique", "not proved unique")] == 1
    assert table[("unique lowest pose", "unique", "not proved unique")] == 1
    assert table[("unique lowest COM position", "unique", "unique")] == 2
    assert table[("unique lowest COM position", "unique", "not proved unique")] == 1
    assert table.sum() == 6
    notes = certificates.uniqueness_notes(sets, certs, CertifyParams())
    assert "agree in 2" in notes[0] and notes[-1].endswith(": 0.")
    below = sets.assign(z=[-0.1, -0.2, -0.31])
    assert certificates.uniqueness_notes(below, certs, CertifyParams())[-1].endswith(": 1.")


def test_only_certified_or_tied_answers_count_at_the_root_or_in_the_tree():
    """An infeasible or uncertified sample decided at one node is not "certified or tied at
    the root relaxation"; the shares are of every sample."""
    certs = [cert("certified", -0.1, -0.1, nodes=1), cert("tied", -0.1, -0.1, nodes=1),
             cert("infeasible", np.nan, np.nan, nodes=1),
             cert("uncertified", -0.2, -0.1, nodes=1), cert("uncertified", -0.2, -0.1, nodes=9)]
    table = certificates.sample_table([1, 2, 3, 4, 5], certs, np.full(5, -0.1), CertifyParams())
    summary = certificates.summary(table).set_index("quantity")
    assert summary.loc["certified or tied at the root relaxation", "count"] == 2
    assert summary.loc["certified or tied at the root relaxation", "share_pct"] == 40.0
    assert summary.loc["needed branch and bound", "count"] == 0
    assert summary.loc["gap max", "count"] == 2


def test_a_local_minimum_is_judged_on_tol_not_on_fit_tol():
    """``local_minimum``: the settled height exceeds the certified bound by more than
    ``tol`` (the certificate's height tolerance); ``fit_tol`` is the length fit's, unrelated."""
    params = CertifyParams(tol=1e-6, fit_tol=1e-7)
    certs = [cert("certified", 0.1, 0.1), cert("certified", 0.1, 0.1)]
    table = certificates.sample_table([0, 1], certs, np.array([0.1 + 5e-7, 0.1 + 2e-6]),
                                      params)
    assert table["local_minimum"].tolist() == [False, True]


def test_the_local_minima_row_gives_the_largest_height_above_the_bound():
    """``summary``: the local-minima row counts them and gives the *largest* height above the
    certified bound among them (um), the worst local minimum the settler stopped in."""
    params = CertifyParams(tol=1e-7)
    certs = [cert("certified", 0.1, 0.1) for _ in range(3)]
    table = certificates.sample_table([0, 1, 2], certs, np.array([0.1 + 2e-6, 0.1 + 5e-6, 0.1]),
                                      params)
    row = certificates.summary(table).set_index("quantity").loc[
        "settled above the certified lowest (local minima)"]
    assert row["count"] == 2
    assert row["value_um"] == pytest.approx(5.0, abs=1e-3)
