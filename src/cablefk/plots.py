"""Shared matplotlib set-up: headless backend, one style for every figure."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

STYLE = {
    "figure.dpi": 150,
    "font.size": 9,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "legend.frameon": False,
}


plt.rcParams.update(STYLE)


def figure(*args, **kwargs):
    """``plt.subplots`` under the project style; returns ``(fig, axes)``."""
    return plt.subplots(*args, **kwargs)


def close(fig) -> None:
    """Release a figure's memory (rule scripts draw one figure each)."""
    plt.close(fig)
