"""Rule study_profile: wheel profile + a variant's profile overrides -> variant profile file."""

import yaml

from rollnoise.config import load_yaml
from rollnoise.geometry import profile_from_mapping
from rollnoise.progress import script_logger
from rollnoise.studies import merge_profile

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
profile = merge_profile(load_yaml(sm.input.profile), sm.params.overrides)
profile_from_mapping(profile, sm.output[0])  # a bad override fails here, with the file named
with open(sm.output[0], "w") as out:
    out.write(f"# {sm.input.profile} with study overrides {sm.params.overrides}\n")
    yaml.safe_dump(profile, out, sort_keys=False)
log.info(f"{sm.input.profile} + {sm.params.overrides} -> {sm.output[0]}")
