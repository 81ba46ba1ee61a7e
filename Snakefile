# cablefk: replication of the LoLiMoT forward-kinematics paper, from config.yaml.
# `snakemake --cores all` builds every figure and table; `snakemake --cores 2 figures/<name>.png`
# builds one figure and only what it needs. See README.md.
import os

configfile: os.path.join(workflow.basedir, "config.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/geometry.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/data.smk"
include: "workflow/rules/train.smk"
include: "workflow/rules/validate.smk"
include: "workflow/rules/control.smk"
include: "workflow/rules/exact.smk"
include: "workflow/rules/certify.smk"


rule all:
    default_target: True
    input:
        ALL_TARGETS,
