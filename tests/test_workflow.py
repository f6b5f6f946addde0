"""The tiny study end to end: every expected output exists, every
dataset opens with plain xarray, carries the provenance attributes and holds no NaN or inf;
the report captions every figure; the archive verifies and a one-byte change is caught."""

from __future__ import annotations

import gzip
import io
import json
import re
import subprocess
import sys
import tarfile

import numpy as np
import pytest
import xarray as xr

from rollnoise.datasets import PROVENANCE_KEYS
from workflow_helpers import TINY, dry_run, snakemake

pytestmark = [pytest.mark.workflow, pytest.mark.slow]


def _expected_outputs(repo):
    """The targets of rule all, as Snakemake resolves them for the tiny config."""
    jobs = dry_run(repo, "--configfile", TINY, "--forceall")
    return sorted({p for j in jobs for p in j.output})


def test_tiny_study_end_to_end(tiny_study):
    repo, seconds = tiny_study
    assert seconds < 180, f"the tiny study took {seconds:.0f} s (budget 180 s)"
    expected = _expected_outputs(repo)
    assert any(p.endswith("modes.nc") for p in expected) and \
        any(p.endswith("track.nc") for p in expected)
    missing = [p for p in expected if not (repo / p).is_file()]
    assert not missing, missing
    datasets = sorted((repo / "results").rglob("*.nc"))
    assert {str(p.relative_to(repo)) for p in datasets} >= \
        {p for p in expected if p.endswith(".nc")}
    for path in datasets:
        with xr.open_dataset(path, engine="netcdf4", auto_complex=True) as ds:
            absent = [k for k in PROVENANCE_KEYS if k not in ds.attrs]
            assert not absent, f"{path}: lacks provenance {absent}"
            json.loads(ds.attrs["config_slice"])
    # every rule logs, every non-cached job has a benchmark
    assert all((repo / "logs").rglob("*.log"))
    assert list((repo / "results" / "benchmarks").rglob("*.tsv"))


def test_every_job_logs_and_benchmarks(tiny_study):
    """Item 8: each job has a log; each has a benchmark file unless its rule is cached
    (Snakemake forbids benchmark: there; those scripts log time and memory instead)."""
    repo, _ = tiny_study
    text = "\n".join(p.read_text() for p in (repo / "workflow/rules").glob("*.smk"))
    cached = set(re.findall(r"^rule (\w+):(?:\n(?!rule ).*)*?\n\s+cache: True", text, re.M))
    assert {"matrices", "modes"} <= cached
    jobs = dry_run(repo, "--configfile", TINY, "--forceall")
    assert all(j.log for j in jobs), [j.rule for j in jobs if not j.log]
    assert all(j.benchmark or j.rule in cached for j in jobs), \
        sorted({j.rule for j in jobs if not j.benchmark and j.rule not in cached})
    for j in jobs:
        for log in j.log:
            assert (repo / log).is_file(), f"{j.rule}: no log {log}"
        if j.rule in cached:
            assert (repo / j.log[0]).read_text().strip(), f"{j.rule}: empty log"


# Known, reported deviations from "no NaN in any output"; each entry must go once
# its stage encodes the case without NaN (the test fails when an entry is no longer needed).
# campbell's "no critical speed" is the search limit + critical_speed_found mask, and
# datasets.write refuses NaN unless a variable declares its meaning (missing_meaning): only
# these declared gaps remain (bands outside the published CNOSSOS table; bands a DPRS grid
# does not cover, in the per-grid convergence diagnostics; the per-mode radiation efficiency
# of the padding that gives every n of modes.nc the same mode count: no velocity, no σ).
KNOWN_NON_FINITE: set[tuple[str, str]] = {
    ("contact_filter.nc", "cnossos_db"), ("contact_filter.nc", "dprs2d_level_db"),
    ("contact_filter.nc", "dprs2d_running_db"), ("radiation.nc", "sigma_radial_mode"),
    ("radiation.nc", "sigma_axial_mode")}


def test_no_nan_or_inf_in_any_dataset(tiny_study):
    repo, _ = tiny_study
    found = set()
    for path in sorted((repo / "results").rglob("*.nc")):
        with xr.open_dataset(path, engine="netcdf4", auto_complex=True) as ds:
            for name, var in ds.variables.items():
                if var.dtype.kind in "fc" and not np.isfinite(var.values).all():
                    found.add((path.name, name))
    assert found == KNOWN_NON_FINITE, f"non-finite values in {sorted(found)}"


def test_report_captions_every_figure(tiny_study):
    repo, _ = tiny_study
    snakemake(repo, "--report", "results/report.html", "--configfile", TINY)
    html = (repo / "results/report.html").read_text(errors="replace")
    for png in (repo / "results/figures").glob("*.png"):
        assert png.name in html, f"{png.name} is not in the report (add report() + caption)"
    # docutils writes a bad caption as "System Message: ERROR/3 ..." into the report
    assert "ERROR/" not in html and "SEVERE/" not in html, "a caption does not render"
    assert "reproduces the study of Knuth" in html    # workflow/report/workflow.rst


def _repack(src, dst, edit):
    with tarfile.open(src, "r:gz") as tar:
        members = {m.name: tar.extractfile(m).read() for m in tar.getmembers()}
    members = edit(members)
    with tarfile.open(dst, "w:gz") as tar:
        for name, data in members.items():
            info = tarfile.TarInfo(name)
            info.size = len(data)
            tar.addfile(info, io.BytesIO(data))


def test_archive_verifies_and_catches_one_modified_byte(tiny_study, tmp_path):
    repo, _ = tiny_study
    snakemake(repo, "-c2", "archive", "--configfile", TINY)
    archive = repo / "results/archive/tiny.tar.gz"
    verify = [sys.executable, "-m", "rollnoise.cli", "verify"]
    env = {"PYTHONPATH": str(repo / "src")}
    ok = subprocess.run([*verify, str(archive)], capture_output=True, text=True, env=env)
    assert ok.returncode == 0, ok.stderr
    with tarfile.open(archive, "r:gz") as tar:
        names = set(tar.getnames())
    assert {"MANIFEST.sha256", "config.yaml"} <= names
    for rel in ("track.nc", "straight_web/modes.nc", "tables/table01_track_parameters.csv",
                "figures/track_mobility.png"):
        assert rel in names, rel

    def flip(members):
        data = bytearray(members["straight_web/modes.nc"])
        data[len(data) // 2] ^= 0x01
        members["straight_web/modes.nc"] = bytes(data)
        return members

    bad = tmp_path / "bad.tar.gz"
    _repack(archive, bad, flip)
    fail = subprocess.run([*verify, str(bad)], capture_output=True, text=True, env=env)
    assert fail.returncode == 1 and "straight_web/modes.nc" in fail.stderr, fail.stderr
    raw = bytearray(archive.read_bytes())
    raw[len(raw) // 3] ^= 0x01
    (tmp_path / "raw.tar.gz").write_bytes(bytes(raw))
    assert subprocess.run([*verify, str(tmp_path / "raw.tar.gz")], capture_output=True,
                          env=env).returncode == 1
    assert gzip.decompress(archive.read_bytes())  # the intact one is a valid gzip stream
