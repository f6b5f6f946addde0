"""Timing of the radiation stage for one wheel (budget 5 min on 2 cores): all σ_r,n, σ_z,n and
modal R_n for n = 0..10 at the one-third-octave centres 10 Hz–10 kHz, plus one 10 kHz solve.

Modes come from ``rollnoise.modes`` when it is available, else smooth synthetic shapes with the
same number of modes (12 per n, as the straight-web wheel below 15 kHz) so the cost is the same.

    OPENBLAS_NUM_THREADS=1 PYTHONPATH=src python benchmarks/bench_radiation.py [workers]
"""

import importlib.util
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from rollnoise import radiation  # noqa: E402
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


def main():
    workers = int(sys.argv[1]) if len(sys.argv) > 1 else 2
    mesh = build_mesh(load_profile(ROOT / "config/wheels/straight_web.yaml"), 0.01)
    modes, source = modes_for(mesh, list(range(11)))
    start = time.perf_counter()
    ds = radiation.wheel_radiation(mesh, modes, workers=workers)
    total = time.perf_counter() - start
    print(f"straight_web, modes: {source}; n = 0..10, {ds.sizes['frequency']} third-octave "
          f"centres, {ds.sizes['mode']} modes per n; boundary elements "
          f"{ds['boundary_elements'].values.min()}..{ds['boundary_elements'].values.max()}")
    print(f"all sigma and R_n: {total:.1f} s with {workers} processes "
          f"(budget 300 s, ratio {total / 300:.2f})")


if __name__ == "__main__":
    main()
