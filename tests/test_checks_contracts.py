"""Contracts of :mod:`cablefk.checks` that mutation testing showed untested (issue 24, round 4).

The constructor checks each yield the library's own refusal of the config's sections (called
one by one: in :func:`check_config` the schema or another check says the same first); the
command line's overrides reach the hints; the neuron check counts the samples the fit keeps
after its validation split and the inputs of the improved feature set; the minimum cable
length is judged from the helix's first sample, inclusive; the attachment reach in the
anchors message; the radius-of-gyration check left to other checks where mass, span or
inertia are not positive, and inclusive at the frame's span.
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np
import pytest

from cablefk import checks
from cablefk.control.emulated import Imperfections
from cablefk.control.loop import TrackingSetup
from cablefk.control.path import Helix
from cablefk.data.shards import DatasetParams
from cablefk.learn.fk import validation_split
from cablefk.model.config import ConfigError
from cablefk.model.robot import Robot
from cablefk.physics.sim import SimParams

from .conftest import load_repo_config

TABLE_1 = [[-0.13, 0.24, 0.26], [0.13, -0.24, 0.26], [-0.13, -0.24, 0.26],
           [-0.13, -0.24, 0.26]]


def _with(change: Callable[[dict[str, Any]], None]) -> dict[str, Any]:
    cfg = load_repo_config()
    change(cfg)
    return cfg


def _refusal(build: Callable[[], Any]) -> str:
    with pytest.raises(ValueError) as err:
        build()
    return str(err.value)


# ------------------------------------------------------------------ constructor checks
CONSTRUCTORS: list[tuple[str, Callable[[Any], Iterator[str]], Callable[[dict], None],
                         Callable[[dict], Any]]] = [
    ("robot", checks.robot_builds, lambda c: c["robot"].update(anchors=TABLE_1),
     lambda c: Robot.from_config(c["robot"])),
    ("sim", checks.sim_builds, lambda c: c["sim"].update(tendon_timeconst=0.004),
     lambda c: SimParams.from_config(c["sim"])),
    ("dataset", checks.dataset_builds, lambda c: c["dataset"].update(shards=2.0),
     lambda c: DatasetParams.from_config(c["dataset"])),
    ("tracking", checks.tracking_builds, lambda c: c["sim"].update(tendon_timeconst=0.004),
     lambda c: TrackingSetup.from_config(c["robot"], c["control"], c["sim"])),
    ("emulated", checks.emulated_builds,
     lambda c: c["emulated"]["imperfections"].update(cable_segments=0),
     lambda c: Imperfections.from_config(c["emulated"]["imperfections"], seed=c["seed"])),
]


@pytest.mark.parametrize("name, check, change, build", CONSTRUCTORS,
                         ids=[c[0] for c in CONSTRUCTORS])
def test_a_constructor_check_yields_the_librarys_own_refusal_of_its_sections(
        name: str, check: Callable[[Any], Iterator[str]], change: Callable[[dict], None],
        build: Callable[[dict], Any]) -> None:
    assert list(check(load_repo_config())) == []
    cfg = _with(change)
    assert list(check(cfg)) == [_refusal(lambda: build(cfg))]


def test_the_command_lines_overrides_reach_the_schema_hints() -> None:
    """``check_config(cfg, overrides)``: a value from a nested ``--config`` override gets the
    hint that says so, not the one for a quoted number in a file."""
    cfg = _with(lambda c: c["robot"].update(mass="5"))
    with pytest.raises(ConfigError) as err:
        checks.check_config(cfg, overrides={"robot": {"mass": "5"}})
    assert "nested --config override" in str(err.value)
    assert "remove the quotes" not in str(err.value)


# ------------------------------------------------------------------ neurons
def _lolimot(n_train: int, fraction: float, max_neurons: int, improved: int,
             features: str) -> dict[str, Any]:
    def change(c: dict[str, Any]) -> None:
        c["dataset"]["n_train"] = n_train
        c["lolimot"].update(validation_fraction=fraction, max_neurons=max_neurons,
                            improved_max_neurons=improved, improved_features=features)
        c["lolimot"]["paper_neurons"] = {k: 1 for k in c["lolimot"]["paper_neurons"]}
    return _with(change)


def test_the_neuron_caps_count_the_samples_the_fits_validation_split_leaves() -> None:
    """101 training samples at a 0.1 % validation share: the fit holds out one sample (its
    least), leaving 100, exactly what 20 neurons of 5 parameters need (4 cables)."""
    fit, _ = validation_split(101, 0.001, np.random.default_rng(0))
    assert fit.size == 100
    assert list(checks.split_can_fit_the_neurons(_lolimot(101, 0.001, 20, 1, "lengths"))) == []
    assert list(checks.split_can_fit_the_neurons(_lolimot(100, 0.001, 20, 1, "lengths"))) == [
        "lolimot.max_neurons: 20 neurons of 5 parameters each need at least 100 training "
        "samples, but dataset.n_train = 100 gives 99; raise dataset.n_train or lower "
        "lolimot.max_neurons"]


@pytest.mark.parametrize("features, inputs", [("lengths", 4), ("trilateration", 3),
                                              ("trilateration+lengths", 7)])
def test_the_improved_cap_counts_the_inputs_of_the_improved_feature_set(
        features: str, inputs: int) -> None:
    """Each local model of the improved FK has ``inputs + 1`` parameters: the lengths (4), the
    trilaterated position (3) or both (7)."""
    neurons = 100 // (inputs + 1)  # as many as 100 fitting samples allow
    assert list(checks.split_can_fit_the_neurons(
        _lolimot(101, 0.001, 1, neurons, features))) == []
    assert list(checks.split_can_fit_the_neurons(
        _lolimot(101, 0.001, 1, neurons + 1, features))) == [
        f"lolimot.improved_max_neurons: {neurons + 1} neurons of {inputs + 1} parameters each "
        f"need at least {(neurons + 1) * (inputs + 1)} training samples, but dataset.n_train "
        f"= 101 gives 100; raise dataset.n_train or lower lolimot.improved_max_neurons"]


# ------------------------------------------------------------------ minimum cable length
def _reversed_helix(min_length: float | None = None) -> dict[str, Any]:
    """The config's helix run backwards: its shortest cable length is at its first sample."""
    def change(c: dict[str, Any]) -> None:
        h = c["control"]["helix"]
        h["t_start"], h["t_end"] = h["t_end"], h["t_start"]
        if min_length is not None:
            c["control"]["min_length"] = min_length
    return _with(change)


def test_a_minimum_length_equal_to_the_shortest_helix_length_at_its_start_is_refused() -> None:
    cfg = _reversed_helix()
    robot, helix = Robot.from_config(cfg["robot"]), Helix.from_config(cfg["control"]["helix"])
    start = robot.ik(np.r_[helix.position(np.array([0.0]))[0], np.zeros(3)])
    path = helix.position(np.linspace(0.0, helix.duration, 20001))
    assert robot.ik(np.c_[path, np.zeros_like(path)]).min() == start.min()  # the start
    low, k = float(start.min()), int(np.argmin(start))
    said = list(checks.min_length_allows_the_helix(_reversed_helix(low)))
    assert said == [f"control.min_length: {low:g} m, but cable {k + 1} is {low:.4f} m long on "
                    "the helix (t = 0 s): every tracking run would stop at once and its tables "
                    "would have no rows; lower control.min_length (m)"]
    assert list(checks.min_length_allows_the_helix(
        _reversed_helix(float(np.nextafter(low, 0.0))))) == []


# ------------------------------------------------------------------ anchors and sweeps
def test_the_anchors_message_gives_the_attachment_reach_above_the_highest_anchor() -> None:
    cfg = load_repo_config()
    anchors = copy.deepcopy(cfg["robot"]["anchors"])
    for a in anchors:
        a[2] = 0.2
    cfg["robot"]["anchors"] = anchors
    reach = float(np.linalg.norm(np.asarray(cfg["robot"]["attachments"]), axis=1).max())
    assert list(checks.sweeps_below_the_anchors(cfg)) == [
        f"sweeps.z: the highest layer, z = 0.22 m, is not below the anchors (robot.anchors: "
        f"highest z 0.2 m, plus {reach:.3g} m of attachment): a hanging end-effector cannot "
        "rest there; lower sweeps.z or raise robot.anchors"]


def test_the_sweeps_bound_takes_the_largest_attachment_reach() -> None:
    """Attachments of unequal reach (one 14 cm from the COM, the others ~1.4 cm): the COM can
    rest as high as the highest anchor plus the largest reach, not the smallest or a mean."""
    cfg = load_repo_config()
    attachments = copy.deepcopy(cfg["robot"]["attachments"])
    attachments[0] = [-0.10, 0.10, 0.0]
    cfg["robot"]["attachments"] = attachments
    top = (max(a[2] for a in cfg["robot"]["anchors"])
           + float(np.linalg.norm(np.asarray(attachments, float), axis=1).max()))
    below = float(np.nextafter(top, 0.0))
    for z_high, refused in ((below, False), (top, True)):
        cfg["sweeps"]["z"] = [-0.04, z_high]
        found = list(checks.sweeps_below_the_anchors(cfg))
        assert bool(found) is refused, (z_high, found)


# ------------------------------------------------------------------ radius of gyration
@pytest.mark.parametrize("mass, inertia, anchors", [
    (0.0, [0.001, 0.001, 0.001], None),                      # no mass (robot_builds says)
    (1e-9, [0.0, 0.0, 0.005], None),                         # a zero moment
    (1e-9, [0.005, 0.005, 0.005], [[0.1, 0.1, 0.3]] * 4),    # coincident anchors: no frame
])
def test_the_radius_of_gyration_is_left_to_other_checks_without_a_positive_mass_span_or_inertia(
        mass: float, inertia: list[float], anchors: list[list[float]] | None) -> None:
    """Where mass, frame span or a moment is not positive the radius is undefined; the
    schema and ``robot_builds`` refuse those values, this check says nothing."""
    def change(c: dict[str, Any]) -> None:
        c["robot"].update(mass=mass, inertia=inertia)
        if anchors is not None:
            c["robot"]["anchors"] = anchors
    with np.errstate(all="raise"):
        assert list(checks.inertia_fits_the_frame(_with(change))) == []


def test_a_radius_of_gyration_equal_to_the_frames_span_fits() -> None:
    """"No larger than the frame": a radius exactly the span passes, one beyond it does not."""
    anchors = [[-0.25, 0.0, 0.3], [0.25, 0.0, 0.3], [0.0, 0.125, 0.3], [0.0, -0.125, 0.3]]

    def frame(inertia_max: float) -> dict[str, Any]:
        return _with(lambda c: c["robot"].update(anchors=anchors, mass=1.0,
                                                 inertia=[0.2, 0.2, inertia_max]))
    assert list(checks.inertia_fits_the_frame(frame(0.25))) == []  # sqrt(0.25 / 1) = 0.5 m
    (line,) = checks.inertia_fits_the_frame(frame(0.26))
    assert line.startswith("robot.mass, robot.inertia: the EE's radius of gyration")


@pytest.mark.parametrize("axis, k", [("x", 0), ("y", 1), ("z", 2)])
def test_each_axis_spacing_is_held_to_the_sample_cap_alone(axis, k):
    """``sample_cap``: an axis whose own spacing plans more points than
    ``dataset.max_samples`` is refused naming that axis, at once (before any plan is built:
    a 1e-13 m spacing would plan 4e12 points)."""
    cfg = load_repo_config()
    spacing = list(cfg["sweeps"]["spacing"])
    spacing[k] = 1e-13
    cfg["sweeps"]["spacing"] = spacing
    (line,) = list(checks.sample_cap(cfg))
    assert f"points along {axis} alone" in line
