# Project defaults: `snakemake --workflow-profile workflow/profiles/default ...` (make reproduce uses it).
cores: all
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
