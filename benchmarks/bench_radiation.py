"""Timing of the radiation stage for one wheel (budget 5 min on 2 cores): all σ_r,n, σ_z,n and
modal R_n for n = 0..10 at the one-third-octave centres 10 Hz–10 kHz.

Modes come from ``rollnoise.modes`` when it is available, else smooth synthetic shapes with the
same number of modes (12 per n, as the straight-web wheel below 15 kHz) so the cost is the same.
``--inputs DIR`` takes ``DIR/mesh.nc`` and ``DIR/modes.nc`` of a study instead (e.g.
``results/curved_web``). ``--against REV`` also runs ``src/rollnoise/radiation.py`` of git
revision REV (a revision where the radiation stage is that one module, before the
``rollnoise.radiation`` package) in the same run (same inputs, same machine load) and prints
the CPU-time ratio and the largest relative differences of σ and R_n. CPU time includes the
worker processes.

    OPENBLAS_NUM_THREADS=1 PYTHONPATH=src python benchmarks/bench_radiation.py [workers]
        [--inputs results/curved_web] [--against e0fed1a]
"""

import argparse
import importlib.util
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from rollnoise import datasets, radiation  # noqa: E402
from rollnoise.geometry import load_profile  # noqa: E402
from rollnoise.mesh import build_mesh  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def modes_for(mesh, n_values, count=12):
    if importlib.util.find_spec("rollnoise.modes") is not None:
        from rollnoise import fe, modes

        mats = fe.assemble(mesh, fe.Material(2.1e11, 0.3, 7850.0))
        return modes.modal_basis(mesh, mats, n_values, fmax=15000.0), "rollnoise.modes"
    bnode = np.unique(mesh["boundary_edges"].values)
    r, z = mesh["r"].values[bnode], mesh["z"].values[bnode]
    shape = np.zeros((len(n_values), bnode.size, 3, count))
    for j in range(count):
        shape[:, :, 0, j] = np.cos(j * np.pi * r / 0.46)
        shape[:, :, 2, j] = np.sin((j + 1) * np.pi * r / 0.46) * (1 + z)
    labels = np.array([["axial", "radial"] * (count // 2)] * len(n_values))
    return xr.Dataset(
        {"boundary_shape": (("n", "bnode", "component", "mode"), shape),
         "label": (("n", "mode"), labels),
         "below_fmax": (("n", "mode"), np.ones(labels.shape, np.int8)),
         "f0": (("n", "mode"), np.ones(labels.shape))},
        coords={"n": list(n_values), "bnode": bnode}), "synthetic (12 per n)"


def module_at(rev, tmp):
    """rollnoise.radiation as of git revision ``rev`` (imported under another name)."""
    shown = subprocess.run(["git", "-C", str(ROOT), "show", f"{rev}:src/rollnoise/radiation.py"],
                           capture_output=True, text=True)
    if shown.returncode != 0:
        sys.exit(f"--against {rev}: no single-module src/rollnoise/radiation.py at that revision")
    source = shown.stdout
    path = Path(tmp) / "radiation_at_rev.py"
    path.write_text(source)
    spec = importlib.util.spec_from_file_location("radiation_at_rev", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # the worker processes unpickle its task function by name
    spec.loader.exec_module(module)
    return module


def timed(module, mesh, modes, workers):
    """(dataset, wall s, CPU s of this process and its finished workers)."""
    def cpu():
        own, kids = (resource.getrusage(w) for w in (resource.RUSAGE_SELF,
                                                    resource.RUSAGE_CHILDREN))
        return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime

    c0, w0 = cpu(), time.perf_counter()
    ds = module.wheel_radiation(mesh, modes, radiation.third_octave_centres(10, 10000), n_max=10,
                                elements_per_wavelength=6, workers=workers)
    return ds, time.perf_counter() - w0, cpu() - c0


def max_rel_diff(a, b):
    out = {}
    for name in ("sigma_radial", "sigma_axial", "sigma_radial_mode", "sigma_axial_mode"):
        x, y = a[name].values, b[name].values
        ok = np.isfinite(x) & np.isfinite(y)
        out[name] = float(np.max(np.abs(y[ok] / x[ok] - 1)))
    R0, R1 = a["radiation_resistance"].values, b["radiation_resistance"].values
    d = np.abs(np.diagonal(R0, axis1=-2, axis2=-1))
    scale = np.sqrt(d[..., :, None] * d[..., None, :])
    with np.errstate(invalid="ignore", divide="ignore"):
        out["R_n (|dR_ij|/sqrt(R_ii R_jj))"] = float(np.nanmax(np.abs(R1 - R0) / scale))
    return out


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("workers", nargs="?", type=int, default=2)
    parser.add_argument("--inputs", help="directory with mesh.nc and modes.nc of a study")
    parser.add_argument("--against", help="git revision whose radiation.py is timed too")
    args = parser.parse_args()
    if args.inputs:
        mesh = datasets.read(Path(args.inputs) / "mesh.nc")
        modes, source = datasets.read(Path(args.inputs) / "modes.nc"), args.inputs
        wheel = Path(args.inputs).name
    else:
        mesh = build_mesh(load_profile(ROOT / "config/wheels/straight_web.yaml"), 0.01)
        (modes, source), wheel = modes_for(mesh, list(range(11))), "straight_web"
    ds, wall, cpu = timed(radiation, mesh, modes, args.workers)
    print(f"{wheel}, modes: {source}; n = 0..10, {ds.sizes['frequency']} third-octave "
          f"centres, {ds.sizes['mode']} modes per n; boundary elements "
          f"{ds['boundary_elements'].values.min()}..{ds['boundary_elements'].values.max()}")
    print(f"all sigma and R_n: {wall:.1f} s wall, {cpu:.1f} s CPU with {args.workers} processes "
          f"(budget 300 s, ratio {wall / 300:.2f}; load average {os.getloadavg()[0]:.1f})")
    if args.against:
        with tempfile.TemporaryDirectory() as tmp:
            old, old_wall, old_cpu = timed(module_at(args.against, tmp), mesh, modes,
                                           args.workers)
        print(f"radiation.py at {args.against}: {old_wall:.1f} s wall, {old_cpu:.1f} s CPU; "
              f"same-run CPU ratio old/new {old_cpu / cpu:.2f} (wall {old_wall / wall:.2f})")
        for name, value in max_rel_diff(old, ds).items():
            print(f"  max relative difference {name}: {value:.1e}")


if __name__ == "__main__":
    main()
