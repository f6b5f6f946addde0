# Helpers of the parameter studies (rules in workflow/rules/studies.smk): the study tables,
# the stages a variant touches, its files and config slices.
import glob
import os

from snakemake.utils import Paramspace

from rollnoise import config as rollnoise_config
from rollnoise import studies as rollnoise_studies
from rollnoise.config import ConfigError, validate_config

STUDIES_DIR = config.get("studies_dir", "config/studies")
STUDY_NAME = r"[A-Za-z0-9_-]+"
VARIANT_NAME = r"[A-Za-z0-9_.+-]+"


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
# Paramspace holds each study table; its rows are the variants. Folders are named by the
# variant column, not Paramspace's key~value pattern (dotted keys are no wildcard names).
STUDY_SPACES = {name: Paramspace(study.table()) for name, study in STUDIES.items()}

def _slice_keys(rule):
    """Top-level config keys of a stage rule whose only param is ``config_slice=cfg(...)``;
    a variant re-derives the same slice from its own config, so adding a key to the rule's
    cfg() needs no change here. Anything else stops the workflow (a variant must never run
    with the main study's values)."""
    params = dict(getattr(rules, rule).params.items())
    slice_ = params.get("config_slice")
    if set(params) != {"config_slice"} or not isinstance(slice_, dict) or any(
            k not in config or config[k] != v for k, v in slice_.items()):
        raise WorkflowError(f"workflow/rules/studies.smk: rule {rule} params are "
                            f"{sorted(params)}; the study rules expect only config_slice="
                            "cfg(...); update STUDY_STAGES and its use-rule block")
    return list(slice_)


# stage -> (dotted config keys its params read, upstream stages). "wheel": a profile value.
STUDY_STAGES = {
    "profile": (["wheel"], []),
    "mesh": (_slice_keys("mesh"), ["profile"]),
    "matrices": (_slice_keys("matrices"), ["mesh"]),
    "modes": (_slice_keys("modes"), ["mesh", "matrices"]),
    "track": (["track", "contact", "material", "frequency"], []),
    "rigid_body": (_slice_keys("rigid_body"), ["mesh"]),
    "radiation": ([f"{section}.{key}" for section, keys in RADIATION_KEYS.items()
                   for key in keys], ["mesh", "modes"]),
    "roughness": (_slice_keys("roughness"), []),
    "contact_filter": (_slice_keys("contact_filter"), ["roughness"]),
    "response": (["frequency", "track", "contact", "material", "radiation.model",
                  "study.models", "damping", "wheelset_rigid_body"],
                 ["modes", "rigid_body", "contact_filter", "roughness"]),
    "swl": (["radiation", "frequency", "study.speeds_kmh"], ["response", "radiation"]),
    "rail_radiation": (["rail_radiation", "radiation.air_density", "radiation.sound_speed",
                        "frequency.min_hz", "frequency.max_hz"], []),
    # the total of every wheel of the study: its swl and responses (per wheel, see
    # variant_touches), the rail's radiation, the sleeper face and the track's waves, and air
    "total_swl": (["track", "radiation.air_density", "radiation.sound_speed"],
                  ["swl", "response", "rail_radiation"]),
}
STUDY_FILES = {"profile": "wheels/{wheel}.yaml", "mesh": "{wheel}/mesh.nc",
               "matrices": "{wheel}/matrices.nc", "modes": "{wheel}/modes.nc",
               "track": "track.nc", "rigid_body": "{wheel}/rigid_body.nc",
               "radiation": "{wheel}/radiation.nc", "roughness": "roughness.nc",
               "contact_filter": "contact_filter.nc", "response": "{wheel}/response/{speed}.nc",
               "swl": "{wheel}/swl.nc", "rail_radiation": "rail_radiation.nc",
               "total_swl": "total_swl.nc"}


def study_config(study, variant):
    """The config of ``variant`` of ``study`` (the main config with the variant's values)."""
    return rollnoise_studies.variant_config(config, STUDIES[study].variants[variant])


def radiation_wheel(wheel, conf=None):
    """The wheel whose radiation.nc the SWL of ``wheel`` uses under config ``conf`` (default:
    the study's): its own for modal radiation, else radiation.efficiencies_from."""
    rad = (config if conf is None else conf)["radiation"]
    if rad.get("model", "efficiency") == "modal":
        return wheel
    return rad.get("efficiencies_from", {}).get(wheel, wheel)


def borrowed_modal(study, variant, wheel):
    """A modal-radiation variant of a wheel that borrows another wheel's efficiencies: its
    modal radiation resistance would need the wheel's own BEM (the wheelset's is the costliest
    job of a study), so the variant leaves that wheel out. Set radiation.efficiencies_from: {}
    to compare it too."""
    rad = study_config(study, variant)["radiation"]
    return (rad.get("model", "efficiency") == "modal"
            and rad.get("efficiencies_from", {}).get(wheel, wheel) != wheel)


def variant_rigid_body_wheel(study, variant, wheel):
    """The wheel whose rigid_body.nc the variant's wheel models of ``wheel`` read, or None."""
    return rollnoise_config.rigid_body_mesh_wheel(study_config(study, variant), wheel)


def _upstream_wheel(study, variant, stage, up, wheel):
    """The wheel of upstream stage ``up`` of ``stage`` for ``wheel`` (None: not an input)."""
    if (stage, up) == ("swl", "radiation"):
        return radiation_wheel(wheel, study_config(study, variant))
    if (stage, up) == ("response", "rigid_body"):
        return variant_rigid_body_wheel(study, variant, wheel)
    return wheel


def variant_touches(study, variant, stage, wheel=None):
    """Whether ``variant`` of ``study`` changes anything ``stage`` (for ``wheel``) depends on."""
    keys, upstream = STUDY_STAGES[stage]
    changes = {variant: STUDIES[study].changes(variant)}
    if rollnoise_studies.touches(changes, keys, wheel):
        return True
    if stage == "total_swl":          # one file over all wheels: any wheel's inputs count
        return variant_touches(study, variant, "rail_radiation") or any(
            variant_touches(study, variant, up, w) for up in ("swl", "response")
            for w in variant_total_wheels(study, variant))
    for up in upstream:
        up_wheel = _upstream_wheel(study, variant, stage, up, wheel)
        if (up_wheel is not None or (stage, up) != ("response", "rigid_body")) \
                and variant_touches(study, variant, up, up_wheel):
            return True
    return False


def stage_path(stage, study, variant, wheel=None, speed=None):
    """The variant's file of ``stage``, or the main study's if the variant does not touch it."""
    rel = STUDY_FILES[stage].format(wheel=wheel, speed=speed)
    if variant_touches(study, variant, stage, wheel):
        return f"{RESULTS}/studies/{study}/{variant}/{rel}"
    if stage == "profile":
        return os.path.join(config.get("wheels_dir", "config/wheels"), f"{wheel}.yaml")
    return f"{RESULTS}/{rel}"


def stage_input(stage):
    return lambda w: stage_path(stage, w.study, w.variant, getattr(w, "wheel", None),
                                getattr(w, "speed", None))


def variant_cfg(w, *keys):
    """The variant's config slice (top-level keys), as cfg() gives the main study's."""
    vc = study_config(w.study, w.variant)
    return {key: vc[key] for key in keys}


def _check_params(rule, expected):
    """Guard: the stage rule's params are those re-derived below for a variant (else a
    variant would silently run with the main study's values): a mismatch stops the workflow."""
    have = {k: v for k, v in getattr(rules, rule).params.items()}
    problem = None
    if set(have) != set(expected):
        problem = (f"workflow/rules/studies.smk: rule {rule} has params {sorted(have)}, the "
                   f"study rules re-derive {sorted(expected)}; update STUDY_STAGES and the "
                   "use-rule block")
    for name, keys in expected.items():
        if problem is None and isinstance(have[name], dict) and keys is not None \
                and set(have[name]) != set(keys):
            problem = (f"workflow/rules/studies.smk: rule {rule} params {name} has keys "
                       f"{sorted(have[name])}, STUDY_STAGES gives {sorted(keys)}")
    if problem:
        raise WorkflowError(problem)


def _study_log(stage):
    return f"logs/studies/{{study}}/{{variant}}/{stage}/{{wheel}}.log"


def _variant_rigid_body_input(w):
    source = variant_rigid_body_wheel(w.study, w.variant, w.wheel)
    return ({"rigid_body": stage_path("rigid_body", w.study, w.variant, source)}
            if source else {})


def _variant_roughness_files(w):
    r = study_config(w.study, w.variant)["roughness"]
    files = [r["file"]] if r["spectrum"] == "file" and r.get("file") else []
    return files + ([r["wheel_file"]] if r.get("wheel_file") else [])


def _variant_contact_filter_table(w):
    table = variant_cfg(w, "contact")["contact"]["filter"].get("table")
    return {"table": table} if table else {}


def _variant_speeds(w):
    return study_config(w.study, w.variant)["study"]["speeds_kmh"]


def _variant_swl_radiation(w):
    table = variant_cfg(w, "radiation")["radiation"].get("table")
    return table or stage_path("radiation", w.study, w.variant,
                               radiation_wheel(w.wheel, study_config(w.study, w.variant)))


def variant_total_wheels(study, variant):
    """The wheels in the variant's total_swl.nc: those its comparison keeps."""
    return [w for w in WHEELS if not borrowed_modal(study, variant, w)]


def _variant_total_input(w):
    """swl and response files of every wheel of the variant's total (stage_path: the main
    study's where the variant changes nothing they depend on)."""
    wheels = variant_total_wheels(w.study, w.variant)
    return {"swl": [stage_path("swl", w.study, w.variant, wheel) for wheel in wheels],
            "responses": [stage_path("response", w.study, w.variant, wheel, f"{float(v):g}")
                          for wheel in wheels for v in _variant_speeds(w)]}


def study_totals(study):
    """[(variant, total_swl.nc)] of ``study``: every variant's total rolling noise."""
    return [(v, stage_path("total_swl", study, v)) for v in STUDY_SPACES[study]["variant"]]


def study_comparison(study):
    """[(variant, wheel, swl.nc)] compared for ``study``: the sound power of every variant and
    wheel (a modal-radiation variant leaves out a wheel that borrows efficiencies)."""
    return [(v, wheel, stage_path("swl", study, v, wheel))
            for v in STUDY_SPACES[study]["variant"] for wheel in WHEELS
            if not borrowed_modal(study, v, wheel)]


def study_outputs(names=None):
    """Comparison tables and figure of each study in ``names`` (default: config studies)."""
    names = config.get("studies", []) if names is None else names
    return [f"{RESULTS}/studies/{name}/{leaf}" for name in names
            for leaf in ("comparison.csv", "bands.csv", "figures/comparison.png")]
