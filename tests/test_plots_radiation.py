import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from rollnoise.plots import radiation as plots_radiation  # noqa: E402


def test_radiation_efficiency_figure_has_one_curve_per_n_and_log_axes():
    f = np.array([10.0, 100.0, 1000.0, 10000.0])
    n = np.arange(11)
    sigma = np.minimum(1.0, (f[None] / 2000.0) ** (2 * n[:, None] + 2))
    ds = xr.Dataset({"sigma_radial": (("n", "frequency"), sigma),
                     "sigma_axial": (("n", "frequency"), sigma), "S_radial": 0.3,
                     "S_axial": 1.0}, coords={"n": n, "frequency": f})
    fig = plots_radiation.plot_radiation_efficiency(ds, n_max=6)
    axes = fig.get_axes()
    assert len(axes) == 2
    for ax in axes:
        assert len(ax.get_lines()) == 7
        assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
