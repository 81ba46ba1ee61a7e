"""The cable robot as an immutable value: geometry, mass properties, IK and Jacobians.

Conventions (docs/PAPER.md sections 2-3, DESIGN.md):

- World frame G: z up, gravity along -z. Units SI (m, kg, s, rad).
- Pose ``[x, y, z, alpha, beta, gamma]``: the position of the end-effector frame E origin,
  which is the centre of mass, and the fixed-axis X-Y-Z angles with
  ``R = Rz(gamma) @ Ry(beta) @ Rx(alpha)`` (eq. 2).
- Cable ``i`` joins the anchor ``a_i`` (world frame) to the attachment ``b_i``
  (EE frame). Its length is ``L_i = || a_i - c - R b_i ||`` (eq. 1).

Everything is vectorised over leading axes: a pose array of shape ``(..., 6)`` gives
lengths of shape ``(..., n)``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cablefk.model import config as _config

FloatArray = NDArray[np.float64]

#: Minimum distance (m) between two anchors for them to count as distinct.
_MIN_ANCHOR_GAP = 1e-9


def rotation(angles: ArrayLike) -> FloatArray:
    """Rotation matrices ``Rz(gamma) Ry(beta) Rx(alpha)`` (eq. 2).

    Args:
        angles: ``(..., 3)`` array ``[alpha, beta, gamma]`` in rad.

    Returns:
        ``(..., 3, 3)`` rotation matrices mapping EE-frame vectors to the world frame.
    """
    ang = np.asarray(angles, dtype=float)
    if ang.shape[-1:] != (3,):
        raise ValueError(f"angles: expected shape (..., 3), got {ang.shape}")
    ca, cb, cg = np.cos(ang[..., 0]), np.cos(ang[..., 1]), np.cos(ang[..., 2])
    sa, sb, sg = np.sin(ang[..., 0]), np.sin(ang[..., 1]), np.sin(ang[..., 2])
    rot = np.empty(ang.shape[:-1] + (3, 3))
    rot[..., 0, 0] = cg * cb
    rot[..., 0, 1] = cg * sb * sa - sg * ca
    rot[..., 0, 2] = cg * sb * ca + sg * sa
    rot[..., 1, 0] = sg * cb
    rot[..., 1, 1] = sg * sb * sa + cg * ca
    rot[..., 1, 2] = sg * sb * ca - cg * sa
    rot[..., 2, 0] = -sb
    rot[..., 2, 1] = cb * sa
    rot[..., 2, 2] = cb * ca
    return rot


def rotation_angle(rot: ArrayLike) -> FloatArray:
    """Rotation angles (rad, in ``[0, pi]``) of ``(..., 3, 3)`` rotation matrices.

    For the angle between two orientations pass ``R_a^T R_b``.
    """
    rot = np.asarray(rot, dtype=float)
    return np.arccos(np.clip((np.trace(rot, axis1=-2, axis2=-1) - 1) / 2, -1.0, 1.0))


def angles_from_rotation(rot: ArrayLike) -> FloatArray:
    """Canonical ``[alpha, beta, gamma]`` (rad) of rotation matrices, inverse of :func:`rotation`.

    Angles are read off the matrix, never accumulated, so they lie in
    ``alpha, gamma in (-pi, pi]`` and ``beta in [-pi/2, pi/2]``.

    Args:
        rot: ``(..., 3, 3)`` rotation matrices.

    Returns:
        ``(..., 3)`` angles in rad.
    """
    r = np.asarray(rot, dtype=float)
    beta = np.arcsin(np.clip(-r[..., 2, 0], -1.0, 1.0))
    alpha = np.arctan2(r[..., 2, 1], r[..., 2, 2])
    gamma = np.arctan2(r[..., 1, 0], r[..., 0, 0])
    return np.stack([alpha, beta, gamma], axis=-1)


def _as_points(value: Any, name: str) -> FloatArray:
    arr = np.array(value, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != 3 or arr.shape[0] < 1:
        raise ValueError(
            f"robot.{name}: expected a list of [x, y, z] points, got shape {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"robot.{name}: contains NaN or infinite values")
    return arr


@dataclasses.dataclass(frozen=True, eq=False)
class Robot:
    """An under-constrained cable robot with a rigid end-effector.

    Attributes:
        anchors: ``(n, 3)`` anchor points ``a_i`` in the world frame, m.
        attachments: ``(n, 3)`` attachment points ``b_i`` in the EE frame, m, relative to
            the centre of mass.
        mass: EE mass, kg.
        inertia: ``(3,)`` principal moments ``[Ixx, Iyy, Izz]`` about the centre of mass in
            the EE frame, kg m^2.
        gravity: gravitational acceleration magnitude, m/s^2 (acts along -z).
    """

    anchors: FloatArray
    attachments: FloatArray
    mass: float
    inertia: FloatArray
    gravity: float = 9.81

    def __post_init__(self) -> None:
        anchors = _as_points(self.anchors, "anchors")
        attachments = _as_points(self.attachments, "attachments")
        if anchors.shape != attachments.shape:
            raise ValueError(
                f"robot.attachments: {anchors.shape[0]} anchors but {attachments.shape[0]} "
                "attachments (robot.anchors); "
                "each cable needs one of each"
            )
        gaps = np.linalg.norm(anchors[:, None, :] - anchors[None, :, :], axis=-1)
        i, j = np.nonzero(np.triu(gaps < _MIN_ANCHOR_GAP, k=1))
        if i.size:
            raise ValueError(
                f"robot.anchors: anchors a{i[0] + 1} and a{j[0] + 1} coincide at "
                f"{anchors[i[0]].tolist()}. Table 1 as printed has a3 = a4; use the corrected "
                "anchors of the erratum (docs/PAPER.md section 4, reports/assumptions.md)"
            )
        inertia = np.array(self.inertia, dtype=float).reshape(-1)
        if inertia.shape != (3,) or not np.all(np.isfinite(inertia)):
            raise ValueError(f"robot.inertia: expected 3 finite values, got {self.inertia!r}")
        if np.any(inertia <= 0):
            raise ValueError(f"robot.inertia: moments must be positive, got {inertia.tolist()}")
        excess = 2 * inertia - inertia.sum()  # a moment minus the sum of the other two
        if np.any(excess > 1e-12 * inertia.sum()):  # rounding of an exact equality passes
            k = int(np.argmax(excess))
            raise ValueError(
                f"robot.inertia: {inertia.tolist()} is not the inertia of a rigid body: "
                f"{('Ixx', 'Iyy', 'Izz')[k]} = {inertia[k]:g} > {inertia.sum() - inertia[k]:g}, "
                "the sum of the other two; make each principal moment (kg m^2) at most the sum "
                "of the other two (MuJoCo refuses the model otherwise)")
        for name in ("mass", "gravity"):
            value = float(getattr(self, name))
            if not np.isfinite(value) or value <= 0:
                raise ValueError(f"robot.{name}: must be a positive finite number, got {value}")
            object.__setattr__(self, name, value)
        for arr in (anchors, attachments, inertia):
            arr.setflags(write=False)
        object.__setattr__(self, "anchors", anchors)
        object.__setattr__(self, "attachments", attachments)
        object.__setattr__(self, "inertia", inertia)

    @classmethod
    def from_config(cls, robot_config: Mapping[str, Any]) -> Robot:
        """Build a robot from the ``robot`` section of ``config.yaml`` (validated by schema)."""
        _config.validate(dict(robot_config), section="robot")
        return cls(
            anchors=robot_config["anchors"],
            attachments=robot_config["attachments"],
            mass=robot_config["mass"],
            inertia=robot_config["inertia"],
            gravity=robot_config.get("gravity", 9.81),
        )

    def to_config(self) -> dict[str, Any]:
        """The ``robot`` config section that rebuilds this robot."""
        return {
            "anchors": self.anchors.tolist(),
            "attachments": self.attachments.tolist(),
            "mass": self.mass,
            "inertia": self.inertia.tolist(),
            "gravity": self.gravity,
        }

    def replace(self, **changes: Any) -> Robot:
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)

    @property
    def n_cables(self) -> int:
        """Number of cables ``n``."""
        return int(self.anchors.shape[0])

    @property
    def weight(self) -> float:
        """EE weight ``m g``, N."""
        return self.mass * self.gravity

    @staticmethod
    def rotation(angles: ArrayLike) -> FloatArray:
        """``(..., 3)`` angles -> ``(..., 3, 3)`` rotation, eq. 2 (see :func:`rotation`)."""
        return rotation(angles)

    def _check_poses(self, poses: ArrayLike, name: str = "poses") -> FloatArray:
        p = np.asarray(poses, dtype=float)
        if p.shape[-1:] != (6,):
            raise ValueError(f"{name}: expected shape (..., 6) [x, y, z, alpha, beta, gamma], "
                             f"got {p.shape}")
        if not np.all(np.isfinite(p)):
            raise ValueError(f"{name}: contains NaN or infinite values")
        return p

    def attachment_points(self, poses: ArrayLike) -> FloatArray:
        """World positions ``c + R b_i`` of the attachments, ``(..., 6) -> (..., n, 3)``, m."""
        p = self._check_poses(poses)
        rot = rotation(p[..., 3:])
        return p[..., None, :3] + np.einsum("...jk,ik->...ij", rot, self.attachments)

    def cable_vectors(self, poses: ArrayLike) -> FloatArray:
        """Cable vectors ``l_i = a_i - c - R b_i``, from ``B_i`` to ``A_i`` (eq. 1), (..., n, 3)."""
        return self.anchors - self.attachment_points(poses)

    def ik(self, poses: ArrayLike) -> FloatArray:
        """Inverse kinematics, eq. 1: poses ``(..., 6)`` -> cable lengths ``(..., n)``, m."""
        return np.linalg.norm(self.cable_vectors(poses), axis=-1)

    def jacobian(self, pose: ArrayLike) -> FloatArray:
        """Cable-length Jacobian ``J`` (n, 6) with ``dL/dt = J @ [v; omega]``.

        ``v`` is the velocity of the centre of mass and ``omega`` the angular velocity, both
        in the world frame. Row ``i`` is ``[u_i, (R b_i) x u_i]`` with ``u_i = -s_i`` the
        unit vector from the anchor ``A_i`` to the attachment ``B_i``. The paper's eq. 4
        stacks ``[s_i, (R b_i) x s_i]`` with ``s_i`` from ``B_i`` to ``A_i``, so
        ``J = -J_paper^T`` and the paper's eq. 3 reads ``dL/dt = -J_paper^T t``.
        """
        p = self._check_poses(pose, "pose")
        if p.shape != (6,):
            raise ValueError(f"pose: expected shape (6,), got {p.shape}")
        r = rotation(p[3:]) @ self.attachments.T  # (3, n): R b_i
        to_b = p[:3, None] + r - self.anchors.T  # (3, n): A_i -> B_i
        u = to_b / np.linalg.norm(to_b, axis=0)
        return np.hstack([u.T, np.cross(r.T, u.T)])

    def point_mass_jacobian(self, c: ArrayLike) -> FloatArray:
        """Point-mass control Jacobian (n, 3): rows ``e_i = (c - a_i)^T / ||c - a_i||``.

        With ``b_i = 0`` the length rates are ``dL/dt = J @ dc/dt`` (docs/PAPER.md eq. J).
        """
        cc = np.asarray(c, dtype=float)
        if cc.shape != (3,) or not np.all(np.isfinite(cc)):
            raise ValueError(f"c: expected a finite position of shape (3,), got {cc!r}")
        d = cc - self.anchors
        dist = np.linalg.norm(d, axis=1, keepdims=True)
        if np.any(dist < _MIN_ANCHOR_GAP):
            raise ValueError(f"c: position {cc.tolist()} coincides with an anchor")
        return d / dist

    def check_lengths(self, lengths: ArrayLike, name: str = "lengths") -> FloatArray:
        """Validate cable lengths ``(..., n)``: finite, positive, right count. Returns floats."""
        return check_lengths(lengths, self.n_cables, name)


def check_lengths(lengths: ArrayLike, n_cables: int | None, name: str = "lengths",
                  max_ndim: int | None = None) -> FloatArray:
    """Validate cable lengths ``(..., n)``: finite, positive, ``n_cables`` per sample.

    Args:
        lengths: the array to check, m.
        n_cables: lengths per sample, or None to accept any count.
        name: the argument name used in error messages.
        max_ndim: refuse arrays with more dimensions than this (None: any).

    Returns:
        The lengths as a float array.
    """
    arr = np.asarray(lengths, dtype=float)
    if (arr.ndim == 0 or (max_ndim is not None and arr.ndim > max_ndim)
            or (n_cables is not None and arr.shape[-1] != n_cables)):
        raise ValueError(f"{name}: expected cable lengths, {n_cables or 'n'} per sample, got "
                         f"shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: contains NaN or infinite values")
    if np.any(arr <= 0):
        raise ValueError(f"{name}: cable lengths must be positive (m)")
    return arr
