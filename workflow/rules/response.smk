# Response and sound-power stages (paper eqs. 30-36, Figs 6-12): contact forces and wheel
# mean-square velocities per (wheel, speed); SWL per wheel and for the study; tables, figures
# and the results report. Library: rollnoise.interaction, rollnoise.soundpower, rollnoise.plots.swl.


rule response:
    # one job per speed for every wheel of the study (named outputs, one per wheel): the
    # wheels share one process start-up, ~1 s against 1-2 s of computing per wheel
    input:
        unpack(response_job_inputs),
        code=code_of("scripts/response.py"),
    output:
        **{wheel: f"{RESULTS}/{wheel}/response/{{speed}}.nc" for wheel in WHEELS},
    params:
        wheels=response_wheels,
        files=response_job_files,
        config_slices=stage_slices("response", response_wheels),
    cache: True
    log:
        "logs/response/{speed}.log",
    resources:
        **RESOURCES["response"],
    script:
        "../scripts/response.py"


rule swl:
    input:
        responses=response_inputs,
        radiation=radiation_input,
        code=code_of("scripts/swl.py"),
    output:
        f"{RESULTS}/{{wheel}}/swl.nc",
    params:
        config_slice=stage_slice("swl"),
    log:
        "logs/swl/{wheel}.log",
    benchmark:
        f"{RESULTS}/benchmarks/swl/{{wheel}}.tsv"
    script:
        "../scripts/swl.py"


rule swl_study:
    input:
        swl=expand(f"{RESULTS}/{{wheel}}/swl.nc", wheel=WHEELS),
        code=code_of("scripts/swl_study.py"),
    output:
        swl=f"{RESULTS}/swl.nc",
        overall=f"{RESULTS}/tables/overall_swl.csv",
        differences=f"{RESULTS}/tables/swl_differences.csv",
    params:
        wheels=WHEELS,
    log:
        "logs/swl/study.log",
    benchmark:
        f"{RESULTS}/benchmarks/swl_study.tsv"
    script:
        "../scripts/swl_study.py"


SWL_FIGURES = ["fig06_swl_spectra", "fig07_swl_difference_bands",
               "fig08_overall_difference_vs_speed", "fig09_wheel_vs_wheelset",
               "fig10_wheel_vs_wheelset_overall", "fig12_frames_overall",
               "swl_per_harmonic_350"]


rule figure_swl:
    # one job draws them all: each figure job would pay ~2 s of imports for ~0.5 s of drawing
    input:
        swl=f"{RESULTS}/swl.nc",
        code=code_of("scripts/figure_swl.py"),
    output:
        [report(f"{RESULTS}/figures/{name}.png", category="Sound power",
                caption="../report/sound_power.rst") for name in SWL_FIGURES],
    log:
        "logs/figures/swl.log",
    benchmark:
        f"{RESULTS}/benchmarks/figure_swl.tsv"
    script:
        "../scripts/figure_swl.py"


rule figure_responses:
    # Fig. 11 and the contact forces in one job (a job per figure would pay ~2 s of imports)
    input:
        frames=figure_responses(FIGURES["frames_speeds_kmh"]),
        contact=figure_responses([FIGURES["speed_kmh"]]),
        code=code_of("scripts/figure_swl.py"),
    output:
        frames=report(f"{RESULTS}/figures/fig11_frames_velocity.png", category="Sound power",
                      caption="../report/sound_power.rst"),
        contact=report(f"{RESULTS}/figures/contact_forces_{speed_label(FIGURES['speed_kmh'])}"
                       ".png", category="Sound power", caption="../report/sound_power.rst"),
    log:
        "logs/figures/responses.log",
    benchmark:
        f"{RESULTS}/benchmarks/figure_responses.tsv"
    script:
        "../scripts/figure_swl.py"


rule results_report:
    input:
        swl=f"{RESULTS}/swl.nc",
        total=f"{RESULTS}/total_swl.nc",
        code=code_of("scripts/results_report.py"),
    output:
        f"{RESULTS}/results.md",
    params:
        config_file=CONFIG_SOURCE,
    log:
        "logs/results_report.log",
    benchmark:
        f"{RESULTS}/benchmarks/results_report.tsv"
    script:
        "../scripts/results_report.py"


