"""Two-dimensional, nonlinear DPRS contact filter (Remington & Webb 1996).

The distributed point-reacting spring (DPRS) model of Remington & Webb (J. Sound Vib. 193
(1996) 83–102; also Thompson, *Railway Noise and Vibration*, 2009, §5.3, and Ford &
Thompson, J. Sound Vib. 293 (2006) 807–818) replaces the elastic half-spaces by a bed of
independent (Winkler) springs of equal stiffness per unit area between the wheel and rail
surfaces. The wheel rolls at constant load over a two-dimensional roughness r(x, y); at each
wheel position the springs whose surfaces overlap are compressed, the others have separated.
The wheel's vertical displacement, measured from its smooth-surface position, is the
*equivalent roughness* of the contact; the contact filter per wavelength band is the ratio of
the band spectra of the equivalent roughness and of the roughness on the centre line y = 0,
averaged over synthetic realisations of the roughness.

Axes: x along the rail (rolling, Hertz semi-axis a), y lateral (semi-axis b), heights upward.
Springs sit on a square grid of pitch ``spacing`` (m) that also samples the roughness, so the
wheel advances one grid step per position and the roughness record is periodic (FFT synthesis):
the band spectra are exact discrete Fourier sums without window.

Everything here is vectorised over wheel positions (chunks of positions × springs) with memory
bounded by ``chunk_elements``.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from rollnoise.workers import fork_map

# scipy.ndimage is imported by the functions that use it: the Snakefile loads this module with
# the contact filter's config checks, before any job

# ------------------------------------------------------------------------------ spring bed


def winkler_radii(a: float, b: float, approach: float) -> tuple[float, float]:
    """Radii R_x', R_y' of the DPRS undeformed gap h = x²/(2R_x') + y²/(2R_y') (m).

    An independent-spring bed pressed to the Hertz approach δ touches where h < δ; with
    R_x' = a²/(2δ) and R_y' = b²/(2δ) that region is exactly the Hertz ellipse (x/a)² + (y/b)² < 1.
    For a sphere on a plane (a² = Rδ, Hertz) this is R' = R/2: the radii are halved, as in
    Remington & Webb's DPRS and Ford & Thompson (2006).
    """
    return a * a / (2.0 * approach), b * b / (2.0 * approach)


def undeformed_gap(x, y, a: float, b: float, approach: float):
    """Undeformed gap h(x, y) = x²/(2R_x') + y²/(2R_y') = δ((x/a)² + (y/b)²) (m)."""
    rx, ry = winkler_radii(a, b, approach)
    return np.asarray(x) ** 2 / (2.0 * rx) + np.asarray(y) ** 2 / (2.0 * ry)


@dataclass(frozen=True)
class WinklerBed:
    """DPRS bed on a square grid: spring offsets ``ix``, ``iy`` (grid steps from the contact
    centre), undeformed gap ``gap`` (m), one stiffness ``stiffness`` per spring (N/m), the
    calibration ``approach`` δ (m) and ``load`` P (N)."""

    ix: np.ndarray
    iy: np.ndarray
    gap: np.ndarray
    spacing: float
    stiffness: float
    approach: float
    load: float

    @property
    def nominal(self) -> np.ndarray:
        """Springs in contact under the smooth surfaces at load P (h < δ)."""
        return self.gap < self.approach

    @property
    def x(self) -> np.ndarray:
        return self.ix * self.spacing

    @property
    def y(self) -> np.ndarray:
        return self.iy * self.spacing


def winkler_bed(a: float, b: float, approach: float, load: float, spacing: float,
                margin: float = 0.0) -> WinklerBed:
    """DPRS bed calibrated to the Hertz contact (semi-axes a, b, approach δ, load P).

    Springs on the grid (i, j)·``spacing`` where the gap h ≤ δ + ``margin`` (springs farther out
    can never touch for roughness height ranges below ``margin``). Equal stiffness per spring
    k = P / Σ_{h<δ} (δ − h): the smooth bed at approach δ carries exactly P and touches exactly
    the Hertz ellipse (:func:`winkler_radii`). Its pressure is parabolic, p ∝ 1 − (x/a)² − (y/b)²,
    and its tangent stiffness k·N_contact = 2P/δ (Hertz: 3P/(2δ)).
    """
    reach = np.sqrt(1.0 + margin / approach)
    nx, ny = int(np.floor(a * reach / spacing)), int(np.floor(b * reach / spacing))
    ix, iy = np.meshgrid(np.arange(-nx, nx + 1), np.arange(-ny, ny + 1), indexing="ij")
    gap = undeformed_gap(ix * spacing, iy * spacing, a, b, approach)
    keep = gap <= approach + margin
    ix, iy, gap = ix[keep], iy[keep], gap[keep]
    compression = np.clip(approach - gap, 0.0, None).sum()
    if not compression > 0:
        raise ValueError(f"DPRS spring spacing {spacing} m puts no spring inside the contact "
                         f"ellipse (a = {a} m, b = {b} m); use a finer spacing")
    return WinklerBed(ix=ix, iy=iy, gap=gap, spacing=spacing, stiffness=load / compression,
                      approach=approach, load=load)


# ------------------------------------------------------------------- roughness synthesis


def exponential_coherence(wavenumber, separation, decay: float):
    """Lateral coherence γ(k_x, Δy) = exp(−α |k_x| |Δy|) of the roughness component k_x
    between lines Δy apart: correlation lost over a lateral distance of 1/(α k_x), a fixed
    fraction of the wavelength (Remington 1987; Remington & Webb 1996; Thompson 2009 §5.3).
    α = 0 is roughness fully correlated across the width."""
    return np.exp(-decay * np.abs(np.asarray(wavenumber)) * np.abs(np.asarray(separation)))


def band_density(wavenumber, k_lower, k_upper, mean_square):
    """One-sided roughness density S(k) (m² per rad/m) with each band's mean square spread
    uniformly in wavenumber over the band (0 outside every band)."""
    k = np.asarray(wavenumber, dtype=float)
    k_lower, k_upper = np.asarray(k_lower, float), np.asarray(k_upper, float)
    order = np.argsort(k_lower)
    lo, hi = k_lower[order], k_upper[order]
    density = np.asarray(mean_square, float)[order] / (hi - lo)
    band = np.clip(np.searchsorted(lo, k, side="right") - 1, 0, None)
    inside = (k >= lo[band]) & (k < hi[band])
    return np.where(inside, density[band], 0.0)


def synthesise_roughness(rng: np.random.Generator, points: int, spacing: float, lines,
                         density: Callable, decay: float) -> np.ndarray:
    """One periodic realisation r(x_n, y_j) (points, lines) of Gaussian 2-D roughness (m).

    Along x (period L = points·spacing): Fourier components k_m = 2πm/L, m = 1 … points/2 − 1,
    complex Gaussian amplitudes with E|A_m|² = S(k_m) Δk / 2, so every line has the one-sided
    spectrum S (``density(k)``). Across y (``lines``: increasing lateral positions, m): an AR(1)
    recursion A(y_{j+1}) = ρ A(y_j) + √(1 − ρ²) ε with ρ = γ(k_m, y_{j+1} − y_j)
    (:func:`exponential_coherence`) gives exactly the correlation γ(k_m, |y − y'|) between any
    two lines.
    """
    lines = np.asarray(lines, dtype=float)
    m = np.arange(1, points // 2)
    k = 2.0 * np.pi * m / (points * spacing)
    sigma = np.sqrt(0.5 * density(k) * (2.0 * np.pi / (points * spacing)))

    def noise():
        return (rng.standard_normal(m.size) + 1j * rng.standard_normal(m.size)) / np.sqrt(2)

    # one coherence per distinct line step (the lines are usually equally spaced)
    steps, step_of = np.unique(np.diff(lines), return_inverse=True)
    rho = exponential_coherence(k[None, :], steps[:, None], decay)
    innovation = np.sqrt(1.0 - rho * rho) * sigma
    spectrum = np.zeros((lines.size, points // 2 + 1), dtype=complex)
    amplitude = sigma * noise()
    spectrum[0, 1:m.size + 1] = amplitude
    for j in range(1, lines.size):
        step = step_of[j - 1]
        amplitude = rho[step] * amplitude + innovation[step] * noise()
        spectrum[j, 1:m.size + 1] = amplitude
    # irfft: x_n = (1/N) Σ C_m e^{2πimn/N} (Hermitian) -> C_m = N A_m gives 2 Re(A_m e^{ik_m x})
    return np.fft.irfft(points * spectrum, n=points, axis=1).T


# ------------------------------------------------------------------------- rolling solve


@dataclass(frozen=True)
class RollingResult:
    """Equivalent roughness per wheel position (m) and solver diagnostics."""

    equivalent: np.ndarray
    iterations: int
    contact_fraction: float     # mean share of the nominal springs (h < δ) in contact


def height_range(field: np.ndarray, bed: WinklerBed, line_offset: int) -> float:
    """Largest range max r − min r of the roughness under the bed at any wheel position (m),
    over the bed's bounding rectangle (a superset of its springs, so never too small)."""
    from scipy.ndimage import maximum_filter1d, minimum_filter1d

    nx, ny = int(np.abs(bed.ix).max()), int(np.abs(bed.iy).max())
    rows = field[:, line_offset - ny:line_offset + ny + 1]
    top = maximum_filter1d(rows.max(axis=1), 2 * nx + 1, mode="wrap")
    bottom = minimum_filter1d(rows.min(axis=1), 2 * nx + 1, mode="wrap")
    return float(np.max(top - bottom))


def sure_contact(bed: WinklerBed, spread: float) -> np.ndarray:
    """Springs in contact at every wheel position and at every Newton iterate (mask).

    The solution w* of k Σ max(c_s − w, 0) = P lies below max r − δ (the bed lifted rigidly to
    the highest roughness under it carries P at exactly that position, and F(w) only grows
    when the roughness is lowered), and Newton's iterates climb to it from below. A spring with
    h_s < δ − ``spread`` (the range max r − min r under the bed, :func:`height_range`) therefore
    stays compressed, c_s − w ≥ min r − h_s − (max r − δ) > 0, and enters F only linearly.
    The margin of 1e-9 δ keeps the round-off of the iterates away from the threshold.
    """
    return bed.gap < bed.approach - spread - 1e-9 * bed.approach


def rolling_equivalent_roughness(field: np.ndarray, bed: WinklerBed, line_offset: int,
                                 chunk_elements: int = 250_000, tolerance: float = 1e-11,
                                 max_iterations: int = 60) -> RollingResult:
    """Equivalent roughness r_eq(x_n) = w(x_n) + δ of the bed rolled over ``field`` at load P.

    ``field`` (points, lines) is the periodic roughness on the bed's grid; lateral line
    ``line_offset`` is y = 0. With the wheel centre over x_n, spring s at (x_s, y_s) is
    compressed by c_s − w, c_s = r(x_n + x_s, y_s) − h_s, when positive (else it has separated),
    w being the wheel's vertical position; w solves the constant-load condition
    F(w) = k Σ_s max(c_s − w, 0) = P. F is convex, piecewise linear and decreasing in w, so
    Newton's method, w ← w + (F(w) − P)/(k N_contact(w)), started from the linear estimate
    w = mean_{h<δ}(r) − δ, converges monotonically and ends exactly once the set of springs in
    contact stops changing. Smooth surfaces give w = −δ, so r_eq = w + δ, and a uniform lift r
    gives r_eq = r. The bed must hold every spring that can touch (:func:`contact_margin`,
    checked by the caller).

    Most springs never separate (:func:`sure_contact`): their share of F, Σ (c_s − w), is the
    chord sum of r over them (:func:`chord_sum`) minus their gaps and their count times w, so
    only the rim of the contact is gathered per position and iterated on, in chunks of
    positions × rim springs of ``chunk_elements`` that stay in the processor's cache.
    """
    points, lines = field.shape
    iy = bed.iy + line_offset
    if iy.min() < 0 or iy.max() >= lines:
        raise ValueError("roughness field is narrower than the spring bed")
    nominal = bed.nominal
    n_nominal = np.count_nonzero(nominal)
    target = bed.load / bed.stiffness             # Σ max(c − w, 0) at equilibrium (m)
    sure = sure_contact(bed, height_range(field, bed, line_offset))
    n_sure = np.count_nonzero(sure)
    sure_part = (chord_sum(field, bed.ix[sure], bed.iy[sure], line_offset)
                 - bed.gap[sure].sum()) if n_sure else np.zeros(points)
    start_w = nominal_mean(field, bed, line_offset) - bed.approach
    # rim springs, nominal ones first (their contacts are the contact-fraction diagnostic)
    rim = np.concatenate([np.flatnonzero(~sure & nominal), np.flatnonzero(~sure & ~nominal)])
    rim_nominal = np.count_nonzero(~sure & nominal)
    reach = int(np.abs(bed.ix).max())
    padded = np.ascontiguousarray(field[np.arange(-reach, points + reach) % points]).ravel()
    offset = (bed.ix[rim] + reach) * lines + iy[rim]
    chunk = max(1, chunk_elements // max(rim.size, 1))
    equivalent = np.empty(points)
    iterations = 0
    contact = 0.0
    for first in range(0, points, chunk):
        p = np.arange(first, min(first + chunk, points))
        c = padded[p[:, None] * lines + offset[None, :]]
        c -= bed.gap[rim][None, :]
        linear = sure_part[p]
        w = start_w[p]
        d = np.empty_like(c)
        it = 0
        for it in range(1, max_iterations + 1):  # noqa: B007 (count kept after the loop)
            np.subtract(c, w[:, None], out=d)
            np.maximum(d, 0.0, out=d)
            residual = linear - n_sure * w + d.sum(axis=1) - target
            active = n_sure + (d > 0).sum(axis=1)
            w = w + residual / np.maximum(active, 1)
            if np.max(np.abs(residual)) <= tolerance * target:
                break
        else:
            worst = np.max(np.abs(residual)) / target
            raise RuntimeError(f"DPRS constant-load solve did not converge in {max_iterations} "
                               f"iterations (relative residual {worst:.2e})")
        iterations = max(iterations, it)
        in_contact = n_sure + np.count_nonzero(d[:, :rim_nominal], axis=1)
        contact += in_contact.sum() / n_nominal
        equivalent[p] = w + bed.approach
    return RollingResult(equivalent=equivalent, iterations=iterations,
                         contact_fraction=contact / points)


# lateral half width of the synthesised roughness in units of b: it holds every spring of gap
# h ≤ 4δ (y = b √(h/δ)), the patch the a-posteriori contact check covers
LATERAL_EXTENT = 2.0


def chords(ix, iy) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(line, first, last) grid offsets of a spring set that covers one contiguous chord
    first … last along x on each of its lines (every set of springs with h below a level is)."""
    ix, iy = np.asarray(ix), np.asarray(iy)
    line, inverse, count = np.unique(iy, return_inverse=True, return_counts=True)
    first = np.full(line.size, np.iinfo(ix.dtype).max)
    last = np.full(line.size, np.iinfo(ix.dtype).min)
    np.minimum.at(first, inverse, ix)
    np.maximum.at(last, inverse, ix)
    if np.any(last - first + 1 != count):
        raise ValueError("spring set is not one contiguous chord per line")
    return line, first, last


def chord_sum(field: np.ndarray, ix, iy, line_offset: int) -> np.ndarray:
    """Σ_s r(x_n + x_s, y_s) over a set of springs (one chord per line, :func:`chords`) at
    every wheel position x_n (periodic in x): differences of cumulative sums along the lines
    of the field padded periodically by the longest reach of a chord."""
    points = field.shape[0]
    line, first, last = chords(ix, iy)
    reach = int(max(-first.min(), last.max(), 0))
    rows = field[np.arange(-reach, points + reach) % points][:, line_offset + line]
    csum = np.concatenate([np.zeros((1, line.size)), np.cumsum(rows, axis=0)])
    start = np.arange(points)[:, None] + reach
    columns = np.arange(line.size)[None, :]
    return (csum[start + last[None, :] + 1, columns]
            - csum[start + first[None, :], columns]).sum(axis=1)


def nominal_mean(field: np.ndarray, bed: WinklerBed, line_offset: int) -> np.ndarray:
    """Mean of r over the nominal springs (h < δ) at every wheel position (periodic in x): the
    linear, small-roughness estimate of r_eq (:func:`chord_sum`)."""
    nominal = bed.nominal
    return (chord_sum(field, bed.ix[nominal], bed.iy[nominal], line_offset)
            / np.count_nonzero(nominal))


def window_maximum(field: np.ndarray, line_offset: int, spacing: float, a: float, b: float,
                   extent: float) -> np.ndarray:
    """max r over the rectangle |x − x_n| ≤ extent·a, |y| ≤ extent·b at every position."""
    from scipy.ndimage import maximum_filter1d

    ny = int(np.floor(extent * b / spacing))
    nx = int(np.floor(extent * a / spacing))
    rows = field[:, line_offset - ny:line_offset + ny + 1].max(axis=1)
    return maximum_filter1d(rows, 2 * nx + 1, mode="wrap")


def contact_margin(peak: np.ndarray, wheel: np.ndarray, approach: float) -> float:
    """Largest gap excess h − δ of a spring that can touch (m): a spring touches only if
    r_s − h_s − w > 0, so none with h − δ > max_n(max r(n) − w(n)) − δ does (``peak``: the
    window maximum of r, ``wheel``: w per position)."""
    return max(float(np.max(peak - wheel)) - approach, 0.0)


# ------------------------------------------------------------------------ band estimates


def band_energy(signal: np.ndarray, spacing: float, k_lower, k_upper) -> np.ndarray:
    """Energy of a periodic record per wavenumber band: Σ |X_m|² over components
    k_m = 2πm/L with k_lower ≤ k_m < k_upper (one-sided; the mean square for a full band)."""
    points = signal.shape[-1]
    spectrum = np.fft.rfft(signal, axis=-1) / points
    energy = 2.0 * np.abs(spectrum) ** 2
    k = 2.0 * np.pi * np.arange(energy.shape[-1]) / (points * spacing)
    k_lower, k_upper = np.asarray(k_lower, float), np.asarray(k_upper, float)
    member = (k[None, :] >= k_lower[:, None]) & (k[None, :] < k_upper[:, None])
    member[:, 0] = False
    return energy @ member.T.astype(float)


def chord_transform(wavenumber, first, last, spacing: float) -> np.ndarray:
    """Σ_{i=first}^{last} e^{i k i·spacing} of each chord (k, chord), in closed form.

    The geometric sum is e^{ikx_c} sin(nθ/2)/sin(θ/2), θ = k·spacing, n = last − first + 1,
    x_c the chord's centre: one term per chord instead of one per spring. Where sin(θ/2)
    vanishes (θ a multiple of 2π) the ratio is its limit n cos(nθ/2)/cos(θ/2).
    """
    k = np.asarray(wavenumber, dtype=float)[:, None]
    first, last = np.asarray(first)[None, :], np.asarray(last)[None, :]
    half = 0.5 * k * spacing
    n = last - first + 1
    below = np.sin(half)
    small = np.abs(below) < 1e-12
    ratio = np.where(small, n * np.cos(n * half) / np.cos(half),
                     np.sin(n * half) / np.where(small, 1.0, below))
    return np.exp(1j * k * (0.5 * (first + last) * spacing)) * ratio


def linear_filter(wavenumber, bed: WinklerBed, decay: float) -> np.ndarray:
    """|H(k_x)|² of the bed in the small-roughness limit with lateral coherence γ (exact sum).

    Small roughness leaves the contact set at the nominal springs (h < δ), each of stiffness k,
    so r_eq = mean over them of r(x_s, y_s); with W_j(k) = Σ_{s on line j} e^{ik x_s}/N
    (:func:`chord_transform`), |H|² = Σ_{j,j'} Re(W_j W_j'*) γ(k, y_j − y_j'). For γ = 1
    (α = 0) it is |Σ_j W_j|²: the uniform weight over the ellipse, whose continuous limit is
    [2 J1(ka)/(ka)]².
    """
    k = np.atleast_1d(np.asarray(wavenumber, dtype=float))
    nominal = bed.nominal
    line_ids, first, last = chords(bed.ix[nominal], bed.iy[nominal])
    w = chord_transform(k, first, last, bed.spacing) / np.count_nonzero(nominal)
    return coherent_power(w, line_ids * bed.spacing, k, decay)


def coherent_power(weights: np.ndarray, lines, wavenumber, decay: float) -> np.ndarray:
    """Σ_{j,j'} Re(W_j W_j'*) γ(k, y_j − y_j') per wavenumber (``weights`` W: (k, line),
    ``lines`` y increasing), in O(lines) per k.

    The exponential coherence is multiplicative along the lines, γ(y_j − y_j') = Π ρ_i over the
    steps between them (ρ_i = γ(k, y_i − y_{i−1})), so the partial sums S_j = Σ_{j'<j} W_j'
    γ(y_j − y_j') obey S_j = ρ_j (S_{j−1} + W_{j−1}), and the double sum is
    Σ_j |W_j|² + 2 Σ_j Re(W_j S_j*).
    """
    w = np.asarray(weights)
    step = exponential_coherence(np.asarray(wavenumber, float)[:, None], np.diff(lines)[None, :],
                                 decay)
    total = np.sum(w.real**2 + w.imag**2, axis=1)
    partial = np.zeros(w.shape[0], dtype=w.dtype)
    for j in range(1, w.shape[1]):
        partial = step[:, j - 1] * (partial + w[:, j - 1])
        total += 2.0 * (w[:, j] * partial.conj()).real
    return total


@dataclass(frozen=True)
class Level:
    """One grid of the DPRS computation: spring and roughness pitch, record length (m)."""

    spacing: float
    length: float

    @property
    def points(self) -> int:
        return int(round(self.length / self.spacing))


def level_coverage(levels: Sequence[Level], lower, upper, points_per_wavelength: float,
                   cycles_per_record: float) -> np.ndarray:
    """Index of the finest level resolving each band (−1: none), ``lower``/``upper`` band-edge
    wavelengths: a level covers a band if its spacing samples the shortest wavelength at least
    ``points_per_wavelength`` times and its record holds the longest ``cycles_per_record``
    times."""
    chosen = np.full(np.size(lower), -1)
    for i in sorted(range(len(levels)), key=lambda i: -levels[i].spacing):
        # finer levels overwrite coarser ones
        chosen[level_covers(levels[i], lower, upper, points_per_wavelength,
                            cycles_per_record)] = i
    return chosen


def level_covers(level: Level, lower, upper, points_per_wavelength: float,
                 cycles_per_record: float) -> np.ndarray:
    """Bands (mask) whose shortest wavelength ``lower`` the level's spacing samples
    ``points_per_wavelength`` times and whose longest ``upper`` its record holds
    ``cycles_per_record`` times."""
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    return (lower >= points_per_wavelength * level.spacing) & (
        upper * cycles_per_record <= level.points * level.spacing)


def ratio_standard_error_db(numerator: np.ndarray, denominator: np.ndarray) -> np.ndarray:
    """Standard error (dB) of the ratio of sums R = Σ_r A_r / Σ_r B_r over N realisations
    (rows), delta method: se² = N/(N − 1) Σ_r (A_r − R B_r)² / (Σ_r B_r)²; NaN for N = 1."""
    n = numerator.shape[0]
    total = denominator.sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = numerator.sum(axis=0) / total
        if n < 2:
            return np.full(ratio.shape, np.nan)
        variance = n / (n - 1) * ((numerator - ratio * denominator) ** 2).sum(axis=0) / total**2
        return 10.0 / np.log(10.0) * np.sqrt(variance) / ratio


@dataclass
class DprsResult:
    """Band filter |H|² of the 2-D nonlinear DPRS and its diagnostics (per band, per level)."""

    filter: np.ndarray                 # (band,) chosen level's estimate, NaN if no level
    level: np.ndarray                  # (band,) level index, −1 none
    level_filter: np.ndarray           # (level, band) every level's estimate (NaN if uncovered)
    running: np.ndarray                # (level, realisation, band) estimate after r+1 realisations
    standard_error_db: np.ndarray      # (level, band) standard error of level_filter (dB)
    iterations: list[int]
    contact_fraction: list[float]
    springs: list[int]
    seconds: list[float]


@dataclass(frozen=True)
class RoughContact:
    """What a realisation needs: the Hertz contact (semi-axes a, b, approach δ, load P), the
    roughness bands [``k_lower``, ``k_upper``) (rad/m) with their ``mean_square`` (m²), the
    lateral decay α, the seed and the solver's ``chunk_elements``. Small and picklable, so it
    is sent to worker processes as it is."""

    a: float
    b: float
    approach: float
    load: float
    k_lower: np.ndarray
    k_upper: np.ndarray
    mean_square: np.ndarray
    decay: float
    seed: int
    chunk_elements: int = 250_000

    def density(self, wavenumber):
        """One-sided roughness density S(k) of the bands (:func:`band_density`)."""
        return band_density(wavenumber, self.k_lower, self.k_upper, self.mean_square)


@dataclass(frozen=True)
class Realisation:
    """Band energies of r_eq and of the centre line r(x, 0) of one realisation on one level,
    with its solver diagnostics and wall time (s)."""

    equivalent_energy: np.ndarray
    centre_energy: np.ndarray
    iterations: int
    contact_fraction: float
    springs: int
    seconds: float


def realisation(contact: RoughContact, level: Level, index: int, number: int) -> Realisation:
    """Realisation ``number`` on level ``index``: synthesise the roughness
    (:func:`synthesise_roughness`, random numbers ``default_rng([seed, index, number])``), roll
    the bed over it (:func:`rolling_equivalent_roughness`) and take both band energies
    (:func:`band_energy`). The bed's margin starts at 1.25 × the linear estimate's
    :func:`contact_margin` and grows until the solution confirms that no spring left out could
    touch. Depends on nothing else, so realisations may run in any process and order."""
    start = time.perf_counter()
    a, b, approach, spacing = contact.a, contact.b, contact.approach, level.spacing
    rng = np.random.default_rng([contact.seed, index, number])
    half = int(np.floor(LATERAL_EXTENT * b / spacing)) + 1  # lateral half width
    lines = np.arange(-half, half + 1) * spacing
    field = synthesise_roughness(rng, level.points, spacing, lines, contact.density,
                                 contact.decay)
    peak = window_maximum(field, half, spacing, a, b, LATERAL_EXTENT)
    smooth_bed = winkler_bed(a, b, approach, contact.load, spacing)
    linear = nominal_mean(field, smooth_bed, half) - approach
    margin = 1.25 * contact_margin(peak, linear, approach) + 1e-3 * approach
    for _ in range(8):      # grow the bed until no spring left out could touch
        if margin > (LATERAL_EXTENT**2 - 1) * approach:
            raise ValueError(
                f"DPRS: roughness heights over the contact ({margin * 1e6:.3g} um) "
                f"reach {LATERAL_EXTENT**2 - 1:g} times the Hertz approach "
                f"({approach * 1e6:.3g} um): the contact breaks up, outside the DPRS "
                "filter's scope; lower the roughness")
        bed = winkler_bed(a, b, approach, contact.load, spacing, margin)
        solved = rolling_equivalent_roughness(field, bed, half, contact.chunk_elements)
        needed = contact_margin(peak, solved.equivalent - approach, approach)
        if needed <= margin:
            break
        margin = 1.5 * needed
    return Realisation(
        equivalent_energy=band_energy(solved.equivalent, spacing, contact.k_lower,
                                      contact.k_upper),
        centre_energy=band_energy(field[:, half], spacing, contact.k_lower, contact.k_upper),
        iterations=solved.iterations, contact_fraction=solved.contact_fraction,
        springs=bed.gap.size, seconds=time.perf_counter() - start)


def dprs_2d_filter(a: float, b: float, approach: float, load: float, lower, upper,
                   mean_square, levels: Sequence[Level], realisations: int, decay: float,
                   seed: int, points_per_wavelength: float = 4.0,
                   cycles_per_record: float = 8.0, progress: Callable[[str], None] | None = None,
                   chunk_elements: int = 250_000, workers: int = 1) -> DprsResult:
    """Band contact filter of the 2-D nonlinear DPRS: ratio of averaged band spectra.

    Per level (:class:`Level`) and realisation: synthesise the roughness with the band mean
    squares ``mean_square`` on the wavelength bands [``lower``, ``upper``] (m) and lateral
    decay α = ``decay``, roll the bed over it and add up the band energies of r_eq and of the
    centre line r(x, 0) (:func:`realisation`). The filter is Σ_r E_eq/Σ_r E_0 per band (the
    ratio of the averaged spectra). Random numbers: ``numpy.random.default_rng([seed, level,
    realisation])``, so a fixed seed gives bit-identical results.

    The realisations are independent: ``workers`` > 1 computes them in that many forked
    processes (:func:`rollnoise.workers.fork_map`); the sums run here in realisation order,
    so the result is bit for bit that of one worker. ``seconds`` per level is the sum of its
    realisations' times.
    """
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    contact = RoughContact(a=a, b=b, approach=approach, load=load, k_lower=2.0 * np.pi / upper,
                           k_upper=2.0 * np.pi / lower,
                           mean_square=np.asarray(mean_square, float), decay=decay, seed=seed,
                           chunk_elements=chunk_elements)
    coverage = level_coverage(levels, lower, upper, points_per_wavelength, cycles_per_record)
    level_filter = np.full((len(levels), lower.size), np.nan)
    running = np.full((len(levels), realisations, lower.size), np.nan)
    error_db = np.full((len(levels), lower.size), np.nan)
    tasks = [(contact, lv, li, r) for li, lv in enumerate(levels) for r in range(realisations)]
    done = fork_map(realisation, tasks, workers)
    iterations, fraction, springs, seconds = [], [], [], []
    for li, lv in enumerate(levels):
        cover = level_covers(lv, lower, upper, points_per_wavelength, cycles_per_record)
        per = [next(done) for _ in range(realisations)]
        e_eq = np.zeros(lower.size)
        e_0 = np.zeros(lower.size)
        for r, one in enumerate(per):
            e_eq += one.equivalent_energy
            e_0 += one.centre_energy
            running[li, r] = np.where(cover, e_eq / np.where(e_0 > 0, e_0, np.nan), np.nan)
            if progress:
                progress(f"DPRS level {li} (spacing {lv.spacing * 1e3:.3g} mm, length "
                         f"{lv.length:.3g} m): realisation {r + 1}/{realisations}, "
                         f"{one.springs} springs, {one.iterations} Newton iterations, "
                         f"{one.seconds:.2f} s")
        level_filter[li] = running[li, -1]
        error_db[li] = np.where(cover, ratio_standard_error_db(
            np.array([one.equivalent_energy for one in per]),
            np.array([one.centre_energy for one in per])), np.nan)
        iterations.append(max(one.iterations for one in per))
        fraction.append(sum(one.contact_fraction / realisations for one in per))
        springs.append(max(one.springs for one in per))
        seconds.append(sum(one.seconds for one in per))
    chosen = np.full(lower.size, np.nan)
    has = coverage >= 0
    chosen[has] = level_filter[coverage[has], np.flatnonzero(has)]
    return DprsResult(filter=chosen, level=coverage, level_filter=level_filter, running=running,
                      standard_error_db=error_db, iterations=iterations,
                      contact_fraction=fraction, springs=springs, seconds=seconds)


def levels_from_config(items: Sequence[Mapping]) -> list[Level]:
    """Levels from config ``contact.filter.dprs_2d.levels`` (list of {spacing, length})."""
    return [Level(spacing=float(item["spacing"]), length=float(item["length"]))
            for item in items]
