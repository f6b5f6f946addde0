# rollnoise: the study as a Snakemake workflow. Thin on purpose: config, schema, rules.
from snakemake.utils import min_version, validate

min_version("8.20")

configfile: "config/config.yaml"


validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/mesh.smk"
include: "workflow/rules/matrices.smk"
include: "workflow/rules/modes.smk"
include: "workflow/rules/campbell.smk"
include: "workflow/rules/mobility.smk"
include: "workflow/rules/track.smk"
include: "workflow/rules/radiation.smk"
include: "workflow/rules/response.smk"


rule all:
    input:
        all_outputs(),
