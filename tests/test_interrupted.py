"""Interrupted runs: a writer killed mid-write (SIGKILL) leaves no valid-looking output
at the target path (datasets.write writes a hidden temporary file and renames it), an existing
older output stays intact, and a rerun completes; the same through Snakemake."""

from __future__ import annotations

import base64
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from rollnoise import datasets

ROOT = Path(__file__).resolve().parents[1]
SIZE = 6_000_000          # 48 MB of random doubles: zlib takes ~1 s, long enough to catch

WRITER = """
import sys
import numpy as np
import xarray as xr
from rollnoise import datasets
seed, path = int(sys.argv[1]), sys.argv[2]
data = np.random.default_rng(seed).standard_normal({size})
ds = xr.Dataset({{"x": ("i", data, {{"units": "1", "long_name": "random"}})}})
datasets.write(ds, path)
"""


def _writer(seed: int, path: Path) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    return subprocess.Popen([sys.executable, "-c", WRITER.format(size=SIZE), str(seed),
                             str(path)], env=env)


def _temporaries(path: Path) -> list[Path]:
    return sorted(path.parent.glob(f".{path.name}.*.tmp"))


def _kill_mid_write(path: Path, seed: int) -> list[Path]:
    """Start a writer, SIGKILL it once its temporary file has data; the leftovers."""
    proc = _writer(seed, path)
    deadline = time.monotonic() + 120
    try:
        while time.monotonic() < deadline:
            tmp = _temporaries(path)
            if tmp and tmp[0].stat().st_size > 0:
                break
            assert proc.poll() is None, "writer finished before it could be interrupted"
            time.sleep(0.002)
        else:
            pytest.fail("writer never started writing")
        assert proc.poll() is None, "writer finished before it could be interrupted"
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait()
    assert proc.returncode == -signal.SIGKILL
    return _temporaries(path)


def test_killed_write_leaves_no_output_and_rerun_completes(tmp_path):
    target = tmp_path / "big.nc"
    leftovers = _kill_mid_write(target, seed=1)
    assert not target.exists()
    # what is left is hidden and named as a temporary, never the target
    assert all(p.name.startswith(".big.nc.") and p.suffix == ".tmp" for p in leftovers)
    proc = _writer(1, target)
    assert proc.wait() == 0
    back = datasets.read(target)
    np.testing.assert_array_equal(back["x"].values,
                                  np.random.default_rng(1).standard_normal(SIZE))


def test_killed_rewrite_keeps_the_previous_output_intact(tmp_path):
    target = tmp_path / "big.nc"
    assert _writer(2, target).wait() == 0
    before = datasets.sha256_file(target)
    _kill_mid_write(target, seed=3)
    assert datasets.sha256_file(target) == before      # old result, complete and unchanged


def _tiny_config(repo: Path) -> Path:
    """One coarse straight-web wheel (one segment per fillet, 5 cm elements)."""
    wheels = repo / "tiny_wheels"
    wheels.mkdir()
    (wheels / "straight_web.yaml").write_text(yaml.safe_dump(
        {"kind": "straight_web", "name": "straight_web", "description": "coarse test wheel",
         "dimensions": {"arc_segments": 1}}))
    path = repo / "tiny.yaml"
    path.write_text(yaml.safe_dump({"study": {"wheels": ["straight_web"]},
                                    "wheels_dir": "tiny_wheels", "mesh": {"max_size": 0.05}}))
    return path


def _decoded(name: str) -> str:
    """Output path of a Snakemake incomplete marker (file named by urlsafe base64)."""
    try:
        return base64.urlsafe_b64decode(name + "=" * (-len(name) % 4)).decode()
    except (ValueError, UnicodeDecodeError):
        return ""


@pytest.mark.workflow
@pytest.mark.slow
def test_snakemake_killed_mid_job_leaves_no_output_and_rerun_completes(tmp_path):
    """SIGKILL the whole Snakemake process group while the matrices job runs: no matrices.nc
    exists afterwards (Snakemake had marked it incomplete); after `--unlock` the rerun builds
    it and a third run has nothing to do."""
    repo = tmp_path / "repo"
    subprocess.run(["git", "clone", "-q", str(ROOT), str(repo)], check=True)
    config = _tiny_config(repo)
    env = {**os.environ, "PYTHONPATH": str(repo / "src"), "MPLBACKEND": "Agg"}
    target = repo / "results" / "straight_web" / "matrices.nc"
    cmd = [sys.executable, "-m", "snakemake", "-c1", str(target.relative_to(repo)),
           "--configfile", str(config)]
    proc = subprocess.Popen(cmd, cwd=repo, env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    marker = repo / ".snakemake" / "incomplete"
    mesh = repo / "results" / "straight_web" / "mesh.nc"
    deadline = time.monotonic() + 300
    try:
        # the mesh job is done and the matrices job has started (its output marked incomplete)
        while time.monotonic() < deadline and proc.poll() is None:
            if mesh.exists() and any("matrices.nc" in _decoded(p.name)
                                     for p in (marker.iterdir() if marker.is_dir() else ())):
                break
            time.sleep(0.005)
        assert proc.poll() is None, "snakemake finished before it could be interrupted"
        os.killpg(proc.pid, signal.SIGKILL)
    finally:
        proc.wait()
    assert not target.exists()
    assert not any(p.name == "matrices.nc" for p in repo.rglob("*.nc"))
    # Snakemake's lock survives a kill: the rerun says how to recover (--unlock) and runs nothing
    locked = subprocess.run(cmd, cwd=repo, env=env, capture_output=True, text=True)
    assert locked.returncode != 0 and "--unlock" in locked.stdout + locked.stderr
    subprocess.run(cmd + ["--unlock"], cwd=repo, env=env, capture_output=True, check=True)
    rerun = subprocess.run(cmd, cwd=repo, env=env, capture_output=True, text=True)
    assert rerun.returncode == 0, rerun.stderr[-4000:]
    assert datasets.read(target).sizes["nnz"] > 0
    again = subprocess.run(cmd, cwd=repo, env=env, capture_output=True, text=True)
    assert again.returncode == 0 and "Nothing to be done" in again.stdout + again.stderr
