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
