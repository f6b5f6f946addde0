# Local execution: `snakemake --workflow-profile profiles/default`
# (Snakemake uses this profile automatically when run from the repository root.)
cores: all
rerun-triggers: [mtime, params, input, code]
printshellcmds: true
keep-going: false
# The greedy scheduler: the default ILP one solves a PuLP/CBC problem at every scheduling round,
# which on this 2-core machine cost the main Snakemake process 1.7 CPU-s per job of the default
# study (greedy: 0.4 CPU-s per job); with two cores there is nothing for it to optimise.
scheduler: greedy
# Snakemake's job-rate limiter (default 100 jobs per 1 s) re-runs the job selection one
# timespan after every selection, and every finished job starts one more such chain: with the
# default, the selections of the quick study (72 jobs) cost the main process 34 CPU-s, with a
# 10 s timespan 17.5 CPU-s, both cores being shared with the jobs. A finished job still starts
# a selection at once; the longer timespan only lets Snakemake wait up to that long for its
# last timer when it exits, so 3 s.
max-jobs-per-timespan: 1000/3s
