"""Contracts of cablefk.physics.uniqueness' settings not pinned elsewhere: the refusals of
``UniquenessSettings`` at their bounds (``starts >= 1``, ``releases >= 0``,
``match_tol > 0``, ``match_margin > 1``), each accepted at the bound it allows."""

from __future__ import annotations

import pytest

from cablefk.physics.uniqueness import UniquenessSettings


@pytest.mark.parametrize("kwargs, match", [
    ({"starts": 0}, "uniqueness.starts"), ({"releases": -1}, "uniqueness.releases"),
    ({"match_tol": 0.0}, "match_tol_m"), ({"match_tol": -1e-4}, "match_tol_m"),
    ({"match_tol": float("nan")}, "match_tol_m"), ({"match_margin": 1.0}, "match_margin")])
def test_settings_refuse_values_past_their_bounds(kwargs, match):
    with pytest.raises(ValueError, match=match):
        UniquenessSettings(**kwargs)


def test_settings_accept_values_at_their_bounds():
    s = UniquenessSettings(starts=1, releases=0, match_tol=1e-12, match_margin=1.000001)
    assert (s.starts, s.releases) == (1, 0)
