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

    spectrum = np.zeros((lines.size, points // 2 + 1), dtype=complex)
    amplitude = sigma * noise()
    spectrum[0, 1:m.size + 1] = amplitude
    for j in range(1, lines.size):
        rho = exponential_coherence(k, lines[j] - lines[j - 1], decay)
        amplitude = rho * amplitude + np.sqrt(1.0 - rho * rho) * sigma * noise()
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


def rolling_equivalent_roughness(field: np.ndarray, bed: WinklerBed, line_offset: int,
                                 chunk_elements: int = 2_000_000, tolerance: float = 1e-11,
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
    gives r_eq = r. Vectorised over chunks of positions; the bed must
    hold every spring that can touch (:func:`contact_margin`, checked by the caller).
    """
    points, lines = field.shape
    iy = bed.iy + line_offset
    if iy.min() < 0 or iy.max() >= lines:
        raise ValueError("roughness field is narrower than the spring bed")
    flat_field = np.ascontiguousarray(field).ravel()
    nominal = bed.nominal
    n_nominal = np.count_nonzero(nominal)
    target = bed.load / bed.stiffness             # Σ max(c − w, 0) at equilibrium (m)
    chunk = max(1, chunk_elements // bed.gap.size)
    equivalent = np.empty(points)
    iterations = 0
    contact = 0.0
    for start in range(0, points, chunk):
        p = np.arange(start, min(start + chunk, points))
        index = ((p[:, None] + bed.ix[None, :]) % points) * lines + iy[None, :]
        c = flat_field[index]
        w = c[:, nominal].mean(axis=1) - bed.approach
        c -= bed.gap[None, :]
        d = np.empty_like(c)
        it = 0
        for it in range(1, max_iterations + 1):  # noqa: B007 (count kept after the loop)
            np.subtract(c, w[:, None], out=d)
            np.maximum(d, 0.0, out=d)
            force = d.sum(axis=1)
            active = np.count_nonzero(d, axis=1)
            residual = force - target
            w = w + residual / np.maximum(active, 1)
            if np.max(np.abs(residual)) <= tolerance * target:
                break
        else:
            worst = np.max(np.abs(residual)) / target
            raise RuntimeError(f"DPRS constant-load solve did not converge in {max_iterations} "
                               f"iterations (relative residual {worst:.2e})")
        iterations = max(iterations, it)
        contact += np.count_nonzero(d[:, nominal], axis=1).sum() / n_nominal
        equivalent[p] = w + bed.approach
    return RollingResult(equivalent=equivalent, iterations=iterations,
                         contact_fraction=contact / points)


# lateral half width of the synthesised roughness in units of b: it holds every spring of gap
# h ≤ 4δ (y = b √(h/δ)), the patch the a-posteriori contact check covers
LATERAL_EXTENT = 2.0


def nominal_mean(field: np.ndarray, bed: WinklerBed, line_offset: int) -> np.ndarray:
    """Mean of r over the nominal springs (h < δ) at every wheel position (periodic in x): the
    linear, small-roughness estimate of r_eq. Cumulative sums along each line's chord."""
    points = field.shape[0]
    nominal = bed.nominal
    out = np.zeros(points)
    for j in np.unique(bed.iy[nominal]):
        ix = bed.ix[nominal & (bed.iy == j)]
        lo, hi = ix.min(), ix.max()                       # contiguous chord lo … hi
        line = field[:, line_offset + j]
        padded = np.concatenate([line[lo % points:], line, line[:hi - lo + 1]]) \
            if lo < 0 else np.concatenate([line, line])
        csum = np.concatenate([[0.0], np.cumsum(padded)])
        start = np.arange(points) + (0 if lo < 0 else lo)
        out += csum[start + hi - lo + 1] - csum[start]
    return out / np.count_nonzero(nominal)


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


def linear_filter(wavenumber, bed: WinklerBed, decay: float, chunk: int = 64) -> np.ndarray:
    """|H(k_x)|² of the bed in the small-roughness limit with lateral coherence γ (exact sum).

    Small roughness leaves the contact set at the nominal springs (h < δ), each of stiffness k,
    so r_eq = mean over them of r(x_s, y_s); with W_j(k) = Σ_{s on line j} e^{ik x_s}/N,
    |H|² = Σ_{j,j'} Re(W_j W_j'*) γ(k, y_j − y_j'). For γ = 1 (α = 0) it is |Σ_j W_j|²: the
    uniform weight over the ellipse, whose continuous limit is [2 J1(ka)/(ka)]².
    """
    k = np.atleast_1d(np.asarray(wavenumber, dtype=float))
    nominal = bed.nominal
    order = np.lexsort((bed.ix[nominal], bed.iy[nominal]))
    x, iy = bed.x[nominal][order], bed.iy[nominal][order]
    line_ids, starts = np.unique(iy, return_index=True)
    y = line_ids * bed.spacing
    out = np.empty(k.size)
    for start in range(0, k.size, chunk):
        kk = k[start:start + chunk]
        phase = np.exp(1j * kk[:, None] * x[None, :]) / x.size
        w = np.add.reduceat(phase, starts, axis=1)              # W_j per line (k, line)
        gamma = exponential_coherence(kk[:, None, None], y[None, :, None] - y[None, None, :],
                                      decay)
        out[start:start + chunk] = np.einsum("kj,kl,kjl->k", w, w.conj(), gamma).real
    return out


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
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    chosen = np.full(lower.size, -1)
    for i in sorted(range(len(levels)), key=lambda i: -levels[i].spacing):
        lv = levels[i]
        cover = (lower >= points_per_wavelength * lv.spacing) & (
            upper * cycles_per_record <= lv.points * lv.spacing)
        chosen[cover] = i   # finer levels overwrite coarser ones
    return chosen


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


def dprs_2d_filter(a: float, b: float, approach: float, load: float, lower, upper,
                   mean_square, levels: Sequence[Level], realisations: int, decay: float,
                   seed: int, points_per_wavelength: float = 4.0,
                   cycles_per_record: float = 8.0, progress: Callable[[str], None] | None = None,
                   chunk_elements: int = 2_000_000) -> DprsResult:
    """Band contact filter of the 2-D nonlinear DPRS: ratio of averaged band spectra.

    Per level (:class:`Level`) and realisation: synthesise the roughness with the band mean
    squares ``mean_square`` on the wavelength bands [``lower``, ``upper``] (m) and lateral
    decay α = ``decay`` (:func:`synthesise_roughness`), roll the bed (:func:`winkler_bed`, margin
    = the realisation's height range, so no spring that could touch is left out) over it
    (:func:`rolling_equivalent_roughness`) and add up the band energies of r_eq and of the
    centre line r(x, 0). The filter is Σ_r E_eq/Σ_r E_0 per band (the ratio of the averaged
    spectra). Random numbers: ``numpy.random.default_rng([seed, level, realisation])``, so a
    fixed seed gives bit-identical results.
    """
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    k_lo, k_hi = 2.0 * np.pi / upper, 2.0 * np.pi / lower

    def density(k):
        return band_density(k, k_lo, k_hi, mean_square)

    coverage = level_coverage(levels, lower, upper, points_per_wavelength, cycles_per_record)
    level_filter = np.full((len(levels), lower.size), np.nan)
    running = np.full((len(levels), realisations, lower.size), np.nan)
    error_db = np.full((len(levels), lower.size), np.nan)
    iterations, contact, springs, seconds = [], [], [], []
    for li, lv in enumerate(levels):
        start = time.perf_counter()
        cover = (lower >= points_per_wavelength * lv.spacing) & (
            upper * cycles_per_record <= lv.points * lv.spacing)
        e_eq = np.zeros(lower.size)
        e_0 = np.zeros(lower.size)
        per_eq, per_0 = [], []
        its, frac, n_springs = 0, 0.0, 0
        for r in range(realisations):
            rng = np.random.default_rng([seed, li, r])
            half = int(np.floor(LATERAL_EXTENT * b / lv.spacing)) + 1  # lateral half width
            lines = np.arange(-half, half + 1) * lv.spacing
            field = synthesise_roughness(rng, lv.points, lv.spacing, lines, density, decay)
            peak = window_maximum(field, half, lv.spacing, a, b, LATERAL_EXTENT)
            smooth_bed = winkler_bed(a, b, approach, load, lv.spacing)
            linear = nominal_mean(field, smooth_bed, half) - approach
            margin = 1.25 * contact_margin(peak, linear, approach) + 1e-3 * approach
            for _ in range(8):      # grow the bed until no spring left out could touch
                if margin > (LATERAL_EXTENT**2 - 1) * approach:
                    raise ValueError(
                        f"DPRS: roughness heights over the contact ({margin * 1e6:.3g} um) "
                        f"reach {LATERAL_EXTENT**2 - 1:g} times the Hertz approach "
                        f"({approach * 1e6:.3g} um): the contact breaks up, outside the DPRS "
                        "filter's scope; lower the roughness")
                bed = winkler_bed(a, b, approach, load, lv.spacing, margin)
                solved = rolling_equivalent_roughness(field, bed, half, chunk_elements)
                needed = contact_margin(peak, solved.equivalent - approach, approach)
                if needed <= margin:
                    break
                margin = 1.5 * needed
            per_eq.append(band_energy(solved.equivalent, lv.spacing, k_lo, k_hi))
            per_0.append(band_energy(field[:, half], lv.spacing, k_lo, k_hi))
            e_eq += per_eq[-1]
            e_0 += per_0[-1]
            running[li, r] = np.where(cover, e_eq / np.where(e_0 > 0, e_0, np.nan), np.nan)
            its = max(its, solved.iterations)
            frac += solved.contact_fraction / realisations
            n_springs = max(n_springs, bed.gap.size)
            if progress:
                progress(f"DPRS level {li} (spacing {lv.spacing * 1e3:.3g} mm, length "
                         f"{lv.length:.3g} m): realisation {r + 1}/{realisations}, "
                         f"{bed.gap.size} springs, {solved.iterations} Newton iterations, "
                         f"{time.perf_counter() - start:.1f} s")
        level_filter[li] = running[li, -1]
        error_db[li] = np.where(cover, ratio_standard_error_db(np.array(per_eq),
                                                               np.array(per_0)), np.nan)
        iterations.append(its)
        contact.append(frac)
        springs.append(n_springs)
        seconds.append(time.perf_counter() - start)
    chosen = np.full(lower.size, np.nan)
    has = coverage >= 0
    chosen[has] = level_filter[coverage[has], np.flatnonzero(has)]
    return DprsResult(filter=chosen, level=coverage, level_filter=level_filter, running=running,
                      standard_error_db=error_db,
                      iterations=iterations, contact_fraction=contact, springs=springs,
                      seconds=seconds)


def levels_from_config(items: Sequence[Mapping]) -> list[Level]:
    """Levels from config ``contact.filter.dprs_2d.levels`` (list of {spacing, length})."""
    return [Level(spacing=float(item["spacing"]), length=float(item["length"]))
            for item in items]
