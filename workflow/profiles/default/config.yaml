# Local execution: `snakemake --workflow-profile workflow/profiles/default`
# (Snakemake uses this profile automatically when run from the repository root.)
cores: all
rerun-triggers: [mtime, params, input, code]
printshellcmds: true
keep-going: false
