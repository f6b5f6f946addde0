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


rule figure_campbell:
    input:
        campbell=f"{RESULTS}/{{wheel}}/campbell.nc",
        code=code_of("scripts/figure_campbell.py"),
    output:
        report(f"{RESULTS}/figures/campbell_{{wheel}}.png",
               caption="../report/campbell.rst", category="Rotation"),
    log:
        "logs/figures/campbell_{wheel}.log",
    benchmark:
        f"{RESULTS}/benchmarks/figure_campbell/{{wheel}}.tsv"
    script:
        "../scripts/figure_campbell.py"


rule figure_frequency_shift_gyroscopic:
    input:
        campbell=f"{RESULTS}/{FIGURES['wheel']}/campbell.nc",
        code=code_of("scripts/figure_campbell.py"),
    output:
        report(f"{RESULTS}/figures/fig02_frequency_shift_gyroscopic.png",
               caption="../report/fig02.rst", category="Rotation"),
    log:
        "logs/figures/fig02.log",
    benchmark:
        f"{RESULTS}/benchmarks/fig02.tsv"
    script:
        "../scripts/figure_campbell.py"


rule figure_frequency_shift_stress_stiffening:
    input:
        campbell=f"{RESULTS}/{FIGURES['wheel']}/campbell.nc",
        code=code_of("scripts/figure_campbell.py"),
    output:
        report(f"{RESULTS}/figures/fig03_frequency_shift_stress_stiffening.png",
               caption="../report/fig03.rst", category="Rotation"),
    log:
        "logs/figures/fig03.log",
    benchmark:
        f"{RESULTS}/benchmarks/fig03.tsv"
    script:
        "../scripts/figure_campbell.py"


rule figure_wheelset_modes_n0_n1:
    input:
        campbell=f"{RESULTS}/{FIGURES['wheelset']}/campbell.nc",
        code=code_of("scripts/figure_campbell.py"),
    output:
        report(f"{RESULTS}/figures/fig04_wheelset_modes_n0_n1.png",
               caption="../report/fig04.rst", category="Rotation"),
    log:
        "logs/figures/fig04.log",
    benchmark:
        f"{RESULTS}/benchmarks/fig04.tsv"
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
