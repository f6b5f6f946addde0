# Stage mesh: wheel profile (config/wheels/{wheel}.yaml) -> quadratic mesh dataset, and its figure.


rule mesh:
    input:
        profile=wheel_file,
        code=code("geometry", "mesh"),
    params:
        config_slice=cfg("mesh"),
    output:
        f"{RESULTS}/{{wheel}}/mesh.nc",
    log:
        "logs/mesh/{wheel}.log",
    benchmark:
        f"{RESULTS}/benchmarks/mesh/{{wheel}}.tsv"
    wildcard_constraints:
        wheel="[A-Za-z0-9_-]+",
    script:
        "../scripts/mesh.py"


rule figure_mesh:
    input:
        mesh=f"{RESULTS}/{{wheel}}/mesh.nc",
        code=code("plots"),
    output:
        report(f"{RESULTS}/figures/mesh_{{wheel}}.png", caption="../report/mesh.rst",
               category="Mesh"),
    log:
        "logs/figure_mesh/{wheel}.log",
    benchmark:
        f"{RESULTS}/benchmarks/figure_mesh/{{wheel}}.tsv"
    wildcard_constraints:
        wheel="[A-Za-z0-9_-]+",
    script:
        "../scripts/figure_mesh.py"
