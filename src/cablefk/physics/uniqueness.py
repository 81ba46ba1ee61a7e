"""The uniqueness study: is the lowest equilibrium of a length set unique (claim C3)?

For many length sets :func:`uniqueness_study` counts the distinct local minima of eq. 5 found
from many starts, and releases the simulated EE from random poses inside the workspace to see
where it comes to rest.

Units SI: m, rad.
"""

from __future__ import annotations

import concurrent.futures
import dataclasses
from collections.abc import Callable
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from cablefk.model.counts import is_count
from cablefk.model.robot import Robot, rotation
from cablefk.physics import statics

FloatArray = NDArray[np.float64]


# --------------------------------------------------------------------------- release poses
def _max_step(centres: FloatArray, radii: FloatArray, c0: FloatArray, d: FloatArray) -> float:
    """Largest ``t >= 0`` with ``||c0 + t d - p_i|| <= r_i`` for all i (``c0`` inside)."""
    w = c0 - centres
    bq = w @ d
    disc = bq**2 - (np.einsum("ij,ij->i", w, w) - radii**2)
    return float(np.min(-bq + np.sqrt(np.maximum(disc, 0.0))))


def random_poses_inside(robot: Robot, lengths: ArrayLike, count: int, rng: np.random.Generator,
                        angle_limit: float, max_tries: int = 50) -> FloatArray:
    """``(count, 6)`` random poses with every cable no longer than its length.

    Angles are uniform in ``[-angle_limit, angle_limit]`` (rad). The position is the lowest
    point at that orientation (the SOCP optimum) moved a uniform fraction of the way to the
    workspace boundary along a random direction, so cables are slack or just taut.

    Raises:
        ValueError: if no orientation tried admits a position (lengths outside the workspace).
    """
    lengths = robot.check_lengths(lengths)
    solver = statics.socp_solver(robot, "clarabel")
    poses: list[FloatArray] = []
    for _ in range(count * max_tries):
        if len(poses) == count:
            break
        angles = rng.uniform(-angle_limit, angle_limit, 3)
        rot = rotation(angles)
        res = solver.solve(lengths, rot, tensions=False)
        direction = rng.normal(size=3)
        fraction = rng.uniform()
        if res.status != statics.OPTIMAL:
            continue
        direction /= np.linalg.norm(direction)
        centres = robot.anchors - robot.attachments @ rot.T
        step = _max_step(centres, lengths, res.position, direction)
        poses.append(np.r_[res.position + fraction * max(step, 0.0) * direction, angles])
    if len(poses) < count:
        raise ValueError(f"lengths: only {len(poses)} of {count} random orientations within "
                         f"{np.rad2deg(angle_limit):.0f} deg admit a position")
    return np.array(poses)


# --------------------------------------------------------------------------- uniqueness
@dataclasses.dataclass(frozen=True)
class UniquenessSettings:
    """Settings of :func:`uniqueness_study`.

    Attributes:
        starts: eq. 5 SLSQP starts per length set.
        releases: simulated releases per length set.
        release_angle: release angles uniform in ``+-release_angle``, rad.
        workspace_angle: minima with all angles within this are inside the workspace, rad.
        match_tol: a rest pose within this distance (COM and attachment points, m) of a
            minimum has come to rest at it.
        match_margin: a rest pose whose distance to the nearest minimum lies within this
            factor of ``match_tol`` (either side) is a near-tie of that classification:
            counted as usual, and also reported as a near-tie (ratio, > 1).
    """

    starts: int = 50
    releases: int = 10
    release_angle: float = np.pi / 4
    workspace_angle: float = np.pi / 4
    match_tol: float = 5e-4
    match_margin: float = 2.0

    def __post_init__(self) -> None:
        if not is_count(self.starts, 1) or not is_count(self.releases, 0):
            raise ValueError(f"uniqueness.starts must be an integer >= 1 and uniqueness.releases "
                             f"an integer >= 0, got starts={self.starts!r}, "
                             f"releases={self.releases!r}")
        if not self.match_tol > 0:
            raise ValueError("uniqueness.match_tol_m: must be positive")
        if not self.match_margin > 1:
            raise ValueError("uniqueness.match_margin: must be a ratio > 1, e.g. 2")


#: ``settler_factory(robot) -> object with .settle(lengths, initial_pose=...)`` returning a
#: result with ``.pose`` (6,) and ``.converged`` (cablefk.physics.sim.SettleResult by contract).
SettlerFactory = Callable[[Robot], Any]


def study_length_set(robot: Robot, lengths: ArrayLike, seed: np.random.SeedSequence,
                     settings: UniquenessSettings, params: statics.StaticsParams,
                     settler: Any | None) -> dict[str, Any]:
    """Distinct minima of eq. 5 and simulated rest poses for one length set (one table row)."""
    lengths = robot.check_lengths(lengths)
    start_seed, release_seed = seed.spawn(2)
    eq = statics.lowest_equilibrium(robot, lengths, starts=settings.starts,
                                    seed=np.random.default_rng(start_seed), params=params)
    row: dict[str, Any] = {"status": eq.status, "n_converged": eq.n_converged,
                           "n_local_minima": eq.n_local_minima,
                           "unique_lowest": eq.unique_lowest}
    row |= dict(zip(["x", "y", "z", "alpha", "beta", "gamma"], eq.pose, strict=True))
    inside = np.all(np.abs(eq.minima[:, 3:]) <= settings.workspace_angle, axis=1)
    row["n_minima_in_workspace"] = int(inside.sum())
    row["lowest_in_workspace"] = bool(inside[0]) if len(inside) else False
    row["n_taut"] = int(eq.taut.sum())
    row["height_gap_m"] = (eq.minima[1, 2] - eq.minima[0, 2]) if eq.n_local_minima > 1 \
        else np.nan
    # Minima tied in height with the lowest may still share its COM (the EE turning about a
    # line through the COM, e.g. two diagonal attachments coplanar with it): the position is
    # then unique although the pose is not.
    tied = eq.minima[:, 2] - eq.minima[0, 2] <= params.minima_height_tol if eq.n_local_minima \
        else np.zeros(0, bool)
    # A start "ends at the lowest" when it ends at any minimum tied with it: which of tied
    # minima sorts first is floating-point noise (another CPU sorts them the other way).
    row["basin_share_lowest"] = (float(eq.minima_counts[tied].sum()) / eq.n_converged
                                 if eq.n_converged else 0.0)
    # No minimum (infeasible or failed lengths): no spread, and no unique position.
    spread = np.linalg.norm(eq.minima[tied, :3] - eq.minima[0, :3], axis=1) \
        if eq.n_local_minima else np.zeros(0)
    row["lowest_position_unique"] = bool(eq.n_local_minima) and bool(
        np.all(spread < params.minima_tol))
    row["n_tied_lowest"] = int(tied.sum())
    row["wrench_residual_n"] = eq.residual
    # The paper's geometric argument (Fig. 5): the COM rests at the lowest point of the shell
    # intersection. The lowest point of the outer balls (L_i + |b_i|) is only a lower bound:
    # each cable may use its own EE orientation there. How far below the rest COM is it?
    bound = statics.outer_ball_lowest_point(robot, lengths, tensions=False)
    row["shell_lowest_gap_m"] = float(eq.pose[2] - bound.position[2])
    row["shell_lowest_distance_m"] = float(np.linalg.norm(eq.pose[:3] - bound.position))
    family = int(tied.sum()) > 1 and row["lowest_position_unique"]
    row |= _releases(robot, lengths, eq, tied, np.random.default_rng(release_seed), settings,
                     settler, family=family)
    return row


def _releases(robot: Robot, lengths: FloatArray, eq: statics.EquilibriumResult,
              tied: NDArray[np.bool_], rng: np.random.Generator, settings: UniquenessSettings,
              settler: Any | None, family: bool = False) -> dict[str, Any]:
    """Release the simulated EE from random poses; where does it come to rest?

    ``tied`` ``(k,)`` marks the minima tied in height with the lowest (within the statics
    height tolerance): a rest at any of them is at the lowest potential energy. Which of the
    tied minima the solver lists first is decided by noise-level height differences (1e-14 m),
    so counting only the first would let a 1e-12 change of an input move releases between
    "at the lowest" and "at another minimum".

    ``family``: the tied minima share the lowest COM (the EE turns about it without raising
    it): they are points the starts happened to stop at on one continuous family of rest
    poses, so how many there are and where depends on noise (measured: 6 or 5 with one or
    two BLAS threads). A rest is then at the lowest when its COM is (potential energy is the
    COM's height), and the near-tie test uses the COM distance, not the distance to the
    nearest sampled member of the family.
    """
    out: dict[str, Any] = {"n_releases": 0, "n_release_converged": 0, "n_release_at_lowest": 0,
                           "n_release_at_lowest_position": 0, "n_release_at_other_minimum": 0,
                           "n_release_near_match_tol": 0, "release_max_distance_m": np.nan,
                           "release_max_com_distance_m": np.nan}
    if settler is None or settings.releases == 0 or eq.status != statics.OPTIMAL:
        return out
    poses = random_poses_inside(robot, lengths, settings.releases, rng, settings.release_angle)
    distances, com_distances = [], []
    for pose in poses:
        res = settler.settle(lengths, initial_pose=pose)
        out["n_releases"] += 1
        if not bool(res.converged) or not np.all(np.isfinite(res.pose)):
            continue
        out["n_release_converged"] += 1
        d = statics.pose_distance(robot, np.asarray(res.pose), eq.minima)
        distances.append(float(d[tied].min()))
        com_distances.append(float(np.linalg.norm(np.asarray(res.pose)[:3] - eq.pose[:3])))
        out["n_release_at_lowest_position"] += int(com_distances[-1] < settings.match_tol)
        at_lowest = com_distances[-1] if family else distances[-1]
        other = d[~tied].min() if family and np.any(~tied) else (np.inf if family else d.min())
        if at_lowest < settings.match_tol:
            out["n_release_at_lowest"] += 1
        elif other < settings.match_tol:
            out["n_release_at_other_minimum"] += 1
        # Each of the classifications above compares a distance with match_tol.
        ratios = np.array([other, at_lowest, com_distances[-1]]) / settings.match_tol
        margin = settings.match_margin
        out["n_release_near_match_tol"] += int(np.any((ratios > 1 / margin) & (ratios < margin)))
    if distances:
        out["release_max_distance_m"] = float(np.max(distances))
        out["release_max_com_distance_m"] = float(np.max(com_distances))
    return out


# One robot and settler per worker process, built once (MuJoCo models do not cross processes).
_WORKER: dict[str, Any] = {}


def _init_worker(robot: Robot, settings: UniquenessSettings, params: statics.StaticsParams,
                 factory: SettlerFactory | None) -> None:
    _WORKER.update(robot=robot, settings=settings, params=params,
                   settler=None if factory is None else factory(robot))


def _worker_task(task: tuple[FloatArray, np.random.SeedSequence]) -> dict[str, Any]:
    lengths, seed = task
    return study_length_set(_WORKER["robot"], lengths, seed, _WORKER["settings"],
                            _WORKER["params"], _WORKER["settler"])


def uniqueness_study(robot: Robot, length_sets: ArrayLike, seed: np.random.SeedSequence,
                     settings: UniquenessSettings, params: statics.StaticsParams,
                     settler_factory: SettlerFactory | None, workers: int = 1,
                     progress: Callable[[Any], Any] | None = None) -> pd.DataFrame:
    """One row per length set (see :func:`study_length_set`), ``set_id`` in input order.

    Each set gets its own child seed, so the table does not depend on ``workers`` or on the
    order the processes finish in.

    Args:
        length_sets: ``(m, n)`` cable lengths, m.
        settler_factory: builds the simulated robot once per process (picklable when
            ``workers > 1``); ``None`` skips the releases.
        workers: processes (1 = run here).
        progress: optional wrapper of the result iterator (e.g. ``tqdm``).
    """
    sets = robot.check_lengths(np.atleast_2d(length_sets), "length_sets")
    if sets.ndim != 2:
        raise ValueError(f"length_sets: expected shape (m, n), got {sets.shape}")
    tasks = list(zip(sets, seed.spawn(len(sets)), strict=True))
    wrap = progress or (lambda it: it)
    init = (robot, settings, params, settler_factory)
    if workers <= 1:
        _init_worker(*init)
        rows = [_worker_task(t) for t in wrap(tasks)]
    else:
        with concurrent.futures.ProcessPoolExecutor(max_workers=workers, initializer=_init_worker,
                                                    initargs=init) as pool:
            rows = list(wrap(pool.map(_worker_task, tasks, chunksize=4)))
    frame = pd.DataFrame(rows)
    frame.insert(0, "set_id", np.arange(len(sets)))
    for i in range(robot.n_cables):
        frame.insert(1 + i, f"l{i + 1}", sets[:, i])
    return frame


def summarise_uniqueness(table: pd.DataFrame, settings: UniquenessSettings) -> pd.DataFrame:
    """The evidence table: one ``id, quantity, value, share_pct`` row per finding.

    ``id`` is a short stable key (for the comparison with the paper), ``share_pct`` the value
    as a percentage of the count it is a share of (empty when it is not a share).
    """
    ok = table[table["status"] == statics.OPTIMAL]
    sets = len(table)
    multi = ok[ok["n_local_minima"] > 1]
    rel = int(table["n_releases"].sum())
    conv = int(table["n_release_converged"].sum())
    # The gap of a second minimum tied with the lowest (within the height tolerance) is solver
    # noise (1e-11 m): such a gap is reported as a tie, 0, not as its noise digits.
    tied = multi["n_tied_lowest"] > 1
    gaps_mm = 1e3 * multi["height_gap_m"].where(~tied, 0.0)
    untied_mm = 1e3 * multi.loc[~tied, "height_gap_m"]

    def mean_or_nan(values: pd.Series, scale: float = 1.0) -> float:
        return scale * float(values.mean()) if len(values) else np.nan

    rows = [
        ("length_sets", "length sets", sets, None),
        ("sets_solved", "sets with an equilibrium found", len(ok), sets),
        ("starts_per_set", "eq. 5 starts per set", settings.starts, None),
        ("sets_one_minimum", "sets with exactly one local minimum",
         int((ok["n_local_minima"] == 1).sum()), len(ok)),
        ("sets_several_minima", "sets with two or more local minima", len(multi), len(ok)),
        ("most_minima", "most local minima in one set",
         int(ok["n_local_minima"].max()) if len(ok) else 0, None),
        ("sets_one_minimum_in_workspace", "sets with one local minimum inside the angle limit",
         int((ok["n_minima_in_workspace"] == 1).sum()), len(ok)),
        ("sets_unique_lowest", "sets whose lowest minimum is unique (no tie in height)",
         int(ok["unique_lowest"].sum()), len(ok)),
        ("sets_unique_lowest_position", "sets whose lowest COM position is unique",
         int(ok["lowest_position_unique"].sum()), len(ok)),
        ("sets_tied_lowest", "sets whose lowest minimum is a near-tie (another within the "
         "height tolerance)", int((ok["n_tied_lowest"] > 1).sum()), len(ok)),
        ("median_gap_mm", "median height gap to the second minimum (0: a tie, within the "
         "height tolerance), mm", float(np.median(gaps_mm)) if len(multi) else np.nan, None),
        ("smallest_gap_mm", "smallest height gap to the second minimum (0: a tie), mm",
         float(gaps_mm.min()) if len(multi) else np.nan, None),
        ("smallest_untied_gap_mm", "smallest height gap to a second minimum that is not a tie, "
         "mm", float(untied_mm.min()) if len(untied_mm) else np.nan, None),
        ("basin_share_lowest_pct", "mean share of starts ending at the lowest minimum (or one "
         "tied with it), %",
         mean_or_nan(ok["basin_share_lowest"], 100.0), None),
        ("shell_lowest_gap_median_mm", "median height of the rest COM above the lowest point "
         "of the outer shells (eq. 6), mm", float(1e3 * ok["shell_lowest_gap_m"].median())
         if len(ok) else np.nan, None),
        ("shell_lowest_gap_max_mm", "largest height of the rest COM above the lowest point of "
         "the outer shells, mm", float(1e3 * ok["shell_lowest_gap_m"].max())
         if len(ok) else np.nan, None),
        ("releases", "simulated releases", rel, None),
        ("releases_settled", "releases that settled", conv, rel),
        ("releases_at_lowest", "releases at rest at the lowest minimum (or one tied with it)",
         int(table["n_release_at_lowest"].sum()), conv),
        ("releases_at_tied_lowest", "of these, in sets whose lowest is a near-tie",
         int(table.loc[table["n_tied_lowest"] > 1, "n_release_at_lowest"].sum()), conv),
        ("releases_near_match_tol", f"releases at rest within a factor "
         f"{settings.match_margin:g} of the match tolerance of a minimum (near-ties)",
         int(table["n_release_near_match_tol"].sum()), conv),
        ("releases_at_lowest_position", "releases at rest at the lowest COM position",
         int(table["n_release_at_lowest_position"].sum()), conv),
        ("releases_at_other_minimum", "releases at rest at another local minimum",
         int(table["n_release_at_other_minimum"].sum()), conv),
        ("releases_elsewhere", "releases at rest at no minimum eq. 5 found",
         conv - int(table["n_release_at_lowest"].sum())
         - int(table["n_release_at_other_minimum"].sum()), conv),
        ("largest_rest_distance_mm", "largest rest distance from the lowest minimum, mm",
         1e3 * float(table["release_max_distance_m"].max()) if conv else np.nan, None),
        ("largest_rest_com_distance_mm", "largest rest COM distance from the lowest, mm",
         1e3 * float(table["release_max_com_distance_m"].max()) if conv else np.nan, None),
    ]
    return pd.DataFrame([{"id": key, "quantity": name, "value": float(value),
                          "share_pct": 100.0 * value / of if of else np.nan}
                         for key, name, value, of in rows])
