# Helpers shared by all rules: config slices (params), library code a rule depends on (inputs),
# and the list of final outputs of the study.
import os

from rollnoise.codedeps import compile_bytecode, script_files
from rollnoise.config import (check_config, own_radiation, radiation_wheel,
                              rigid_body_mesh_wheel)
from rollnoise.slices import SLICES
from rollnoise.rail_profile import check_rail_radiation
from rollnoise.stage_checks import check_track_stage_config

SRC = "src/rollnoise"
WHEELS = config["study"]["wheels"]
RESULTS = config.get("results_dir", "results")
FIGURES = config["figures"]  # the wheels and speeds of the single-wheel figures
BEM_WHEELS = [wheel for wheel in WHEELS if own_radiation(config, wheel)]  # their own BEM

CONFIG_SOURCE = str(CONFIG_SOURCES)  # CONFIG_SOURCES (Snakefile): the merged config files
check_config(config, source=CONFIG_SOURCES)
check_track_stage_config(config, source=CONFIG_SOURCE)
check_rail_radiation(config, source=CONFIG_SOURCES.where(["rail_radiation"]))
compile_bytecode()  # the jobs' interpreters read it instead of compiling the library


# What a cluster job of a stage requests beyond the profile's default-resources (memory in MB,
# run time in minutes; a local run is limited by them only under --resources). Declared on the
# stage rules, so a study's rules (use rule ... with) and a variant's response rule request the
# same as the main study's; profiles/slurm may override per rule (set-resources).
RESOURCES = {
    "matrices": {"mem_mb": 4000, "runtime": 20},
    "modes": {"mem_mb": 8000, "runtime": 30},
    "radiation": {"mem_mb": 8000, "runtime": 60},
    "mobility": {"mem_mb": 2000, "runtime": 10},
    "response": {"mem_mb": 4000, "runtime": 15},
}


# every wildcard of the workflow: one path component each (keeps the rules unambiguous)
wildcard_constraints:
    wheel="[A-Za-z0-9_-]+",
    speed=r"[0-9]+(\.[0-9]+)?",
    study="[A-Za-z0-9_-]+",
    variant=r"[A-Za-z0-9_.+-]+",


def job_config(w):
    """The config of a job: its study variant's (wildcards study and variant), else the study's."""
    return PLAN.config(getattr(w, "study", None), getattr(w, "variant", None))


def stage_slice(stage):
    """params.config_slice of a stage rule: rollnoise.slices of the job's config and wheel (a
    study rule inherits it and so gets its variant's slice)."""
    return lambda w: SLICES[stage](job_config(w), getattr(w, "wheel", None))


def stage_slices(stage, wheels):
    """params.config_slices of a job over several wheels (``wheels(w)``): the stage's slice
    of each."""
    return lambda w: {wheel: SLICES[stage](job_config(w), wheel) for wheel in wheels(w)}


def stage_file(stage, w, wheel=None, speed=None):
    """The file of ``stage`` a job reads: its variant's where the variant changes the stage,
    else the main study's (rollnoise.studies.StudyPlan.path)."""
    return PLAN.path(stage, getattr(w, "study", None), getattr(w, "variant", None),
                     wheel or getattr(w, "wheel", None), speed or getattr(w, "speed", None))


def stage_input(stage):
    return lambda w: stage_file(stage, w)


def code_of(script):
    """The library files a rule's script (path relative to workflow/) reaches: its rollnoise
    imports, closed over theirs (rollnoise.codedeps), as the rule's inputs, so that editing
    a module reruns exactly the rules whose scripts import it."""
    return script_files(f"workflow/{script}", SRC)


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
        ]
        if wheel in BEM_WHEELS:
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
def rotation_figures():
    """The figures of the rotation stage: every wheel's Campbell diagram, Figs 2 and 3 (of
    ``figures.wheel``) and Fig. 4 (of ``figures.wheelset``) where those wheels are studied."""
    out = [f"{RESULTS}/figures/campbell_{wheel}.png" for wheel in WHEELS]
    if FIGURES["wheel"] in WHEELS:
        out += [
            f"{RESULTS}/figures/fig02_frequency_shift_gyroscopic.png",
            f"{RESULTS}/figures/fig03_frequency_shift_stress_stiffening.png",
        ]
    if FIGURES["wheelset"] in WHEELS:
        out.append(f"{RESULTS}/figures/fig04_wheelset_modes_n0_n1.png")
    return out


def campbell_outputs():
    """Final outputs of the rotation stage for all_outputs()."""
    return rotation_figures() + [f"{RESULTS}/tables/critical_speeds.csv",
                                 f"{RESULTS}/reports/results_rotation.md"]


# Helpers of the mobility stage (rules in workflow/rules/mobility.smk)
def speed_label(speed):
    """File label of a train speed (km/h): 350 -> '350', 12.5 -> '12.5'."""
    return f"{float(speed):g}"



def rigid_body_file(w, wheel):
    """The wheelset's rigid_body.nc if the wheel models of ``wheel`` take its mass or roll
    inertia from the wheelset mesh (config values null), else None."""
    source = rigid_body_mesh_wheel(job_config(w), wheel)
    return stage_file("rigid_body", w, source) if source else None


def rigid_body_input(w):
    """{rigid_body: rigid_body_file of the job's wheel}, or {} if it reads none."""
    path = rigid_body_file(w, w.wheel)
    return {"rigid_body": path} if path else {}


def mobility_outputs():
    """Final outputs of the mobility stage for all_outputs(): Fig. 5 (its mobility file)."""
    return [f"{RESULTS}/figures/fig05_mobilities.png"] if FIGURES["wheel"] in WHEELS else []



# Helpers of the track stage (rules in workflow/rules/track.smk)
def roughness_files(w):
    """CSV spectra named in config roughness (inputs, so editing one reruns the stage)."""
    r = job_config(w)["roughness"]
    files = [r["file"]] if r["spectrum"] == "file" and r.get("file") else []
    return files + ([r["wheel_file"]] if r.get("wheel_file") else [])


def contact_filter_table(w):
    """The contact-filter table CSV named in config (an input: editing it reruns the filter)."""
    table = job_config(w)["contact"]["filter"].get("table")
    return {"table": table} if table else {}


# Helpers of the rail radiation stage (rules in workflow/rules/rail_radiation.smk)
def rail_profile_file(w):
    """The rail profile CSV of the job's config (an input: editing it reruns the rail BEM)."""
    return job_config(w).get("rail_radiation", {}).get("profile", "config/rails/60E1.csv")


# Helpers of the response stage (rules in workflow/rules/response.smk)
def speeds_present(wanted):
    """The speeds of ``wanted`` that the study computes (figures skip the others)."""
    have = [float(v) for v in config["study"]["speeds_kmh"]]
    return [v for v in map(float, wanted) if v in have]


def figure_wheel():
    """The wheel of Fig. 11 and the contact forces: config figures.wheel, else the first."""
    return FIGURES["wheel"] if FIGURES["wheel"] in WHEELS else WHEELS[0]


def figure_responses(speeds):
    """The figure wheel's responses at the ``speeds`` the study computes, else its highest."""
    return [f"{RESULTS}/{figure_wheel()}/response/{speed_label(v)}.nc"
            for v in (speeds_present(speeds) or config["study"]["speeds_kmh"][-1:])]


def radiation_input(w):
    """radiation.nc of the wheel (BEM), or the user's efficiency table (config radiation.table)."""
    conf = job_config(w)
    return (conf["radiation"].get("table")
            or stage_file("radiation", w, radiation_wheel(conf, w.wheel)))


def response_wheels(w):
    """The wheels of a response job: every wheel of the study at the job's speed (rule
    response: one process start-up serves them all), or those a study variant changes
    (its study_response rule, workflow/rules/studies.smk)."""
    return variant_response_wheels(w.study, w.variant) if hasattr(w, "study") else list(WHEELS)


def response_job_files(w):
    """params.files of a response job: per wheel its modes.nc and rigid_body.nc (or None)."""
    return {wheel: {"modes": stage_file("modes", w, wheel),
                    "rigid_body": rigid_body_file(w, wheel)} for wheel in response_wheels(w)}


def response_job_inputs(w):
    """The datasets of a response job: its wheels' modes and rigid bodies, contact filter and
    roughness (the files of response_job_files, so that each is a dependency)."""
    files = response_job_files(w).values()
    return {"modes": [f["modes"] for f in files],
            "rigid_body": sorted({f["rigid_body"] for f in files if f["rigid_body"]}),
            "contact_filter": stage_file("contact_filter", w),
            "roughness": stage_file("roughness", w)}


def response_inputs(w):
    """The responses of the job's wheel at every speed of its config (the SWL sums them)."""
    return [stage_file("response", w, speed=speed_label(v))
            for v in job_config(w)["study"]["speeds_kmh"]]


def response_files(wheel):
    return [f"{RESULTS}/{wheel}/response/{speed_label(v)}.nc" for v in config["study"]["speeds_kmh"]]


def response_outputs():
    """Final outputs of the response and sound-power stages for all_outputs()."""
    out = [f for wheel in WHEELS for f in response_files(wheel)]
    out += [f"{RESULTS}/{wheel}/swl.nc" for wheel in WHEELS]
    out += [f"{RESULTS}/swl.nc", f"{RESULTS}/tables/overall_swl.csv",
            f"{RESULTS}/tables/swl_differences.csv", f"{RESULTS}/results.md",
            f"{RESULTS}/figures/fig11_frames_velocity.png",
            f"{RESULTS}/figures/contact_forces_{speed_label(FIGURES['speed_kmh'])}.png"]
    out += [f"{RESULTS}/figures/{name}.png" for name in SWL_FIGURES]
    return out



# Helpers of the total-noise stage (rules in workflow/rules/total.smk)
def total_wheels(w):
    """The wheels in the job's total_swl.nc: every study wheel (a study variant: those its
    comparison keeps, rollnoise.studies.StudyPlan.total_wheels)."""
    return PLAN.total_wheels(getattr(w, "study", None), getattr(w, "variant", None), WHEELS)


def total_inputs(w):
    """swl.nc of each wheel of the job's total, which carries the responses' rail and sleeper
    velocities (the main study's files where a variant changes nothing they depend on)."""
    return {"swl": [stage_file("swl", w, wheel) for wheel in total_wheels(w)]}


def total_outputs():
    """Final outputs of the total-noise stage for all_outputs()."""
    return [f"{RESULTS}/total_swl.nc", f"{RESULTS}/figures/total_lwa_difference_vs_speed.png"] \
        + [f"{RESULTS}/figures/total_swl_spectra_{wheel}.png" for wheel in WHEELS]


include: "common_studies.smk"
