"""Rules study_table and study_bands: the sound power of every variant and wheel ->
comparison.csv (overall levels versus speed) or bands.csv (band levels at three speeds), with
the differences to the reference variant (rollnoise.studies)."""
from pathlib import Path

from rollnoise import datasets, studies
from rollnoise.progress import script_logger

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
entries = [tuple(e) for e in sm.params.entries]
data = [datasets.read(f) for f in sm.input.datasets]
reference = sm.params.study["reference"]
bands = Path(sm.output[0]).name == "bands.csv"
compare = studies.compare_swl_bands if bands else studies.compare_swl
table = compare(dict(zip(entries, data, strict=True)), reference)
table.to_csv(sm.output[0], index=False, float_format="%.8g")
log.info(f"{sm.params.study['name']} ({sm.params.study['path']}): {len(entries)} entries, "
         f"reference variant {reference}, {len(table)} rows")
if table["difference_db"].notna().any():
    worst = table.loc[table["difference_db"].abs().idxmax()]
    log.info(f"largest difference to {reference}: {worst.to_dict()}")
