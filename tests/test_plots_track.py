import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import yaml  # noqa: E402

from rollnoise import contact_filter, roughness, track  # noqa: E402
from rollnoise.plots import track as plots_track  # noqa: E402

CONFIG = yaml.safe_load(open("config/config.yaml"))
RANGE = {"wavelength_min_m": 1e-3, "wavelength_max_m": 1.0}


def test_track_figures_draw(tmp_path):
    ds = track.track_dataset(np.linspace(10, 11, 11), CONFIG["track"], CONFIG["contact"],
                             CONFIG["material"], np.geomspace(10, 1e4, 50))
    rough = roughness.roughness_spectrum(dict(CONFIG["roughness"], **RANGE))
    small = dict(CONFIG["contact"]["filter"]["dprs_2d"], realisations=1,
                 levels=[{"spacing": 2.5e-4, "length": 0.25}])
    filt = contact_filter.contact_filter_dataset(dict(CONFIG["contact"], filter=dict(
        CONFIG["contact"]["filter"], grid=101, dprs_2d=small)), CONFIG["material"], rough)
    for name, fig in (("m", plots_track.plot_track_mobility(ds)),
                      ("f", plots_track.plot_contact_filter(filt)),
                      ("r", plots_track.plot_roughness(rough, filt))):
        fig.savefig(tmp_path / f"{name}.png", dpi=50)
        assert (tmp_path / f"{name}.png").stat().st_size > 1000


def test_rail_radiation_figure_draws_free_field_ground_and_ratios(tmp_path):
    from rollnoise import rail_radiation

    params = {**CONFIG["rail_radiation"], "wavenumber_ratios": [0.5, 0.95, 1.5],
              "max_element_length": 0.02}
    ds = rail_radiation.rail_radiation_dataset(params, [100.0, 1000.0])
    fig = plots_track.plot_rail_radiation_efficiency(ds)
    # two panels; per panel β = 0, 0.5, 0.95, each in free field and over the ground
    assert [len(ax.get_lines()) for ax in fig.axes[:2]] == [6, 6]
    fig.savefig(tmp_path / "rail.png", dpi=50)
    assert (tmp_path / "rail.png").stat().st_size > 1000
