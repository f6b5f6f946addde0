# Stage mesh: wheel profile (config/wheels/{wheel}.yaml) -> quadratic mesh dataset, and its figure.


rule mesh:
    input:
        profile=stage_input("profile"),
        code=code_of("scripts/mesh.py"),
    params:
        config_slice=stage_slice("mesh"),
    output:
        f"{RESULTS}/{{wheel}}/mesh.nc",
    log:
        "logs/mesh/{wheel}.log",
    benchmark:
        f"{RESULTS}/benchmarks/mesh/{{wheel}}.tsv"
    script:
        "../scripts/mesh.py"


rule figure_mesh:
    # one job draws every wheel's mesh: a job per wheel would pay ~1.5 s of imports each
    input:
        mesh=expand(f"{RESULTS}/{{wheel}}/mesh.nc", wheel=WHEELS),
        code=code_of("scripts/figure_mesh.py"),
    output:
        [report(f"{RESULTS}/figures/mesh_{wheel}.png", caption="../report/mesh.rst",
                category="Mesh", subcategory=wheel) for wheel in WHEELS],
    params:
        wheels=WHEELS,
    log:
        "logs/figure_mesh.log",
    benchmark:
        f"{RESULTS}/benchmarks/figure_mesh.tsv"
    script:
        "../scripts/figure_mesh.py"
