# Total rolling noise of one wheel–rail contact: the wheel's sound power (swl.nc) plus the
# rail's (the responses' rail velocities, rail_radiation.nc) and the sleepers' (baffled
# piston) -> total_swl.nc and its figures. Library: rollnoise.total, rollnoise.plots.total.


rule total_swl:
    input:
        unpack(total_inputs),
        rail_radiation=stage_input("rail_radiation"),
        code=code_of("scripts/total_swl.py"),
    output:
        f"{RESULTS}/total_swl.nc",
    params:
        wheels=total_wheels,
        config_slice=stage_slice("total_swl"),
    log:
        "logs/total_swl.log",
    benchmark:
        f"{RESULTS}/benchmarks/total_swl.tsv"
    script:
        "../scripts/total_swl.py"


rule figure_total:
    # one job draws them all (each figure job would pay ~2 s of imports)
    input:
        total=f"{RESULTS}/total_swl.nc",
        code=code_of("scripts/figure_total.py"),
    output:
        spectra=[report(f"{RESULTS}/figures/total_swl_spectra_{wheel}.png",
                        category="Total rolling noise", caption="../report/total_noise.rst")
                 for wheel in WHEELS],
        difference=report(f"{RESULTS}/figures/total_lwa_difference_vs_speed.png",
                          category="Total rolling noise", caption="../report/total_noise.rst"),
    params:
        wheels=WHEELS,
    log:
        "logs/figures/total.log",
    benchmark:
        f"{RESULTS}/benchmarks/figure_total.tsv"
    script:
        "../scripts/figure_total.py"
