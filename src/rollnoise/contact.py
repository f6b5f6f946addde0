"""Wheel/rail contact: Hertz ellipse, linearised contact mobilities, and the contact filter.

Formulas are those of PHYSICS.md "Contact" (Johnson, *Contact Mechanics*, §4.2; Mindlin;
Kalker; Remington & Webb 1996). Axes: x along the rail (rolling, semi-axis a), y lateral
(semi-axis b). Time dependence e^{iωt}.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import xarray as xr

from rollnoise import bands
from rollnoise.config import ConfigError

CORRELATIONS = ("fully_correlated", "isotropic")


@dataclass(frozen=True)
class HertzContact:
    """Hertz contact ellipse: semi-axes a (rolling), b (lateral), approach δ, peak pressure p0."""

    a: float
    b: float
    approach: float
    peak_pressure: float
    load: float

    @property
    def stiffness(self) -> float:
        """Linearised normal contact stiffness k_H = 3P/(2δ) (N/m), PHYSICS.md "Contact"."""
        return 1.5 * self.load / self.approach


def check_contact(params: Mapping, source: str = "config") -> None:
    """Raise :class:`ConfigError` naming ``source`` and key for a bad ``contact`` value."""
    for key in ("load", "wheel_rolling_radius", "rail_head_radius", "wheel_transverse_radius",
                "creep_coefficient_c22"):
        value = params.get(key)
        if isinstance(value, bool) or not isinstance(value, int | float) or not value > 0:
            raise ConfigError(f"{source}: contact.{key} = {value!r} must be a positive number"
                              " (radii may be .inf for a flat surface)")
    if np.isinf(params["wheel_rolling_radius"]) and np.isinf(params["rail_head_radius"]) \
            and np.isinf(params["wheel_transverse_radius"]):
        raise ConfigError(f"{source}: contact: all radii infinite; no Hertz contact exists")
    filt = params.get("filter", {})
    if filt.get("lateral_correlation") not in CORRELATIONS:
        raise ConfigError(f"{source}: contact.filter.lateral_correlation = "
                          f"{filt.get('lateral_correlation')!r}; use one of {CORRELATIONS}")
    if filt["lateral_correlation"] == "isotropic":
        length = filt.get("correlation_length")
        if not isinstance(length, int | float) or not length > 0:
            raise ConfigError(f"{source}: contact.filter.correlation_length = {length!r} must be "
                              "a positive length (m) when lateral_correlation is isotropic")


def contact_modulus(youngs_modulus: float, poisson_ratio: float) -> float:
    """E* = E/(2(1−ν²)) for two bodies of the same material (Johnson eq. 4.22)."""
    return youngs_modulus / (2.0 * (1.0 - poisson_ratio**2))


def _elliptic_terms(m):
    """K(m), and D(m) = (K − E)/m = R_D(0, 1−m, 1)/3, stable as m → 0 (Carlson)."""
    import scipy.special    # deferred, as scipy.optimize below (import cost in response jobs)

    return scipy.special.ellipk(m), scipy.special.elliprd(0.0, 1.0 - m, 1.0) / 3.0


def curvature_ratio(m):
    """B/A of the Hertz ellipse with eccentricity² m = 1 − (b/a)², a along the smaller curvature A:

    B/A = [(a/b)² E(e) − K(e)]/[K(e) − E(e)] = (K − D)/((1 − m) D) (Johnson eq. 4.39).
    """
    k, d = _elliptic_terms(m)
    return (k - d) / ((1.0 - m) * d)


def hertz_ellipse(load: float, curvature_rolling: float, curvature_lateral: float,
                  modulus: float) -> HertzContact:
    """Exact Hertz ellipse for relative curvatures A (rolling), B (lateral) and modulus E*.

    Johnson §4.2: with a ≥ b along the smaller curvature, e² = m = 1 − (b/a)²,
    A = (p0/E*)(b/(e²a²))(K − E), δ = (p0/E*) b K, P = (2/3)π a b p0; hence
    a³ = 3P D(m)/(2π E* A_small) with D = (K − E)/m.
    """
    import scipy.optimize   # deferred: the response jobs import this module but not Hertz

    small, large = sorted((curvature_rolling, curvature_lateral))
    ratio = large / small
    if ratio == 1.0:
        m = 0.0
    else:
        # B/A grows monotonically from 1 (m = 0) to ∞ (m → 1)
        upper = 1.0 - 1e-16
        m = scipy.optimize.brentq(lambda mm: curvature_ratio(mm) - ratio, 0.0, upper,
                                  xtol=1e-300, rtol=1e-15, maxiter=500)
    k, d = _elliptic_terms(m)
    major = (3.0 * load * d / (2.0 * np.pi * modulus * small)) ** (1.0 / 3.0)
    minor = major * np.sqrt(1.0 - m)
    p0 = 3.0 * load / (2.0 * np.pi * major * minor)
    approach = p0 * minor * k / modulus
    a, b = (major, minor) if curvature_rolling <= curvature_lateral else (minor, major)
    return HertzContact(a=a, b=b, approach=approach, peak_pressure=p0, load=load)


def wheel_rail_hertz(params: Mapping, material: Mapping) -> HertzContact:
    """Hertz contact of config ``contact`` and ``material``: A = 1/(2R_w), B = ½(1/R_r + 1/R_wt).

    The rail is straight along x; the wheel tread's transverse radius adds to the lateral
    curvature (infinite for a conical tread), PHYSICS.md "Contact".
    """
    curvature_rolling = 0.5 / params["wheel_rolling_radius"]
    curvature_lateral = 0.5 * (1.0 / params["rail_head_radius"]
                               + 1.0 / params["wheel_transverse_radius"])
    modulus = contact_modulus(material["youngs_modulus"], material["poisson_ratio"])
    return hertz_ellipse(params["load"], curvature_rolling, curvature_lateral, modulus)


def shear_modulus(material: Mapping) -> float:
    """G = E/(2(1+ν))."""
    return material["youngs_modulus"] / (2.0 * (1.0 + material["poisson_ratio"]))


def lateral_contact_stiffness(hertz: HertzContact, material: Mapping) -> float:
    """Tangential (Mindlin, full stick) spring k_t = 4G√(ab)/(2−ν) (N/m), PHYSICS.md."""
    return 4.0 * shear_modulus(material) * np.sqrt(hertz.a * hertz.b) / (
        2.0 - material["poisson_ratio"])


def creep_damping_times_speed(hertz: HertzContact, material: Mapping, c22: float) -> float:
    """c_y V = G a b C22 (N): the speed-independent part of Kalker's lateral creep damper."""
    return float(shear_modulus(material) * hertz.a * hertz.b * c22)


def creep_damping(hertz: HertzContact, material: Mapping, c22: float, speed):
    """Lateral creep damper c_y = G a b C22 / V (N s/m), Kalker (PHYSICS.md); speed in m/s."""
    return creep_damping_times_speed(hertz, material, c22) / np.asarray(speed, dtype=float)


# --------------------------------------------------------------------------- contact filter

def analytic_filter(wavenumber, a: float):
    """|H(q)|² of the pressure-weighted average, H = 3(sin q − q cos q)/q³, q = k a (PHYSICS.md).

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
    linearised Hertz stiffness k_H (PHYSICS.md "Contact filter"). The patch [−a, a]×[−b, b]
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
        raise ValueError(f"lateral correlation {correlation!r}: use one of {CORRELATIONS}")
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


def contact_filter(params: Mapping, material: Mapping, wavelength_range: Mapping,
                   source: str = "config") -> xr.Dataset:
    """DPRS and analytic contact filters |H|² per wavelength band (dB), as a Dataset.

    ``wavelength_range`` holds ``wavelength_min_m`` and ``wavelength_max_m`` (nominal band
    centres, config ``roughness``), so filter and roughness share their bands.
    """
    check_contact(params, source)
    hertz = wheel_rail_hertz(params, material)
    filt = params["filter"]
    wl = bands.third_octave_bands(wavelength_range["wavelength_min_m"],
                                  wavelength_range["wavelength_max_m"], reference=1.0)
    samples = filt.get("band_samples", 64)

    def dprs(k):
        return dprs_filter(k, hertz, filt["grid"], filt["lateral_correlation"],
                           filt.get("correlation_length"))

    dprs_band = band_filter(dprs, wl["lower"], wl["upper"], samples)
    analytic_band = band_filter(lambda k: analytic_filter(k, hertz.a), wl["lower"], wl["upper"],
                                samples)
    chosen = dprs_band if filt["method"] == "dprs" else analytic_band
    coords = bands.wavelength_band_coords(wl)

    def db(values):
        return 10 * np.log10(np.maximum(values, 1e-300))

    return xr.Dataset({
        "filter_db": ("wavelength_band", db(chosen), {
            "units": "dB", "long_name": f"contact filter 10 log10 |H|^2 ({filt['method']})"}),
        "dprs_db": ("wavelength_band", db(dprs_band), {
            "units": "dB", "long_name": "DPRS contact filter, band-averaged "
                                        f"({filt['lateral_correlation']})"}),
        "analytic_db": ("wavelength_band", db(analytic_band), {
            "units": "dB", "long_name": "pressure-weighted analytic filter 3(sin q-q cos q)/q^3, "
                                        "band-averaged"}),
    }, coords=coords, attrs={
        "method": filt["method"], "lateral_correlation": filt["lateral_correlation"],
        "a": hertz.a, "b": hertz.b, "approach": hertz.approach,
        "peak_pressure": hertz.peak_pressure, "load": hertz.load,
    })


def contact_mobilities(frequency, params: Mapping, material: Mapping,
                       source: str = "config") -> xr.Dataset:
    """Contact stiffnesses and mobilities (PHYSICS.md "Contact") as a Dataset.

    The lateral contact mobility at speed V is ``contact_lateral(frequency) + V/(c_y V)``
    (spring iω/k_t in series with the creep damper 1/c_y, :func:`creep_mobility`). The dataset
    stores the speed-independent product c_y V = G a b C22 (``creep_damping_times_speed``), so it
    does not depend on the study's speeds: adding a speed changes nothing upstream of that speed's
    response. :func:`contact_mobility_from_dataset` assembles the 2×2 matrix at a speed.
    """
    check_contact(params, source)
    hertz = wheel_rail_hertz(params, material)
    k_v = hertz.stiffness
    k_t = lateral_contact_stiffness(hertz, material)
    c_y_speed = creep_damping_times_speed(hertz, material, params["creep_coefficient_c22"])
    omega = 2 * np.pi * np.asarray(frequency, dtype=float)
    mob = "m/(N s)"
    return xr.Dataset({
        "contact_vertical": ("frequency", 1j * omega / k_v, {
            "units": mob, "long_name": "vertical contact mobility i omega/k_H"}),
        "contact_lateral": ("frequency", 1j * omega / k_t, {
            "units": mob, "long_name": "lateral contact spring mobility i omega/k_t "
                                       "(add the creep mobility V/(c_y V) for the total)"}),
        "creep_damping_times_speed": ((), c_y_speed, {
            "units": "N", "long_name": "lateral creep damping coefficient times train speed, "
                                       "c_y V = G a b C22 (creep mobility 1/c_y = V/(c_y V))"}),
        "contact_stiffness_vertical": ((), k_v, {"units": "N/m",
                                                 "long_name": "linearised Hertz stiffness"}),
        "contact_stiffness_lateral": ((), k_t, {"units": "N/m",
                                                "long_name": "tangential contact stiffness"}),
        "semi_axis_rolling": ((), hertz.a, {"units": "m", "long_name": "Hertz semi-axis a"}),
        "semi_axis_lateral": ((), hertz.b, {"units": "m", "long_name": "Hertz semi-axis b"}),
        "approach": ((), hertz.approach, {"units": "m", "long_name": "Hertz approach"}),
        "peak_pressure": ((), hertz.peak_pressure, {"units": "Pa",
                                                    "long_name": "Hertz peak pressure"}),
    }, coords={
        "frequency": ("frequency", np.asarray(frequency, dtype=float),
                      {"units": "Hz", "long_name": "frequency"}),
    })


def creep_mobility(ds: xr.Dataset, speed_kmh: float) -> float:
    """Lateral creep damper mobility 1/c_y = V/(G a b C22) (m/(N s)) at train speed V (PHYSICS.md
    "Contact"), from ``creep_damping_times_speed`` of :func:`contact_mobilities`."""
    if not speed_kmh > 0:
        raise ValueError(f"creep mobility: train speed must be > 0 km/h, got {speed_kmh}")
    return float(speed_kmh) / 3.6 / float(ds["creep_damping_times_speed"])


def contact_mobility_from_dataset(ds: xr.Dataset, speed_kmh: float) -> np.ndarray:
    """2×2 contact mobility (frequency, 2, 2) at one speed from :func:`contact_mobilities`."""
    creep = creep_mobility(ds, speed_kmh)
    out = np.zeros((ds.sizes["frequency"], 2, 2), dtype=complex)
    out[:, 0, 0] = ds["contact_vertical"].values
    out[:, 1, 1] = ds["contact_lateral"].values + creep
    return out


# Published comparison curve (CNOSSOS-EU Annex A3 contact filter, 920 mm wheel, 50 kN),
# band-averaged, PHYSICS.md "Contact filter": wavelength (m) -> dB
CNOSSOS_A3_FILTER = {
    0.08: -0.3, 0.063: -0.6, 0.05: -1.1, 0.04: -1.3, 0.0315: -3.5, 0.025: -5.3, 0.02: -8.0,
    0.016: -12.0, 0.0125: -16.8, 0.01: -17.7, 0.008: -18.0, 0.0063: -21.5, 0.005: -21.8,
    0.004: -22.8, 0.00315: -24.0, 0.0025: -24.5, 0.002: -25.0, 0.0016: -27.3,
}
