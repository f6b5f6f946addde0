# Stage: FE matrices of the axisymmetric model (paper Appendix A) for each wheel.


rule matrices:
    input:
        mesh=stage_input("mesh"),
        code=code_of("scripts/matrices.py"),
    output:
        f"{RESULTS}/{{wheel}}/matrices.nc",
    params:
        config_slice=stage_slice("matrices"),
    log:
        "logs/matrices/{wheel}.log",
    # no benchmark directive: Snakemake forbids it on cached rules; the log records the time
    cache: True
    resources:
        **RESOURCES["matrices"],
    script:
        "../scripts/matrices.py"
