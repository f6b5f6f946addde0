"""Contact filter |H|² per wavelength band: the methods and the ``contact_filter.nc`` dataset.

Methods (config ``contact.filter.method``):

``dprs_2d`` (default)
    Remington & Webb's distributed point-reacting springs rolled at constant load over a
    two-dimensional roughness with the study's spectrum and a lateral coherence, springs that
    separate (nonlinear): :mod:`rollnoise.dprs`. Beyond the longest wavelength band its grids
    cover, the small-roughness limit of the same bed and coherence (:func:`dprs.linear_filter`).
``dprs_linear``
    The small-roughness limit of a spring bed weighted by the Hertz pressure
    (:func:`dprs_filter`), fully correlated across the width or isotropic
    (``lateral_correlation``); with full correlation it is the ``analytic`` filter.
``analytic``
    The Hertz-pressure-weighted line average 3(sin q − q cos q)/q³, q = ka
    (:func:`analytic_filter`).
``table``
    A user CSV ``wavelength_m,filter_db`` (``contact.filter.table``), linear in dB versus
    log10 λ between rows, ``table_extrapolation`` outside. The CNOSSOS-EU curve for a 920 mm wheel
    at 50 kN ships as ``config/contact_filters/cnossos_eu_920mm_50kN.csv``.

Band values are 10 log10 of |H|² averaged uniformly in wavenumber over each band (the roughness
is spread uniformly in wavenumber over a band, :mod:`rollnoise.roughness`).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from rollnoise import bands, dprs, roughness
from rollnoise.config import ConfigError
from rollnoise.contact import HertzContact, check_contact, wheel_rail_hertz

if TYPE_CHECKING:  # xarray is imported where a dataset is built (the Snakefile imports the
    import xarray as xr  # config checks of this module)

METHODS = ("dprs_2d", "dprs_linear", "analytic", "table")
LINEAR_CORRELATIONS = ("fully_correlated", "isotropic")
TABLE_COLUMNS = ("wavelength_m", "filter_db")
TABLE_EXTRAPOLATIONS = ("constant", "none")

# CNOSSOS-EU contact filter A3 for a 920 mm wheel at 50 kN, dB per one-third-octave wavelength
# band (Commission Directive (EU) 2015/996, Annex, railway source data: contact filter A3,i,
# column "920 mm, 50 kN"; method: Kephalopoulos et al., CNOSSOS-EU, JRC Reference Report
# EUR 25379 EN, 2012): wavelength (m) -> dB. The same values ship as
# config/contact_filters/cnossos_eu_920mm_50kN.csv.
CNOSSOS_A3_FILTER = {
    0.08: -0.3, 0.063: -0.6, 0.05: -1.1, 0.04: -1.3, 0.0315: -3.5, 0.025: -5.3, 0.02: -8.0,
    0.016: -12.0, 0.0125: -16.8, 0.01: -17.7, 0.008: -18.0, 0.0063: -21.5, 0.005: -21.8,
    0.004: -22.8, 0.00315: -24.0, 0.0025: -24.5, 0.002: -25.0, 0.0016: -27.3,
}
CNOSSOS_WHEEL_RADIUS = 0.46     # m (920 mm diameter)
CNOSSOS_LOAD = 5.0e4            # N


# ---------------------------------------------------------------------------- config checks

def _positive_int(value) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and value > 0


def _positive(value) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and value > 0


def check_contact_filter(params: Mapping, source: str = "config",
                         root: str | Path = ".") -> None:
    """Raise one :class:`ConfigError` naming ``source``, the key and the fix for a bad
    ``contact.filter`` (including an unreadable or malformed ``table`` file)."""
    filt = params.get("filter", {})
    method = filt.get("method")
    if method == "dprs":
        raise ConfigError(
            f"{source}: contact.filter.method = 'dprs' does not say which DPRS filter: use "
            "'dprs_linear' for the linear, small-roughness limit, or 'dprs_2d' for the "
            "two-dimensional nonlinear DPRS filter (the default)")
    if method not in METHODS:
        raise ConfigError(f"{source}: contact.filter.method = {method!r}; use one of {METHODS}")
    if filt.get("lateral_correlation") not in LINEAR_CORRELATIONS:
        raise ConfigError(f"{source}: contact.filter.lateral_correlation = "
                          f"{filt.get('lateral_correlation')!r}; use one of {LINEAR_CORRELATIONS}")
    if filt["lateral_correlation"] == "isotropic" and not _positive(filt.get("correlation_length")):
        raise ConfigError(f"{source}: contact.filter.correlation_length = "
                          f"{filt.get('correlation_length')!r} must be a positive length (m) "
                          "when lateral_correlation is isotropic")
    if filt.get("table_extrapolation", "constant") not in TABLE_EXTRAPOLATIONS:
        raise ConfigError(f"{source}: contact.filter.table_extrapolation = "
                          f"{filt.get('table_extrapolation')!r}; use one of {TABLE_EXTRAPOLATIONS}")
    if method == "table":
        if not filt.get("table"):
            raise ConfigError(f"{source}: contact.filter.table is null but method is 'table'; "
                              "give a CSV path (wavelength_m, filter_db), e.g. "
                              "config/contact_filters/cnossos_eu_920mm_50kN.csv")
        try:
            read_filter_table(Path(root) / filt["table"])
        except ConfigError as exc:
            raise ConfigError(f"{source}: {exc} (contact.filter.table: a CSV with header "
                              f"{','.join(TABLE_COLUMNS)})") from None
    d2 = filt.get("dprs_2d", {})
    where = f"{source}: contact.filter.dprs_2d"
    decay = d2.get("coherence_decay")
    if isinstance(decay, bool) or not isinstance(decay, int | float) or not decay >= 0:
        raise ConfigError(f"{where}.coherence_decay = {decay!r} must be a number >= 0 "
                          "(0: roughness fully correlated across the width)")
    for key in ("realisations", "seed"):
        if not (_positive_int(d2.get(key)) or (key == "seed" and d2.get(key) == 0)):
            raise ConfigError(f"{where}.{key} = {d2.get(key)!r} must be a "
                              f"{'positive' if key == 'realisations' else 'non-negative'} integer")
    levels = d2.get("levels")
    if not isinstance(levels, list) or not levels:
        raise ConfigError(f"{where}.levels = {levels!r} must be a list of "
                          "{spacing, length} (m)")
    for i, lv in enumerate(levels):
        if not isinstance(lv, Mapping) or not all(_positive(lv.get(k)) for k in ("spacing",
                                                                                 "length")):
            raise ConfigError(f"{where}.levels[{i}] = {lv!r}: give positive spacing and length (m)")
        if lv["length"] < 64 * lv["spacing"]:
            raise ConfigError(f"{where}.levels[{i}]: length {lv['length']} m holds fewer than 64 "
                              f"grid steps of {lv['spacing']} m; lengthen it")
    for key in ("points_per_wavelength", "cycles_per_record"):
        if not _positive(d2.get(key, 1.0)):
            raise ConfigError(f"{where}.{key} = {d2.get(key)!r} must be a positive number")


def check_dprs_coverage(params: Mapping, wavelength_range: Mapping, source: str = "config") -> None:
    """The finest DPRS grid must resolve the shortest roughness band (parse-time check)."""
    d2 = params["filter"]["dprs_2d"]
    wl = bands.third_octave_bands(wavelength_range["wavelength_min_m"],
                                  wavelength_range["wavelength_max_m"], reference=1.0)
    finest = min(lv["spacing"] for lv in d2["levels"])
    need = wl["lower"][0] / d2.get("points_per_wavelength", 4.0)
    if finest > need * (1 + 1e-9):
        raise ConfigError(
            f"{source}: contact.filter.dprs_2d.levels: finest spacing {finest} m does not "
            f"resolve the shortest roughness band (lower edge {wl['lower'][0]:.4g} m, "
            f"roughness.wavelength_min_m) with points_per_wavelength = "
            f"{d2.get('points_per_wavelength', 4.0)}; use a spacing <= {need:.3g} m")


# ------------------------------------------------------------------------------ table method

def read_filter_table(path: str | Path):
    """Read a contact-filter CSV (header ``wavelength_m,filter_db``; wavelengths increasing).

    One :class:`ConfigError` naming ``contact.filter.table``, the file, row and column."""
    wavelength, level = roughness.read_spectrum_csv(path, "contact.filter.table",
                                                    columns=TABLE_COLUMNS)
    return wavelength, level


def table_filter_db(path: str | Path, centres, extrapolation: str = "constant",
                    source: str = "config") -> np.ndarray:
    """Filter (dB) at band centres from a table: linear in dB versus log10 λ, rows at nominal
    band labels snapped to exact centres, ``extrapolation`` outside (``constant``: end values
    held; ``none``: an error if a band centre lies more than half a band outside)."""
    wavelength, level = read_filter_table(path)
    return roughness.band_levels(wavelength, level, centres, extrapolation,
                                 f"{source}: contact.filter.table = {path}",
                                 key="contact.filter.table_extrapolation")


# ----------------------------------------------------------------------- linear filters

def analytic_filter(wavenumber, a: float):
    """|H(q)|² of the pressure-weighted average, H = 3(sin q − q cos q)/q³, q = k a.

    The average of the roughness over a line weighted by the Hertz pressure integrated across
    the width, ∝ 1 − (x/a)² (Remington 1987; Thompson 2009 §5.3).

    Series for small q avoids cancellation: H = 1 − q²/10 + q⁴/280 − q⁶/15120.
    """
    q = np.abs(np.asarray(wavenumber, dtype=float)) * a
    small = q < 1e-2
    qs = np.where(small, 1.0, q)
    h = 3.0 * (np.sin(qs) - qs * np.cos(qs)) / qs**3
    q2 = q * q
    series = 1 - q2 / 10 + q2**2 / 280 - q2**3 / 15120
    return np.where(small, series, h) ** 2


def spring_bed(hertz: HertzContact, points: int):
    """DPRS bed: cell centres x (points,), y (points,), cell stiffnesses w (points, points) (N/m).

    Remington & Webb (1996) distributed point-reacting springs, each compressed by the Hertz
    approach δ under the nominal load and with stiffness per area k(x, y) = (3/2) p_H(x, y)/δ,
    so the bed reproduces the Hertz pressure distribution and its total stiffness is the
    linearised Hertz stiffness k_H (the pressure-weighted linear model). The patch [−a, a]×[−b, b]
    is divided into ``points``² equal cells; a cell's stiffness is k at its centre times
    its area (zero outside the ellipse).
    """
    dx, dy = 2 * hertz.a / points, 2 * hertz.b / points
    x = -hertz.a + dx * (np.arange(points) + 0.5)
    y = -hertz.b + dy * (np.arange(points) + 0.5)
    rho2 = (x[:, None] / hertz.a) ** 2 + (y[None, :] / hertz.b) ** 2
    pressure = hertz.peak_pressure * np.sqrt(np.clip(1.0 - rho2, 0.0, None))
    return x, y, 1.5 * pressure / hertz.approach * dx * dy


def _cell_transform(wavenumber, centres, width):
    """∫ over each cell of cos(k s) ds / width = cos(k s_c) sinc(k width/2): (k, cell)."""
    k = np.asarray(wavenumber, dtype=float)[:, None]
    return np.cos(k * centres[None, :]) * np.sinc(k * width / (2 * np.pi))


def lateral_spectrum(kx, ky, correlation_length: float):
    """Lateral distribution of isotropic roughness at fixed k_x (1/(rad/m)), model assumption.

    2-D isotropic roughness with exponential correlation exp(−ρ/ℓ) has the spectrum
    S₂(κ) ∝ (1 + κ²ℓ²)^(−3/2); at fixed k_x its k_y distribution, normalised to unit integral,
    is β²/2 (β² + k_y²)^(−3/2) with β² = k_x² + ℓ⁻².
    """
    beta2 = np.asarray(kx, dtype=float)[:, None] ** 2 + correlation_length**-2.0
    return 0.5 * beta2 * (beta2 + np.asarray(ky)[None, :] ** 2) ** -1.5


def dprs_filter(wavenumber, hertz: HertzContact, points: int,
                correlation: str = "fully_correlated", correlation_length: float | None = None,
                lateral_step: float = 0.02, chunk: int = 128):
    """|H(k_x)|² of the DPRS bed in the small-roughness (linear) limit, numerically on the grid.

    A roughness component r = cos(k_x x + k_y y + φ) moves the loaded bed (load held constant)
    by the stiffness-weighted mean of r over the springs, r_eq = Σ w r/Σ w; the 2-D transform
    of the weights, W(k_x, k_y) = Σ w cos(k_x x) cos(k_y y)/Σ w (the bed is even in x and y;
    cells integrated exactly), gives |H|² = |W(k_x, 0)|² for fully correlated roughness and
    |H|² = ∫ L(k_y|k_x) |W(k_x, k_y)|² dk_y for isotropic roughness (:func:`lateral_spectrum`).
    The k_y integral uses k_y = c sinh(u), trapezoid with step ``lateral_step`` in u, c a
    quarter of the smaller of β and 1/b, out to 200/b + 100 β (beyond, |W|² is negligible).
    """
    kx = np.atleast_1d(np.asarray(wavenumber, dtype=float))
    x, y, w = spring_bed(hertz, points)
    w = w / w.sum()
    ex = _cell_transform(kx, x, 2 * hertz.a / points)
    if correlation == "fully_correlated":
        return (ex @ w.sum(axis=1)) ** 2
    if correlation != "isotropic":
        raise ValueError(f"lateral correlation {correlation!r}: use one of {LINEAR_CORRELATIONS}")
    if not correlation_length or correlation_length <= 0:
        raise ValueError("isotropic lateral correlation needs a positive correlation_length (m)")
    order = np.argsort(kx)
    out = np.empty(kx.size)
    for start in range(0, kx.size, chunk):
        part = order[start:start + chunk]
        beta = np.sqrt(kx[part] ** 2 + correlation_length**-2.0)
        scale = 0.25 * min(beta.min(), 1.0 / hertz.b)
        u_max = np.arcsinh((200.0 / hertz.b + 100.0 * beta.max()) / scale)
        u = np.linspace(-u_max, u_max, 2 * int(np.ceil(u_max / lateral_step)) + 1)
        ky = scale * np.sinh(u)
        jacobian = scale * np.cosh(u) * (u[1] - u[0])
        transform = (ex[part] @ w) @ _cell_transform(ky, y, 2 * hertz.b / points).T
        out[part] = (lateral_spectrum(kx[part], ky, correlation_length) * transform**2
                     ) @ jacobian
    return out


def band_filter(filter_function, lower_wavelength, upper_wavelength, samples: int = 64):
    """Band-averaged |H|² per wavelength band, averaged uniformly in wavenumber over the band.

    Uniform in wavenumber matches a roughness spread uniformly in frequency over a band
    (:mod:`rollnoise.roughness`). Gauss–Legendre in k over [2π/λ_upper, 2π/λ_lower].
    """
    nodes, weights = np.polynomial.legendre.leggauss(samples)
    k_lo = 2 * np.pi / np.asarray(upper_wavelength, dtype=float)
    k_hi = 2 * np.pi / np.asarray(lower_wavelength, dtype=float)
    k = 0.5 * (k_lo + k_hi)[:, None] + 0.5 * (k_hi - k_lo)[:, None] * nodes[None, :]
    values = filter_function(k.ravel()).reshape(k.shape)
    return values @ weights / 2.0




# ------------------------------------------------------------------------------ the dataset

def _db(values):
    return 10.0 * np.log10(np.maximum(np.asarray(values, dtype=float), 1e-300))


def dprs_2d_band_filter(hertz: HertzContact, wl: Mapping, mean_square, params: Mapping,
                        samples: int = 64, progress: Callable[[str], None] | None = None,
                        workers: int = 1):
    """2-D nonlinear DPRS per band (:func:`dprs.dprs_2d_filter`, its realisations in
    ``workers`` processes) for the bands its grids cover, the small-roughness limit of the same
    bed and coherence for longer bands, and that limit for every band (the nonlinearity's
    reference). Returns (filter, linear, result)."""
    levels = dprs.levels_from_config(params["levels"])
    decay = float(params["coherence_decay"])
    result = dprs.dprs_2d_filter(
        hertz.a, hertz.b, hertz.approach, hertz.load, wl["lower"], wl["upper"], mean_square,
        levels, int(params["realisations"]), decay, int(params["seed"]),
        float(params.get("points_per_wavelength", 4.0)),
        float(params.get("cycles_per_record", 8.0)), progress, workers=workers)
    linear = np.empty(wl["lower"].size)
    # each band's linear limit on the bed of the level that covers it (longer bands: coarsest)
    coarsest = int(np.argmax([lv.spacing for lv in levels]))
    use = np.where(result.level >= 0, result.level, coarsest)
    for li in np.unique(use):
        lv = levels[li]
        bed = dprs.winkler_bed(hertz.a, hertz.b, hertz.approach, hertz.load, lv.spacing)
        part = use == li
        linear[part] = band_filter(lambda k, bed=bed: dprs.linear_filter(k, bed, decay),
                                   wl["lower"][part], wl["upper"][part], samples)
    too_short = (result.level < 0) & (wl["lower"] < 2 * min(lv.spacing for lv in levels))
    if np.any(too_short):
        raise ConfigError("contact.filter.dprs_2d.levels: no grid resolves the bands below "
                          f"{wl['upper'][too_short].max():.3g} m; add a finer level")
    chosen = np.where(result.level >= 0, result.filter, linear)
    return chosen, linear, result


def contact_filter_dataset(params: Mapping, material: Mapping, roughness_ds: xr.Dataset,
                           source: str = "config", root: str | Path = ".",
                           progress: Callable[[str], None] | None = None,
                           timings: dict | None = None, workers: int = 1) -> xr.Dataset:
    """Contact filters of every method per wavelength band of ``roughness.nc`` (dB), as a Dataset.

    ``timings``, if given, receives the seconds spent (keys ``linear``, ``dprs_2d``,
    ``dprs_2d_level{i}``: the sum of the level's realisation times); they are not stored, so a
    rerun writes a bit-identical dataset. ``workers`` processes share the 2-D DPRS
    realisations; the dataset does not depend on their number.

    ``params`` is config ``contact``; the bands and, for ``dprs_2d``, the band mean squares
    (the filter is nonlinear: it depends on the roughness amplitude) come from ``roughness_ds``.
    ``filter_db`` is the configured method, the one the response stage applies.
    """
    import xarray as xr

    check_contact(params, source)
    check_contact_filter(params, source, root)
    hertz = wheel_rail_hertz(params, material)
    filt = params["filter"]
    wl = {"nominal": roughness_ds["wavelength_band"].values,
          "centre": roughness_ds["wavelength_centre"].values,
          "lower": roughness_ds["wavelength_lower"].values,
          "upper": roughness_ds["wavelength_upper"].values}
    samples = filt.get("band_samples", 64)
    timings = {} if timings is None else timings

    start = time.perf_counter()
    linear_pressure = band_filter(
        lambda k: dprs_filter(k, hertz, filt["grid"], filt["lateral_correlation"],
                              filt.get("correlation_length")), wl["lower"], wl["upper"], samples)
    analytic = band_filter(lambda k: analytic_filter(k, hertz.a), wl["lower"], wl["upper"],
                           samples)
    timings["linear"] = time.perf_counter() - start
    start = time.perf_counter()
    d2 = filt["dprs_2d"]
    two_d, two_d_linear, result = dprs_2d_band_filter(
        hertz, wl, roughness_ds["mean_square"].values, d2, samples, progress, workers)
    timings["dprs_2d"] = time.perf_counter() - start

    cnossos = np.array([CNOSSOS_A3_FILTER.get(float(np.round(n, 6)), np.nan)
                        for n in wl["nominal"]])
    chosen = {"dprs_2d": _db(two_d), "dprs_linear": _db(linear_pressure),
              "analytic": _db(analytic)}
    data = {}
    if filt.get("table"):
        table = table_filter_db(Path(root) / filt["table"], wl["centre"],
                                filt.get("table_extrapolation", "constant"), source)
        chosen["table"] = table
        data["table_db"] = ("wavelength_band", table, {
            "units": "dB", "long_name": f"contact filter from the table {filt['table']}"})
    coords = bands.wavelength_band_coords(wl)
    levels = dprs.levels_from_config(d2["levels"])
    nan = {"missing_meaning": "band not covered by this grid"}
    data.update({
        "filter_db": ("wavelength_band", chosen[filt["method"]], {
            "units": "dB", "long_name": f"contact filter 10 log10 |H|^2 ({filt['method']}), "
                                        "applied by the response stage"}),
        "dprs2d_db": ("wavelength_band", _db(two_d), {
            "units": "dB", "long_name": "two-dimensional nonlinear DPRS contact filter "
                                        "(ratio of averaged band spectra; longer bands: its "
                                        "small-roughness limit)"}),
        "dprs2d_linear_db": ("wavelength_band", _db(two_d_linear), {
            "units": "dB", "long_name": "small-roughness limit of the DPRS bed with the same "
                                        "lateral coherence"}),
        "dprs2d_level": ("wavelength_band", result.level, {
            "units": "1", "long_name": "DPRS grid (level) index per band; -1: small-roughness "
                                      "limit"}),
        "dprs2d_level_db": (("dprs_level", "wavelength_band"), _db(result.level_filter), {
            "units": "dB", "long_name": "DPRS filter of each grid (convergence in the grid)",
            **nan}),
        "dprs2d_running_db": (("dprs_level", "realisation", "wavelength_band"),
                              _db(result.running), {
            "units": "dB", "long_name": "DPRS filter after the first 1, 2, ... realisations "
                                        "(convergence in realisations)", **nan}),
        "dprs_linear_db": ("wavelength_band", _db(linear_pressure), {
            "units": "dB", "long_name": "linear (small-roughness) filter of the Hertz-pressure "
                                        f"weighted bed ({filt['lateral_correlation']})"}),
        "analytic_db": ("wavelength_band", _db(analytic), {
            "units": "dB", "long_name": "pressure-weighted analytic filter 3(sin q-q cos q)/q^3, "
                                        "band-averaged"}),
        "cnossos_db": ("wavelength_band", cnossos, {
            "units": "dB", "long_name": "CNOSSOS-EU contact filter A3, 920 mm wheel, 50 kN "
                                        "(published comparison curve, not this contact)",
            "missing_meaning": "band not in the published table"}),
    })
    coords.update({
        "dprs_level": ("dprs_level", np.arange(len(levels)), {"units": "1",
                                                               "long_name": "DPRS grid index"}),
        "dprs_spacing": ("dprs_level", [lv.spacing for lv in levels], {
            "units": "m", "long_name": "spring and roughness grid spacing"}),
        "dprs_length": ("dprs_level", [lv.length for lv in levels], {
            "units": "m", "long_name": "periodic roughness record length"}),
        "realisation": ("realisation", np.arange(1, int(d2["realisations"]) + 1), {
            "units": "1", "long_name": "number of realisations averaged"}),
    })
    timings.update(zip([f"dprs_2d_level{i}" for i in range(len(levels))], result.seconds,
                       strict=True))
    return xr.Dataset(data, coords=coords, attrs={
        "method": filt["method"], "lateral_correlation": filt["lateral_correlation"],
        "coherence_decay": float(d2["coherence_decay"]),
        "realisations": int(d2["realisations"]), "seed": int(d2["seed"]),
        "a": hertz.a, "b": hertz.b, "approach": hertz.approach,
        "peak_pressure": hertz.peak_pressure, "load": hertz.load,
        "dprs2d_newton_iterations": ",".join(map(str, result.iterations)),
        "dprs2d_contact_fraction": ",".join(f"{c:.6f}" for c in result.contact_fraction),
        "dprs2d_springs": ",".join(map(str, result.springs)),
    })
