"""Contracts of cablefk.control.plant, cablefk.control.emulated and cablefk.physics.sim
(parameters and small helpers) stated in their docstrings and not pinned elsewhere.

Checks: ``plant_limits`` maps each config key to its own limit; ``MujocoPlant`` applies
``damping`` as (linear, angular) on the right dofs, refuses non-positive limits and a
negative ``fight_time`` (0 accepted) and a duration that is not a whole number of steps;
``Imperfections`` refuses negative magnitudes and zero segments, ``from_config`` passes the
seed and refuses unknown keys, ``case``/``only`` pick the right magnitudes and
``anchor_offsets`` are zeros when off; ``SimParams`` accepts ``tendon_timeconst`` at exactly
twice the step and zero damping, refuses negative damping, and round-trips through config;
``taut_guess`` is inclusive at ``L - TAUT_TOLERANCE``; ``initial_position`` is half the
largest anchor extent below the centroid.
"""

from __future__ import annotations

import numpy as np
import pytest

from cablefk.control import emulated
from cablefk.control.emulated import Imperfections
from cablefk.control.plant import MujocoPlant, plant_limits
from cablefk.physics import sim

from .conftest import paper_robot, uneven_robot


def test_plant_limits_map_each_key():
    cfg = {"plant_speed_limit": 1.0, "tension_limit": 2.0, "overstretch_limit": 3.0,
           "fight_time": 4.0}
    assert plant_limits(cfg) == {"speed_limit": 1.0, "tension_limit": 2.0,
                                 "overstretch_limit": 3.0, "fight_time": 4.0}


@pytest.fixture(scope="module")
def plant_model():
    return sim.build_model(paper_robot(), sim.SimParams())


def test_damping_is_linear_then_angular(plant_model):
    plant = MujocoPlant(paper_robot(), model=plant_model, damping=(0.3, 0.02))
    v = plant._vadr
    np.testing.assert_array_equal(plant.model.dof_damping[v:v + 3], 0.3)
    np.testing.assert_array_equal(plant.model.dof_damping[v + 3:v + 6], 0.02)


@pytest.mark.parametrize("name", ["speed_limit", "tension_limit", "overstretch_limit"])
def test_limits_must_be_positive(plant_model, name):
    with pytest.raises(ValueError, match=name):
        MujocoPlant(paper_robot(), model=plant_model, **{name: 0.0})


def test_fight_time_zero_is_accepted_and_negative_refused(plant_model):
    assert MujocoPlant(paper_robot(), model=plant_model, fight_time=0.0).fight_time == 0.0
    with pytest.raises(ValueError, match="fight_time"):
        MujocoPlant(paper_robot(), model=plant_model, fight_time=-0.01)
    with pytest.raises(ValueError, match="damping"):
        MujocoPlant(paper_robot(), model=plant_model, damping=(0.1, -0.1))


def test_advance_refuses_a_fraction_of_a_step(plant_model):
    plant = MujocoPlant(paper_robot(), model=plant_model)
    with pytest.raises(ValueError, match="not a multiple of the time step"):
        plant.advance(1.5 * plant.timestep)


@pytest.mark.parametrize("name", [*emulated.IMPERFECTIONS, "cable_radius",
                                  "cable_joint_damping", "cable_joint_armature"])
def test_negative_imperfections_are_refused(name):
    with pytest.raises(ValueError, match=f"emulated.{name}"):
        Imperfections(**{name: -1e-3})


def test_zero_or_fractional_segments_are_refused():
    for segments in (0, 2.5):
        with pytest.raises(ValueError, match="emulated.cable_segments"):
            Imperfections(cable_segments=segments)


def test_from_config_passes_the_seed_and_refuses_unknown_keys():
    imp = Imperfections.from_config({"anchor_error": 0.002}, seed=7)
    assert imp.seed == 7 and imp.anchor_error == 0.002
    with pytest.raises(ValueError, match="unknown keys"):
        Imperfections.from_config({"seed": 3})


def test_cases_pick_the_right_magnitudes():
    full = Imperfections(cable_axial_stiffness=1000.0, anchor_error=0.002,
                         encoder_resolution=1e-4, actuator_lag=0.05)
    assert full.case("nominal").active == ()
    assert full.case("all") == full
    one = full.case("encoder_resolution")
    assert one.active == ("encoder_resolution",) and one.encoder_resolution == 1e-4
    with pytest.raises(ValueError, match="name"):
        full.only("nominal")


def test_anchor_offsets_are_zero_when_off():
    np.testing.assert_array_equal(Imperfections(seed=3).anchor_offsets(4), np.zeros((4, 3)))
    robot = paper_robot()
    assert emulated.true_robot(robot, Imperfections()) is robot


def test_tendon_timeconst_at_twice_the_step_is_accepted():
    assert sim.SimParams(timestep=0.004, tendon_timeconst=0.008).tendon_timeconst == 0.008
    with pytest.raises(ValueError, match="sim.tendon_timeconst"):
        sim.SimParams(timestep=0.004, tendon_timeconst=0.0079)


def test_damping_may_be_zero_not_negative():
    params = sim.SimParams(linear_damping=0.0, angular_damping=0.0)
    assert (params.linear_damping, params.angular_damping) == (0.0, 0.0)
    for name in ("linear_damping", "angular_damping"):
        with pytest.raises(ValueError, match=f"sim.{name}"):
            sim.SimParams(**{name: -0.1})


def test_solimp_d_must_be_below_one():
    with pytest.raises(ValueError, match="sim.tendon_solimp"):
        sim.SimParams(tendon_solimp=(1.0, 0.99, 0.001))


def test_sim_params_round_trip_and_default():
    params = sim.SimParams(timestep=0.002, tendon_timeconst=0.005, max_steps=77)
    assert sim.SimParams.from_config(params.to_config()) == params
    assert sim.SimParams.from_config(None) == sim.SimParams()


def test_taut_guess_is_inclusive_at_the_tolerance():
    L = np.array([0.3, 0.3, 0.3])
    d = np.array([0.3 - sim.TAUT_TOLERANCE, 0.3 - 2 * sim.TAUT_TOLERANCE, 0.3])
    assert sim.taut_guess(d, L).tolist() == [True, False, True]


def test_initial_position_is_half_the_largest_extent_below_the_centroid():
    robot = uneven_robot()
    extent = np.ptp(robot.anchors, axis=0).max()
    assert sim.model_extent(robot) == pytest.approx(extent)
    np.testing.assert_allclose(sim.initial_position(robot),
                               robot.anchors.mean(axis=0) - [0.0, 0.0, 0.5 * extent])
