"""Determinism: every stage computed twice, in two interpreters with different hash
seeds, gives identical numbers in every variable (only the provenance time differs); mode
shapes do not depend on the eigen-solver's start vector (sign normalisation)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from rollnoise import datasets, fe, geometry, modes
from rollnoise import mesh as meshing

ROOT = Path(__file__).resolve().parents[1]
STEEL = fe.Material(2.1e11, 0.3, 7850.0)
DAMPING = {"n0": 1e-3, "n1": 1e-2, "n_ge2": 1e-4}

STAGES = """
import sys
from pathlib import Path
import numpy as np
from rollnoise import datasets, fe, geometry, mobility, modes, rotation
from rollnoise import mesh as meshing

out = Path(sys.argv[1])
dims = geometry.WheelDimensions(arc_segments=1)
profile = geometry.straight_web_wheel(dims)
mesh = meshing.build_mesh(profile, 0.05)
datasets.write(mesh, out / "mesh.nc")
mats = fe.assemble(mesh, fe.Material(2.1e+11, 0.3, 7850.0))
datasets.write(mats, out / "matrices.nc")
basis = modes.modal_basis(mesh, mats, harmonics=range(0, 4), fmax=3000.0)
datasets.write(basis, out / "modes.nc")
camp = rotation.campbell(basis, [0.0, 100.0, 300.0], critical_step_kmh=100.0,
                         critical_max_speed_kmh=1000.0)
datasets.write(camp, out / "campbell.nc")
mob = mobility.wheel_mobility(basis, 200.0, damping={damping!r})
datasets.write(mob, out / "mobility.nc")
"""


def _run(out: Path, seed: str) -> None:
    out.mkdir()
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src"), "PYTHONHASHSEED": seed}
    proc = subprocess.run([sys.executable, "-c", STAGES.format(damping=DAMPING), str(out)],
                          env=env, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-4000:]


def _same_attrs(a: dict, b: dict, skip=()) -> bool:
    keys = set(a) - set(skip)
    return keys == set(b) - set(skip) and all(np.array_equal(a[k], b[k]) for k in keys)


def assert_identical(a: xr.Dataset, b: xr.Dataset, where: str,
                     skip: tuple[str, ...] = ("created",)) -> None:
    """Same variables, dims, dtypes, values (bitwise, NaN-aware) and attributes except
    provenance ``created``."""
    assert set(a.variables) == set(b.variables), where
    for name in a.variables:
        x, y = a[name], b[name]
        assert x.dims == y.dims and x.dtype == y.dtype, (where, name)
        np.testing.assert_array_equal(x.values, y.values, err_msg=f"{where}: {name}")
        assert _same_attrs(x.attrs, y.attrs), (where, name)
    assert _same_attrs(a.attrs, b.attrs, skip=skip), where


@pytest.mark.slow
def test_every_stage_twice_gives_identical_datasets(tmp_path):
    _run(tmp_path / "a", "1")
    _run(tmp_path / "b", "2")
    names = sorted(p.name for p in (tmp_path / "a").glob("*.nc"))
    assert names == ["campbell.nc", "matrices.nc", "mesh.nc", "mobility.nc", "modes.nc"]
    for name in names:
        assert_identical(datasets.read(tmp_path / "a" / name),
                         datasets.read(tmp_path / "b" / name), name)


def test_mode_shapes_do_not_depend_on_the_start_vector(monkeypatch):
    """ARPACK's start vector changes the raw eigenvectors' signs; the stored shapes (largest
    component positive, mass-normalised) and all projections must not change."""
    profile = geometry.straight_web_wheel(geometry.WheelDimensions(arc_segments=1))
    mesh = meshing.build_mesh(profile, 0.05)
    mats = fe.assemble(mesh, STEEL)
    assert modes.reduced_system(mats, 2)[0].shape[0] > 200      # the ARPACK path, not dense
    ref = modes.modal_basis(mesh, mats, harmonics=[0, 2], fmax=3000.0)
    real_eigsh = modes.spla.eigsh

    def other_start(*args, v0, **kwargs):
        start = -v0 + 0.3 * np.random.default_rng(7).standard_normal(v0.size)
        return real_eigsh(*args, v0=start, **kwargs)

    monkeypatch.setattr(modes.spla, "eigsh", other_start)
    other = modes.modal_basis(mesh, mats, harmonics=[0, 2], fmax=3000.0)
    for name in ("f0", "contact_shape", "point_shape", "boundary_shape", "gyroscopic",
                 "centrifugal", "geometric_stiffness", "surface_gram_radial"):
        scale = np.abs(ref[name].values).max()
        np.testing.assert_allclose(other[name].values, ref[name].values, rtol=0,
                                   atol=1e-7 * scale, err_msg=name)
    assert (other["label"].values == ref["label"].values).all()


def _input_paths(attrs: dict) -> list[str]:
    """Provenance input files by path (their hashes change with the upstream ``created``)."""
    return [item["path"] for item in json.loads(attrs.get("inputs", "[]"))]


@pytest.mark.workflow
@pytest.mark.slow
def test_tiny_study_twice_gives_identical_results(tiny_study, tmp_path):
    """The whole tiny study built a second time in a fresh copy: every dataset has identical
    variables (bitwise) and attributes apart from provenance time; every table is identical."""
    from workflow_helpers import TINY, copy_repo, snakemake

    first, _ = tiny_study
    second = copy_repo(tmp_path / "second")
    snakemake(second, "-c2", "--configfile", TINY, timeout=900)
    results = [first / "results", second / "results"]
    files = [sorted(p.relative_to(r) for p in r.rglob("*")
                    if p.is_file() and "benchmarks" not in p.parts) for r in results]
    # the shared first study may hold more (targets other tests asked for): every file of
    # the second run must be in it
    assert set(files[1]) <= set(files[0]), sorted(set(files[1]) - set(files[0]))
    compared = 0
    for rel in files[1]:
        a, b = (r / rel for r in results)
        if rel.suffix == ".nc":
            x, y = datasets.read(a), datasets.read(b)
            assert_identical(x, y, str(rel), skip=("created", "inputs"))
            assert _input_paths(x.attrs) == _input_paths(y.attrs), rel
            compared += 1
        elif rel.suffix in (".csv", ".tsv", ".md"):
            assert a.read_bytes() == b.read_bytes(), rel
            compared += 1
    assert compared >= 10
