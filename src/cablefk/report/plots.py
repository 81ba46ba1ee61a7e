"""Shared matplotlib set-up: headless backend, one style for every figure."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import Any, NamedTuple

import matplotlib
import numpy as np

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from cablefk import files  # noqa: E402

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


def finish(fig, path: str | Path, title: str, fontsize: float = 10,
           rect: tuple[float, float, float, float] | None = None) -> None:
    """Title ``fig``, lay it out tightly, save it as PNG (:func:`cablefk.files.save_figure`).

    The end of every rule script that draws one figure with a ``suptitle``. ``rect``: the
    part of the figure (left, bottom, right, top, as fractions) the axes are laid out in, to
    leave room for a figure legend.
    """
    fig.suptitle(title, fontsize=fontsize)
    fig.tight_layout(rect=rect)
    files.save_figure(fig, path)
    close(fig)


#: y label of a tracking-error axis: distance of the true from the desired position.
ERROR_LABEL = "|c - p$_d$| (mm)"


class ErrorRun(NamedTuple):
    """One run drawn by :func:`tracking_error_panels`.

    Attributes:
        frame: path log with columns ``time`` (s), ``x, y, z`` (true) and ``x_d, y_d, z_d``
            (desired), m, one row per tick (e.g. ``TrackingResult.frame``).
        errors: ``(m,)`` distance of the true from the desired position per row, m.
        label: legend label of the run.
        color: matplotlib colour of its lines.
        lw: line width, points.
    """

    frame: Any
    errors: Any
    label: str
    color: str
    lw: float = 1.0


def component_errors(axes: Iterable[Any], frame, **line: Any) -> None:
    """Draw ``x - x_d``, ``y - y_d``, ``z - z_d`` (mm) against time, one per axis.

    Args:
        axes: three axes, for x, y and z.
        frame: path log with ``time``, ``x, y, z`` and ``x_d, y_d, z_d`` (s, m).
        line: keywords of ``Axes.plot`` (colour, width, label).
    """
    for ax, name in zip(axes, "xyz", strict=True):
        ax.plot(frame["time"], 1e3 * (frame[name] - frame[f"{name}_d"]), **line)
        ax.set_ylabel(f"{name} - {name}$_d$ (mm)")


def total_error(ax, time, errors, **line: Any) -> None:
    """Draw the tracking error ``errors`` ``(m,)`` (m, shown in mm) against ``time`` (s)."""
    ax.plot(time, 1e3 * errors, **line)
    ax.set_ylabel(ERROR_LABEL)


def tracking_error_panels(axes, runs: Iterable[ErrorRun]) -> None:
    """The 2 x 2 tracking-error panels: x, y, z errors and the total error against time.

    Each run's total-error line is labelled with its largest error in mm.

    Args:
        axes: ``(2, 2)`` axes (e.g. ``figure(2, 2, sharex=True)``); the first three get the
            components, the last the total.
        runs: the runs, drawn in order.
    """
    for run in runs:
        style = {"color": run.color, "lw": run.lw}
        component_errors(axes.flat[:3], run.frame, label=run.label, **style)
        total_error(axes.flat[3], run.frame["time"], run.errors,
                    label=f"{run.label}: max {1e3 * run.errors.max():.2f} mm", **style)
    for ax in axes[1]:
        ax.set_xlabel("time (s)")


def draw_robot_3d(ax, robot, pose, *, label_points: bool = True, color: str = "C0") -> None:
    """Draw anchors, cables and the EE polygon of ``robot`` at ``pose`` (6,) on a 3-D axis, m."""
    import numpy as np

    attach = robot.attachment_points(pose)
    anchors = robot.anchors
    ax.scatter(*anchors.T, color="k", marker="s", s=18, label="anchors $A_i$")
    ax.scatter(*attach.T, color=color, s=10, label="attachments $B_i$")
    for i, (a, b) in enumerate(zip(anchors, attach, strict=True)):
        ax.plot(*np.c_[a, b], color="0.4", lw=1.0)
        if label_points:
            ax.text(*a, f" $A_{i + 1}$", fontsize=7)
    loop = np.vstack([attach, attach[:1]])
    ax.plot(*loop.T, color=color, lw=1.5)
    ax.scatter(*np.asarray(pose)[:3], color="C3", s=14, label="centre of mass")


def mm_ticks():
    """A tick formatter that shows a length in m as mm (for an axis in m labelled "(mm)")."""
    from matplotlib.ticker import FuncFormatter

    return FuncFormatter(lambda value, _pos: f"{1e3 * value:.4g}".replace("-", "\u2212"))


def sparse_3d_ticks(ax, n: int = 4) -> None:
    """At most ``n`` + 1 ticks on each axis of a 3-D ``ax``: a 3-D axis drawn short
    (foreshortened) runs matplotlib's default of about 9 tick labels together."""
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(plt.MaxNLocator(n))


def set_equal_3d(ax, points) -> None:
    """Equal scale on the three axes of a 3-D plot that shows all ``points`` (k, 3)."""
    import numpy as np

    pts = np.asarray(points)
    centre = (pts.max(0) + pts.min(0)) / 2
    half = (pts.max(0) - pts.min(0)).max() / 2 * 1.05
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))


def output_error_figure(errors, split: str, outputs, display, colours=("0.55", "C0")):
    """Figs. 9-10: error of each output over the samples of one split, one panel an output.

    Args:
        errors: ``{model name: (m, k) predicted - true}`` in SI units (m, rad).
        split: the split's name, for labels (``train`` or ``test``).
        outputs: the ``k`` output names, in column order.
        display: ``{output: (unit, factor)}`` to convert SI to the shown unit.
        colours: one matplotlib colour per model, in ``errors`` order.

    Returns:
        The figure (``len(outputs) / 2`` rows by 2 columns).
    """
    import numpy as np

    fig, axes = figure(int(np.ceil(len(outputs) / 2)), 2, figsize=(10, 7), sharex=True)
    # Each panel's MAEs are in its title and the colours in one figure legend at the top: the
    # samples fill every panel, so a legend inside one covers data.
    maes: dict[str, list[str]] = {o: [] for o in outputs}
    for (name, err), colour in zip(errors.items(), colours, strict=False):
        idx = np.arange(len(err))
        for j, (o, ax) in enumerate(zip(outputs, axes.T.ravel(), strict=False)):
            unit, k = display[o]
            e = err[:, j] * k
            ax.plot(idx, e, ".", ms=1, color=colour, rasterized=True,
                    label=name if j == 0 else None)
            ax.set(ylabel=f"{o} error ({unit})")
            maes[o].append(f"{name} {np.abs(e).mean():.3g} {unit}")
    for o, ax in zip(outputs, axes.T.ravel(), strict=False):
        ax.set_title(f"{o}: MAE " + ", ".join(maes[o]), fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel(f"{split} sample")
    fig.suptitle(f"FK model error on the {split} samples (predicted - settled)", fontsize=9)
    fig.legend(loc="upper center", bbox_to_anchor=(0.5, 0.965), ncol=len(errors), fontsize=8,
               markerscale=8)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    return fig


def learning_curve_figure(table):
    """Our learning-curve figure: test MAE against training-set size, one panel per unit.

    No timing is drawn here (the fit times are :func:`learning_cost_figure`, a figure of its
    own, named as a timing): a time moves between runs, and in a shared figure its tick labels
    would move the layout of the error panels too.

    Args:
        table: rows of :func:`cablefk.learn.curves.learning_curves` (``recipe``, ``n_train``,
            ``output``, ``test_mae``, ``unit``).
    """
    units = list(dict.fromkeys(table["unit"]))
    fig, axes = figure(1, len(units), figsize=(max(4.5 * len(units), 5.0), 4.0))
    axes = np.atleast_1d(axes)
    outputs = list(dict.fromkeys(table["output"]))
    colour = {o: f"C{i}" for i, o in enumerate(outputs)}
    sizes = sorted(set(table["n_train"]))
    for i, (ax, unit) in enumerate(zip(axes, units, strict=True)):
        for (recipe, o), grp in table[table["unit"] == unit].groupby(["recipe", "output"]):
            ax.loglog(grp["n_train"], grp["test_mae"], _CURVE_STYLES[recipe], marker="o",
                      ms=3, color=colour[o], label=f"{o}, {recipe}")
        ax.set(xlabel="training samples", ylabel=f"test MAE ({unit})",
               title=f"({'abcdefgh'[i]}) test error, {unit}")
        ax.legend(fontsize=7)
        ax.set_xticks(sizes, labels=[f"{s / 1000:g}k" for s in sizes])  # after loglog
        ax.minorticks_off()
        log_ticks(ax.yaxis)
    # Short lines: with one unit (one panel) the figure is narrow.
    fig.suptitle("Learning curves (ours)\ndashed: paper recipe (raw lengths, paper's counts)\n"
                 "solid: improved inputs with the stopping rule", fontsize=9)
    fig.tight_layout()
    return fig


_CURVE_STYLES = {"paper": "--", "improved": "-"}


def log_ticks(axis) -> None:
    """Label a log axis at 1, 2 and 5 times each power of ten, in plain numbers: an axis
    spanning less than a decade otherwise shows one labelled tick or none."""
    from matplotlib.ticker import LogLocator, NullLocator

    axis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
    axis.set_major_formatter(plt.FuncFormatter(lambda value, _pos: f"{value:g}"))
    axis.set_minor_locator(NullLocator())


def learning_cost_figure(table, growth):
    """The learning curves' training cost (a timing figure): fit time against training-set
    size, and growth time against neurons at the largest size.

    Args:
        table: rows of :func:`cablefk.learn.curves.learning_curves` (``recipe``, ``n_train``,
            ``output``, ``fit_s``).
        growth: its growth rows (``output``, ``neurons``, ``seconds``).
    """
    fig, (ax, ax2) = figure(1, 2, figsize=(8, 3.6))
    outputs = list(dict.fromkeys(table["output"]))
    colour = {o: f"C{i}" for i, o in enumerate(outputs)}
    sizes = sorted(set(table["n_train"]))
    for (recipe, o), grp in table.groupby(["recipe", "output"]):
        ax.loglog(grp["n_train"], grp["fit_s"], _CURVE_STYLES[recipe], marker="o", ms=3,
                  color=colour[o], label=f"{o}, {recipe}")
    ax.set(xlabel="training samples", ylabel="fit time per output (s)",
           title="(a) training cost against samples")
    ax.legend(fontsize=7)
    ax.set_xticks(sizes, labels=[f"{s / 1000:g}k" for s in sizes])
    ax.minorticks_off()
    for o, grp in growth.groupby("output"):
        ax2.plot(grp["neurons"], grp["seconds"], color=colour[o], label=o)
    ax2.set(xlabel="neurons", ylabel="growth time (s)",
            title="(b) cost against neurons (largest size)")
    ax2.legend(fontsize=7)
    fig.suptitle("Learning curves (ours), a timing: wall time of one fit, this machine",
                 fontsize=9)
    fig.tight_layout()
    return fig
