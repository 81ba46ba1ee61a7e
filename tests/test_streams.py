"""The random-stream registry: distinct ids, each stream used in one place, no stray seeds."""

import re
import zlib
from pathlib import Path

import numpy as np
import pytest

from cablefk import streams

ROOT = Path(__file__).resolve().parents[1]
SOURCES = sorted([*(ROOT / "src" / "cablefk").rglob("*.py"),
                  *(ROOT / "workflow" / "scripts").glob("*.py")])
#: A use of the registry: ``streams.rng(seed, "name")`` or ``streams.seed_sequence(...)``;
#: an f-string name such as ``f"offmanifold_{part}"`` counts for every stream it can match.
USE = re.compile(r"streams\.(?:rng|seed_sequence)\([^,]+,\s*(f?)\"([^\"]+)\"\)")


def uses() -> dict[str, list[str]]:
    """Stream name -> the files that draw from it."""
    found: dict[str, list[str]] = {}
    for path in SOURCES:
        for fmt, name in USE.findall(path.read_text()):
            pattern = re.sub(r"\\\{[^}]*\\\}", ".+", re.escape(name)) if fmt else re.escape(name)
            matched = [s for s in streams.STREAMS if re.fullmatch(pattern, s)]
            assert matched, f"{path.name} draws from {name!r}, which is not in the registry"
            for s in matched:
                found.setdefault(s, []).append(path.name)
    return found


def test_ids_are_distinct():
    ids = list(streams.STREAMS.values())
    assert len(set(ids)) == len(ids)


def test_ids_kept_from_before_the_registry():
    # The outputs are byte-identical only with these exact ids.
    assert streams.STREAMS["fk_training"] == 5
    assert streams.STREAMS["uniqueness"] == 401
    assert streams.STREAMS["dataset_split"] == zlib.crc32(b"cablefk.dataset.split")
    assert streams.STREAMS["fig06_settling"] == zlib.crc32(b"cablefk.fig06_settling")


def test_every_stream_is_used_in_exactly_one_file():
    found = uses()
    assert set(found) == set(streams.STREAMS), "a registered stream is never used"
    shared = {name: files for name, files in found.items() if len(files) > 1}
    assert not shared, f"streams drawn in more than one place: {shared}"


def test_no_seed_sequence_outside_the_registry():
    stray = [p.name for p in SOURCES
             if p.name != "streams.py" and re.search(r"SeedSequence\(\[", p.read_text())]
    assert not stray, f"build random streams with cablefk.streams instead: {stray}"


def test_rng_is_the_seed_sequence_of_the_id():
    a = streams.rng(7, "baselines").integers(1 << 30, size=4)
    b = np.random.default_rng(np.random.SeedSequence([7, 51])).integers(1 << 30, size=4)
    assert np.array_equal(a, b)


def test_unknown_stream_is_refused_with_the_known_names():
    with pytest.raises(ValueError, match="baselines"):
        streams.rng(0, "no_such_stream")
