"""Track: infinite Timoshenko rail on a continuous two-layer (pad–sleeper–ballast) support.

Vertical and lateral bending are solved separately (paper §3.1, Table 1, config ``track``);
the vertical/lateral cross mobility is the scaled geometric average Y_vl = c·√(Y_v Y_l)
(paper §3.1 after TWINS; c = ``track.cross_factor`` is a model assumption, docs/physics.md).
Time dependence e^{iωt}, waves w ∝ e^{−ikx}; all functions are vectorised over frequency.

Rail damping: ``track.rail_loss_factor`` η is a material loss factor, so it damps all of the
rail's strain energy, bending and shear alike: EI(1 + iη) and κGA(1 + iη) (E and G complex with
the same η). Damping EI alone would leave the shear strain energy lossless, which at a few kHz
carries a large part of the propagating wave's energy: with the default track the point
mobility differs by ≤ 0.06 dB up to 2 kHz, but the vertical decay rate at 4 kHz is 3.5 times
that of an EI-only loss (:func:`wave_decay_rate`; the EN 15461 decay rate
:func:`rollnoise.rail.decay_rate` tends to it above 2 kHz). Check: without support the waves at
ω are exactly those of the undamped beam at the complex frequency ω/√(1 + iη).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np

from rollnoise.config import ConfigError

if TYPE_CHECKING:  # xarray is imported where a dataset is built (the Snakefile imports the
    import xarray as xr  # config checks of this module)

DIRECTIONS = ("vertical", "lateral")
COMMON_KEYS = ("support_spacing", "sleeper_mass", "rail_mass_per_length", "rail_shear_stiffness",
               "rail_shear_coefficient", "rail_loss_factor", "pad_loss_factor", "cross_factor")
DIRECTION_KEYS = ("rail_bending_stiffness", "rail_rotational_inertia", "pad_stiffness",
                  "ballast_stiffness", "ballast_loss_factor")
POSITIVE_KEYS = ("support_spacing", "sleeper_mass", "rail_mass_per_length", "rail_shear_stiffness",
                 "rail_shear_coefficient", "rail_bending_stiffness", "rail_rotational_inertia",
                 "pad_stiffness", "ballast_stiffness")


def check_track(params: Mapping, source: str = "config") -> None:
    """Raise :class:`ConfigError` naming ``source`` and the key for a bad ``track`` value."""
    def need(mapping, key, where):
        if key not in mapping:
            raise ConfigError(f"{source}: {where}{key} is missing (see paper Table 1)")
        value = mapping[key]
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ConfigError(f"{source}: {where}{key} = {value!r} must be a number")
        if key in POSITIVE_KEYS and not value > 0:
            raise ConfigError(f"{source}: {where}{key} = {value} must be > 0 (a stiffness, "
                              "mass or length; give the physical, positive value)")
        if key.endswith("loss_factor") and not value >= 0:
            raise ConfigError(f"{source}: {where}{key} = {value} must be >= 0 (a negative loss "
                              "factor creates energy)")
        if key == "cross_factor" and not 0 <= value <= 1:
            raise ConfigError(f"{source}: {where}{key} = {value} must lie in [0, 1]")

    for key in COMMON_KEYS:
        need(params, key, "track.")
    for direction in DIRECTIONS:
        if not isinstance(params.get(direction), Mapping):
            raise ConfigError(f"{source}: track.{direction} is missing (a mapping of "
                              f"{', '.join(DIRECTION_KEYS)})")
        for key in DIRECTION_KEYS:
            need(params[direction], key, f"track.{direction}.")


def support_stiffness(omega, pad_stiffness, pad_loss_factor, ballast_stiffness,
                      ballast_loss_factor, sleeper_mass, support_spacing):
    """Two-layer support stiffness per rail length (N/m²), docs/physics.md "Track":

    s(ω) = s_p (s_b − m_s ω²)/(s_p + s_b − m_s ω²), s_p = k_p(1+iη_p)/d, s_b = k_b(1+iη_b)/d,
    m_s = M_s/d.
    """
    omega = np.asarray(omega, dtype=float)
    s_p = pad_stiffness * (1 + 1j * pad_loss_factor) / support_spacing
    s_b = ballast_stiffness * (1 + 1j * ballast_loss_factor) / support_spacing
    lower = s_b - sleeper_mass / support_spacing * omega**2
    return s_p * lower / (s_p + lower)


def timoshenko_wavenumbers(omega, bending_stiffness, shear_stiffness, mass_per_length,
                           rotational_inertia, support):
    """The two decaying wavenumbers k_j (Im k_j < 0) of k⁴ + c2 k² + c3 = 0 and c1.

    docs/physics.md "Track": c1 = κGA/EI − ρIω²/EI, c2 = (s − ρAω²)/κGA − ρIω²/EI,
    c3 = (s − ρAω²)(κGA − ρIω²)/(κGA EI). ``shear_stiffness`` is κGA, ``bending_stiffness``
    EI; both may be complex (the rail: κGA(1+iη), EI(1+iη), :func:`direction_parameters`).
    Returns ``k`` with shape (2, *omega.shape) and ``c1``.
    """
    omega2 = np.asarray(omega, dtype=float) ** 2
    ei, kga = bending_stiffness, shear_stiffness
    dynamic = support - mass_per_length * omega2
    c1 = (kga - rotational_inertia * omega2) / ei
    c2 = dynamic / kga - rotational_inertia * omega2 / ei
    c3 = dynamic * (kga - rotational_inertia * omega2) / (kga * ei)
    root = np.sqrt(c2 * c2 - 4 * c3 + 0j)
    # numerically stable quadratic: the larger root by addition, the other from the product
    root = np.where(np.real(np.conj(c2) * root) >= 0, root, -root)
    big = -(c2 + root) / 2
    small = np.divide(c3, big, out=np.zeros_like(big), where=big != 0)
    k = np.sqrt(np.stack([big, small]))
    k = np.where(k.imag > 0, -k, k)
    return k, c1


def timoshenko_wave_amplitudes(omega, bending_stiffness, shear_stiffness, mass_per_length,
                               rotational_inertia, support):
    """(k, a), each (2, *omega.shape): the decaying wavenumbers k_j and the residues a_j (m/N) of
    the receptance α(x) = Σ_j a_j e^{−i k_j |x|}, docs/physics.md "Track":

    a_j = (−i/(2κGA)) (k_j² + c1)/(k_j (k_j² − k_m²)), m ≠ j.
    """
    (k1, k2), c1 = timoshenko_wavenumbers(omega, bending_stiffness, shear_stiffness,
                                          mass_per_length, rotational_inertia, support)
    scale = -0.5j / shear_stiffness / (k1 * k1 - k2 * k2)
    return np.stack([k1, k2]), np.stack([scale * (k1 * k1 + c1) / k1,
                                         -scale * (k2 * k2 + c1) / k2])


def timoshenko_point_receptance(omega, bending_stiffness, shear_stiffness, mass_per_length,
                                rotational_inertia, support):
    """Driving-point receptance α(0) = Σ_j a_j (m/N) (:func:`timoshenko_wave_amplitudes`)."""
    return timoshenko_wave_amplitudes(omega, bending_stiffness, shear_stiffness,
                                      mass_per_length, rotational_inertia, support)[1].sum(axis=0)


def direction_parameters(params: Mapping, direction: str) -> dict:
    """Beam and support parameters of one direction from the ``track`` config slice."""
    local = params[direction]
    return {
        "bending_stiffness": local["rail_bending_stiffness"]
        * (1 + 1j * params["rail_loss_factor"]),
        "shear_stiffness": params["rail_shear_coefficient"] * params["rail_shear_stiffness"]
        * (1 + 1j * params["rail_loss_factor"]),
        "mass_per_length": params["rail_mass_per_length"],
        "rotational_inertia": local["rail_rotational_inertia"],
        "support": {
            "pad_stiffness": local["pad_stiffness"], "pad_loss_factor": params["pad_loss_factor"],
            "ballast_stiffness": local["ballast_stiffness"],
            "ballast_loss_factor": local["ballast_loss_factor"],
            "sleeper_mass": params["sleeper_mass"], "support_spacing": params["support_spacing"],
        },
    }


def direction_waves(frequency, params: Mapping, direction: str):
    """(k, a) of :func:`timoshenko_wave_amplitudes` for the rail in ``direction`` of the
    ``track`` config slice at ``frequency`` (Hz)."""
    omega = 2 * np.pi * np.atleast_1d(np.asarray(frequency, dtype=float))
    p = direction_parameters(params, direction)
    support = support_stiffness(omega, **p.pop("support"))
    return timoshenko_wave_amplitudes(omega, support=support, **p)


def wave_decay_rate(frequency, params: Mapping, direction: str) -> np.ndarray:
    """Decay rate (dB/m) of the least attenuated of the two waves in ``direction`` at
    ``frequency`` (Hz), 20 log10(e)·min_j |Im k_j|: the propagating wave's energy decay, the
    high-frequency limit of the EN 15461 decay rate (:func:`rollnoise.rail.decay_rate`)."""
    k, _ = direction_waves(frequency, params, direction)
    return 20 * np.log10(np.e) * np.abs(k.imag).min(axis=0)


def rail_point_mobility(frequency, params: Mapping, direction: str) -> np.ndarray:
    """Driving-point mobility iωα (m/(N s)) of the rail in ``direction`` at ``frequency`` (Hz)."""
    omega = 2 * np.pi * np.asarray(frequency, dtype=float)
    p = direction_parameters(params, direction)
    support = support_stiffness(omega, **p.pop("support"))
    return 1j * omega * timoshenko_point_receptance(omega, support=support, **p)


def cross_mobility(vertical, lateral, factor):
    """Scaled geometric average Y_vl = c·√Y_v·√Y_l (paper §3.1; model assumption for c).

    Each square root is principal; with Re Y ≥ 0 both lie within ±45°, so the product is the
    continuous branch of √(Y_v Y_l) with Re ≥ 0.
    """
    return factor * np.sqrt(vertical) * np.sqrt(lateral)


def rail_mobility(frequency, params: Mapping, source: str = "config") -> xr.Dataset:
    """Rail point mobilities (vertical, lateral, cross; complex, m/(N s)) versus frequency."""
    import xarray as xr

    check_track(params, source)
    frequency = np.asarray(frequency, dtype=float)
    vertical = rail_point_mobility(frequency, params, "vertical")
    lateral = rail_point_mobility(frequency, params, "lateral")
    cross = cross_mobility(vertical, lateral, params["cross_factor"])
    coords = {"frequency": ("frequency", frequency, {"units": "Hz", "long_name": "frequency"})}
    attrs = {"units": "m/(N s)"}
    return xr.Dataset({
        "vertical": ("frequency", vertical, {**attrs, "long_name": "vertical rail point mobility"}),
        "lateral": ("frequency", lateral, {**attrs, "long_name": "lateral rail point mobility"}),
        "cross": ("frequency", cross, {**attrs, "long_name":
                                       "vertical/lateral rail cross mobility c*sqrt(Yv*Yl)"}),
    }, coords=coords, attrs={"model": "Timoshenko beam on continuous pad-sleeper-ballast support",
                             "cross_factor": params["cross_factor"]})


TABLE1_ROWS = (
    # (label, key or (direction, key), unit, scale to the unit)
    ("Rail bending stiffness", "rail_bending_stiffness", "MN m^2", 1e-6),
    ("Rail mass per unit length", "rail_mass_per_length", "kg/m", 1.0),
    ("Rail shear stiffness", "rail_shear_stiffness", "MN", 1e-6),
    ("Rail shear coefficient", "rail_shear_coefficient", "-", 1.0),
    ("Rail rotational inertia", "rail_rotational_inertia", "kg m", 1.0),
    ("Rail damping loss factor", "rail_loss_factor", "-", 1.0),
    ("Rail pad stiffness", "pad_stiffness", "MN/m", 1e-6),
    ("Rail pad damping loss factor", "pad_loss_factor", "-", 1.0),
    ("Sleeper mass (half sleeper)", "sleeper_mass", "kg", 1.0),
    ("Ballast stiffness (half sleeper)", "ballast_stiffness", "MN/m", 1e-6),
    ("Ballast damping loss factor", "ballast_loss_factor", "-", 1.0),
    ("Support spacing", "support_spacing", "m", 1.0),
    ("Cross mobility factor (model assumption)", "cross_factor", "-", 1.0),
)


def track_parameter_table(params: Mapping):
    """Paper Table 1 regenerated from the ``track`` config: parameter, vertical, lateral, unit.

    A quantity common to both directions is given once, in the vertical column.
    """
    import pandas as pd

    rows = []
    for label, key, unit, scale in TABLE1_ROWS:
        if key in DIRECTION_KEYS:
            vertical = params["vertical"][key] * scale
            lateral = params["lateral"][key] * scale
        else:
            vertical, lateral = params[key] * scale, None
        rows.append({"parameter": label, "vertical": vertical, "lateral": lateral,
                     "unit": unit})
    return pd.DataFrame(rows)


def track_dataset(frequency, params: Mapping, contact_params: Mapping, material: Mapping,
                  plot_frequency=None, source: str = "config") -> xr.Dataset:
    """``track.nc``: rail and contact mobilities on the analysis grid and on a plot grid.

    Variables on ``frequency``: rail ``vertical``, ``lateral``, ``cross`` and contact
    ``contact_vertical``, ``contact_lateral`` (spring part); the scalar
    ``creep_damping_times_speed`` completes the lateral contact mobility at any speed
    (:func:`rollnoise.contact.contact_mobility_from_dataset`). Nothing depends on train speed.
    The same mobilities on ``frequency_plot`` (log-spaced) carry the suffix ``_plot``.
    """
    import xarray as xr

    from rollnoise import contact

    rail = rail_mobility(frequency, params, source)
    cont = contact.contact_mobilities(frequency, contact_params, material, source)
    ds = xr.merge([rail, cont], combine_attrs="drop_conflicts")
    if plot_frequency is not None:
        plot = xr.merge([rail_mobility(plot_frequency, params, source),
                         contact.contact_mobilities(plot_frequency, contact_params, material,
                                                    source)[
                             ["contact_vertical", "contact_lateral"]]])
        plot = plot.rename({"frequency": "frequency_plot"})
        for name in ("vertical", "lateral", "cross", "contact_vertical", "contact_lateral"):
            ds[f"{name}_plot"] = plot[name]
        ds["frequency_plot"].attrs = {"units": "Hz", "long_name": "frequency (log grid, plots)"}
    ds.attrs.update(rail.attrs)
    return ds


def rail_mobility_matrix(ds: xr.Dataset) -> np.ndarray:
    """2×2 rail mobility (frequency, 2, 2), order (vertical, lateral), of :func:`track_dataset`."""
    out = np.empty((ds.sizes["frequency"], 2, 2), dtype=complex)
    out[:, 0, 0] = ds["vertical"].values
    out[:, 1, 1] = ds["lateral"].values
    out[:, 0, 1] = out[:, 1, 0] = ds["cross"].values
    return out
