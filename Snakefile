# rollnoise: the study as a Snakemake workflow. Thin on purpose: config, schema, rules.
from snakemake.utils import min_version, validate

from rollnoise.config import ConfigSources, validate_config

min_version("8.20")

configfile: "config/config.yaml"

report: "workflow/report/workflow.rst"


# A bad config stops here, before any job, with one sentence naming file, key, allowed values;
# snakemake's validate then fills the schema defaults.
CONFIG_SOURCES = ConfigSources(["config/config.yaml", *workflow.overwrite_configfiles],
                               workflow.config_settings.config)
validate_config(config, "workflow/schemas/config.schema.yaml", CONFIG_SOURCES)
validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/mesh.smk"
include: "workflow/rules/matrices.smk"
include: "workflow/rules/modes.smk"
include: "workflow/rules/campbell.smk"
include: "workflow/rules/mobility.smk"
include: "workflow/rules/track.smk"
include: "workflow/rules/radiation.smk"
include: "workflow/rules/rail_radiation.smk"
include: "workflow/rules/response.smk"
include: "workflow/rules/total.smk"
include: "workflow/rules/studies.smk"
include: "workflow/rules/archive.smk"


rule all:
    input:
        all_outputs(),
        study_outputs(),
