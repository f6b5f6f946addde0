"""Benchmark: mesh + assembly + modal basis for straight_web and wheelset at 1 cm.

Prints times, assembly time per element and peak memory (resource.getrusage, parent and the
worker processes of the modal basis); no asserts.
Targets: straight_web <= 30 s, wheelset <= 3 min on 2 cores, peak memory <= 4 GB.
Run: PYTHONPATH=src python benchmarks/bench_fe.py [--workers N] [wheel ...]
(default straight_web only, to stay within the ~60 s budget of `make bench`; the wheelset takes
minutes: pass `wheelset`).
"""

import resource
import sys
import time
from pathlib import Path

from rollnoise import fe, modes

ROOT = Path(__file__).resolve().parents[1]
MATERIAL = fe.Material(2.1e11, 0.3, 7850.0)


def bench(wheel: str, max_size: float = 0.01, harmonics=range(11), fmax=15000.0,
          workers: int = 2) -> None:
    from rollnoise.geometry import load_profile
    from rollnoise.mesh import build_mesh

    t0 = time.perf_counter()
    mesh = build_mesh(load_profile(ROOT / "config" / "wheels" / f"{wheel}.yaml"), max_size)
    t1 = time.perf_counter()
    mats = fe.assemble(mesh, MATERIAL, stress_stiffening=False)
    t2 = time.perf_counter()
    mats = fe.assemble(mesh, MATERIAL)
    t3 = time.perf_counter()
    basis = modes.modal_basis(mesh, mats, harmonics=harmonics, fmax=fmax, workers=workers)
    t4 = time.perf_counter()
    n_el = mesh.sizes["element"]
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    peak_workers = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    print(f"{wheel}: {n_el} elements ({mesh.attrs.get('element_type')}), "
          f"{mats.attrs['n_dof']} dofs, {basis.sizes['mode']} modes per n")
    print(f"  mesh {t1 - t0:.2f} s | assembly {t2 - t1:.2f} s "
          f"({1e6 * (t2 - t1) / n_el:.1f} us/element) | with stress stiffening "
          f"{t3 - t2:.2f} s | modes ({workers} workers) {t4 - t3:.2f} s | total "
          f"{t1 - t0 + t4 - t2:.2f} s")
    print(f"  peak memory (max RSS so far) {peak:.0f} MB, largest worker {peak_workers:.0f} MB")


if __name__ == "__main__":
    args = sys.argv[1:]
    n_workers = 2
    if "--workers" in args:
        i = args.index("--workers")
        n_workers = int(args[i + 1])
        del args[i:i + 2]
    for name in args or ["straight_web"]:
        bench(name, workers=n_workers)
