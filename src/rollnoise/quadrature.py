"""Frequency quadrature of the response stage: band integrals ∫_band G(f) df of narrowband
spectral densities from their values at a finite set of frequencies.

Two rules, config ``frequency.grid``:

- ``uniform``: the paper's method. Bins of width Δf = ``step_hz`` centred on a uniform grid; the
  density is taken constant over a bin and a bin straddling a band edge is split by its overlap
  (:func:`rollnoise.bands.band_weights`). The roughness density is spread over whole bins
  (:func:`rollnoise.roughness.frequency_density`).
- ``adaptive`` (default): nodes and weights built per response job from the damped poles λ_k
  of every model of that job and from the break points of the integrand.

The adaptive rule. A pole λ = −σ + iω_d gives the modal response a Lorentzian peak
1/(σ² + (ω − ω_d)²) at f_k = ω_d/2π with half-width γ_k = σ/2π (half-power bandwidth 2γ_k);
between poles the integrand is smooth. The frequency axis is cut into panels at

1. the break points where the integrand or its band assignment jumps: every analysis band edge,
   the roughness band edges mapped to frequency (f = V/λ_edge: the filtered roughness density is
   constant over each wavelength band), and for a model whose harmonic n is assigned to
   f + s_n (the rotating-frame model, s_n = nΩ/2π) the band edges shifted by −s_n (and folded,
   −edge − s_n);
2. the *cells*: each pole owns the axis up to the midpoints with its neighbouring poles (a
   broad pole whose core holds a ``DOMINANCE`` times sharper pole owns none: on the sharp
   pole's panels it is smooth; poles broader than ``max_width`` · f own none either);
3. the *core* of every pole, [f_k − γ_k, f_k + γ_k] within its cell: Gauss–Legendre with
   ``points_per_bandwidth`` nodes per half-power bandwidth 2γ_k (at least two);
4. the *tails*, from the core to the cell's ends, in the log-distance variable
   t = ln|f − f_k|, where both the Lorentzian tail (f·1/d² → e^{−t}) and a smooth background
   (→ e^{t}) are entire functions: panels of a decade, at most ``max_width`` · f wide (so that
   the smooth part — rail and contact mobilities, couplings — is sampled at least that finely),
   with ``points_per_decade`` Gauss–Legendre nodes per decade of distance (at least two);
5. a last refinement: no panel is wider than ``SEPARATION`` times its distance to the nearest
   pole outside it plus that pole's half-width (panels are halved until it holds), so that a
   sharp neighbour's tail is resolved in any cell. Without poles the rule is graded plain
   panels of at most ``max_width`` · f.

The poles are those of the models integrated on the rule below fmax and the poles of their
wheel coupled to rail and contact (:func:`rollnoise.interaction.coupled_poles`: where the
contact spring dominates the track, coupled resonances are as sharp as the wheel's but shifted
from them); the response stage builds one rule per group of models with the same poles
(:func:`rollnoise.interaction.group_rules`).

No node lies on a break point, so every node belongs to exactly one band (shifted or not);
the weights of a panel sum to its length (log panels are normalised), hence a constant density
is integrated exactly, a polynomial of degree ≤ 2p − 1 exactly on every plain panel of p nodes.
The construction is deterministic (sorted inputs, no randomness): the same poles give the same
nodes bit for bit.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from rollnoise import bands
from rollnoise.gauss import gauss_legendre

GRIDS = ("adaptive", "uniform")
#: default adaptive parameters (config ``frequency.adaptive``)
DEFAULTS = {"points_per_bandwidth": 4.0, "points_per_decade": 5.0, "max_width": 0.02}
#: core half-width in units of the pole's half-width γ
CORE = 1.0
#: the smallest half-width used (Hz, and 1e-8 of the frequency): undamped or rigid-body poles
#: get a finite core
MIN_HALF_WIDTH_HZ = 1e-6
#: panels narrower than this fraction of their frequency are dropped (rounding of break points)
MIN_RELATIVE_WIDTH = 1e-9
#: most Gauss–Legendre nodes in one plain panel (longer cores are split)
MAX_ORDER = 8


@dataclass(frozen=True)
class Quadrature:
    """Nodes ``frequency`` (Hz, ascending) and weights ``weight`` (Hz) of a frequency rule.

    ``kind``: ``uniform`` (bins of width ``step``) or ``adaptive``; ``lower``/``upper``: the
    integration range.
    """

    frequency: np.ndarray
    weight: np.ndarray
    kind: str
    lower: float
    upper: float
    step: float | None = None

    @property
    def size(self) -> int:
        return int(self.frequency.size)

    def band_weights(self, lower, upper, shift_hz: float = 0.0, nodes: slice = slice(None)):
        """W (band, node) for the nodes ``nodes``: ``W @ g`` integrates a density g (at those
        nodes) over every band [lower, upper] after moving each node to |f + shift| (negative
        frequencies fold onto |f|, as the rotating-frame assignment needs).

        Adaptive rule: a dense array (each node lies in at most one band; a chunk's block is
        small). Uniform grid: a scipy.sparse CSR matrix (bins straddling an edge are split)."""
        lower = np.atleast_1d(np.asarray(lower, dtype=float))
        upper = np.atleast_1d(np.asarray(upper, dtype=float))
        if self.kind == "uniform":
            shifted = self.frequency + shift_hz
            w = bands.band_weights(shifted, lower, upper)
            if shifted[0] - 0.5 * self.step < 0:
                w = w + bands.band_weights(shifted, -upper, -lower)
            return w.tocsr()[:, nodes]
        band = self.node_bands(lower, upper, shift_hz, nodes)
        out = np.zeros((lower.size, band.size))
        cols = np.flatnonzero(band >= 0)
        out[band[cols], cols] = self.weight[nodes][cols]
        return out

    def node_bands(self, lower, upper, shift_hz=0.0, nodes: slice = slice(None)) -> np.ndarray:
        """Adaptive rule: the band of each of the nodes ``nodes`` moved to |f + shift| (the
        index into ``lower``/``upper``; −1 outside every band; no node lies on an edge).
        ``shift_hz`` a number, or an array broadcast against the nodes ((shift, 1): one row of
        bands per shift)."""
        lower = np.atleast_1d(np.asarray(lower, dtype=float))
        upper = np.atleast_1d(np.asarray(upper, dtype=float))
        moved = np.abs(self.frequency[nodes] + np.asarray(shift_hz, dtype=float))
        band = np.searchsorted(upper, moved, side="left")
        inside = band < lower.size
        inside[inside] &= moved[inside] > lower[band[inside]]
        return np.where(inside, band, -1)

    def bands_covered(self, lower, upper) -> np.ndarray:
        """Whether each band lies wholly inside the integration range."""
        tol = 1e-9 * self.upper
        return (np.asarray(lower) >= self.lower - tol) & (np.asarray(upper) <= self.upper + tol)


def check_frequency(params: Mapping, source: str = "config") -> None:
    """Raise :class:`rollnoise.config.ConfigError` for a bad ``frequency`` section."""
    from rollnoise.config import ConfigError

    grid = params.get("grid", "adaptive")
    if grid not in GRIDS:
        raise ConfigError(f"{source}: frequency.grid = {grid!r}; allowed: {', '.join(GRIDS)}")
    if not params["min_hz"] < params["max_hz"]:
        raise ConfigError(f"{source}: frequency.min_hz = {params['min_hz']} must be below "
                          f"frequency.max_hz = {params['max_hz']}")
    adaptive = {**DEFAULTS, **(params.get("adaptive") or {})}
    limits = {"points_per_bandwidth": (1.0, 64.0), "points_per_decade": (1.0, 64.0),
              "max_width": (1e-4, 0.25)}
    for key, (lo, hi) in limits.items():
        value = adaptive.get(key)
        if isinstance(value, bool) or not isinstance(value, int | float) or not lo <= value <= hi:
            raise ConfigError(f"{source}: frequency.adaptive.{key} = {value!r} is out of range; "
                              f"allowed: {lo:g} to {hi:g}")


def adaptive_parameters(params: Mapping) -> dict:
    """The ``frequency.adaptive`` values with defaults filled in."""
    return {**DEFAULTS, **(params.get("adaptive") or {})}


def analysis_range(params: Mapping) -> tuple[np.ndarray, dict]:
    """One-third-octave bands of the analysis (nominal 10 Hz–10 kHz whose nominal centre lies
    in [min_hz, max_hz]) and the range that covers them whole (adaptive rule)."""
    b = bands.third_octave_bands(10.0, 10000.0)
    keep = (b["nominal"] >= params["min_hz"] * (1 - 1e-9)) & \
        (b["nominal"] <= params["max_hz"] * (1 + 1e-9))
    chosen = {k: v[keep] for k, v in b.items()}
    return np.array([chosen["lower"][0], chosen["upper"][-1]]), chosen


def uniform_quadrature(min_hz: float, max_hz: float, step_hz: float) -> Quadrature:
    """The paper's uniform grid (bins of ``step_hz``) as a :class:`Quadrature`."""
    grid = bands.frequency_grid(min_hz, max_hz, step_hz)
    weight = np.full(grid.size, float(step_hz))
    return Quadrature(grid, weight, "uniform", grid[0] - 0.5 * step_hz, grid[-1] + 0.5 * step_hz,
                      float(step_hz))


def uniform_grid_quadrature(grid) -> Quadrature:
    """A uniform grid (Hz) as the paper's bin rule (bins of the grid step)."""
    grid = np.asarray(grid, dtype=float)
    step = bands._uniform_step(grid)
    return Quadrature(grid, np.full(grid.size, step), "uniform", grid[0] - 0.5 * step,
                      grid[-1] + 0.5 * step, step)


def peaks(poles, merge: float = 0.01) -> tuple[np.ndarray, np.ndarray]:
    """Peak frequencies f_k = Im λ/2π and half-widths γ_k = −Re λ/2π (Hz) of the poles with
    Im λ > 0, sorted; poles closer than ``merge`` · γ to the previous one count once (the
    conjugate poles peak at negative frequency)."""
    lam = np.asarray(poles, dtype=complex).ravel()
    lam = lam[np.isfinite(lam) & (lam.imag > 0)]
    f = lam.imag / (2 * np.pi)
    g = np.maximum(-lam.real / (2 * np.pi), np.maximum(MIN_HALF_WIDTH_HZ, 1e-8 * f))
    order = np.lexsort((g, f))
    f, g = f[order], g[order]
    if f.size < 2:
        return f, g
    keep = np.ones(f.size, bool)
    keep[1:] = np.diff(f) > merge * np.minimum(g[1:], g[:-1])
    group = np.cumsum(keep) - 1
    g_min = np.full(group[-1] + 1, np.inf)
    np.minimum.at(g_min, group, g)
    return f[keep], g_min


def _plain_nodes(a, b, order):
    """Gauss–Legendre nodes and weights of panels [a, b] (arrays, one order)."""
    x, w = gauss_legendre(order)
    half = 0.5 * (b - a)[:, None]
    return a[:, None] + half * (x + 1.0), half * w


def _log_nodes(a, b, ref, order):
    """Gauss–Legendre in t = ln|f − ref| over panels [a, b] with ``ref`` outside; the weights of
    each panel are normalised to its length b − a (a constant is integrated exactly)."""
    x, w = gauss_legendre(order)
    side = np.where(a >= ref, 1.0, -1.0)[:, None]
    d_a, d_b = np.abs(a - ref)[:, None], np.abs(b - ref)[:, None]
    t0, t1 = np.log(d_a), np.log(d_b)
    d = np.exp(t0 + 0.5 * (t1 - t0) * (x + 1.0))
    weight = 0.5 * np.abs(t1 - t0) * w * d
    weight *= (b - a)[:, None] / weight.sum(axis=1, keepdims=True)
    return ref[:, None] + side * d, weight


def _tail_panels(f, g, reach, max_width, side, floor):
    """Log-distance panels from each pole's core edge outwards (``side`` ±1) to ``reach``
    (distance from the pole): decades, at most ``max_width`` · f wide. Returns the panel ends
    as distances (k, level) with NaN past the reach."""
    near = [g.copy()]
    active = g < reach
    d = g.copy()
    while active.any():
        width = max_width * np.maximum(f + side * d, floor)
        nxt = np.minimum(np.minimum(10.0 * d, d + width), reach)
        nxt = np.where(active, nxt, np.nan)
        near.append(nxt)
        d = np.where(active, nxt, d)
        active = active & (d < reach * (1 - 1e-12))
    return np.stack(near, axis=1)


#: a pole whose core holds a pole this many times sharper owns no cell: the sharp one's panels
#: resolve it (it is smooth on their scale)
DOMINANCE = 3.0


def _undominated(f, g, dominance: float = DOMINANCE):
    """The poles without a ``dominance`` times sharper pole inside their core [f − γ, f + γ]."""
    if f.size < 2:
        return f, g
    order = np.argsort(g, kind="stable")            # sharpest first
    fs, gs = f[order], g[order]
    keep = np.ones(f.size, bool)
    sorted_f = np.sort(f)
    sorted_idx = np.argsort(f, kind="stable")
    lo = np.searchsorted(sorted_f, fs - gs, side="left")
    hi = np.searchsorted(sorted_f, fs + gs, side="right")
    # smallest half-width inside each core: a running minimum over the frequency-sorted poles
    g_by_f = g[sorted_idx]
    for k in np.flatnonzero(hi - lo > 1):
        if g_by_f[lo[k]:hi[k]].min() * dominance < gs[k]:
            keep[order[k]] = False
    return f[keep], g[keep]


#: a panel is at most this many times as wide as its distance to the nearest pole outside it
#: (plus that pole's half-width): a sharp neighbour's tail is resolved in any cell
SEPARATION = 1.0


def _refine(a, b, ref, density, f, g, separation: float = SEPARATION, passes: int = 40):
    """Halve panels wider than ``separation`` × (distance to the nearest pole outside the
    panel + its half-width); log panels are halved in log-distance."""
    if f.size == 0:
        return a, b, ref, density
    for _ in range(passes):
        left = np.searchsorted(f, a, side="right") - 1            # last pole ≤ a
        right = np.searchsorted(f, b, side="left")                # first pole ≥ b
        inside_left = (left >= 0) & (f[np.clip(left, 0, None)] >= a)
        d_left = np.where(left >= 0, a - f[np.clip(left, 0, None)] + g[np.clip(left, 0, None)],
                          np.inf)
        d_left = np.where(inside_left, np.inf, d_left)
        ok_right = right < f.size
        d_right = np.where(ok_right, f[np.clip(right, None, f.size - 1)] - b
                           + g[np.clip(right, None, f.size - 1)], np.inf)
        d_right = np.where(ok_right & (f[np.clip(right, None, f.size - 1)] <= b), np.inf, d_right)
        bad = (b - a) > separation * np.minimum(d_left, d_right)
        if not bad.any():
            break
        logp = bad & ~np.isnan(ref)
        mid = 0.5 * (a + b)
        da, db = np.abs(a - ref), np.abs(b - ref)
        mid = np.where(logp, ref + np.sign(a - ref) * np.sqrt(np.where(logp, da * db, 1.0)), mid)
        a = np.concatenate([a[~bad], a[bad], mid[bad]])
        b_new = np.concatenate([b[~bad], mid[bad], b[bad]])
        ref = np.concatenate([ref[~bad], ref[bad], ref[bad]])
        density = np.concatenate([density[~bad], density[bad], density[bad]])
        b = b_new
    return a, b, ref, density


def adaptive_quadrature(lower: float, upper: float, poles, breaks=(),
                        points_per_bandwidth: float = DEFAULTS["points_per_bandwidth"],
                        points_per_decade: float = DEFAULTS["points_per_decade"],
                        max_width: float = DEFAULTS["max_width"]) -> Quadrature:
    """The adaptive rule on [lower, upper] for ``poles`` (rad/s) and break points (Hz),
    module doc. Returns a :class:`Quadrature` of kind ``adaptive``."""
    if not 0 < lower < upper:
        raise ValueError(f"adaptive quadrature: need 0 < lower < upper, got {lower}, {upper}")
    f, g = peaks(poles)
    sharp = g < max_width * f                 # broader peaks are resolved by the background
    f, g = f[sharp], g[sharp]
    f, g = _undominated(f, g)
    breaks = np.asarray(breaks, dtype=float).ravel()
    cut = np.unique(np.concatenate([[lower, upper],
                                    breaks[(breaks > lower) & (breaks < upper)]]))
    # break points computed twice (a band's upper edge and the next one's lower edge) may differ
    # in the last digits: keep one of each such cluster
    cut = cut[np.concatenate([[True], np.diff(cut) > MIN_RELATIVE_WIDTH * cut[1:]])]
    a_list, b_list, ref_list, order_list = [], [], [], []
    if f.size == 0:                           # no pole: graded background panels only
        count = max(1, int(np.ceil(np.log(upper / lower) / np.log1p(max_width))))
        edges = np.geomspace(lower, upper, count + 1)
        a_list.append(edges[:-1])
        b_list.append(edges[1:])
        ref_list.append(np.full(count, np.nan))
        order_list.append(np.zeros(count))
    else:
        # cells: each pole owns the axis up to the midpoints with its neighbours
        mid = 0.5 * (f[:-1] + f[1:])
        cell_lo = np.concatenate([[min(lower, f[0]) - 1.0], mid])
        cell_hi = np.concatenate([mid, [max(upper, f[-1]) + 1.0]])
        # cores [f − γ, f + γ] clipped to the cell: plain Gauss–Legendre
        core_a = np.maximum(f - CORE * g, cell_lo)
        core_b = np.minimum(f + CORE * g, cell_hi)
        a_list.append(core_a)
        b_list.append(core_b)
        ref_list.append(np.full(f.size, np.nan))
        order_list.append(points_per_bandwidth / (2 * g))          # nodes per Hz
        for side, reach in ((1.0, np.minimum(cell_hi, upper) - f),
                            (-1.0, f - np.maximum(cell_lo, lower))):
            ends = _tail_panels(f, CORE * g, reach, max_width, side, lower)
            d0, d1 = ends[:, :-1], ends[:, 1:]
            ok = np.isfinite(d1) & (d1 > d0)
            k = np.nonzero(ok)[0]
            p, q = f[k] + side * d0[ok], f[k] + side * d1[ok]
            a_list.append(np.minimum(p, q))
            b_list.append(np.maximum(p, q))
            ref_list.append(f[k])
            order_list.append(np.zeros(k.size))
    a = np.concatenate(a_list)
    b = np.concatenate(b_list)
    ref = np.concatenate(ref_list)
    order = np.concatenate(order_list)
    # restrict to [lower, upper] and cut at the break points
    a, b = np.maximum(a, lower), np.minimum(b, upper)
    keep = b > a
    a, b, ref, order = a[keep], b[keep], ref[keep], order[keep]
    first = np.searchsorted(cut, a, side="right")
    last = np.searchsorted(cut, b, side="left")
    pieces = np.maximum(last - first, 0) + 1
    idx = np.repeat(np.arange(a.size), pieces)
    offset = np.arange(idx.size) - np.repeat(np.cumsum(pieces) - pieces, pieces)
    inner = first[idx] + offset                       # cut index ending piece `offset`
    lo = np.where(offset == 0, a[idx], cut[np.clip(inner - 1, 0, cut.size - 1)])
    hi = np.where(offset == pieces[idx] - 1, b[idx], cut[np.clip(inner, 0, cut.size - 1)])
    a, b, ref, order = lo, hi, ref[idx], order[idx]
    keep = b - a > MIN_RELATIVE_WIDTH * a
    a, b, ref, order = a[keep], b[keep], ref[keep], order[keep]
    a, b, ref, order = _refine(a, b, ref, order, f, g)
    plain = np.isnan(ref)
    # plain pieces keep their node density; log pieces: points_per_decade (at least two)
    order[plain] = np.maximum(2, np.ceil(order[plain] * (b - a)[plain]))
    decades = np.log10(np.abs(b - ref)[~plain] / np.abs(a - ref)[~plain])
    order[~plain] = np.clip(np.ceil(points_per_decade * np.abs(decades)), 2, 4 * MAX_ORDER)
    order = order.astype(int)
    # long plain panels: at most MAX_ORDER nodes each
    parts = np.where(plain, np.ceil(order / MAX_ORDER), 1).astype(int)
    if np.any(parts > 1):
        idx = np.repeat(np.arange(a.size), parts)
        k = np.arange(idx.size) - np.repeat(np.cumsum(parts) - parts, parts)
        width = (b - a)[idx] / parts[idx]
        a, b = a[idx] + k * width, a[idx] + (k + 1) * width
        ref = ref[idx]
        order = np.where(parts[idx] > 1, np.ceil(order[idx] / parts[idx]), order[idx]).astype(int)
        plain = plain[idx]
    nodes, weights = [], []
    for p in np.unique(order):
        sel = order == p
        for is_plain in (True, False):
            part = sel & (plain == is_plain)
            if not part.any():
                continue
            x, w = (_plain_nodes(a[part], b[part], int(p)) if is_plain
                    else _log_nodes(a[part], b[part], ref[part], int(p)))
            nodes.append(x.ravel())
            weights.append(w.ravel())
    nodes = np.concatenate(nodes)
    weights = np.concatenate(weights)
    order = np.argsort(nodes, kind="stable")
    return Quadrature(nodes[order], weights[order], "adaptive", float(lower), float(upper))


def shifted_breaks(edges, shifts_hz) -> np.ndarray:
    """Band edges seen from nodes whose value is assigned to |f + s|: f = ±edge − s."""
    edges = np.asarray(edges, dtype=float)
    s = np.asarray([v for v in np.ravel(shifts_hz) if v != 0.0], dtype=float)
    if s.size == 0:
        return np.empty(0)
    return np.concatenate([(edges[None, :] - s[:, None]).ravel(),
                           (-edges[None, :] - s[:, None]).ravel()])


def roughness_breaks(speed_kmh: float, wavelength_edges) -> np.ndarray:
    """Frequencies f = V/λ of the roughness wavelength-band edges (Hz) at ``speed_kmh``."""
    return speed_kmh / 3.6 / np.asarray(wavelength_edges, dtype=float)


def response_quadrature(params: Mapping, mob, speed_kmh: float, wavelength_edges,
                        models: Sequence[str] | None = None, extra_poles=()
                        ) -> tuple[Quadrature, dict]:
    """The quadrature of one response job (config ``frequency``) and its analysis bands.

    ``mob``: the job's mobility dataset (poles, pole counts, velocity offsets of every model);
    ``extra_poles``: further poles (rad/s), the coupled wheel–track poles
    (:func:`rollnoise.interaction.coupled_poles`).
    """
    check_frequency(params)
    span, band_set = analysis_range(params)
    if params.get("grid", "adaptive") == "uniform":
        quad = uniform_quadrature(params["min_hz"], params["max_hz"], params["step_hz"])
        keep = (band_set["upper"] > quad.frequency[0]) & (band_set["lower"] < quad.frequency[-1])
        return quad, {k: v[keep] for k, v in band_set.items()}
    models = list(models) if models is not None else [str(m) for m in mob["model"].values]
    all_poles = mob["poles"].sel(model=models).values          # (model, n, pole)
    if "pole_count" in mob:                                     # the modes below fmax
        count = mob["pole_count"].sel(model=models).values[..., None]
        all_poles = all_poles[np.arange(all_poles.shape[-1]) < count]
    offsets = mob["velocity_frequency_offset"].sel(model=models).values / (2 * np.pi)
    edges = np.append(band_set["lower"], band_set["upper"][-1])
    breaks = np.concatenate([edges, roughness_breaks(speed_kmh, wavelength_edges),
                             shifted_breaks(edges, offsets)])
    extra = [np.ravel(p) for p in extra_poles]
    quad = adaptive_quadrature(span[0], span[1], np.concatenate([all_poles.ravel(), *extra]),
                               breaks,
                               **adaptive_parameters(params))
    return quad, band_set
