# Helpers of the parameter studies (rules in workflow/rules/studies.smk): the study tables, and
# the plan of which stages each variant recomputes (rollnoise.studies.StudyPlan, from the
# stages' config slices in rollnoise.slices).
import glob
import re

from rollnoise import studies as rollnoise_studies
from rollnoise.config import ConfigError, validate_config

STUDIES_DIR = config.get("studies_dir", "config/studies")


def _load_studies():
    loaded = {}
    for path in sorted(glob.glob(f"{STUDIES_DIR}/*.tsv")):
        study = rollnoise_studies.load_study(path, config, config.get("wheels_dir",
                                                                      "config/wheels"))
        for variant, overrides in study.variants.items():
            try:  # a variant's values obey the same schema and cross-key checks
                variant_config = rollnoise_studies.variant_config(config, overrides)
                validate_config(variant_config, "workflow/schemas/config.schema.yaml")
                check_config(variant_config)
            except ConfigError as exc:
                raise ConfigError(f"{study.where(variant)}: "
                                  f"{str(exc).split(': ', 1)[-1]}") from None
        loaded[study.name] = study
    for i, name in enumerate(config.get("studies", [])):
        if name not in loaded:
            raise ConfigError(f"{CONFIG_SOURCES.where(['studies', i])}: studies[{i}] = "
                              f"'{name}' has no table {STUDIES_DIR}/{name}.tsv; allowed: "
                              f"{', '.join(loaded) or 'none'}")
    return loaded


STUDIES = _load_studies()
PLAN = rollnoise_studies.StudyPlan(config, STUDIES, RESULTS)


def _study_rel(stage, ext):
    return rollnoise_studies.STUDY_FILES[stage].rsplit(".", 1)[0] + ext


def study_output(stage):
    """A variant's file of ``stage``: results/studies/{study}/{variant}/..."""
    return f"{RESULTS}/studies/{{study}}/{{variant}}/{rollnoise_studies.STUDY_FILES[stage]}"


def study_log(stage):
    return f"logs/studies/{{study}}/{{variant}}/{_study_rel(stage, '.log')}"


def study_benchmark(stage):
    return f"{RESULTS}/benchmarks/studies/{{study}}/{{variant}}/{_study_rel(stage, '.tsv')}"


def variant_response_wheels(study, variant):
    """The wheels whose responses ``variant`` of ``study`` recomputes
    (StudyPlan.response_wheels)."""
    return PLAN.response_wheels(study, variant, WHEELS)


def variant_response_rules():
    """(rule name, study, variant, wheels) of every variant that recomputes responses: one
    rule each, so that one job per speed serves all the wheels the variant changes (rule
    outputs cannot depend on a wildcard's value)."""
    out = []
    for study, table in STUDIES.items():
        for variant in table.variants:
            wheels = variant_response_wheels(study, variant)
            if wheels:
                name = re.sub(r"\W", "_", f"study_response_{study}_{variant}")
                out.append((name, study, variant, wheels))
    return out


def study_response_output(wheel):
    """A variant's response file of ``wheel`` (wildcards study, variant, speed)."""
    return study_output("response").replace("{wheel}", wheel)


def study_comparison(study):
    """[(variant, wheel, swl.nc)] compared for ``study`` (StudyPlan.comparison)."""
    return PLAN.comparison(study, WHEELS)


def study_info(study):
    """Name, table, variants and reference variant of ``study`` (the study_table params)."""
    s = STUDIES[study]
    return {"name": study, "path": s.path, "variants": s.variants, "reference": s.reference}


def study_outputs(names=None):
    """Comparison tables and figure of each study in ``names`` (default: config studies)."""
    names = config.get("studies", []) if names is None else names
    return [f"{RESULTS}/studies/{name}/{leaf}" for name in names
            for leaf in ("comparison.csv", "bands.csv", "figures/comparison.png")]
