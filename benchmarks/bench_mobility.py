"""Benchmark: pole–residue sampling of the contact mobility vs batched per-frequency eq. (27).

Uses results/straight_web/modes.nc if it exists, otherwise a synthetic wheel-like modal basis
(40 modes per n, |n| ≤ 10). Samples one model (eulerian, 350 km/h) from 10 Hz to 10 kHz at
0.1 Hz. The direct solve is timed on a subset of frequencies and scaled per frequency (same
run); accuracy is compared on that subset. Prints 'speed-up: N'.

Also the achieved floating-point rate of the sampling kernel (per frequency chunk: the Cauchy
matrix 1/(iω − λ_k), (chunk × poles), times the residues (poles × 4)) as a fraction of numpy
`@` on complex matrices of the same shapes, and of a square complex matmul (machine peak
proxy). The response module is not on main yet; this is the kernel it will share.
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
    flop_rates(mob, freq, t_sample)
    return 0 if err < 1e-8 else 1


def best_time(function, repeat=5):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def flop_rates(mob, freq, t_sample, chunk=32):
    """Kernel flop rate vs numpy @ on the same shapes and on a square complex matmul."""
    poles = mob["poles"].values.reshape(-1)
    n_pole, n_out = poles.size, 4
    # 8 flops per complex multiply-add (matmul), 8 per Cauchy entry (subtract + reciprocal)
    flops = 8.0 * freq.size * n_pole * n_out + 8.0 * freq.size * n_pole
    rng = np.random.default_rng(0)
    a = rng.standard_normal((chunk, n_pole)) + 1j * rng.standard_normal((chunk, n_pole))
    b = rng.standard_normal((n_pole, n_out)) + 1j * rng.standard_normal((n_pole, n_out))
    n_chunks = int(np.ceil(freq.size / chunk))
    t_mm = best_time(lambda: [a @ b for _ in range(n_chunks)])
    mm_rate = 8.0 * n_chunks * chunk * n_pole * n_out / t_mm
    t_sample = best_time(lambda: mobility.sample(mob, freq, rigid_body=False), repeat=3)
    rate = flops / t_sample
    big = rng.standard_normal((1024, 1024)) + 1j * rng.standard_normal((1024, 1024))
    peak = 8.0 * 1024**3 / best_time(lambda: big @ big, repeat=3)
    print(f"kernel: ({chunk} x {n_pole}) Cauchy matrix @ ({n_pole} x {n_out}) residues, "
          f"{freq.size} frequencies")
    print(f"  achieved {rate / 1e9:.2f} GFlop/s; numpy @ on the same shapes "
          f"{mm_rate / 1e9:.2f} GFlop/s; square 1024 complex @ {peak / 1e9:.2f} GFlop/s")
    print(f"  fraction of same-shape @: {rate / mm_rate:.2f}; of square @: {rate / peak:.3f}")


if __name__ == "__main__":
    sys.exit(main())
