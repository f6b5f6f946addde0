"""Rule archive: datasets, tables, figures + resolved config -> results/archive/{study}.tar.gz."""

from rollnoise.archive import verify_archive, write_archive

sm = snakemake  # noqa: F821 (injected by Snakemake)
out = write_archive(sm.input.files, sm.output[0], dict(sm.params.config), root=sm.params.root)
problems = verify_archive(out)
if problems:
    out.unlink()
    raise RuntimeError(f"{out}: archive does not verify: {'; '.join(problems)}")
with open(sm.log[0], "w") as log:
    log.write(f"{out}: {len(sm.input.files)} files + config.yaml + manifest, verified\n")
