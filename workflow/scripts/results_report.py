"""Rule results_report: study swl.nc -> results.md (rollnoise.reports.results)."""
from rollnoise import datasets
from rollnoise.reports.results import results_markdown

sm = snakemake  # noqa: F821 (injected by Snakemake)
text = results_markdown(datasets.read(sm.input.swl), sm.params.config_file)
with open(sm.output[0], "w") as out:
    out.write(text)
with open(sm.log[0], "w") as log:
    log.write(f"wrote {sm.output[0]}\n")
