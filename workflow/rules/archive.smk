# Archive of the study: results/archive/{study}.tar.gz with every dataset, table and figure of
# the main study (and of the parameter studies in config `studies`), the resolved config and a
# SHA-256 manifest (rollnoise.archive); check it with `rollnoise verify ARCHIVE`.
import yaml

# stage rule -> datasets it writes (per wheel / per speed); stages not in the workflow are
# skipped, so the list may name stages that land later
ARCHIVE_DATASETS = {
    "mesh": "{wheel}/mesh.nc",
    "matrices": "{wheel}/matrices.nc",
    "modes": "{wheel}/modes.nc",
    "campbell": "{wheel}/campbell.nc",
    "mobility": "{wheel}/mobility/{speed}.nc",
    "response": "{wheel}/response/{speed}.nc",
    "swl": "{wheel}/swl.nc",
    "track": "track.nc",
    "contact_filter": "contact_filter.nc",
    "roughness": "roughness.nc",
    "radiation": "{wheel}/radiation.nc",
}


def archive_files():
    """Every dataset of the stages present plus the final outputs (tables, figures)."""
    present = {r.name for r in workflow.rules}
    speeds = [f"{float(v):g}" for v in config["study"]["speeds_kmh"]]
    files = []
    for rule_name, pattern in ARCHIVE_DATASETS.items():
        if rule_name in present:
            files += expand(f"{RESULTS}/{pattern}", wheel=WHEELS, speed=speeds)
    files += all_outputs() + study_outputs()
    return sorted(set(files))


rule archive:
    input:
        files=archive_files(),
        code=code("archive"),
    params:
        config=config,
        root=RESULTS,
    output:
        f"{RESULTS}/archive/{config['study'].get('name', 'study')}.tar.gz",
    log:
        "logs/archive.log",
    benchmark:
        f"{RESULTS}/benchmarks/archive.tsv"
    script:
        "../scripts/archive.py"
