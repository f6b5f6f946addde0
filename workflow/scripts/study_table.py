"""Rule study_table: the compared datasets of every variant -> comparison.csv."""

from rollnoise import datasets, studies

sm = snakemake  # noqa: F821 (injected by Snakemake)
entries = [tuple(e) for e in sm.params.entries]
data = [datasets.read(f) for f in sm.input.datasets]
if sm.params.kind == "track":
    table = studies.compare_track({v: ds for (v, _), ds in zip(entries, data, strict=True)})
elif sm.params.kind == "swl":
    table = studies.compare_swl(dict(zip(entries, data, strict=True)))
elif sm.params.kind == "modes":
    table = studies.compare_modes(dict(zip(entries, data, strict=True)))
else:
    raise ValueError(f"study {sm.params.study['name']}: no comparison for kind "
                     f"'{sm.params.kind}'")
table.to_csv(sm.output[0], index=False, float_format="%.8g")
with open(sm.log[0], "w") as log:
    log.write(f"{sm.params.study['name']} ({sm.params.study['path']}): {len(entries)} entries, "
              f"kind {sm.params.kind}, {len(table)} rows\n")
