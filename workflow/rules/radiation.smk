# Stage radiation: axi-harmonic BEM of each wheel -> per-n radiation efficiencies, modal radiation
# resistance (rollnoise.radiation), and the radiation-efficiency figure.


rule radiation:
    input:
        mesh=stage_input("mesh"),
        modes=stage_input("modes"),
        code=code_of("scripts/radiation.py"),
    output:
        f"{RESULTS}/{{wheel}}/radiation.nc",
    params:
        config_slice=stage_slice("radiation"),
    threads: 2
    # started as soon as its modes exist: a two-core job waits for two free cores, and left to
    # the end it would hold back the SWL stage by its whole run (25 s per wheel)
    priority: 10
    log:
        "logs/radiation/{wheel}.log",
    # no benchmark directive: Snakemake forbids it on cached rules; the log records the time
    cache: True
    script:
        "../scripts/radiation.py"


rule figure_radiation_efficiency:
    input:
        radiation=f"{RESULTS}/{{wheel}}/radiation.nc",
        code=code_of("scripts/figure_radiation_efficiency.py"),
    output:
        report(f"{RESULTS}/figures/radiation_efficiency_{{wheel}}.png",
               caption="../report/radiation_efficiency.rst", category="Radiation",
               subcategory="{wheel}"),
    log:
        "logs/figure_radiation_efficiency/{wheel}.log",
    benchmark:
        f"{RESULTS}/benchmarks/figure_radiation_efficiency/{{wheel}}.tsv"
    script:
        "../scripts/figure_radiation_efficiency.py"
