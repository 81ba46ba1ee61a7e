"""An emulated robot: the MuJoCo plant with the imperfections a real robot has.

The paper's hardware run (section 5, Figs. 15-16) cannot be repeated here, so its role is
played by a plant that differs from the model the FK network learned. Each imperfection has
a magnitude; zero turns it off, and with every one off :class:`EmulatedPlant` is exactly the
nominal :class:`cablefk.control.plant.MujocoPlant`.

- **Elastic cables** (``cable_axial_stiffness`` ``EA``, N): cable ``i`` of length ``L_i`` is a
  spring of stiffness ``EA / L_i`` (N/m) that pulls only when stretched past ``L_i``
  (a MuJoCo tendon spring with a dead band ``[0, L_i]``, no limit).
- **Cable mass** (``cable_density``, kg/m): each cable is a chain of ``cable_segments``
  capsules joined by ball joints, as the paper's SimMechanics model, hung from its anchor and
  pinned to the EE attachment by a connect constraint. Reeling changes every link's length
  (and mass) at run time. With elastic cables too, the first link also gets a slide joint
  along its axis with the whole cable's stiffness ``EA / L_i`` (springs between the light
  links would need a far smaller time step); the chain then also stretches under its own
  weight near the anchor, a small error of this lumped compliance.
- **Anchor position errors** (``anchor_error``, m): the plant's anchors are the nominal ones
  plus a Gaussian offset per axis with this standard deviation (seeded).
- **Encoder quantisation** (``encoder_resolution``, m): measured lengths are the true ones
  rounded to whole counts from the start lengths (the paper's reference point).
- **Actuator lag** (``actuator_lag``, s): the physical length follows the command as a
  first-order system with this time constant (updated every physics step).

Units SI.
"""

from __future__ import annotations

import dataclasses
import math
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cablefk import streams
from cablefk.control.plant import MujocoPlant
from cablefk.model.robot import Robot

FloatArray = NDArray[np.float64]

#: Imperfections in the order the report lists them.
IMPERFECTIONS = ("cable_axial_stiffness", "cable_density", "anchor_error",
                 "encoder_resolution", "actuator_lag")


@dataclasses.dataclass(frozen=True)
class Imperfections:
    """Magnitudes of the emulated plant's imperfections (0 = off); the ``emulated`` config.

    Attributes:
        cable_axial_stiffness: cable axial stiffness ``EA``, N (0: inextensible).
        cable_density: cable mass per length, kg/m (0: massless).
        cable_segments: capsules per cable when it has mass, count.
        cable_radius: capsule radius (for the links' inertia), m.
        cable_joint_damping: viscous damping of each ball joint of a chain, N m s/rad
            (internal friction; it also keeps the light links stable at the sim's step).
        cable_joint_armature: rotor-like inertia added to each ball joint, kg m^2 (numerical
            regularisation of the light links).
        anchor_error: standard deviation of each anchor coordinate's error, m.
        encoder_resolution: length per encoder count, m (0: exact).
        actuator_lag: first-order time constant of the winches, s (0: instantaneous).
        seed: seed of the anchor errors.
    """

    cable_axial_stiffness: float = 0.0
    cable_density: float = 0.0
    cable_segments: int = 8
    cable_radius: float = 0.001
    cable_joint_damping: float = 1e-4
    cable_joint_armature: float = 1e-6
    anchor_error: float = 0.0
    encoder_resolution: float = 0.0
    actuator_lag: float = 0.0
    seed: int = 0

    def __post_init__(self) -> None:
        for name in (*IMPERFECTIONS, "cable_radius", "cable_joint_damping",
                     "cable_joint_armature"):
            value = float(getattr(self, name))
            if not np.isfinite(value) or value < 0:
                raise ValueError(f"emulated.{name}: must be a finite number >= 0, got {value}")
            object.__setattr__(self, name, value)
        if int(self.cable_segments) != self.cable_segments or self.cable_segments < 1:
            raise ValueError(f"emulated.cable_segments: must be a positive integer, "
                             f"got {self.cable_segments}")
        object.__setattr__(self, "cable_segments", int(self.cable_segments))

    @classmethod
    def from_config(cls, cfg: Mapping[str, Any], seed: int = 0) -> Imperfections:
        """Build from the ``emulated.imperfections`` mapping and the root seed."""
        names = {f.name for f in dataclasses.fields(cls)} - {"seed"}
        unknown = sorted(set(cfg) - names)
        if unknown:
            raise ValueError(f"emulated.imperfections: unknown keys {unknown}")
        return cls(seed=int(seed), **dict(cfg))

    @property
    def active(self) -> tuple[str, ...]:
        """Names of the imperfections that are on."""
        return tuple(name for name in IMPERFECTIONS if getattr(self, name) > 0)

    def only(self, name: str) -> Imperfections:
        """A copy with every imperfection but ``name`` off."""
        if name not in IMPERFECTIONS:
            raise ValueError(f"name: expected one of {IMPERFECTIONS}, got {name!r}")
        off = {k: 0.0 for k in IMPERFECTIONS if k != name}
        return dataclasses.replace(self, **off)

    def none(self) -> Imperfections:
        """A copy with every imperfection off (the nominal plant)."""
        return dataclasses.replace(self, **{k: 0.0 for k in IMPERFECTIONS})

    def case(self, name: str) -> Imperfections:
        """The imperfections of a named case: ``"nominal"`` (none), ``"all"``, or one name."""
        if name == "nominal":
            return self.none()
        if name == "all":
            return self
        return self.only(name)

    def anchor_offsets(self, n: int) -> FloatArray:
        """``(n, 3)`` anchor errors, m (zeros when off; seeded draw otherwise)."""
        if self.anchor_error == 0:
            return np.zeros((n, 3))
        rng = streams.rng(self.seed, "emulated_anchors")
        return rng.normal(0.0, self.anchor_error, size=(n, 3))


def true_robot(robot: Robot, imperfections: Imperfections) -> Robot:
    """The physical robot of the emulated plant (anchors with their errors)."""
    if imperfections.anchor_error == 0:
        return robot
    return robot.replace(anchors=robot.anchors + imperfections.anchor_offsets(robot.n_cables))


def _chain_xml(robot: Robot, imp: Imperfections, lengths: FloatArray, solref: str,
               solimp: str) -> tuple:
    """Chain bodies and connect constraints (MJCF elements) for every cable."""
    from cablefk.physics.sim import mjcf_numbers

    k, rad = imp.cable_segments, imp.cable_radius
    chains, connects = [], []
    for i, a in enumerate(robot.anchors):
        seg = float(lengths[i]) / k
        parent = ET.Element("body", name=f"cable{i}_0", pos=mjcf_numbers(a))
        chains.append(parent)
        for j in range(k):
            body = parent if j == 0 else ET.SubElement(parent, "body", name=f"cable{i}_{j}",
                                                       pos=mjcf_numbers([0, 0, -seg]))
            ET.SubElement(body, "joint", name=f"cable{i}_{j}_ball", type="ball",
                          damping=repr(imp.cable_joint_damping),
                          armature=repr(imp.cable_joint_armature))
            if imp.cable_axial_stiffness > 0 and j == 0:
                # The whole cable's compliance in one spring at the anchor: springs between
                # the light links would need a far smaller time step.
                ET.SubElement(body, "joint", name=f"cable{i}_stretch", type="slide",
                              axis="0 0 -1",
                              stiffness=repr(imp.cable_axial_stiffness / float(lengths[i])))
            ET.SubElement(body, "geom", type="capsule", fromto=mjcf_numbers([0, 0, 0, 0, 0, -seg]),
                          size=repr(rad), mass=repr(imp.cable_density * seg),
                          contype="0", conaffinity="0", rgba=".1 .1 .1 1")
            parent = body
        ET.SubElement(parent, "site", name=f"cable{i}_tip", pos=mjcf_numbers([0, 0, -seg]))
        connects.append(ET.Element("connect", site1=f"cable{i}_tip", site2=f"attach{i}",
                                   solref=solref, solimp=solimp))
    return chains, connects


def emulated_xml(robot: Robot, imp: Imperfections, sim_params: Any,
                 lengths: ArrayLike) -> str:
    """MJCF of the emulated plant: :func:`cablefk.physics.sim.model_xml` with the cable changes.

    Args:
        robot: the *physical* robot (anchors with errors, see :func:`true_robot`).
        imp: the imperfections.
        sim_params: :class:`cablefk.physics.sim.SimParams` (time step, damping, tendon softness).
        lengths: ``(n,)`` initial cable lengths, m (the chains are built to them).
    """
    from cablefk.physics import sim

    lengths = robot.check_lengths(lengths)
    root = ET.fromstring(sim.model_xml(robot, sim_params, lengths=lengths))
    tendons = root.find("tendon")
    if imp.cable_density > 0:
        # The chains carry the load; the tendons stay only as unlimited length sensors.
        for spatial in tendons.findall("spatial"):
            spatial.set("limited", "false")
            spatial.attrib.pop("range", None)
        # The pin at the EE is as stiff as the sim's cables (same solref and solimp).
        solref = f"{sim_params.tendon_timeconst!r} {sim_params.tendon_dampratio!r}"
        solimp = sim.mjcf_numbers(sim_params.tendon_solimp)
        chains, connects = _chain_xml(robot, imp, lengths, solref, solimp)
        root.find("worldbody").extend(chains)
        equality = root.find("equality")
        if equality is None:
            equality = ET.SubElement(root, "equality")
        equality.extend(connects)
    elif imp.cable_axial_stiffness > 0:
        for i, spatial in enumerate(tendons.findall("spatial")):
            spatial.set("limited", "false")
            spatial.attrib.pop("range", None)
            spatial.set("stiffness", repr(imp.cable_axial_stiffness / float(lengths[i])))
            spatial.set("springlength", f"0 {float(lengths[i])!r}")
    return ET.tostring(root, encoding="unicode")


class EmulatedPlant(MujocoPlant):
    """The MuJoCo plant with config-set imperfections (see the module docstring).

    Args:
        robot: the nominal robot (what the controller and the FK model know).
        imperfections: the magnitudes (all zero: the nominal plant exactly).
        sim_params: :class:`cablefk.physics.sim.SimParams` of the model.
        lengths: ``(n,)`` lengths the chains are built to (only used with cable mass), m.
        limits: ``speed_limit``, ``tension_limit``, ``overstretch_limit``, ``fight_time``
            of :class:`cablefk.control.plant.MujocoPlant`.
    """

    def __init__(self, robot: Robot, imperfections: Imperfections, sim_params: Any = None,
                 lengths: ArrayLike | None = None, **limits: float) -> None:
        import mujoco

        from cablefk.physics import sim

        self.nominal_robot = robot
        self.imperfections = imp = imperfections
        physical = true_robot(robot, imp)
        params = sim_params if sim_params is not None else sim.SimParams()
        if imp.cable_density > 0 or imp.cable_axial_stiffness > 0:
            if lengths is None:
                lengths = sim.initial_lengths(physical)
            model = mujoco.MjModel.from_xml_string(emulated_xml(physical, imp, params, lengths))
            model.dof_damping[3:6] = params.angular_damping
        else:
            model = sim.build_model(physical, params)
        super().__init__(physical, model=model, sim_params=params, **limits)
        self._physical = np.full(self.n, np.nan)
        self._reference = np.full(self.n, np.nan)
        self._chain = self._chain_indices() if imp.cable_density > 0 else None
        self._attach = np.array([self._mj.mj_name2id(self.model, self._mj.mjtObj.mjOBJ_SITE,
                                                     f"attach{i}") for i in range(self.n)])
        self._eq_type = int(mujoco.mjtConstraint.mjCNSTR_EQUALITY)

    # -- the cables ---------------------------------------------------------------------------
    def _chain_indices(self) -> dict[str, Any]:
        mj, m = self._mj, self.model
        k = self.imperfections.cable_segments
        body = np.array([[mj.mj_name2id(m, mj.mjtObj.mjOBJ_BODY, f"cable{i}_{j}")
                          for j in range(k)] for i in range(self.n)])
        tip = np.array([mj.mj_name2id(m, mj.mjtObj.mjOBJ_SITE, f"cable{i}_tip")
                        for i in range(self.n)])
        geom = np.array([[m.body_geomadr[b] for b in row] for row in body])
        ball = np.array([[m.jnt_qposadr[m.body_jntadr[b]] for b in row] for row in body])
        slide = None
        if self.imperfections.cable_axial_stiffness > 0:
            slide = np.array([m.body_jntadr[row[0]] + 1 for row in body])
        eq_rows = np.arange(m.neq - self.n, m.neq)
        return {"body": body, "tip": tip, "geom": geom, "ball": ball, "slide": slide,
                "eq": eq_rows}

    def set_cable_lengths(self, lengths: FloatArray) -> None:
        """Set the physical lengths: tendon limits, spring dead bands or chain links."""
        self._physical = np.array(lengths, dtype=float)
        self._tension_at = math.nan
        imp, m = self.imperfections, self.model
        if self._chain is not None:
            self._set_chain(self._physical)
        elif imp.cable_axial_stiffness > 0:
            m.tendon_lengthspring[:self.n, 1] = self._physical
            m.tendon_stiffness[:self.n] = imp.cable_axial_stiffness / self._physical
        else:
            super().set_cable_lengths(self._physical)

    def _set_chain(self, lengths: FloatArray) -> None:
        imp, m, c = self.imperfections, self.model, self._chain
        k, rad = imp.cable_segments, imp.cable_radius
        seg = lengths / k  # (n,)
        mass = imp.cable_density * seg
        axial = 0.5 * mass * rad**2
        transverse = mass * (3 * rad**2 + seg**2) / 12.0
        for i in range(self.n):
            bodies = c["body"][i]
            m.body_pos[bodies[1:], 2] = -seg[i]
            m.body_ipos[bodies, 2] = -seg[i] / 2
            m.body_mass[bodies] = mass[i]
            m.body_inertia[bodies] = [transverse[i], transverse[i], axial[i]]
            m.geom_pos[c["geom"][i], 2] = -seg[i] / 2
            m.geom_size[c["geom"][i], 1] = seg[i] / 2
            m.site_pos[c["tip"][i], 2] = -seg[i]
            if c["slide"] is not None:
                m.jnt_stiffness[c["slide"][i]] = imp.cable_axial_stiffness / lengths[i]

    def _straighten_chains(self) -> None:
        """Point every chain straight from its anchor towards its attachment."""
        mj, d = self._mj, self.data
        attach = self.robot.attachment_points(self.pose())
        for i in range(self.n):
            u = attach[i] - self.robot.anchors[i]
            u /= np.linalg.norm(u)
            quat = np.zeros(4)
            # Rotation taking the link axis -z onto u.
            mj.mju_quatZ2Vec(quat, -u)
            adr = self._chain["ball"][i]
            d.qpos[adr[0]:adr[0] + 4] = quat
            for a in adr[1:]:
                d.qpos[a:a + 4] = [1.0, 0.0, 0.0, 0.0]
        mj.mj_forward(self.model, d)

    # -- the Plant interface ------------------------------------------------------------------
    def reset(self, lengths: ArrayLike, settle_time: float = 0.0) -> None:
        """Rest at the equilibrium of ``lengths`` (the physical robot's), then settle."""
        lengths = self.robot.check_lengths(lengths).astype(float)
        self._mj.mj_resetData(self.model, self.data)
        self._fight_start = None
        self._reference = lengths.copy()
        self.apply(lengths)
        self.set_cable_lengths(lengths)
        self.set_pose(self.start_pose(lengths))
        if self._chain is not None:
            self._straighten_chains()
        self.advance(settle_time)
        self.data.time = 0.0

    def apply(self, lengths: FloatArray) -> None:
        """Command lengths; without lag they become the physical lengths at once."""
        self._commanded = np.array(lengths, dtype=float)
        if self.imperfections.actuator_lag == 0 or not np.all(np.isfinite(self._physical)):
            self.set_cable_lengths(self._commanded)

    def advance(self, duration: float) -> None:
        """Step the dynamics; with lag, the lengths move towards the command every step."""
        steps = self._steps(duration)
        tau = self.imperfections.actuator_lag
        if tau == 0:
            super().advance(duration)
            return
        # Exact first-order response over one step with the command held.
        blend = 1.0 - np.exp(-self.timestep / tau)
        for _ in range(steps):
            self.set_cable_lengths(self._physical + blend * (self._commanded - self._physical))
            self._mj.mj_step(self.model, self.data)
        if steps:
            self._mj.mj_forward(self.model, self.data)

    def measured_lengths(self) -> FloatArray:
        """The physical lengths as the encoders count them from the start lengths, m."""
        q = self.imperfections.encoder_resolution
        if q == 0:
            return self._physical.copy()
        ref = self._reference
        return ref + q * np.round((self._physical - ref) / q)

    def _tensions(self) -> FloatArray:
        """Cable tensions ``(n,)`` N: spring, chain-end constraint or tendon-limit force."""
        imp = self.imperfections
        if self._chain is not None:
            d = self.data
            nefc = d.nefc
            out = np.zeros(self.n)
            rows = np.flatnonzero(d.efc_type[:nefc] == self._eq_type)
            for i, eq in enumerate(self._chain["eq"]):
                mine = rows[d.efc_id[rows] == eq]
                out[i] = float(np.linalg.norm(d.efc_force[mine]))
            return out
        if imp.cable_axial_stiffness > 0:
            stretch = np.maximum(self.data.ten_length[:self.n] - self._physical, 0.0)
            return imp.cable_axial_stiffness / self._physical * stretch
        return super()._tensions()

    def overstretch(self) -> float:
        """How far the cables give way beyond their lengths, m: the gap at a chain's pin,
        0 for springs (their stretch is physical; the tension limit catches a fight), the
        tendon-limit stretch otherwise."""
        if self._chain is not None:
            tips = self.data.site_xpos[self._chain["tip"]]
            return float(np.linalg.norm(tips - self.data.site_xpos[self._attach], axis=1).max())
        if self.imperfections.cable_axial_stiffness > 0:
            return 0.0
        return super().overstretch()

    def physical_lengths(self) -> FloatArray:
        """Current physical (unstretched) cable lengths ``(n,)``, m."""
        return self._physical.copy()
