"""Ring kernels G_n, H_n of the axi-harmonic BEM (all n at once by a φ rule, with the
closed-form static n = 0 part) and Bessel functions J_n of all orders (docs/bem.md).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.special

from rollnoise.gauss import gauss_legendre

_CHUNK = 25_000  # (points × φ) per kernel work array: fastest of 8k..100k (call overhead, cache)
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
    return planes_to_complex(G).T, planes_to_complex(H).T, h0s


def planes_to_complex(planes):
    """Complex values (T, …) of real and imaginary planes (T, 2, …)."""
    return planes[:, 0] + 1j * planes[:, 1]


def _ring_kernels_nt(r, z, rs, zs, nrs, nzs, k, n_max, n_phi, g0s, h0s, out=None):
    """:func:`ring_kernels` given the static kernels G_0^s, H_0^s (P,) (they do not depend on
    k), returned as real and imaginary planes G, H (n_max+1, 2, P) (written into ``out`` =
    (G, H) if given): the callers weight them with real Gauss-point weights and real velocity
    parts by real matrix products (half the work of complex ones).

    Per point pair and φ node the integrands are g = e^{−ikR}/R and h = −(1 + ikR) g D/R²
    (docs/bem.md), in this order: R² and D for a chunk of pairs as one matrix product
    (pair coefficients × (1, cos φ)), then e^{−ikR} from a table (:func:`_exp_minus_i`); the
    four real φ-sums (Re, Im of g and h) against w cos nφ are one matrix product for all n.
    Work arrays of ``_CHUNK`` values are reused (a chain of element-wise passes in cache).
    """
    phi, w = gauss_legendre(n_phi)
    phi = 0.5 * np.pi * (phi + 1.0)
    w = 0.5 * np.pi * w / (2.0 * np.pi)  # includes the 2/(4π) of the half-range
    cos_t = np.cos(np.outer(np.arange(n_max + 1), phi)) * w  # (N+1, Q)
    basis = np.stack([np.ones_like(phi), np.cos(phi)])  # (2, Q): R², D linear in cos φ
    P, Q = r.size, n_phi
    G, H = out if out is not None else (np.empty((n_max + 1, 2, P)) for _ in range(2))
    step = max(1, _CHUNK // Q)
    n = min(step, P)
    coef = np.empty((2 * n, 2))
    quad = np.empty((2 * n, Q))  # R² (then kR), −D (then −D/R², −D/R³) per pair and node
    planes = np.empty((4, n, Q))  # Re g, Im g, Re h, Im h
    sums = np.empty((n_max + 1, 4 * n))
    inv_R = np.empty((n, Q))
    work = _exp_work((n, Q))
    for a in range(0, P, step):
        s = slice(a, min(a + step, P))
        m = s.stop - s.start
        x, y, dz = r[s], rs[s], zs[s] - z[s]
        cf = coef[:2 * m]
        cf[:m, 0] = x * x + y * y + dz * dz  # R² = cf0 + cf1 cos φ
        cf[:m, 1] = -2.0 * x * y
        cf[m:, 0] = -(nrs[s] * y + nzs[s] * dz)  # −D = cf0 + cf1 cos φ
        cf[m:, 1] = nrs[s] * x
        qm = quad[:2 * m]
        np.matmul(cf, basis, out=qm)
        kR, v = qm[:m], qm[m:]
        iR = inv_R[:m]
        pl = planes[:, :m] if m == n else np.empty((4, m, Q))
        v /= kR  # −D/R²
        np.sqrt(kR, out=kR)
        np.divide(1.0, kR, out=iR)
        kR *= k
        g_re, g_im, h_re, h_im = pl
        _exp_minus_i(kR, g_re, g_im, iR, [wk[:m] for wk in work])  # g = e^{−ikR}/R
        # h = −(1 + ikR) g D/R² = v (1 + ikR) g
        np.multiply(kR, g_im, out=h_re)
        np.subtract(g_re, h_re, out=h_re)
        h_re *= v
        np.multiply(kR, g_re, out=h_im)
        h_im += g_im
        h_im *= v
        v *= iR  # −D/R³, the static integrand of H
        sm = sums[:, :4 * m]
        np.matmul(cos_t, pl.reshape(4 * m, Q).T, out=sm)
        np.add(sm[:, :m], g0s[s] - iR @ w, out=G[:, 0, s])
        G[:, 1, s] = sm[:, m:2 * m]
        np.add(sm[:, 2 * m:3 * m], h0s[s] - v @ w, out=H[:, 0, s])
        H[:, 1, s] = sm[:, 3 * m:]
    return G, H


_TABLE = 2048  # e^{−iθ} at θ = 2πj/_TABLE: the rest |b| ≤ π/_TABLE needs Taylor terms to b⁴
_STEP = 2.0 * np.pi / _TABLE
_COS = np.cos(_STEP * np.arange(_TABLE))
_MINUS_SIN = -np.sin(_STEP * np.arange(_TABLE))
_ROUND = 1.5 * 2.0 ** 52  # x + _ROUND − _ROUND rounds x to an integer held in the low bits


def _exp_work(shape):
    """Work arrays of :func:`_exp_minus_i`: four float arrays and one int64 array."""
    return [*(np.empty(shape) for _ in range(4)), np.empty(shape, np.int64)]


def _exp_minus_i(x, re, im, scale, work):
    """re + i·im = scale·e^{−ix} for real x (|x| < 2^50), in cache-sized element-wise passes.

    x = (j + f)·2π/T with j an integer and |f| ≤ ½: e^{−ix} = e^{−2πij/T} e^{−ib} with the first
    factor from a table of T = 2048 values and b = f·2π/T (|b| ≤ 1.6e-3) from cos b ≈ 1 − b²/2
    + b⁴/24 and sin b ≈ b − b³/6 (truncation below 1e-16). About 3× cheaper here than
    ``np.cos`` + ``np.sin`` (or ``np.tan`` of x/2) at the arguments of the wheel (kR up to ~200),
    with the same accuracy. ``scale`` (the factor 1/R of the kernel) is applied on the way.
    """
    t, j, cb, sb, index = work
    np.multiply(x, 1.0 / _STEP, out=t)
    np.add(t, _ROUND, out=j)
    np.bitwise_and(j.view(np.int64), _TABLE - 1, out=index)  # j mod T from the low bits
    j -= _ROUND  # j
    t -= j
    t *= _STEP  # b
    np.multiply(t, t, out=j)  # b²
    np.multiply(j, 1.0 / 24.0, out=cb)
    cb -= 0.5
    cb *= j
    cb += 1.0  # cos b
    np.multiply(j, -1.0 / 6.0, out=sb)
    sb += 1.0
    sb *= t  # sin b
    cb *= scale
    sb *= scale
    cos_j, msin_j = t, j  # (cos − i sin)(2πj/T)
    np.take(_COS, index, out=cos_j, mode="wrap")
    np.take(_MINUS_SIN, index, out=msin_j, mode="wrap")
    # (cos_j − i sin_j)(cos b − i sin b)
    np.multiply(cos_j, cb, out=re)
    np.multiply(msin_j, sb, out=im)
    re += im
    np.multiply(msin_j, cb, out=im)
    np.multiply(cos_j, sb, out=cb)
    im -= cb
    return re, im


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
