"""Benchmark: the contact filter of the default study (rule contact_filter: 2-D DPRS, 16
realisations on a 0.04 mm / 20 mm and a 0.25 mm / 1 m grid, the ISO 3095 roughness of the
default config) with 1 and 2 worker processes of one BLAS thread each; prints wall and CPU
times (CPU of this process and of the workers) and checks that both give the same dataset.
No asserts. Run: PYTHONPATH=src python benchmarks/bench_contact_filter.py
"""

import os
import resource
import time

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import yaml  # noqa: E402

from rollnoise import contact_filter, roughness  # noqa: E402


def children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def main():
    config = yaml.safe_load(open("config/config.yaml"))
    rough = roughness.roughness_spectrum(config["roughness"])
    out = {}
    for workers in (1, 2, 1, 2):
        wall, cpu, child = time.perf_counter(), time.process_time(), children_cpu()
        timings = {}
        out[workers] = contact_filter.contact_filter_dataset(
            config["contact"], config["material"], rough, timings=timings, workers=workers)
        cpu = time.process_time() - cpu + children_cpu() - child
        print(f"{workers} worker(s): {time.perf_counter() - wall:.2f} s wall, {cpu:.2f} s CPU "
              f"(linear filters {timings['linear']:.2f} s, realisations of the two grids "
              f"{timings['dprs_2d_level0']:.2f} s + {timings['dprs_2d_level1']:.2f} s); "
              f"load average {os.getloadavg()[0]:.1f}")
    print(f"same dataset: {out[1].identical(out[2])}")


if __name__ == "__main__":
    main()
