"""Ring kernels G_n, H_n (GL in φ plus the closed-form static correction) against adaptive
quadrature of their defining φ-integrals (BEM.md §b)."""

import numpy as np
import pytest
from scipy import integrate

from rollnoise import radiation as rad


def adaptive(fun):
    """2∫₀^π fun dφ (complex) by scipy.integrate.quad, refined near φ = 0."""
    parts = [integrate.quad(lambda p, c=c: (fun(p).real, fun(p).imag)[c], 0, np.pi,
                            points=[1e-4, 1e-3, 1e-2], limit=500, epsabs=1e-15,
                            epsrel=1e-12)[0] for c in (0, 1)]
    return 2 * (parts[0] + 1j * parts[1])


@pytest.mark.parametrize("gap", [4.5e-4, 2e-2])
def test_ring_kernels_match_adaptive_quadrature(gap):
    r, z, nr, nz, k = 0.3, 0.1, 0.6, 0.8, 30.0
    rs, zs = r + 0.9 * gap, z + 0.45 * gap
    G, H, h0 = rad.ring_kernels(*(np.array([v]) for v in (r, z, rs, zs, nr, nz)), k, 10, 80)
    R = lambda p: np.sqrt(r * r + rs * rs - 2 * r * rs * np.cos(p) + (z - zs) ** 2)  # noqa: E731
    D = lambda p: nr * (rs - r * np.cos(p)) + nz * (zs - z)  # noqa: E731
    for n in (0, 3, 10):
        g = adaptive(lambda p, n=n: np.exp(-1j * k * R(p)) * np.cos(n * p) / (4 * np.pi * R(p)))
        h = adaptive(lambda p, n=n: -(1 + 1j * k * R(p)) * np.exp(-1j * k * R(p)) * D(p)
                     * np.cos(n * p) / (4 * np.pi * R(p) ** 3))
        assert abs(G[0, n] - g) < 1e-5 * abs(g), n
        assert abs(H[0, n] - h) < 1e-4 * abs(h), n
    h_static = adaptive(lambda p: -D(p) / (4 * np.pi * R(p) ** 3))
    assert abs(h0[0] - h_static.real) < 1e-8 * abs(h_static)
