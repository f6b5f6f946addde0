# Parameter studies: {studies_dir}/{study}.tsv, one row a variant, columns dotted config keys
# (rollnoise.studies). A variant recomputes only the stages its changed keys feed, under
# results/studies/{study}/{variant}/; every other stage is taken from the main study's results
# (a variant equal to the main study shares all of them). The stage rules are reused with
# `use rule ... with:` (same script, code inputs and cache flag; variant inputs, params, output).
include: "common_studies.smk"


wildcard_constraints:
    study=STUDY_NAME,
    variant=VARIANT_NAME,


rule study_profile:
    input:
        profile=wheel_file,
        code=code("studies"),
    params:
        overrides=lambda w: rollnoise_studies.profile_overrides(
            STUDIES[w.study].changes(w.variant), w.wheel),
    output:
        f"{RESULTS}/studies/{{study}}/{{variant}}/wheels/{{wheel}}.yaml",
    log:
        _study_log("profile"),
    benchmark:
        f"{RESULTS}/benchmarks/studies/{{study}}/{{variant}}/profile/{{wheel}}.tsv"
    script:
        "../scripts/study_profile.py"


use rule mesh as study_mesh with:
    input:
        profile=stage_input("profile"),
        code=rules.mesh.input.code,
    params:
        config_slice=lambda w: variant_cfg(w, *STUDY_STAGES["mesh"][0]),
    output:
        f"{RESULTS}/studies/{{study}}/{{variant}}/{{wheel}}/mesh.nc",
    log:
        _study_log("mesh"),
    benchmark:
        f"{RESULTS}/benchmarks/studies/{{study}}/{{variant}}/mesh/{{wheel}}.tsv"


use rule matrices as study_matrices with:
    input:
        mesh=stage_input("mesh"),
        code=rules.matrices.input.code,
    params:
        config_slice=lambda w: variant_cfg(w, *STUDY_STAGES["matrices"][0]),
    output:
        f"{RESULTS}/studies/{{study}}/{{variant}}/{{wheel}}/matrices.nc",
    log:
        _study_log("matrices"),


use rule modes as study_modes with:
    input:
        mesh=stage_input("mesh"),
        matrices=stage_input("matrices"),
        code=rules.modes.input.code,
    params:
        config_slice=lambda w: variant_cfg(w, *STUDY_STAGES["modes"][0]),
    output:
        f"{RESULTS}/studies/{{study}}/{{variant}}/{{wheel}}/modes.nc",
    log:
        _study_log("modes"),


_check_params("track", {"config_slice": ["track", "contact", "material", "frequency"]})


use rule track as study_track with:
    input:
        code=rules.track.input.code,
    params:
        config_slice=lambda w: {**track_slice(study_config(w.study, w.variant)),
                                **variant_cfg(w, "contact", "material", "frequency")},
    output:
        f"{RESULTS}/studies/{{study}}/{{variant}}/track.nc",
    log:
        "logs/studies/{study}/{variant}/track.log",
    benchmark:
        f"{RESULTS}/benchmarks/studies/{{study}}/{{variant}}/track.tsv"


use rule rigid_body as study_rigid_body with:
    input:
        mesh=stage_input("mesh"),
        code=rules.rigid_body.input.code,
    params:
        config_slice=lambda w: variant_cfg(w, *STUDY_STAGES["rigid_body"][0]),
    output:
        f"{RESULTS}/studies/{{study}}/{{variant}}/{{wheel}}/rigid_body.nc",
    log:
        _study_log("rigid_body"),
    benchmark:
        f"{RESULTS}/benchmarks/studies/{{study}}/{{variant}}/rigid_body/{{wheel}}.tsv"


use rule radiation as study_radiation with:
    input:
        mesh=stage_input("mesh"),
        modes=stage_input("modes"),
        code=rules.radiation.input.code,
    params:
        config_slice=lambda w: radiation_slice(study_config(w.study, w.variant)),
    output:
        f"{RESULTS}/studies/{{study}}/{{variant}}/{{wheel}}/radiation.nc",
    log:
        _study_log("radiation"),


use rule roughness as study_roughness with:
    input:
        spectra=_variant_roughness_files,
        code=rules.roughness.input.code,
    params:
        config_slice=lambda w: variant_cfg(w, *STUDY_STAGES["roughness"][0]),
    output:
        f"{RESULTS}/studies/{{study}}/{{variant}}/roughness.nc",
    log:
        "logs/studies/{study}/{variant}/roughness.log",
    benchmark:
        f"{RESULTS}/benchmarks/studies/{{study}}/{{variant}}/roughness.tsv"


use rule contact_filter as study_contact_filter with:
    input:
        unpack(_variant_contact_filter_table),
        roughness=stage_input("roughness"),
        code=rules.contact_filter.input.code,
    params:
        config_slice=lambda w: variant_cfg(w, *STUDY_STAGES["contact_filter"][0]),
    output:
        f"{RESULTS}/studies/{{study}}/{{variant}}/contact_filter.nc",
    log:
        "logs/studies/{study}/{variant}/contact_filter.log",


_check_params("response", {"config_slice": None})
_check_params("swl", {"config_slice": ["radiation", "frequency", "study"]})


use rule response as study_response with:
    input:
        unpack(_variant_rigid_body_input),
        modes=stage_input("modes"),
        contact_filter=stage_input("contact_filter"),
        roughness=stage_input("roughness"),
        code=rules.response.input.code,
    params:
        config_slice=lambda w: {**variant_cfg(w, "frequency"),
                                **track_slice(study_config(w.study, w.variant)),
                                **variant_cfg(w, "contact", "material"),
                                "radiation": {"model": variant_cfg(w, "radiation")[
                                    "radiation"].get("model", "efficiency")},
                                **mobility_slice(w.wheel, study_config(w.study, w.variant))},
    output:
        f"{RESULTS}/studies/{{study}}/{{variant}}/{{wheel}}/response/{{speed}}.nc",
    log:
        "logs/studies/{study}/{variant}/response/{wheel}_{speed}.log",


use rule swl as study_swl with:
    input:
        responses=lambda w: [stage_path("response", w.study, w.variant, w.wheel,
                                        f"{float(v):g}") for v in _variant_speeds(w)],
        radiation=_variant_swl_radiation,
        code=rules.swl.input.code,
    params:
        config_slice=lambda w: {**variant_cfg(w, "radiation", "frequency"),
                                "study": {"speeds_kmh": _variant_speeds(w)}},
    output:
        f"{RESULTS}/studies/{{study}}/{{variant}}/{{wheel}}/swl.nc",
    log:
        _study_log("swl"),
    benchmark:
        f"{RESULTS}/benchmarks/studies/{{study}}/{{variant}}/swl/{{wheel}}.tsv"


_check_params("rail_radiation", {"config_slice": ["rail_radiation", "radiation", "frequency"]})


use rule rail_radiation as study_rail_radiation with:
    input:
        profile=lambda w: study_config(w.study, w.variant).get("rail_radiation", {}).get(
            "profile", "config/rails/60E1.csv"),
        code=rules.rail_radiation.input.code,
    params:
        config_slice=lambda w: rail_radiation_slice(study_config(w.study, w.variant)),
    output:
        f"{RESULTS}/studies/{{study}}/{{variant}}/rail_radiation.nc",
    log:
        "logs/studies/{study}/{variant}/rail_radiation.log",


_check_params("total_swl", {"wheels": None, "config_slice": ["track", "radiation"]})


use rule total_swl as study_total_swl with:
    input:
        unpack(_variant_total_input),
        rail_radiation=stage_input("rail_radiation"),
        code=rules.total_swl.input.code,
    params:
        wheels=lambda w: variant_total_wheels(w.study, w.variant),
        config_slice=lambda w: total_slice(study_config(w.study, w.variant)),
    output:
        f"{RESULTS}/studies/{{study}}/{{variant}}/total_swl.nc",
    log:
        "logs/studies/{study}/{variant}/total_swl.log",
    benchmark:
        f"{RESULTS}/benchmarks/studies/{{study}}/{{variant}}/total_swl.tsv"


rule study_table:
    input:
        datasets=lambda w: [f for _, _, f in study_comparison(w.study)],
        totals=lambda w: [f for _, f in study_totals(w.study)],
        code=code("studies"),
    params:
        entries=lambda w: [[v, wh] for v, wh, _ in study_comparison(w.study)],
        total_variants=lambda w: [v for v, _ in study_totals(w.study)],
        study=lambda w: {"name": w.study, "path": STUDIES[w.study].path,
                         "variants": STUDIES[w.study].variants,
                         "reference": STUDIES[w.study].reference},
    output:
        f"{RESULTS}/studies/{{study}}/comparison.csv",
    log:
        "logs/studies/{study}/study_table.log",
    benchmark:
        f"{RESULTS}/benchmarks/studies/{{study}}/study_table.tsv"
    script:
        "../scripts/study_table.py"


use rule study_table as study_bands with:
    input:
        datasets=lambda w: [f for _, _, f in study_comparison(w.study)],
        code=code("studies"),
    output:
        f"{RESULTS}/studies/{{study}}/bands.csv",
    log:
        "logs/studies/{study}/study_bands.log",
    benchmark:
        f"{RESULTS}/benchmarks/studies/{{study}}/study_bands.tsv"


rule study_figure:
    input:
        table=f"{RESULTS}/studies/{{study}}/comparison.csv",
        bands=f"{RESULTS}/studies/{{study}}/bands.csv",
        code=code("plots_studies"),
    output:
        report(f"{RESULTS}/studies/{{study}}/figures/comparison.png",
               caption="../report/study_comparison.rst", category="Parameter studies",
               subcategory="{study}"),
    log:
        "logs/studies/{study}/study_figure.log",
    benchmark:
        f"{RESULTS}/benchmarks/studies/{{study}}/study_figure.tsv"
    script:
        "../scripts/study_figure.py"


rule studies:
    input:
        study_outputs(list(STUDIES)),
