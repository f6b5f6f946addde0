"""Wheel/rail contact: Hertz ellipse and linearised contact mobilities.

Formulas: Hertz (Johnson, *Contact Mechanics*, 1985, §4.2), Mindlin's tangential stiffness and
Kalker's creep coefficients (Johnson §7; Thompson, *Railway Noise and Vibration*, 2009, §5.4).
The contact filter is in :mod:`rollnoise.contact_filter`. Axes: x along the rail (rolling,
semi-axis a), y lateral (semi-axis b). Time dependence e^{iωt}.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from rollnoise.config import ConfigError

if TYPE_CHECKING:  # xarray is imported where a dataset is built (the Snakefile imports the
    import xarray as xr  # config checks of this module)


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
        """Linearised normal contact stiffness k_H = 3P/(2δ) (N/m), the tangent of P ∝ δ^(3/2)."""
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


def contact_modulus(youngs_modulus: float, poisson_ratio: float) -> float:
    """E* = E/(2(1−ν²)) for two bodies of the same material (Johnson eq. 4.22)."""
    return youngs_modulus / (2.0 * (1.0 - poisson_ratio**2))


def carlson_rf(x: float, y: float, z: float) -> float:
    """Carlson's symmetric elliptic integral R_F(x, y, z) by duplication (Carlson 1995, eq. 2.2
    and the fifth-order series after eq. 2.4); x, y, z ≥ 0, at most one zero.
    K(m) = R_F(0, 1−m, 1)."""
    x, y, z = float(x), float(y), float(z)
    while True:
        mean = (x + y + z) / 3.0
        if max(abs(mean - x), abs(mean - y), abs(mean - z)) <= 1e-4 * mean:
            break                      # series truncation error ~ (1e-4)^6 below
        sx, sy, sz = np.sqrt(x), np.sqrt(y), np.sqrt(z)
        lam = sx * sy + sx * sz + sy * sz
        x, y, z = 0.25 * (x + lam), 0.25 * (y + lam), 0.25 * (z + lam)
    dx, dy = 1.0 - x / mean, 1.0 - y / mean
    dz = -(dx + dy)
    e2, e3 = dx * dy - dz * dz, dx * dy * dz
    return (1.0 - e2 / 10.0 + e3 / 14.0 + e2 * e2 / 24.0 - 3.0 * e2 * e3 / 44.0) / np.sqrt(mean)


def carlson_rd(x: float, y: float, z: float) -> float:
    """Carlson's elliptic integral of the second kind R_D(x, y, z) by duplication (Carlson 1995,
    eqs. 2.28-2.29 with the series of eq. 2.30); x, y ≥ 0 (at most one zero), z > 0."""
    x, y, z = float(x), float(y), float(z)
    total, scale = 0.0, 1.0
    while True:
        mean = (x + y + 3.0 * z) / 5.0
        if max(abs(mean - x), abs(mean - y), abs(mean - z)) <= 1e-4 * mean:
            break
        sx, sy, sz = np.sqrt(x), np.sqrt(y), np.sqrt(z)
        lam = sx * sy + sx * sz + sy * sz
        total += scale / (sz * (z + lam))
        scale *= 0.25
        x, y, z = 0.25 * (x + lam), 0.25 * (y + lam), 0.25 * (z + lam)
    dx, dy = (mean - x) / mean, (mean - y) / mean
    dz = -(dx + dy) / 3.0
    xy, zz = dx * dy, dz * dz
    e2, e3 = xy - 6.0 * zz, (3.0 * xy - 8.0 * zz) * dz
    e4, e5 = 3.0 * (xy - zz) * zz, xy * zz * dz
    series = (1.0 - 3.0 * e2 / 14.0 + e3 / 6.0 + 9.0 * e2 * e2 / 88.0 - 3.0 * e4 / 22.0
              - 9.0 * e2 * e3 / 52.0 + 3.0 * e5 / 26.0)
    return scale * series / (mean * np.sqrt(mean)) + 3.0 * total


def _elliptic_terms(m):
    """K(m), and D(m) = (K − E)/m = R_D(0, 1−m, 1)/3, stable as m → 0 (Carlson). Plain
    Python on scalars: the response jobs solve the Hertz contact and skip importing
    scipy.special/optimize (a third of a second each job)."""
    return carlson_rf(0.0, 1.0 - m, 1.0), carlson_rd(0.0, 1.0 - m, 1.0) / 3.0


def curvature_ratio(m):
    """B/A of the Hertz ellipse with eccentricity² m = 1 − (b/a)², a along the smaller curvature A:

    B/A = [(a/b)² E(e) − K(e)]/[K(e) − E(e)] = (K − D)/((1 − m) D) (Johnson eq. 4.39).
    """
    k, d = _elliptic_terms(m)
    return (k - d) / ((1.0 - m) * d)


def eccentricity_squared(ratio: float) -> float:
    """m = e² of the Hertz ellipse whose curvature ratio B/A (≥ 1) is ``ratio``: bisection on
    q = ln(a/b) ≥ 0, along which B/A grows monotonically from 1 to ∞, to the last bit."""
    low, high = 0.0, 1.0
    while curvature_ratio(-np.expm1(-2.0 * high)) < ratio:
        low, high = high, 2.0 * high
    for _ in range(200):
        mid = 0.5 * (low + high)
        if mid in (low, high):
            break
        if curvature_ratio(-np.expm1(-2.0 * mid)) < ratio:
            low = mid
        else:
            high = mid
    return float(-np.expm1(-(low + high)))


def hertz_ellipse(load: float, curvature_rolling: float, curvature_lateral: float,
                  modulus: float) -> HertzContact:
    """Exact Hertz ellipse for relative curvatures A (rolling), B (lateral) and modulus E*.

    Johnson §4.2: with a ≥ b along the smaller curvature, e² = m = 1 − (b/a)²,
    A = (p0/E*)(b/(e²a²))(K − E), δ = (p0/E*) b K, P = (2/3)π a b p0; hence
    a³ = 3P D(m)/(2π E* A_small) with D = (K − E)/m.
    """
    small, large = sorted((curvature_rolling, curvature_lateral))
    ratio = large / small
    m = 0.0 if ratio == 1.0 else eccentricity_squared(ratio)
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
    curvature (infinite for a conical tread).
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
    """Tangential spring k_t = 4G√(ab)/(2−ν) (N/m) (Mindlin 1949, full stick)."""
    return 4.0 * shear_modulus(material) * np.sqrt(hertz.a * hertz.b) / (
        2.0 - material["poisson_ratio"])


def creep_damping_times_speed(hertz: HertzContact, material: Mapping, c22: float) -> float:
    """c_y V = G a b C22 (N): the speed-independent part of Kalker's lateral creep damper."""
    return float(shear_modulus(material) * hertz.a * hertz.b * c22)


def creep_damping(hertz: HertzContact, material: Mapping, c22: float, speed):
    """Lateral creep damper c_y = G a b C22 / V (N s/m), Kalker; speed in m/s."""
    return creep_damping_times_speed(hertz, material, c22) / np.asarray(speed, dtype=float)


def contact_mobilities(frequency, params: Mapping, material: Mapping,
                       source: str = "config") -> xr.Dataset:
    """Contact stiffnesses and mobilities as a Dataset.

    The lateral contact mobility at speed V is ``contact_lateral(frequency) + V/(c_y V)``
    (spring iω/k_t in series with the creep damper 1/c_y, :func:`creep_mobility`). The dataset
    stores the speed-independent product c_y V = G a b C22 (``creep_damping_times_speed``), so it
    does not depend on the study's speeds: adding a speed changes nothing upstream of that speed's
    response. :func:`contact_mobility_from_dataset` assembles the 2×2 matrix at a speed.
    """
    import xarray as xr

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
    """Lateral creep damper mobility 1/c_y = V/(G a b C22) (m/(N s)) at train speed V (Kalker),
    from ``creep_damping_times_speed`` of :func:`contact_mobilities`."""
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
