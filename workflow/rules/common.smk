# Helpers shared by all rules: config slices (params), library code a rule depends on (inputs),
# and the list of final outputs of the study.
import os

from rollnoise.config import check_config
from rollnoise.stage_checks import check_track_stage_config

SRC = "src/rollnoise"
WHEELS = config["study"]["wheels"]
RESULTS = config.get("results_dir", "results")

CONFIG_SOURCE = ", ".join(map(str, workflow.overwrite_configfiles or ["config/config.yaml"]))
check_config(config, source=CONFIG_SOURCE)
check_track_stage_config(config, source=CONFIG_SOURCE)


def cfg(*keys):
    """The slice of config named by top-level keys: a rule's params, so a change reruns it."""
    return {key: config[key] for key in keys}


def code(*modules):
    """Library modules a rule imports (transitively), as inputs: editing one reruns the rule."""
    return [f"{SRC}/{m}.py" for m in (*modules, "datasets", "__init__")]


def wheel_file(wildcards):
    return os.path.join(config.get("wheels_dir", "config/wheels"), f"{wildcards.wheel}.yaml")


def all_outputs():
    out = []
    for wheel in WHEELS:
        out += [
            f"{RESULTS}/{wheel}/modes.nc",
            f"{RESULTS}/tables/natural_frequencies_{wheel}.csv",
            f"{RESULTS}/figures/mesh_{wheel}.png",
            f"{RESULTS}/figures/mode_shapes_{wheel}.png",
            f"{RESULTS}/{wheel}/radiation.nc",
            f"{RESULTS}/figures/radiation_efficiency_{wheel}.png",
        ]
    out += campbell_outputs()  # workflow/rules/campbell.smk
    out += mobility_outputs()  # workflow/rules/mobility.smk
    out += response_outputs()  # workflow/rules/response.smk
    out += [
        f"{RESULTS}/track.nc",
        f"{RESULTS}/contact_filter.nc",
        f"{RESULTS}/roughness.nc",
        f"{RESULTS}/tables/table01_track_parameters.csv",
        f"{RESULTS}/figures/track_mobility.png",
        f"{RESULTS}/figures/contact_filter.png",
        f"{RESULTS}/figures/roughness.png",
    ]
    return out
