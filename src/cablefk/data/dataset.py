"""The dataset's table, defined once: its columns, the kept rule, the arrays the learners take.

Every stage that reads ``results/dataset.parquet`` (or a table of the same shape, such as the
off-manifold samples) goes through this module, so "kept" means one thing everywhere.

Columns, in order (:func:`columns`): ``l1..ln`` (m), ``x, y, z`` (m), ``alpha, beta, gamma``
(rad, read off the rotation), ``n_taut``, ``tension1..n`` (N), ``converged``, ``residual``
(:class:`cablefk.physics.sim.SettleResult`), ``neutral``, ``steps``, ``status``, ``sweep``,
``commanded_x, commanded_y, commanded_z`` (m) and ``split`` (one of :data:`SPLITS`).

The kept rule (:func:`kept_mask`): the sample converged, its lengths and pose are finite, and
every angle satisfies ``|angle| <= radians(angle_limit_deg)``, with no slack. The limit is
always given in degrees, as the config key ``angle_limit_deg`` is.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from cablefk.model.robot import Robot

FloatArray = NDArray[np.float64]

#: Pose columns of the dataset (m and rad), also the outputs of the FK model, in order.
POSE_COLUMNS = ("x", "y", "z", "alpha", "beta", "gamma")
#: Values of the ``split`` column: kept samples are train, test or spare; the rest dropped.
SPLITS = ("train", "test", "spare", "dropped")


def length_columns(n: int) -> list[str]:
    """Cable-length columns ``l1..ln`` of the dataset (m)."""
    return [f"l{i + 1}" for i in range(n)]


def tension_columns(n: int) -> list[str]:
    """Tension columns ``tension1..n`` of the dataset (N)."""
    return [f"tension{i + 1}" for i in range(n)]


def columns(n_cables: int) -> list[str]:
    """Column names of the dataset table of an ``n_cables`` robot, in order."""
    return (length_columns(n_cables) + list(POSE_COLUMNS) + ["n_taut"]
            + tension_columns(n_cables)
            + ["converged", "residual", "neutral", "steps", "status", "sweep",
               "commanded_x", "commanded_y", "commanded_z", "split"])


def n_cables(frame: pd.DataFrame) -> int:
    """Number of cables of a dataset frame (its ``l1..ln`` columns, which must be contiguous)."""
    n = sum(1 for c in frame.columns if str(c).startswith("l") and str(c)[1:].isdigit())
    if n == 0:
        raise ValueError("dataset: no cable-length columns l1..ln")
    missing = sorted(set(length_columns(n)) - set(frame.columns))
    if missing:
        raise ValueError(f"dataset: cable-length columns are not l1..l{n}: missing {missing}")
    return n


def sample_ids(frame: pd.DataFrame) -> NDArray[np.int_]:
    """Stable sample ids: the ``sample_id`` column if the dataset has one, else the row."""
    if "sample_id" in frame:
        return frame["sample_id"].to_numpy()
    return np.arange(len(frame))


def converged_mask(frame: pd.DataFrame) -> NDArray[np.bool_]:
    """``(m,)`` rows that settled (``converged``, when the column exists) with a finite pose."""
    ok = (frame["converged"].to_numpy(dtype=bool) if "converged" in frame
          else np.ones(len(frame), dtype=bool))
    return ok & np.all(np.isfinite(frame[list(POSE_COLUMNS)].to_numpy(dtype=float)), axis=1)


def kept_mask(frame: pd.DataFrame, angle_limit_deg: float) -> NDArray[np.bool_]:
    """``(m,)`` the kept samples: converged, finite, every angle within ``angle_limit_deg``.

    The one definition of "kept" (module docstring); ``angle_limit_deg`` in degrees.
    """
    limit = math.radians(float(angle_limit_deg))
    angles = frame[list(POSE_COLUMNS[3:])].to_numpy(dtype=float)
    lengths = frame[length_columns(n_cables(frame))].to_numpy(dtype=float)
    with np.errstate(invalid="ignore"):
        inside = np.all(np.abs(angles) <= limit, axis=1)
    return converged_mask(frame) & inside & np.all(np.isfinite(lengths), axis=1)


def row_mask(frame: pd.DataFrame, split: str | None = None,
         angle_limit_deg: float | None = None) -> NDArray[np.bool_]:
    """``(m,)`` rows of ``split`` (all splits if None) that are kept.

    With ``angle_limit_deg`` None the angle test is left out (the train and test splits hold
    kept samples only, by construction); convergence and finiteness are always required.
    """
    mask = np.ones(len(frame), dtype=bool)
    if split is not None:
        if "split" not in frame.columns:
            raise ValueError("dataset: no 'split' column")
        if split not in SPLITS:
            raise ValueError(f"split: expected one of {SPLITS}, got {split!r}")
        mask &= (frame["split"] == split).to_numpy()
    if angle_limit_deg is None:
        lengths = frame[length_columns(n_cables(frame))].to_numpy(dtype=float)
        return mask & converged_mask(frame) & np.all(np.isfinite(lengths), axis=1)
    return mask & kept_mask(frame, angle_limit_deg)


def dataset_arrays(frame: pd.DataFrame, split: str | None = None,
                   angle_limit_deg: float | None = None) -> tuple[FloatArray, FloatArray]:
    """Lengths ``(m, n)`` (m) and poses ``(m, 6)`` (m, rad) of the rows of :func:`row_mask`."""
    mask = row_mask(frame, split, angle_limit_deg)
    L = frame[length_columns(n_cables(frame))].to_numpy(dtype=float)[mask]
    P = frame[list(POSE_COLUMNS)].to_numpy(dtype=float)[mask]
    return L, P


def pick_example(frame: pd.DataFrame, robot: Robot, angle_limit_deg: float,
                 row: int | None = None, fraction: Sequence[float] = (0.3, 0.3, 0.5)) -> int:
    """Row index of the example of Figs. 4-5.

    ``row`` if given; otherwise, among the kept samples with every cable taut, the one whose
    rest position is nearest the point at ``fraction`` (per axis, 0 = lowest, 1 = highest)
    of their bounding box: a generic, off-centre pose of any robot.
    """
    if row is not None:
        if not 0 <= row < len(frame):
            raise ValueError(f"workspace.example_row: {row} is outside the dataset "
                             f"(0..{len(frame) - 1})")
        return int(row)
    frac = np.asarray(fraction, dtype=float)
    if frac.shape != (3,) or np.any((frac < 0) | (frac > 1)):
        raise ValueError(f"workspace.example_fraction: expected 3 numbers in [0, 1], "
                         f"got {fraction}")
    mask = kept_mask(frame, angle_limit_deg)
    if "n_taut" in frame:
        all_taut = mask & (frame["n_taut"].to_numpy() == robot.n_cables)
        mask = all_taut if all_taut.any() else mask
    if not mask.any():
        raise ValueError("dataset: no converged sample within the angle limit to draw")
    idx = np.flatnonzero(mask)
    pos = frame[list(POSE_COLUMNS[:3])].to_numpy(dtype=float)[idx]
    target = pos.min(axis=0) + frac * (pos.max(axis=0) - pos.min(axis=0))
    return int(idx[np.argmin(np.linalg.norm(pos - target, axis=1))])


def rest_distances(df: pd.DataFrame) -> FloatArray:
    """``(k,)`` distance (m) of each converged sample's rest position from its commanded point.
    """
    conv = converged_mask(df)
    rest = df.loc[conv, ["x", "y", "z"]].to_numpy(dtype=float)
    cmd = df.loc[conv, ["commanded_x", "commanded_y", "commanded_z"]].to_numpy(dtype=float)
    return np.linalg.norm(rest - cmd, axis=1)


def check_reach(df: pd.DataFrame, far_m: float, max_share: float) -> None:
    """Refuse a dataset where more than ``max_share`` of the converged samples rest farther
    than ``far_m`` (m) from their commanded point: the robot cannot hold the EE where the
    sweeps command it (e.g. anchors below the sweep box, where every rest pose mirrors its
    command), so a model trained on it would learn another workspace than the one asked for.

    Raises:
        ValueError: naming ``robot`` and ``sweeps``, the share, the distances and the keys.
    """
    d = rest_distances(df)
    if d.size == 0:
        return  # no converged sample: the split refuses the dataset, saying so
    far = int(np.sum(d > far_m))
    share = far / d.size
    if share > max_share:
        raise ValueError(
            f"robot, sweeps: {far} of {d.size} converged samples ({100 * share:.1f} %) rest "
            f"farther than dataset.reach_far_m = {far_m * 1e3:g} mm from their commanded point "
            f"(median {np.median(d) * 1e3:.1f} mm, max {d.max() * 1e3:.1f} mm), more than "
            f"dataset.reach_max_share = {100 * max_share:g} %: the robot cannot hold the "
            "end-effector where the sweeps command it (anchors below or beside the sweep box?); "
            "move robot.anchors or the sweeps bounds, or raise the two keys if this is meant")


def summary(df: pd.DataFrame, angle_limit_deg: float, n_cables: int,
            far_m: float | None = None) -> pd.DataFrame:
    """``reports/dataset_summary`` rows ``quantity, value, unit`` of a merged dataset; with
    ``far_m`` (m, ``dataset.reach_far_m``) also the reachability rows (:func:`check_reach`)."""
    conv = df["converged"].to_numpy(dtype=bool)
    keep = kept_mask(df, angle_limit_deg)
    rows: list[tuple[str, float, str]] = [
        ("samples made (commanded)", len(df), "samples"),
        ("sweeps (layers)", df["sweep"].nunique(), "sweeps"),
        ("kept (converged, angles within limit)", int(keep.sum()), "samples"),
        ("dropped by the angle filter", int((conv & ~keep).sum()), "samples"),
        ("not converged", int((~conv).sum()), "samples"),
    ]
    status = df.loc[~conv, "status"].value_counts().sort_index()
    rows += [(f"not converged: {name}", int(count), "samples") for name, count in status.items()]
    for split in SPLITS:
        rows.append((f"split {split}", int((df["split"] == split).sum()), "samples"))
    taut = df.loc[conv, "n_taut"].to_numpy()
    rows += [(f"converged with {k} taut cables", int((taut == k).sum()), "samples")
             for k in range(n_cables + 1)]
    rows += [(f"kept with {k} taut cables", int((df.loc[keep, "n_taut"] == k).sum()), "samples")
             for k in range(n_cables + 1)]
    rows.append(("kept neutral equilibria (angles not set by the lengths)",
                 int(df.loc[keep, "neutral"].sum()), "samples"))
    shift = np.linalg.norm(
        df.loc[keep, ["x", "y", "z"]].to_numpy(dtype=float)
        - df.loc[keep, ["commanded_x", "commanded_y", "commanded_z"]].to_numpy(dtype=float),
        axis=1) * 1e3
    rows += [("commanded-to-settled shift, kept: mean", _stat(np.mean, shift), "mm"),
             ("commanded-to-settled shift, kept: max", _stat(np.max, shift), "mm"),
             ("settle steps, converged: mean", _stat(np.mean, df.loc[conv, "steps"]), "steps"),
             ("residual, converged: max", _stat(np.max, df.loc[conv, "residual"]), "-")]
    if far_m is not None:
        reach = rest_distances(df) * 1e3
        rows += [("rest-to-commanded distance, converged: median", _stat(np.median, reach),
                  "mm"),
                 ("rest-to-commanded distance, converged: 95th percentile",
                  _stat(lambda v: np.percentile(v, 95), reach), "mm"),
                 ("rest-to-commanded distance, converged: max", _stat(np.max, reach), "mm"),
                 (f"converged resting farther than {far_m * 1e3:g} mm (dataset.reach_far_m)",
                  int(np.sum(reach > far_m * 1e3)), "samples"),
                 ("converged resting farther than dataset.reach_far_m: share",
                  _stat(lambda v: 100.0 * np.mean(v > far_m * 1e3), reach), "%")]
    return pd.DataFrame(rows, columns=["quantity", "value", "unit"])


def _stat(fn, values) -> float:
    values = np.asarray(values, dtype=float)
    return float(fn(values)) if values.size else float("nan")
