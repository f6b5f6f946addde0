# Stage: non-rotating modal basis per harmonic n >= 0, its table and mode-shape figure.


rule modes:
    input:
        mesh=stage_input("mesh"),
        matrices=stage_input("matrices"),
        code=code_of("scripts/modes.py"),
    output:
        f"{RESULTS}/{{wheel}}/modes.nc",
    params:
        config_slice=stage_slice("modes"),
    log:
        "logs/modes/{wheel}.log",
    threads: 2  # harmonics are solved in parallel processes (modes.modal_basis workers)
    # a two-core job waits for two free cores: without priority the one-core jobs that become
    # ready meanwhile (responses of another wheel) keep one core busy and hold it back, then
    # its radiation and responses, while another one-core job runs alone
    priority: 10
    # no benchmark directive: Snakemake forbids it on cached rules; the log records the time
    cache: True
    resources:
        **RESOURCES["modes"],
    script:
        "../scripts/modes.py"


# the tables and figures of every wheel in one job each: a job per wheel would pay ~1.5 s of
# imports for a fraction of a second of work
rule natural_frequency_table:
    input:
        modes=expand(f"{RESULTS}/{{wheel}}/modes.nc", wheel=WHEELS),
        code=code_of("scripts/natural_frequency_table.py"),
    output:
        [f"{RESULTS}/tables/natural_frequencies_{wheel}.csv" for wheel in WHEELS],
    params:
        wheels=WHEELS,
    log:
        "logs/natural_frequency_table.log",
    benchmark:
        f"{RESULTS}/benchmarks/natural_frequency_table.tsv"
    script:
        "../scripts/natural_frequency_table.py"


rule figure_mode_shapes:
    input:
        mesh=expand(f"{RESULTS}/{{wheel}}/mesh.nc", wheel=WHEELS),
        modes=expand(f"{RESULTS}/{{wheel}}/modes.nc", wheel=WHEELS),
        code=code_of("scripts/figure_mode_shapes.py"),
    output:
        [report(f"{RESULTS}/figures/mode_shapes_{wheel}.png",
                caption="../report/mode_shapes.rst", category="Modes", subcategory=wheel)
         for wheel in WHEELS],
    params:
        wheels=WHEELS,
    log:
        "logs/figure_mode_shapes.log",
    benchmark:
        f"{RESULTS}/benchmarks/figure_mode_shapes.tsv"
    script:
        "../scripts/figure_mode_shapes.py"
