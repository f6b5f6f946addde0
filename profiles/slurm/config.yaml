# SLURM cluster: pip install snakemake-executor-plugin-slurm, then
#   snakemake --workflow-profile profiles/slurm
# Adjust the partition/account to your site here or on the command line:
#   --default-resources slurm_partition=compute slurm_account=myproject
# The stages that need more than the defaults below declare it themselves (RESOURCES in
# workflow/rules/common.smk), and a study's rules request what their stage does; override
# one rule here with set-resources, e.g.  set-resources: {modes: {mem_mb: 16000}}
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
