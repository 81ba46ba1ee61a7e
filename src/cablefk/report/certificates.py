"""Tables of certified lowest equilibria (:mod:`cablefk.physics.certify`): per sample, the
dataset's summary, and the uniqueness study's agreement with the multi-start verdict.

Heights in the tables are in micrometres (``_um``); timings are never written here (they go
to ``performance_certify``), so the tables are byte-stable between machines.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from cablefk.physics.certify import STATUSES, CertifyParams
from cablefk.physics.equilibrium import Certificate


def sample_table(ids: Sequence, certs: Sequence[Certificate], settled_z: np.ndarray,
                 params: CertifyParams) -> pd.DataFrame:
    """One row per certified sample.

    Args:
        ids: sample ids; certs: their certificates; settled_z: ``(m,)`` the dataset's rest
            COM height, m; params: the certifier's settings (``tol``).

    Returns:
        columns ``sample_id, status, nodes, lower_bound_m, upper_bound_m, gap_m,
        settled_above_bound_m`` (the settled height minus the certified lower bound),
        ``local_minimum`` (that exceeds ``tol``: the settler stopped in a local minimum) and
        ``seconds``.
    """
    if len(ids) != len(certs) or len(ids) != len(settled_z):
        raise ValueError("sample_table: ids, certs and settled_z differ in length")
    lower = np.array([c.lower_bound for c in certs], dtype=float)
    above = np.asarray(settled_z, dtype=float) - lower
    solved = np.array([c.solved for c in certs], dtype=bool)
    return pd.DataFrame({
        "sample_id": np.asarray(ids),
        "status": pd.Categorical([c.status for c in certs], categories=list(STATUSES)),
        "nodes": np.array([c.nodes for c in certs], dtype=int),
        "lower_bound_m": lower,
        "upper_bound_m": np.array([c.upper_bound for c in certs], dtype=float),
        "gap_m": np.array([c.gap for c in certs], dtype=float),
        "settled_above_bound_m": above,
        "local_minimum": solved & (above > params.tol),
        "seconds": np.array([c.seconds for c in certs], dtype=float)})


def _pct(part: int, whole: int) -> float:
    return 100.0 * part / whole if whole else float("nan")


def summary(table: pd.DataFrame) -> pd.DataFrame:
    """The dataset's certificates in one table: ``quantity, count, share_pct, value_um``
    (shares of all samples; the gap quantiles over the solved ones; the local-minima row's
    value the largest height above the certified bound among them)."""
    if table.empty:
        raise ValueError("certificates: no converged sample to certify")
    n = len(table)
    rows = []
    for status in STATUSES:
        k = int((table["status"] == status).sum())
        rows.append((f"status {status}", k, _pct(k, n), np.nan))
    solved = table["status"].isin(["certified", "tied"])
    root = int((solved & (table["nodes"] == 1)).sum())
    rows.append(("certified or tied at the root relaxation", root, _pct(root, n), np.nan))
    bnb = table.loc[solved & (table["nodes"] > 1), "nodes"]
    rows.append(("needed branch and bound", len(bnb), _pct(len(bnb), n),
                 np.nan))
    gap = table.loc[solved, "gap_m"].to_numpy() * 1e6
    for q in (50, 99, 100):
        rows.append((f"gap p{q}" if q < 100 else "gap max", int(solved.sum()), np.nan,
                     float(np.percentile(gap, q)) if gap.size else np.nan))
    local = table.loc[table["local_minimum"]]
    rows.append(("settled above the certified lowest (local minima)", len(local),
                 _pct(len(local), n),
                 float(local["settled_above_bound_m"].max() * 1e6) if len(local) else np.nan))
    out = pd.DataFrame(rows, columns=["quantity", "count", "share_pct", "value_um"])
    out["share_pct"] = out["share_pct"].round(3)
    out["value_um"] = out["value_um"].round(4)
    return out


def notes(table: pd.DataFrame, params: CertifyParams, n_dataset: int) -> list[str]:
    """The table's notes: what a certificate guarantees, and the local minima by id."""
    local = table.loc[table["local_minimum"], "sample_id"].tolist()
    shown = ", ".join(str(i) for i in local[:20]) + (" ..." if len(local) > 20 else "")
    return [
        f"{len(table)} converged of {n_dataset} dataset samples certified "
        "(cablefk.physics.certify: the SOCP + 4x4 SDP relaxation of eq. 5 over conv SO(3), "
        "branch and bound over unit quaternions where its gap exceeds the tolerance).",
        f"certified: the pose fits its lengths within {params.fit_tol * 1e6:g} um and its COM "
        f"height lies within {params.tol * 1e6:g} um (certify.tol_m) of a proved lower bound; "
        "the bound comes from the dual side with the solver's residuals accounted for, so it "
        "does not rest on the solver's tolerances. tied: the height is proved but the "
        "relaxation's optimal face holds more than one rotation (or the minimum is neutral).",
        f"gap values in um (value_um); budgets: {params.max_nodes} nodes, "
        f"{params.max_seconds:g} s per sample.",
        "local minima (dataset rest pose more than certify.tol_m above the certified lower "
        f"bound): {len(local)}" + (f", sample ids {shown}" if local else ""),
    ]


def uniqueness_agreement(sets: pd.DataFrame, certs: Sequence[Certificate]) -> pd.DataFrame:
    """Per-set verdicts from certificates beside the multi-start verdicts of the uniqueness
    study (``sets``: its ``unique_lowest`` and ``lowest_position_unique`` columns), as an
    agreement table: ``verdict, multistart, certificate, sets``."""
    if len(sets) != len(certs):
        raise ValueError("uniqueness_agreement: sets and certificates differ in length")
    cert_pose = np.array([c.status == "certified" for c in certs])
    cert_pos = np.array([bool(c.unique_position) for c in certs])
    rows = []
    for verdict, multi, cert in (("unique lowest pose", sets["unique_lowest"].to_numpy(bool),
                                  cert_pose),
                                 ("unique lowest COM position",
                                  sets["lowest_position_unique"].to_numpy(bool), cert_pos)):
        for m_val in (True, False):
            for c_val in (True, False):
                rows.append((verdict, "unique" if m_val else "not unique",
                             "unique" if c_val else "not proved unique",
                             int(np.sum((multi == m_val) & (cert == c_val)))))
    return pd.DataFrame(rows, columns=["verdict", "multistart", "certificate", "sets"])


def uniqueness_sets(sets: pd.DataFrame, certs: Sequence[Certificate]) -> pd.DataFrame:
    """The per-set certificate columns to join the study's table (heights in m)."""
    return pd.DataFrame({
        "sample_id": sets["sample_id"].to_numpy(),
        "certificate": [c.status for c in certs],
        "certified_unique_position": [c.unique_position for c in certs],
        "position_spread_m": [c.position_spread for c in certs],
        "lower_bound_m": [c.lower_bound for c in certs],
        "multistart_minus_bound_m": sets["z"].to_numpy(float)
        - np.array([c.lower_bound for c in certs])})


def uniqueness_notes(sets: pd.DataFrame, certs: Sequence[Certificate],
                     params: CertifyParams) -> list[str]:
    """Notes of the agreement table: counts of agreeing verdicts and the bound check."""
    pose = int(np.sum(sets["unique_lowest"].to_numpy(bool)
                      == np.array([c.status == "certified" for c in certs])))
    pos = int(np.sum(sets["lowest_position_unique"].to_numpy(bool)
                     == np.array([bool(c.unique_position) for c in certs])))
    solved = [c for c in certs if c.solved]
    below = int(np.sum(sets["z"].to_numpy(float)
                       < np.array([c.lower_bound for c in certs]) - 1e-12))
    return [
        f"{len(certs)} length sets; {len(solved)} certified or tied; the pose verdicts agree "
        f"in {pose}, the COM-position verdicts in {pos}.",
        "certificate 'unique' (pose): the root relaxation's optimum is one rotation (second "
        f"eigenvalue below {params.rank_tol:g} of the first) and the height is proved within "
        f"{params.tol * 1e6:g} um; 'not proved unique' otherwise (tied, or uncertified).",
        "certificate 'unique' (COM position): every relaxed pose at most 1 nm above the certified "
        f"pose has its COM within {params.position_tol * 1e3:g} mm of it, bounded from the "
        "dual side (four more convex programs per set).",
        f"multi-start minima below the certified lower bound (must be 0): {below}.",
    ]


def timing(table: pd.DataFrame, wall_s: float, workers: int) -> pd.DataFrame:
    """Timing of the dataset's certification: per-sample quantiles and the wall time."""
    t = table["seconds"].to_numpy(float) * 1e3
    root = table["nodes"].to_numpy() == 1
    rows = [("samples", float(len(table)), "count"),
            ("workers", float(workers), "count"),
            ("wall time", wall_s, "s"),
            ("per sample, median", float(np.median(t)), "ms"),
            ("per sample, p99", float(np.percentile(t, 99)), "ms"),
            ("root-certified sample, median", float(np.median(t[root])) if root.any()
             else np.nan, "ms"),
            ("branch-and-bound sample, median", float(np.median(t[~root])) if (~root).any()
             else np.nan, "ms")]
    return pd.DataFrame(rows, columns=["quantity", "value", "unit"])
