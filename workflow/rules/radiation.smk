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
    resources:
        **RESOURCES["radiation"],
    script:
        "../scripts/radiation.py"


rule figure_radiation_efficiency:
    # one job for the wheels with their own BEM (a job each would pay ~1.5 s of imports)
    input:
        radiation=[f"{RESULTS}/{wheel}/radiation.nc" for wheel in BEM_WHEELS],
        code=code_of("scripts/figure_radiation_efficiency.py"),
    output:
        [report(f"{RESULTS}/figures/radiation_efficiency_{wheel}.png",
                caption="../report/radiation_efficiency.rst", category="Radiation",
                subcategory=wheel) for wheel in BEM_WHEELS],
    params:
        wheels=BEM_WHEELS,
    log:
        "logs/figure_radiation_efficiency.log",
    benchmark:
        f"{RESULTS}/benchmarks/figure_radiation_efficiency.tsv"
    script:
        "../scripts/figure_radiation_efficiency.py"
