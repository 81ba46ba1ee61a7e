"""Learning curves: FK test error and training cost against training-set size.

For each size ``n`` the first ``n`` samples of one seeded permutation of a pool (the train
split plus the dataset's spare samples) are used, so the sets are nested and every size
sees the same test split. Two recipes:

- ``paper``: raw lengths, the paper's neuron counts, fitted on all ``n`` samples.
- ``improved``: the improved inputs, grown on ``n`` minus the held-out share until the
  stopping rule stops it (:class:`cablefk.learn.selection.StoppingRule`), the rule's count.

Units: lengths m, poses m and rad; errors in mm / deg (:data:`cablefk.learn.fk.DISPLAY`),
times in s.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from cablefk.learn.features import make_features
from cablefk.learn.fk import DISPLAY, OUTPUTS, validation_split
from cablefk.learn.lolimot import LoLiMoTRegressor
from cablefk.learn.selection import StoppingRule
from cablefk.model.robot import Robot

RECIPES = ("paper", "improved")


def check_sizes(sizes: Sequence[int], pool: int) -> list[int]:
    """Sorted unique sizes, each in ``[10, pool]``; a clear error otherwise."""
    out = sorted({int(s) for s in sizes})
    if not out or out[0] < 10 or out[-1] > pool:
        raise ValueError(f"learning_curves.sizes: expected sizes in [10, {pool}] (the train "
                         f"split plus the spare samples), got {list(sizes)}")
    return out


def learning_curves(L: ArrayLike, poses: ArrayLike, L_test: ArrayLike, poses_test: ArrayLike,
                    robot: Robot, settings: Mapping[str, Any], sizes: Sequence[int],
                    outputs: Sequence[str], rng: np.random.Generator
                    ) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Test errors and fit times of both recipes per size and output.

    Args:
        L, poses: ``(m, n)`` lengths and ``(m, 6)`` poses of the pool.
        L_test, poses_test: the test split.
        robot: the robot (feature transform).
        settings: the ``lolimot`` config section (paper counts, rule, improved inputs; the
            improved recipe uses the first ``improved_k_sigma``).
        sizes: training-set sizes, count.
        outputs: names of the outputs to fit (a subset of :data:`OUTPUTS` keeps it cheap).
        rng: seeded generator (the permutation and the held-out splits).

    Returns:
        ``(rows, growth)``: ``rows`` one per recipe, size and output with ``neurons``,
        ``test_mae``, ``test_rmse`` (mm / deg), ``unit`` and ``fit_s`` (s); ``growth`` one
        per output of the improved recipe at the largest size and neuron count, with the
        wall time ``seconds`` to grow to that count.
    """
    L, poses = np.asarray(L, dtype=float), np.asarray(poses, dtype=float)
    sizes = check_sizes(sizes, len(L))
    bad = [o for o in outputs if o not in OUTPUTS]
    if bad or not outputs:
        raise ValueError(f"learning_curves.outputs: expected names from {OUTPUTS}, got "
                         f"{list(outputs)}")
    order = rng.permutation(len(L))
    rule = StoppingRule.from_config(settings)
    improved = make_features(robot, settings["improved_features"])
    k_improved = float(settings.get("improved_k_sigma", [settings["k_sigma"]])[0])
    F_all, Ft = improved(L), improved(np.asarray(L_test, dtype=float))
    rows, growth = [], []
    for n in sizes:
        pick = order[:n]
        fit, val = validation_split(n, float(settings["validation_fraction"]), rng)
        for o in outputs:
            j = OUTPUTS.index(o)
            unit, scale = DISPLAY[o]
            paper = LoLiMoTRegressor(int(settings["paper_neurons"][o]),
                                     float(settings["k_sigma"])).fit(L[pick], poses[pick, j])
            y = poses[pick, j]
            F = F_all[pick]
            grown = LoLiMoTRegressor(int(settings["improved_max_neurons"]), k_improved).fit(
                F[fit], y[fit], F[val], y[val], stop=rule.done)
            chosen = grown.truncated(rule.choice(grown.history_["val_rmse"]))
            for recipe, model, X, cost in (
                    ("paper", paper, np.asarray(L_test, dtype=float), paper.growth_seconds_[-1]),
                    ("improved", chosen, Ft, grown.growth_seconds_[-1])):
                err = np.abs(model.predict(X) - poses_test[:, j]) * scale
                rows.append({"recipe": recipe, "n_train": n, "output": o,
                             "neurons": int(model.n_neurons_), "grown": int(grown.n_neurons_)
                             if recipe == "improved" else int(model.n_neurons_),
                             "test_mae": float(err.mean()),
                             "test_rmse": float(np.sqrt(np.mean(err**2))), "unit": unit,
                             "fit_s": float(cost)})
            if n == sizes[-1]:
                growth += [{"output": o, "n_train": n, "neurons": m + 1, "seconds": float(t)}
                           for m, t in enumerate(grown.growth_seconds_)]
    return rows, growth
