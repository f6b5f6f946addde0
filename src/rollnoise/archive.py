"""Archive of a study: datasets, tables, figures, resolved config and a SHA-256 manifest.

:func:`write_archive` packs files into a gzipped tarball with ``MANIFEST.sha256`` (one line
``<sha256>  <path>`` per member, as ``sha256sum`` writes it); :func:`verify_archive` checks every
member against the manifest and that every NetCDF file opens with plain xarray.
"""

from __future__ import annotations

import gzip
import hashlib
import io
import os
import tarfile
import tempfile
import zlib
from collections.abc import Iterable, Mapping
from pathlib import Path

import yaml

MANIFEST = "MANIFEST.sha256"
CONFIG = "config.yaml"


def _add_bytes(tar: tarfile.TarFile, name: str, data: bytes) -> None:
    info = tarfile.TarInfo(name)
    info.size = len(data)
    info.mtime = 0
    info.mode = 0o644
    tar.addfile(info, io.BytesIO(data))


def write_archive(files: Iterable[str | os.PathLike], out: str | os.PathLike,
                  config: Mapping, root: str | os.PathLike = ".") -> Path:
    """Write ``out`` (.tar.gz) with ``files`` (stored relative to ``root``), the config and a
    manifest. Written to a temporary name and renamed, so a failed run leaves nothing."""
    root, out = Path(root), Path(out)
    members = {}
    for f in sorted({Path(p) for p in files}):
        name = f.resolve().relative_to(root.resolve()).as_posix()
        members[name] = f.read_bytes()
    members[CONFIG] = yaml.safe_dump(dict(config), sort_keys=True).encode()
    manifest = "".join(f"{hashlib.sha256(data).hexdigest()}  {name}\n"
                       for name, data in sorted(members.items()))
    out.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.parent)
    os.close(fd)
    try:
        # mtime=0 in the gzip header and the members: identical inputs give identical bytes
        with (open(tmp, "wb") as raw,
              gzip.GzipFile(filename="", fileobj=raw, mode="wb", mtime=0) as gz,
              tarfile.open(fileobj=gz, mode="w") as tar):
            _add_bytes(tar, MANIFEST, manifest.encode())
            for name, data in sorted(members.items()):
                _add_bytes(tar, name, data)
        os.replace(tmp, out)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return out


def _parse_manifest(text: str) -> dict[str, str]:
    entries = {}
    for line in text.splitlines():
        digest, sep, name = line.partition("  ")
        if not sep or len(digest) != 64:
            raise ValueError(f"{MANIFEST}: malformed line {line!r}")
        entries[name] = digest
    return entries


def verify_archive(path: str | os.PathLike) -> list[str]:
    """Problems found in the archive at ``path`` (empty list: archive is intact)."""
    import xarray as xr

    path = Path(path)
    try:
        with gzip.open(path, "rb") as stream:  # read to the end: checks gzip CRC and length
            while stream.read(1 << 20):
                pass
        with tarfile.open(path, "r:gz") as tar:
            contents = {m.name: tar.extractfile(m).read() for m in tar.getmembers() if m.isfile()}
    except (OSError, tarfile.TarError, EOFError, zlib.error) as exc:
        return [f"{path}: not a readable .tar.gz archive ({exc})"]
    if MANIFEST not in contents:
        return [f"{path}: no {MANIFEST} in the archive"]
    try:
        manifest = _parse_manifest(contents.pop(MANIFEST).decode())
    except (ValueError, UnicodeDecodeError) as exc:
        return [f"{path}: {exc}"]
    problems = [f"{name}: listed in {MANIFEST} but missing" for name in manifest
                if name not in contents]
    problems += [f"{name}: in the archive but not in {MANIFEST}" for name in contents
                 if name not in manifest]
    for name, data in sorted(contents.items()):
        if name in manifest and hashlib.sha256(data).hexdigest() != manifest[name]:
            problems.append(f"{name}: SHA-256 does not match {MANIFEST} (modified)")
        elif name.endswith(".nc"):
            with tempfile.NamedTemporaryFile(suffix=".nc") as tmp:
                tmp.write(data)
                tmp.flush()
                try:
                    xr.open_dataset(tmp.name, engine="netcdf4", auto_complex=True).close()
                except Exception as exc:  # noqa: BLE001 - any failure to open is the finding
                    problems.append(f"{name}: does not open with xarray ({exc})")
    return problems
