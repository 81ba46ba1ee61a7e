"""Block-diagram primitives for figures drawn by code (the control loop of Fig. 12).

Coordinates are the axes' data units; sizes are half-widths in the same units.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from matplotlib.patches import Circle, FancyBboxPatch

#: Style of a block: rounded box, light fill, dark blue edge.
BOX = {"boxstyle": "round,pad=0.02", "fc": "#eef3fb", "ec": "#2b4c7e", "lw": 1.2}


def block(ax: Any, x: float, y: float, text: str, w: float = 1.5, h: float = 0.7,
          **style: Any) -> tuple[float, float]:
    """A labelled block centred at (x, y); returns its half sizes."""
    ax.add_patch(FancyBboxPatch((x - w / 2, y - h / 2), w, h, **{**BOX, **style}))
    ax.text(x, y, text, ha="center", va="center", fontsize=8.5)
    return w / 2, h / 2


def junction(ax: Any, x: float, y: float, r: float = 0.16) -> float:
    """A summing junction (a circle with a sigma) at (x, y); returns its radius."""
    ax.add_patch(Circle((x, y), r, fc="white", ec="k", lw=1.1))
    ax.text(x, y, "Σ", ha="center", va="center", fontsize=8)
    return r


def arrow(ax: Any, start: Sequence[float], end: Sequence[float], label: str = "",
          offset: Sequence[float] = (0.0, 0.13), ha: str = "center") -> None:
    """An arrow from ``start`` to ``end``, labelled above its middle (shifted by ``offset``)."""
    ax.annotate("", xy=end, xytext=start,
                arrowprops={"arrowstyle": "-|>", "lw": 1.1, "color": "k",
                            "shrinkA": 0, "shrinkB": 0})
    if label:
        mid = ((start[0] + end[0]) / 2 + offset[0], (start[1] + end[1]) / 2 + offset[1])
        ax.text(*mid, label, ha=ha, va="bottom", fontsize=8)


def line(ax: Any, points: Sequence[Sequence[float]], **kw: Any) -> None:
    """A black polyline through ``points`` (a signal path without an arrow head)."""
    xs, ys = zip(*points, strict=True)
    ax.plot(xs, ys, color="k", lw=1.1, **kw)
