"""Choosing LoLiMoT neuron counts from growth curves (held-out RMSE after each neuron).

LoLiMoT grows one neuron per split, so a single growth gives the held-out error of every
count (``history_["val_rmse"]`` of :class:`cablefk.learn.lolimot.LoLiMoTRegressor`). Three
choices are made from such curves, none of which sees the test split:

- :class:`StoppingRule`: how far to grow (stop once ``window`` more neurons bought less
  than ``min_rel_gain`` of held-out RMSE) and which count to keep (the fewest neurons
  within ``min_rel_gain`` of the held-out minimum).
- :func:`paper_rule_count`: our reading of the paper's "trial and error until train and
  test errors were lowest and closest", with the held-out share in place of the test set.
- :func:`trim_to_budget`: the most accurate counts of several outputs whose total stays
  within a neuron budget (the one-sample query time grows with the total).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from numbers import Integral, Real

import numpy as np


def _curve(values: Sequence[float], name: str) -> np.ndarray:
    arr = np.asarray(values, dtype=float)
    if arr.ndim != 1 or len(arr) == 0 or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: expected a non-empty finite 1-D curve (one RMSE per neuron "
                         "count; fit with validation data), got "
                         f"{arr.shape if arr.ndim else arr}")
    return arr


@dataclass(frozen=True)
class StoppingRule:
    """Grow until the held-out RMSE has stopped falling; keep the held-out minimum.

    After ``m`` neurons let ``b(m)`` be the lowest held-out RMSE over counts ``1..m``.
    Growth stops after the first ``m > window`` with ``b(m - window) - b(m) <=
    min_rel_gain * b(m - window)``: the last ``window`` neurons together lowered the best
    held-out error by at most that fraction. The chosen count is the fewest neurons whose
    held-out RMSE is within ``min_rel_gain`` of the grown curve's minimum.

    Args:
        window: neurons of the look-back window, count >= 1.
        min_rel_gain: relative gain that counts as still improving, fraction in [0, 1).
    """

    window: int
    min_rel_gain: float

    def __post_init__(self) -> None:
        if isinstance(self.window, bool) or not isinstance(self.window, Integral) \
                or self.window < 1:
            raise ValueError(f"stop_window: expected an integer >= 1, got {self.window!r}")
        if isinstance(self.min_rel_gain, bool) or not isinstance(self.min_rel_gain, Real) \
                or not 0.0 <= self.min_rel_gain < 1.0:
            raise ValueError("stop_min_rel_gain: expected a fraction in [0, 1), got "
                             f"{self.min_rel_gain!r}")

    @classmethod
    def from_config(cls, settings: dict) -> StoppingRule:
        """The rule of a ``lolimot`` config section (``stop_window``, ``stop_min_rel_gain``)."""
        for key in ("stop_window", "stop_min_rel_gain"):
            if key not in settings:
                raise ValueError(f"lolimot.{key}: missing (see config.yaml)")
        return cls(int(settings["stop_window"]), float(settings["stop_min_rel_gain"]))

    def done(self, val_rmse: Sequence[float]) -> bool:
        """True once growth should stop, given the held-out RMSE of counts ``1..m``."""
        val = _curve(val_rmse, "val_rmse")
        m = len(val)
        if m <= self.window:
            return False
        then = float(val[:m - self.window].min())
        return then - float(val.min()) <= self.min_rel_gain * then

    def choice(self, val_rmse: Sequence[float]) -> int:
        """The neuron count kept: the fewest neurons within ``min_rel_gain`` of the lowest
        held-out RMSE of the grown curve (more would buy less than the rule asks for)."""
        val = _curve(val_rmse, "val_rmse")
        return int(np.flatnonzero(val <= (1.0 + self.min_rel_gain) * val.min())[0]) + 1


def paper_rule_count(train_rmse: Sequence[float], val_rmse: Sequence[float]) -> int:
    """The paper's rule as we read it: errors "lowest and closest".

    The count minimising ``val + |val - train|`` (held-out RMSE plus its gap to the
    training RMSE) over the grown curve; ties: fewer neurons. An interpretation: the paper
    used the test set and states no formula.
    """
    train, val = _curve(train_rmse, "train_rmse"), _curve(val_rmse, "val_rmse")
    if len(train) != len(val):
        raise ValueError(f"train_rmse, val_rmse: expected equal lengths, got {len(train)} "
                         f"and {len(val)}")
    return int(np.argmin(val + np.abs(val - train))) + 1


def trim_to_budget(curves: Sequence[Sequence[float]], counts: Sequence[int],
                   budget: int | None) -> list[int]:
    """Counts ``<= counts`` per output with ``sum <= budget``, losing the least accuracy.

    Greedy: while over budget, drop one neuron from the output whose held-out RMSE rises
    least relative to its value at the starting count. ``curves[j]`` is output ``j``'s
    held-out RMSE per count (at least ``counts[j]`` long). ``budget`` None keeps ``counts``.
    """
    out = [int(c) for c in counts]
    if len(curves) != len(out):
        raise ValueError(f"curves, counts: expected one curve per count, got {len(curves)} "
                         f"and {len(out)}")
    vals = [_curve(c, "curves")[:n] for c, n in zip(curves, out, strict=True)]
    if any(len(v) < n or n < 1 for v, n in zip(vals, out, strict=True)):
        raise ValueError("counts: each must be >= 1 and within its curve")
    if budget is None:
        return out
    if isinstance(budget, bool) or not isinstance(budget, Integral) or budget < len(out):
        raise ValueError(f"query_neuron_budget: expected null or an integer >= {len(out)} "
                         f"(one neuron per output), got {budget!r}")
    ref = [max(float(v[n - 1]), 1e-300) for v, n in zip(vals, out, strict=True)]
    while sum(out) > budget:
        cost = [(float(v[n - 2]) - float(v[n - 1])) / r if n > 1 else np.inf
                for v, n, r in zip(vals, out, ref, strict=True)]
        out[int(np.argmin(cost))] -= 1
    return out
