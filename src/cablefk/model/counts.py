"""The test every count of the parameter classes shares (starts, node budgets, shard counts)."""

from __future__ import annotations

from typing import Any

import numpy as np


def is_count(value: Any, least: int) -> bool:
    """Whether ``value`` is an integer of at least ``least``, Python's or NumPy's, and not a
    bool: a count of 1.5 is refused rather than rounded by ``int()``, and ``True`` is not 1."""
    return (isinstance(value, int | np.integer) and not isinstance(value, bool | np.bool_)
            and value >= least)
