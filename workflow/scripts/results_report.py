"""Rule results_report: study swl.nc and total_swl.nc -> results.md (rollnoise.results_report)."""
from rollnoise import datasets, results_report

sm = snakemake  # noqa: F821 (injected by Snakemake)
text = results_report.results_markdown(datasets.read(sm.input.swl), sm.params.config_file,
                                       total=datasets.read(sm.input.total))
with open(sm.output[0], "w") as out:
    out.write(text)
with open(sm.log[0], "w") as log:
    log.write(f"wrote {sm.output[0]}\n")
