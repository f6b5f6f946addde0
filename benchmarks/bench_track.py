"""Timings of the track stage: rail + contact mobilities on the full 0.1 Hz grid (budget 1 s)
and the contact filter dataset for all wavelength bands, every method including the 2-D
nonlinear DPRS of the default configuration (budget 60 s).

    PYTHONPATH=src python benchmarks/bench_track.py
"""

import time
from pathlib import Path

import yaml

from rollnoise import bands, contact, contact_filter, roughness, track

ROOT = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


def best_of(function, repeat=3):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def main():
    f = bands.frequency_grid(*(CONFIG["frequency"][k] for k in ("min_hz", "max_hz", "step_hz")))
    rail = best_of(lambda: track.rail_mobility(f, CONFIG["track"]))
    both = best_of(lambda: track.track_dataset(f, CONFIG["track"], CONFIG["contact"],
                                               CONFIG["material"]))
    print(f"rail mobilities (3 variables), {f.size} frequencies: {rail:.3f} s")
    print(f"rail + contact mobilities, {f.size} frequencies: "
          f"{both:.3f} s (budget 1 s, ratio {both / 1.0:.2f})")
    rough = roughness.roughness_spectrum(CONFIG["roughness"])
    for correlation, length in (("fully_correlated", None), ("isotropic", 0.005)):
        params = dict(CONFIG["contact"], filter=dict(
            CONFIG["contact"]["filter"], lateral_correlation=correlation,
            correlation_length=length))
        start = time.perf_counter()
        seconds = {}
        ds = contact_filter.contact_filter_dataset(params, CONFIG["material"], rough,
                                                   timings=seconds)
        elapsed = time.perf_counter() - start
        print(f"contact filters ({correlation} linear DPRS, grid {params['filter']['grid']}^2: "
              f"{seconds['linear']:.2f} s; 2-D DPRS "
              f"{ds.attrs['realisations']} realisations: {seconds['dprs_2d']:.2f} s), "
              f"{ds.sizes['wavelength_band']} bands: {elapsed:.2f} s (budget 60 s, ratio "
              f"{elapsed / 60:.3f})")
    hertz = contact.wheel_rail_hertz(CONFIG["contact"], CONFIG["material"])
    print(f"Hertz: a = {hertz.a * 1e3:.4f} mm, b = {hertz.b * 1e3:.4f} mm, delta = "
          f"{hertz.approach * 1e6:.3f} um, p0 = {hertz.peak_pressure / 1e9:.4f} GPa, "
          f"k_H = {hertz.stiffness:.4e} N/m")


if __name__ == "__main__":
    main()
