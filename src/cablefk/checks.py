"""Every check of a config before any job runs: the schema, then the checks across keys.

:func:`check_config` is what the workflow calls at DAG parse time (``workflow/rules/
common.smk``), so ``snakemake -n`` refuses a bad config before a single job, naming the key
path, its value and the fix. It runs, in order:

1. the schema (:func:`cablefk.model.config.problems`: types, bounds, misspelled and missing
   keys, NaN and infinity, integers without a decimal point);
2. every library constructor a rule script calls on a config section (``Robot.from_config``,
   ``SweepParams.from_config``, ...), so a value a job would refuse is refused now, with the
   library's own message (not ``StaticsParams``: its module imports cvxpy, seconds at every
   parse, and the schema already holds all of its checks);
3. the checks registered with :func:`check`, each on one concern that needs more than one key
   (the sweeps against the sample cap, the helix against the sweeps).

A new check is one function decorated with ``@check("section", ...)`` that yields problem
lines (``"key.path: value ...; fix"``); nothing else needs to change.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Mapping
from typing import Any

import numpy as np

from cablefk.control.emulated import Imperfections
from cablefk.control.loop import TrackingSetup
from cablefk.control.path import Helix
from cablefk.data.shards import DatasetParams
from cablefk.data.sweeps import SweepParams
from cablefk.model import config as _config
from cablefk.model.robot import Robot
from cablefk.physics.sim import SimParams

Config = Mapping[str, Any]
Check = Callable[[Config], Iterable[str]]

#: Registered checks: (sections read, function), in registration order.
CHECKS: list[tuple[tuple[str, ...], Check]] = []

#: Helix parameters sampled by the helix-inside-sweeps check (an approximation: the path is
#: tested at this many evenly spaced values of t, about 1 mrad apart for the paper's 2.4 rad).
HELIX_SAMPLES = 2001


def check(*sections: str) -> Callable[[Check], Check]:
    """Register a check that reads the config ``sections`` and yields problem lines."""

    def register(fn: Check) -> Check:
        CHECKS.append((sections, fn))
        return fn

    return register


def check_config(cfg: Config) -> None:
    """Refuse ``cfg`` with one :class:`~cablefk.model.config.ConfigError` listing every problem.

    The schema runs first; the other checks trust its types, so they run only on a config that
    passes it.
    """
    _config.raise_problems(_config.problems(cfg))
    lines = [line for _, fn in CHECKS for line in fn(cfg)]
    _config.raise_problems(list(dict.fromkeys(lines)))  # a constructor may repeat another's


def check_config_files(paths: Iterable[Any]) -> None:
    """Refuse a config file that Snakemake read leniently: duplicate keys (PyYAML keeps the
    last value), empty or comments only; :class:`~cablefk.model.config.ConfigError` names the
    file, and for a duplicate the key and the line. Run before :func:`check_config`."""
    for path in paths:
        _config.read_config_file(path)


def _refused(build: Callable[[], Any]) -> Iterator[str]:
    """The library's own message if ``build()`` refuses its arguments (a ValueError)."""
    try:
        build()
    except ValueError as exc:
        yield str(exc)


# ------------------------------------------------------------------ library constructors
@check("robot")
def robot_builds(cfg: Config) -> Iterator[str]:
    """``Robot.from_config``: shapes, anchors against attachments, coincident anchors (with the
    Table 1 erratum hint), positive finite mass and gravity, an inertia a rigid body can have
    (positive moments, triangle inequality)."""
    yield from _refused(lambda: Robot.from_config(cfg["robot"]))


@check("sweeps")
def sweeps_build(cfg: Config) -> Iterator[str]:
    """``SweepParams.from_config``: bounds ordered ``[low, high]``, positive spacing."""
    yield from _refused(lambda: SweepParams.from_config(cfg["sweeps"]))


@check("sim")
def sim_builds(cfg: Config) -> Iterator[str]:
    """``SimParams.from_config``: e.g. the tendon time constant against the time step."""
    yield from _refused(lambda: SimParams.from_config(cfg["sim"]))


@check("dataset")
def dataset_builds(cfg: Config) -> Iterator[str]:
    """``DatasetParams.from_config``."""
    yield from _refused(lambda: DatasetParams.from_config(cfg["dataset"]))


@check("robot", "control", "sim")
def tracking_builds(cfg: Config) -> Iterator[str]:
    """``TrackingSetup.from_config``: the helix, the loop's gains and rates, the plant limits."""
    for line in _refused(lambda: TrackingSetup.from_config(cfg["robot"], cfg["control"],
                                                           cfg["sim"])):
        # Helix names its keys within its own section; give the whole path.
        yield f"control.{line}" if line.startswith("helix.") else line


@check("emulated", "seed")
def emulated_builds(cfg: Config) -> Iterator[str]:
    """``Imperfections.from_config``."""
    yield from _refused(lambda: Imperfections.from_config(cfg["emulated"]["imperfections"],
                                                          seed=cfg["seed"]))


# ------------------------------------------------------------------ checks across keys
def _axis_over_cap(cfg: Config) -> str | None:
    """An axis along which the sweeps alone plan more points than ``dataset.max_samples``.

    Tested before any point is made: ``sweeps.spacing: 1e-12`` must not allocate 1e11 points.
    """
    sweeps, cap = cfg["sweeps"], int(cfg["dataset"]["max_samples"])
    for k, axis in enumerate("xyz"):
        low, high = sweeps[axis]
        if (high - low) / float(sweeps["spacing"][k]) > cap:
            return axis
    return None


def _planned(cfg: Config) -> SweepParams | None:
    """The sweeps, or None when sweeps_build or sample_cap refuses them (reported there)."""
    try:
        params = SweepParams.from_config(cfg["sweeps"])
    except ValueError:
        return None
    return None if _axis_over_cap(cfg) else params


@check("sweeps", "dataset")
def sample_cap(cfg: Config) -> Iterator[str]:
    """The commanded sample count is at most ``dataset.max_samples``."""
    sweeps, cap = cfg["sweeps"], int(cfg["dataset"]["max_samples"])
    fix = "coarsen sweeps.spacing, narrow the sweeps or raise dataset.max_samples"
    axis = _axis_over_cap(cfg)
    params = _planned(cfg)
    if axis:
        yield (f"sweeps.spacing: {list(sweeps['spacing'])} plans more than {cap} points along "
               f"{axis} alone, more than dataset.max_samples = {cap}; {fix}")
    elif params is not None and params.n_samples > cap:
        yield (f"sweeps: x {list(sweeps['x'])}, y {list(sweeps['y'])}, z {list(sweeps['z'])} "
               f"at spacing {list(sweeps['spacing'])} command {params.n_samples} samples, more "
               f"than dataset.max_samples = {cap}; {fix}")


@check("sweeps", "dataset")
def split_fits_the_sweeps(cfg: Config) -> Iterator[str]:
    """``n_train + n_test`` is at most the commanded samples (the kept ones are checked at the
    merge, once they are settled)."""
    params, ds = _planned(cfg), cfg["dataset"]
    need = int(ds["n_train"]) + int(ds["n_test"])
    if params is not None and need > params.n_samples:
        yield (f"dataset.n_train + dataset.n_test = {need} but the sweeps command only "
               f"{params.n_samples} samples (and keep fewer); lower the split sizes or refine "
               "sweeps.spacing")


@check("sweeps", "dataset")
def shards_fit_the_layers(cfg: Config) -> Iterator[str]:
    """``dataset.shards`` is between 1 and the number of layers (a shard holds whole layers)."""
    params, shards = _planned(cfg), cfg["dataset"]["shards"]
    if params is not None and not 1 <= int(shards) <= params.n_sweeps:
        yield (f"dataset.shards: {shards}, but the sweeps make {params.n_sweeps} layers "
               f"(sweeps.z, sweeps.spacing[2]) and a shard holds whole layers; use 1 to "
               f"{params.n_sweeps}")


@check("control", "sweeps")
def helix_inside_sweeps(cfg: Config) -> Iterator[str]:
    """The desired path lies inside the commanded box of the sweeps (where the FK model is
    trained); tested at :data:`HELIX_SAMPLES` points of the path."""
    try:
        helix = Helix.from_config(cfg["control"]["helix"])
        params = SweepParams.from_config(cfg["sweeps"])
    except ValueError:
        return  # reported by tracking_builds / sweeps_build
    times = np.linspace(0.0, helix.duration, HELIX_SAMPLES)
    path = helix.position(times)
    t, _ = helix.parameter(times)
    for k, axis in enumerate("xyz"):
        low, high = getattr(params, axis)
        outside = np.flatnonzero((path[:, k] < low - 1e-12) | (path[:, k] > high + 1e-12))
        if outside.size:
            i = outside[0]
            yield (f"control.helix: the path leaves the sweeps at t = {t[i]:.4g} rad: {axis} = "
                   f"{path[i, k]:.4g} m outside sweeps.{axis} = [{low}, {high}] (the FK model "
                   "knows only the sweeps); change control.helix.t_end, coefficient or offset, "
                   f"or widen sweeps.{axis}")


@check("statics")
def clarabel_settings_exist(cfg: Config) -> Iterator[str]:
    """Every ``statics.clarabel`` key is a Clarabel setting (the solver would fail at job time)."""
    import clarabel

    known = clarabel.DefaultSettings()
    for key, value in cfg["statics"]["clarabel"].items():
        if not hasattr(known, key):
            yield (f"statics.clarabel.{key}: not a setting of clarabel.DefaultSettings; remove "
                   "it or fix its name (see the Clarabel documentation, 'Settings')")
        elif type(getattr(known, key)) is int and type(value) is not int:
            yield (f"statics.clarabel.{key}: {value!r} is not a whole number; Clarabel takes "
                   "a count here (write it without a decimal point)")
