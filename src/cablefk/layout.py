"""Layout faults of a drawn matplotlib figure, read from matplotlib's own layout.

A reviewer's checks, made mechanical: every text stays inside the canvas, no two tick labels
of one axis overlap, and no legend sits over the data or over another text (an axis label, a
tick label, a title). :func:`problems` returns one line per
fault (empty: the figure passes). :func:`cablefk.files.save_figure` records them for every
figure it saves when the environment variable ``CABLEFK_FIGURE_LAYOUT`` (:data:`ENV`) names a
folder (``<folder>/<figure stem>.json``); the smoke run of the test suite sets it and
``tests/test_figure_layout.py`` fails on any fault.

Only matplotlib and numpy are imported here (the bottom of the package, below :mod:`cablefk.files`).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any

import numpy as np

#: Pixels by which a text may cross the canvas edge or two tick labels may touch
#: (antialiasing and glyph side bearings).
SLACK_PX = 1.0
#: Environment variable naming the folder where save_figure records each figure's faults.
ENV = "CABLEFK_FIGURE_LAYOUT"


def _axes_texts(ax) -> Iterator[Any]:
    yield from (ax.title, getattr(ax, "_left_title", None), getattr(ax, "_right_title", None))
    yield from ax.texts
    for axis in _axes_axes(ax):
        yield axis.label
        yield axis.get_offset_text()


def _axes_axes(ax) -> list[Any]:
    """The drawn axes (x, y and z) of ``ax``: none after ``ax.set_axis_off()`` (an image)."""
    if not getattr(ax, "_axis3don", ax.axison):  # a 3-D axes keeps its own flag
        return []
    return [a for a in (ax.xaxis, ax.yaxis, getattr(ax, "zaxis", None)) if a is not None]


def _drawn_ticks(fig) -> dict[int, list[Any]]:
    """The ticks each axis of ``fig`` draws (those inside its view interval), by axis id.

    ``Axis._update_ticks`` is what a draw calls to pick them; it also moves each tick to
    its 2-D place, which undoes a 3-D axis's projected placement, so the caller draws
    again before measuring (the same Tick objects are reused by that draw).
    """
    return {id(axis): list(axis._update_ticks()) for ax in fig.axes for axis in _axes_axes(ax)}


def _ticklabels(ticks: list[Any]) -> list[Any]:
    """The visible, non-empty labels of ``ticks``."""
    return [label for tick in ticks for label in (tick.label1, tick.label2)
            if label.get_visible() and label.get_text().strip()]


def _legends(fig) -> list[tuple[Any, list[Any]]]:
    """Each legend with the axes whose data it must not cover."""
    out = [(ax.get_legend(), [ax]) for ax in fig.axes if ax.get_legend() is not None]
    out += [(leg, list(fig.axes)) for leg in fig.legends]
    return out


def _shown(artist) -> bool:
    return artist is not None and artist.get_visible() and bool(str(artist.get_text()).strip())


def texts(fig, ticks: dict[int, list[Any]]) -> Iterator[Any]:
    """Every visible, non-empty text artist of ``fig`` (titles, labels, the tick labels of
    ``ticks`` (:func:`_drawn_ticks`), legends, notes)."""
    seen = set()
    candidates = list(fig.texts)
    if fig._suptitle is not None:
        candidates.append(fig._suptitle)
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        candidates += list(_axes_texts(ax))
        for axis in _axes_axes(ax):
            candidates += _ticklabels(ticks.get(id(axis), []))
    for legend, _ in _legends(fig):
        candidates += list(legend.get_texts()) + [legend.get_title()]
    for text in candidates:
        if _shown(text) and id(text) not in seen:
            seen.add(id(text))
            yield text


def _data_paths(ax, renderer) -> Iterator[tuple[str, Any]]:
    """(kind, path in display pixels) of every drawn data artist of ``ax``."""
    from matplotlib.path import Path as MplPath

    for line in ax.get_lines():
        if line.get_visible() and len(line.get_xydata()):
            yield "line", line.get_transform().transform_path(line.get_path())
    for patch in ax.patches:
        if patch.get_visible():
            yield "patch", patch.get_transform().transform_path(patch.get_path())
    for coll in ax.collections:
        if not coll.get_visible():
            continue
        offsets = coll.get_offsets()
        if len(offsets) and len(coll.get_paths()) <= 1:  # markers: their centres
            points = coll.get_offset_transform().transform(offsets)
            yield "marker", MplPath(points)
        else:
            transform = coll.get_transform()
            for path in coll.get_paths():
                yield "area", transform.transform_path(path)


def _covers(bbox, kind: str, path) -> bool:
    if kind == "marker":
        return bool(bbox.count_contains(path.vertices))
    if len(path.vertices) == 0:
        return False
    return bool(path.intersects_bbox(bbox, filled=kind in ("patch", "area")))


def _extent(text, renderer):
    """Window extent of ``text`` as drawn. A 3-D text (``Text3D``) keeps its data position
    between draws and is placed at its projection only while it draws, so its extent is
    measured the way its ``draw`` places it."""
    from matplotlib import cbook
    from mpl_toolkits.mplot3d import art3d, proj3d

    if not isinstance(text, art3d.Text3D):
        return text.get_window_extent(renderer)
    pos = np.array([text._x, text._y, text._z], dtype=float)
    ends = np.asarray([pos, pos + text._dir_vec])
    xs, ys, _ = proj3d.proj_transform(ends[:, 0], ends[:, 1], ends[:, 2], text.axes.get_proj())
    angle = math.degrees(math.atan2(ys[1] - ys[0], xs[1] - xs[0]))
    with cbook._setattr_cm(text, _x=xs[0], _y=ys[0], _rotation=art3d._norm_text_angle(angle)):
        return text.get_window_extent(renderer)


def problems(fig) -> list[str]:
    """One line per layout fault of ``fig`` (drawn here at its own dpi)."""
    from matplotlib.transforms import Bbox

    fig.canvas.draw()
    ticks = _drawn_ticks(fig)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    canvas = fig.bbox
    out = []
    shown = list(texts(fig, ticks))
    for text in shown:
        box = _extent(text, renderer)
        if (box.x0 < canvas.x0 - SLACK_PX or box.y0 < canvas.y0 - SLACK_PX
                or box.x1 > canvas.x1 + SLACK_PX or box.y1 > canvas.y1 + SLACK_PX):
            out.append(f"text {text.get_text()!r} leaves the canvas "
                       f"(extent {box.x0:.0f}..{box.x1:.0f} x {box.y0:.0f}..{box.y1:.0f} px, "
                       f"canvas {canvas.width:.0f} x {canvas.height:.0f})")
    for number, ax in enumerate(fig.axes):
        if not ax.get_visible():
            continue
        for axis in _axes_axes(ax):
            boxes = [(lab.get_text(), lab.get_window_extent(renderer).expanded(1, 1))
                     for lab in _ticklabels(ticks.get(id(axis), []))]
            shrunk = [(t, b.padded(-SLACK_PX)) for t, b in boxes]
            pairs = [(shrunk[i][0], shrunk[j][0]) for i in range(len(shrunk))
                     for j in range(i + 1, len(shrunk)) if shrunk[i][1].overlaps(shrunk[j][1])]
            if pairs:
                out.append(f"axes {number} ({ax.get_title() or 'untitled'}): {axis.axis_name} "
                           f"tick labels {pairs[0][0]!r} and {pairs[0][1]!r} overlap "
                           f"({len(pairs)} overlapping pair(s))")
    for legend, axes in _legends(fig):
        whole = legend.get_window_extent(renderer)
        own = {id(t) for t in legend.get_texts()} | {id(legend.get_title())}
        under = [t.get_text() for t in shown
                 if id(t) not in own and whole.overlaps(_extent(t, renderer).padded(-SLACK_PX))]
        if under:
            labels = [t.get_text() for t in legend.get_texts()][:2]
            out.append(f"legend {labels} covers text {under[0]!r} "
                       f"({len(under)} text(s))")
        for ax in axes:
            # Data is clipped to its axes: only the part of the legend inside them can cover it.
            box = Bbox.intersection(whole, ax.bbox)
            if box is None or box.width <= 0 or box.height <= 0:
                continue
            covered = [kind for kind, path in _data_paths(ax, renderer) if _covers(box, kind, path)]
            if covered:
                labels = [t.get_text() for t in legend.get_texts()][:2]
                out.append(f"legend {labels} covers data of axes "
                           f"{fig.axes.index(ax)} ({ax.get_title() or 'untitled'}): "
                           f"{len(covered)} artist(s), {sorted(set(covered))}")
    return out
