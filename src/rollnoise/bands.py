"""One-third-octave bands (IEC 61260-1, base 10), A-weighting (IEC 61672-1) and the
energy-conserving integration of a narrowband spectral density into bands.

Band index ``x`` (integer) has the exact mid-band value ``10**(x/10)`` times a reference
(1000 Hz for frequency bands, 1 m for wavelength bands), edges ``G**(±1/6)`` times the centre
with ``G = 10**(3/10)`` (IEC 61260-1, IEC 61672-1). Nominal labels follow the R10
series (1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8) times a power of ten.
"""

from __future__ import annotations

import numpy as np

OCTAVE_RATIO = 10.0 ** (3.0 / 10.0)
NOMINAL_MANTISSAS = np.array([1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0])

# IEC 61672-1 A-weighting pole frequencies (Hz) and normalisation (dB)
A_F1, A_F2, A_F3, A_F4 = 20.598997, 107.65265, 737.86223, 12194.217
A_1000 = -2.0


def band_index(value, reference: float = 1000.0):
    """Band index x of the one-third-octave band whose exact centre is nearest ``value``."""
    return np.rint(10.0 * np.log10(np.asarray(value, dtype=float) / reference)).astype(int)


def exact_centres(index, reference: float = 1000.0):
    """Exact mid-band values f_m = reference * G^(x/3) (IEC 61260-1 base 10)."""
    return reference * OCTAVE_RATIO ** (np.asarray(index, dtype=float) / 3.0)


def band_edges(index, reference: float = 1000.0):
    """Lower and upper band edges f_m G^(-1/6), f_m G^(+1/6)."""
    centre = exact_centres(index, reference)
    return centre * OCTAVE_RATIO ** (-1.0 / 6.0), centre * OCTAVE_RATIO ** (1.0 / 6.0)


def nominal_labels(index, reference: float = 1000.0):
    """Nominal (R10) mid-band labels, e.g. 31.5 Hz, 315 Hz, 0.315 cm."""
    index = np.asarray(index, dtype=int)
    offset = np.rint(np.log10(reference)).astype(int) * 10
    x = index + offset
    decade, position = np.divmod(x, 10)
    return np.round(NOMINAL_MANTISSAS[position] * 10.0 ** decade.astype(float), 12)


def third_octave_bands(low_nominal: float = 10.0, high_nominal: float = 10000.0,
                       reference: float = 1000.0) -> dict:
    """The bands from ``low_nominal`` to ``high_nominal`` (inclusive), ascending.

    Returns a dict of arrays: ``index``, ``nominal``, ``centre`` (exact), ``lower``, ``upper``.
    """
    lo, hi = band_index([low_nominal, high_nominal], reference)
    index = np.arange(min(lo, hi), max(lo, hi) + 1)
    lower, upper = band_edges(index, reference)
    return {"index": index, "nominal": nominal_labels(index, reference),
            "centre": exact_centres(index, reference), "lower": lower, "upper": upper}


def a_weighting(frequency):
    """IEC 61672-1 A-weighting A(f) in dB (IEC 61260-1, IEC 61672-1)."""
    f2 = np.asarray(frequency, dtype=float) ** 2
    gain = (A_F4**2 * f2**2) / ((f2 + A_F1**2) * np.sqrt(f2 + A_F2**2)
                                * np.sqrt(f2 + A_F3**2) * (f2 + A_F4**2))
    return 20.0 * np.log10(gain) - A_1000


def frequency_grid(min_hz: float, max_hz: float, step_hz: float) -> np.ndarray:
    """Uniform analysis grid min_hz, min_hz + step_hz, ..., max_hz (config ``frequency``)."""
    count = int(np.rint((max_hz - min_hz) / step_hz)) + 1
    return min_hz + step_hz * np.arange(count)


def _uniform_step(frequency: np.ndarray) -> float:
    frequency = np.asarray(frequency, dtype=float)
    if frequency.ndim != 1 or frequency.size < 2:
        raise ValueError("band integration needs a 1-D frequency grid of at least two points")
    step = (frequency[-1] - frequency[0]) / (frequency.size - 1)
    if step <= 0 or np.max(np.abs(np.diff(frequency) - step)) > 1e-6 * step:
        raise ValueError("band integration needs a uniform, increasing frequency grid")
    return step


def band_weights(frequency, lower, upper):
    """Sparse matrix W (band, bin): W[b, i] = length of bin i inside band b (Hz).

    Bin i of a uniform grid with step Δf is [f_i − Δf/2, f_i + Δf/2]; the density is taken as
    constant over a bin, and a bin straddling a band edge is split by its overlap. Hence
    ``W @ density`` is the exact integral of the piecewise-constant density over each band,
    and the sum over contiguous bands equals the narrowband integral over their union.
    The grid may be one chunk of a longer grid: the weights of chunks add up.
    """
    frequency = np.asarray(frequency, dtype=float)
    step = _uniform_step(frequency)
    lower, upper = np.atleast_1d(lower).astype(float), np.atleast_1d(upper).astype(float)
    first = frequency[0] - step / 2
    # bins overlapping band b: i from floor((lo-first)/step) to ceil((hi-first)/step)-1
    i_lo = np.clip(np.floor((lower - first) / step).astype(int), 0, frequency.size)
    i_hi = np.clip(np.ceil((upper - first) / step).astype(int), 0, frequency.size)
    counts = np.maximum(i_hi - i_lo, 0)
    rows = np.repeat(np.arange(lower.size), counts)
    cols = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts) \
        + np.repeat(i_lo, counts)
    bin_lo = first + step * cols
    overlap = (np.minimum(bin_lo + step, upper[rows]) - np.maximum(bin_lo, lower[rows]))
    keep = overlap > 0
    import scipy.sparse as sp  # deferred: the adaptive response jobs do not need scipy

    return sp.csr_matrix((overlap[keep], (rows[keep], cols[keep])),
                         shape=(lower.size, frequency.size))


def integrate_bands(density, frequency, lower, upper, axis: int = -1) -> np.ndarray:
    """Integrate a spectral density (per Hz) on a uniform grid over bands [lower, upper].

    Energy-conserving (see :func:`band_weights`); ``axis`` is the frequency axis of
    ``density``. Returns an array with that axis replaced by the band axis.
    """
    weights = band_weights(frequency, lower, upper)
    density = np.moveaxis(np.asarray(density), axis, -1)
    shape = density.shape
    flat = density.reshape(-1, shape[-1])
    out = (weights @ flat.T).T
    return np.moveaxis(out.reshape(*shape[:-1], weights.shape[0]), -1, axis)


def wavelength_band_coords(wl) -> dict:
    """Coordinates (nominal, centre, lower, upper) of a wavelength-band table on dim
    ``wavelength_band``, with units and long names (shared by roughness and contact filter)."""
    names = {"nominal": ("wavelength_band", "nominal one-third-octave wavelength"),
             "centre": ("wavelength_centre", "exact band-centre wavelength"),
             "lower": ("wavelength_lower", "lower band-edge wavelength"),
             "upper": ("wavelength_upper", "upper band-edge wavelength")}
    return {name: ("wavelength_band", wl[key], {"units": "m", "long_name": long_name})
            for key, (name, long_name) in names.items()}
