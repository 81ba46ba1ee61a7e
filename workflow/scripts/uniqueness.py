"""Uniqueness study of the lowest equilibrium (the paper's claim C3), on dataset length sets.

For random kept dataset samples: eq. 5 from many starts (distinct local minima, is the lowest
unique?) and the simulated EE released from random poses inside the workspace (does it come
to rest at the lowest minimum?).
"""

import dataclasses
import functools
import sys

import numpy as np
import pandas as pd
from tqdm import tqdm

from cablefk import files
from cablefk.data import dataset
from cablefk.model.robot import Robot
from cablefk.physics import sim, statics, uniqueness

#: Stage id of this study in the seed tree: SeedSequence([config seed, STAGE]).
STAGE = 401


def pct(part: int, whole: int) -> str:
    return f"{part} of {whole} ({100 * part / max(whole, 1):.1f} %)"


def verdict(table: pd.DataFrame, cfg: dict, limit_deg: float) -> str:
    """Plain statements of the evidence, from the numbers."""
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


def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    cfg = sm.params.uniqueness
    params = statics.StaticsParams.from_config(sm.params.statics)
    params = dataclasses.replace(params, start_angle=float(np.deg2rad(cfg["start_angle_deg"])))
    limit = float(np.deg2rad(sm.params.angle_limit_deg))
    settings = uniqueness.UniquenessSettings(
        starts=int(cfg["starts"]), releases=int(cfg["releases"]),
        release_angle=float(np.deg2rad(cfg["release_angle_deg"])), workspace_angle=limit,
        match_tol=float(cfg["match_tol_m"]))
    frame = pd.read_parquet(sm.input.dataset)
    rows = np.flatnonzero(dataset.kept_mask(frame, sm.params.angle_limit_deg))
    seed = np.random.SeedSequence([int(sm.params.seed), STAGE])
    pick_seed, study_seed = seed.spawn(2)
    count = min(int(cfg["n_length_sets"]), len(rows))
    chosen = np.sort(np.random.default_rng(pick_seed).choice(rows, size=count, replace=False))
    lengths = frame[dataset.length_columns(robot.n_cables)].to_numpy(float)[chosen]
    factory = functools.partial(sim.Settler, params=sim.SimParams.from_config(sm.params.sim))
    table = uniqueness.uniqueness_study(
        robot, lengths, study_seed, settings, params, factory, workers=sm.threads,
        progress=lambda it: tqdm(it, total=count, file=sys.stderr, desc="uniqueness",
                                 mininterval=10))
    table.insert(1, "sample_id", dataset.sample_ids(frame)[chosen])
    files.write_parquet(table, sm.output.sets)
    summary = uniqueness.summarise_uniqueness(table, settings)
    files.write_table(summary, sm.output.csv, md_path=sm.output.md,
                   title="Uniqueness of the lowest equilibrium (claim C3)",
                   notes=verdict(table, cfg, sm.params.angle_limit_deg))


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
