"""Ring kernels G_n, H_n of the axi-harmonic BEM (all n at once by a φ rule, with the
closed-form static n = 0 part) and Bessel functions J_n of all orders (docs/bem.md).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.special

from rollnoise.gauss import gauss_legendre

_CHUNK = 25_000  # (points × φ) per kernel work array: fits the L2 cache (fastest of 12.5k..200k)
PHI_FACTOR = 0.6  # φ points per radian of k·2r (half the first rule tried; docs/validation.md)


# ----------------------------------------------------------------------------- kernels
def static_ring_kernels(r, z, rs, zs, nrs, nzs):
    """Closed-form static (k = 0) n = 0 ring kernels G_0^s, H_0^s (docs/bem.md, kernels).

    G_0^s = K(m)/(πR*),  H_0^s = −[E(m)(n′·Δ)/ρ² + n_r′(K(m) − E(m))/(2r′)]/(πR*), with
    R*² = (r+r′)² + (z−z′)², ρ² = (r−r′)² + (z−z′)², m₁ = 1 − m = ρ²/R*² computed from ρ²
    directly (``ellipkm1``), Δ = (r′ − r, z′ − z). Requires r′ > 0 and ρ > 0.
    """
    dz2 = (z - zs) ** 2
    rho2 = (r - rs) ** 2 + dz2
    rstar2 = (r + rs) ** 2 + dz2
    rstar = np.sqrt(rstar2)
    m1 = rho2 / rstar2
    K = scipy.special.ellipkm1(m1)
    E = scipy.special.ellipe(np.clip(1.0 - m1, 0.0, 1.0))
    g0 = K / (np.pi * rstar)
    ndelta = nrs * (rs - r) + nzs * (zs - z)
    h0 = -(E * ndelta / rho2 + nrs * (K - E) / (2.0 * rs)) / (np.pi * rstar)
    return g0, h0


def phi_points(k: float, extent: float, n_max: int) -> int:
    """Gauss–Legendre points in φ ∈ [0, π] for the ring kernels: 24 + 0.6·k·extent + 2n_max.

    ``extent`` = 2r of the collocation row bounds the phase k(R* − ρ) ≤ 2k·min(r, r′) along φ.
    The rule first tried used 1.2·k·(2r_max + Δz); halving the factor left the ring-source and
    sphere errors unchanged (they are set by the boundary discretisation).
    """
    return int(24 + np.ceil(PHI_FACTOR * k * extent) + 2 * n_max)


def ring_kernels(r, z, rs, zs, nrs, nzs, k: float, n_max: int, n_phi: int):
    """Ring kernels G_n, H_n for n = 0..n_max at point pairs (x = (r, z), y = (rs, zs)).

    One GL rule in φ ∈ [0, π] for the full integrand, all n by one matrix product, plus the
    n-independent static correction G_0^s − GL[1/(4πR)] (and likewise for H), docs/bem.md:
    G_n = ∫₀^{2π} e^{−ikR} cos nφ/(4πR) dφ, H_n = ∫₀^{2π} −(1+ikR) e^{−ikR} D cos nφ/(4πR³) dφ,
    D = n_r′(r′ − r cosφ) + n_z′(z′ − z). Inputs are 1-D arrays of equal length P.
    Returns G (P, n_max+1), H (P, n_max+1) complex and H_0^s (P,) real.
    """
    g0s, h0s = static_ring_kernels(r, z, rs, zs, nrs, nzs)
    G, H = _ring_kernels_nt(r, z, rs, zs, nrs, nzs, k, n_max, n_phi, g0s, h0s)
    return G.T, H.T, h0s


def _ring_kernels_nt(r, z, rs, zs, nrs, nzs, k, n_max, n_phi, g0s, h0s, out=None):
    """:func:`ring_kernels` given the static kernels G_0^s, H_0^s (P,) (they do not depend on
    k), returned as G, H (n_max+1, P) (written into ``out`` = (G, H) if given).

    cos kR and sin kR come from τ = tan(kR/2): cos = (1−τ²)/(1+τ²), sin = 2τ/(1+τ²) (absolute
    error ~2e-16, several times cheaper than ``np.cos`` + ``np.sin``); the four real φ-sums
    (Re, Im of G and H) are one matrix product; work arrays of ``_CHUNK`` values are reused.
    """
    phi, w = gauss_legendre(n_phi)
    phi = 0.5 * np.pi * (phi + 1.0)
    w = 0.5 * np.pi * w / (2.0 * np.pi)  # includes the 2/(4π) of the half-range
    cos_t = np.cos(np.outer(np.arange(n_max + 1), phi)) * w  # (N+1, Q)
    cphi = np.cos(phi)
    P, Q = r.size, n_phi
    G, H = out if out is not None else (np.empty((n_max + 1, P), complex) for _ in range(2))
    step = max(1, _CHUNK // Q)
    n = min(step, P)
    buf = np.empty((4, n, Q))  # integrands Re g, −Im g, −Re h, −Im h (without the weights)
    R, inv_R, t, tau, tmp = (np.empty((n, Q)) for _ in range(5))
    for a in range(0, P, step):
        s = slice(a, min(a + step, P))
        m = s.stop - s.start
        x, y, dz = r[s, None], rs[s, None], zs[s, None] - z[s, None]
        Rm, iR, tm, ta, tp = R[:m], inv_R[:m], t[:m], tau[:m], tmp[:m]
        bm = buf if m == n else np.empty((4, m, Q))
        np.multiply(-2.0 * x * y, cphi, out=Rm)
        Rm += x * x + y * y + dz * dz  # R²
        np.multiply(-(nrs[s, None] * x), cphi, out=tm)
        tm += nrs[s, None] * y + nzs[s, None] * dz  # D
        tm /= Rm  # D/R²
        np.sqrt(Rm, out=Rm)
        np.divide(1.0, Rm, out=iR)
        tm *= iR  # t = D/R³
        np.multiply(0.5 * k, Rm, out=ta)
        np.tan(ta, out=ta)  # τ = tan(kR/2)
        np.multiply(ta, ta, out=tp)
        c, sn = bm[0], bm[1]
        np.subtract(1.0, tp, out=c)
        tp += 1.0
        np.divide(1.0, tp, out=tp)  # 1/(1+τ²)
        c *= tp  # cos kR
        np.multiply(ta, tp, out=sn)
        sn *= 2.0  # sin kR;  e^{−ikR} = c − i sn
        Rm *= k  # kR
        # −(1 + ikR) e^{−ikR} D/R³ = −t[(c + kR sn) + i(kR c − sn)]
        np.multiply(Rm, sn, out=bm[2])
        bm[2] += c
        bm[2] *= tm
        np.multiply(Rm, c, out=bm[3])
        bm[3] -= sn
        bm[3] *= tm
        c *= iR
        sn *= iR
        sums = (cos_t @ bm.reshape(4 * m, Q).T).reshape(n_max + 1, 4, m)
        G[:, s].real = sums[:, 0] + (g0s[s] - iR @ w)
        G[:, s].imag = -sums[:, 1]
        H[:, s].real = (h0s[s] + tm @ w) - sums[:, 2]
        H[:, s].imag = -sums[:, 3]
    return G, H


# ----------------------------------------------------------------------------- far field
def bessel_j_orders(n_max: int, x) -> np.ndarray:
    """J_0..J_{n_max}(x) for x ≥ 0, shape (n_max+1, *x.shape).

    Upward recurrence J_{n+1} = (2n/x)J_n − J_{n−1} from ``j0``/``j1`` (stable for n < x);
    arguments x < n_max + 2 are recomputed by Miller's backward recurrence
    (:func:`_bessel_j_backward`).
    """
    x = np.asarray(x, float)
    J = np.empty((n_max + 1, *x.shape))
    J[0] = scipy.special.j0(x)
    if n_max >= 1:
        J[1] = scipy.special.j1(x)
    with np.errstate(divide="ignore", invalid="ignore"):
        two_over_x = 2.0 / x
        for n in range(1, n_max):
            J[n + 1] = n * two_over_x * J[n] - J[n - 1]
    small = x < n_max + 2
    if np.any(small):
        J[:, small] = _bessel_j_backward(n_max, x[small])
    return J


def _bessel_j_backward(n_max: int, x, extra: int = 40) -> np.ndarray:
    """J_0..J_{n_max}(x) (n_max+1, X) for 0 ≤ x ≲ n_max + 2 by Miller's backward recurrence.

    f_{k−1} = (2k/x) f_k − f_{k+1} from f_{N+1} = 0, f_N = 1, N = n_max + ``extra`` (even),
    normalised by J_0 + 2 Σ_k J_{2k} = 1 (Abramowitz & Stegun 9.1.46), rescaled against overflow.
    Agrees with ``scipy.special.jv`` to ~1e-15 relative (tests/test_radiation_kernels.py) at a
    small fraction of its cost.
    """
    x = np.asarray(x, float)
    zero = x == 0.0
    x = np.where(zero, 1.0, x)
    N = n_max + extra + (n_max + extra) % 2
    J = np.zeros((n_max + 1, x.size))
    f_next, f = np.zeros(x.size), np.ones(x.size)
    total = np.zeros(x.size)  # f_0 + 2 Σ f_{2k}
    two_over_x = 2.0 / x
    for k in range(N, 0, -1):  # f = f_k
        if k % 2 == 0:
            total += 2.0 * f
        if k <= n_max:
            J[k] = f
        f, f_next = k * two_over_x * f - f_next, f
        big = np.abs(f) > 1e200
        if big.any():
            f[big] *= 1e-200
            f_next[big] *= 1e-200
            total[big] *= 1e-200
            J[:, big] *= 1e-200
    J[0] = f
    total += f
    J /= total
    J[:, zero] = 0.0
    J[0, zero] = 1.0
    return J
