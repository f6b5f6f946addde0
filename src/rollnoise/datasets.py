"""NetCDF storage of stage datasets: native complex numbers, units, provenance, atomic writes.

Every data variable must carry ``units`` and ``long_name``; :func:`write` refuses a dataset
that lacks them, so no stage can silently produce an unlabelled file. It also refuses NaN or inf
in any float or complex variable (data or coordinate) unless the variable's attributes declare
what a non-finite value means (``missing_meaning``), so a failed computation cannot pass as a
result: stages encode "no value" by a finite sentinel and a mask variable instead. Files are
written to a temporary name in the target folder and renamed, so an interrupted job never leaves
a valid-looking output. Read them back with :func:`read`, or with plain xarray::

    xarray.open_dataset(path, engine="netcdf4", auto_complex=True)
"""

from __future__ import annotations

import datetime as _dt
import functools
import hashlib
import json
import os
import platform
import subprocess
import tempfile
from collections.abc import Iterable, Mapping
from pathlib import Path

import numpy as np
import xarray as xr

from rollnoise import __version__, environment

PROVENANCE_KEYS = (
    "rollnoise_version",
    "git_commit",
    "created",
    "config_slice",
    "config_sha256",
    "inputs",
    "python",
    *environment.KEY_PACKAGES,
    "requirements_lock_sha256",
)


def canonical_json(obj) -> str:
    """Canonical JSON (sorted keys, no whitespace) used for hashing config slices."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), default=_json_default)


def _json_default(obj):
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"cannot serialise {type(obj).__name__} to JSON")


def sha256_file(path: str | os.PathLike, chunk: int = 1 << 20) -> str:
    """SHA-256 hex digest of a file, read in chunks."""
    digest = hashlib.sha256()
    with open(path, "rb") as fh:
        while block := fh.read(chunk):
            digest.update(block)
    return digest.hexdigest()


@functools.cache
def git_commit() -> str:
    """Commit of the source tree the package was imported from, or ``"unknown"``."""
    here = Path(__file__).resolve().parent
    try:
        out = subprocess.run(
            ["git", "-C", str(here), "rev-parse", "HEAD"],
            capture_output=True, text=True, timeout=5, check=True,
        )
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return out.stdout.strip() or "unknown"


def provenance(config_slice: Mapping | None = None,
               inputs: Iterable[str | os.PathLike] = ()) -> dict[str, str]:
    """Provenance attributes: versions, commit, time, config slice and inputs. The versions
    are the installed ones of :data:`rollnoise.environment.KEY_PACKAGES` and the SHA-256 of
    the source tree's ``requirements.lock`` (the environment ``make`` installs)."""
    slice_json = canonical_json(dict(config_slice or {}))
    return {
        "rollnoise_version": __version__,
        "git_commit": git_commit(),
        "created": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
        "config_slice": slice_json,
        "config_sha256": hashlib.sha256(slice_json.encode()).hexdigest(),
        "inputs": canonical_json([{"path": str(p), "sha256": sha256_file(p)} for p in inputs]),
        "python": platform.python_version(),
        **environment.key_versions(),
        "requirements_lock_sha256": environment.lock_sha256(),
    }


def check_labels(ds: xr.Dataset, name: str = "dataset") -> None:
    """Raise ``ValueError`` unless every data variable has ``units`` and ``long_name``."""
    missing = [
        f"{var} ({', '.join(k for k in ('units', 'long_name') if k not in ds[var].attrs)})"
        for var in ds.data_vars
        if not {"units", "long_name"} <= set(ds[var].attrs)
    ]
    if missing:
        raise ValueError(f"{name}: variables lack attributes: {'; '.join(missing)}")


#: attribute that allows NaN/inf in a variable by stating what they mean
MISSING_MEANING = "missing_meaning"


def variable(dims, data, long_name: str, units: str, missing: str | None = None, **attrs):
    """``(dims, data, attrs)`` of a labelled data variable for :class:`xarray.Dataset`:
    ``long_name``, ``units``, any further ``attrs`` and, with ``missing``, the meaning of its
    NaN values (:data:`MISSING_MEANING`; :func:`write` refuses NaN otherwise)."""
    attrs = {"long_name": long_name, "units": units, **attrs}
    if missing:
        attrs[MISSING_MEANING] = missing
    return dims, data, attrs


def check_finite(ds: xr.Dataset, name: str = "dataset") -> None:
    """Raise ``ValueError`` naming the variables that hold NaN or inf (float/complex), except
    those whose attrs declare :data:`MISSING_MEANING`."""
    bad = []
    for var in ds.variables:
        data = ds[var]
        if data.dtype.kind not in "fc" or MISSING_MEANING in data.attrs:
            continue
        count = data.size - int(np.count_nonzero(np.isfinite(data.values)))
        if count:
            bad.append(f"{var} ({count} of {data.size} values)")
    if bad:
        raise ValueError(
            f"{name}: NaN or inf in {'; '.join(bad)}; a stage must not write non-finite "
            f"numbers: fix the computation, or encode 'no value' by a finite sentinel and a "
            f"mask variable, or declare the meaning in attrs['{MISSING_MEANING}']")


def _encoding(ds: xr.Dataset) -> dict:
    """zlib for every numeric array, except where the variable's own encoding says
    ``zlib: False`` (values that do not compress)."""
    enc = {}
    for var in ds.variables:
        kind = ds[var].dtype.kind
        if kind in "fciub" and ds[var].ndim > 0 and ds[var].encoding.get("zlib", True):
            enc[var] = {"zlib": True, "complevel": 4}
        if kind == "f":
            enc.setdefault(var, {})["_FillValue"] = None
    return enc


def write(ds: xr.Dataset, path: str | os.PathLike, config_slice: Mapping | None = None,
          inputs: Iterable[str | os.PathLike] = ()) -> Path:
    """Write ``ds`` atomically to ``path`` as NetCDF4 with provenance attributes.

    Complex variables are stored natively (netCDF4 ``auto_complex``) and read back
    bit-identical. Existing provenance attributes of ``ds`` are replaced. Refuses unlabelled
    variables (:func:`check_labels`) and undeclared NaN/inf (:func:`check_finite`) before
    anything is written.
    """
    path = Path(path)
    check_labels(ds, str(path))
    check_finite(ds, str(path))
    out = ds.copy()
    out.attrs = {**ds.attrs, **provenance(config_slice, inputs)}
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        out.to_netcdf(tmp, engine="netcdf4", format="NETCDF4", auto_complex=True,
                      encoding=_encoding(out))
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp creates 0600; results are for everyone
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def read(path: str | os.PathLike, drop: Iterable[str] = ()) -> xr.Dataset:
    """Read a dataset written by :func:`write` fully into memory (file closed on return),
    without the variables ``drop`` (e.g. the wheelset's 32 MB ``boundary_shape`` in a job
    that does not use it)."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such dataset; run the stage that produces it")
    with xr.open_dataset(path, engine="netcdf4", auto_complex=True,
                         drop_variables=list(drop)) as ds:
        return ds.load()
