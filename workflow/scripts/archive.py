"""Rule archive: the study's outputs + resolved config + lock + source snapshot
-> results/archive/{study}.tar.gz, verified after writing."""

from pathlib import Path

from rollnoise.archive import (
    LOCK,
    SOURCE,
    SOURCE_INFO,
    dag_outputs,
    source_info_json,
    source_snapshot,
    verify_archive,
    write_archive,
)
from rollnoise.progress import script_logger

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
out = Path(sm.output[0])
root = out.parent.parent  # {results}/archive/{name}.tar.gz
config = dict(sm.params.config)
files = dag_outputs(config, root)
missing = [str(f) for f in files if not f.is_file()]
if missing:
    raise RuntimeError(f"{out}: outputs of the study are missing (run `snakemake all` "
                       f"first): {', '.join(missing[:10])}")
snapshot, info = source_snapshot(".", exclude=[root, "logs", ".snakemake"])
extra = {LOCK: Path(sm.input.lock).read_bytes(), SOURCE: snapshot,
         SOURCE_INFO: source_info_json(info)}
write_archive(files, out, config, root=root, extra=extra)
problems = verify_archive(out)
if problems:
    out.unlink()
    raise RuntimeError(f"{out}: archive does not verify: {'; '.join(problems)}")
log.info(f"{out}: {len(files)} study outputs + {', '.join(sorted(extra))}, config.yaml, "
         "manifest; verified")
log.info(f"source: commit {info['commit']}, {info['files']} files ({info['snapshot']})")
if info["dirty"]:
    log.warning("the work tree has uncommitted changes; the snapshot holds them, the commit "
                f"does not (git status: {'; '.join(info['status'][:20])})")
