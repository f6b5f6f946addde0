# Helpers shared by all rules: config slices (params), library code a rule depends on (inputs),
# and the list of final outputs of the study.
import os

from rollnoise import config as rollnoise_config
from rollnoise.codedeps import module_closure
from rollnoise.config import check_config
from rollnoise.rail_radiation import check_rail_radiation
from rollnoise.stage_checks import check_track_stage_config

SRC = "src/rollnoise"
WHEELS = config["study"]["wheels"]
RESULTS = config.get("results_dir", "results")

CONFIG_SOURCE = str(CONFIG_SOURCES)  # CONFIG_SOURCES (Snakefile): the merged config files
check_config(config, source=CONFIG_SOURCES)
check_track_stage_config(config, source=CONFIG_SOURCE)
check_rail_radiation(config, source=CONFIG_SOURCES.where(["rail_radiation"]))


wildcard_constraints:
    wheel="[A-Za-z0-9_-]+",  # a wheel name is one path component (keeps rules unambiguous)


def cfg(*keys):
    """The slice of config named by top-level keys: a rule's params, so a change reruns it."""
    return {key: config[key] for key in keys}


def code(*modules):
    """Library modules a rule uses, closed over their imports (rollnoise.codedeps), as its
    inputs, so that editing any module the rule reaches reruns it. List only the modules the
    script imports directly (datasets is always included, as scripts write with it)."""
    return [f"{SRC}/{m}.py" for m in module_closure((*modules, "datasets"), SRC)]


def wheel_file(wildcards):
    return os.path.join(config.get("wheels_dir", "config/wheels"), f"{wildcards.wheel}.yaml")


def own_radiation(wheel):
    """The wheel's own BEM is needed: modal radiation, or no other wheel's efficiencies borrowed
    (radiation.efficiencies_from; the wheelset's BEM is the most expensive job of the study)."""
    rad = config.get("radiation", {})
    borrowed = rad.get("efficiencies_from", {}).get(wheel, wheel) != wheel
    return rad.get("model", "efficiency") == "modal" or not borrowed


def all_outputs():
    out = []
    for wheel in WHEELS:
        out += [
            f"{RESULTS}/{wheel}/modes.nc",
            f"{RESULTS}/tables/natural_frequencies_{wheel}.csv",
            f"{RESULTS}/figures/mesh_{wheel}.png",
            f"{RESULTS}/figures/mode_shapes_{wheel}.png",
        ]
        if own_radiation(wheel):
            out += [f"{RESULTS}/{wheel}/radiation.nc",
                    f"{RESULTS}/figures/radiation_efficiency_{wheel}.png"]
    out += campbell_outputs()  # workflow/rules/campbell.smk
    out += mobility_outputs()  # workflow/rules/mobility.smk
    out += response_outputs()  # workflow/rules/response.smk
    out += total_outputs()     # workflow/rules/total.smk
    out += [
        f"{RESULTS}/track.nc",
        f"{RESULTS}/contact_filter.nc",
        f"{RESULTS}/roughness.nc",
        f"{RESULTS}/tables/table01_track_parameters.csv",
        f"{RESULTS}/figures/track_mobility.png",
        f"{RESULTS}/figures/track_decay_rate.png",
        f"{RESULTS}/figures/contact_filter.png",
        f"{RESULTS}/figures/roughness.png",
        f"{RESULTS}/rail_radiation.nc",
        f"{RESULTS}/figures/rail_radiation_efficiency.png",
    ]
    return out


# Helpers of the campbell stage (rules in workflow/rules/campbell.smk)
def campbell_outputs():
    """Final outputs of the rotation stage for all_outputs()."""
    out = [f"{RESULTS}/figures/campbell_{wheel}.png" for wheel in WHEELS]
    out.append(f"{RESULTS}/tables/critical_speeds.csv")
    out.append(f"{RESULTS}/reports/results_rotation.md")
    if "straight_web" in WHEELS:
        out += [
            f"{RESULTS}/figures/fig02_frequency_shift_gyroscopic.png",
            f"{RESULTS}/figures/fig03_frequency_shift_stress_stiffening.png",
        ]
    if "wheelset" in WHEELS:
        out.append(f"{RESULTS}/figures/fig04_wheelset_modes_n0_n1.png")
    return out


# Helpers of the mobility stage (rules in workflow/rules/mobility.smk)
def speed_label(speed):
    """File label of a train speed (km/h): 350 -> '350', 12.5 -> '12.5'."""
    return f"{float(speed):g}"



def rigid_body_params(wheel, conf=None):
    """Wheelset rigid-body parameters for hub-clamped wheels (none for the full wheelset) of the
    config ``conf`` (default: the study's)."""
    return rollnoise_config.rigid_body_params(config if conf is None else conf, wheel)



def rigid_body_input(wheel, results=RESULTS):
    """{rigid_body: the study wheelset's rigid_body.nc} if the wheel models of ``wheel`` take
    its mass or roll inertia from the wheelset mesh (config values null), else {}."""
    source = rollnoise_config.rigid_body_mesh_wheel(config, wheel)
    return {"rigid_body": f"{results}/{source}/rigid_body.nc"} if source else {}



def mobility_slice(wheel, conf=None):
    """The config slice of the wheel models (mobility and response rules alike) of the config
    ``conf`` (default: the study's; a parameter study passes its variant's)."""
    conf = config if conf is None else conf
    return {"study": {"models": conf["study"]["models"]}, "damping": conf["damping"],
            "wheelset_rigid_body": rigid_body_params(wheel, conf)}



def mobility_outputs():
    """Final outputs of the mobility stage for all_outputs(): Fig. 5 (its mobility file)."""
    return [f"{RESULTS}/figures/fig05_mobilities.png"] if "straight_web" in WHEELS else []



# Helpers of the track stage (rules in workflow/rules/track.smk)
# Track keys only the total-noise stage reads (the sleepers' radiating face): left out of the
# track and response slices, so that changing them reruns the totals only.
TOTAL_ONLY_TRACK_KEYS = ("sleeper_radiation",)


def track_slice(conf=None):
    """{"track": the track section without TOTAL_ONLY_TRACK_KEYS} of ``conf`` (default: the
    study's): the track of the track, table and response rules."""
    conf = config if conf is None else conf
    return {"track": {key: value for key, value in conf["track"].items()
                      if key not in TOTAL_ONLY_TRACK_KEYS}}


def roughness_files(wildcards):
    """CSV spectra named in config roughness (inputs, so editing one reruns the stage)."""
    r = config["roughness"]
    files = [r["file"]] if r["spectrum"] == "file" and r.get("file") else []
    return files + ([r["wheel_file"]] if r.get("wheel_file") else [])


def contact_filter_table(wildcards):
    """The contact-filter table CSV named in config (an input: editing it reruns the filter)."""
    table = config["contact"]["filter"].get("table")
    return {"table": table} if table else {}


# Helpers of the radiation stage (rules in workflow/rules/radiation.smk).
# The config values the BEM reads: air, mesh density, the harmonics and the analysis range.
# Not radiation.model: the efficiencies (eq. 36) and the modal radiation resistance come from
# the same solve, so choosing between them reruns only the responses and the sound power.
RADIATION_KEYS = {"radiation": ("air_density", "sound_speed", "elements_per_wavelength"),
                  "harmonics": ("max",), "frequency": ("min_hz", "max_hz")}


def radiation_slice(conf=None):
    """The radiation rule's config slice of ``conf`` (default: the study's config)."""
    conf = config if conf is None else conf
    return {section: {key: conf[section][key] for key in keys if key in conf[section]}
            for section, keys in RADIATION_KEYS.items()}


# Helpers of the rail radiation stage (rules in workflow/rules/rail_radiation.smk).
# The config values the rail BEM reads: its own section, the air and the analysis range (the
# band centres). Not the track: the efficiencies are tabulated over k_x/k, so a track change
# never reruns the BEM.
def rail_radiation_slice(conf=None):
    """The rail_radiation rule's config slice of ``conf`` (default: the study's config)."""
    conf = config if conf is None else conf
    rad = conf.get("radiation", {})
    return {"rail_radiation": conf.get("rail_radiation", {}),
            "radiation": {k: rad[k] for k in ("air_density", "sound_speed") if k in rad},
            "frequency": {k: conf["frequency"][k] for k in ("min_hz", "max_hz")}}


def rail_profile_file(wildcards):
    """The rail profile CSV (an input: editing it reruns the rail BEM)."""
    return config.get("rail_radiation", {}).get("profile", "config/rails/60E1.csv")


# Helpers of the response stage (rules in workflow/rules/response.smk)
def speeds_present(wanted):
    """The speeds of ``wanted`` that the study computes (figures skip the others)."""
    have = [float(v) for v in config["study"]["speeds_kmh"]]
    return [v for v in map(float, wanted) if v in have]


def figure_wheel():
    return "straight_web" if "straight_web" in WHEELS else WHEELS[0]


def radiation_input(wildcards):
    """radiation.nc of the wheel (BEM), or the user's efficiency table (config radiation.table)."""
    table = config["radiation"].get("table")
    source = config["radiation"].get("efficiencies_from", {}).get(wildcards.wheel, wildcards.wheel)
    if config["radiation"].get("model", "efficiency") == "modal":
        source = wildcards.wheel                      # modal R_n belongs to the wheel's own modes
    return table if table else f"{RESULTS}/{source}/radiation.nc"


def response_files(wheel):
    return [f"{RESULTS}/{wheel}/response/{speed_label(v)}.nc" for v in config["study"]["speeds_kmh"]]


def response_outputs():
    """Final outputs of the response and sound-power stages for all_outputs()."""
    out = [f for wheel in WHEELS for f in response_files(wheel)]
    out += [f"{RESULTS}/{wheel}/swl.nc" for wheel in WHEELS]
    out += [f"{RESULTS}/swl.nc", f"{RESULTS}/tables/overall_swl.csv",
            f"{RESULTS}/tables/swl_differences.csv", f"{RESULTS}/results.md",
            f"{RESULTS}/figures/fig11_frames_velocity.png",
            f"{RESULTS}/figures/contact_forces_350.png"]
    out += [f"{RESULTS}/figures/{name}.png" for name in SWL_FIGURES]
    return out



# Helpers of the total-noise stage (rules in workflow/rules/total.smk)
def total_slice(conf=None):
    """The total_swl rule's config slice of ``conf`` (default: the study's): the whole track
    (sleeper face; the rail waves that pick the rail efficiency's wavenumber ratio) and air."""
    conf = config if conf is None else conf
    return {"track": conf["track"],
            "radiation": {key: conf["radiation"][key] for key in ("air_density", "sound_speed")
                          if key in conf["radiation"]}}


def total_outputs():
    """Final outputs of the total-noise stage for all_outputs()."""
    return [f"{RESULTS}/total_swl.nc", f"{RESULTS}/figures/total_lwa_difference_vs_speed.png"] \
        + [f"{RESULTS}/figures/total_swl_spectra_{wheel}.png" for wheel in WHEELS]
