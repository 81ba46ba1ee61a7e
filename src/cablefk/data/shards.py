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
import hashlib
import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from cablefk import files, streams
from cablefk.data.dataset import POSE_COLUMNS, columns, kept_mask
from cablefk.data.sweeps import SweepParams, sweep_lengths
from cablefk.model.counts import is_count
from cablefk.model.robot import Robot
from cablefk.physics.sim import Settler, SettleResult, SimParams


@dataclasses.dataclass(frozen=True)
class DatasetParams:
    """Config section ``dataset``: shard count, split sizes and the sample cap (counts)."""

    shards: int
    n_train: int
    n_test: int
    max_samples: int = 1_000_000
    reach_far_m: float = 0.05
    reach_max_share: float = 0.1

    def __post_init__(self) -> None:
        for name in ("shards", "n_train", "n_test", "max_samples"):
            value = getattr(self, name)
            if not is_count(value, 1):
                raise ValueError(f"dataset.{name}: must be a positive integer, got {value!r}")
        far, share = self.reach_far_m, self.reach_max_share
        if isinstance(far, bool) or not isinstance(far, int | float) or not far > 0 or \
                not np.isfinite(far):
            raise ValueError(f"dataset.reach_far_m: must be a positive number (m), got {far!r}")
        if isinstance(share, bool) or not isinstance(share, int | float) or not 0 <= share <= 1:
            raise ValueError(f"dataset.reach_max_share: must be a fraction in [0, 1], got "
                             f"{share!r}")

    @classmethod
    def from_config(cls, section: Mapping[str, Any]) -> DatasetParams:
        """Parameters from the ``dataset`` config section."""
        known = {f.name for f in dataclasses.fields(cls)}
        required = {"shards", "n_train", "n_test"}
        unknown, missing = sorted(set(section) - known), sorted(required - set(section))
        if unknown or missing:
            raise ValueError(f"dataset: unknown keys {unknown}, missing keys {missing}")
        return cls(**dict(section))


def shard_sweeps(n_sweeps: int, shards: int, shard: int) -> NDArray[np.int64]:
    """Sweep indices of shard ``shard`` of ``shards``: contiguous, sizes differing by <= 1."""
    if not 0 <= shard < shards:
        raise ValueError(f"shard: expected 0 <= shard < {shards}, got {shard}")
    # numpy.array_split's partition (the first n_sweeps % shards shards hold one more), in
    # O(1): the merge asks for every shard's sweeps, and shard counts may run to thousands.
    size, extra = divmod(n_sweeps, shards)
    start = shard * size + min(shard, extra)
    return np.arange(start, start + size + (shard < extra), dtype=np.int64)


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


#: Key of a shard file's Parquet metadata that holds its :class:`ShardRecord` (JSON).
SHARD_KEY = "cablefk.shard"


def config_digest(robot: Mapping[str, Any], sweeps: Mapping[str, Any],
                  sim: Mapping[str, Any]) -> str:
    """SHA-256 (hex) of the config sections a shard's rows depend on: robot, sweeps, sim.

    The shard count is not in it: a sweep's rows do not depend on how sweeps are split.
    """
    text = json.dumps({"robot": robot, "sweeps": sweeps, "sim": sim}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()


def data_digest(df: pd.DataFrame) -> str:
    """SHA-256 (hex) of a table's content: column names in order, then each column's values
    (numbers and booleans as their bytes, little-endian; anything else as UTF-8 text).

    The same table read back from Parquet gives the same digest; one changed bit of any value
    gives another.
    """
    h = hashlib.sha256()
    h.update(json.dumps([str(c) for c in df.columns]).encode())
    h.update(str(len(df)).encode())
    for name in df.columns:
        values = df[name].to_numpy()
        if values.dtype.kind in "biuf":
            h.update(values.dtype.kind.encode())
            h.update(np.ascontiguousarray(values, dtype=values.dtype.newbyteorder("<")).tobytes())
        else:
            h.update(b"s")
            h.update("\0".join(map(str, values.tolist())).encode())
    return h.hexdigest()


@dataclasses.dataclass(frozen=True)
class ShardRecord:
    """What a shard file holds: shard ``shard`` of ``shards``, its sweep ids, its config and
    (``data_sha256``, :func:`data_digest`) its rows; :func:`write_shard` sets the latter."""

    shard: int
    shards: int
    sweeps: tuple[int, ...]
    config_sha256: str
    data_sha256: str = ""

    def to_metadata(self) -> dict[str, str]:
        """The Parquet metadata entry of this record."""
        return {SHARD_KEY: json.dumps(dataclasses.asdict(self), sort_keys=True)}

    @classmethod
    def from_metadata(cls, meta: Mapping[str, str], name: str) -> ShardRecord:
        """The record of a shard file's metadata; ``name`` (the file) is used in errors."""
        if SHARD_KEY not in meta:
            raise ValueError(f"shard {name}: has no {SHARD_KEY!r} record (written by an older "
                             "version or another program); delete it and rerun")
        try:
            raw = json.loads(meta[SHARD_KEY])
            rec = cls(shard=int(raw["shard"]), shards=int(raw["shards"]),
                      sweeps=tuple(int(k) for k in raw["sweeps"]),
                      config_sha256=str(raw["config_sha256"]),
                      data_sha256=str(raw["data_sha256"]))
        except (ValueError, KeyError, TypeError) as exc:
            raise ValueError(f"shard {name}: malformed {SHARD_KEY!r} record ({exc!r}; "
                             "written by an older version or damaged); delete it and rerun"
                             ) from None
        if len(rec.data_sha256) != 64:
            raise ValueError(f"shard {name}: its {SHARD_KEY!r} record has no data digest; "
                             "delete it and rerun")
        return rec


def write_shard(df: pd.DataFrame, path: str | Path, record: ShardRecord) -> None:
    """Write a shard table with its record (its data digest set here), atomically."""
    record = dataclasses.replace(record, data_sha256=data_digest(df))
    files.write_parquet(df, path, metadata=record.to_metadata())


def read_shard(path: str | Path) -> tuple[pd.DataFrame, ShardRecord]:
    """A shard table and its record (ValueError naming the file if it has none)."""
    record = ShardRecord.from_metadata(files.parquet_metadata(path), str(path))
    return pd.read_parquet(path), record


def check_shards(shards: Sequence[tuple[str, pd.DataFrame, ShardRecord]], digest: str,
                 n_sweeps: int, samples_per_sweep: int) -> None:
    """Refuse a set of shards that is not exactly the sweeps of one config, in order.

    Args:
        shards: ``(name, table, record)`` per shard file, in shard order (``name`` is used in
            errors, e.g. the file path).
        digest: :func:`config_digest` of the config the merge runs with.
        n_sweeps: sweeps the config makes; each must be held by one shard, once.
        samples_per_sweep: rows every sweep must have.

    Raises:
        ValueError: naming the shard file, what it holds and what was expected; a record
            with a data digest (every file's) that its rows do not match.
    """
    fix = "delete it and rerun the workflow"
    for k, (name, df, rec) in enumerate(shards):
        if rec.data_sha256 and data_digest(df) != rec.data_sha256:
            raise ValueError(f"shard {name}: its rows changed after it was written (data "
                             f"digest {data_digest(df)[:12]} != {rec.data_sha256[:12]} of its "
                             f"record: a flipped bit or an edit); {fix}")
        if rec.config_sha256 != digest:
            raise ValueError(f"shard {name}: made from another config (robot, sweeps or sim "
                             f"differ: digest {rec.config_sha256[:12]} != {digest[:12]}); {fix}")
        expected = shard_sweeps(n_sweeps, len(shards), k).tolist()
        if (rec.shard, rec.shards, list(rec.sweeps)) != (k, len(shards), expected):
            raise ValueError(f"shard {name}: holds shard {rec.shard} of {rec.shards} (sweeps "
                             f"{list(rec.sweeps)}), expected shard {k} of {len(shards)} (sweeps "
                             f"{expected}); {fix}")
        counts = df["sweep"].value_counts().to_dict()
        wrong = {int(s): int(c) for s, c in counts.items()
                 if int(s) not in rec.sweeps or c != samples_per_sweep}
        if wrong or len(counts) != len(rec.sweeps):
            raise ValueError(f"shard {name}: rows per sweep {dict(sorted(counts.items()))} do "
                             f"not match its record (sweeps {list(rec.sweeps)}, "
                             f"{samples_per_sweep} rows each); {fix}")
    held = np.concatenate([np.asarray(rec.sweeps, dtype=np.int64) for _, _, rec in shards]
                          or [np.zeros(0, np.int64)])
    seen = np.bincount(held, minlength=n_sweeps)
    if held.size != n_sweeps or np.any(seen != 1):
        raise ValueError(f"shards: sweeps missing {np.flatnonzero(seen == 0).tolist()}, "
                         f"repeated {np.flatnonzero(seen > 1).tolist()}; {fix}")


def merge_shards(frames: Sequence[pd.DataFrame]) -> pd.DataFrame:
    """Concatenate shard tables in sweep order (stable within a sweep)."""
    df = pd.concat(list(frames), ignore_index=True)
    order = np.argsort(df["sweep"].to_numpy(), kind="stable")
    return df.iloc[order].reset_index(drop=True)

