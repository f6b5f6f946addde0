# Total rolling noise of one wheel–rail contact: the wheel's sound power (swl.nc) plus the
# rail's (the responses' rail velocities, rail_radiation.nc) and the sleepers' (baffled
# piston) -> total_swl.nc and its figures. Library: rollnoise.total, plots_total.


rule total_swl:
    input:
        swl=expand(f"{RESULTS}/{{wheel}}/swl.nc", wheel=WHEELS),
        responses=[f for wheel in WHEELS for f in response_files(wheel)],
        rail_radiation=f"{RESULTS}/rail_radiation.nc",
        code=code("total"),
    output:
        f"{RESULTS}/total_swl.nc",
    params:
        wheels=WHEELS,
        config_slice=total_slice(),
    log:
        "logs/total_swl.log",
    benchmark:
        f"{RESULTS}/benchmarks/total_swl.tsv"
    script:
        "../scripts/total_swl.py"


rule figure_total_spectra:
    input:
        total=f"{RESULTS}/total_swl.nc",
        code=code("plots_total"),
    output:
        report(f"{RESULTS}/figures/total_swl_spectra_{{wheel}}.png",
               category="Total rolling noise", caption="../report/total_noise.rst"),
    log:
        "logs/figures/total_swl_spectra_{wheel}.log",
    benchmark:
        f"{RESULTS}/benchmarks/figure_total/spectra_{{wheel}}.tsv"
    script:
        "../scripts/figure_total.py"


rule figure_total_difference:
    input:
        total=f"{RESULTS}/total_swl.nc",
        code=code("plots_total"),
    output:
        report(f"{RESULTS}/figures/total_lwa_difference_vs_speed.png",
               category="Total rolling noise", caption="../report/total_noise.rst"),
    log:
        "logs/figures/total_lwa_difference_vs_speed.log",
    benchmark:
        f"{RESULTS}/benchmarks/figure_total/difference.tsv"
    script:
        "../scripts/figure_total.py"
