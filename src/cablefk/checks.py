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

A new check is one function that yields problem lines (``"key.path: value ...; fix"``), with
its sections added to the table at the end of this module (``check("section", ...)(fn)``
registers one from elsewhere); nothing else needs to change.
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


def check_config(cfg: Config, overrides: Any = None) -> None:
    """Refuse ``cfg`` with one :class:`~cablefk.model.config.ConfigError` listing every problem.

    The schema runs first; the other checks trust its types, so they run only on a config that
    passes it. ``overrides``: the command line's ``--config`` values, for the hints.
    """
    _config.raise_problems(_config.problems(cfg, overrides=overrides))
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
def robot_builds(cfg: Config) -> Iterator[str]:
    """``Robot.from_config``: shapes, anchors against attachments, coincident anchors (with the
    Table 1 erratum hint), positive finite mass and gravity, an inertia a rigid body can have
    (positive moments, triangle inequality)."""
    yield from _refused(lambda: Robot.from_config(cfg["robot"]))


def sweeps_build(cfg: Config) -> Iterator[str]:
    """``SweepParams.from_config``: bounds ordered ``[low, high]``, positive spacing."""
    yield from _refused(lambda: SweepParams.from_config(cfg["sweeps"]))


def sim_builds(cfg: Config) -> Iterator[str]:
    """``SimParams.from_config``: e.g. the tendon time constant against the time step."""
    yield from _refused(lambda: SimParams.from_config(cfg["sim"]))


def dataset_builds(cfg: Config) -> Iterator[str]:
    """``DatasetParams.from_config``."""
    yield from _refused(lambda: DatasetParams.from_config(cfg["dataset"]))


def tracking_builds(cfg: Config) -> Iterator[str]:
    """``TrackingSetup.from_config``: the helix, the loop's gains and rates, the plant limits."""
    for line in _refused(lambda: TrackingSetup.from_config(cfg["robot"], cfg["control"],
                                                           cfg["sim"])):
        # Helix names its keys within its own section; give the whole path.
        yield f"control.{line}" if line.startswith("helix.") else line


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


def split_fits_the_sweeps(cfg: Config) -> Iterator[str]:
    """``n_train + n_test`` is at most the commanded samples (the kept ones are checked at the
    merge, once they are settled)."""
    params, ds = _planned(cfg), cfg["dataset"]
    need = int(ds["n_train"]) + int(ds["n_test"])
    if params is not None and need > params.n_samples:
        yield (f"dataset.n_train + dataset.n_test = {need} but the sweeps command only "
               f"{params.n_samples} samples (and keep fewer); lower the split sizes or refine "
               "sweeps.spacing")


def shards_fit_the_layers(cfg: Config) -> Iterator[str]:
    """``dataset.shards`` is between 1 and the number of layers (a shard holds whole layers)."""
    params, shards = _planned(cfg), cfg["dataset"]["shards"]
    if params is not None and not 1 <= int(shards) <= params.n_sweeps:
        yield (f"dataset.shards: {shards}, but the sweeps make {params.n_sweeps} layers "
               f"(sweeps.z, sweeps.spacing[2]) and a shard holds whole layers; use 1 to "
               f"{params.n_sweeps}")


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


# ------------------------------------------------------------ checks a job would make (issue 23)
#: Longest MuJoCo time step (s) the settler is trusted with: in a probe on the paper's robot a
#: 0.2 s step gave no equilibrium at 1 g while 0.05 s settled (the job then blames the lengths).
MAX_TIMESTEP_S = 0.05
#: Largest free fall in one time step, ``g * timestep**2`` (m): the probe failed from 3.9 m
#: (9810 m/s^2 at 20 ms) and settled at 2.45 m (981 m/s^2 at 50 ms); config.yaml's 1.6e-4 m.
MAX_STEP_FALL_M = 1.0
#: Most ticks the control benchmark may time (it holds a few arrays of this length).
MAX_CONTROL_TICKS = 10_000_000


def control_rate_fits_the_time_step(cfg: Config) -> Iterator[str]:
    """One control period ``1 / control.rate`` is a whole number (>= 1) of ``sim.timestep``:
    the plant advances in whole steps (:meth:`cablefk.control.plant.MujocoPlant.advance`)."""
    rate, dt = float(cfg["control"]["rate"]), float(cfg["sim"]["timestep"])
    period = 1.0 / rate
    steps = round(period / dt)
    if steps < 1 or abs(steps * dt - period) > 1e-9 * max(1.0, period):
        good = [round(1.0 / (k * dt), 6) for k in (1, 2, 5, 10) if 1.0 / (k * dt) <= 1e6]
        yield (f"control.rate: {rate:g} Hz gives a control period of {period * 1e3:.6g} ms, "
               f"not a whole number of sim.timestep = {dt * 1e3:g} ms steps; the plant advances "
               f"in whole steps: choose a rate of 1 / (k x timestep), e.g. {good} Hz, or change "
               "sim.timestep")


def time_step_and_gravity_can_settle(cfg: Config) -> Iterator[str]:
    """``sim.timestep`` at most :data:`MAX_TIMESTEP_S` and ``robot.gravity * timestep**2`` at
    most :data:`MAX_STEP_FALL_M`: beyond them the settler finds no equilibrium, and the job's
    message ("no equilibrium at the start lengths") would blame the lengths."""
    dt, g = float(cfg["sim"]["timestep"]), float(cfg["robot"]["gravity"])
    if dt > MAX_TIMESTEP_S:
        yield (f"sim.timestep: {dt:g} s is longer than {MAX_TIMESTEP_S} s, where the MuJoCo "
               "settler stops finding equilibria; use a step of a few ms (config.yaml: 0.004)")
    elif g * dt**2 > MAX_STEP_FALL_M:
        yield (f"robot.gravity, sim.timestep: the EE falls g x timestep^2 = {g * dt**2:.3g} m "
               f"in one step (gravity {g:g} m/s^2, step {dt:g} s), more than "
               f"{MAX_STEP_FALL_M} m: the settler cannot resolve it; check robot.gravity "
               "(m/s^2: 9.81 on Earth) or shorten sim.timestep")


def control_ticks_are_bounded(cfg: Config) -> Iterator[str]:
    """``benchmarks.control_ticks`` at most :data:`MAX_CONTROL_TICKS` (arrays of that many
    ticks are allocated; 1e23 would fail inside numpy)."""
    ticks = int(cfg["benchmarks"]["control_ticks"])
    if ticks > MAX_CONTROL_TICKS:
        yield (f"benchmarks.control_ticks: {ticks} ticks is more than {MAX_CONTROL_TICKS:,} "
               "(the benchmark holds arrays of that length; a few thousand time the loop well)")


def shell_cable_exists(cfg: Config) -> Iterator[str]:
    """``workspace.shell_cable`` (1-based) names a cable of the robot."""
    n = len(cfg["robot"]["anchors"])
    k = int(cfg["workspace"]["shell_cable"])
    if not 1 <= k <= n:
        yield (f"workspace.shell_cable: {k}, but the robot has {n} cables (robot.anchors); "
               f"use 1 to {n} (1-based, as in the paper)")


def learning_curve_sizes_fit_the_split(cfg: Config) -> Iterator[str]:
    """Every ``learning_curves.sizes`` is at most the samples the sweeps command minus the test
    split (the curves train on train + spare kept samples; the kept ones are fewer still)."""
    params = _planned(cfg)
    if params is None:
        return
    room = params.n_samples - int(cfg["dataset"]["n_test"])
    big = [int(s) for s in cfg["learning_curves"]["sizes"] if int(s) > room]
    if big:
        yield (f"learning_curves.sizes: {big} exceed the {room} samples the sweeps command "
               f"beyond the test split ({params.n_samples} - dataset.n_test "
               f"{cfg['dataset']['n_test']}); lower them or refine sweeps.spacing")


def _feature_count(kind: str, n_cables: int) -> int:
    """Inputs of an FK model's feature set (cablefk.learn.features)."""
    return {"lengths": n_cables, "trilateration": 3}.get(kind, 3 + n_cables)


def split_can_fit_the_neurons(cfg: Config) -> Iterator[str]:
    """The training split holds at least ``neurons x (inputs + 1)`` samples for every model's
    neuron count (each local linear model has ``inputs + 1`` parameters); with fewer, a fit
    refuses (:meth:`cablefk.learn.fk.FKModel.fit`) instead of returning a 1-neuron model."""
    lo, n = cfg["lolimot"], len(cfg["robot"]["anchors"])
    n_train = int(cfg["dataset"]["n_train"])
    n_fit = n_train - max(1, round(float(lo["validation_fraction"]) * n_train))
    needs = [(f"lolimot.paper_neurons.{o}", int(c), n, n_train)
             for o, c in lo["paper_neurons"].items()]
    needs += [("lolimot.max_neurons", int(lo["max_neurons"]), n, n_fit),
              ("lolimot.improved_max_neurons", int(lo["improved_max_neurons"]),
               _feature_count(str(lo["improved_features"]), n), n_fit)]
    for key, count, inputs, have in needs:
        if count * (inputs + 1) > have:
            yield (f"{key}: {count} neurons of {inputs + 1} parameters each need at least "
                   f"{count * (inputs + 1)} training samples, but dataset.n_train = {n_train} "
                   f"gives {have}; raise dataset.n_train or lower {key}")
            break


def min_length_allows_the_helix(cfg: Config) -> Iterator[str]:
    """``control.min_length`` is below every cable length of the helix at zero angles: else
    every tracking run stops at its first tick and the tracking tables have no rows."""
    try:
        robot = Robot.from_config(cfg["robot"])
        helix = Helix.from_config(cfg["control"]["helix"])
    except ValueError:
        return  # reported by robot_builds / tracking_builds
    floor = float(cfg["control"]["min_length"])
    times = np.linspace(0.0, helix.duration, HELIX_SAMPLES)
    p = helix.position(times)
    L = robot.ik(np.concatenate([p, np.zeros_like(p)], axis=1))
    low = float(L.min())
    if floor >= low:
        i, k = np.unravel_index(int(np.argmin(L)), L.shape)
        yield (f"control.min_length: {floor:g} m, but cable {k + 1} is {low:.4f} m long on the "
               f"helix (t = {times[i]:.3g} s): every tracking run would stop at once and its "
               "tables would have no rows; lower control.min_length (m)")


def sweeps_below_the_anchors(cfg: Config) -> Iterator[str]:
    """The highest sweep layer lies below the highest anchor by the attachment reach: a
    hanging EE's centre of mass cannot rest higher (with anchors at z = 0 below the sweep box
    every rest pose would mirror its command, 100-200 mm away)."""
    try:
        robot = Robot.from_config(cfg["robot"])
    except ValueError:
        return
    top = float(robot.anchors[:, 2].max() + np.linalg.norm(robot.attachments, axis=1).max())
    z_high = float(cfg["sweeps"]["z"][1])
    if z_high >= top:
        yield (f"sweeps.z: the highest layer, z = {z_high:g} m, is not below the anchors "
               f"(robot.anchors: highest z {robot.anchors[:, 2].max():g} m, plus "
               f"{top - robot.anchors[:, 2].max():.3g} m of attachment): a hanging end-effector "
               "cannot rest there; lower sweeps.z or raise robot.anchors")


#: Least simulated time (s) one settle may run, ``sim.max_steps * sim.timestep``: a swing of the
#: paper's robot takes about a second, so a budget below a tenth of that settles nothing (a
#: time step of 1e-200 s was accepted and every job hung on its budget before).
MIN_SETTLE_TIME_S = 0.1


def settle_budget_covers_a_swing(cfg: Config) -> Iterator[str]:
    """``sim.max_steps * sim.timestep`` at least :data:`MIN_SETTLE_TIME_S` of simulated time."""
    dt, steps = float(cfg["sim"]["timestep"]), int(cfg["sim"]["max_steps"])
    if steps * dt < MIN_SETTLE_TIME_S:
        yield (f"sim.timestep, sim.max_steps: {steps} steps of {dt:g} s simulate "
               f"{steps * dt:.3g} s per settle, under {MIN_SETTLE_TIME_S} s: no swing settles "
               "in that; use a step of a few ms (config.yaml: 0.004) or raise sim.max_steps")


def inertia_fits_the_frame(cfg: Config) -> Iterator[str]:
    """The EE's radius of gyration ``sqrt(max(inertia) / mass)`` is no larger than the frame it
    hangs in (the largest distance between two anchors): an EE that does not fit its frame
    means a unit slip (g for kg, or a mass of 1e-9 kg, which the settler then blames on the
    cables)."""
    robot = cfg["robot"]
    anchors = np.asarray(robot["anchors"], dtype=float)
    span = float(np.max(np.linalg.norm(anchors[:, None] - anchors[None], axis=-1)))
    mass, inertia = float(robot["mass"]), np.asarray(robot["inertia"], dtype=float)
    if mass > 0 and span > 0 and np.all(inertia > 0):
        radius = float(np.sqrt(inertia.max() / mass))
        if radius > span:
            yield (f"robot.mass, robot.inertia: the EE's radius of gyration sqrt(max inertia / "
                   f"mass) = {radius:.3g} m exceeds the anchor frame ({span:.3g} m across), so "
                   "the EE cannot fit in it; is the mass in kg and the inertia in kg m^2?")


# The registered checks, in order. A table rather than ``@check`` decorators: mutmut (make
# mutation) skips decorated functions, and these are the checks it must be able to mutate.
for _sections, _fn in [
    (("robot",), robot_builds),
    (("sweeps",), sweeps_build),
    (("sim",), sim_builds),
    (("dataset",), dataset_builds),
    (("robot", "control", "sim"), tracking_builds),
    (("emulated", "seed"), emulated_builds),
    (("sweeps", "dataset"), sample_cap),
    (("sweeps", "dataset"), split_fits_the_sweeps),
    (("sweeps", "dataset"), shards_fit_the_layers),
    (("control", "sweeps"), helix_inside_sweeps),
    (("statics",), clarabel_settings_exist),
    (("control", "sim"), control_rate_fits_the_time_step),
    (("robot", "sim"), time_step_and_gravity_can_settle),
    (("benchmarks",), control_ticks_are_bounded),
    (("robot", "workspace"), shell_cable_exists),
    (("sweeps", "dataset", "learning_curves"), learning_curve_sizes_fit_the_split),
    (("robot", "dataset", "lolimot"), split_can_fit_the_neurons),
    (("robot", "control"), min_length_allows_the_helix),
    (("robot", "sweeps"), sweeps_below_the_anchors),
    (("sim",), settle_budget_covers_a_swing),
    (("robot",), inertia_fits_the_frame),
]:
    check(*_sections)(_fn)
del _sections, _fn
