# Project defaults: `snakemake --workflow-profile workflow/profiles/default ...` (make reproduce uses it).
cores: all
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
# What every rule asks for unless it says more (rules state only what differs): memory in MB,
# runtime in minutes. Used by cluster executors; a local run only checks them against --resources.
default-resources:
  mem_mb: 1000
  runtime: 5
