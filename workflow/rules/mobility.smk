# Mobility stage (paper eqs. 27-29, Fig 5): per (wheel, speed) pole-residue models of all
# wheel models in one file; Fig. 5. The response job evaluates the same models of its own speed
# in memory (rollnoise.mobility.wheel_mobility with rollnoise.slices.mobility): a job of its own
# would cost about a second of interpreter start-up for 0.15-0.3 s of work. A mobility file is
# therefore made when asked for (Fig. 5 at 350 km/h, or a target such as
# results/straight_web/mobility/200.nc), not for every speed of the study.


# Rigid-body mass and roll inertia of a wheel's mesh (2 pi int rho r dA): the wheelset's serve
# the hub-clamped wheels' rigid-body terms unless config wheelset_rigid_body gives them.
rule rigid_body:
    input:
        mesh=stage_input("mesh"),
        code=code_of("scripts/rigid_body.py"),
    output:
        f"{RESULTS}/{{wheel}}/rigid_body.nc",
    params:
        config_slice=stage_slice("rigid_body"),
    log:
        "logs/rigid_body/{wheel}.log",
    benchmark:
        f"{RESULTS}/benchmarks/rigid_body/{{wheel}}.tsv"
    script:
        "../scripts/rigid_body.py"


rule mobility:
    input:
        unpack(rigid_body_input),
        modes=f"{RESULTS}/{{wheel}}/modes.nc",
        code=code_of("scripts/mobility.py"),
    output:
        f"{RESULTS}/{{wheel}}/mobility/{{speed}}.nc",
    params:
        config_slice=stage_slice("mobility"),
    log:
        "logs/mobility/{wheel}_{speed}.log",
    # cached between workflows (--cache); Snakemake forbids benchmark: here, the log has timing
    cache: True
    resources:
        **RESOURCES["mobility"],
    script:
        "../scripts/mobility.py"


rule figure_mobilities:
    input:
        mobility=f"{RESULTS}/{FIGURES['wheel']}/mobility/{speed_label(FIGURES['speed_kmh'])}.nc",
        track=f"{RESULTS}/track.nc",
        code=code_of("scripts/figure_mobility.py"),
    output:
        report(f"{RESULTS}/figures/fig05_mobilities.png", caption="../report/fig05.rst",
               category="Mobility"),
    params:
        frequency=config["frequency"],
    log:
        "logs/figures/fig05.log",
    benchmark:
        f"{RESULTS}/benchmarks/fig05.tsv"
    script:
        "../scripts/figure_mobility.py"
