# Mobility stage (paper eqs. 27-29, Fig 5): per (wheel, speed) pole-residue models of all
# wheel models in one file; Fig. 5.


def speed_label(speed):
    """File label of a train speed (km/h): 350 -> '350', 12.5 -> '12.5'."""
    return f"{float(speed):g}"


def rigid_body_params(wheel):
    """Wheelset rigid-body parameters for hub-clamped wheels (none for the full wheelset)."""
    rb = config.get("wheelset_rigid_body")
    if not rb or wheel not in rb.get("apply_to", []):
        return None
    return {k: v for k, v in rb.items() if k != "apply_to"}


rule mobility:
    input:
        modes=f"{RESULTS}/{{wheel}}/modes.nc",
        code=code("mobility", "rotation"),
    output:
        f"{RESULTS}/{{wheel}}/mobility/{{speed}}.nc",
    wildcard_constraints:
        speed=r"[0-9]+(\.[0-9]+)?",
    params:
        config_slice=lambda w: {
            "study": {"models": config["study"]["models"]},
            "damping": config["damping"],
            "wheelset_rigid_body": rigid_body_params(w.wheel),
        },
    log:
        "logs/mobility/{wheel}_{speed}.log",
    # cached between workflows (--cache); Snakemake forbids benchmark: here, the log has timing
    cache: True
    script:
        "../scripts/mobility.py"


rule fig05_mobilities:
    input:
        mobility=f"{RESULTS}/straight_web/mobility/350.nc",
        track=f"{RESULTS}/track.nc",
        code=code("mobility", "plots_rotation"),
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
        "../scripts/fig_mobility.py"


def mobility_outputs():
    """Final outputs of the mobility stage for all_outputs()."""
    out = [f"{RESULTS}/{wheel}/mobility/{speed_label(v)}.nc"
           for wheel in WHEELS for v in config["study"]["speeds_kmh"]]
    if "straight_web" in WHEELS:
        out.append(f"{RESULTS}/figures/fig05_mobilities.png")
    return out
