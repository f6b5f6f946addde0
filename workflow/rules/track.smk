# Stage track: rail and contact mobilities, contact filter, roughness, Table 1 and figures.


rule track:
    input:
        code=code_of("scripts/track.py"),
    params:
        config_slice=stage_slice("track"),
    output:
        f"{RESULTS}/track.nc",
    log:
        "logs/track.log",
    benchmark:
        f"{RESULTS}/benchmarks/track.tsv"
    script:
        "../scripts/track.py"


rule contact_filter:
    # The 2-D DPRS filter is nonlinear: it depends on the roughness amplitude, so it reads
    # roughness.nc (a roughness change reruns it; speeds and wheel models never do).
    input:
        unpack(contact_filter_table),
        roughness=stage_input("roughness"),
        code=code_of("scripts/contact_filter.py"),
    params:
        config_slice=stage_slice("contact_filter"),
    output:
        f"{RESULTS}/contact_filter.nc",
    log:
        "logs/contact_filter.log",
    threads: 2  # the 2-D DPRS realisations run in parallel processes (dprs_2d_filter workers)
    # a two-core job waits for two free cores, and every response job needs this one: without
    # priority it would wait until no one-core job is left, with one core idle meanwhile
    priority: 10
    # no benchmark directive: Snakemake forbids it on cached rules; the log records time and memory
    cache: True
    script:
        "../scripts/contact_filter.py"


rule roughness:
    input:
        spectra=roughness_files,
        code=code_of("scripts/roughness.py"),
    params:
        config_slice=stage_slice("roughness"),
    output:
        f"{RESULTS}/roughness.nc",
    log:
        "logs/roughness.log",
    benchmark:
        f"{RESULTS}/benchmarks/roughness.tsv"
    script:
        "../scripts/roughness.py"


rule table_track:
    input:
        code=code_of("scripts/table_track.py"),
    params:
        config_slice=stage_slice("table_track"),
    output:
        f"{RESULTS}/tables/table01_track_parameters.csv",
    log:
        "logs/table_track.log",
    benchmark:
        f"{RESULTS}/benchmarks/table_track.tsv"
    script:
        "../scripts/table_track.py"


# the figures of a dataset in one job (a job per figure would pay ~1.5 s of imports)
rule figure_track:
    input:
        track=f"{RESULTS}/track.nc",
        code=code_of("scripts/figure_track.py"),
    output:
        mobility=report(f"{RESULTS}/figures/track_mobility.png",
                        caption="../report/track_mobility.rst", category="Track"),
        decay=report(f"{RESULTS}/figures/track_decay_rate.png",
                     caption="../report/track_decay.rst", category="Track"),
    log:
        "logs/figure_track.log",
    benchmark:
        f"{RESULTS}/benchmarks/figure_track.tsv"
    script:
        "../scripts/figure_track.py"


rule figure_roughness:
    input:
        roughness=f"{RESULTS}/roughness.nc",
        contact_filter=f"{RESULTS}/contact_filter.nc",
        code=code_of("scripts/figure_track.py"),
    output:
        contact_filter=report(f"{RESULTS}/figures/contact_filter.png",
                              caption="../report/contact_filter.rst", category="Track"),
        roughness=report(f"{RESULTS}/figures/roughness.png",
                         caption="../report/roughness.rst", category="Track"),
    log:
        "logs/figure_roughness.log",
    benchmark:
        f"{RESULTS}/benchmarks/figure_roughness.tsv"
    script:
        "../scripts/figure_track.py"
