# Response and sound-power stages (paper eqs. 30-36, Figs 6-12): contact forces and wheel
# mean-square velocities per (wheel, speed); SWL per wheel and for the study; tables, figures
# and the results report. Library: rollnoise.interaction, rollnoise.soundpower, plots_swl.


rule response:
    input:
        unpack(lambda w: rigid_body_input(w.wheel)),
        modes=f"{RESULTS}/{{wheel}}/modes.nc",
        contact_filter=f"{RESULTS}/contact_filter.nc",
        roughness=f"{RESULTS}/roughness.nc",
        code=code("interaction", "mobility"),
    output:
        f"{RESULTS}/{{wheel}}/response/{{speed}}.nc",
    wildcard_constraints:
        speed=r"[0-9]+(\.[0-9]+)?",
    params:
        config_slice=lambda w: {
            **cfg("frequency"), **track_slice(), **cfg("contact", "material"),
            "radiation": {"model": config["radiation"].get("model", "efficiency")},
            **mobility_slice(w.wheel)},
    cache: True
    log:
        "logs/response/{wheel}_{speed}.log",
    script:
        "../scripts/response.py"


rule swl:
    input:
        responses=lambda w: response_files(w.wheel),
        radiation=radiation_input,
        code=code("soundpower", "bands", "radiation"),
    output:
        f"{RESULTS}/{{wheel}}/swl.nc",
    wildcard_constraints:
        wheel="[A-Za-z0-9_-]+",
    params:
        config_slice={"radiation": config["radiation"], "frequency": config["frequency"],
                      "study": {"speeds_kmh": config["study"]["speeds_kmh"]}},
    log:
        "logs/swl/{wheel}.log",
    benchmark:
        f"{RESULTS}/benchmarks/swl/{{wheel}}.tsv"
    script:
        "../scripts/swl.py"


rule swl_study:
    input:
        swl=expand(f"{RESULTS}/{{wheel}}/swl.nc", wheel=WHEELS),
        code=code("soundpower"),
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
    input:
        swl=f"{RESULTS}/swl.nc",
        code=code("plots_swl", "soundpower"),
    output:
        report(f"{RESULTS}/figures/{{figure}}.png", category="Sound power",
               caption="../report/sound_power.rst"),
    wildcard_constraints:
        figure="|".join(SWL_FIGURES),
    log:
        "logs/figures/{figure}.log",
    benchmark:
        f"{RESULTS}/benchmarks/figure_swl/{{figure}}.tsv"
    script:
        "../scripts/figure_swl.py"


rule figure_frames_velocity:
    input:
        responses=lambda w: [f"{RESULTS}/{figure_wheel()}/response/{speed_label(v)}.nc"
                             for v in (speeds_present([80, 350]) or
                                       config["study"]["speeds_kmh"][-1:])],
        code=code("plots_swl", "soundpower"),
    output:
        report(f"{RESULTS}/figures/fig11_frames_velocity.png", category="Sound power",
               caption="../report/sound_power.rst"),
    log:
        "logs/figures/fig11_frames_velocity.log",
    benchmark:
        f"{RESULTS}/benchmarks/fig11.tsv"
    script:
        "../scripts/figure_swl.py"


rule figure_contact_forces:
    input:
        responses=lambda w: [f"{RESULTS}/{figure_wheel()}/response/{speed_label(v)}.nc"
                             for v in (speeds_present([350]) or
                                       config["study"]["speeds_kmh"][-1:])],
        code=code("plots_swl", "soundpower"),
    output:
        report(f"{RESULTS}/figures/contact_forces_350.png", category="Sound power",
               caption="../report/sound_power.rst"),
    log:
        "logs/figures/contact_forces_350.log",
    benchmark:
        f"{RESULTS}/benchmarks/contact_forces_350.tsv"
    script:
        "../scripts/figure_swl.py"


rule results_report:
    input:
        swl=f"{RESULTS}/swl.nc",
        total=f"{RESULTS}/total_swl.nc",
        code=code("soundpower", "results_report", "plots_swl"),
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


