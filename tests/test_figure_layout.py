"""Figures fit to publish: texts inside the canvas, tick labels apart, legends off the data.

The checks (cablefk.layout) read matplotlib's own layout of the drawn figure. The unit tests
show each check fails on the fault it names; the smoke-run test reads the faults that
cablefk.files.save_figure recorded for every figure of the smoke pipeline.
"""

from __future__ import annotations

import json

import matplotlib
import numpy as np
import pytest

from cablefk import layout

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


@pytest.fixture
def figure():
    fig, ax = plt.subplots(figsize=(3, 2))
    x = np.linspace(0, 1, 50)
    ax.plot(x, x**4, label="quartic")
    ax.set_xlabel("x (m)")
    fig.tight_layout()
    yield fig, ax
    plt.close(fig)


def test_a_clean_figure_passes(figure):
    fig, ax = figure
    ax.legend(loc="upper left")
    assert layout.problems(fig) == []


def test_a_legend_over_a_line_is_found(figure):
    fig, ax = figure
    ax.legend(loc="lower right")
    assert any("legend ['quartic'] covers data" in p for p in layout.problems(fig))


# Draws (~0.2 s): in make test.
@pytest.mark.extended
def test_a_legend_over_markers_and_bars_is_found():
    fig, (a, b) = plt.subplots(1, 2, figsize=(6, 2.5))
    a.scatter(np.linspace(0, 1, 20), np.linspace(0, 1, 20), label="points")
    a.legend(loc="center")
    b.bar([0, 1, 2], [3, 3, 3], label="bars")
    b.legend(loc="lower center")
    fig.tight_layout()
    found = layout.problems(fig)
    plt.close(fig)
    assert any("['points']" in p and "marker" in p for p in found)
    assert any("['bars']" in p and "patch" in p for p in found)


def test_a_clipped_label_is_found():
    fig, ax = plt.subplots(figsize=(3, 2))  # no tight_layout: the x label falls off the bottom
    ax.set_xlabel("x (m)")
    found = layout.problems(fig)
    plt.close(fig)
    assert any("'x (m)' leaves the canvas" in p for p in found)


def test_a_text_placed_outside_is_found(figure):
    fig, ax = figure
    ax.text(1.5, 0.5, "far out", transform=ax.transAxes)
    assert any("'far out' leaves the canvas" in p for p in layout.problems(fig))


# Draws (~0.2 s): in make test.
@pytest.mark.extended
def test_overlapping_tick_labels_are_found(figure):
    fig, ax = figure
    ax.set_xticks(np.linspace(0, 1, 30))
    assert any("x tick labels" in p and "overlap" in p for p in layout.problems(fig))


# A 3-D figure drawn (~0.25 s): in make test.
@pytest.mark.extended
def test_3d_tick_labels_are_checked():
    fig = plt.figure(figsize=(3, 3))
    ax = fig.add_subplot(projection="3d")
    ax.plot([0, 1], [0, 1], [0, 1])
    ax.set_xticks(np.linspace(0, 1, 25))
    found = layout.problems(fig)
    plt.close(fig)
    assert any("x tick labels" in p for p in found)


def test_a_legend_over_an_axis_label_is_found(figure):
    fig, ax = figure
    ax.legend(loc="upper left", bbox_to_anchor=(0.3, -0.02))  # below the axes, on "x (m)"
    assert any("legend ['quartic'] covers text 'x (m)'" in p for p in layout.problems(fig))


def test_the_ticks_of_an_axes_turned_off_are_not_checked():
    fig, ax = plt.subplots(figsize=(3, 2))
    ax.imshow(np.zeros((10, 10)))
    ax.set_axis_off()
    fig.subplots_adjust(0, 0, 1, 1)  # the (undrawn) tick labels would be off the canvas
    found = layout.problems(fig)
    plt.close(fig)
    assert found == []


def test_3d_texts_are_measured_where_they_are_drawn():
    fig = plt.figure(figsize=(3, 3))
    ax = fig.add_subplot(projection="3d")
    ax.plot([0, 10], [0, 10], [0, 10])
    ax.text(10, 10, 10, "inside")  # its data position, read as 2-D pixels, is off the canvas
    ax.text(30, 30, 30, "outside")  # beyond the axes limits: projected off the canvas
    ax.set(xlim=(0, 10), ylim=(0, 10), zlim=(0, 10))
    found = layout.problems(fig)
    plt.close(fig)
    assert not any("'inside'" in p for p in found)
    assert any("'outside' leaves the canvas" in p for p in found)


#: Figures whose faults the paper-scale run showed and that are not fixed yet: none. (fig01
#: and fig08's anchor labels were 3-D texts measured at their unprojected position, a fault of
#: the check; the others are fixed in their drawing.) A figure listed here is exempt from
#: test_every_figure_of_the_smoke_run_passes.
KNOWN_FAULTS: set[str] = set()


@pytest.mark.slow
def test_every_figure_of_the_smoke_run_passes(smoke_run, smoke_layout):
    pngs = sorted(p.stem for p in smoke_run.glob("figures/*.png"))
    records = {p.stem: json.loads(p.read_text()) for p in smoke_layout.glob("*.json")}
    assert pngs and set(pngs) <= set(records), "a figure not saved through files.save_figure"
    faults = {stem: records[stem]["problems"] for stem in pngs
              if records[stem]["problems"] and stem not in KNOWN_FAULTS}
    assert not faults, json.dumps(faults, indent=1)
