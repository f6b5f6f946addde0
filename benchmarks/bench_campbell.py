"""Benchmark: rotation stage (campbell: 6 effect cases x 2 frames, |n| <= 10, 51 speeds
0-500 km/h, critical speeds to 4000 km/h) on a wheel-sized modal basis.

Uses results/{wheel}/modes.nc if it exists (wheels given as arguments, default straight_web),
otherwise a synthetic basis with 63 modes per n (the wheelset's count). Target:
<= 20 s for one wheel. Also times the critical-speed search alone. No asserts.
Run: PYTHONPATH=src python benchmarks/bench_campbell.py [wheel ...]
"""

import os
import resource
import sys
import time
from pathlib import Path

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from rollnoise import datasets, rotation  # noqa: E402

SPEEDS = np.arange(0.0, 501.0, 10.0)


def synthetic_modes(n_max=10, size=63, seed=0):
    """Wheel-like modal data: f0 200 Hz-30 kHz, G~ = i(real symmetric), 0 <= B~ <= I,
    K~_g symmetric positive (tension-like), for timing only."""
    rng = np.random.default_rng(seed)
    f0 = np.sort(rng.uniform(200.0, 30000.0, (n_max + 1, size)), axis=1)
    gyro = np.empty((n_max + 1, size, size), complex)
    cent, geom = np.empty_like(gyro), np.empty_like(gyro)
    for n in range(n_max + 1):
        q, _ = np.linalg.qr(rng.standard_normal((size, size)))
        cent[n] = q @ np.diag(rng.uniform(0.0, 1.0, size)) @ q.T
        r = rng.standard_normal((size, size)) * 0.1
        gyro[n] = 1j * (r + r.T)
        g = rng.standard_normal((size, size))
        geom[n] = g @ g.T / size
    ds = xr.Dataset(coords={"n": np.arange(n_max + 1), "mode": np.arange(size),
                            "mode2": np.arange(size)})
    ds["f0"] = (("n", "mode"), f0)
    ds["gyroscopic"] = (("n", "mode", "mode2"), gyro)
    ds["centrifugal"] = (("n", "mode", "mode2"), cent)
    ds["geometric_stiffness"] = (("n", "mode", "mode2"), geom)
    ds.attrs["r0"] = 0.45
    return ds


def bench(name: str, modes: xr.Dataset) -> None:
    t, c = time.perf_counter(), time.process_time()
    ds = rotation.campbell(modes, SPEEDS)
    wall, cpu = time.perf_counter() - t, time.process_time() - c
    t = time.perf_counter()
    rotation.critical_speeds(modes)
    t_crit = time.perf_counter() - t
    low = rotation.critical_speed_summary(ds)["critical_speed_kmh"]
    print(f"{name}: {modes.sizes['mode']} modes x {modes.sizes['n']} n; campbell "
          f"{wall:.1f} s (cpu {cpu:.1f} s), of which critical speeds {t_crit:.1f} s; "
          f"lowest critical speed {low:.0f} km/h; max RSS "
          f"{resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")


def main():
    for wheel in sys.argv[1:] or ["straight_web"]:
        path = Path("results") / wheel / "modes.nc"
        if path.is_file():
            bench(wheel, datasets.read(path))
        else:
            print(f"{path} not found")
    if not sys.argv[1:] or not all((Path("results") / w / "modes.nc").is_file()
                                   for w in sys.argv[1:]):
        bench("synthetic (wheelset-sized)", synthetic_modes())
    return 0


if __name__ == "__main__":
    sys.exit(main())
