# Archive of the study: results/archive/{study}.tar.gz with every output of every job the
# study's targets need (datasets, tables, figures: rollnoise.archive.dag_outputs asks
# Snakemake's DAG at run time), the resolved config, requirements.lock, a source snapshot with
# its git commit and status, and a SHA-256 manifest. The inputs are exactly rule all's targets,
# so after a complete study `snakemake archive` runs this one job. Check an archive with
# `rollnoise verify ARCHIVE`, re-run it with `rollnoise reproduce ARCHIVE`.


rule archive:
    input:
        targets=all_outputs() + study_outputs(),
        lock="requirements.lock",
        code=code_of("scripts/archive.py"),
    params:
        config=config,
    output:
        f"{RESULTS}/archive/{config['study'].get('name', 'study')}.tar.gz",
    log:
        "logs/archive.log",
    benchmark:
        f"{RESULTS}/benchmarks/archive.tsv"
    script:
        "../scripts/archive.py"
