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
    input:
        mesh=f"{RESULTS}/{{wheel}}/mesh.nc",
        code=code_of("scripts/figure_mesh.py"),
    output:
        report(f"{RESULTS}/figures/mesh_{{wheel}}.png", caption="../report/mesh.rst",
               category="Mesh"),
    log:
        "logs/figure_mesh/{wheel}.log",
    benchmark:
        f"{RESULTS}/benchmarks/figure_mesh/{{wheel}}.tsv"
    script:
        "../scripts/figure_mesh.py"
