# SLURM profile: `snakemake --profile workflow/profiles/slurm` (README, "On a cluster").
# Needs snakemake-executor-plugin-slurm (pinned in requirements.lock) on the login node.
# Every rule declares threads and resources (mem_mb, runtime in minutes), which the plugin
# turns into sbatch requests; light rules are `localrules` and run on the login node.
# Tested on a real single-node SLURM 22.05 by `make test-slurm` (tests/test_slurm.py).
executor: slurm
jobs: 100                  # at most this many jobs in the queue at once
rerun-incomplete: true
latency-wait: 60           # seconds to wait for a shared file system to show a job's outputs
retries: 1
# How the plugin learns that a job finished. Its default is `sacct` wherever the sacct binary
# exists, but without accounting (AccountingStorageType=accounting_storage/none) sacct answers
# "Slurm accounting storage is disabled" and the run waits forever with every job done.
# `squeue` asks the controller, which keeps finished jobs for MinJobAge (default 300 s); the
# plugin itself goes back to sacct if MinJobAge is shorter than 3x its first status check (40 s).
# Works with and without accounting.
slurm-status-command: squeue
# Replacing these on the command line (--default-resources ...) replaces the whole list:
# give all four there.
default-resources:
  slurm_account: "your_account"     # change: your SLURM account
  slurm_partition: "your_partition" # change: a CPU partition
  mem_mb: 2000
  runtime: 30
