"""The settled dataset: IK layer sweeps settled in MuJoCo, in shards, merged and split.

A shard is a set of whole sweeps (layers, :mod:`cablefk.sweeps`); every sweep starts afresh,
so a sample's result does not depend on the number of shards. The merged table has one row
per commanded sample, in sweep order, with the columns of :func:`columns`:

``l1..ln`` (m), ``x, y, z`` (m), ``alpha, beta, gamma`` (rad, read off the rotation),
``n_taut``, ``tension1..n`` (N), ``converged``, ``residual`` (see
:class:`cablefk.sim.SettleResult`), ``neutral``, ``steps``, ``status``, ``sweep``,
``commanded_x, commanded_y, commanded_z`` (m) and ``split``.

Kept samples converged and have every settled angle within ``angle_limit_deg``. The seeded
split draws ``n_train`` of them for ``"train"`` and ``n_test`` for ``"test"``; kept samples
beyond those are ``"spare"``, and samples that are not kept are ``"dropped"`` (they stay in the
table, flagged and counted, never silently).
"""

from __future__ import annotations

import dataclasses
import zlib
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from cablefk.io import atomic_path
from cablefk.robot import Robot
from cablefk.sim import Settler, SettleResult, SimParams
from cablefk.sweeps import SweepParams, sweep_lengths, within_angle_limit

#: Stream of the train/test split: ``SeedSequence([seed, SPLIT_STAGE])``.
SPLIT_STAGE = zlib.crc32(b"cablefk.dataset.split")
POSE = ("x", "y", "z", "alpha", "beta", "gamma")
SPLITS = ("train", "test", "spare", "dropped")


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


def columns(n_cables: int) -> list[str]:
    """Column names of the dataset table, in order."""
    n = range(1, n_cables + 1)
    return ([f"l{i}" for i in n] + list(POSE) + ["n_taut"] + [f"tension{i}" for i in n]
            + ["converged", "residual", "neutral", "steps", "status", "sweep",
               "commanded_x", "commanded_y", "commanded_z", "split"])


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
    data |= {name: res.pose[:, j] for j, name in enumerate(POSE)}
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


def kept_mask(df: pd.DataFrame, angle_limit_deg: float) -> NDArray[np.bool_]:
    """Rows that converged with every settled angle within ``angle_limit_deg``."""
    return df["converged"].to_numpy(dtype=bool) & within_angle_limit(
        df[list(POSE)].to_numpy(dtype=float), angle_limit_deg)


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
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), SPLIT_STAGE]))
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


def summary(df: pd.DataFrame, angle_limit_deg: float, n_cables: int) -> pd.DataFrame:
    """``reports/dataset_summary`` rows ``quantity, value, unit`` of a merged dataset."""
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
    return pd.DataFrame(rows, columns=["quantity", "value", "unit"])


def _stat(fn, values) -> float:
    values = np.asarray(values, dtype=float)
    return float(fn(values)) if values.size else float("nan")
