# Rotation stage (paper §4, Figs 2-4): natural frequencies versus speed for the effect cases,
# both frames, critical speeds; figures and the critical-speed table.


rule campbell:
    input:
        modes=f"{RESULTS}/{{wheel}}/modes.nc",
        code=code_of("scripts/campbell.py"),
    output:
        f"{RESULTS}/{{wheel}}/campbell.nc",
    params:
        config_slice=stage_slice("campbell"),
    log:
        "logs/campbell/{wheel}.log",
    benchmark:
        f"{RESULTS}/benchmarks/campbell/{{wheel}}.tsv"
    script:
        "../scripts/campbell.py"


rule critical_speeds_table:
    input:
        campbell=expand(f"{RESULTS}/{{wheel}}/campbell.nc", wheel=WHEELS),
        code=code_of("scripts/critical_speeds_table.py"),
    output:
        f"{RESULTS}/tables/critical_speeds.csv",
    params:
        wheels=WHEELS,
    log:
        "logs/campbell/critical_speeds.log",
    benchmark:
        f"{RESULTS}/benchmarks/critical_speeds_table.tsv"
    script:
        "../scripts/critical_speeds_table.py"


def rotation_caption(path):
    """The report caption of a rotation figure: Figs 2-4 their own, campbell_{wheel} one."""
    stem = os.path.splitext(os.path.basename(path))[0]
    return "../report/" + {"fig02_frequency_shift_gyroscopic": "fig02.rst",
                           "fig03_frequency_shift_stress_stiffening": "fig03.rst",
                           "fig04_wheelset_modes_n0_n1": "fig04.rst"}.get(stem, "campbell.rst")


rule figure_campbell:
    # one job draws the Campbell diagrams of every wheel and Figs 2-4: a job per figure would
    # pay ~1.5 s of imports for ~0.5 s of drawing
    input:
        campbell=expand(f"{RESULTS}/{{wheel}}/campbell.nc", wheel=WHEELS),
        code=code_of("scripts/figure_campbell.py"),
    output:
        [report(path, caption=rotation_caption(path), category="Rotation")
         for path in rotation_figures()],
    params:
        wheels=WHEELS,
        figure_wheels={"wheel": FIGURES["wheel"], "wheelset": FIGURES["wheelset"]},
    log:
        "logs/figures/campbell.log",
    benchmark:
        f"{RESULTS}/benchmarks/figure_campbell.tsv"
    script:
        "../scripts/figure_campbell.py"


rule results_rotation:
    input:
        campbell=expand(f"{RESULTS}/{{wheel}}/campbell.nc", wheel=WHEELS),
        code=code_of("scripts/results_rotation.py"),
    output:
        f"{RESULTS}/reports/results_rotation.md",
    params:
        wheels=WHEELS,
    log:
        "logs/campbell/results_rotation.log",
    benchmark:
        f"{RESULTS}/benchmarks/results_rotation.tsv"
    script:
        "../scripts/results_rotation.py"
