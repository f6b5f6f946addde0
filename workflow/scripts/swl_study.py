"""Rule swl_study: {wheel}/swl.nc -> study swl.nc, tables overall_swl.csv, swl_differences.csv."""
from rollnoise import datasets, soundpower
from rollnoise.progress import script_logger

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
per_wheel = {w: datasets.read(p) for w, p in zip(sm.params.wheels, sm.input.swl, strict=True)}
study = soundpower.study_dataset(per_wheel)
datasets.write(study, sm.output.swl, {"wheels": list(sm.params.wheels)}, sm.input.swl)
soundpower.overall_table(study).to_csv(sm.output.overall, index=False)
if "eulerian" in study["model"].values:
    soundpower.difference_table(study).to_csv(sm.output.differences, index=False)
else:
    with open(sm.output.differences, "w") as out:
        out.write("# no eulerian model in study.models: no differences\n")
log.info(f"wrote {sm.output.swl}")
