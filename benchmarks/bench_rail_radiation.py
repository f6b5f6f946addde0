"""Benchmark: the rail BEM of the default study (rule rail_radiation: 31 bands 10 Hz-10 kHz x
15 wavenumber ratios x free field and ground plane, 60E1-like section) with 1 and 2 worker
processes of one BLAS thread each; prints wall and CPU times and checks that both give the same
table. No asserts. Run: PYTHONPATH=src python benchmarks/bench_rail_radiation.py
"""

import os
import resource
import time

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"      # two workers x two spinning BLAS threads are much slower

import numpy as np  # noqa: E402
import yaml  # noqa: E402

from rollnoise import quadrature, rail_radiation  # noqa: E402


def main():
    _, bands = quadrature.analysis_range({"min_hz": 10.0, "max_hz": 10000.0})
    params = yaml.safe_load(open("config/config.yaml"))["rail_radiation"]
    out = {}
    for workers in (1, 2):
        wall, cpu0 = time.perf_counter(), time.process_time()
        child0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        ds = rail_radiation.rail_radiation_dataset(params, bands["centre"], workers=workers)
        child = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (time.process_time() - cpu0 + child.ru_utime - child0.ru_utime
               + child.ru_stime - child0.ru_stime)
        out[workers] = ds["radiation_efficiency"].values
        print(f"{workers} worker(s): {time.perf_counter() - wall:.1f} s wall, {cpu:.1f} s CPU, "
              f"{ds.attrs['element_count_min']}-{ds.attrs['element_count']} elements")
    print(f"same table: {np.array_equal(out[1], out[2])}; load average {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
