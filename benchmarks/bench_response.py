"""Benchmark: one (wheel, speed) response job, all five models, 0.1 Hz from 10 Hz to 10 kHz.

    OPENBLAS_NUM_THREADS=1 PYTHONPATH=src python benchmarks/bench_response.py [modes.nc] [speed]

Uses the given modes.nc (default results/straight_web/modes.nc), the config's track, contact
and ISO 3095 roughness (contact filter omitted: it only scales the density). Prints the time of
``interaction.response_bands``, its peak memory, the flop count of its dense kernel products,
the rate of numpy matmul on exactly those shapes (same run), and the ratio (kernel time / time
the same matmuls need alone) — 1 would mean the job is pure BLAS.
"""
import os
import resource
import sys
import time
from pathlib import Path

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")      # one core, as the performance target states

import numpy as np  # noqa: E402

from rollnoise import bands, config, contact, datasets, interaction, mobility, roughness, track  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def main():
    modes_path = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "results/straight_web/modes.nc"
    speed = float(sys.argv[2]) if len(sys.argv) > 2 else 350.0
    cfg = config.load_yaml(ROOT / "config/config.yaml")
    modes = datasets.read(modes_path, drop=["boundary_shape"])
    grid = bands.frequency_grid(**cfg["frequency"])
    mob = mobility.wheel_mobility(modes, speed, damping=cfg["damping"],
                                  rigid_body={k: v for k, v in cfg["wheelset_rigid_body"].items()
                                              if k != "apply_to"})
    trk = track.track_dataset(grid, cfg["track"], cfg["contact"], cfg["material"])
    rough = roughness.roughness_spectrum(cfg["roughness"])
    density = roughness.frequency_density(grid, speed / 3.6, rough["wavelength_lower"].values,
                                          rough["wavelength_upper"].values,
                                          rough["mean_square"].values)
    y_r = track.rail_mobility_matrix(trk)
    y_c = contact.contact_mobility_from_dataset(trk, speed)
    start, cpu = time.perf_counter(), time.process_time()
    ds = interaction.response_bands(mob, modes, grid, y_r, y_c, density)
    elapsed, cpu = time.perf_counter() - start, time.process_time() - cpu
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    assert all(np.all(np.isfinite(ds[v].values)) for v in ds.data_vars)

    # the dense products of the kernel, same shapes, timed alone
    nm, nn, npole = mob["poles"].shape
    nmode = mob.sizes["mode"]
    groups = len(interaction._model_groups(mob, list(mob["model"].values)))
    out = interaction.wheel_outputs(modes)
    cols = int(np.mean([out.factors["radial"][n].shape[1] + out.factors["axial"][n].shape[1]
                        for n in out.n])) + 2
    chunk = int(max(256, min(10000, 500_000 // (nn * npole))))
    rng = np.random.default_rng(0)
    a = rng.standard_normal((chunk, npole)) + 1j * rng.standard_normal((chunk, npole))
    b = rng.standard_normal((npole, cols)) + 1j * rng.standard_normal((npole, cols))
    s = rng.standard_normal((npole * nn, 4)) + 1j * rng.standard_normal((npole * nn, 4))
    sa = rng.standard_normal((chunk, npole * nn)) + 1j * rng.standard_normal((chunk, npole * nn))
    calls = groups * nn * int(np.ceil(grid.size / chunk))       # q = c @ (r Φ) per signed n
    calls_s = groups * int(np.ceil(grid.size / chunk))          # Y_w = P @ contact residues
    t0 = time.perf_counter()
    for _ in range(max(1, calls // 20)):
        a @ b
    t_a = (time.perf_counter() - t0) * calls / max(1, calls // 20)
    t0 = time.perf_counter()
    for _ in range(max(1, calls_s // 20)):
        sa @ s
    t_s = (time.perf_counter() - t0) * calls_s / max(1, calls_s // 20)
    flops = 8.0 * (calls * chunk * npole * cols + calls_s * chunk * npole * nn * 4)
    print(f"modes: {modes_path} ({nmode} modes per n, {nn} signed harmonics, {npole} poles)")
    print(f"speed {speed:g} km/h, {nm} models ({groups} distinct pole-residue sets), "
          f"{grid.size} frequencies, chunk {chunk}")
    print(f"response_bands: {elapsed:.2f} s wall, {cpu:.2f} s CPU on one core, peak RSS "
          f"{peak_mb:.0f} MB (load average {os.getloadavg()[0]:.1f})")
    print(f"dense kernel products: {flops / 1e9:.1f} GFlop -> {flops / elapsed / 1e9:.2f} "
          f"GFlop/s achieved over the whole job")
    print(f"numpy matmul of the same shapes alone: {t_a + t_s:.2f} s "
          f"({flops / (t_a + t_s) / 1e9:.2f} GFlop/s)")
    print(f"ratio job time / matmul time: {elapsed / (t_a + t_s):.2f}")


if __name__ == "__main__":
    main()
