"""Ring kernels G_n, H_n (GL in φ plus the closed-form static correction) against adaptive
quadrature of their defining φ-integrals (docs/bem.md)."""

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


def test_ring_kernels_equal_the_same_quadrature_written_out():
    """The fast kernel arithmetic (R² and D as a matrix product, e^{−ikR} from a table, the
    φ-sums as one matrix product, the static correction) against the same GL rule evaluated
    directly with np.exp."""
    rng = np.random.default_rng(3)
    P, k, n_max, n_phi = 300, 60.0, 10, 57
    r, rs = 0.05 + 0.4 * rng.random(P), 0.05 + 0.4 * rng.random(P)
    z, zs = 0.1 * rng.standard_normal(P), 0.1 * rng.standard_normal(P)
    a = 2 * np.pi * rng.random(P)
    nr, nz = np.cos(a), np.sin(a)
    G, H, h0 = rad.ring_kernels(r, z, rs, zs, nr, nz, k, n_max, n_phi)
    x, w = np.polynomial.legendre.leggauss(n_phi)
    phi, w = 0.5 * np.pi * (x + 1), 0.5 * np.pi * w
    R = np.sqrt(r[:, None] ** 2 + rs[:, None] ** 2 - 2 * (r * rs)[:, None] * np.cos(phi)
                + (z - zs)[:, None] ** 2)
    D = nr[:, None] * (rs[:, None] - r[:, None] * np.cos(phi)) + (nz * (zs - z))[:, None]
    g0, _ = rad.static_ring_kernels(r, z, rs, zs, nr, nz)
    cos_n = np.cos(np.outer(phi, np.arange(n_max + 1))) * w[:, None]
    # 2∫₀^π f/(4π): GL of the full integrand plus (closed-form − GL) of the static part
    g = (np.exp(-1j * k * R) / R) @ cos_n / (2 * np.pi) + (g0 - (1 / R) @ w / (2 * np.pi))[:, None]
    h = (-(1 + 1j * k * R) * np.exp(-1j * k * R) * D / R ** 3) @ cos_n / (2 * np.pi) + (
        h0 + (D / R ** 3) @ w / (2 * np.pi))[:, None]
    np.testing.assert_allclose(G, g, rtol=0, atol=1e-13 * np.abs(g).max())
    np.testing.assert_allclose(H, h, rtol=0, atol=1e-13 * np.abs(h).max())


def direct_element_integrals(b, x, pairs, k, n_max, n_xi=40, n_phi=800):
    """∫_e G_n N_a r′ds′ and ∫_e H_n N_a r′ds′ (pairs, n, a) of rows x = (r, z) × elements by
    a fine Gauss rule in ξ and in φ ∈ [0, π] applied directly to the full integrands."""
    xi, wx = np.polynomial.legendre.leggauss(n_xi)
    phi, wp = np.polynomial.legendre.leggauss(n_phi)
    phi, wp = 0.5 * np.pi * (phi + 1), 0.5 * np.pi * wp
    N = np.stack([0.5 * xi * (xi - 1), 1 - xi * xi, 0.5 * xi * (xi + 1)], -1)  # (ξ, 3)
    dN = np.stack([xi - 0.5, -2 * xi, xi + 0.5], -1)
    cos_n = np.cos(np.outer(phi, np.arange(n_max + 1))) * wp[:, None] / (2 * np.pi)
    G, H = (np.empty((len(pairs), n_max + 1, 3), complex) for _ in range(2))
    for i, (row, e) in enumerate(pairs):
        X = np.stack([b.r[b.elements[e]], b.z[b.elements[e]]], -1)
        (yr, yz), (tr, tz) = (N @ X).T, (dN @ X).T
        jac = np.hypot(tr, tz)
        nr, nz = tz / jac, -tr / jac
        r, z = x[0][row], x[1][row]
        R = np.sqrt(r * r + yr[:, None] ** 2 - 2 * r * yr[:, None] * np.cos(phi)
                    + (z - yz[:, None]) ** 2)  # (ξ, φ)
        D = nr[:, None] * (yr[:, None] - r * np.cos(phi)) + (nz * (yz - z))[:, None]
        g = (np.exp(-1j * k * R) / R) @ cos_n  # (ξ, n)
        h = (-(1 + 1j * k * R) * np.exp(-1j * k * R) * D / R ** 3) @ cos_n
        weight = (wx * jac * yr)[:, None] * N  # (ξ, 3)
        G[i], H[i] = g.T @ weight, h.T @ weight
    return G, H


def test_element_integrals_of_far_and_near_pairs_match_direct_quadrature():
    """The element integrals of the regular pairs (``n_far`` = 3 Gauss points beyond 4 element
    lengths, 4 points closer) against a 40 × 800 point rule of the full integrand, at
    kL ≈ 0.5 (L the element length) and n ≤ 4; and the nodal assembly of the operators (far
    grid with the other pairs set to zero, near and special pairs added) equal to the
    element-local integrals summed onto the nodes (no pair counted twice or left out)."""
    b = rad.boundary_from_polyline([(0.1, -0.05), (0.3, -0.05), (0.3, 0.05), (0.1, 0.05)], 0.02)
    rows = (b.r, b.z)
    k, n_max = 25.0, 4
    quad = rad.element_quadrature(b, b.r, b.z, np.arange(b.n_nodes))
    ops = rad.integral_operators(b, b.r, b.z, np.arange(b.n_nodes), k, n_max, quadrature=quad)
    L = rad.element_lengths(b)
    s = np.linspace(-1, 1, 201)
    yr, yz, *_ = rad.element_points(b.coordinates(), s)
    dist = np.min(np.hypot(b.r[:, None, None] - yr, b.z[:, None, None] - yz), -1)  # (rows, E)
    far = list(zip(*np.nonzero(dist > 4.2 * L), strict=True))
    near = list(zip(*np.nonzero((dist > 1.6 * L) & (dist < 3.8 * L)), strict=True))
    assert len(far) > 1000 and len(near) > 100
    rng = np.random.default_rng(1)
    for chosen, tol in ((far, 1e-5), (near, 1e-6)):  # measured 5.1e-6, 3.8e-7
        pick = [chosen[i] for i in rng.choice(len(chosen), 60, replace=False)]
        G, H = direct_element_integrals(b, rows, pick, k, n_max)
        m, e = np.array(pick).T
        for bem, ref in ((ops.G[:, m, e].transpose(1, 0, 2), G),
                         (ops.H[:, m, e].transpose(1, 0, 2), H)):
            err = np.abs(bem - ref).max(axis=(0, 2)) / np.abs(ref).max(axis=(0, 2))
            assert err.max() < tol, err
    # nodal assembly with the velocity contraction against the element-local operators
    q = np.random.default_rng(2).standard_normal((n_max + 1, 3 * b.n_elements, 2)) * 1j
    A, Gq = rad.RadiationProblem(b, 500.0, chief_count=0).system(
        k * 343.0 / (2 * np.pi), n_max, contract=(np.arange(n_max + 1), q))
    A_loc, B_loc, _ = rad.RadiationProblem(b, 500.0, chief_count=0).system(
        k * 343.0 / (2 * np.pi), n_max)
    np.testing.assert_allclose(A, A_loc, rtol=0, atol=1e-13 * np.abs(A_loc).max())
    Bq = np.einsum("nij,njr->nir", B_loc, q)
    np.testing.assert_allclose(-Gq, Bq, rtol=0, atol=1e-13 * np.abs(Bq).max())


def test_table_exponential_matches_numpy():
    """scale·e^{−ix} from the table and short Taylor series over the arguments of the wheel (kR
    up to ~200), at table nodes and half-way between them: the error is that of rounding x
    itself (the reduction x/(2π/T) is rounded to ~1 ulp of x), plus 2e-15."""
    from rollnoise.radiation.kernels import _STEP, _exp_minus_i, _exp_work

    rng = np.random.default_rng(5)
    j = np.arange(0, 40_000, 7)
    x = np.concatenate([400.0 * rng.random(20_000), 1e-3 * rng.random(100), [0.0],
                        j * _STEP, (j + 0.5) * _STEP])
    scale = 0.5 + rng.random(x.size)
    re, im = np.empty_like(x), np.empty_like(x)
    _exp_minus_i(x, re, im, scale, _exp_work(x.shape))
    error = np.abs(re + 1j * im - scale * np.exp(-1j * x))
    assert np.all(error <= scale * (2e-15 + 2 * np.finfo(float).eps * x))


def test_bessel_orders_match_scipy_including_small_arguments():
    """Upward recurrence (x ≥ n_max + 2) and Miller's backward recurrence (x < n_max + 2)."""
    from scipy import special

    x = np.concatenate([[0.0], np.logspace(-9, 0, 40), np.linspace(0.01, 40.0, 800)])
    J = rad.bessel_j_orders(11, x)
    ref = special.jv(np.arange(12)[:, None], x[None])
    np.testing.assert_allclose(J, ref, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("n_theta", [37, 38])
def test_far_field_equals_direct_evaluation_at_every_angle(n_theta):
    """F_n(ϑ) = ½∫[p ∂E/∂n′ − E q] r′ds′, E = i^|n| J_|n|(kr′sinϑ) e^{ikz′cosϑ}, written out at
    every GL node μ = cos ϑ with ``scipy.special.jv``/``jvp`` and ``np.exp`` (the solver forms
    the μ ≤ 0 half and mirrors it), for an odd and an even rule, n = 0, 1, −2, 5."""
    from scipy import special

    b = rad.boundary_from_polyline([(0.0, -0.05), (0.3, -0.05), (0.3, 0.08), (0.1, 0.05),
                                    (0.0, 0.05)], 0.02)
    k, n_values, rhs = 40.0, np.array([0, 1, -2, 5]), 3
    rng = np.random.default_rng(8)
    p = rng.standard_normal((4, b.n_nodes, rhs)) + 1j * rng.standard_normal((4, b.n_nodes, rhs))
    q = rng.standard_normal((4, 3 * b.n_elements, rhs)) + 1j * rng.standard_normal(
        (4, 3 * b.n_elements, rhs))
    F, wt = rad.far_field(b, k, n_values, p, q, n_theta=n_theta)
    mu, w = np.polynomial.legendre.leggauss(n_theta)
    xg, wg = np.polynomial.legendre.leggauss(4)
    yr, yz, jac, nr, nz, N = rad.element_points(b.coordinates(), xg)
    sin_t = np.sqrt(1 - mu ** 2)[:, None, None]
    phase = np.exp(1j * k * yz * mu[:, None, None])  # (θ, E, g)
    for i, n in enumerate(np.abs(n_values)):
        x = k * yr * sin_t
        E = 1j ** n * special.jv(n, x) * phase
        dE = 1j ** n * (k * sin_t * nr * special.jvp(n, x) + 1j * k * mu[:, None, None] * nz
                        * special.jv(n, x)) * phase
        pg = np.einsum("ega,ear->egr", N, p[i][b.elements])
        qg = np.einsum("ega,ear->egr", N, q[i].reshape(-1, 3, rhs))
        ref = 0.5 * np.einsum("eg,teg,egr->tr", wg * jac * yr, dE, pg) - 0.5 * np.einsum(
            "eg,teg,egr->tr", wg * jac * yr, E, qg)
        np.testing.assert_allclose(F[i], ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    np.testing.assert_allclose(wt, w, rtol=1e-14)


def test_pair_values_added_onto_shared_and_repeated_nodes():
    """Element-local values of (row, element) pairs summed onto the nodes
    (``solver._add_to_nodes``): a chain (each node the a-th node of one element, one indexed
    addition per a) and elements sharing an a-th node (unbuffered route), against
    ``np.add.at``."""
    from rollnoise.radiation.solver import _add_to_nodes

    rng = np.random.default_rng(9)
    chain = np.stack([2 * np.arange(6), 2 * np.arange(6) + 1, (2 * np.arange(6) + 2) % 12], 1)
    shared = np.array([[0, 1, 2], [0, 3, 4], [2, 5, 0]])
    for elements, nodes in ((chain, 12), (shared, 6)):
        rows, el = np.nonzero(rng.random((5, len(elements))) < 0.7)
        values = rng.standard_normal((3, rows.size, 3)) + 1j * rng.standard_normal(
            (3, rows.size, 3))
        out = np.zeros((3, 5, nodes), complex)
        _add_to_nodes(out, rows, elements[el], values)
        ref = np.zeros_like(out)
        for a in range(3):
            np.add.at(ref, (slice(None), rows, elements[el, a]), values[:, :, a])
        np.testing.assert_allclose(out, ref, rtol=0, atol=1e-15)


def test_chief_candidate_inside_depth_and_thickness_on_a_rectangle():
    """Even–odd inside test, distance d to Γ and thickness (d + ray distance to the opposite
    side) of the CHIEF candidates on the section 0.1 ≤ r ≤ 0.5, |z| ≤ 0.05: inside exactly
    where the rectangle holds the point; d = distance to the nearest side; thickness 0.1 where
    that side is a face z = ±0.05, 0.4 where it is r = 0.1 or 0.5."""
    from rollnoise.radiation.solver import _depth_and_thickness, _inside, _outline_segments

    b = rad.boundary_from_polyline([(0.1, -0.05), (0.5, -0.05), (0.5, 0.05), (0.1, 0.05)], 0.03)
    a, e = _outline_segments(b)
    rng = np.random.default_rng(10)
    pts = np.column_stack([rng.uniform(0.0, 0.6, 3000), rng.uniform(-0.1, 0.1, 3000)])
    inside = _inside(pts, a, e)
    assert np.array_equal(inside, (np.abs(pts[:, 0] - 0.3) < 0.2) & (np.abs(pts[:, 1]) < 0.05))
    p = pts[inside]
    sides = np.column_stack([p[:, 0] - 0.1, 0.5 - p[:, 0], p[:, 1] + 0.05, 0.05 - p[:, 1]])
    d, thick = _depth_and_thickness(p, a, e)
    np.testing.assert_allclose(d, sides.min(1), rtol=0, atol=1e-14)
    np.testing.assert_allclose(thick, np.where(sides.argmin(1) < 2, 0.4, 0.1), rtol=0,
                               atol=1e-13)
