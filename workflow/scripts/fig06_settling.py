"""Fig. 6: the EE released from several poses comes to rest at the same lowest point.

The physical model (real mass and inertia, the config's free-joint damping, no fictitious
masses) is released at rest from random poses inside every cable length, at fixed lengths.
"""

import mujoco
import numpy as np

from cablefk import files, streams
from cablefk.model.robot import Robot
from cablefk.physics import release, sim
from cablefk.report import plots


def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    params = sim.SimParams.from_config(sm.params.sim)
    cfg = sm.params.figure
    lengths = robot.ik(np.r_[cfg["position"], 0.0, 0.0, 0.0])
    rest = sim.settle(robot, lengths, params=params)
    rng = streams.rng(sm.params.seed, "fig06_settling")
    poses = release.release_poses(robot, lengths, rest.pose, cfg, rng)
    model = release.physical_model(robot, params, lengths)
    data = mujoco.MjData(model)
    fig, axes = plots.figure(2, 2, figsize=(8, 6), sharex=True)
    finals = []
    for k, pose in enumerate(poses):
        t, com, pe = release.simulate_release(model, data, robot, pose, float(cfg["duration"]))
        finals.append(np.linalg.norm(com[-1] - rest.pose[:3]))
        for j, ax in enumerate(axes.flat[:3]):
            ax.plot(t, 1e3 * com[:, j], lw=1, color=f"C{k}", label=f"release {k + 1}")
        axes[1, 1].plot(t, 1e3 * (pe - robot.weight * rest.pose[2]), lw=1, color=f"C{k}")
    for j, (ax, name) in enumerate(zip(axes.flat[:3], "xyz", strict=False)):
        ax.axhline(1e3 * rest.pose[j], color="k", ls="--", lw=0.8, label="lowest point (eq. 5)")
        ax.set_ylabel(f"{name} of the COM (mm)")
    # symlog: the soft tendon limits let the rest pose sit a few micrometres below eq. 5's.
    axes[1, 1].set_yscale("symlog", linthresh=1e-3)
    axes[1, 1].set_ylim(bottom=-1e-2)
    axes[1, 1].axhline(0.0, color="k", ls="--", lw=0.8)
    axes[1, 1].set_ylabel("potential energy m g (z - z_min) (mJ)")
    for ax in axes[1]:
        ax.set_xlabel("time (s)")
    axes[0, 0].legend(fontsize=6)
    plots.finish(fig, sm.output[0],
                 f"Fig. 6 (reproduced): {len(poses)} releases at fixed lengths "
                 f"{np.round(lengths, 4).tolist()} m\nall come to rest within "
                 f"{1e6 * max(finals):.2g} um of the lowest point (physical model, damping "
                 f"{params.linear_damping:g} N s/m, {params.angular_damping:g} N m s/rad)",
                 fontsize=8)


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
