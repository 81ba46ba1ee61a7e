"""Rule model_xml: the MJCF model of the robot (results/model.xml), to open in the viewer."""

from cablefk import files
from cablefk.model.robot import Robot
from cablefk.physics import sim


def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    files.write_text(sim.model_xml(robot, sim.SimParams.from_config(sm.params.sim)), sm.output[0])


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
