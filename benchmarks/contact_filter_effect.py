"""Effect of the contact-filter choice on LWA and on the model differences (a results table).

    python benchmarks/contact_filter_effect.py [--results DIR] [--config FILE]
                                               [--wheels W ...] [--speeds V ...]

Reads a finished study (mobility, modes, roughness, contact filter and radiation datasets) and
recomputes each (wheel, speed) response and SWL with every filter of ``contact_filter.nc``:
the two-dimensional DPRS, the linear DPRS (fully correlated, small roughness) and the
CNOSSOS-EU curve for a 920 mm wheel at 50 kN (as the ``table`` method applies the shipped CSV,
end values held). Everything else (mobilities, track, efficiencies, frequency rule) is the
study's.
Prints a Markdown table: LWA of the reference model per filter, its change against the
default, and the non-rotating − Eulerian and moving-load − Eulerian differences per filter.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import yaml  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from rollnoise import contact_filter, datasets, interaction, soundpower  # noqa: E402

FILTERS = {"dprs_2d": "dprs2d_db", "dprs_linear": "dprs_linear_db", "CNOSSOS-EU": "cnossos_db"}
CNOSSOS_TABLE = ROOT / "config/contact_filters/cnossos_eu_920mm_50kN.csv"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--results", default="results")
    parser.add_argument("--config", default="config/config.yaml")
    parser.add_argument("--wheels", nargs="+", default=["straight_web", "curved_web", "wheelset"])
    parser.add_argument("--speeds", nargs="+", type=float, default=[80.0, 160.0, 350.0, 500.0])
    args = parser.parse_args(argv)
    config = yaml.safe_load(Path(args.config).read_text())
    results = Path(args.results)
    rough = datasets.read(results / "roughness.nc")
    filt = datasets.read(results / "contact_filter.nc")
    params = {k: config[k] for k in ("frequency", "track", "contact", "material", "radiation")}
    # the CNOSSOS-EU curve as the table method applies it: end values held outside the table
    filt["cnossos_db"] = ("wavelength_band", contact_filter.table_filter_db(
        CNOSSOS_TABLE, filt["wavelength_centre"].values, "constant"))
    names = [n for n, v in FILTERS.items() if v in filt]
    print(f"configured filter: {filt.attrs.get('method')}; filters compared: {', '.join(names)}")
    print("\n| wheel | km/h | " + " | ".join(f"LWA {n}" for n in names)
          + " | " + " | ".join(f"Δ {n}" for n in names[1:])
          + " | " + " | ".join(f"nonrot − Eul {n}" for n in names)
          + " | " + " | ".join(f"mov. load − Eul {n}" for n in names) + " |")
    print("|" + "---|" * (2 + 4 * len(names) - 1))
    for wheel in args.wheels:
        source = config["radiation"].get("efficiencies_from", {}).get(wheel, wheel)
        radiation = datasets.read(results / source / "radiation.nc")
        modes = datasets.read(results / wheel / "modes.nc", drop=["boundary_shape"])
        for speed in args.speeds:
            mob = datasets.read(results / wheel / "mobility" / f"{speed:g}.nc")
            lwa = {}
            for name in names:
                variant = filt.copy()
                variant["filter_db"] = filt[FILTERS[name]]
                resp = interaction.wheel_response(mob, modes, rough, variant, params, speed)
                swl = soundpower.swl_dataset([resp], radiation, params["radiation"],
                                             params["frequency"])
                lwa[name] = swl["lwa"].isel(speed_kmh=0)
            ref = soundpower.REFERENCE_MODEL
            cells = [f"{float(lwa[n].sel(model=ref)):.1f}" for n in names]
            cells += [f"{float(lwa[n].sel(model=ref) - lwa[names[0]].sel(model=ref)):+.1f}"
                      for n in names[1:]]
            for other in ("nonrotating", "moving_load"):
                cells += [f"{float(lwa[n].sel(model=other) - lwa[n].sel(model=ref)):+.2f}"
                          if other in lwa[n]["model"] else "—" for n in names]
            print(f"| {wheel} | {speed:g} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
