"""Rule results_report: study swl.nc and total_swl.nc -> results.md (rollnoise.reports.results)."""
from rollnoise import datasets
from rollnoise.progress import script_logger
from rollnoise.reports.results import results_markdown

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
text = results_markdown(datasets.read(sm.input.swl), sm.params.config_file,
                        total=datasets.read(sm.input.total))
with open(sm.output[0], "w") as out:
    out.write(text)
log.info(f"wrote {sm.output[0]}")
