# Stage rail radiation: 2.5-D BEM of the rail section -> radiation efficiency of the rail per
# direction, band centre and wavenumber ratio k_x/k (rollnoise.rail_radiation), and its figure.


rule rail_radiation:
    input:
        profile=rail_profile_file,
        code=code_of("scripts/rail_radiation.py"),
    output:
        f"{RESULTS}/rail_radiation.nc",
    params:
        config_slice=stage_slice("rail_radiation"),
    threads: 2
    log:
        "logs/rail_radiation.log",
    # no benchmark directive: Snakemake forbids it on cached rules; the log records the time
    cache: True
    script:
        "../scripts/rail_radiation.py"


rule figure_rail_radiation:
    input:
        rail_radiation=f"{RESULTS}/rail_radiation.nc",
        code=code_of("scripts/figure_track.py"),
    output:
        report(f"{RESULTS}/figures/rail_radiation_efficiency.png",
               caption="../report/rail_radiation_efficiency.rst", category="Track"),
    log:
        "logs/figure_rail_radiation.log",
    benchmark:
        f"{RESULTS}/benchmarks/figure_rail_radiation.tsv"
    script:
        "../scripts/figure_track.py"
