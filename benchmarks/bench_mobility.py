"""Benchmark: pole–residue sampling of the contact mobility vs batched per-frequency eq. (27).

Uses results/straight_web/modes.nc if it exists, otherwise a synthetic wheel-like modal basis
(40 modes per n, |n| ≤ 10). Samples one model (eulerian, 350 km/h) from 10 Hz to 10 kHz at
0.1 Hz. The direct solve is timed on a subset of frequencies and scaled per frequency (same
run); accuracy is compared on that subset. Prints 'speed-up: N'.
"""
import os
import sys
import time
from pathlib import Path

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")      # one core, as the performance target states

import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from rollnoise import datasets, mobility  # noqa: E402

DAMPING = {"n0": 1e-3, "n1": 1e-2, "n_ge2": 1e-4}


def synthetic_modes(n_max=10, size=40, seed=0):
    """Wheel-like modal data: f0 spread 100 Hz–15 kHz, G̃ = i·(real symmetric), B̃, K̃_g real
    symmetric of plausible magnitude, real contact shapes."""
    rng = np.random.default_rng(seed)
    f0 = np.sort(rng.uniform(100, 15000, (n_max + 1, size)), axis=1)

    def sym(scale):
        a = rng.standard_normal((n_max + 1, size, size)) * scale
        return (a + a.transpose(0, 2, 1)) / 2

    ds = xr.Dataset(coords={"n": np.arange(n_max + 1), "mode": np.arange(size),
                            "mode2": np.arange(size), "direction": ["radial", "axial"]})
    ds["f0"] = (("n", "mode"), f0)
    ds["gyroscopic"] = (("n", "mode", "mode2"), 1j * sym(0.3))
    ds["centrifugal"] = (("n", "mode", "mode2"), sym(0.3) + np.eye(size))
    ds["geometric_stiffness"] = (("n", "mode", "mode2"), sym(1.0))
    ds["contact_shape"] = (("n", "mode", "direction"),
                           rng.standard_normal((n_max + 1, size, 2)) * 0.05)
    ds.attrs["r0"] = 0.435
    return ds


def main():
    path = Path("results/straight_web/modes.nc")
    modes = datasets.read(path) if path.is_file() else synthetic_modes()
    source = str(path) if path.is_file() else "synthetic (40 modes per n, |n| <= 10)"
    freq = np.arange(10.0, 10000.0 + 0.05, 0.1)
    t = time.perf_counter()
    mob = mobility.wheel_mobility(modes, 350.0, models=["eulerian"], damping=DAMPING)
    t_build = time.perf_counter() - t
    t = time.perf_counter()
    y = mobility.sample(mob, freq, rigid_body=False)
    t_sample = time.perf_counter() - t
    subset = freq[:: max(len(freq) // 2000, 1)]
    t = time.perf_counter()
    ref = mobility.direct_contact_mobility(modes, 350.0, "eulerian", subset, DAMPING)
    t_direct = (time.perf_counter() - t) * len(freq) / len(subset)
    got = y.sel(frequency=subset).values[0]
    err = np.abs(got - ref).max() / np.abs(ref).max()
    print(f"modes: {source}; {modes.sizes['mode']} modes per n, {mob.sizes['n']} harmonics")
    print(f"frequencies: {len(freq)}; pole-residue build {t_build:.3f} s, sample "
          f"{t_sample:.3f} s; direct eq. (27) {t_direct:.2f} s (from {len(subset)} frequencies)")
    print(f"accuracy: max relative difference {err:.2e}")
    print(f"speed-up: {t_direct / (t_build + t_sample):.1f}")
    return 0 if err < 1e-8 else 1


if __name__ == "__main__":
    sys.exit(main())
