# Example SLURM profile: `snakemake --profile workflow/profiles/slurm`.
# Needs snakemake-executor-plugin-slurm (pinned in requirements.lock) on the login node.
# Every rule declares threads and resources (mem_mb, runtime in minutes), which the plugin
# turns into sbatch requests; light rules are `localrules` and run on the login node.
executor: slurm
jobs: 100                  # jobs in the queue at once
rerun-incomplete: true
latency-wait: 60           # seconds to wait for a shared file system to show outputs
retries: 1
default-resources:
  slurm_account: "your_account"     # change: your SLURM account
  slurm_partition: "your_partition" # change: a CPU partition
  mem_mb: 2000
  runtime: 30
slurm-status-command: squeue
