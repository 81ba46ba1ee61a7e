"""The verdict on the uniqueness of the lowest equilibrium (claim C3), as plain text.

The numbers come from :func:`cablefk.physics.uniqueness.uniqueness_study`; this module only
words them, for the notes under reports/uniqueness.md.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd


def pct(part: int, whole: int) -> str:
    """``"part of whole (x.x %)"``; 0 % when ``whole`` is 0."""
    return f"{part} of {whole} ({100 * part / max(whole, 1):.1f} %)"


def verdict(table: pd.DataFrame, cfg: Mapping[str, Any], limit_deg: float) -> str:
    """Plain statements of the evidence for and against claim C3, from the numbers.

    Args:
        table: one row per length set, as :func:`cablefk.physics.uniqueness.uniqueness_study`
            returns it (``status``, ``n_local_minima``, ``n_minima_in_workspace``,
            ``unique_lowest``, ``lowest_position_unique``, ``n_release_converged``,
            ``n_release_at_lowest``, ``n_release_at_lowest_position``, ``shell_lowest_gap_m``).
        cfg: the ``uniqueness`` config section (``starts``, ``start_angle_deg``, ``releases``,
            ``release_angle_deg``, ``match_tol_m``).
        limit_deg: the workspace angle limit, deg.
    """
    ok = table[table["status"] == "optimal"]
    n = len(ok)
    one = int((ok["n_local_minima"] == 1).sum())
    one_ws = int((ok["n_minima_in_workspace"] == 1).sum())
    unique = int(ok["unique_lowest"].sum())
    unique_pos = int(ok["lowest_position_unique"].sum())
    conv = int(table["n_release_converged"].sum())
    at_low = int(table["n_release_at_lowest"].sum())
    at_pos = int(table["n_release_at_lowest_position"].sum())
    lines = [
        f"{len(table)} length sets drawn at random (seeded) from the kept dataset samples; for "
        f"each, eq. 5 by SLSQP from {cfg['starts']} starts with angles uniform in "
        f"+-{cfg['start_angle_deg']:g} deg (no angle bound on the optimiser: the physical rest "
        f"pose), and {cfg['releases']} simulated releases from random poses inside the "
        f"workspace (angles within +-{cfg['release_angle_deg']:g} deg, every cable within its "
        f"length). Minima are distinct when a COM or attachment point differs by more than the "
        f"statics tolerance; a release is at a minimum within {1e3 * cfg['match_tol_m']:g} mm.",
        "",
        f"- Local minima: {pct(one, n)} sets have exactly one; {pct(one_ws, n)} have exactly "
        f"one with every angle within +-{limit_deg:g} deg.",
        f"- The lowest pose is unique (no other minimum within the height tolerance) in "
        f"{pct(unique, n)} sets; the lowest COM position is unique in {pct(unique_pos, n)}.",
    ]
    if conv:
        lines.append(f"- Releases: {pct(at_low, conv)} settled releases came to rest at the "
                     f"lowest pose, {pct(at_pos, conv)} at the lowest COM position.")
    ws_multi = int((ok["n_minima_in_workspace"] > 1).sum())
    ties = n - unique
    pos_holds = unique_pos == n and (conv == 0 or at_pos == conv)
    pose_holds = ws_multi == 0 and ties == 0 and (conv == 0 or at_low == conv)
    lines += [
        "",
        f"**COM position: evidence {'for' if pos_holds else 'against'} the paper's claim** "
        "that the FK solution is unique: " + (
            "in every set the lowest COM position is unique and every release came to rest "
            "there." if pos_holds else "some sets have two lowest COM positions or releases "
            "that came to rest at another one."),
        "",
        f"**Full pose: evidence {'for' if pose_holds else 'against'} the claim**: " + (
            "no set has a second local minimum within the angle limit or a tie with the lowest, "
            "and every release came to rest at the lowest pose." if pose_holds else
            f"{ws_multi} sets have two or more local minima within the angle limit; {ties} "
            f"have a lowest pose tied in height with another one (the EE can turn without "
            f"raising its COM, for instance about the line of two diagonal attachments that "
            f"passes through the COM, when only those two cables are taut), and "
            f"{conv - at_low} releases came to rest at another orientation; see "
            f"results/uniqueness_sets.parquet."),
    ]
    if n:
        lines += ["", f"The lowest point of the intersection of the outer shells (eq. 6, radius "
                  f"l + b; the paper's Fig. 5 argument) lies "
                  f"{1e3 * ok['shell_lowest_gap_m'].median():.3g} mm (median; at most "
                  f"{1e3 * ok['shell_lowest_gap_m'].max():.3g} mm) below the rest COM: a lower "
                  f"bound, since there each cable may see its own EE orientation. The rest "
                  f"pose is the lowest point over poses with one common orientation (eq. 5)."]
    if one < n:
        lines += ["", "Local minima outside the angle limit (twisted or strongly tilted poses) "
                  "exist for some sets: eq. 5 without the angle bound is not convex."]
    return "\n".join(lines)
