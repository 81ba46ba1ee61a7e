"""The named random streams of the seed tree: one registry of every stream id.

Every random draw of the pipeline comes from ``SeedSequence([config seed, id])`` with an id
from :data:`STREAMS`, so two stages never share a stream by accident and a new stage picks
an id that is not taken (``tests/test_streams.py`` checks both). The ids are the ones the
pipeline used before the registry existed (small integers, and two CRC-32 values of a name),
so the outputs did not change when the draws moved here; keep them as they are.
"""

from __future__ import annotations

import zlib

import numpy as np

#: Stream name -> id in the seed tree (second entry of the ``SeedSequence``).
STREAMS: dict[str, int] = {
    "fk_training": 5,                 # learn: validation splits of the LoLiMoT models
    "emulated_anchors": 6,            # control.emulated: anchor position errors
    "baselines": 51,                  # baselines: validation split, RBF subset, eq. 5 draws
    "offmanifold_test": 52,           # off-manifold test samples (length noise)
    "offmanifold_train": 53,          # off-manifold training augmentation
    "learning_curves": 54,            # learning curves: the pool permutation, held-out splits
    "fk_exact_cases": 61,             # fk_exact: the cases of every domain (lengths, noise)
    "fk_exact_reference": 62,         # fk_exact: eq. 5 multi-start starts of the reference
    "uniqueness": 401,                # uniqueness study: chosen length sets, starts, releases
    "fk_methods": 402,                # performance_fk_methods: the timed samples
    "performance_certify": 403,       # performance_certify: the timed samples
    "dataset_split": zlib.crc32(b"cablefk.dataset.split"),    # data.shards: train/test split
    "fig06_settling": zlib.crc32(b"cablefk.fig06_settling"),  # Fig. 6: release poses
}


def stream_id(name: str) -> int:
    """The id of stream ``name``; a ValueError names the known streams otherwise."""
    try:
        return STREAMS[name]
    except KeyError:
        raise ValueError(f"unknown random stream {name!r}: add it to cablefk.streams.STREAMS "
                         f"(known: {', '.join(sorted(STREAMS))})") from None


def seed_sequence(seed: int, name: str) -> np.random.SeedSequence:
    """``SeedSequence([seed, id of name])``: the root of stream ``name`` for config ``seed``."""
    return np.random.SeedSequence([int(seed), stream_id(name)])


def rng(seed: int, name: str) -> np.random.Generator:
    """A fresh generator on stream ``name`` for config ``seed``."""
    return np.random.default_rng(seed_sequence(seed, name))
