# SLURM cluster: pip install snakemake-executor-plugin-slurm, then
#   snakemake --workflow-profile profiles/slurm
# Resources per rule; adjust the partition/account to your site (or set them on the command line:
#   --default-resources slurm_partition=compute slurm_account=myproject).
executor: slurm
jobs: 100
latency-wait: 60
rerun-triggers: [mtime, params, input, code]
# CPUs per task: the SLURM executor requests each rule's threads (modes, radiation,
# rail_radiation and contact_filter run two worker processes); a cpus_per_task resource here
# would replace them and put both workers on one CPU.
default-resources:
  mem_mb: 2000
  runtime: 20       # minutes
set-resources:
  matrices: {mem_mb: 4000, runtime: 20}
  modes: {mem_mb: 8000, runtime: 30}
  radiation: {mem_mb: 8000, runtime: 60}
  mobility: {mem_mb: 2000, runtime: 10}
  response: {mem_mb: 4000, runtime: 15}
