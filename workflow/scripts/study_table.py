"""Rules study_table and study_bands: the sound power of every variant and wheel ->
comparison.csv (overall levels versus speed, of the wheel and of the total rolling noise with
rail and sleepers) or bands.csv (the wheel's band levels at three speeds), with the
differences to the reference variant (rollnoise.study_tables)."""
from pathlib import Path

from rollnoise import datasets, study_tables
from rollnoise.progress import script_logger

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
entries = [tuple(e) for e in sm.params.entries]
data = [datasets.read(f) for f in sm.input.datasets]
reference = sm.params.study["reference"]
bands = Path(sm.output[0]).name == "bands.csv"
swls = dict(zip(entries, data, strict=True))
if bands:
    table = study_tables.compare_swl_bands(swls, reference)
else:   # overall levels of the wheel and of the total rolling noise (rollnoise.total)
    totals = {v: datasets.read(f) for v, f in zip(sm.params.total_variants, sm.input.totals,
                                                  strict=True)}
    table = study_tables.compare_swl(swls, reference, totals)
table.to_csv(sm.output[0], index=False, float_format="%.8g")
log.info(f"{sm.params.study['name']} ({sm.params.study['path']}): {len(entries)} entries, "
         f"reference variant {reference}, {len(table)} rows")
if table["difference_db"].notna().any():
    worst = table.loc[table["difference_db"].abs().idxmax()]
    log.info(f"largest difference to {reference}: {worst.to_dict()}")
