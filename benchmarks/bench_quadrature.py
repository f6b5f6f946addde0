"""Accuracy and cost of the response stage's frequency rules against a fine uniform reference.

    python benchmarks/bench_quadrature.py                      # every wheel, 80/280/500 km/h
    options: --results DIR (default results), --config FILE (default config/config.yaml),
             --wheels W [W ...], --speeds V [V ...], --reference-step HZ (default 0.01)

Needs a study's modes, roughness, contact-filter and radiation datasets (and the wheelset's
rigid_body.nc): run the study. The wheel models of each speed are formed in memory as the
response jobs form them (a mobility file of that speed is read instead if there is one). For
every wheel and speed,
all models, the same job inputs are integrated three ways in one process, one core:

- the adaptive rule of the config (``frequency.grid: adaptive``, the default);
- the paper's uniform grid, bins of ``frequency.step_hz`` from min_hz to max_hz with the
  roughness spread over whole bins;
- the reference: midpoint bins of ``--reference-step`` Hz over the bands' full range, split at
  the break points of the integrand, with the exact band roughness density.

Compared per band (bands within 30 dB of each spectrum's maximum): contact forces (model,
direction), mean-square velocities (model, n, component), point velocities (model, n, point),
band SWL (model; eq. 36 with the efficiencies the study uses), and LWA. Prints the nodes, the
worst differences and the times; ``PASS`` when the adaptive rule is within 0.02 dB in every
band and 0.01 dB in LWA. The uniform grid is measured on the bands it covers whole.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import yaml  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from rollnoise import config as rn_config  # noqa: E402
from rollnoise import datasets, interaction, mobility, quadrature, soundpower  # noqa: E402

VARIABLES = ("contact_force", "mean_square_velocity", "point_mean_square_velocity")
BAND_TOL_DB, LWA_TOL_DB = 0.02, 0.01


def reference_rule(frequency: dict, step: float, mob, speed_kmh: float, wavelength_edges):
    """Midpoint bins of ``step`` Hz over the bands' range, split at the break points of the
    integrand (band edges, f = V/λ_edge, the rotating-frame model's shifted edges), so that
    the exact roughness density is constant over every bin."""
    span, band_set = quadrature.analysis_range(frequency)
    count = int(np.ceil((span[1] - span[0]) / step))
    edges = np.append(band_set["lower"], band_set["upper"][-1])
    offsets = mob["velocity_frequency_offset"].values / (2 * np.pi)
    breaks = np.concatenate([edges, quadrature.roughness_breaks(speed_kmh, wavelength_edges),
                             quadrature.shifted_breaks(edges, offsets)])
    cuts = np.unique(np.concatenate([np.linspace(*span, count + 1),
                                     breaks[(breaks > span[0]) & (breaks < span[1])]]))
    cuts = cuts[np.concatenate([[True], np.diff(cuts) > 1e-9 * cuts[1:]])]
    centres, widths = 0.5 * (cuts[:-1] + cuts[1:]), np.diff(cuts)
    return quadrature.Quadrature(centres, widths, "adaptive", *span), band_set


def wheel_models(results: Path, config: dict, wheel: str, modes, speed: float):
    """The speed's wheel models: its mobility file if the study made one, else formed in
    memory from modes.nc as the response job forms them."""
    stored = results / wheel / "mobility" / f"{speed:g}.nc"
    if stored.exists():
        return datasets.read(stored)
    rigid = rn_config.rigid_body_params(config, wheel)
    if rigid is not None:
        body_wheel = rn_config.rigid_body_mesh_wheel(config, wheel)
        body = (datasets.read(results / body_wheel / "rigid_body.nc")
                if body_wheel is not None else None)
        rigid = mobility.rigid_body_terms(rigid, body)
    return mobility.wheel_mobility(modes, speed, models=config["study"]["models"],
                                   damping=config["damping"], rigid_body=rigid)


def band_differences(test, ref, bands_ok) -> dict:
    """Worst |ΔdB| per variable over bands within 30 dB of each spectrum's maximum."""
    out = {}
    for name in VARIABLES:
        r = ref[name].sel(band=test["band"].values)
        a = test[name]
        r, a = (np.moveaxis(x.values, x.dims.index("band"), -1) for x in (r, a.transpose(*r.dims)))
        ok = bands_ok[None, :] if r.ndim == 2 else bands_ok
        level = 10 * np.log10(np.maximum(r, 1e-300))
        keep = (level > level.max(axis=-1, keepdims=True) - 30) & ok & (r > 0)
        out[name] = float(np.abs(10 * np.log10(a[keep] / r[keep])).max())
    return out


def swl_levels(resp, radiation, config):
    ds = soundpower.swl_dataset([resp], radiation, config["radiation"], config["frequency"])
    return ds["swl_band"].isel(speed_kmh=0), ds["band_centre"].values


def lwa(swl_band, centres, include):
    power = 10 ** (swl_band / 10) * 1e-12
    return soundpower.a_weighted_overall(power, centres, include)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--results", default="results")
    parser.add_argument("--config", default="config/config.yaml")
    parser.add_argument("--wheels", nargs="+", default=["straight_web", "curved_web", "wheelset"])
    parser.add_argument("--speeds", nargs="+", type=float, default=[80.0, 280.0, 500.0])
    parser.add_argument("--reference-step", type=float, default=0.01)
    args = parser.parse_args(argv)
    config = yaml.safe_load(Path(args.config).read_text())
    results = Path(args.results)
    rough = datasets.read(results / "roughness.nc")
    filt = datasets.read(results / "contact_filter.nc")
    base = {k: config[k] for k in ("track", "contact", "material", "radiation")}
    adaptive = {**base, "frequency": {**config["frequency"], "grid": "adaptive"}}
    uniform = {**base, "frequency": {**config["frequency"], "grid": "uniform"}}
    wavelength_edges = np.append(rough["wavelength_lower"].values,
                                 rough["wavelength_upper"].values[-1])
    load = os.getloadavg()[0]
    print(f"reference: midpoint bins of {args.reference_step:g} Hz split at the break points; "
          f"load average {load:.1f} on {os.cpu_count()} cores")
    header = (f"{'wheel':13s} {'km/h':>5s} {'rule':9s} {'nodes':>7s} {'time s':>7s} "
              f"{'force':>7s} {'v2':>7s} {'point':>7s} {'SWL':>7s} {'LWA':>7s}  (max |dB|)")
    print(header)
    failed = False
    for wheel in args.wheels:
        efficiency_wheel = config["radiation"].get("efficiencies_from", {}).get(wheel, wheel)
        radiation = datasets.read(results / efficiency_wheel / "radiation.nc")
        modes = datasets.read(results / wheel / "modes.nc", drop=["boundary_shape"])
        for speed in args.speeds:
            mob = wheel_models(results, config, wheel, modes, speed)
            ref_rule, ref_bands = reference_rule(config["frequency"], args.reference_step, mob,
                                                 speed, wavelength_edges)
            t = time.perf_counter()
            ref = interaction.wheel_response(mob, modes, rough, filt, adaptive, speed,
                                             rule=ref_rule, band_set=ref_bands)
            t_ref = time.perf_counter() - t
            ref_swl, centres = swl_levels(ref, radiation, adaptive)
            rows = []
            for name, params in (("adaptive", adaptive), ("uniform", uniform)):
                t = time.perf_counter()
                resp = interaction.wheel_response(mob, modes, rough, filt, params, speed)
                elapsed = time.perf_counter() - t
                covered = resp["band_in_grid"].values.astype(bool)
                diffs = band_differences(resp, ref, covered)
                swl, _ = swl_levels(resp, radiation, params)
                ref_sel = ref_swl.sel(band=resp["band"].values)
                level = ref_sel.values
                keep = (level > level.max(axis=-1, keepdims=True) - 30) & covered[None, :]
                diffs["swl"] = float(np.abs((swl.values - level)[keep]).max())
                c = centres[np.isin(ref["band"].values, resp["band"].values)]
                diffs["lwa"] = float(np.abs(lwa(swl, c, covered) - lwa(ref_sel, c, covered)
                                            ).max())
                rows.append((name, resp.attrs["frequency_nodes"], elapsed, diffs))
            for name, nodes, elapsed, d in rows:
                print(f"{wheel:13s} {speed:5.0f} {name:9s} {nodes:7d} {elapsed:7.2f} "
                      f"{d['contact_force']:7.4f} {d['mean_square_velocity']:7.4f} "
                      f"{d['point_mean_square_velocity']:7.4f} {d['swl']:7.4f} {d['lwa']:7.4f}")
            d = rows[0][3]
            band_worst = max(d[k] for k in (*VARIABLES, "swl"))
            ok = band_worst <= BAND_TOL_DB and d["lwa"] <= LWA_TOL_DB
            failed |= not ok
            print(f"{'':13s} {'':5s} reference {ref_rule.size:7d} {t_ref:7.2f}   adaptive "
                  f"worst band {band_worst:.4f} dB, LWA {d['lwa']:.4f} dB: "
                  f"{'PASS' if ok else 'FAIL'}; speed-up vs uniform "
                  f"{rows[1][2] / rows[0][2]:.1f}x with {rows[1][1] / rows[0][1]:.1f}x "
                  "fewer nodes")
    print("all within 0.02 dB (bands) and 0.01 dB (LWA)" if not failed else "FAILED")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
