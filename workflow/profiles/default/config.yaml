# Used automatically by `snakemake` run from the repository root (Snakemake's default profile).
cores: all
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
