# Parameter studies: {studies_dir}/{study}.tsv, one row a variant, columns dotted config keys
# (rollnoise.studies). A variant recomputes, under results/studies/{study}/{variant}/, only the
# stages whose config slice (rollnoise.slices) it changes; other files are the main study's.
# Stage rules are reused whole: params and inputs follow the job's variant (common.smk).

rule study_profile:
    input:
        profile=wheel_file,
        code=code_of("scripts/study_profile.py"),
    params:
        overrides=lambda w: rollnoise_studies.profile_overrides(
            STUDIES[w.study].changes(w.variant), w.wheel),
    output: study_output("profile")
    log: study_log("profile")
    benchmark: study_benchmark("profile")
    script:
        "../scripts/study_profile.py"

use rule mesh as study_mesh with:
    output: study_output("mesh")
    log: study_log("mesh")
    benchmark: study_benchmark("mesh")

use rule matrices as study_matrices with:
    output: study_output("matrices")
    log: study_log("matrices")

use rule modes as study_modes with:
    output: study_output("modes")
    log: study_log("modes")

use rule track as study_track with:
    output: study_output("track")
    log: study_log("track")
    benchmark: study_benchmark("track")

use rule rigid_body as study_rigid_body with:
    output: study_output("rigid_body")
    log: study_log("rigid_body")
    benchmark: study_benchmark("rigid_body")

use rule radiation as study_radiation with:
    output: study_output("radiation")
    log: study_log("radiation")

use rule roughness as study_roughness with:
    output: study_output("roughness")
    log: study_log("roughness")
    benchmark: study_benchmark("roughness")

use rule contact_filter as study_contact_filter with:
    output: study_output("contact_filter")
    log: study_log("contact_filter")

# a variant's responses: one rule per variant (its wheels are the outputs), one job per speed
# for all the wheels it changes, as in the main study; a variant of one wheel computes that one
for _name, _study, _variant, _wheels in variant_response_rules():
    rule:
        name: _name
        input:
            unpack(response_job_inputs),
            code=code_of("scripts/response.py"),
        output:
            **{wheel: study_response_output(wheel) for wheel in _wheels},
        params:
            wheels=response_wheels,
            files=response_job_files,
            config_slices=stage_slices("response", response_wheels),
        wildcard_constraints:
            study=re.escape(_study),
            variant=re.escape(_variant),
        resources:
            **RESOURCES["response"],
        cache: True
        log: "logs/studies/{study}/{variant}/response/{speed}.log"
        script:
            "../scripts/response.py"

use rule swl as study_swl with:
    output: study_output("swl")
    log: study_log("swl")
    benchmark: study_benchmark("swl")

use rule rail_radiation as study_rail_radiation with:
    output: study_output("rail_radiation")
    log: study_log("rail_radiation")

use rule total_swl as study_total_swl with:
    output: study_output("total_swl")
    log: study_log("total_swl")
    benchmark: study_benchmark("total_swl")

rule study_table:
    input:
        datasets=lambda w: [f for _, _, f in study_comparison(w.study)],
        totals=lambda w: [f for _, f in PLAN.totals(w.study)],
        code=code_of("scripts/study_table.py"),
    params:
        entries=lambda w: [[v, wh] for v, wh, _ in study_comparison(w.study)],
        total_variants=lambda w: [v for v, _ in PLAN.totals(w.study)],
        study=lambda w: study_info(w.study),
    output: f"{RESULTS}/studies/{{study}}/comparison.csv"
    log: "logs/studies/{study}/study_table.log"
    benchmark: f"{RESULTS}/benchmarks/studies/{{study}}/study_table.tsv"
    script:
        "../scripts/study_table.py"

use rule study_table as study_bands with:
    output: f"{RESULTS}/studies/{{study}}/bands.csv"
    log: "logs/studies/{study}/study_bands.log"
    benchmark: f"{RESULTS}/benchmarks/studies/{{study}}/study_bands.tsv"

rule study_figure:
    input:
        table=f"{RESULTS}/studies/{{study}}/comparison.csv",
        bands=f"{RESULTS}/studies/{{study}}/bands.csv",
        code=code_of("scripts/study_figure.py"),
    output:
        report(f"{RESULTS}/studies/{{study}}/figures/comparison.png",
               caption="../report/study_comparison.rst", category="Parameter studies",
               subcategory="{study}"),
    log: "logs/studies/{study}/study_figure.log"
    benchmark: f"{RESULTS}/benchmarks/studies/{{study}}/study_figure.tsv"
    script:
        "../scripts/study_figure.py"

rule studies:
    input: study_outputs(list(STUDIES))
