"""The settled dataset: IK layer sweeps settled in MuJoCo, in shards, merged and split.

A shard is a set of whole sweeps (layers, :mod:`cablefk.data.sweeps`); every sweep starts afresh,
so a sample's result does not depend on the number of shards. The merged table has one row
per commanded sample, in sweep order, with the columns of
:func:`cablefk.data.dataset.columns`:

``l1..ln`` (m), ``x, y, z`` (m), ``alpha, beta, gamma`` (rad, read off the rotation),
``n_taut``, ``tension1..n`` (N), ``converged``, ``residual`` (see
:class:`cablefk.physics.sim.SettleResult`), ``neutral``, ``steps``, ``status``, ``sweep``,
``commanded_x, commanded_y, commanded_z`` (m) and ``split``.

Kept samples converged and have every settled angle within ``angle_limit_deg``. The seeded
split draws ``n_train`` of them for ``"train"`` and ``n_test`` for ``"test"``; kept samples
beyond those are ``"spare"``, and samples that are not kept are ``"dropped"`` (they stay in the
table, flagged and counted, never silently).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from cablefk import streams
from cablefk.data.dataset import POSE_COLUMNS, columns, kept_mask
from cablefk.data.sweeps import SweepParams, sweep_lengths
from cablefk.files import atomic_path
from cablefk.model.robot import Robot
from cablefk.physics.sim import Settler, SettleResult, SimParams


@dataclasses.dataclass(frozen=True)
class DatasetParams:
    """Config section ``dataset``: shard count and split sizes (counts)."""

    shards: int
    n_train: int
    n_test: int

    def __post_init__(self) -> None:
        for name in ("shards", "n_train", "n_test"):
            value = getattr(self, name)
            if not isinstance(value, int | np.integer) or value < 1:
                raise ValueError(f"dataset.{name}: must be a positive integer, got {value!r}")

    @classmethod
    def from_config(cls, section: Mapping[str, Any]) -> DatasetParams:
        """Parameters from the ``dataset`` config section."""
        known = {f.name for f in dataclasses.fields(cls)}
        unknown, missing = sorted(set(section) - known), sorted(known - set(section))
        if unknown or missing:
            raise ValueError(f"dataset: unknown keys {unknown}, missing keys {missing}")
        return cls(**dict(section))


def shard_sweeps(n_sweeps: int, shards: int, shard: int) -> NDArray[np.int64]:
    """Sweep indices of shard ``shard`` of ``shards``: contiguous, sizes differing by <= 1."""
    if not 0 <= shard < shards:
        raise ValueError(f"shard: expected 0 <= shard < {shards}, got {shard}")
    return np.array_split(np.arange(n_sweeps), shards)[shard].astype(np.int64)


def settle_sweeps(robot: Robot, sweeps: SweepParams, sim: SimParams,
                  ids: Sequence[int] | NDArray[np.int64]) -> pd.DataFrame:
    """Settle the given sweeps in order (continuation within each); one row per sample.

    Returns the dataset columns except ``split`` (``""`` until :func:`assign_split`).
    """
    settler = Settler(robot, sim)
    frames = []
    for k in ids:
        lengths, commanded, sweep = sweep_lengths(robot, sweeps, [int(k)])
        frames.append(_frame(robot, lengths, commanded, sweep,
                             settler.settle_many(lengths, continuation=True)))
    if not frames:
        return pd.DataFrame({c: pd.Series(dtype=float) for c in columns(robot.n_cables)})
    return pd.concat(frames, ignore_index=True)


def _frame(robot: Robot, lengths, commanded, sweep, res: SettleResult) -> pd.DataFrame:
    n = robot.n_cables
    data: dict[str, Any] = {f"l{i + 1}": lengths[:, i] for i in range(n)}
    data |= {name: res.pose[:, j] for j, name in enumerate(POSE_COLUMNS)}
    data["n_taut"] = np.asarray(res.taut).sum(axis=1).astype(np.int64)
    data |= {f"tension{i + 1}": res.tension[:, i] for i in range(n)}
    data["converged"] = np.asarray(res.converged, dtype=bool)
    data["residual"] = np.asarray(res.residual, dtype=float)
    data["neutral"] = np.asarray(res.neutral, dtype=bool)
    data["steps"] = np.asarray(res.steps, dtype=np.int64)
    data["status"] = np.asarray(res.status, dtype=str)
    data["sweep"] = np.asarray(sweep, dtype=np.int64)
    data |= {f"commanded_{a}": commanded[:, j] for j, a in enumerate("xyz")}
    data["split"] = ""
    return pd.DataFrame(data, columns=columns(n))


def assign_split(df: pd.DataFrame, params: DatasetParams, seed: int,
                 angle_limit_deg: float) -> pd.DataFrame:
    """A copy of ``df`` with the seeded ``split`` column (see the module docstring).

    Raises:
        ValueError: fewer kept samples than ``n_train + n_test``.
    """
    keep = np.flatnonzero(kept_mask(df, angle_limit_deg))
    need = params.n_train + params.n_test
    if keep.size < need:
        raise ValueError(
            f"dataset: only {keep.size} kept samples (converged, angles within "
            f"{angle_limit_deg} deg) but dataset.n_train + dataset.n_test = {need}; widen the "
            "sweeps bounds, refine sweeps.spacing, or lower the split sizes")
    rng = streams.rng(seed, "dataset_split")
    order = rng.permutation(keep)
    split = np.full(len(df), "dropped", dtype=object)
    split[keep] = "spare"
    split[order[:params.n_train]] = "train"
    split[order[params.n_train:need]] = "test"
    out = df.copy()
    out["split"] = split.astype(str)
    return out


def merge_shards(frames: Sequence[pd.DataFrame]) -> pd.DataFrame:
    """Concatenate shard tables in sweep order (stable within a sweep)."""
    df = pd.concat(list(frames), ignore_index=True)
    order = np.argsort(df["sweep"].to_numpy(), kind="stable")
    return df.iloc[order].reset_index(drop=True)


def write_parquet(df: pd.DataFrame, path: str | Path) -> None:
    """Write a table as Parquet atomically (a killed job leaves no partial file)."""
    with atomic_path(path) as tmp:
        df.to_parquet(tmp, index=False)
